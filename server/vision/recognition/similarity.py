"""How close a held skeleton is to a pose's target, and what to fix first.

A pose's target (``target`` in rhymes/poses.yaml, next to its ``definition``) gives, per
arm, ranges of three 2D measures taken in the body frame of
:func:`server.vision.recognition.features.to_body_frame` (neck origin, shoulder line level, shoulder
widths):

- ``shoulder``: the upper arm's direction from the torso, degrees: 0 hanging along the body,
  90 level, 180 straight up (unsigned: out to the side and forward read the same);
- ``elbow``: the elbow's bend, degrees: 0 straight, 180 folded;
- ``reach``: the shoulder-to-wrist length seen in the image, in shoulder widths (an arm
  pointing at the camera looks short: the only 2D sign of "forward");
- ``across``: how far the wrist is past the body's midline toward the other side, in
  shoulder widths, negative on its own side (crossed arms against hands on the hips, which
  the two angles alone barely tell apart).

Each measure inside its range scores 1, and falls linearly to 0 at :data:`TOLERANCE` outside
it; the pose's score averages the measures' mean and their worst (over the measures that can
be judged), so a pose is only as close as its furthest part lets it be: one arm right and
the other hanging is not "three quarters there". A skeleton that
cannot be judged (no shoulders, an elbow missing) gives None, never a guess.

Sides are the child's own: ``right`` is the child's right arm (COCO's right_* joints,
which a child facing the camera shows on the image's left), so "Raise your left arm" means
the arm the child calls left, whatever the image does. Mirroring (when the pose allows it)
swaps the two arms' targets and keeps the better match, which is exactly the score of the
mirrored skeleton.

The rolling movement has no held pose: :func:`rolling_similarity` scores the rolling's
speed, regularity and shape from the details of
:class:`server.vision.recognition.movement.RollingHandsRecogniser`.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from server.library.targets import (
    FIX_WORDS,
    MEASURES,
    SIDES,
    ArmTarget,
    Measure,
    PoseTarget,
    Range,
    Side,
)
from server.vision.recognition.features import to_body_frame
from server.vision.skeleton import ARMS, Joint, Skeleton

logger = logging.getLogger(__name__)


# How far outside its range a measure scores 0: a quarter turn for an angle (an arm level
# when it should be up), a whole arm's apparent length for the reach.
TOLERANCE: dict[Measure, float] = {"shoulder": 90.0, "elbow": 90.0, "reach": 1.2, "across": 0.8}
# The other arm counts as off "the same way" (a plural fix: "both arms higher") when its
# miss on the same measure is at least this share of the worst one.
PLURAL_SHARE = 0.5


@dataclass(frozen=True)
class Likeness:
    """How close a skeleton (or a rolling) came to the target.

    Attributes:
        score: 0..1, 1 the target itself.
        fix: the body part furthest off as a fix key (see :data:`FIX_KEYS`), None when
            nothing is off.
    """

    score: float
    fix: str | None


ArmMeasures = dict[Measure, float]


def arm_measures(sk: Skeleton) -> dict[Side, ArmMeasures] | None:
    """Each arm's measures (only those its visible joints allow); None without a body frame."""
    if sk.point(Joint.RIGHT_SHOULDER) is None or sk.point(Joint.LEFT_SHOULDER) is None:
        return None  # one shoulder alone gives no torso to measure an arm from
    pts = to_body_frame(sk, ARMS)
    if pts is None:
        return None
    out: dict[Side, ArmMeasures] = {}
    for side, (s, e, w) in zip(SIDES, (pts[0:3], pts[3:6]), strict=True):
        m: ArmMeasures = {}
        if not np.isnan(e).any():
            upper = e - s
            m["shoulder"] = _angle_deg(np.array([0.0, 1.0]), upper)  # y is down the torso
            if not np.isnan(w).any():
                m["elbow"] = _angle_deg(upper, w - e)
        if not np.isnan(w).any():
            m["reach"] = float(np.hypot(*(w - s)))
            # The shoulder's side of the neck is its own side, whichever way the child faces.
            m["across"] = float(-np.sign(s[0]) * w[0])
        out[side] = m
    return out


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    na, nb = float(np.hypot(*a)), float(np.hypot(*b))
    if na < 1e-9 or nb < 1e-9:
        return 0.0
    c = float(np.dot(a, b)) / (na * nb)
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


@dataclass(frozen=True)
class _Miss:
    side: Side
    measure: Measure
    direction: str  # "low" or "high"
    share: float  # the miss over its tolerance (0 inside the range)


def _misses(
    measures: dict[Side, ArmMeasures], assignment: tuple[ArmTarget, ArmTarget]
) -> list[_Miss] | None:
    misses: list[_Miss] = []
    for side, target in zip(SIDES, assignment, strict=True):
        judged = 0
        for measure in MEASURES:
            bounds = target.range_of(measure)
            if bounds is None or measure not in measures[side]:
                continue
            judged += 1
            value, (lo, hi) = measures[side][measure], bounds
            if value < lo:
                misses.append(_Miss(side, measure, "low", (lo - value) / TOLERANCE[measure]))
            elif value > hi:
                misses.append(_Miss(side, measure, "high", (value - hi) / TOLERANCE[measure]))
            else:
                misses.append(_Miss(side, measure, "low", 0.0))
        wanted = any(target.range_of(m) is not None for m in MEASURES)
        if wanted and judged == 0:
            return None  # an arm the target needs shows nothing to judge
    return misses


