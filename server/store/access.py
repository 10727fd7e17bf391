"""Who sees which child: the owner, the therapists it is shared with, and every admin.

A *viewer* is a therapist's account id, or None for an admin (who sees everything). A
session is seen with its child; a session with no child record (a named child, the demo) is
seen by the therapist who ran it, and a session nobody ran (the demo) by everyone. Every
function is blocking: call it from a plain ``def`` route or a thread.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime

from sqlalchemy import ColumnElement, and_, delete, exists, or_, select, true
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session, aliased, sessionmaker

from server.store.models import Child, ChildGrant, SessionRow, Therapist

Viewer = int | None


@dataclass(frozen=True)
class Grant:
    """A therapist a child is shared with.

    Attributes:
        therapist_id: their account.
        username: their login name.
        name: the name shown on records.
        created_at: when the child was shared with them.
    """

    therapist_id: int
    username: str
    name: str
    created_at: datetime


def sees_child(viewer: Viewer, child: type[Child] = Child) -> ColumnElement[bool]:
    """A filter on :class:`Child` rows (or an alias of them): those ``viewer`` sees."""
    if viewer is None:
        return true()
    shared = exists().where(ChildGrant.child_id == child.id, ChildGrant.therapist_id == viewer)
    return or_(child.owner_id == viewer, shared)


def sees_session(viewer: Viewer) -> ColumnElement[bool]:
    """A filter on :class:`SessionRow` rows: those ``viewer`` sees."""
    if viewer is None:
        return true()
    # An alias: the query filtered may join Child itself, and would swallow a plain one.
    child = aliased(Child)
    seen = select(child.id).where(child.id == SessionRow.child_id, sees_child(viewer, child))
    child_seen = seen.correlate(SessionRow).exists()
    nobodys = and_(SessionRow.child_id.is_(None), SessionRow.therapist_id.is_(None))
    return or_(SessionRow.therapist_id == viewer, child_seen, nobodys)


def can_see_child(sessions: sessionmaker[Session], viewer: Viewer, child_id: int) -> bool:
    """Whether the child exists and ``viewer`` sees it."""
    with sessions() as db:
        found = db.scalar(select(Child.id).where(Child.id == child_id, sees_child(viewer)))
        return found is not None


def can_see_session_of(
    sessions: sessionmaker[Session],
    viewer: Viewer,
    *,
    child_id: int | None,
    therapist_id: int | None,
) -> bool:
    """Whether ``viewer`` sees a session with this child and therapist (a live one: its row
    may not be written yet)."""
    if viewer is None or therapist_id == viewer:
        return True
    if child_id is None:
        return therapist_id is None
    return can_see_child(sessions, viewer, child_id)


def stored_session_owner(
    sessions: sessionmaker[Session], session_id: str
) -> tuple[int | None, int | None] | None:
    """(child id, therapist id) of a stored session, or None when there is no such row."""
    with sessions() as db:
        row = db.execute(
            select(SessionRow.child_id, SessionRow.therapist_id).where(SessionRow.id == session_id)
        ).first()
        return None if row is None else (row[0], row[1])


def visible_child_ids(sessions: sessionmaker[Session], viewer: Viewer) -> set[int] | None:
    """Every child ``viewer`` sees (None: every child, an admin)."""
    if viewer is None:
        return None
    with sessions() as db:
        return set(db.scalars(select(Child.id).where(sees_child(viewer))))


def grants(sessions: sessionmaker[Session], child_id: int) -> list[Grant]:
    """The therapists a child is shared with, by username."""
    with sessions() as db:
        rows = db.execute(
            select(Therapist, ChildGrant.created_at)
            .join(ChildGrant, ChildGrant.therapist_id == Therapist.id)
            .where(ChildGrant.child_id == child_id)
            .order_by(Therapist.username)
        )
        return [Grant(t.id, t.username, t.name, at) for t, at in rows]


def may_share(sessions: sessionmaker[Session], viewer: Viewer, child_id: int) -> bool:
    """Whether ``viewer`` may share the child or stop sharing it: its owner, or an admin."""
    if viewer is None:
        return True
    with sessions() as db:
        owner = db.scalar(select(Child.owner_id).where(Child.id == child_id))
        return owner == viewer


def share(sessions: sessionmaker[Session], child_id: int, username: str, *, by: int) -> Grant:
    """Share a child with an account (again: nothing changes).

    Raises:
        KeyError: no such account.
    """
    with sessions.begin() as db:
        who = db.scalar(select(Therapist).where(Therapist.username == username.strip().lower()))
        if who is None:
            raise KeyError(username)
        found = db.get(ChildGrant, (child_id, who.id))
        if found is None:
            found = ChildGrant(child_id=child_id, therapist_id=who.id, granted_by=by)
            db.add(found)
            try:
                db.flush()
            except IntegrityError:  # the child went meanwhile
                raise KeyError(child_id) from None
        return Grant(who.id, who.username, who.name, found.created_at)


def unshare(sessions: sessionmaker[Session], child_id: int, therapist_id: int) -> bool:
    """Stop sharing a child with an account; False when it was not shared with them."""
    with sessions.begin() as db:
        gone = db.execute(
            delete(ChildGrant).where(
                ChildGrant.child_id == child_id, ChildGrant.therapist_id == therapist_id
            )
        )
        return bool(getattr(gone, "rowcount", 0))
