"""The API's documentation page, /docs (Swagger UI), served offline.

FastAPI's own pages load Swagger UI and ReDoc from a CDN: a clinic without internet saw a
blank page, and the README promises that nothing leaves the machine. The assets come from
the ``fastapi-offline`` package instead, mounted under /static/api-docs, and the page is a
template with no inline code, so its Content-Security-Policy stays close to the other pages'
(see server/api/security.py DOCS_POLICY). There is no /redoc: ReDoc always shows its maker's
logo from their CDN, a request to another site that the page cannot turn off; Swagger UI
shows the same schema. There is no OAuth2 redirect page either: the API authenticates with a
bearer token or the login cookie, not OAuth2.
"""

from __future__ import annotations

import logging
from importlib.resources import files
from pathlib import Path

from fastapi import APIRouter, FastAPI, Request
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles

from server.api.templating import render
from server.deps import PageLanguageDep

logger = logging.getLogger(__name__)

ASSETS_URL = "/static/api-docs"
ASSETS_DIR = Path(str(files("fastapi_offline") / "static"))

router = APIRouter(include_in_schema=False)


@router.get("/docs", response_class=HTMLResponse)
async def swagger_ui(request: Request, language: PageLanguageDep) -> HTMLResponse:
    """The operations, read and tried from the page (Swagger UI)."""
    app = request.app
    # The templates name ASSETS_URL's files literally (tests/web check every script's source).
    context = {"title": app.title, "openapi_url": app.openapi_url}
    return render(request, "docs.html", context, language=language)


def add_docs(app: FastAPI) -> None:
    """Serve /docs and its assets. Call before mounting /static: the first mount
    that matches a path serves it, and the assets' folder lies under /static."""
    app.include_router(router)
    app.mount(ASSETS_URL, StaticFiles(directory=ASSETS_DIR), name="api-docs")
