"""Health: is the server up, and are the robot and the camera connected."""

from __future__ import annotations

import logging
import math
from importlib.metadata import PackageNotFoundError, version

from fastapi import APIRouter, Request
from fastapi.concurrency import run_in_threadpool

from server.api.guards.credentials import principal_of
from server.api.schemas.health import Health
from server.deps import ServicesDep

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api", tags=["health"])


def package_version() -> str:
    try:
        return version("comptine")
    except PackageNotFoundError:  # running from a plain checkout
        return "0+unknown"


@router.get("/health", response_model=Health)
async def health(request: Request, services: ServicesDep) -> Health:
    """Report the server's version and the robot's and camera's connection.

    Public (a probe needs no credential), so it tells no address, credential or session;
    a therapist's request is also told the playing session.
    """
    therapist = (
        await run_in_threadpool(principal_of, request, services.accounts, services.stop_passes)
        is not None
    )
    robot_ok = services.robot_connected()
    camera_ok = services.camera_connected()
    active = services.manager.active
    heading = services.robot.heading_rad
    return Health(
        status="ok" if robot_ok and camera_ok else "degraded",
        version=package_version(),
        robot=services.settings.robot.type,
        robot_connected=robot_ok,
        camera=services.settings.camera.kind,
        camera_connected=camera_ok,
        active_session=active.session_id if therapist and active is not None else None,
        rhymes=len(services.library.rhymes),
        refused_rhymes=len({e.path for e in services.library.errors}),
        stop_latched=services.robot.stop_latched,
        stop_id=services.robot.stop_id,
        stop_kept=not services.robot.stop_unsaved,
        heading_known=heading is not None,
        heading_deg=None if heading is None else round(math.degrees(heading), 1),
    )
