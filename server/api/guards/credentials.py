"""FastAPI dependencies that let a request through only with the right credential.

A therapist is a dashboard login (the ``comptine_session`` cookie) or an API token
(``Authorization: Bearer cpt_...``). A request without one is refused: a 401 for the API, a
redirect to the login page for a page. The tablet presents its pairing token.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import logging
import secrets
from typing import Annotated

from fastapi import Depends, HTTPException
from fastapi.security import APIKeyCookie, HTTPAuthorizationCredentials, HTTPBearer
from starlette.requests import HTTPConnection, Request
from starlette.responses import Response

from server.auth.accounts import AccountStore, Principal
from server.auth.origin import from_own_page
from server.auth.renewal import RENEWED_COOKIE
from server.auth.stop_pass import STOP_COOKIE, StopPasses
from server.config import Settings
from server.deps import MaybeAccountsDep, SettingsDep, StopPassesDep

logger = logging.getLogger(__name__)

SESSION_COOKIE = "comptine_session"
TABLET_COOKIE = "comptine_tablet"
# How long the stop's door waits for the database about a credential it has never seen.
STOP_LOOKUP_S = 2.0
# The stop's own threads for a credential it has to look up: never queued behind the shared
# pool (a slow database holding every thread of it would make the stop wait its turn).
_STOP_LOOKUPS = concurrent.futures.ThreadPoolExecutor(2, "stop-lookup")
# Paths an account with a one-time password may still use: to change it, or to leave.
PASSWORD_CHANGE_PATHS = frozenset(
    {"/account/password", "/api/auth/password", "/api/auth/me", "/logout"}
)

bearer_scheme = HTTPBearer(
    auto_error=False,
    scheme_name="APIToken",
    description="An API token, for scripts: create one on the dashboard's account page, "
    "with POST /api/auth/tokens, or with `comptine users token USERNAME`. Send it as "
    "`Authorization: Bearer cpt_...`.",
)
cookie_scheme = APIKeyCookie(
    name=SESSION_COOKIE,
    auto_error=False,
    scheme_name="DashboardLogin",
    description="The dashboard's login cookie, set by the login page (POST /login).",
)


class LoginRequired(Exception):
    """No valid credential: answered 401 on the API, a redirect to /login on a page."""

    def __init__(self, message: str, *, path: str) -> None:
        super().__init__(message)
        self.message = message
        self.path = path


class PasswordChangeRequired(Exception):
    """The account still has its one-time password: only changing it is allowed."""


def principal_of(
    conn: HTTPConnection, accounts: AccountStore | None, passes: StopPasses
) -> Principal | None:
    """The therapist a request or socket handshake acts for, from its token or cookie.

    Blocking (a database read): call it from a thread.
    """
    if accounts is None:
        return None
    secret = _credential(conn)
    if secret is None:
        return None
    kind, value = secret
    principal = (
        accounts.token_principal(value) if kind == "token" else accounts.login_principal(value)
    )
    if principal is not None:
        passes.remember(value)  # it may stop the robot from now on
    return principal


def _credential(conn: HTTPConnection) -> tuple[str, str] | None:
    """("token", an API token) or ("cookie", a login cookie), as the request presents it."""
    header = conn.headers.get("authorization", "")
    scheme, _, token = header.partition(" ")
    if scheme.lower() == "bearer" and token.strip():
        return "token", token.strip()
    cookie = conn.cookies.get(SESSION_COOKIE)
    return ("cookie", cookie) if cookie else None


async def _presented(
    token: Annotated[HTTPAuthorizationCredentials | None, Depends(bearer_scheme)],
    cookie: Annotated[str | None, Depends(cookie_scheme)],
) -> None:
    """The two credentials a request may present, declared for the OpenAPI page; the guards
    read them from the request itself (:func:`_credential`). Async: the stop's door waits
    for no thread."""
    del token, cookie


Presented = Annotated[None, Depends(_presented)]


async def require_stopper(
    request: Request, passes: StopPassesDep, accounts: MaybeAccountsDep, _: Presented
) -> None:
    """The emergency stop's door: any credential that was valid, decided in memory on the
    loop (no thread, no database: see server/auth/stop_pass.py).

    A credential this server has not seen yet (made by another server on the database) is
    looked up on the stop's own threads (never behind the shared pool), within
    :data:`STOP_LOOKUP_S`.

    Raises:
        LoginRequired: nothing that ever let a therapist in.
    """
    secret = _credential(request)
    if secret is not None and passes.knows(secret[1]):
        return
    stop_pass = request.cookies.get(STOP_COOKIE)
    if stop_pass and passes.valid_pass(stop_pass):
        return
    if secret is not None:
        try:
            loop = asyncio.get_running_loop()
            lookup = loop.run_in_executor(_STOP_LOOKUPS, principal_of, request, accounts, passes)
            if await asyncio.wait_for(lookup, STOP_LOOKUP_S) is not None:
                return
        except Exception as exc:  # the database is locked or failing: the door says no
            logger.warning("emergency stop: credential lookup failed: %s", exc)
    raise LoginRequired("log in first, or send an API token", path=request.url.path)


def require_therapist(
    request: Request,
    accounts: MaybeAccountsDep,
    passes: StopPassesDep,
    settings: SettingsDep,
    _: Presented,
) -> Principal:
    """The therapist the request acts for (a plain def: FastAPI runs the read in a thread).

    A login this request renewed gets its cookie again, with a whole lifetime, on the
    answer (server/auth/renewal.py).

    Raises:
        LoginRequired: no valid token or login cookie.
        PasswordChangeRequired: the account must change its one-time password first.
    """
    principal = principal_of(request, accounts, passes)
    if principal is None:
        raise LoginRequired("log in first, or send an API token", path=request.url.path)
    if principal.must_change_password and request.url.path not in PASSWORD_CHANGE_PATHS:
        raise PasswordChangeRequired()
    request.state.principal = principal
    if principal.renewed and principal.via == "cookie":
        holder = Response()
        give_login_cookie(request, settings, request.cookies[SESSION_COOKIE], holder)
        setattr(request.state, RENEWED_COOKIE, holder.headers["set-cookie"])
    return principal


def secure_cookies(request: Request, settings: Settings) -> bool:
    """Whether this server's cookies carry the Secure flag (always, or over HTTPS)."""
    mode = settings.secure_cookies
    return mode == "always" or (mode == "auto" and request.url.scheme == "https")


