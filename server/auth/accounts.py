"""Therapist accounts, login sessions, API tokens and tablet pairings in the database."""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace
from datetime import datetime, timedelta

from sqlalchemy import delete, func, select, update
from sqlalchemy.exc import IntegrityError, SQLAlchemyError
from sqlalchemy.orm import Session, sessionmaker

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
from server.store.models import ApiToken, DevicePairing, LoginSession, Therapist, utcnow

logger = logging.getLogger(__name__)

API_TOKEN_PREFIX = "cpt_"
# A hash to verify against when the username is unknown, so a wrong name takes as long as a
# wrong password (no telling which usernames exist by timing).
_DUMMY_HASH = hash_password("not a password of anyone")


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
    """Accounts and credentials; thread-safe (each call opens its own database session)."""

    def __init__(self, sessions: sessionmaker[Session], *, login_ttl: timedelta) -> None:
        """Args:
        sessions: the store's session factory.
        login_ttl: how long a dashboard login lasts.
        """
        self._sessions = sessions
        self._ttl = login_ttl

    # ----- accounts -----

    def count(self) -> int:
        """How many accounts exist."""
        with self._sessions() as db:
            return int(db.scalar(select(func.count()).select_from(Therapist)) or 0)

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
        row = Therapist(
            username=username,
            name=(name or username).strip()[:120],
            password_hash=hash_password(password),
            must_change_password=one_time,
            role=_check_role(role),
        )
        try:
            with self._sessions.begin() as db:
                db.add(row)
                db.flush()
                return _principal(row, "cli")
        except IntegrityError:
            raise AccountError(f"the username {username!r} is taken") from None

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
        with self._sessions.begin() as db:
            row = db.scalar(select(Therapist).where(Therapist.username == username.lower()))
            if row is None or not row.active:
                verify_password(_DUMMY_HASH, password)
                return None
            if not verify_password(row.password_hash, password):
                return None
            if needs_rehash(row.password_hash):
                row.password_hash = hash_password(password)
            row.last_login_at = utcnow()
            return _principal(row, "cookie")

    def set_password(self, therapist_id: int, password: str) -> str:
        """Give an account a new password (it is no longer one-time) and end its logins.

        Returns:
            The username.

        Raises:
            AccountError: a weak password; KeyError: no such account.
        """
        if problem := password_problem(password):
            raise AccountError(problem)
        with self._sessions.begin() as db:
            row = db.get(Therapist, therapist_id)
            if row is None:
                raise KeyError(therapist_id)
            row.password_hash = hash_password(password)
            row.must_change_password = False
            db.execute(delete(LoginSession).where(LoginSession.therapist_id == therapist_id))
            return row.username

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
        with self._sessions.begin() as db:
            row = db.scalar(select(Therapist).where(Therapist.username == username.lower()))
            if row is None:
                raise KeyError(username)
            row.password_hash = hash_password(password)
            row.must_change_password = True
            db.execute(delete(LoginSession).where(LoginSession.therapist_id == row.id))
            _revoke_all(db, row.id)
        return password

    def set_active(self, username: str, active: bool) -> None:
        """Disable an account (its logins end, its tokens stop working, it cannot log in)
        or enable it again (with the same password; its tokens stay revoked).

        Raises:
            KeyError: no such account; AccountError: the last active admin disabled.
        """
        with self._sessions.begin() as db:
            row = db.scalar(select(Therapist).where(Therapist.username == username.lower()))
            if row is None:
                raise KeyError(username)
            if not active and row.active and row.role == "admin" and self._admins(db) <= 1:
                raise AccountError(f"{row.username} is the last admin: make another one first")
            row.active = active
            if not active:
                db.execute(delete(LoginSession).where(LoginSession.therapist_id == row.id))
                _revoke_all(db, row.id)

    def set_role(self, username: str, role: str) -> None:
        """Make an account an admin or a therapist (its open logins and sockets follow at
        their next check).

        Raises:
            KeyError: no such account; AccountError: an unknown role, or the last active
            admin made a therapist (nobody could run the accounts then).
        """
        role = _check_role(role)
        with self._sessions.begin() as db:
            row = db.scalar(select(Therapist).where(Therapist.username == username.lower()))
            if row is None:
                raise KeyError(username)
            if row.role == "admin" and role != "admin" and self._admins(db) <= 1:
                raise AccountError(f"{row.username} is the last admin: make another one first")
            row.role = role

    @staticmethod
    def _admins(db: Session) -> int:
        query = select(func.count()).where(Therapist.role == "admin", Therapist.active)
        return int(db.scalar(query) or 0)

    def list_accounts(self) -> list[AccountInfo]:
        """Every account, by username."""
        with self._sessions() as db:
            rows = db.scalars(select(Therapist).order_by(Therapist.username))
            return [
                AccountInfo(r.id, r.username, r.name, r.role, r.active, r.last_login_at)
                for r in rows
            ]

    def find(self, username: str) -> Principal | None:
        """The account with this username, if any."""
        with self._sessions() as db:
            row = db.scalar(select(Therapist).where(Therapist.username == username.lower()))
            return None if row is None else _principal(row, "cli")

    def credential_digests(self) -> list[str]:
        """The digests of every login and API token that may act now (for the stop's door,
        read once at start-up: server/auth/stop_pass.py)."""
        with self._sessions() as db:
            logins = db.scalars(
                select(LoginSession.token_hash)
                .join(Therapist, LoginSession.therapist_id == Therapist.id)
                .where(Therapist.active)
            )
            tokens = db.scalars(
                select(ApiToken.token_hash)
                .join(Therapist, ApiToken.therapist_id == Therapist.id)
                .where(Therapist.active, ApiToken.revoked_at.is_(None))
            )
            return [*logins, *tokens]

    # ----- dashboard logins -----

    def open_login(self, therapist_id: int) -> str:
        """A new login session; returns the cookie value (only its digest is stored)."""
        secret = new_secret()
        now = utcnow()
        with self._sessions.begin() as db:
            # Expired logins go as new ones come: no separate sweeper to run.
            db.execute(delete(LoginSession).where(LoginSession.expires_at < now))
            db.add(
                LoginSession(
                    therapist_id=therapist_id, token_hash=digest(secret), expires_at=now + self._ttl
                )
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
        with self._sessions() as db:
            row = db.execute(
                select(Therapist, LoginSession.expires_at)
                .join(LoginSession, LoginSession.therapist_id == Therapist.id)
                .where(LoginSession.token_hash == hashed)
            ).first()
            if row is None or row[1] < now or not row[0].active:
                return None
            principal = _principal(row[0], "cookie")
            if row[1] - now >= self._ttl / 2:
                return principal
        try:
            with self._sessions.begin() as db:
                db.execute(
                    update(LoginSession)
                    .where(LoginSession.token_hash == hashed)
                    .values(expires_at=now + self._ttl)
                )
        except SQLAlchemyError as exc:
            logger.warning("login of %s not renewed: %s", principal.username, exc)
            return principal
        return replace(principal, renewed=True)

    def close_login(self, secret: str) -> None:
        """End a login session (log out)."""
        with self._sessions.begin() as db:
            db.execute(delete(LoginSession).where(LoginSession.token_hash == digest(secret)))

    # ----- API tokens -----

    def create_token(self, therapist_id: int, name: str) -> tuple[int, str]:
        """A new API token for scripts.

        Returns:
            (its id, the token): the token is shown once and never stored.
        """
        secret = new_secret(API_TOKEN_PREFIX)
        row = ApiToken(
            therapist_id=therapist_id,
            name=name.strip()[:80] or "token",
            token_hash=digest(secret),
            prefix=secret[: len(API_TOKEN_PREFIX) + 6],
        )
        with self._sessions.begin() as db:
            db.add(row)
            db.flush()
            return row.id, secret

    def token_principal(self, secret: str) -> Principal | None:
        """The account an API token acts for, unless it was revoked."""
        with self._sessions.begin() as db:
            found = db.execute(
                select(Therapist, ApiToken)
                .join(ApiToken, ApiToken.therapist_id == Therapist.id)
                .where(ApiToken.token_hash == digest(secret))
            ).first()
            if found is None:
                return None
            therapist, token = found
            if token.revoked_at is not None or not therapist.active:
                return None
            token.last_used_at = utcnow()
            return _principal(therapist, "token")

    def tokens(self, therapist_id: int) -> list[TokenInfo]:
        """An account's tokens, newest first."""
        with self._sessions() as db:
            rows = db.scalars(
                select(ApiToken)
                .where(ApiToken.therapist_id == therapist_id)
                .order_by(ApiToken.id.desc())
            )
            return [
                TokenInfo(
                    r.id, r.name, r.prefix, r.created_at, r.last_used_at, r.revoked_at is not None
                )
                for r in rows
            ]

    def revoke_token(self, therapist_id: int, token_id: int) -> None:
        """Revoke one of an account's tokens.

        Raises:
            KeyError: the account has no such token.
        """
        with self._sessions.begin() as db:
            row = db.get(ApiToken, token_id)
            if row is None or row.therapist_id != therapist_id:
                raise KeyError(token_id)
            if row.revoked_at is None:
                row.revoked_at = utcnow()

    # ----- tablet pairing -----

    def pairing_token(self, device: str = "default") -> str:
        """The pairing token of a robot's tablet, made on first use."""
        with self._sessions.begin() as db:
            row = db.scalar(select(DevicePairing).where(DevicePairing.name == device))
            if row is None:
                row = DevicePairing(name=device, token=new_secret()[:32])
                db.add(row)
            return row.token

    def rotate_pairing(self, device: str = "default") -> str:
        """A new pairing token for a robot's tablet: the old one stops working."""
        with self._sessions.begin() as db:
            row = db.scalar(select(DevicePairing).where(DevicePairing.name == device))
            token = new_secret()[:32]
            if row is None:
                db.add(DevicePairing(name=device, token=token))
            else:
                row.token, row.created_at = token, utcnow()
            return token


def _revoke_all(db: Session, therapist_id: int) -> None:
    """Revoke every token of an account still in use."""
    db.execute(
        update(ApiToken)
        .where(ApiToken.therapist_id == therapist_id, ApiToken.revoked_at.is_(None))
        .values(revoked_at=utcnow())
    )


def _check_role(role: str) -> str:
    if role not in ROLES:
        raise AccountError(f"a role is one of {', '.join(ROLES)}, not {role!r}")
    return role


def _check_username(username: str) -> str:
    name = username.strip().lower()
    if not (2 <= len(name) <= 60) or not all(c.isalnum() or c in "._-" for c in name):
        raise AccountError("a username has 2 to 60 letters, digits, dots, dashes or underscores")
    return name
