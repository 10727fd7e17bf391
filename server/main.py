"""The web application: ``create_app(settings)`` and the lifespan that wires the services."""

from __future__ import annotations

import asyncio
import logging
from collections.abc import AsyncIterator
from contextlib import AsyncExitStack, asynccontextmanager
from urllib.parse import quote

from fastapi import APIRouter, Depends, FastAPI, Request
from fastapi.responses import JSONResponse, RedirectResponse, Response
from fastapi.routing import APIRoute
from fastapi.staticfiles import StaticFiles

from server.api.body_limit import BodyLimit
from server.api.frames import FrameLimits, frame_limit
from server.api.guards import socket_access, socket_logins
from server.api.guards.access import check_path_access
from server.api.guards.credentials import LoginRequired, PasswordChangeRequired, require_therapist
from server.api.invalid import add_validation_handler
from server.api.openapi import document_errors
from server.api.refusal import add_refusal_handler
from server.api.routes import PROTECTED, PUBLIC, docs
from server.api.routes.health import package_version
from server.api.security import OriginCheck, SecurityHeaders
from server.api.stamp import StopStamp
from server.auth.renewal import LoginRenewal
from server.config import Settings, get_settings
from server.paths import WEB_DIR
from server.services import open_services

logger = logging.getLogger(__name__)


def create_app(settings: Settings | None = None) -> FastAPI:
    """The FastAPI app; nothing is built until its lifespan starts.

    Args:
        settings: the server's settings (default: :func:`server.config.get_settings`).

    Returns:
        The app, with the REST API under /api, the pages, the sockets, /static and /rhymes.
    """
    settings = settings or get_settings()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        # Services are torn down in reverse order of building by the exit stack.
        async with AsyncExitStack() as stack:
            app.state.services = services = await open_services(settings, stack)
            # Sockets end with their credential (a logout, an expiry, a new pairing).
            socket_access.install(services)
            sweeper = asyncio.get_running_loop().create_task(socket_logins.sweep(services))
            stack.callback(sweeper.cancel)
            logger.info("ready: %s/dashboard", settings.base_url())
            yield
            logger.info("shutting down")

    app = FastAPI(
        title="Comptine",
        summary="A robot plays a nursery-rhyme imitation game; the therapist supervises.",
        version=package_version(),
        lifespan=lifespan,
        # FastAPI's pages load their scripts from a CDN: server/api/routes/docs.py serves them offline.
        docs_url=None,
        redoc_url=None,
        swagger_ui_oauth2_redirect_url=None,
    )
    # Public: health, the login form, the tablet page, the sockets (each checks its own
    # credential: the tablet's pairing token, the dashboard's login) and the site's icon.
    # The emergency stop has a door of its own (any credential that was valid, no database).
    for module in PUBLIC:
        _summaries_from_docstrings(module.router)
        app.include_router(module.router)
    # Everything else needs a therapist: a login cookie or an API token.
    for module in PROTECTED:
        _summaries_from_docstrings(module.router)
        # A child or session in the path must be one the account sees (its role decides).
        access = [Depends(require_therapist), Depends(check_path_access)]
        app.include_router(module.router, dependencies=access)
    _add_auth_handlers(app)
    add_validation_handler(app)
    add_refusal_handler(app)
    document_errors(app)
    docs.add_docs(app)  # before /static: its assets lie under /static/api-docs
    app.mount("/static", StaticFiles(directory=WEB_DIR / "static"), name="static")
    app.mount("/rhymes", StaticFiles(directory=settings.rhymes_dir, check_dir=False), name="rhymes")
    # The last added runs first: the headers go on every answer, refusals included.
    app.add_middleware(BodyLimit, timeout_s=settings.request_body_timeout_s)
    app.add_middleware(OriginCheck, public_base_url=settings.public_base_url)
    app.add_middleware(SecurityHeaders)
    app.add_middleware(FrameLimits, limit=frame_limit(settings.camera.kind))
    app.add_middleware(LoginRenewal)
    app.add_middleware(StopStamp)  # first of all: a command's stamp is when it arrived
    return app


def _add_auth_handlers(app: FastAPI) -> None:
    """Refusals for lack of a credential: JSON on the API, a redirect for a page."""

    def is_api(request: Request) -> bool:
        return request.url.path.startswith("/api/")

    @app.exception_handler(LoginRequired)
    async def login_required(request: Request, exc: LoginRequired) -> Response:
        if is_api(request):
            return JSONResponse(
                {"detail": exc.message}, status_code=401, headers={"WWW-Authenticate": "Bearer"}
            )
        target = quote(request.url.path + (f"?{request.url.query}" if request.url.query else ""))
        return RedirectResponse(f"/login?next={target}", status_code=303)

    @app.exception_handler(PasswordChangeRequired)
    async def password_change(request: Request, exc: PasswordChangeRequired) -> Response:
        del exc
        if is_api(request):
            message = "this account has a one-time password: change it (POST /api/auth/password)"
            return JSONResponse({"detail": message}, status_code=403)
        return RedirectResponse("/account/password", status_code=303)


def _summaries_from_docstrings(router: APIRouter) -> None:
    """Each route's one-line docstring becomes its OpenAPI summary (FastAPI uses the name)."""
    for route in router.routes:
        if isinstance(route, APIRoute) and route.summary is None and route.description:
            route.summary = route.description.strip().splitlines()[0]