def give_login_cookie(
    request: Request, settings: Settings, secret: str, response: Response
) -> None:
    """Set the dashboard's login cookie on ``response``, for the login's whole lifetime."""
    response.set_cookie(
        SESSION_COOKIE,
        secret,
        max_age=int(settings.login_hours * 3600),
        httponly=True,
        samesite="strict",
        secure=secure_cookies(request, settings),
    )


TherapistDep = Annotated[Principal, Depends(require_therapist)]


def tablet_paired(conn: HTTPConnection, pairing_token: str) -> bool:
    """Whether the page or socket presents this server's tablet pairing token."""
    expected = pairing_token
    given = conn.query_params.get("pair") or conn.cookies.get(TABLET_COOKIE) or ""
    return bool(expected) and secrets.compare_digest(given.encode(), expected.encode())


def same_origin(conn: HTTPConnection, public_base_url: str | None) -> bool:
    """A browser's socket handshake comes from a page of this server (scripts send no Origin).

    Cookies ride along with a WebSocket handshake from any site: this refuses a page on
    another site (or another port of this host) opening a socket with the therapist's login
    or the tablet's pairing cookie.
    """
    return from_own_page(conn.url.scheme, conn.headers, public_base_url)


def forbid(message: str) -> HTTPException:
    """A 403 with a reason."""
    return HTTPException(403, message)
