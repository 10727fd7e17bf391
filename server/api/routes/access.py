"""Logging in and out, the account page, API tokens and the tablet's pairing link."""

from __future__ import annotations

import logging
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Form, HTTPException, Request
from fastapi.responses import HTMLResponse, RedirectResponse, Response

from server.api.guards.access import AdminDep
from server.api.guards.credentials import (
    SESSION_COOKIE,
    TherapistDep,
    give_login_cookie,
    require_therapist,
    secure_cookies,
)
from server.api.guards.socket_logins import SocketRecheckDep
from server.api.params import Id
from server.api.schemas.access import (
    QR_PATH,
    Me,
    Pairing,
    PasswordChange,
    ReasonWords,
    TokenCreate,
    TokenCreated,
)
from server.api.templating import render
from server.auth.accounts import AccountError, AccountStore, Principal, TokenInfo
from server.auth.pairing_qr import qr_svg
from server.auth.stop_pass import PASS_DAYS, STOP_COOKIE, STOP_COOKIE_PATH
from server.auth.tablet_address import tablet_address
from server.config import Settings
from server.deps import (
    AccountsDep,
    LoginGateDep,
    MaybeAccountsDep,
    PageLanguageDep,
    PairingTokenDep,
    ServicesDep,
    SettingsDep,
    StopPassesDep,
    ThrottleDep,
)
from server.i18n.catalogue import N_
from server.i18n.catalogue import translate as _t

logger = logging.getLogger(__name__)


router = APIRouter(tags=["access"])
# Everything but the login form itself needs a therapist.
protected = APIRouter(tags=["access"], dependencies=[Depends(require_therapist)])


def _safe_next(target: str) -> str:
    """Only a path on this server: never an open redirect to another site."""
    if not target.startswith("/") or target.startswith("//") or "\\" in target:
        return "/dashboard"
    return target


def _client_key(request: Request) -> str:
    return f"ip:{request.client.host if request.client else 'unknown'}"


# ----- the login page (public) -----


@router.get("/login", response_class=HTMLResponse, include_in_schema=False)
def login_page(
    request: Request,
    settings: SettingsDep,
    accounts: MaybeAccountsDep,
    language: PageLanguageDep,
    next: str = "/dashboard",
    error: str = "",
) -> HTMLResponse:
    """The login form."""
    hints = _login_hints(settings, accounts)
    context = {"next": _safe_next(next), "error": error[:200], **hints}
    return render(request, "login.html", context, language=language)


def _login_hints(settings: Settings, accounts: AccountStore | None) -> dict[str, bool]:
    """Whether the form speaks of the first run's one-time password (blocking: a read): only
    while one waits to be changed, and never when the first account's password was set in
    the settings (COMPTINE_ADMIN_PASSWORD: none was printed)."""
    pending = accounts is not None and accounts.one_time_pending()
    return {"one_time_hint": settings.admin_password is None and pending}


@router.post("/login", include_in_schema=False, response_model=None)
def login(
    request: Request,
    logins: LoginsDep,
    gate: LoginGateDep,
    throttle: ThrottleDep,
    username: Annotated[str, Form(max_length=60)],
    password: Annotated[str, Form(max_length=200)],
    language: PageLanguageDep,
    next: Annotated[str, Form()] = "/dashboard",
) -> Response:
    """Check the password, then set the login cookie and go on to ``next``."""
    address, account = _client_key(request), username.strip().lower()
    # Locked per address, and per address and account: a stranger's failures never lock the
    # account's owner out from another address (server/auth/login_gate.py bounds the rest).
    keys = (f"pair:{address}:{account}", address)
    target = _safe_next(next)
    with gate.attempt(address, account) as admitted:
        if not admitted:
            return _too_many(
                request,
                target,
                1.0,
                _t(language, "Another login is being checked: try again."),
                language,
            )
        wait = throttle.retry_after(*keys)
        if wait > 0:
            message = _t(language, "Too many failed logins: try again in {s} s.", s=int(wait) + 1)
            return _too_many(request, target, wait, message, language)
        principal = gate.check(logins.accounts.authenticate, username, password)
        if principal is None:
            throttle.failed(*keys)
            logger.info("failed login for %r from %s", username, address)
            # The username stays typed: only the password was wrong (or the name).
            context = {
                "next": target,
                "error": _t(language, "Wrong username or password."),
                "username": username,
                **_login_hints(logins.settings, logins.accounts),
            }
            return render(request, "login.html", context, language=language, status_code=401)
    throttle.succeeded(*keys)
    if principal.must_change_password:
        target = "/account/password"
    response = RedirectResponse(target, status_code=303)
    logins.open(request, principal.therapist_id, response)
    logger.info("%s logged in", principal.username)
    return response


