"""FastAPI dependencies as ``Annotated`` aliases: ``def route(services: ServicesDep)``."""

from __future__ import annotations

import logging
from typing import Annotated

from fastapi import Depends, HTTPException
from starlette.requests import HTTPConnection

from server.config import Settings
from server.game.manager import SessionManager
from server.game.session.engine import GameSession
from server.library.loading import RhymeLibrary
from server.pages.hub import Hub
from server.services import Services

logger = logging.getLogger(__name__)


async def get_services(conn: HTTPConnection) -> Services:
    """The services the lifespan built (HTTP routes and WebSockets alike)."""
    services = getattr(conn.app.state, "services", None)
    if not isinstance(services, Services):
        raise RuntimeError("the app's lifespan has not run: use `with TestClient(app)`")
    return services


ServicesDep = Annotated[Services, Depends(get_services)]


async def get_settings(services: ServicesDep) -> Settings:
    """The settings the app was built with."""
    return services.settings


async def get_library(services: ServicesDep) -> RhymeLibrary:
    """The rhyme and pose library."""
    return services.library


async def get_manager(services: ServicesDep) -> SessionManager:
    """The session manager."""
    return services.manager


async def get_hub(services: ServicesDep) -> Hub:
    """The WebSocket hub."""
    return services.hub


SettingsDep = Annotated[Settings, Depends(get_settings)]
LibraryDep = Annotated[RhymeLibrary, Depends(get_library)]
ManagerDep = Annotated[SessionManager, Depends(get_manager)]
HubDep = Annotated[Hub, Depends(get_hub)]


async def get_session(session_id: str, manager: ManagerDep) -> GameSession:
    """The session named in the path.

    Raises:
        HTTPException: 404 when there is no such session.
    """
    try:
        return manager.get(session_id)
    except KeyError:
        raise HTTPException(404, f"no session {session_id!r}") from None


SessionDep = Annotated[GameSession, Depends(get_session)]
