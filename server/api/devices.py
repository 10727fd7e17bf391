"""The robot and the camera themselves: an emergency stop, and the camera preview."""

from __future__ import annotations

import logging

from fastapi import APIRouter, HTTPException, Response

from server.api.schemas import Stopped
from server.deps import ServicesDep

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api", tags=["devices"])


@router.post("/robot/emergency-stop", response_model=Stopped)
async def robot_emergency_stop(services: ServicesDep) -> Stopped:
    """Stop all robot motion at once, session or not (the active session is paused)."""
    active = services.manager.active
    if active is not None:
        await active.emergency_stop()
    else:
        services.robot.emergency_stop()
    return Stopped(stopped=True)


@router.get(
    "/camera/preview.jpg",
    response_class=Response,
    responses={200: {"content": {"image/jpeg": {}}}, 403: {}, 404: {}},
)
def camera_preview(services: ServicesDep) -> Response:
    """The latest camera frame as JPEG, only when the settings allow images."""
    if not services.settings.allow_images:
        raise HTTPException(403, "camera images are off (privacy): set COMPTINE_ALLOW_IMAGES=1")
    jpeg = services.pipeline.latest_preview_jpeg() if services.pipeline is not None else None
    if jpeg is None:
        raise HTTPException(404, "no camera frame yet")
    return Response(jpeg, media_type="image/jpeg", headers={"Cache-Control": "no-store"})