def _too_many(request: Request, target: str, wait: float, message: str, language: str) -> Response:
    context = {"next": target, "error": message}
    refused = render(request, "login.html", context, language=language, status_code=429)
    refused.headers["Retry-After"] = str(int(wait) + 1)
    return refused


class Logins:
    """Opening a login: the accounts, the stop's passes, and the cookies' settings."""

    def __init__(self, accounts: AccountsDep, passes: StopPassesDep, settings: SettingsDep) -> None:
        self.accounts, self.passes, self.settings = accounts, passes, settings

    def open(self, request: Request, therapist_id: int, response: Response) -> None:
        """Open a login for ``therapist_id`` and give this browser its cookie (blocking)."""
        secret = self.accounts.open_login(therapist_id)
        self.passes.remember(secret)
        give_login_cookie(request, self.settings, secret, response)
        # The stop outlives the login: this page may still stop the robot once it has ended.
        response.set_cookie(
            STOP_COOKIE,
            self.passes.issue(therapist_id),
            max_age=PASS_DAYS * 86400,
            path=STOP_COOKIE_PATH,
            httponly=True,
            samesite="strict",
            secure=secure_cookies(request, self.settings),
        )


LoginsDep = Annotated[Logins, Depends()]


# ----- pages of a logged-in therapist -----


@protected.post("/logout", include_in_schema=False)
def logout(request: Request, accounts: AccountsDep, recheck: SocketRecheckDep) -> RedirectResponse:
    """End this login and go back to the login page."""
    secret = request.cookies.get(SESSION_COOKIE)
    if secret:
        accounts.close_login(secret)
        recheck.soon()
    response = RedirectResponse("/login", status_code=303)
    response.delete_cookie(SESSION_COOKIE, httponly=True, samesite="strict")
    return response


@protected.get("/account", response_class=HTMLResponse, include_in_schema=False)
def account_page(
    request: Request,
    me: TherapistDep,
    settings: SettingsDep,
    token: PairingTokenDep,
    language: PageLanguageDep,
) -> HTMLResponse:
    """The account page: password, API tokens, the tablet's pairing link."""
    context = {"me": me, "pairing": _pairing(settings, token)}
    return render(request, "account.html", context, language=language)


@protected.get("/account/password", response_class=HTMLResponse, include_in_schema=False)
def password_page(request: Request, me: TherapistDep, language: PageLanguageDep) -> HTMLResponse:
    """The form to choose a new password (required after a one-time password)."""
    context = {"me": me, "error": "", "invalid": ()}
    return render(request, "password.html", context, language=language)


# The form's fields, as the page names them: an error says which of them to fix. The
# refusals are English (the API's answer); the form shows them in the page's language.
CURRENT, NEW, REPEAT = "current_password", "new_password", "repeat_password"
MISMATCH = N_(
    "“New password” and “New password again” do not match: type the same new password in both."
)


@protected.post("/account/password", include_in_schema=False, response_model=None)
def change_password_form(
    request: Request,
    me: TherapistDep,
    logins: LoginsDep,
    current_password: Annotated[str, Form(max_length=200)],
    new_password: Annotated[str, Form(max_length=200)],
    repeat_password: Annotated[str, Form(max_length=200)],
    language: PageLanguageDep,
) -> Response:
    """Change the password from the form and go on to the dashboard: every other login of
    the account ends, this browser gets a new one (no second login with what was just
    typed). The page's script checks the match first and sends the form itself, so a
    refusal keeps what was typed; the passwords are never written back into the page."""
    if new_password != repeat_password:
        refused: tuple[str, tuple[str, ...]] | None = (MISMATCH, (NEW, REPEAT))
    else:
        refused = _change_password(logins.accounts, me, current_password, new_password)
    if refused:
        context = {"me": me, "error": _t(language, refused[0]), "invalid": refused[1]}
        return render(request, "password.html", context, language=language, status_code=422)
    response = RedirectResponse("/dashboard", status_code=303)
    logins.open(request, me.therapist_id, response)
    return response


def _change_password(
    accounts: AccountStore, me: Principal, current: str, new: str
) -> tuple[str, tuple[str, ...]] | None:
    """Why the change was refused and the fields to fix, or None once it is done (every
    login of the account ends)."""
    if accounts.authenticate(me.username, current) is None:
        return N_("The current password is wrong."), (CURRENT,)
    if current == new:
        return N_("Choose a password different from the current one."), (NEW, REPEAT)
    try:
        accounts.set_password(me.therapist_id, new)
    except AccountError as exc:
        return f"{str(exc).capitalize()}.", (NEW, REPEAT)
    logger.info("%s changed their password", me.username)
    return None


