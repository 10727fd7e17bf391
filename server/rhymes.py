"""Rhymes and the pose library: loading, validation and the lookups the game needs.

Layout: ``rhymes/poses.yaml`` (the pose library) and one folder per rhyme,
``rhymes/<id>/rhyme.yaml`` with its pictures and optional audio. A broken rhyme (or a broken
pose) is refused on its own with errors naming the file, the field path and the YAML line;
everything else still loads.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Collection
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from server.library.targets import FIX_KEYS, ArmTarget, PoseTarget
from server.safety.envelope import check_keyframes

logger = logging.getLogger(__name__)

POSES_FILE = "poses.yaml"
GESTURES_FILE = "gestures.yaml"  # gestures outside the lines (e.g. the attention-getters' wave)
RHYME_FILE = "rhyme.yaml"
REQUIRED_LANGUAGES = ("fr", "en")
PICTOGRAM_URL = "/static/pictograms/{pose_id}.svg"
REWARD_PICTURE_URL = "/static/pictograms/reward.svg"
# A definition is read by therapists in the model card: one or two sentences.
DEFINITION_MAX_CHARS = 300
BUILD_COMMAND = "python scripts/build_classifier.py"

Loc = tuple[str | int, ...]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Keyframe(_Strict):
    """Joint angles (radians; hands 0..1) the robot reaches at ``t`` seconds."""

    t: float = Field(gt=0, description="seconds from the start of the gesture")
    angles: dict[str, float] = Field(min_length=1)


class Gesture(_Strict):
    """A robot gesture: keyframes from the neutral posture, all naming the same joints."""

    keyframes: list[Keyframe] = Field(min_length=1)

    @model_validator(mode="after")
    def _check(self) -> Gesture:
        check_keyframes([(kf.t, kf.angles) for kf in self.keyframes])  # Pepper's envelope
        return self

    @property
    def names(self) -> list[str]:
        """The joints this gesture moves."""
        return list(self.keyframes[0].angles)

    @property
    def duration_s(self) -> float:
        """Seconds the gesture takes at speed 1."""
        return self.keyframes[-1].t

    def to_payload(self) -> dict[str, Any]:
        """The JSON-safe form sent to pages: ``{names, keyframes: [{t, angles: {name: rad}}]}``."""
        return {
            "names": self.names,
            "keyframes": [{"t": kf.t, "angles": dict(kf.angles)} for kf in self.keyframes],
        }


class Figure(_Strict):
    """How a pose's pictogram differs from its gesture (a child's body bends further)."""

    angles: dict[str, float] = Field(default_factory=dict)
    finger: Literal["L", "R"] | None = None
    turn: float = Field(default=0.0, ge=-1.2, le=1.2, description="radians about the vertical")


AngleRange = tuple[float, float]


def _check_range(
    value: AngleRange | None, high: float, what: str, low: float = 0.0
) -> AngleRange | None:
    if value is None:
        return None
    lo, hi = value
    if not low <= lo <= hi <= high:
        raise ValueError(f"{what} must be [low, high] with {low:g} <= low <= high <= {high:g}")
    return value


class ArmRanges(_Strict):
    """Ranges one arm must be in (server/vision/similarity.py says how each is measured)."""

    shoulder: AngleRange | None = Field(
        default=None, description="upper arm from the torso, degrees: 0 down, 90 level, 180 up"
    )
    elbow: AngleRange | None = Field(
        default=None, description="elbow bend, degrees: 0 straight, 180 folded"
    )
    reach: AngleRange | None = Field(
        default=None, description="shoulder to wrist as seen, in shoulder widths"
    )
    across: AngleRange | None = Field(
        default=None,
        description="the wrist past the midline toward the other side, in shoulder widths "
        "(negative: on its own side)",
    )

    @field_validator("shoulder", "elbow")
    @classmethod
    def _angle(cls, value: AngleRange | None) -> AngleRange | None:
        return _check_range(value, 180.0, "an angle range")

    @field_validator("reach")
    @classmethod
    def _reach(cls, value: AngleRange | None) -> AngleRange | None:
        return _check_range(value, 3.0, "a reach range")

    @field_validator("across")
    @classmethod
    def _across(cls, value: AngleRange | None) -> AngleRange | None:
        return _check_range(value, 3.0, "an across range", low=-3.0)

    @model_validator(mode="after")
    def _something(self) -> ArmRanges:
        if all(r is None for r in (self.shoulder, self.elbow, self.reach, self.across)):
            raise ValueError("an arm's target needs shoulder, elbow, reach or across")
        return self

    def arm_target(self) -> ArmTarget:
        """The similarity's form of these ranges."""
        return ArmTarget(self.shoulder, self.elbow, self.reach, self.across)


