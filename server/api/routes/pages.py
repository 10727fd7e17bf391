"""The therapist's pages (Jinja2 templates); main.py puts them behind the login."""

from __future__ import annotations

import logging
from datetime import date

from fastapi import APIRouter, Request
from fastapi.responses import HTMLResponse, RedirectResponse
from fastapi.templating import Jinja2Templates

from server.api.schemas.children import MAX_AGE_YEARS
from server.deps import SettingsDep
from server.game.prompting.prompts import LANGUAGE_NAMES, PROMPT_LEVELS
from server.paths import WEB_DIR

logger = logging.getLogger(__name__)

router = APIRouter(include_in_schema=False)
templates = Jinja2Templates(directory=WEB_DIR / "templates")


@router.get("/")
def home() -> RedirectResponse:
    """Send a visitor to the dashboard."""
    return RedirectResponse("/dashboard")


@router.get("/dashboard", response_class=HTMLResponse)
def dashboard(request: Request, settings: SettingsDep) -> HTMLResponse:
    """The therapist's page."""
    context = {
        "allow_images": settings.allow_images,
        "robot_type": settings.robot.type,
        "camera": settings.camera.spec,
        "response_window_s": settings.response_window_s,
        "hold_s": settings.hold_s,
        "prompt_levels": PROMPT_LEVELS,
        "interface_language": settings.interface_language,
    }
    return templates.TemplateResponse(request, "dashboard.html", context)


@router.get("/children", response_class=HTMLResponse)
def children_page(request: Request, settings: SettingsDep) -> HTMLResponse:
    """The children's records: list, add, change a child's settings."""
    this_year = date.today().year
    context = {
        "response_window_s": settings.response_window_s,
        "hold_s": settings.hold_s,
        "languages": LANGUAGE_NAMES,
        # The years the server takes (server/api/schemas/children.py), not the browser's own.
        "birth_year_min": this_year - MAX_AGE_YEARS,
        "birth_year_max": this_year,
    }
    return templates.TemplateResponse(request, "children.html", context)
