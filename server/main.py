"""The web application: ``create_app(settings)`` and the lifespan that wires the services."""

from __future__ import annotations

import logging
from collections.abc import AsyncIterator
from contextlib import AsyncExitStack, asynccontextmanager

from fastapi import APIRouter, FastAPI
from fastapi.routing import APIRoute
from fastapi.staticfiles import StaticFiles

from server.api import (
    children,
    devices,
    health,
    pages,
    personalise,
    poses,
    reports,
    rhymes,
    sessions,
    ws,
)
from server.api.health import package_version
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
            app.state.services = await open_services(settings, stack)
            logger.info("ready: %s/dashboard", settings.base_url())
            yield
            logger.info("shutting down")

    app = FastAPI(
        title="Comptine",
        summary="A robot plays a nursery-rhyme imitation game; the therapist supervises.",
        version=package_version(),
        lifespan=lifespan,
    )
    for module in (
        health,
        rhymes,
        poses,
        sessions,
        children,
        reports,
        personalise,
        devices,
        ws,
        pages,
    ):
        _summaries_from_docstrings(module.router)
        app.include_router(module.router)
    app.mount("/static", StaticFiles(directory=WEB_DIR / "static"), name="static")
    app.mount("/rhymes", StaticFiles(directory=settings.rhymes_dir, check_dir=False), name="rhymes")
    return app


def _summaries_from_docstrings(router: APIRouter) -> None:
    """Each route's one-line docstring becomes its OpenAPI summary (FastAPI uses the name)."""
    for route in router.routes:
        if isinstance(route, APIRoute) and route.summary is None and route.description:
            route.summary = route.description.strip().splitlines()[0]