_REST = ArmTarget()  # an arm whose position does not matter


class Target(_Strict):
    """What a pose's similarity score compares with (see server/vision/similarity.py).

    One form: ``arms`` (both arms alike), ``right`` and/or ``left`` (each arm its own, in the
    child's terms), ``either`` with ``other`` (one arm, either one, and the other meanwhile),
    or ``hz`` (a movement's target speed, turns per second).
    """

    arms: ArmRanges | None = None
    right: ArmRanges | None = None
    left: ArmRanges | None = None
    either: ArmRanges | None = None
    other: ArmRanges | None = None
    hz: AngleRange | None = None

    @field_validator("hz")
    @classmethod
    def _hz(cls, value: AngleRange | None) -> AngleRange | None:
        return _check_range(value, 10.0, "hz")

    @model_validator(mode="after")
    def _one_form(self) -> Target:
        forms = [
            name
            for name, used in (
                ("arms", self.arms is not None),
                ("right/left", self.right is not None or self.left is not None),
                ("either", self.either is not None),
                ("hz", self.hz is not None),
            )
            if used
        ]
        if len(forms) != 1:
            raise ValueError(
                "a target needs exactly one of arms, right/left, either (with other) or hz"
                + (f", not {' and '.join(forms)}" if forms else "")
            )
        if self.other is not None and self.either is None:
            raise ValueError("other goes with either")
        return self

    def pose_target(self) -> PoseTarget | None:
        """The held pose's target (None for a movement's ``hz``)."""
        if self.arms is not None:
            arm = self.arms.arm_target()
            return PoseTarget(((arm, arm),))
        if self.either is not None:
            one = self.either.arm_target()
            other = self.other.arm_target() if self.other is not None else _REST
            return PoseTarget(((one, other), (other, one)))
        if self.right is not None or self.left is not None:
            right = self.right.arm_target() if self.right is not None else _REST
            left = self.left.arm_target() if self.left is not None else _REST
            return PoseTarget(((right, left),))
        return None


class PoseSpec(_Strict):
    """One pose of the library.

    ``definition`` says in plain words what counts as the pose: the synthetic generator
    draws the pose's variants from it (server/vision/synthetic/definitions.py implements
    it as a test, by pose id), the model card quotes it, and the tests check that samples
    satisfying it are recognised.
    """

    id: str
    labels: dict[str, str]
    definition: str = Field(min_length=10, max_length=DEFINITION_MAX_CHARS)
    kind: Literal["static", "movement"]
    mirror_ok: bool = True
    gesture: Gesture
    figure: Figure | None = None
    # How close a child came is scored against it; a pose without one gets no score.
    target: Target | None = None

    @model_validator(mode="after")
    def _labels(self) -> PoseSpec:
        missing = [lang for lang in REQUIRED_LANGUAGES if not self.labels.get(lang)]
        if missing:
            raise ValueError(f"labels needs {' and '.join(missing)}")
        if self.target is not None:
            if self.kind == "movement" and self.target.hz is None:
                raise ValueError("target: a movement's target is its speed, hz: [low, high]")
            if self.kind == "static" and self.target.hz is not None:
                raise ValueError("target: a static pose's target is arm ranges, not hz")
        return self

    def label(self, language: str) -> str:
        """The pose's name in ``language`` (English when that language has none)."""
        return self.labels.get(language) or self.labels["en"]


class LineAudio(_Strict):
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


class Line(_Strict):
    """One line of a rhyme: the words, the pose to imitate and how to show it."""

    words: str = Field(min_length=1)
    pose: str
    audio: LineAudio | None = None
    picture: str | None = None
    gesture: Gesture | None = None


class Rhyme(_Strict):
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

    song: str | None = None
    intro: str | None = None
    outro: str | None = None
    lines: list[Line] = Field(min_length=1)


