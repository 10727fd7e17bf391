"""Accounts, login sessions, API tokens and tablet pairings: the rows and their queries.

Takes the store's session factory and already hashed secrets (hashing and checking
passwords is server/auth's); gives the ORM rows (readable after their session closed) or
plain values. Each function is one transaction. Every function is blocking: call it from a
plain ``def`` route or a thread.
"""

from __future__ import annotations

from collections.abc import Callable
from datetime import datetime

from sqlalchemy import delete, func, select, update
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from server.store.engine import SessionFactory, add_row, all_rows, get_row
from server.store.models import ApiToken, DevicePairing, LoginSession, Therapist, utcnow

PasswordCheck = Callable[[str | None], tuple[bool, str | None]]
"""Given an account's stored password hash (None: no such active account), whether the
password given is right, and the new hash to store instead (None: keep it)."""


class UsernameTaken(Exception):
    """Another account has this username."""


class LastAdmin(Exception):
    """The change would leave no active admin.

    Attributes:
        username: the admin's username.
    """

    def __init__(self, username: str) -> None:
        super().__init__(f"{username} is the last admin")
        self.username = username


def count_accounts(sessions: SessionFactory) -> int:
    """How many accounts exist."""
    with sessions() as db:
        return int(db.scalar(select(func.count()).select_from(Therapist)) or 0)


def one_time_passwords(sessions: SessionFactory) -> int:
    """How many active accounts still have a one-time password to change."""
    with sessions() as db:
        found = db.scalar(
            select(func.count())
            .select_from(Therapist)
            .where(Therapist.must_change_password, Therapist.active)
        )
        return int(found or 0)


def insert_account(
    sessions: SessionFactory,
    *,
    username: str,
    name: str,
    password_hash: str,
    must_change_password: bool,
    role: str,
) -> Therapist:
    """Store a new account (the values checked already).

    Raises:
        UsernameTaken: the username is another account's.
    """
    row = Therapist(
        username=username,
        name=name,
        password_hash=password_hash,
        must_change_password=must_change_password,
        role=role,
    )
    try:
        return add_row(sessions, row)
    except IntegrityError:
        raise UsernameTaken(username) from None


def _by_username(db: Session, username: str) -> Therapist | None:
    return db.scalar(select(Therapist).where(Therapist.username == username.lower()))


def log_in(sessions: SessionFactory, username: str, check: PasswordCheck) -> Therapist | None:
    """The account when ``check`` finds the password right (and the account active), with
    its last login time set and its hash replaced when ``check`` gives a new one; else None.

    ``check`` is called once, inside the transaction, with None for an unknown or disabled
    account (so that it can take as long as for a known one).
    """
    with sessions.begin() as db:
        row = _by_username(db, username)
        active = row is not None and row.active
        right, new_hash = check(row.password_hash if row is not None and active else None)
        if row is None or not active or not right:
            return None
        if new_hash is not None:
            row.password_hash = new_hash
        row.last_login_at = utcnow()
        return row


def _end_logins(db: Session, therapist_id: int) -> None:
    db.execute(delete(LoginSession).where(LoginSession.therapist_id == therapist_id))


def _revoke_all(db: Session, therapist_id: int) -> None:
    """Revoke every token of an account still in use."""
    db.execute(
        update(ApiToken)
        .where(ApiToken.therapist_id == therapist_id, ApiToken.revoked_at.is_(None))
        .values(revoked_at=utcnow())
    )


def set_password_hash(sessions: SessionFactory, therapist_id: int, password_hash: str) -> str:
    """Give an account a new password (no longer one-time) and end its logins.

    Returns:
        The username.

    Raises:
        KeyError: no such account.
    """
    with sessions.begin() as db:
        row = get_row(db, Therapist, therapist_id)
        row.password_hash = password_hash
        row.must_change_password = False
        _end_logins(db, therapist_id)
        return row.username


def reset_password_hash(sessions: SessionFactory, username: str, password_hash: str) -> None:
    """Give an account a one-time password, end its logins and revoke its API tokens.

    Raises:
        KeyError: no such account.
    """
    with sessions.begin() as db:
        row = _by_username(db, username)
        if row is None:
            raise KeyError(username)
        row.password_hash = password_hash
        row.must_change_password = True
        _end_logins(db, row.id)
        _revoke_all(db, row.id)


def _admins(db: Session) -> int:
    query = select(func.count()).where(Therapist.role == "admin", Therapist.active)
    return int(db.scalar(query) or 0)


def set_active(sessions: SessionFactory, username: str, active: bool) -> None:
    """Disable an account (its logins end, its tokens are revoked) or enable it again.

    Raises:
        KeyError: no such account.
        LastAdmin: the last active admin disabled.
    """
    with sessions.begin() as db:
        row = _by_username(db, username)
        if row is None:
            raise KeyError(username)
        if not active and row.active and row.role == "admin" and _admins(db) <= 1:
            raise LastAdmin(row.username)
        row.active = active
        if not active:
            _end_logins(db, row.id)
            _revoke_all(db, row.id)