# ----- the API -----


@protected.get("/api/auth/me", response_model=Me)
def me(principal: TherapistDep) -> Me:
    """Who the request acts for."""
    return Me.model_validate(principal)


@protected.post("/api/auth/password", status_code=204, responses={422: {"description": "Refused"}})
def change_password(body: PasswordChange, principal: TherapistDep, accounts: AccountsDep) -> None:
    """Change the account's password (its dashboard logins end; tokens stay)."""
    refused = _change_password(accounts, principal, body.current_password, body.new_password)
    if refused:
        raise HTTPException(422, refused[0])


# The store's own listing is the answer: a token's first characters, never the token.
@protected.get("/api/auth/tokens", response_model=list[TokenInfo])
def list_tokens(principal: TherapistDep, accounts: AccountsDep) -> list[Any]:
    """The account's API tokens (never the tokens themselves)."""
    return accounts.tokens(principal.therapist_id)


@protected.post(
    "/api/auth/tokens",
    status_code=201,
    response_model=TokenCreated,
    responses={403: {"description": "Sent with an API token: only a login makes tokens"}},
)
def create_token(
    body: TokenCreate, principal: TherapistDep, accounts: AccountsDep, passes: StopPassesDep
) -> Any:
    """Make an API token for a script; it is shown in this answer only. Only a logged-in
    therapist makes tokens: a token cannot make more of itself (403)."""
    if principal.via == "token":
        raise HTTPException(403, "an API token cannot make tokens: log in on the dashboard")
    token_id, secret = accounts.create_token(principal.therapist_id, body.name)
    passes.remember(secret)  # it may stop the robot at once, database or not
    logger.info("%s created API token %d (%s)", principal.username, token_id, body.name)
    return TokenCreated(id=token_id, name=body.name, token=secret)


@protected.delete("/api/auth/tokens/{token_id}", status_code=204)
def revoke_token(
    token_id: Id, principal: TherapistDep, accounts: AccountsDep, recheck: SocketRecheckDep
) -> None:
    """Revoke one of the account's tokens: it stops working at once."""
    try:
        accounts.revoke_token(principal.therapist_id, token_id)
    except KeyError:
        raise HTTPException(404, f"you have no token {token_id}") from None
    recheck.soon()


@protected.get("/api/auth/pairing", response_model=Pairing)
def pairing(settings: SettingsDep, token: PairingTokenDep) -> Pairing:
    """The tablet page's address with this server's pairing token, and whether a tablet can
    reach it (not when the server listens on loopback only: ``reason`` says what to do)."""
    return _pairing(settings, token)


@protected.get(
    QR_PATH,
    response_class=Response,
    responses={200: {"content": {"image/svg+xml": {}}, "description": "A QR code (SVG)"}},
)
def pairing_qr(settings: SettingsDep, token: PairingTokenDep) -> Response:
    """The tablet page's address as a QR code, to scan with the tablet. It holds the
    pairing secret: never stored by a cache (no-store)."""
    svg = qr_svg(_pairing(settings, token).tablet_url, title="The tablet's pairing address")
    return Response(svg, media_type="image/svg+xml", headers={"Cache-Control": "no-store"})


@protected.post(
    "/api/auth/pairing",
    response_model=Pairing,
    responses={403: {"description": "Only an admin makes a new pairing"}},
)
def rotate_pairing(
    principal: AdminDep,
    accounts: AccountsDep,
    services: ServicesDep,
    recheck: SocketRecheckDep,
) -> Pairing:
    """Make a new pairing token: tablets paired before must open the new address (an
    admin only, 403 otherwise)."""
    # The wiring holds the token the tablet's page and socket are checked against.
    services.pairing_token = accounts.rotate_pairing()
    logger.info("%s made a new tablet pairing token", principal.username)
    recheck.soon()  # the tablets paired with the old token
    return _pairing(services.settings, services.pairing_token)


def _pairing(settings: Settings, token: str) -> Pairing:
    """The pairing address a tablet can reach (a LAN address when the server listens on every
    interface), with this server's pairing token."""
    address = tablet_address(settings)
    return Pairing(
        tablet_url=f"{address.base_url}/tablet?pair={token}",
        reachable_from_tablet=address.reachable,
        source=address.source,
        reason=address.reason,
        reason_words=None
        if address.words is None
        else ReasonWords(text=address.words[0], values=address.words[1]),
    )


router.include_router(protected)
