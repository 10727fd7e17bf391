"""Children's records: create (with a pseudonymous code), list, get and update.

Erasure is not here: deleting a child deletes its whole history, a step with its own
confirmation (see the reports' routes). Every function is blocking: call it from a plain
``def`` route or a thread, never on the event loop.
"""

from __future__ import annotations

import logging
import secrets
from dataclasses import dataclass, fields
from datetime import datetime
from typing import Any

from sqlalchemy import func, select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session, sessionmaker

from server.store.access import Viewer, sees_child
from server.store.criteria import CriterionSetting, change_criterion, current_versions
from server.store.engine import get_row
from server.store.models import Child, SessionRow

logger = logging.getLogger(__name__)

# No 0/O or 1/I: a code is read aloud and copied by hand onto paper data sheets.
CODE_ALPHABET = "23456789ABCDEFGHJKLMNPQRSTUVWXYZ"
CODE_LENGTH = 4
# Collisions are rare (32**4 codes); a few retries, then a longer code, never a loop.
CODE_TRIES = 8

# The fields a request may set, besides the code.
EDITABLE = (
    "display_name",
    "birth_year",
    "notes",
    "preferred_language",
    "response_window_s",
    "hold_s",
    "session_minutes",
)


class DuplicateCode(Exception):
    """Another child already has this code (HTTP 409).

    Attributes:
        code: the code asked for.
    """

    def __init__(self, code: str) -> None:
        super().__init__(f"a child with code {code!r} already exists")
        self.code = code


@dataclass(frozen=True)
class ChildRecord:
    """A child as the API and the pages show it.

    Attributes:
        id: the record's id.
        code: the pseudonymous code written on records.
        display_name: the name the robot uses.
        birth_year: year of birth, if known.
        notes: the therapist's notes.
        preferred_language: what the robot speaks to this child (the rhyme's when None).
        response_window_s: this child's response window (the server's when None).
        hold_s: how long this child must hold a pose (the server's when None).
        session_minutes: how long this child's planned sessions last at most (10 when None).
        created_at: when the record was made.
        session_count: stored sessions filed under this child.
        last_session_at: when the latest of them was created, if any.
        owner_id: the therapist who added the child (None: shared by admins only).
        mastery_criterion: the version of the mastery criterion chosen last (None: never
            chosen, the default holds; server/reports/mastery.py).

    The API answers with it as it is (server/api/routes/children.py).
    """

    id: int
    code: str
    display_name: str
    birth_year: int | None
    notes: str
    preferred_language: str | None
    response_window_s: float | None
    hold_s: float | None
    created_at: datetime
    session_minutes: int | None = None
    session_count: int = 0
    last_session_at: datetime | None = None
    owner_id: int | None = None
    mastery_criterion: str | None = None


def new_code() -> str:
    """A random code like ``C-7K2Q`` (not yet checked for uniqueness)."""
    return "C-" + "".join(secrets.choice(CODE_ALPHABET) for _ in range(CODE_LENGTH))


# What a record reads from other rows; its other fields are the child's, name for name.
_COUNTED = frozenset({"session_count", "last_session_at", "mastery_criterion"})


def _record(
    child: Child, count: int = 0, last: datetime | None = None, criterion: str | None = None
) -> ChildRecord:
    same = {f.name: getattr(child, f.name) for f in fields(ChildRecord) if f.name not in _COUNTED}
    return ChildRecord(
        session_count=count, last_session_at=last, mastery_criterion=criterion, **same
    )


def _code_taken(db: Session, code: str, *, besides: int | None = None) -> bool:
    query = select(Child.id).where(Child.code == code)
    if besides is not None:
        query = query.where(Child.id != besides)
    return db.scalar(query) is not None


def _free_code(db: Session) -> str:
    for _ in range(CODE_TRIES):
        code = new_code()
        if not _code_taken(db, code):
            return code
    return new_code() + "".join(secrets.choice(CODE_ALPHABET) for _ in range(CODE_LENGTH))


