"""Bodies of /api/rhymes: the rhymes that loaded, their lines, and the files refused."""

from __future__ import annotations

from pydantic import BaseModel, Field

from server.library.files import RhymeError
from server.library.loading import RhymeLibrary


class ChildFit(BaseModel):
    """A rhyme against one child: their language and the gestures they have met."""

    child_id: int
    language: str | None = Field(description="the child's language (None: not set)")
    language_matches: bool | None = Field(
        description="whether the rhyme is sung in the child's language (None: not set)"
    )
    met_gestures: list[str] = Field(
        description="its gestures the child has been scored on before, in the rhyme's order"
    )
    new_gestures: list[str] = Field(description="its gestures the child has not met yet")


class RhymeSummary(BaseModel):
    """One playable rhyme."""

    id: str
    title: str
    language: str
    line_count: int
    gestures: list[str] = Field(
        description="the gestures its lines ask for, in their order, once each"
    )
    movement_count: int = Field(description="how many of its lines ask for a movement")
    level: int = Field(
        ge=1,
        le=3,
        description="1 static poses only, 2 some movements, 3 mostly movements or a "
        "whole-body one (RhymeLibrary.level)",
    )
    source: str = Field(description="where its text comes from and why it is free to use")
    shown_s: float = Field(
        description="seconds the robot takes to sing and show every line once, without "
        "the child's turns"
    )
    for_child: ChildFit | None = Field(
        None, description="the rhyme against the child asked for with ?child_id="
    )


class LineOut(BaseModel):
    """One line of a rhyme, as the pages show it."""

    index: int
    words: str
    pose_id: str
    picture_url: str
    has_audio: bool


class RhymeDetail(RhymeSummary):
    """A rhyme with its lines."""

    intro: str | None
    outro: str | None
    lines: list[LineOut]


class RhymeErrorOut(BaseModel):
    """Why a rhyme or pose file was refused: file, field and message."""

    file: str
    rhyme_id: str | None = Field(description="the refused rhyme's folder, when in one")
    loc: str
    message: str
    yaml_line: int | None

    @classmethod
    def from_error(cls, error: RhymeError, library: RhymeLibrary) -> RhymeErrorOut:
        """The API form of one loading error."""
        try:
            parts = error.path.resolve().relative_to(library.root.resolve()).parts
        except ValueError:
            parts = ()
        rhyme_id = parts[0] if len(parts) > 1 else None
        return cls(
            file=str(error.path),
            rhyme_id=rhyme_id,
            loc=error.loc,
            message=error.message,
            yaml_line=error.yaml_line,
        )