@dataclass(frozen=True)
class RhymeError:
    """One problem in a rhyme or pose file."""

    path: Path
    loc: str
    message: str
    yaml_line: int | None = None

    def __str__(self) -> str:
        where = f"{_display(self.path)}: {self.loc}: " if self.loc else f"{_display(self.path)}: "
        suffix = f" (yaml line {self.yaml_line})" if self.yaml_line else ""
        return f"{where}{self.message}{suffix}"


@dataclass
class RhymeLibrary:
    """Every rhyme and pose that loaded, and the errors of those refused."""

    root: Path
    rhymes: dict[str, Rhyme] = field(default_factory=dict)
    poses: dict[str, PoseSpec] = field(default_factory=dict)
    errors: list[RhymeError] = field(default_factory=list)
    gestures: dict[str, Gesture] = field(default_factory=dict)  # from gestures.yaml

    # Fix key -> language -> the sentence the robot says (the ``fixes`` table of poses.yaml).
    fixes: dict[str, dict[str, str]] = field(default_factory=dict)

    def fix_phrases(self, language: str) -> dict[str, str]:
        """Every fix key's sentence in ``language`` (English where that language has none)."""
        return {key: table.get(language) or table["en"] for key, table in self.fixes.items()}

    def fix_phrase(self, key: str | None, language: str) -> str | None:
        """The sentence for fix ``key`` in ``language`` (English when that language has
        none); None for no key or one the table lacks."""
        table = self.fixes.get(key) if key is not None else None
        if table is None:
            return None
        return table.get(language) or table.get("en")

    def rhyme(self, rhyme_id: str) -> Rhyme:
        """The rhyme with this id.

        Raises:
            KeyError: no such rhyme loaded (unknown, or refused: see ``errors``).
        """
        return self.rhymes[rhyme_id]

    def gesture_for(self, line: Line) -> Gesture:
        """The line's own gesture, or its pose's."""
        return line.gesture or self.poses[line.pose].gesture

    def picture_url(self, rhyme: Rhyme, line: Line) -> str:
        """URL of the line's picture: its own file under /rhymes/<id>/, or the pictogram."""
        if line.picture:
            return f"/rhymes/{rhyme.id}/{line.picture}"
        return PICTOGRAM_URL.format(pose_id=line.pose)

    def audio_for(self, rhyme: Rhyme, line: Line) -> tuple[Path, float | None, float | None] | None:
        """(file, start_s, end_s) of the line's audio, or None when it is spoken by TTS."""
        if line.audio is None:
            return None
        name = line.audio.file or rhyme.song
        if name is None:
            return None
        return self.root / rhyme.id / name, line.audio.start, line.audio.end


