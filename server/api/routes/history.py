"""Stored sessions: list them, read one with its trials, resume an interrupted one, correct
a trial's verdict, read and write the therapist's note on one (each edit kept).

Listing and reading are plain ``def`` routes (the database, in FastAPI's threadpool).
Resuming creates a live session, so it is ``async`` and reads the database in a thread.
"""

from __future__ import annotations

import asyncio
import logging
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Annotated, Any, Literal

from fastapi import APIRouter, HTTPException, Path, Query, Response
from pydantic import ValidationError

from server.api.creating import check_child_classifier, create_or_refuse
from server.api.guards.access import viewer_of
from server.api.guards.credentials import TherapistDep
from server.api.params import MAX_ID, Offset
from server.api.refusal import Refusal
from server.api.schemas.notes import NoteIn, NoteOut, NoteVersionOut
from server.api.schemas.sessions import Correction
from server.api.stamp import StampDep
from server.deps import ClassifiersDep, DbDep, LibraryDep, ManagerDep, StoreDep
from server.game.manager import AlreadyResumed
from server.game.session.ending import correct_lines
from server.game.session.settings import InvalidAction, SessionSettings
from server.game.session.state import Resume
from server.game.trials.records import TrialRecord
from server.i18n.catalogue import N_
from server.snapshot import Snapshot
from server.store import Store
from server.store.history import StoredSession, StoredSessionDetail, get_stored, list_stored
from server.store.session_notes import NoteVersion, read_note, write_note
from server.store.trials import NotCorrectable, correct_trial

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api/history", tags=["history"])
NOT_FOUND: dict[int | str, dict[str, Any]] = {404: {"description": "No such stored session"}}
RESUME_ERRORS: dict[int | str, dict[str, Any]] = NOT_FOUND | {
    409: {"description": "The session cannot be resumed (the reason says why)"},
    503: {"description": "The database did not record the new session: try again"},
}
StatusFilter = Literal["ready", "running", "paused", "ended", "interrupted"]
MAX_PAGE = 200


@router.get("", response_model=list[StoredSession])
def list_history(
    db: DbDep,
    response: Response,
    me: TherapistDep,
    child_id: Annotated[int | None, Query(ge=1, le=MAX_ID, description="only this child's")] = None,
    status: Annotated[StatusFilter | None, Query(description="only this status")] = None,
    limit: Annotated[int, Query(ge=1, le=MAX_PAGE)] = 50,
    offset: Offset = 0,
) -> Any:
    """List the stored sessions you see, newest first (X-Total-Count: how many match in
    all)."""
    page = list_stored(
        db, child_id=child_id, status=status, limit=limit, offset=offset, viewer=viewer_of(me)
    )
    response.headers["X-Total-Count"] = str(page.total)
    return page.sessions


@router.get("/{session_id}", response_model=StoredSessionDetail, responses=NOT_FOUND)
def get_history(session_id: str, db: DbDep) -> Any:
    """Get one stored session with its settings and trials."""
    try:
        return get_stored(db, session_id)
    except KeyError:
        raise Refusal(
            404, N_("no stored session {session_id}"), session_id=repr(session_id)
        ) from None


@dataclass(frozen=True)
class _Plan:
    stored: StoredSessionDetail
    next_line: int
    resume: Resume


def _plan(store: Store, session_id: str) -> _Plan:
    """What a resume would start from, or why it cannot (blocking: run it in a thread).

    Raises:
        HTTPException: 404 unknown; 409 not interrupted, already resumed, or all done.
    """
    try:
        stored = get_stored(store.sessions, session_id)
        point = store.session_log.resume_point(session_id)
    except KeyError:
        raise Refusal(
            404, N_("no stored session {session_id}"), session_id=repr(session_id)
        ) from None
    if stored.status != "interrupted":
        raise Refusal(
            409,
            N_("session {session_id} is {status}: only an interrupted one resumes"),
            session_id=session_id,
            status=stored.status,
        )
    if stored.resumed_by is not None:  # resumed as another session, before resumes kept the id
        raise Refusal(
            409,
            N_("session {session_id} was already resumed as {resumed_by}"),
            session_id=session_id,
            resumed_by=stored.resumed_by,
        )
    if point.next_line >= point.line_count:
        raise Refusal(
            409,
            N_("session {session_id} has every line done: nothing to resume"),
            session_id=session_id,
        )
    resume = Resume(
        session_id,
        point.trial_count,
        point.played_s,
        point.paused_s,
        frozenset(correct_lines(stored.trials)),
    )
    return _Plan(stored, point.next_line, resume)