def create_child(
    sessions: sessionmaker[Session], values: dict[str, Any], *, owner_id: int | None = None
) -> ChildRecord:
    """Store a new child.

    Args:
        sessions: the store's session factory.
        values: ``code`` (generated when missing or None) and any of :data:`EDITABLE`;
            ``display_name`` is required.
        owner_id: the therapist who adds the child (they see it; see server/store/access.py).

    Returns:
        The stored child.

    Raises:
        DuplicateCode: the code is taken.
    """
    fields = {name: values[name] for name in EDITABLE if values.get(name) is not None}
    fields.setdefault("notes", "")
    code = values.get("code")
    try:
        with sessions.begin() as db:
            if code is None:
                code = _free_code(db)
            elif _code_taken(db, code):
                raise DuplicateCode(code)
            child = Child(code=code, owner_id=owner_id, **fields)
            db.add(child)
            db.flush()
            record = _record(child)
    except IntegrityError:
        # Another request took the code between the check and the insert.
        raise DuplicateCode(str(code)) from None
    logger.info("child %s created (%s)", record.id, record.code)
    return record


def _counts(db: Session, child_ids: list[int]) -> dict[int, tuple[int, datetime | None]]:
    if not child_ids:
        return {}
    rows = db.execute(
        select(SessionRow.child_id, func.count(), func.max(SessionRow.created_at))
        .where(SessionRow.child_id.in_(child_ids))
        .group_by(SessionRow.child_id)
    )
    out: dict[int, tuple[int, datetime | None]] = {}
    for child_id, count, last in rows:
        if child_id is not None:
            out[child_id] = (int(count), last)
    return out


def list_children(sessions: sessionmaker[Session], viewer: Viewer = None) -> list[ChildRecord]:
    """Every child ``viewer`` sees (all by default), by display name then code, with their
    session counts."""
    query = select(Child).where(sees_child(viewer)).order_by(Child.display_name, Child.code)
    with sessions() as db:
        children = list(db.scalars(query))
        counts = _counts(db, [c.id for c in children])
        criteria = current_versions(db, [c.id for c in children])
        return [_record(c, *counts.get(c.id, (0, None)), criteria.get(c.id)) for c in children]


def get_child(sessions: sessionmaker[Session], child_id: int) -> ChildRecord:
    """One child.

    Raises:
        KeyError: no such child.
    """
    with sessions() as db:
        child = get_row(db, Child, child_id)
        counted = _counts(db, [child_id]).get(child_id, (0, None))
        return _record(child, *counted, current_versions(db, [child_id]).get(child_id))


def child_exists(sessions: sessionmaker[Session], child_id: int) -> bool:
    """Whether the child's record exists."""
    with sessions() as db:
        return db.get(Child, child_id) is not None


def child_name(sessions: sessionmaker[Session], child_id: int) -> str | None:
    """The child's display name (what the robot calls them), None when unknown."""
    with sessions() as db:
        child = db.get(Child, child_id)
        return child.display_name if child is not None else None


def update_child(
    sessions: sessionmaker[Session],
    child_id: int,
    changes: dict[str, Any],
    *,
    criterion: CriterionSetting | None = None,
    by: str = "",
) -> ChildRecord:
    """Change some of a child's fields (a None clears an optional one).

    Args:
        sessions: the store's session factory.
        child_id: the child.
        changes: ``code`` and any of :data:`EDITABLE`; fields left out are kept.
        criterion: the mastery criterion from now on (None: unchanged), kept with its date
            in the criterion's history (server/store/criteria.py), in the same transaction.
        by: who makes the change (the therapist's name, kept with a change of criterion).

    Returns:
        The child as stored now.

    Raises:
        KeyError: no such child.
        DuplicateCode: the new code is another child's.
    """
    try:
        with sessions.begin() as db:
            child = get_row(db, Child, child_id)
            code = changes.get("code")
            if code is not None and code != child.code:
                if _code_taken(db, code, besides=child_id):
                    raise DuplicateCode(code)
                child.code = code
            for name in EDITABLE:
                if name in changes:
                    setattr(child, name, changes[name])
            if criterion is not None:
                change_criterion(db, child_id, criterion, by=by)
            db.flush()
    except IntegrityError:
        raise DuplicateCode(str(changes.get("code"))) from None
    logger.info("child %s updated: %s", child_id, ", ".join(sorted(changes)) or "nothing")
    return get_child(sessions, child_id)
