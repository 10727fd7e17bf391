"""Robot gestures: keyframes of Pepper's joints, checked against its envelope.

Takes ``rhymes/gestures.yaml`` (the gestures made outside the lines, e.g. the
attention-getters' wave); gives :class:`Gesture` values, the form poses and lines write
their gestures in too, and the robot's backends play.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import Field, ValidationError, model_validator

from server.library.files import RhymeError, Strict, read_yaml, validation_errors
from server.safety.envelope import check_keyframes

GESTURES_FILE = "gestures.yaml"  # gestures outside the lines (e.g. the attention-getters' wave)


class Keyframe(Strict):
    """Joint angles (radians; hands 0..1) the robot reaches at ``t`` seconds."""

    t: float = Field(gt=0, description="seconds from the start of the gesture")
    angles: dict[str, float] = Field(min_length=1)


class Gesture(Strict):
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


def load_gestures(path: Path) -> tuple[dict[str, Gesture], list[RhymeError]]:
    """Read the gestures made outside the lines; each broken one is refused alone.

    Returns:
        (gestures by name, errors); none and no error when the file does not exist.
    """
    if not path.is_file():
        return {}, []
    try:
        data, node = read_yaml(path)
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
            errors.extend(validation_errors(path, exc, node, ("gestures", str(name))))
    return gestures, errors
