"""FastAPI dependencies as ``Annotated`` aliases: ``def route(manager: ManagerDep)``.

A route asks for the parts it uses, not for the whole of :class:`~server.services.Services`:
what it may touch is then read in its signature. A part the server may run without (the
database, the camera) is refused here once, as a 503 saying which.
"""

from __future__ import annotations

import logging
from collections.abc import Awaitable, Callable
from typing import Annotated, Any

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
from server.i18n.catalogue import LANGUAGES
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


def part(name: str) -> Callable[[Services], Awaitable[Any]]:
    """A dependency handing over the part ``name`` of the services (None when it is not there)."""

    async def dependency(services: ServicesDep) -> Any:
        return getattr(services, name)

    dependency.__name__ = f"get_{name}"
    return dependency


def required(name: str, missing: str) -> Callable[[Services], Awaitable[Any]]:
    """A dependency handing over the part ``name``, or refusing with a 503 saying ``missing``
    when the server runs without it."""

    async def dependency(services: ServicesDep) -> Any:
        found = getattr(services, name)
        if found is None:
            raise HTTPException(status.HTTP_503_SERVICE_UNAVAILABLE, missing)
        return found

    dependency.__name__ = f"get_{name}"
    return dependency


NO_DATABASE = "this server has no database"

# The parts, one alias each. "Maybe": the part or None, for a check that lets the request
# through when there is nothing to check against (no database, no accounts, no camera).
SettingsDep = Annotated[Settings, Depends(part("settings"))]
LibraryDep = Annotated[RhymeLibrary, Depends(part("library"))]
ManagerDep = Annotated[SessionManager, Depends(part("manager"))]
HubDep = Annotated[Hub, Depends(part("hub"))]
RobotDep = Annotated[RobotWorker, Depends(part("robot"))]
TrialsDep = Annotated[TrialStore, Depends(part("trials"))]
# The switch to a child's own classifier (none without a camera and a database).
ClassifiersDep = Annotated[ClassifierSwitch | None, Depends(part("classifiers"))]
StoreDep = Annotated[Store, Depends(required("store", NO_DATABASE))]
MaybeStoreDep = Annotated[Store | None, Depends(part("store"))]
AccountsDep = Annotated[
    AccountStore,
    Depends(required("accounts", "accounts are not available: the store did not open")),
]
MaybeAccountsDep = Annotated[AccountStore | None, Depends(part("accounts"))]
# Who may press the emergency stop, decided in memory (server/auth/stop_pass.py).
StopPassesDep = Annotated[StopPasses, Depends(part("stop_passes"))]
# What the robot's tablet presents now (a rotation replaces it).
PairingTokenDep = Annotated[str, Depends(part("pairing_token"))]
LoginGateDep = Annotated[LoginGate, Depends(part("login_gate"))]
ThrottleDep = Annotated[Throttle, Depends(part("throttle"))]
PipelineDep = Annotated[PosePipeline, Depends(required("pipeline", "this server has no camera"))]
MaybePipelineDep = Annotated[PosePipeline | None, Depends(part("pipeline"))]


async def get_db(store: StoreDep) -> SessionFactory:
    """The database's session factory (what the store's repositories take)."""
    return store.sessions


DbDep = Annotated[SessionFactory, Depends(get_db)]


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


async def get_page_language(
    request: HTTPConnection, settings: Annotated[Settings, Depends(part("settings"))]
) -> str:
    """The language of a therapist's page: ``?lang=`` when the catalogues have it, else the
    interface's (``COMPTINE_INTERFACE_LANGUAGE``)."""
    asked = request.query_params.get("lang")
    return asked if asked in LANGUAGES else settings.interface_language


PageLanguageDep = Annotated[str, Depends(get_page_language)]