def set_role(sessions: SessionFactory, username: str, role: str) -> None:
    """Give an account a role (checked already).

    Raises:
        KeyError: no such account.
        LastAdmin: the last active admin made something else.
    """
    with sessions.begin() as db:
        row = _by_username(db, username)
        if row is None:
            raise KeyError(username)
        if row.role == "admin" and role != "admin" and _admins(db) <= 1:
            raise LastAdmin(row.username)
        row.role = role


def list_accounts(sessions: SessionFactory) -> list[Therapist]:
    """Every account, by username."""
    return all_rows(sessions, select(Therapist).order_by(Therapist.username))


def find_account(sessions: SessionFactory, username: str) -> Therapist | None:
    """The account with this username (any case), if any."""
    with sessions() as db:
        return _by_username(db, username)


def credential_digests(sessions: SessionFactory) -> list[str]:
    """The digests of every login and API token of an active account (tokens not revoked)."""
    with sessions() as db:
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


def open_login(
    sessions: SessionFactory,
    therapist_id: int,
    token_hash: str,
    *,
    now: datetime,
    expires_at: datetime,
) -> None:
    """Store a new login session, dropping the expired ones (at ``now``) in the same
    transaction: no separate sweeper to run."""
    with sessions.begin() as db:
        db.execute(delete(LoginSession).where(LoginSession.expires_at < now))
        db.add(
            LoginSession(therapist_id=therapist_id, token_hash=token_hash, expires_at=expires_at)
        )


def login_of(sessions: SessionFactory, token_hash: str) -> tuple[Therapist, datetime] | None:
    """The account a login session belongs to and when the login expires, if it exists."""
    with sessions() as db:
        row = db.execute(
            select(Therapist, LoginSession.expires_at)
            .join(LoginSession, LoginSession.therapist_id == Therapist.id)
            .where(LoginSession.token_hash == token_hash)
        ).first()
        return None if row is None else (row[0], row[1])


def renew_login(sessions: SessionFactory, token_hash: str, expires_at: datetime) -> None:
    """Extend a login session.

    Raises:
        StoreError: the database refused (locked, read-only).
    """
    with sessions.begin() as db:
        db.execute(
            update(LoginSession)
            .where(LoginSession.token_hash == token_hash)
            .values(expires_at=expires_at)
        )


def close_login(sessions: SessionFactory, token_hash: str) -> None:
    """End a login session."""
    with sessions.begin() as db:
        db.execute(delete(LoginSession).where(LoginSession.token_hash == token_hash))


def insert_token(
    sessions: SessionFactory, therapist_id: int, *, name: str, token_hash: str, prefix: str
) -> int:
    """Store a new API token; returns its id."""
    row = ApiToken(therapist_id=therapist_id, name=name, token_hash=token_hash, prefix=prefix)
    return add_row(sessions, row).id


def use_token(sessions: SessionFactory, token_hash: str) -> Therapist | None:
    """The account an API token acts for, its use noted; None when unknown, revoked or
    the account disabled."""
    with sessions.begin() as db:
        found = db.execute(
            select(Therapist, ApiToken)
            .join(ApiToken, ApiToken.therapist_id == Therapist.id)
            .where(ApiToken.token_hash == token_hash)
        ).first()
        if found is None:
            return None
        therapist, token = found
        if token.revoked_at is not None or not therapist.active:
            return None
        token.last_used_at = utcnow()
        return therapist


def list_tokens(sessions: SessionFactory, therapist_id: int) -> list[ApiToken]:
    """An account's tokens, newest first."""
    with sessions() as db:
        return list(
            db.scalars(
                select(ApiToken)
                .where(ApiToken.therapist_id == therapist_id)
                .order_by(ApiToken.id.desc())
            )
        )


def revoke_token(sessions: SessionFactory, therapist_id: int, token_id: int) -> None:
    """Revoke one of an account's tokens (again: nothing changes).

    Raises:
        KeyError: the account has no such token.
    """
    with sessions.begin() as db:
        row = db.get(ApiToken, token_id)
        if row is None or row.therapist_id != therapist_id:
            raise KeyError(token_id)
        if row.revoked_at is None:
            row.revoked_at = utcnow()


def pairing_token(sessions: SessionFactory, device: str, fresh: str) -> str:
    """A device's pairing token; ``fresh`` is stored as its token when it has none yet."""
    with sessions.begin() as db:
        row = db.scalar(select(DevicePairing).where(DevicePairing.name == device))
        if row is None:
            row = DevicePairing(name=device, token=fresh)
            db.add(row)
        return row.token


def rotate_pairing(sessions: SessionFactory, device: str, token: str) -> None:
    """Make ``token`` a device's pairing token: the old one stops working."""
    with sessions.begin() as db:
        row = db.scalar(select(DevicePairing).where(DevicePairing.name == device))
        if row is None:
            db.add(DevicePairing(name=device, token=token))
        else:
            row.token, row.created_at = token, utcnow()
