"""The child's tablet page: shown to a paired tablet (or a logged-in therapist) only."""

from __future__ import annotations

import logging

from fastapi import APIRouter, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import HTMLResponse, RedirectResponse, Response

from server.api.guards.credentials import TABLET_COOKIE, principal_of, tablet_paired
from server.api.templating import render
from server.deps import ManagerDep, MaybeAccountsDep, PairingTokenDep, StopPassesDep

logger = logging.getLogger(__name__)

router = APIRouter(include_in_schema=False)
# A paired tablet stays paired for a year (until the token is rotated).
PAIRING_MAX_AGE_S = 365 * 24 * 3600


@router.get("/tablet", response_class=HTMLResponse, response_model=None)
async def tablet(
    request: Request,
    token: PairingTokenDep,
    manager: ManagerDep,
    accounts: MaybeAccountsDep,
    passes: StopPassesDep,
    robot: int = 0,
) -> Response:
    """The child's page (?robot=1 also shows the simulated robot).

    Opened once with ``?pair=TOKEN`` (the address the dashboard's account page shows, and
    the one a Pepper is told to show), it keeps the token in a cookie and drops it from the
    address.
    """
    if "pair" in request.query_params and tablet_paired(request, token):
        target = "/tablet?robot=1" if robot == 1 else "/tablet"
        response = RedirectResponse(target, status_code=303)
        response.set_cookie(
            TABLET_COOKIE,
            token,
            max_age=PAIRING_MAX_AGE_S,
            httponly=True,
            samesite="lax",
            secure=request.url.scheme == "https",
        )
        return response
    paired = tablet_paired(request, token)
    language = manager.default_language()
    if not paired and await run_in_threadpool(principal_of, request, accounts, passes) is None:
        unpaired = {"language": language}
        return render(request, "unpaired.html", unpaired, language=language, status_code=403)
    context = {"language": language, "show_robot": robot == 1}
    return render(request, "tablet.html", context, language=language)
