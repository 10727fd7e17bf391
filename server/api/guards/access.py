"""FastAPI dependencies that apply the roles (server/roles.py) to requests.

One check sits on every protected router: a child or a session named in the path must be
one the account sees, else the answer is the 404 of a child or session that does not exist
(a therapist learns nothing of the children of others, not even that they exist). Pausing
and stopping a session are let through for anyone: a stop only makes things safer. Routes
that take a child in their body, or list things, filter with :func:`viewer_of`.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, HTTPException
from starlette.requests import Request

from server.api.guards.credentials import TherapistDep
from server.api.params import MAX_ID
from server.auth.accounts import Principal
from server.deps import ManagerDep, MaybeStoreDep
from server.game.manager import SessionManager
from server.game.session.settings import SessionSettings
from server.store import Store
from server.store.access import (
    Viewer,
    can_see_child,
    can_see_session_of,
    stored_session_owner,
)

# What anyone with a credential may do to a session they do not see.
SAFE_SESSION_ACTIONS = frozenset({"pause", "stop"})


def viewer_of(principal: Principal) -> Viewer:
    """The viewer :mod:`server.store.access` filters with (None: an admin sees everything)."""
    return None if principal.is_admin else principal.therapist_id


def require_admin(me: TherapistDep) -> Principal:
    """The account, when it is an admin.

    Raises:
        HTTPException: 403 for a therapist.
    """
    if not me.is_admin:
        raise HTTPException(403, "only an admin may do this: ask one of your admins")
    return me


AdminDep = Annotated[Principal, Depends(require_admin)]


def sees_child(store: Store | None, me: Principal, child_id: int) -> bool:
    """Whether ``me`` sees the child (blocking: a database read unless an admin)."""
    viewer = viewer_of(me)
    if viewer is None:
        return True
    return store is not None and can_see_child(store.sessions, viewer, child_id)


def sees_settings(store: Store | None, me: Principal, settings: SessionSettings) -> bool:
    """Whether ``me`` sees a live session with these settings (blocking)."""
    viewer = viewer_of(me)
    if viewer is None:
        return True
    if store is None:  # no database, no records: nothing to keep apart
        return True
    return can_see_session_of(
        store.sessions, viewer, child_id=settings.child_id, therapist_id=settings.therapist_id
    )


def release_refusal(manager: SessionManager, store: Store | None, me: Principal) -> str:
    """Why ``me`` may not release the emergency stop ("" when they may; blocking).

    A stop anyone may press; the release is for whoever sees the session it paused (its
    therapist, one it is shared with, an admin): they are the ones who know the child is safe.
    """
    playing = manager.active
    if playing is None or sees_settings(store, me, playing.settings):
        return ""
    return (
        "release refused: the session the stop paused is not one of yours; its therapist or "
        "an admin releases it"
    )


def check_camera(manager: SessionManager, store: Store | None, me: Principal) -> None:
    """What the camera sees is the child of the session playing: only for an account that
    sees that session (blocking).

    Raises:
        HTTPException: 403 while a session of a child not shared with ``me`` is live.
    """
    playing = manager.current()
    if playing is None or playing.status == "ended":
        return
    if not sees_settings(store, me, playing.settings):
        raise HTTPException(
            403, "the session playing is not one of yours: the camera is its child's"
        )


def sees_session(
    manager: SessionManager, store: Store | None, me: Principal, session_id: str
) -> bool | None:
    """Whether ``me`` sees the session, live or stored; None when there is no such session
    (the route answers its own 404). Blocking."""
    try:
        live = manager.get(session_id)
    except KeyError:
        live = None
    if live is not None:
        return sees_settings(store, me, live.settings)
    viewer = viewer_of(me)
    if viewer is None:
        return True
    if store is None:
        return None
    owner = stored_session_owner(store.sessions, session_id)
    if owner is None:
        return None
    child_id, therapist_id = owner
    return can_see_session_of(store.sessions, viewer, child_id=child_id, therapist_id=therapist_id)


def check_path_access(
    request: Request, manager: ManagerDep, store: MaybeStoreDep, me: TherapistDep
) -> None:
    """A child or session in the path must be one ``me`` sees (a plain def: it may read
    the database, so FastAPI runs it in its threadpool).

    Raises:
        HTTPException: 404, as for a child or session that does not exist.
    """
    params = request.path_params
    child_id = params.get("child_id")
    # An id out of range is the route's 422 (its parameters are checked after this).
    asked = str(child_id)
    seen = not asked.isdigit() or int(asked) > MAX_ID or sees_child(store, me, int(asked))
    if child_id is not None and not seen:
        raise HTTPException(404, f"no child {child_id}")
    session_id = params.get("session_id")
    if isinstance(session_id, str):
        action = request.url.path.rstrip("/").rsplit("/", 1)[-1]
        live_control = request.url.path.startswith("/api/sessions/")
        if live_control and action in SAFE_SESSION_ACTIONS and request.method == "POST":
            return
        if sees_session(manager, store, me, session_id) is False:
            raise HTTPException(404, f"no session {session_id!r}")
