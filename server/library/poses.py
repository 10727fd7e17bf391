"""The poses: one entry per pose of ``rhymes/poses.yaml``, and the coaching phrases.

Takes the pose file; gives each pose (:class:`Pose`: its labels, its definition in words,
its kind, the robot's gesture, its pictogram's figure, its target, which generator draws its
synthetic samples and the facts the recognisers need, such as whether it keeps the hands
near the body), and the ``fixes`` table: the sentence the robot says for each fix key the
similarity can name. A broken pose is refused alone, with errors naming the file, the field
path and the YAML line. docs/poses.md says how to add a pose.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import Field, ValidationError, field_validator, model_validator

from server.library.files import (
    Loc,
    RhymeError,
    Strict,
    format_loc,
    read_yaml,
    validation_errors,
    yaml_line,
)
from server.library.gestures import Gesture
from server.library.targets import (
    FIX_KEYS,
    MOVEMENT_FIXES,
    ROLLING_FIXES,
    ArmTarget,
    PoseTarget,
)

POSES_FILE = "poses.yaml"
REQUIRED_LANGUAGES = ("fr", "en")
PICTOGRAM_URL = "/static/pictograms/{pose_id}.svg"
# A movement's picture that moves (its postures in turn), for the tablet's line.
MOVING_PICTOGRAM_URL = "/static/pictograms/{pose_id}-moving.svg"
# What BlazePose's extra points can confirm of a pose (server/vision/recognition/evidence.py).
Evidence = Literal["index_at_lips", "hands_at_shoulders", "wrists_forward"]
# A definition is read by therapists in the model card: one or two sentences.
DEFINITION_MAX_CHARS = 300


class Figure(Strict):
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


class ArmRanges(Strict):
    """Ranges one arm must be in (server/vision/recognition/similarity.py says how each is measured)."""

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


class Target(Strict):
    """What a pose's similarity score compares with (see server/vision/recognition/similarity.py).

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


class Pose(Strict):
    """One pose of the library: everything about it, in one entry of ``rhymes/poses.yaml``.

    ``definition`` says in plain words what counts as the pose: the generator named by
    ``generator`` draws the pose's variants from it (server/vision/synthetic/generators.py
    holds each static generator with the definition as a test), the model card quotes it,
    and the tests check that samples satisfying it are recognised. ``near_body`` is a fact
    the recognisers read (server/vision/recognition/evidence.py) instead of a list of pose ids.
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
    # The generator of its synthetic samples, by name: a static pose's in
    # server/vision/synthetic/generators.py, a movement's clips and recogniser in
    # server/vision/synthetic/sequences.py and server/vision/recognition/movement.py.
    generator: str = Field(pattern=r"^[a-z][a-z0-9_]*$")
    # Whether the held pose keeps both wrists near the body in depth (within about 0.8
    # shoulder widths in front of their shoulders): BlazePose's depth then rules it out when
    # both wrists are clearly further forward. Static poses only.
    near_body: bool | None = None
    # What BlazePose's extra points must show when the pose is made (server/vision/
    # evidence.py): the index tip at the mouth, each hand at its own shoulder, both wrists
    # well in front of the shoulders. Skeletons without those points are judged without it.
    evidence: Evidence | None = None

    @model_validator(mode="after")
    def _labels(self) -> Pose:
        missing = [lang for lang in REQUIRED_LANGUAGES if not self.labels.get(lang)]
        if missing:
            raise ValueError(f"labels needs {' and '.join(missing)}")
        if self.target is not None:
            if self.kind == "movement" and self.target.hz is None:
                raise ValueError("target: a movement's target is its speed, hz: [low, high]")
            if self.kind == "static" and self.target.hz is not None:
                raise ValueError("target: a static pose's target is arm ranges, not hz")
        if self.kind == "static" and self.near_body is None:
            raise ValueError(
                f"pose {self.id!r} needs near_body: true or false (do both wrists stay "
                "near the body, in depth, when it is made?)"
            )
        if self.kind == "movement" and self.near_body is not None:
            raise ValueError(f"pose {self.id!r} is a movement: near_body is for static poses")
        return self

    def label(self, language: str) -> str:
        """The pose's name in ``language`` (English when that language has none)."""
        return self.labels.get(language) or self.labels["en"]

    @property
    def fix_keys(self) -> tuple[str, ...]:
        """The fix keys its coaching may use (the ``fixes`` table has their sentences): a
        movement's fixes, or those the similarity can name against its target."""
        if self.kind == "movement" and (self.target is None or self.target.hz is None):
            return MOVEMENT_FIXES
        if self.target is None:
            return ()
        if self.target.hz is not None:
            return ROLLING_FIXES
        held = self.target.pose_target()
        if held is None:
            return ()
        return (held.allowing_mirror() if self.mirror_ok else held).fix_keys()

    @property
    def pictogram(self) -> str:
        """URL of the pose's pictogram (drawn by scripts/make_pictograms.py)."""
        return PICTOGRAM_URL.format(pose_id=self.id)

    @property
    def line_picture(self) -> str:
        """URL of the picture a line asking for the pose shows: a movement's moving one,
        a held pose's pictogram."""
        if self.kind == "movement":
            return MOVING_PICTOGRAM_URL.format(pose_id=self.id)
        return self.pictogram


