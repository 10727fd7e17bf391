"""Request and response bodies of /api/history/{session_id}/note (what /docs shows)."""

from __future__ import annotations

from datetime import datetime

from pydantic import BaseModel, ConfigDict, Field

# A page of A4 in the printed summary, and more than a session's note ever needs.
MAX_NOTE_CHARS = 5000


class NoteVersionOut(BaseModel):
    """One version of the note: what was written, when, by whom."""

    text: str = Field(description="the note as written then ('' when it was cleared)")
    written_at: datetime
    written_by: str = Field(description="the therapist's name")


class NoteOut(BaseModel):
    """A session's note now, and every version of it."""

    session_id: str
    text: str = Field(description="the note now ('' when none, or cleared)")
    written_at: datetime | None = Field(description="when it was last written (null: never)")
    written_by: str | None = Field(description="who wrote it last (null: never written)")
    versions: list[NoteVersionOut] = Field(description="every version, oldest first")
    max_chars: int = Field(MAX_NOTE_CHARS, description="the longest note taken")


class NoteIn(BaseModel):
    """The session's note, as it should read now ('' clears it; the versions before stay).
    Spaces at either end are dropped: a note of spaces is a cleared one."""

    model_config = ConfigDict(extra="forbid", str_strip_whitespace=True)

    text: str = Field(max_length=MAX_NOTE_CHARS, description="free text; '' clears the note")
