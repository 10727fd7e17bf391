"""The therapist's pages (Jinja2 templates); main.py puts them behind the login."""

from __future__ import annotations

import logging
from datetime import date

from fastapi import APIRouter, Request
from fastapi.responses import HTMLResponse, RedirectResponse

from server.api.schemas.children import MAX_AGE_YEARS
from server.api.templating import render
from server.deps import PageLanguageDep, SettingsDep
from server.game.prompting.prompts import LANGUAGE_NAMES, PROMPT_LEVELS

logger = logging.getLogger(__name__)

router = APIRouter(include_in_schema=False)


@router.get("/")
def home() -> RedirectResponse:
    """Send a visitor to the dashboard."""
    return RedirectResponse("/dashboard")


@router.get("/dashboard", response_class=HTMLResponse)
def dashboard(request: Request, settings: SettingsDep, language: PageLanguageDep) -> HTMLResponse:
    """The therapist's page."""
    context = {
        "allow_images": settings.allow_images,
        "robot_type": settings.robot.type,
        "camera": settings.camera.spec,
        "response_window_s": settings.response_window_s,
        "hold_s": settings.hold_s,
        "prompt_levels": PROMPT_LEVELS,
        "interface_language": language,
    }
    return render(request, "dashboard.html", context, language=language)


@router.get("/children", response_class=HTMLResponse)
def children_page(
    request: Request, settings: SettingsDep, language: PageLanguageDep
) -> HTMLResponse:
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
    return render(request, "children.html", context, language=language)
