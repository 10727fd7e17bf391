"""Rhymes: the playable ones, one in full, and why refused ones were refused."""

from __future__ import annotations

import logging
from collections.abc import Callable
from functools import partial
from typing import Annotated

from fastapi import APIRouter, HTTPException, Query

from server.api.guards.access import sees_child
from server.api.guards.credentials import TherapistDep
from server.api.params import MAX_ID
from server.api.refusal import Refusal
from server.api.schemas.rhymes import (
    ChildFit,
    LineOut,
    RhymeDetail,
    RhymeErrorOut,
    RhymeSummary,
)
from server.deps import LibraryDep, MaybeStoreDep
from server.i18n.catalogue import N_
from server.library.loading import RhymeLibrary
from server.library.rhymes import Rhyme
from server.store.report_queries import child_row, child_scored_gestures

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api/rhymes", tags=["rhymes"])


@router.get(
    "", response_model=list[RhymeSummary], responses={404: {"description": "no such child"}}
)
def list_rhymes(
    library: LibraryDep,
    store: MaybeStoreDep,
    me: TherapistDep,
    child_id: Annotated[
        int | None,
        Query(
            ge=1,
            le=MAX_ID,
            description="also say each rhyme against this child: language, gestures met",
        ),
    ] = None,
) -> list[RhymeSummary]:
    """List the rhymes that loaded; with ``child_id``, each against that child (a plain
    def: the child's record is a database read)."""
    fit: Callable[[RhymeSummary], ChildFit] | None = None
    if child_id is not None:
        if store is None:
            raise Refusal(503, N_("this server has no database"))
        if not sees_child(store, me, child_id):
            raise Refusal(404, N_("no child {child_id}"), child_id=child_id)
        with store.sessions() as db:
            try:
                language = child_row(db, child_id).preferred_language
            except KeyError:
                raise Refusal(404, N_("no child {child_id}"), child_id=child_id) from None
            met = child_scored_gestures(db, child_id)
        fit = partial(_fit, child_id, language, met)
    summaries = [_summary(library, rhyme) for rhyme in library.rhymes.values()]
    if fit is not None:
        for summary in summaries:
            summary.for_child = fit(summary)
    return summaries


def _fit(child_id: int, language: str | None, met: set[str], rhyme: RhymeSummary) -> ChildFit:
    return ChildFit(
        child_id=child_id,
        language=language,
        language_matches=None if language is None else language == rhyme.language,
        met_gestures=[g for g in rhyme.gestures if g in met],
        new_gestures=[g for g in rhyme.gestures if g not in met],
    )


def _summary(library: RhymeLibrary, rhyme: Rhyme) -> RhymeSummary:
    listed = library.listing(rhyme)
    lines = listed["lines"]
    return RhymeSummary(
        id=rhyme.id,
        title=rhyme.title,
        language=rhyme.language,
        line_count=len(lines),
        gestures=list(dict.fromkeys(line["pose"] for line in lines)),
        movement_count=sum(1 for line in lines if line["kind"] == "movement"),
        level=listed["level"],
        source=listed["source"],
        shown_s=listed["shown_s"],
    )


@router.get("/errors", response_model=list[RhymeErrorOut])
def rhyme_errors(library: LibraryDep) -> list[RhymeErrorOut]:
    """List the errors of refused rhymes and poses (file, field, message)."""
    return [RhymeErrorOut.from_error(e, library) for e in library.errors]


@router.get("/{rhyme_id}", response_model=RhymeDetail)
def get_rhyme(rhyme_id: str, library: LibraryDep) -> RhymeDetail:
    """Get one rhyme with its lines."""
    try:
        rhyme = library.rhyme(rhyme_id)
    except KeyError:
        refused = [e for e in library.errors if rhyme_id in e.path.parts]
        reason = f"rhyme {rhyme_id!r} was refused: {refused[0]}" if refused else None
        raise HTTPException(404, reason or f"no rhyme {rhyme_id!r}") from None
    lines = [
        LineOut(
            index=i,
            words=line.words,
            pose_id=line.pose,
            picture_url=library.picture_url(rhyme, line),
            has_audio=library.audio_for(rhyme, line) is not None,
        )
        for i, line in enumerate(rhyme.lines)
    ]
    return RhymeDetail(
        **_summary(library, rhyme).model_dump(),
        intro=rhyme.intro,
        outro=rhyme.outro,
        lines=lines,
    )