def _display(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def format_loc(loc: Loc) -> str:
    """A pydantic location as a field path: ``("lines", 3, "pose")`` -> ``lines[3].pose``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def _yaml_line(node: yaml.Node | None, loc: Loc) -> int | None:
    """1-based YAML line of the node at ``loc`` (or of its nearest existing parent)."""
    if node is None:
        return None
    for part in loc:
        child: yaml.Node | None = None
        if isinstance(node, yaml.MappingNode):
            child = next((v for k, v in node.value if k.value == part), None)
        elif isinstance(node, yaml.SequenceNode) and isinstance(part, int):
            child = node.value[part] if part < len(node.value) else None
        if child is None:
            break
        node = child
    return node.start_mark.line + 1


# libyaml's parser when PyYAML was built with it (its wheels are): the pure-Python one takes
# a quarter of a second for the rhymes and poses, at every start-up.
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _read_yaml(path: Path) -> tuple[Any, yaml.Node | None]:
    """The file's data and its node tree (for the line numbers of errors), parsed once."""
    loader = _Loader(path.read_text(encoding="utf-8"))
    try:
        node = loader.get_single_node()
        return (None if node is None else loader.construct_document(node)), node
    finally:
        loader.dispose()


def _validation_errors(
    path: Path, exc: ValidationError, node: yaml.Node | None, prefix: Loc = ()
) -> list[RhymeError]:
    errors = []
    for err in exc.errors():
        loc = prefix + tuple(err["loc"])
        # Errors raised by a model validator carry the model's loc; strip pydantic's wording.
        message = str(err["msg"]).removeprefix("Value error, ")
        errors.append(RhymeError(path, format_loc(loc), message, _yaml_line(node, loc)))
    return errors


def load_poses(path: Path) -> tuple[dict[str, PoseSpec], list[RhymeError], set[str]]:
    """Read the pose library; each broken pose is refused alone.

    Returns:
        (poses by id, errors (the fixes table's too), ids of the refused poses).
    """
    poses, _, errors, refused = _load_pose_file(path)
    return poses, errors, refused


def _load_fixes(
    path: Path, data: dict[str, Any], node: yaml.Node | None
) -> tuple[dict[str, dict[str, str]], list[RhymeError]]:
    """The ``fixes`` phrase table: every fix key the similarity names, in each language."""
    table = data.get("fixes")
    if not isinstance(table, dict):
        return {}, [
            RhymeError(
                path,
                "fixes",
                "expected a mapping of fix key to its sentences {fr: ..., en: ...}",
                _yaml_line(node, ("fixes",)) if table is not None else None,
            )
        ]
    fixes: dict[str, dict[str, str]] = {}
    errors: list[RhymeError] = []
    for key, phrases in table.items():
        loc: Loc = ("fixes", str(key))
        line = _yaml_line(node, loc)
        if str(key) not in FIX_KEYS:
            errors.append(RhymeError(path, format_loc(loc), "unknown fix key", line))
            continue
        if not isinstance(phrases, dict):
            errors.append(RhymeError(path, format_loc(loc), "expected {fr: ..., en: ...}", line))
            continue
        missing = [
            lang
            for lang in REQUIRED_LANGUAGES
            if not isinstance(phrases.get(lang), str) or not phrases[lang].strip()
        ]
        if missing:
            errors.append(RhymeError(path, format_loc(loc), f"needs {' and '.join(missing)}", line))
            continue
        fixes[str(key)] = {str(lang): str(text) for lang, text in phrases.items()}
    absent = [key for key in FIX_KEYS if key not in table]
    if absent:
        errors.append(
            RhymeError(
                path,
                "fixes",
                f"no sentence for fix key(s) {', '.join(absent)}",
                _yaml_line(node, ("fixes",)),
            )
        )
    return fixes, errors


def _load_pose_file(
    path: Path,
) -> tuple[dict[str, PoseSpec], dict[str, dict[str, str]], list[RhymeError], set[str]]:
    """(poses, fixes table, errors, refused pose ids) of the pose library file."""
    try:
        data, node = _read_yaml(path)
    except (OSError, yaml.YAMLError) as exc:
        return {}, {}, [RhymeError(path, "", f"cannot read the pose library: {exc}")], set()
    if not isinstance(data, dict) or not isinstance(data.get("poses"), dict):
        error = RhymeError(path, "poses", "expected a mapping of pose id to pose", 1)
        return {}, {}, [error], set()
    poses: dict[str, PoseSpec] = {}
    errors: list[RhymeError] = []
    refused: set[str] = set()
    for pose_id, body in data["poses"].items():
        loc: Loc = ("poses", str(pose_id))
        if not isinstance(body, dict):
            errors.append(RhymeError(path, format_loc(loc), "expected a mapping", None))
            refused.add(str(pose_id))
            continue
        try:
            poses[str(pose_id)] = PoseSpec.model_validate({**body, "id": str(pose_id)})
        except ValidationError as exc:
            errors.extend(_validation_errors(path, exc, node, loc))
            refused.add(str(pose_id))
    fixes, fix_errors = _load_fixes(path, data, node)
    return poses, fixes, errors + fix_errors, refused


def load_gestures(path: Path) -> tuple[dict[str, Gesture], list[RhymeError]]:
    """Read the gestures made outside the lines; each broken one is refused alone.

    Returns:
        (gestures by name, errors); none and no error when the file does not exist.
    """
    if not path.is_file():
        return {}, []
    try:
        data, node = _read_yaml(path)
    except (OSError, yaml.YAMLError) as exc:
        return {}, [RhymeError(path, "", f"cannot read the gestures: {exc}")]
    if not isinstance(data, dict) or not isinstance(data.get("gestures"), dict):
        return {}, [RhymeError(path, "gestures", "expected a mapping of name to gesture", 1)]
    gestures: dict[str, Gesture] = {}
    errors: list[RhymeError] = []
    for name, body in data["gestures"].items():
        try:
            gestures[str(name)] = Gesture.model_validate(body)
        except ValidationError as exc:
            errors.extend(_validation_errors(path, exc, node, ("gestures", str(name))))
    return gestures, errors


def _check_references(
    data: dict[str, Any], folder: Path, poses: dict[str, PoseSpec], refused: set[str]
) -> list[tuple[Loc, str]]:
    """What pydantic cannot see alone: pose ids, files on disk, song spans.

    Works on the raw YAML data, so these errors are reported even when others are.
    """
    problems: list[tuple[Loc, str]] = []

    def check_file(loc: Loc, name: Any) -> None:
        if not isinstance(name, str):
            return  # pydantic reports the type
        rel = PurePosixPath(name)
        if rel.is_absolute() or ".." in rel.parts:
            problems.append((loc, f"{name!r} must be a file inside the rhyme's folder"))
        elif not (folder / rel).is_file():
            problems.append((loc, f"no file {name!r} in {folder.name}/"))

    song = data.get("song")
    if song is not None:
        check_file(("song",), song)
    lines = data.get("lines")
    for i, line in enumerate(lines if isinstance(lines, list) else []):
        if not isinstance(line, dict):
            continue
        pose = line.get("pose")
        if isinstance(pose, str) and pose in refused:
            problems.append((("lines", i, "pose"), f"pose {pose!r} is refused (see {POSES_FILE})"))
        elif isinstance(pose, str) and pose not in poses:
            problems.append((("lines", i, "pose"), f"unknown pose {pose!r}"))
        if line.get("picture") is not None:
            check_file(("lines", i, "picture"), line["picture"])
        audio = line.get("audio")
        if isinstance(audio, dict):
            if audio.get("file") is not None:
                check_file(("lines", i, "audio", "file"), audio["file"])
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
    data: dict[str, Any], rhyme_id: str, poses: dict[str, PoseSpec], known: Recognisable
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
    poses: dict[str, PoseSpec],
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
        data, node = _read_yaml(path)
    except (OSError, yaml.YAMLError) as exc:
        return None, [RhymeError(path, "", f"cannot read the rhyme: {exc}")]
    if not isinstance(data, dict):
        return None, [RhymeError(path, "", "expected a mapping (title, language, lines)", 1)]
    rhyme: Rhyme | None = None
    errors: list[RhymeError] = []
    try:
        rhyme = Rhyme.model_validate({**data, "id": folder.name})
    except ValidationError as exc:
        errors = _validation_errors(path, exc, node)
    errors += [
        RhymeError(path, format_loc(loc), msg, _yaml_line(node, loc))
        for loc, msg in _check_references(data, folder, poses, refused_poses or set())
    ]
    if recognisable is not None:
        errors += [
            RhymeError(path, format_loc(loc), msg, _yaml_line(node, loc))
            for loc, msg in _check_recognisable(data, folder.name, poses, recognisable)
        ]
    errors.sort(key=lambda e: e.yaml_line or 0)
    return (None if errors else rhyme), errors


def load_library(rhymes_dir: Path, recognisable: Recognisable | None = None) -> RhymeLibrary:
    """Load the pose library and every rhyme folder under ``rhymes_dir``.

    A rhyme or pose with errors is left out and its errors listed in ``errors``; a missing
    ``poses.yaml`` is one error (and then every rhyme's poses are unknown). With
    ``recognisable``, a rhyme asking for a pose the recogniser cannot tell is refused too.
    """
    poses, fixes, errors, refused = _load_pose_file(rhymes_dir / POSES_FILE)
    gestures, gesture_errors = load_gestures(rhymes_dir / GESTURES_FILE)
    library = RhymeLibrary(
        root=rhymes_dir,
        poses=poses,
        errors=errors + gesture_errors,
        fixes=fixes,
        gestures=gestures,
    )
    if not rhymes_dir.is_dir():
        library.errors.append(RhymeError(rhymes_dir, "", "no such rhymes folder"))
        return library
    for folder in sorted(p for p in rhymes_dir.iterdir() if (p / RHYME_FILE).is_file()):
        rhyme, rhyme_errors = load_rhyme(folder, poses, refused, recognisable)
        library.errors.extend(rhyme_errors)
        if rhyme is not None:
            library.rhymes[rhyme.id] = rhyme
        else:
            logger.warning("rhyme %s refused: %d error(s)", folder.name, len(rhyme_errors))
    return library