def _fix(misses: list[_Miss]) -> str | None:
    worst = max(misses, key=lambda m: m.share)
    if worst.share <= 0.0:
        return None
    one, both = FIX_WORDS[(worst.measure, worst.direction)]
    other = [
        m
        for m in misses
        if m.side != worst.side and m.measure == worst.measure and m.direction == worst.direction
    ]
    if other and other[0].share >= PLURAL_SHARE * worst.share:
        return both
    return f"{worst.side}_{one}"


def likeness(sk: Skeleton, target: PoseTarget, *, mirror_ok: bool) -> Likeness | None:
    """How close ``sk`` is to ``target``; None when it cannot be judged.

    Args:
        sk: the child's skeleton, image pixels.
        target: the pose's target.
        mirror_ok: the mirror image of the pose counts too (the better match is kept).
    """
    measures = arm_measures(sk)
    if measures is None:
        return None
    best: Likeness | None = None
    for assignment in (target.allowing_mirror() if mirror_ok else target).assignments:
        misses = _misses(measures, assignment)
        if not misses:
            continue
        parts = [max(0.0, 1.0 - m.share) for m in misses]
        score = (sum(parts) / len(parts) + min(parts)) / 2.0
        if best is None or score > best.score:
            best = Likeness(round(score, 3), _fix(misses))
    return best


# ----- the rolling movement ---------------------------------------------------------------
# A rolling this many octaves off the target speed scores 0 on speed (twice too slow is
# halfway).
SPEED_OCTAVES = 2.0
# The share of the wrists' motion one rhythm explains: under the first nothing is regular,
# from the second on it is a steady rolling.
REGULARITY: Range = (0.1, 0.5)


def rolling_similarity(details: dict[str, float], hz: Range) -> Likeness | None:
    """The rolling's speed, regularity and shape against a target speed range ``hz``.

    Args:
        details: :attr:`server.vision.recognition.movement.RollingHandsRecogniser.last_details` (empty
            when the window had too few usable frames: None).
        hz: the turns per second that count as the target speed.

    Returns:
        The mean of three parts (speed, regularity, shape: loops open, equal and half a turn
        apart), the weakest one named as the fix.
    """
    if not details:
        return None
    freq = details["freq_hz"]
    lo, hi = hz
    if freq <= 0:
        speed, speed_fix = 0.0, "roll_faster"
    elif freq < lo:
        speed, speed_fix = max(0.0, 1.0 - math.log2(lo / freq) / SPEED_OCTAVES), "roll_faster"
    elif freq > hi:
        speed, speed_fix = max(0.0, 1.0 - math.log2(freq / hi) / SPEED_OCTAVES), "roll_slower"
    else:
        speed, speed_fix = 1.0, "roll_faster"
    share = details["explained_share"]
    regular = float(np.clip((share - REGULARITY[0]) / (REGULARITY[1] - REGULARITY[0]), 0, 1))
    shape = float(
        np.mean([details[k] for k in ("amplitude", "roundness", "balance", "opposition")])
    )
    parts = [(speed, speed_fix), (regular, "roll_steady"), (shape, "roll_round")]
    score = sum(p for p, _ in parts) / len(parts)
    weakest, fix = min(parts, key=lambda p: p[0])
    return Likeness(round(score, 3), fix if weakest < 1.0 else None)


# ----- the other movements ----------------------------------------------------------------
def movement_similarity(details: dict[str, float]) -> Likeness | None:
    """How close a movement came, from its recogniser's window (``last_details``, the keys
    of server/vision/recognition/moves/window.py): how many times of the times needed, how
    big of the size needed, and the window's own score (every part of the definition).

    Returns:
        The mean of the parts measured and the fix: of the times and the size, the one
        furthest off (``move_more``, ``move_bigger``: a child told what to change), else,
        while the movement is not yet the definition's, ``move_like_me``; None when the
        window had too few frames.
    """
    if not details:
        return None
    parts: list[tuple[float, str]] = []
    for have, need, key in (
        ("reps", "reps_needed", "move_more"),
        ("amplitude_sw", "amplitude_needed_sw", "move_bigger"),
    ):
        got, wanted = details.get(have), details.get(need)
        if got is not None and wanted and math.isfinite(got) and math.isfinite(wanted):
            parts.append((float(np.clip(got / wanted, 0.0, 1.0)), key))
    score = details.get("score", 0.0)
    whole = float(np.clip(score, 0.0, 1.0)) if math.isfinite(score) else 0.0
    fix: str | None = None
    if parts and min(p for p, _ in parts) < 1.0:
        fix = min(parts, key=lambda p: p[0])[1]
    elif whole < 1.0:
        fix = "move_like_me"
    everything = [p for p, _ in parts] + [whole]
    return Likeness(round(sum(everything) / len(everything), 3), fix)
