"""Sessions: create, list, read, the therapist's commands, and the trial records."""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Callable
from typing import Any, TypeVar

from fastapi import APIRouter
from pydantic import ValidationError

from server.api.actions import run_action
from server.api.creating import check_child_classifier, create_or_refuse
from server.api.guards.access import sees_child, sees_settings
from server.api.guards.credentials import TherapistDep
from server.api.refusal import Refusal
from server.api.schemas.sessions import Override, SessionCreate, UndoOverride
from server.api.stamp import StampDep
from server.auth.accounts import Principal
from server.config import Settings
from server.deps import (
    ClassifiersDep,
    LibraryDep,
    ManagerDep,
    MaybeStoreDep,
    SessionDep,
    SettingsDep,
    TrialsDep,
)
from server.game.session.engine import GameSession, InvalidAction, SessionSettings
from server.game.trials.records import TrialRecord
from server.i18n.catalogue import N_
from server.library.loading import RhymeLibrary
from server.pages.hub import private_view
from server.reports.start_points import proposed_start_points
from server.snapshot import Snapshot
from server.store import Store
from server.store.children import ChildRecord, get_child

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api/sessions", tags=["sessions"])
Route = TypeVar("Route", bound=Callable[..., Any])
# Every route is async: sessions live on the event loop, and a thread-pool route would read or
# change them from another thread while the loop runs them.
CONFLICT: dict[int | str, dict[str, Any]] = {
    409: {"description": "The action makes no sense in the session's state"}
}
CREATE_ERRORS: dict[int | str, dict[str, Any]] = {
    409: {
        "description": "The child was erased meanwhile, or the child's classifier cannot "
        "recognise a pose the rhyme asks for"
    },
    503: {"description": "The database did not record the session: try again"},
}


def _child(body: SessionCreate, store: Store | None, me: Principal) -> ChildRecord | None:
    """The child the request names, if it names one (blocking: run it in a thread).

    Raises:
        HTTPException: 422 when there is no such child, or not one ``me`` sees.
    """
    if body.child_id is None:
        return None
    try:
        if store is None or not sees_child(store, me, body.child_id):
            raise KeyError(body.child_id)
        return get_child(store.sessions, body.child_id)
    except KeyError:
        raise Refusal(
            422, N_("child_id: no child {child_id} (see GET /api/children)"), child_id=body.child_id
        ) from None


def _child_values(child: ChildRecord | None) -> dict[str, Any]:
    """A child's own settings: the defaults under the request's explicit values."""
    if child is None:
        return {}
    values: dict[str, Any] = {
        "child_name": child.display_name,
        "language": child.preferred_language,
        "response_window_s": child.response_window_s,
        "hold_s": child.hold_s,
    }
    return {name: value for name, value in values.items() if value is not None}


def _settings(
    body: SessionCreate, library: RhymeLibrary, defaults: Settings, child: ChildRecord | None = None
) -> SessionSettings:
    """The request over the child's settings over the server's defaults, checked against
    the library (422 if not)."""
    if body.rhyme_id not in library.rhymes:
        known = ", ".join(sorted(library.rhymes)) or "none"
        refused = any(body.rhyme_id in e.path.parts for e in library.errors)
        why = "was refused (see GET /api/rhymes/errors)" if refused else "is unknown"
        raise Refusal(
            422,
            N_("rhyme {rhyme_id} {why}; playable: {poses}"),
            rhyme_id=repr(body.rhyme_id),
            why=why,
            poses=known,
        )
    values: dict[str, Any] = {
        "response_window_s": defaults.response_window_s,
        "hold_s": defaults.hold_s,
        "confidence_threshold": defaults.confidence_threshold,
    }
    if defaults.between_lines_s is not None:
        values["between_lines_s"] = defaults.between_lines_s
    if defaults.praise_s is not None:
        values["praise_s"] = defaults.praise_s
    values.update(_child_values(child))
    values.update(body.model_dump(exclude_none=True))
    try:
        settings = SessionSettings.model_validate(values)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        raise Refusal(422, N_("{where}: {msg}"), where=where, msg=first["msg"]) from None
    if settings.plan is not None:
        try:
            settings.plan.check_against(library.rhyme(settings.rhyme_id))
        except ValueError as exc:
            raise Refusal(422, N_("plan: {msg}"), msg=str(exc)) from None
    return settings


async def _act(
    session: GameSession, action: str, stamp: int | None, body: dict[str, Any] | None = None
) -> Any:
    try:
        await run_action(session, action, body or {}, stamp)
    except InvalidAction as exc:
        raise Refusal.of(409, exc) from None
    return session.snapshot()


