"""FastAPI dependencies as ``Annotated`` aliases: ``def route(manager: ManagerDep)``.

A route asks for the parts it uses, not for the whole of :class:`~server.services.Services`:
what it may touch is then read in its signature. A part the server may run without (the
database, the camera) is refused here once, as a 503 saying which.
"""

from __future__ import annotations

import logging
from typing import Annotated

from fastapi import Depends, HTTPException, status
from starlette.requests import HTTPConnection

from server.auth.accounts import AccountStore
from server.auth.login_gate import LoginGate
from server.auth.stop_pass import StopPasses
from server.auth.throttle import Throttle
from server.config import Settings
from server.game.manager import SessionManager
from server.game.session.engine import GameSession
from server.game.trials.records import TrialStore
from server.library.loading import RhymeLibrary
from server.pages.hub import Hub
from server.personal.switch import ClassifierSwitch
from server.robot.worker import RobotWorker
from server.services import Services
from server.store import Store
from server.store.engine import SessionFactory
from server.vision.pipeline import PosePipeline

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


async def get_robot(services: ServicesDep) -> RobotWorker:
    """The worker making every robot call."""
    return services.robot


async def get_trials(services: ServicesDep) -> TrialStore:
    """The trial records."""
    return services.trials


async def get_classifiers(services: ServicesDep) -> ClassifierSwitch | None:
    """The switch to a child's own classifier (none without a camera and a database)."""
    return services.classifiers


async def get_store(services: ServicesDep) -> Store:
    """The database.

    Raises:
        HTTPException: 503 when the server runs without one.
    """
    if services.store is None:
        raise HTTPException(status.HTTP_503_SERVICE_UNAVAILABLE, "this server has no database")
    return services.store


async def get_maybe_store(services: ServicesDep) -> Store | None:
    """The database, or None when the server runs without one (a check with nothing to
    check against lets the request through)."""
    return services.store


async def get_db(store: Annotated[Store, Depends(get_store)]) -> SessionFactory:
    """The database's session factory (what the store's repositories take)."""
    return store.sessions


async def get_accounts(services: ServicesDep) -> AccountStore:
    """The therapists' accounts.

    Raises:
        HTTPException: 503 when the store did not open.
    """
    if services.accounts is None:
        raise HTTPException(
            status.HTTP_503_SERVICE_UNAVAILABLE,
            "accounts are not available: the store did not open",
        )
    return services.accounts


async def get_maybe_accounts(services: ServicesDep) -> AccountStore | None:
    """The therapists' accounts, or None when the store did not open (no one logs in)."""
    return services.accounts


async def get_stop_passes(services: ServicesDep) -> StopPasses:
    """Who may press the emergency stop, decided in memory (server/auth/stop_pass.py)."""
    return services.stop_passes


async def get_login_gate(services: ServicesDep) -> LoginGate:
    """One password check at a time per address and account (server/auth/login_gate.py)."""
    return services.login_gate


async def get_throttle(services: ServicesDep) -> Throttle:
    """Failed logins per username and address."""
    return services.throttle


async def get_pairing_token(services: ServicesDep) -> str:
    """What the robot's tablet presents now (a rotation replaces it)."""
    return services.pairing_token


async def get_pipeline(services: ServicesDep) -> PosePipeline:
    """The camera and recogniser.

    Raises:
        HTTPException: 503 when the server runs without a camera.
    """
    if services.pipeline is None:
        raise HTTPException(status.HTTP_503_SERVICE_UNAVAILABLE, "this server has no camera")
    return services.pipeline


async def get_maybe_pipeline(services: ServicesDep) -> PosePipeline | None:
    """The camera and recogniser, or None when the server runs without a camera."""
    return services.pipeline


SettingsDep = Annotated[Settings, Depends(get_settings)]
LibraryDep = Annotated[RhymeLibrary, Depends(get_library)]
ManagerDep = Annotated[SessionManager, Depends(get_manager)]
HubDep = Annotated[Hub, Depends(get_hub)]
RobotDep = Annotated[RobotWorker, Depends(get_robot)]
TrialsDep = Annotated[TrialStore, Depends(get_trials)]
ClassifiersDep = Annotated[ClassifierSwitch | None, Depends(get_classifiers)]
StoreDep = Annotated[Store, Depends(get_store)]
MaybeStoreDep = Annotated[Store | None, Depends(get_maybe_store)]
DbDep = Annotated[SessionFactory, Depends(get_db)]
AccountsDep = Annotated[AccountStore, Depends(get_accounts)]
MaybeAccountsDep = Annotated[AccountStore | None, Depends(get_maybe_accounts)]
StopPassesDep = Annotated[StopPasses, Depends(get_stop_passes)]
PairingTokenDep = Annotated[str, Depends(get_pairing_token)]
LoginGateDep = Annotated[LoginGate, Depends(get_login_gate)]
ThrottleDep = Annotated[Throttle, Depends(get_throttle)]
PipelineDep = Annotated[PosePipeline, Depends(get_pipeline)]
MaybePipelineDep = Annotated[PosePipeline | None, Depends(get_maybe_pipeline)]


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
