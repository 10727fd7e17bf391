"""Therapist accounts, login sessions, API tokens and tablet pairings: who may act, and
with which password or token (hashed and checked here; stored by server/store/accounts.py)."""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace
from datetime import datetime, timedelta

from server.auth.passwords import (
    digest,
    hash_password,
    needs_rehash,
    new_secret,
    one_time_password,
    password_problem,
    verify_password,
)
from server.roles import ROLES
from server.store import accounts as rows
from server.store.engine import SessionFactory, StoreError
from server.store.models import Therapist, utcnow

logger = logging.getLogger(__name__)

API_TOKEN_PREFIX = "cpt_"
# A hash to verify against when the username is unknown, so a wrong name takes as long as a
# wrong password (no telling which usernames exist by timing).
_DUMMY_HASH = hash_password("not a password of anyone")
_LAST_ADMIN = "{} is the last admin: make another one first"


class AccountError(ValueError):
    """A refused account change (a taken username, a weak password); the message says why."""


@dataclass(frozen=True)
class Principal:
    """Who a request acts for.

    Attributes:
        therapist_id: the account.
        username: its login name.
        name: the name shown on records.
        via: "cookie" (a dashboard login) or "token" (an API token).
        must_change_password: the account still has a one-time password.
        renewed: a login whose lifetime this request extended (its cookie is sent again).
        role: "admin" or "therapist" (see :data:`server.store.models.ROLES`).
    """

    therapist_id: int
    username: str
    name: str
    via: str
    must_change_password: bool = False
    renewed: bool = False
    role: str = "therapist"

    @property
    def is_admin(self) -> bool:
        """Whether the account runs accounts, pairing and erasure, and sees every child."""
        return self.role == "admin"


@dataclass(frozen=True)
class AccountInfo:
    """An account as an admin lists it (never its password)."""

    id: int
    username: str
    name: str
    role: str
    active: bool
    last_login_at: datetime | None


@dataclass(frozen=True)
class TokenInfo:
    """An API token as listed (never the token itself)."""

    id: int
    name: str
    prefix: str
    created_at: datetime
    last_used_at: datetime | None
    revoked: bool


def _principal(row: Therapist, via: str) -> Principal:
    return Principal(row.id, row.username, row.name, via, row.must_change_password, role=row.role)


