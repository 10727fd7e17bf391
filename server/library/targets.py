"""The vocabulary a pose's target is written in: the arm measures (shoulder, elbow, reach,
across), the ranges each arm must be in, the assignments of those ranges to the two arms,
and the keys of the fixes a therapist and a child hear ("arm_higher", "roll_faster"...).

The pose library (server/library/poses.py) builds its targets in it and checks that its phrase table
has a sentence for every fix key; the similarity (server/vision/recognition/similarity.py) measures a
skeleton against it. At the bottom of the layers (docs/design.md): both import it, it imports
neither.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Measure = Literal["shoulder", "elbow", "reach", "across"]
MEASURES: tuple[Measure, ...] = ("shoulder", "elbow", "reach", "across")
Side = Literal["right", "left"]
SIDES: tuple[Side, ...] = ("right", "left")
Range = tuple[float, float]

# Fix keys, by measure and direction ("low": under the range): the phrase table in the
# pose library has a sentence for each (server/library/poses.py checks it); the similarity
# (server/vision/recognition/similarity.py) names them.
FIX_WORDS: dict[tuple[Measure, str], tuple[str, str]] = {
    # (measure, direction) -> (one arm, both arms)
    ("shoulder", "low"): ("arm_higher", "arms_higher"),
    ("shoulder", "high"): ("arm_lower", "arms_lower"),
    ("elbow", "low"): ("elbow_bend", "elbows_bend"),
    ("elbow", "high"): ("elbow_straighten", "elbows_straighten"),
    ("reach", "low"): ("arm_stretch", "arms_stretch"),
    ("reach", "high"): ("arm_forward_more", "arms_forward_more"),
    ("across", "low"): ("arm_across", "arms_across"),
    ("across", "high"): ("arm_out", "arms_out"),
}
ROLLING_FIXES: tuple[str, ...] = ("roll_faster", "roll_slower", "roll_steady", "roll_round")
# Any other movement: too few times, too small, or not yet like the robot's.
MOVEMENT_FIXES: tuple[str, ...] = ("move_more", "move_bigger", "move_like_me")
FIX_KEYS: tuple[str, ...] = tuple(
    sorted(
        {f"{side}_{one}" for one, _ in FIX_WORDS.values() for side in ("right", "left")}
        | {both for _, both in FIX_WORDS.values()}
        | set(ROLLING_FIXES)
        | set(MOVEMENT_FIXES)
    )
)


@dataclass(frozen=True)
class ArmTarget:
    """The ranges one arm must be in (None: that measure does not matter)."""

    shoulder: Range | None = None
    elbow: Range | None = None
    reach: Range | None = None
    across: Range | None = None

    def range_of(self, measure: Measure) -> Range | None:
        """The range of ``measure``, if it matters."""
        ranges: dict[Measure, Range | None] = {
            "shoulder": self.shoulder,
            "elbow": self.elbow,
            "reach": self.reach,
            "across": self.across,
        }
        return ranges[measure]


@dataclass(frozen=True)
class PoseTarget:
    """A pose's target: the (right arm, left arm) assignments that count, any one of them.

    A symmetric pose has one assignment; "either hand" poses have two (each arm in turn).
    """

    assignments: tuple[tuple[ArmTarget, ArmTarget], ...]

    def fix_keys(self) -> tuple[str, ...]:
        """The fix keys the similarity can name against this target, sorted: an arm's own for
        each measure it is judged on, both arms' for a measure both are judged on."""
        keys: set[str] = set()
        for right, left in self.assignments:
            for measure in MEASURES:
                judged = [
                    side
                    for side, arm in zip(SIDES, (right, left), strict=True)
                    if arm.range_of(measure) is not None
                ]
                for direction in ("low", "high"):
                    one, both = FIX_WORDS[(measure, direction)]
                    keys |= {f"{side}_{one}" for side in judged}
                    if len(judged) == 2:
                        keys.add(both)
        return tuple(sorted(keys))

    def allowing_mirror(self) -> PoseTarget:
        """The same target with every assignment's arms swapped as well."""
        swapped = tuple((left, right) for right, left in self.assignments)
        return PoseTarget(tuple(dict.fromkeys(self.assignments + swapped)))