def pictogram_errors(path: Path, poses: Mapping[str, Pose], pictograms: Path) -> list[RhymeError]:
    """An error for each pose of ``path`` with no pictogram file in ``pictograms`` (and,
    for a movement, no moving picture)."""
    errors = []
    for pose in poses.values():
        names = [f"{pose.id}.svg"] + ([f"{pose.id}-moving.svg"] if pose.kind == "movement" else [])
        for name in names:
            if not (pictograms / name).is_file():
                errors.append(
                    RhymeError(
                        path,
                        f"poses.{pose.id}",
                        f"pose {pose.id!r} has no pictogram {pictograms.name}/{name}: draw it "
                        "with `python scripts/make_pictograms.py` (the build does it too; "
                        "docs/poses.md)",
                    )
                )
    return errors


def load_poses(path: Path) -> tuple[dict[str, Pose], list[RhymeError], set[str]]:
    """Read the pose library; each broken pose is refused alone.

    Returns:
        (poses by id, errors (the fixes table's too), ids of the refused poses).
    """
    poses, _, errors, refused = load_pose_file(path)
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
                yaml_line(node, ("fixes",)) if table is not None else None,
            )
        ]
    fixes: dict[str, dict[str, str]] = {}
    errors: list[RhymeError] = []
    for key, phrases in table.items():
        loc: Loc = ("fixes", str(key))
        line = yaml_line(node, loc)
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
                yaml_line(node, ("fixes",)),
            )
        )
    return fixes, errors


def load_pose_file(
    path: Path,
) -> tuple[dict[str, Pose], dict[str, dict[str, str]], list[RhymeError], set[str]]:
    """(poses, fixes table, errors, refused pose ids) of the pose library file."""
    try:
        data, node = read_yaml(path)
    except (OSError, yaml.YAMLError) as exc:
        return {}, {}, [RhymeError(path, "", f"cannot read the pose library: {exc}")], set()
    if not isinstance(data, dict) or not isinstance(data.get("poses"), dict):
        error = RhymeError(path, "poses", "expected a mapping of pose id to pose", 1)
        return {}, {}, [error], set()
    poses: dict[str, Pose] = {}
    errors: list[RhymeError] = []
    refused: set[str] = set()
    for pose_id, body in data["poses"].items():
        loc: Loc = ("poses", str(pose_id))
        if not isinstance(body, dict):
            errors.append(RhymeError(path, format_loc(loc), "expected a mapping", None))
            refused.add(str(pose_id))
            continue
        try:
            poses[str(pose_id)] = Pose.model_validate({**body, "id": str(pose_id)})
        except ValidationError as exc:
            errors.extend(validation_errors(path, exc, node, loc, f"pose {str(pose_id)!r}"))
            refused.add(str(pose_id))
    fixes, fix_errors = _load_fixes(path, data, node)
    return poses, fixes, errors + fix_errors, refused