class AccountStore:
    """Accounts and credentials; thread-safe (each call opens its own database session).

    Passwords are hashed and checked here; the rows are server/store/accounts.py's.
    """

    def __init__(self, sessions: SessionFactory, *, login_ttl: timedelta) -> None:
        """Args:
        sessions: the store's session factory.
        login_ttl: how long a dashboard login lasts.
        """
        self._sessions = sessions
        self._ttl = login_ttl

    # ----- accounts -----

    def count(self) -> int:
        """How many accounts exist."""
        return rows.count_accounts(self._sessions)

    def one_time_pending(self) -> bool:
        """Whether an account still waits for its one-time password to be changed (the
        login page then speaks of it)."""
        return rows.one_time_passwords(self._sessions) > 0

    def create(
        self,
        username: str,
        password: str,
        *,
        name: str | None = None,
        one_time: bool = False,
        role: str = "therapist",
    ) -> Principal:
        """A new account.

        Args:
            username: its login name (letters, digits, ``.-_``; stored lower-case).
            password: its password (checked by :func:`password_problem` unless ``one_time``).
            name: the name shown on records (the username by default).
            one_time: the password must be changed at the first login.
            role: "therapist" (the default) or "admin".

        Raises:
            AccountError: a bad or taken username, a weak password or an unknown role.
        """
        username = _check_username(username)
        if not one_time and (problem := password_problem(password)):
            raise AccountError(problem)
        try:
            row = rows.insert_account(
                self._sessions,
                username=username,
                name=(name or username).strip()[:120],
                password_hash=hash_password(password),
                must_change_password=one_time,
                role=_check_role(role),
            )
        except rows.UsernameTaken:
            raise AccountError(f"the username {username!r} is taken") from None
        return _principal(row, "cli")

    def create_first(self) -> tuple[str, str] | None:
        """On a database with no account: an ``admin`` account with a one-time password.

        Returns:
            (username, password) to print once, or None when an account exists.
        """
        if self.count():
            return None
        password = one_time_password()
        self.create("admin", password, name="Administrator", one_time=True, role="admin")
        return "admin", password

    def authenticate(self, username: str, password: str) -> Principal | None:
        """The account when the password is right (and the account active), else None."""

        def check(stored: str | None) -> tuple[bool, str | None]:
            if stored is None:
                verify_password(_DUMMY_HASH, password)
                return False, None
            if not verify_password(stored, password):
                return False, None
            return True, hash_password(password) if needs_rehash(stored) else None

        row = rows.log_in(self._sessions, username, check)
        return None if row is None else _principal(row, "cookie")

    def set_password(self, therapist_id: int, password: str) -> str:
        """Give an account a new password (it is no longer one-time) and end its logins.

        Returns:
            The username.

        Raises:
            AccountError: a weak password; KeyError: no such account.
        """
        if problem := password_problem(password):
            raise AccountError(problem)
        return rows.set_password_hash(self._sessions, therapist_id, hash_password(password))

    def reset_password(self, username: str) -> str:
        """Give an account a new one-time password, end its logins and revoke its API
        tokens (a reset is for a password that may be known to someone else: what was made
        with it goes too).

        Returns:
            The password, to hand to its owner once.

        Raises:
            KeyError: no such account.
        """
        password = one_time_password()
        rows.reset_password_hash(self._sessions, username, hash_password(password))
        return password

    def set_active(self, username: str, active: bool) -> None:
        """Disable an account (its logins end, its tokens stop working, it cannot log in)
        or enable it again (with the same password; its tokens stay revoked).

        Raises:
            KeyError: no such account; AccountError: the last active admin disabled.
        """
        try:
            rows.set_active(self._sessions, username, active)
        except rows.LastAdmin as exc:
            raise AccountError(_LAST_ADMIN.format(exc.username)) from None

    def set_role(self, username: str, role: str) -> None:
        """Make an account an admin or a therapist (its open logins and sockets follow at
        their next check).

        Raises:
            KeyError: no such account; AccountError: an unknown role, or the last active
            admin made a therapist (nobody could run the accounts then).
        """
        try:
            rows.set_role(self._sessions, username, _check_role(role))
        except rows.LastAdmin as exc:
            raise AccountError(_LAST_ADMIN.format(exc.username)) from None

    def list_accounts(self) -> list[AccountInfo]:
        """Every account, by username."""
        return [
            AccountInfo(r.id, r.username, r.name, r.role, r.active, r.last_login_at)
            for r in rows.list_accounts(self._sessions)
        ]

    def find(self, username: str) -> Principal | None:
        """The account with this username, if any."""
        row = rows.find_account(self._sessions, username)
        return None if row is None else _principal(row, "cli")

    def credential_digests(self) -> list[str]:
        """The digests of every login and API token that may act now (for the stop's door,
        read once at start-up: server/auth/stop_pass.py)."""
        return rows.credential_digests(self._sessions)

    # ----- dashboard logins -----

    def open_login(self, therapist_id: int) -> str:
        """A new login session; returns the cookie value (only its digest is stored)."""
        secret = new_secret()
        now = utcnow()
        rows.open_login(
            self._sessions, therapist_id, digest(secret), now=now, expires_at=now + self._ttl
        )
        return secret

    def login_principal(self, secret: str) -> Principal | None:
        """The account a login cookie belongs to, when it has not expired.

        A login in use lives on: once less than half its lifetime is left, it is extended
        to a whole one again (one write per half lifetime, not one per request). A renewal
        the database refuses (locked, read-only) is logged and the login still answers.
        """
        hashed = digest(secret)
        now = utcnow()
        found = rows.login_of(self._sessions, hashed)
        if found is None or found[1] < now or not found[0].active:
            return None
        principal = _principal(found[0], "cookie")
        if found[1] - now >= self._ttl / 2:
            return principal
        try:
            rows.renew_login(self._sessions, hashed, now + self._ttl)
        except StoreError as exc:
            logger.warning("login of %s not renewed: %s", principal.username, exc)
            return principal
        return replace(principal, renewed=True)

    def close_login(self, secret: str) -> None:
        """End a login session (log out)."""
        rows.close_login(self._sessions, digest(secret))

    # ----- API tokens -----

    def create_token(self, therapist_id: int, name: str) -> tuple[int, str]:
        """A new API token for scripts.

        Returns:
            (its id, the token): the token is shown once and never stored.
        """
        secret = new_secret(API_TOKEN_PREFIX)
        token_id = rows.insert_token(
            self._sessions,
            therapist_id,
            name=name.strip()[:80] or "token",
            token_hash=digest(secret),
            prefix=secret[: len(API_TOKEN_PREFIX) + 6],
        )
        return token_id, secret

    def token_principal(self, secret: str) -> Principal | None:
        """The account an API token acts for, unless it was revoked."""
        therapist = rows.use_token(self._sessions, digest(secret))
        return None if therapist is None else _principal(therapist, "token")

    def tokens(self, therapist_id: int) -> list[TokenInfo]:
        """An account's tokens, newest first."""
        return [
            TokenInfo(
                r.id, r.name, r.prefix, r.created_at, r.last_used_at, r.revoked_at is not None
            )
            for r in rows.list_tokens(self._sessions, therapist_id)
        ]

    def revoke_token(self, therapist_id: int, token_id: int) -> None:
        """Revoke one of an account's tokens.

        Raises:
            KeyError: the account has no such token.
        """
        rows.revoke_token(self._sessions, therapist_id, token_id)

    # ----- tablet pairing -----

    def pairing_token(self, device: str = "default") -> str:
        """The pairing token of a robot's tablet, made on first use."""
        return rows.pairing_token(self._sessions, device, new_secret()[:32])

    def rotate_pairing(self, device: str = "default") -> str:
        """A new pairing token for a robot's tablet: the old one stops working."""
        token = new_secret()[:32]
        rows.rotate_pairing(self._sessions, device, token)
        return token


def _check_role(role: str) -> str:
    if role not in ROLES:
        raise AccountError(f"a role is one of {', '.join(ROLES)}, not {role!r}")
    return role


def _check_username(username: str) -> str:
    name = username.strip().lower()
    if not (2 <= len(name) <= 60) or not all(c.isalnum() or c in "._-" for c in name):
        raise AccountError("a username has 2 to 60 letters, digits, dots, dashes or underscores")
    return name