@router.post(
    "/{session_id}/resume", status_code=201, response_model=Snapshot, responses=RESUME_ERRORS
)
async def resume_stored(
    session_id: str,
    store: StoreDep,
    manager: ManagerDep,
    library: LibraryDep,
    classifiers: ClassifiersDep,
    me: TherapistDep,
) -> Any:
    """Make an interrupted session live again, at its next line: the same session (same
    id, its trials and time kept), ready to start with POST /api/sessions/{id}/start."""
    plan = await asyncio.to_thread(_plan, store, session_id)
    # Checked on the loop; the manager claims the resume before it awaits the row, and
    # refuses a second claim (AlreadyResumed): two requests cannot both pass. Another
    # server's claim is refused by the row itself (reopened only while interrupted).
    for live in manager.list():
        if live.session_id == session_id:
            raise Refusal(
                409,
                N_("session {session_id} is live in this server ({status})"),
                session_id=session_id,
                status=live.status,
            )
    if manager.resuming(session_id):
        raise Refusal(409, N_("session {session_id} was already resumed"), session_id=session_id)
    stored = plan.stored
    rhyme = library.rhymes.get(stored.rhyme_id)
    if rhyme is None:
        raise Refusal(
            409, N_("rhyme {rhyme_id} is no longer playable"), rhyme_id=repr(stored.rhyme_id)
        )
    if len(rhyme.lines) != stored.line_count:
        raise HTTPException(
            409,
            f"rhyme {stored.rhyme_id!r} changed since ({stored.line_count} lines then, "
            f"{len(rhyme.lines)} now): start a new session instead",
        )
    try:
        # Whoever resumes it runs it now.
        settings = SessionSettings.model_validate(
            {**stored.settings, "therapist_id": me.therapist_id}
        )
    except ValidationError as exc:
        raise Refusal(
            409, N_("its stored settings are no longer valid: {error}"), error=exc
        ) from None
    check_child_classifier(classifiers, library, settings)
    try:
        session = await create_or_refuse(
            manager, settings, start_line=plan.next_line, resume=plan.resume
        )
    except AlreadyResumed as exc:  # by a request that passed the checks meanwhile
        raise HTTPException(409, str(exc)) from None
    logger.info("session %s resumes at line %s", session_id, plan.next_line)
    return session.snapshot()


@router.post(
    "/{session_id}/trials/{index}/verdict",
    response_model=TrialRecord,
    responses=NOT_FOUND | {409: {"description": "The session is live on another server"}},
)
async def correct_verdict(
    session_id: str,
    index: Annotated[int, Path(ge=1, le=100_000, description="the trial, from 1 as on the sheet")],
    body: Correction,
    db: DbDep,
    manager: ManagerDep,
    me: TherapistDep,
    stamp: StampDep,
) -> TrialRecord:
    """Correct a trial's verdict after the fact, with a reason, in your name: every change
    is kept with the trial (the report and the data sheet show them)."""
    try:
        live = manager.get(session_id)
    except KeyError:
        live = None
    if live is not None:  # its trials are held in memory: the session changes its own
        if live.snapshot().trial_index == index - 1:
            raise Refusal(
                409,
                N_("trial {index} is in progress: give its verdict from the dashboard"),
                index=index,
            )
        try:
            return await live.override(
                body.outcome, me.name, trial=index - 1, reason=body.reason, stamp=stamp
            )
        except InvalidAction as exc:
            raise Refusal.of(409, exc) from None
    try:
        return await asyncio.to_thread(
            correct_trial,
            db,
            session_id,
            index - 1,
            body.outcome,
            by=me.name,
            at=datetime.now(UTC),
            reason=body.reason,
        )
    except KeyError as exc:
        raise HTTPException(404, str(exc.args[0])) from None
    except NotCorrectable as exc:
        raise HTTPException(409, str(exc)) from None


def _note(session_id: str, versions: list[NoteVersion]) -> NoteOut:
    last = versions[-1] if versions else None
    return NoteOut(
        session_id=session_id,
        text=last.text if last else "",
        written_at=last.written_at if last else None,
        written_by=last.written_by if last else None,
        versions=[NoteVersionOut.model_validate(v, from_attributes=True) for v in versions],
    )


def _no_session(session_id: str) -> Refusal:
    return Refusal(404, N_("no stored session {session_id}"), session_id=repr(session_id))


@router.get("/{session_id}/note", response_model=NoteOut, responses=NOT_FOUND)
def get_note(session_id: str, db: DbDep) -> NoteOut:
    """The therapist's note on a stored session, and every version of it."""
    try:
        return _note(session_id, read_note(db, session_id))
    except KeyError:
        raise _no_session(session_id) from None


@router.put(
    "/{session_id}/note",
    response_model=NoteOut,
    responses=NOT_FOUND | {422: {"description": "Longer than 5000 characters, or not text"}},
)
def put_note(session_id: str, body: NoteIn, db: DbDep, me: TherapistDep) -> NoteOut:
    """Write the note on a stored session, in your name ('' clears it): every version is
    kept with who wrote it and when; the same text again adds no version."""
    try:
        versions = write_note(db, session_id, body.text, by=me.name)
    except KeyError:
        raise _no_session(session_id) from None
    return _note(session_id, versions)
