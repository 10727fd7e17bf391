"""Rhymes: the playable ones, one in full, and why refused ones were refused."""

from __future__ import annotations

import logging

from fastapi import APIRouter, HTTPException

from server.api.schemas.rhymes import LineOut, RhymeDetail, RhymeErrorOut, RhymeSummary
from server.deps import LibraryDep
from server.library.loading import RhymeLibrary
from server.library.rhymes import Rhyme

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api/rhymes", tags=["rhymes"])


@router.get("", response_model=list[RhymeSummary])
def list_rhymes(library: LibraryDep) -> list[RhymeSummary]:
    """List the rhymes that loaded."""
    return [_summary(library, rhyme) for rhyme in library.rhymes.values()]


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