@router.post("", status_code=201, response_model=Snapshot, responses=CREATE_ERRORS)
async def create_session(
    body: SessionCreate,
    store: MaybeStoreDep,
    library: LibraryDep,
    defaults: SettingsDep,
    classifiers: ClassifiersDep,
    manager: ManagerDep,
    me: TherapistDep,
) -> Any:
    """Create a session for a child and a rhyme (start it with POST .../start)."""
    # The child's row is read off the loop: this route is async (sessions live on the loop).
    child = await asyncio.to_thread(_child, body, store, me)
    settings = _settings(body, library, defaults, child)
    if body.start_points is None and child is not None and store is not None:
        # Where each gesture starts, faded from the child's history (a database read).
        gestures = [line.pose for line in library.rhyme(settings.rhyme_id).lines]
        proposed = await asyncio.to_thread(
            proposed_start_points, store.sessions, child.id, gestures, settings.prompt_rungs
        )
        settings = settings.model_copy(update={"start_points": proposed})
    check_child_classifier(classifiers, library, settings)
    mine = settings.model_copy(update={"therapist_id": me.therapist_id})
    # The session's row is written on the store's writer thread; the child may be erased
    # between the check above and that write (409 then).
    session = await create_or_refuse(manager, mine)
    return session.snapshot()


@router.get("", response_model=list[Snapshot])
async def list_sessions(manager: ManagerDep, store: MaybeStoreDep, me: TherapistDep) -> Any:
    """List the sessions of this server run you see, oldest first."""
    live = manager.list()
    # Who sees what is read off the loop (a database read), the snapshots on it.
    seen = await asyncio.to_thread(lambda: [sees_settings(store, me, s.settings) for s in live])
    return [s.snapshot() for s, shown in zip(live, seen, strict=True) if shown]


@router.get("/{session_id}", response_model=Snapshot)
async def get_session(session: SessionDep) -> Any:
    """Get one session's current state."""
    return session.snapshot()


@router.get("/{session_id}/trials", response_model=list[TrialRecord])
def list_trials(session: SessionDep, trials: TrialsDep) -> list[TrialRecord]:
    """List a session's trial records, in order."""
    # A plain def: the store reads the database, so FastAPI runs this in its threadpool.
    return trials.list(session.session_id)


def _action_route(action: str) -> Callable[[Route], Route]:
    """The route ``POST /api/sessions/{id}/<action>``: answers the session's new state, or 409."""
    return router.post(f"/{{session_id}}/{action}", response_model=Snapshot, responses=CONFLICT)


@_action_route("start")
async def start(session: SessionDep, manager: ManagerDep, stamp: StampDep) -> Any:
    """Start playing (the robot greets the child); a session only saying its goodbye after
    its last line is ended first."""
    try:
        await manager.start(session, stamp=stamp)
    except InvalidAction as exc:
        raise Refusal.of(409, exc) from None
    return session.snapshot()


@_action_route("pause")
async def pause(session: SessionDep, store: MaybeStoreDep, me: TherapistDep) -> Any:
    """Pause: the robot stops and rests. Anyone may pause any session (a stop only makes
    things safer); a session you do not see answers without its child."""
    return await _safe_act(session, "pause", store, me, None)


# The actions that take nothing but the session: one route each, named after its action.
PLAIN_ACTIONS = {
    "resume": "Resume a paused session at the current line.",
    "repeat": "Play the current line again from its first demonstration.",
    "skip": "Record the current line as skipped and go to the next.",
    "previous": "Go back one line.",
}


def _add_plain_action(action: str, doc: str) -> None:
    async def route(session: SessionDep, stamp: StampDep) -> Any:
        return await _act(session, action, stamp)

    route.__name__ = route.__qualname__ = action
    route.__doc__ = doc
    _action_route(action)(route)


for _name, _doc in PLAIN_ACTIONS.items():
    _add_plain_action(_name, _doc)


@_action_route("override")
async def override(session: SessionDep, body: Override, me: TherapistDep, stamp: StampDep) -> Any:
    """Give your verdict on a trial, in your name: name it with ``trial`` (the state's
    ``trial_index``, or a record's ``index``). The trial in progress ends with it; a recorded
    one has its verdict changed and the game goes on untouched. Every change is kept."""
    return await _act(session, "override", stamp, {**body.model_dump(), "by": me.name})


@_action_route("undo-override")
async def undo_override(
    session: SessionDep, body: UndoOverride, me: TherapistDep, stamp: StampDep
) -> Any:
    """Undo the last change of a trial's verdict (kept as a change too); a verdict that
    ended the trial in progress leaves it skipped (not scored)."""
    return await _act(session, "undo-override", stamp, {**body.model_dump(), "by": me.name})


@_action_route("stop")
async def stop(session: SessionDep, store: MaybeStoreDep, me: TherapistDep, stamp: StampDep) -> Any:
    """End the session. Anyone may stop any session; a session you do not see answers
    without its child."""
    return await _safe_act(session, "stop", store, me, stamp)


async def _safe_act(
    session: GameSession, action: str, store: Store | None, me: Principal, stamp: int | None
) -> Any:
    """A stop anyone may give: done first, then answered as the account may see it."""
    snapshot = await _act(session, action, stamp)
    if await asyncio.to_thread(sees_settings, store, me, session.settings):
        return snapshot
    return private_view("state", snapshot.payload())
