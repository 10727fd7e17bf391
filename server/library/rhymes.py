"""The rhymes: one folder each, ``rhymes/<id>/rhyme.yaml`` with its pictures and audio.

Takes a rhyme folder and the loaded poses; gives the :class:`Rhyme` (ordered lines, one pose
each) or the errors that refuse it, naming the file, the field path and the YAML line: what
pydantic sees, and what it cannot alone (pose ids, files on disk, song spans, poses the
active recogniser cannot tell).
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Collection
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from typing import Any

import yaml
from pydantic import Field, ValidationError, field_validator, model_validator

from server.library.files import (
    Loc,
    RhymeError,
    Strict,
    read_yaml,
    validation_errors,
)
from server.library.gestures import Gesture
from server.library.poses import POSES_FILE, Pose

RHYME_FILE = "rhyme.yaml"
BUILD_COMMAND = "python scripts/build_classifier.py"


class LineAudio(Strict):
    """A line's audio: its own file, or a span of the rhyme's song (or of ``file``)."""

    file: str | None = None
    start: float | None = Field(default=None, ge=0)
    end: float | None = Field(default=None, gt=0)

    @model_validator(mode="after")
    def _span(self) -> LineAudio:
        if self.file is None and self.start is None:
            raise ValueError("audio needs a file, or a start (and end) in the rhyme's song")
        if self.start is not None and self.end is not None and self.end <= self.start:
            raise ValueError("audio end must come after its start")
        return self


class Line(Strict):
    """One line of a rhyme: the words, the pose to imitate and how to show it."""

    words: str = Field(min_length=1)
    pose: str
    audio: LineAudio | None = None
    picture: str | None = None
    gesture: Gesture | None = None


class Rhyme(Strict):
    """A rhyme: ordered lines, one pose each. ``id`` is its folder name."""

    id: str
    title: str = Field(min_length=1)
    language: str

    @field_validator("language")
    @classmethod
    def _language(cls, value: str) -> str:
        if not re.fullmatch(r"[a-z]{2}", value):
            raise ValueError(f"language must be a two-letter code such as fr or en, not {value!r}")
        return value

    # Where the text comes from and why it may be used (public domain, or the project's own
    # words): a rhyme without it is refused (a default "" so a missing one gets the same
    # message as an empty one).
    source: str = Field(default="", validate_default=True)

    @field_validator("source")
    @classmethod
    def _source(cls, value: str) -> str:
        if not value.strip():
            raise ValueError(
                "the rhyme's source is missing or empty: say where its text comes from and "
                "why it is free to use (public domain, or the project's own text)"
            )
        return value.strip()

    song: str | None = None
    intro: str | None = None
    outro: str | None = None
    lines: list[Line] = Field(min_length=1)


def _unknown_pose(pose: str, poses: dict[str, Pose]) -> str:
    """The message for a line naming a pose the library lacks: the gesture is missing."""
    message = f"unknown pose {pose!r}: no gesture of that id in {POSES_FILE}"
    close = difflib.get_close_matches(pose, list(poses), n=1)
    return message + (f" (did you mean {close[0]!r}?)" if close else "")


def _check_references(
    data: dict[str, Any], folder: Path, poses: dict[str, Pose], refused: set[str]
) -> list[tuple[Loc, str]]:
    """What pydantic cannot see alone: pose ids, files on disk, song spans.

    Works on the raw YAML data, so these errors are reported even when others are.
    """
    problems: list[tuple[Loc, str]] = []

    def check_file(loc: Loc, name: Any, what: str) -> None:
        if not isinstance(name, str):
            return  # pydantic reports the type
        rel = PurePosixPath(name)
        if rel.is_absolute() or ".." in rel.parts:
            problems.append((loc, f"{name!r} must be a file inside the rhyme's folder"))
        elif not (folder / rel).is_file():
            problems.append((loc, f"no file {name!r} in {folder.name}/ ({what} is missing)"))

    song = data.get("song")
    if song is not None:
        check_file(("song",), song, "the rhyme's song")
    lines = data.get("lines")
    for i, line in enumerate(lines if isinstance(lines, list) else []):
        if not isinstance(line, dict):
            continue
        pose = line.get("pose")
        if isinstance(pose, str) and pose in refused:
            problems.append((("lines", i, "pose"), f"pose {pose!r} is refused (see {POSES_FILE})"))
        elif isinstance(pose, str) and pose not in poses:
            problems.append((("lines", i, "pose"), _unknown_pose(pose, poses)))
        if line.get("picture") is not None:
            check_file(("lines", i, "picture"), line["picture"], "the line's picture")
        audio = line.get("audio")
        if isinstance(audio, dict):
            if audio.get("file") is not None:
                check_file(("lines", i, "audio", "file"), audio["file"], "the line's audio")
            elif audio.get("start") is not None and song is None:
                problems.append(
                    (("lines", i, "audio"), "a start/end needs the rhyme's `song` file")
                )
    return problems


@dataclass(frozen=True)
class Recognisable:
    """The poses the active recogniser can tell (its classifier's and its movements').

    Attributes:
        pose_ids: the pose ids it can answer.
        name: the classifier's name, for the messages (e.g. "mains-en-lair").
    """

    pose_ids: Collection[str]
    name: str


def _check_recognisable(
    data: dict[str, Any], rhyme_id: str, poses: dict[str, Pose], known: Recognisable
) -> list[tuple[Loc, str]]:
    """Lines whose pose is in the library but that the recogniser cannot tell.

    Such a line would score `no_response` for ever, whatever the child does.
    """
    problems: list[tuple[Loc, str]] = []
    lines = data.get("lines")
    for i, line in enumerate(lines if isinstance(lines, list) else []):
        pose = line.get("pose") if isinstance(line, dict) else None
        if isinstance(pose, str) and pose in poses and pose not in known.pose_ids:
            words = line.get("words")
            said = f" ({words!r})" if isinstance(words, str) else ""
            problems.append(
                (
                    ("lines", i, "pose"),
                    f"rhyme {rhyme_id!r} line {i + 1}{said} asks for pose {pose!r}, which the "
                    f"classifier {known.name!r} cannot recognise (it knows "
                    f"{', '.join(sorted(known.pose_ids))}); add the pose to the generator and "
                    f"rebuild the classifier with `{BUILD_COMMAND}`",
                )
            )
    return problems


def load_rhyme(
    folder: Path,
    poses: dict[str, Pose],
    refused_poses: set[str] | None = None,
    recognisable: Recognisable | None = None,
) -> tuple[Rhyme | None, list[RhymeError]]:
    """Read and check one rhyme folder.

    Args:
        folder: the rhyme's folder (its name is the rhyme id).
        poses: the loaded pose library.
        refused_poses: ids of poses that exist but were refused, for a clearer message.
        recognisable: what the active recogniser can tell; a line asking for another pose
            refuses the rhyme (None: not checked).

    Returns:
        (the rhyme, or None when refused; its errors).
    """
    path = folder / RHYME_FILE
    try:
        data, node = read_yaml(path)
    except (OSError, yaml.YAMLError) as exc:
        return None, [RhymeError(path, "", f"cannot read the rhyme: {exc}")]
    if not isinstance(data, dict):
        return None, [RhymeError(path, "", "expected a mapping (title, language, lines)", 1)]
    rhyme: Rhyme | None = None
    errors: list[RhymeError] = []
    try:
        rhyme = Rhyme.model_validate({**data, "id": folder.name})
    except ValidationError as exc:
        errors = validation_errors(path, exc, node)
    errors += [
        RhymeError.at(path, node, loc, msg)
        for loc, msg in _check_references(data, folder, poses, refused_poses or set())
    ]
    if recognisable is not None:
        errors += [
            RhymeError.at(path, node, loc, msg)
            for loc, msg in _check_recognisable(data, folder.name, poses, recognisable)
        ]
    errors.sort(key=lambda e: e.yaml_line or 0)
    return (None if errors else rhyme), errors
