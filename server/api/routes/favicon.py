"""The site's icon at /favicon.ico, where browsers ask for it on every page (public, like
the login page it appears on); the pages link the same SVG from /static."""

from __future__ import annotations

import logging

from fastapi import APIRouter
from fastapi.responses import FileResponse

from server.paths import WEB_DIR

logger = logging.getLogger(__name__)

router = APIRouter(include_in_schema=False)
ICON = WEB_DIR / "static" / "favicon.svg"


@router.get("/favicon.ico")
def favicon() -> FileResponse:
    """The icon (an SVG: every browser the pages support reads it)."""
    return FileResponse(
        ICON, media_type="image/svg+xml", headers={"Cache-Control": "max-age=86400"}
    )
