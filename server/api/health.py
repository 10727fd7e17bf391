"""Health: is the server up, and are the robot and the camera connected."""

from __future__ import annotations

import logging
from importlib.metadata import PackageNotFoundError, version

from fastapi import APIRouter

from server.api.schemas import Health
from server.deps import ServicesDep

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api", tags=["health"])


def package_version() -> str:
    try:
        return version("comptine")
    except PackageNotFoundError:  # running from a plain checkout
        return "0+unknown"


@router.get("/health", response_model=Health)
async def health(services: ServicesDep) -> Health:
    """Report the server's version and the robot's and camera's connection."""
    robot_ok = services.robot_connected()
    camera_ok = services.camera_connected()
    active = services.manager.active
    return Health(
        status="ok" if robot_ok and camera_ok else "degraded",
        version=package_version(),
        robot=services.settings.robot.type,
        robot_connected=robot_ok,
        camera=services.settings.camera,
        camera_connected=camera_ok,
        active_session=active.session_id if active is not None else None,
        rhymes=len(services.library.rhymes),
        refused_rhymes=len({e.path for e in services.library.errors}),
    )
