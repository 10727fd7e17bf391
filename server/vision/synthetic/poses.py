"""The arm drawings of *Mains en l'air*'s static poses, and the negatives that must give `none`.

Each arm drawing gives one arm's elbow and wrist with natural variation: angles for free
arms, wrist targets on the body for contact poses; a :class:`SampleSpec` pairs two of them
(active arm, other arm). The poses' generators (:mod:`.generators`) are built from them;
the negatives (:data:`NEGATIVE_SPECS`) cover what a child does between lines (standing,
T-pose, one arm raised, salutes, hands on the lap, random arm configurations filtered so
none of them looks like a real pose).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from server.vision.skeleton import Joint
from server.vision.synthetic.body import Body, Vec
from server.vision.synthetic.kinematics import (
    direction,
    free_arm,
    frontal_down,
    frontal_up,
    reach,
)

Rng = np.random.Generator
# (rng, body, head points, side, shoulder) -> (elbow, wrist)
ArmFn = Callable[[Rng, Body, dict[str, Vec], int, Vec], tuple[Vec, Vec]]


def _u(rng: Rng, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _lengths(body: Body) -> tuple[float, float]:
    return body.upper_arm, body.forearm


def arm_relaxed(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Hanging at the side: the upper arm a little out, the forearm back in toward the thigh."""
    del hp
    return free_arm(
        s,
        frontal_down(side, _u(rng, 2, 18), _u(rng, -10, 15)),
        frontal_down(side, _u(rng, -12, 8), _u(rng, 0, 35)),
        _lengths(body),
    )


def arm_up(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Raised above the head: straight up with the hands close, or open in a V / Y.

    A "Y" opens each arm up to about 50 degrees from vertical (people asked for "hands up"
    or "the letter Y" do both); elbows straight or a little bent toward the head.
    """
    del hp
    fwd = _u(rng, -10, 22)
    if rng.random() < 0.4:  # straight up, hands meeting over the head (a yoga salute)
        out = _u(rng, -12, 10)
        fore_out = out - _u(rng, 0, 25)
    else:  # a V or a Y
        out = _u(rng, 5, 52)
        fore_out = max(-30.0, out - _u(rng, -8, 30))
    return free_arm(
        s,
        frontal_up(side, out, fwd),
        frontal_up(side, fore_out, fwd + _u(rng, -10, 10)),
        _lengths(body),
    )


def arm_on_head(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Hand on top of the head, elbow out."""
    hw, hh = body.head_width, body.head_height
    target = hp["top"] + np.array(
        [side * _u(rng, 0.15, 0.65) * hw, _u(rng, -0.30, 0.05) * hh, _u(rng, -0.35, 0.35) * hw]
    )
    hint = np.array([side, _u(rng, 0.0, 0.6), _u(rng, -0.4, 0.6)])
    return reach(s, target, hint, _lengths(body))


def arm_on_shoulder(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Hand on its own shoulder (or the top of the upper arm): the arm folded, the elbow
    down, out or a little forward (never raised: that is a wing, not a hand on the
    shoulder; an elbow pointing at the camera would look like an arm held forward)."""
    del hp
    h = body.height
    target = s + h * np.array(
        [side * _u(rng, -0.07, 0.02), _u(rng, -0.06, 0.04), _u(rng, 0.02, 0.09)]
    )
    hint = np.array([side * _u(rng, 0.0, 1.0), -_u(rng, 0.6, 1.0), _u(rng, 0.0, 0.4)])
    return reach(s, target, hint, _lengths(body))


def arm_forward(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Stretched forward, toward the camera, in two shapes. Straight (six in ten): from 30
    degrees under to 35 over the horizontal of the trunk (bent forward in a squat, people
    hold the arms level with the floor, so higher than level with the trunk), straight
    ahead or a little out, the elbow straight or a little bent with the forearm turning in
    (a push, the hands together). A little rounded (four in ten), held about level: the
    elbow 10-25 degrees out from straight ahead, the forearm turning back in by 10-35
    degrees and not rising above the upper arm, so the elbow stays under the definition's
    50 degrees of bend. Rounder arms (a hug, the elbows well out) are left out: seen from
    the front, elbows out and hands in are the look of hands on the hips or on the head,
    and the pose must not take those (rhymes/poses.yaml). Seen from the front both shapes
    are short arms, and reaching forward brings the shoulder points forward and in (see
    ``_shoulder_follows_arm``)."""
    del hp
    a_len, f_len = _lengths(body)
    shape = rng.random()
    if shape < 0.6:  # straight, or a little bent with the forearm turning in (a push)
        # Most people hold the arms level and straight ahead: the draws peak there.
        e, a = float(rng.triangular(60, 95, 125)), float(rng.triangular(58, 90, 105))
        return free_arm(
            s,
            direction(side, e, a),
            direction(
                side, e + _u(rng, -15, 15), min(125.0, a + float(rng.triangular(-10, 5, 40)))
            ),
            (a_len, f_len),
        )
    # A little rounded: the elbow a little out, the forearm turning back in, held level.
    e, a = float(rng.triangular(68, 90, 105)), _u(rng, 65, 80)
    return free_arm(
        s,
        direction(side, e, a),
        direction(side, e + float(rng.triangular(-20, -5, 5)), min(125.0, a + _u(rng, 10, 35))),
        (a_len, f_len),
    )


def arm_low_forward(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Held low in front, more than the definition's 35 degrees under level: reaching down,
    holding something low, the arms swinging forward for balance (kicking a ball)."""
    del hp
    e, a = _u(rng, 10, 60), _u(rng, 35, 110)
    return free_arm(
        s,
        direction(side, e, a),
        direction(side, e + _u(rng, -10, 25), a + _u(rng, -15, 30)),
        _lengths(body),
    )


def arm_crossed(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Forearm across the trunk, the hand on the other side: high (holding the other upper
    arm) or low (over the belly), elbows at the sides or in front, the hand often hidden."""
    del hp
    h = body.height
    target = h * np.array([-side * _u(rng, 0.01, 0.16), -_u(rng, 0.02, 0.26), _u(rng, 0.05, 0.16)])
    hint = np.array([side * _u(rng, -0.2, 1.0), -1.0, _u(rng, 0.0, 1.0)])
    return reach(s, target, hint, _lengths(body))


def arm_on_hip(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Hand on the hip or the waist, elbow out to the side, back or forward.

    The wrist sits at the side of the body between the hip bone's crest (about 5 % of the
    height above the hip joint) and the lowest ribs, from the skin to a hand's width outside it (fingers forward, thumb back, or a
    fist): 8.5-19 % of the height from the midline (half a waist's breadth is about 8 %;
    nearer the midline the hand is on the belly or the lap, not the side). Estimators put the hip joint itself in different places
    (Kinect: higher and narrower), so the target is the waist's side, not the hip joint.
    """
    del hp
    h = body.height
    target = body.pelvis(
        np.array(
            [
                side * _u(rng, 0.085, 0.19) * h,
                -body.torso + _u(rng, 0.045, 0.16) * h,
                _u(rng, -0.06, 0.07) * h,
            ]
        )
    )
    # The elbow out to the side, pulled back (up to about 65 degrees: with the torso turned
    # such an arm is seen end-on, straight in 2D with the hand at the waist) or forward.
    hint = np.array([side, _u(rng, -0.2, 0.5), _u(rng, -2.1, 1.0)])
    return reach(s, target, hint, _lengths(body))


def arm_finger_on_lips(
    rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec
) -> tuple[Vec, Vec]:
    """Index finger at the lips: the wrist a hand's length below or beside the mouth."""
    h = body.height
    tilt = math.radians(_u(rng, 0, 35))
    hand = _u(rng, 0.065, 0.10) * h
    target = hp["mouth"] + np.array(
        [side * hand * math.sin(tilt), -hand * math.cos(tilt), _u(rng, 0.01, 0.05) * h]
    )
    hint = np.array([side * _u(rng, 0.0, 0.6), -1.0, _u(rng, 0.3, 1.0)])
    return reach(s, target, hint, _lengths(body))


def arm_a(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Held down and out (an A)."""
    del hp
    e, a = _u(rng, 20, 60), _u(rng, -20, 40)
    return free_arm(
        s,
        direction(side, e, a),
        direction(side, e + _u(rng, 0, 20), a + _u(rng, 0, 30)),
        _lengths(body),
    )


def arm_t(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Out to the side at shoulder height (a T)."""
    del hp
    e, a = _u(rng, 75, 105), _u(rng, -15, 25)
    return free_arm(
        s,
        direction(side, e, a),
        direction(side, e + _u(rng, -15, 15), a + _u(rng, -10, 15)),
        _lengths(body),
    )


def arm_salute(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Hand at the brow, elbow out (a military salute)."""
    hw, hh = body.head_width, body.head_height
    target = hp["forehead"] + np.array(
        [side * _u(rng, 0.1, 0.5) * hw, _u(rng, -0.1, 0.15) * hh, _u(rng, 0.0, 0.15) * hw]
    )
    hint = np.array([side, _u(rng, 0.0, 0.5), _u(rng, -0.2, 0.5)])
    return reach(s, target, hint, _lengths(body))


def arm_wave(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Elbow out near shoulder height, forearm up (waving, or "stop")."""
    del hp
    return free_arm(
        s,
        direction(side, _u(rng, 50, 100), _u(rng, -10, 60)),
        frontal_up(side, _u(rng, -25, 30), _u(rng, -10, 20)),
        _lengths(body),
    )


def arm_clasped_low(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Hands together in front of the belly."""
    del hp
    h = body.height
    target = h * np.array([side * _u(rng, -0.01, 0.04), -_u(rng, 0.28, 0.40), _u(rng, 0.06, 0.15)])
    return reach(s, target, np.array([side, -1.0, 0.2]), _lengths(body))


def arm_lap(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Seated, the hand resting on the thigh or the knee, the elbow at the side or out."""
    del hp
    h = body.height
    target = body.hip(side) + body.pelvis(
        h * np.array([side * _u(rng, -0.06, 0.04), _u(rng, -0.02, 0.12), _u(rng, 0.10, 0.30)])
    )
    hint = np.array([side * _u(rng, 0.2, 1.0), -1.0, -_u(rng, 0.0, 0.5)])
    return reach(s, target, hint, _lengths(body))


def arm_behind(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Hands behind the back."""
    del hp
    h = body.height
    target = h * np.array([side * _u(rng, 0.0, 0.05), -_u(rng, 0.26, 0.38), -_u(rng, 0.06, 0.12)])
    return reach(s, target, np.array([side, -1.0, -0.5]), _lengths(body))


def arm_swing(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Swinging while walking: the upper arm down, forward or back, the forearm bent forward."""
    del hp
    swing = _u(rng, -30, 30)
    return free_arm(
        s,
        frontal_down(side, _u(rng, 0, 12), swing),
        frontal_down(side, _u(rng, -8, 8), swing + _u(rng, 0, 45)),
        _lengths(body),
    )


def arm_jog(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Running or jogging: the elbow at the side swinging, the forearm bent forward."""
    del hp
    swing = _u(rng, -35, 35)
    return free_arm(
        s,
        frontal_down(side, _u(rng, 0, 15), swing),
        direction(side, _u(rng, 55, 120), _u(rng, 60, 115)),
        _lengths(body),
    )


def arm_random(rng: Rng, body: Body, hp: dict[str, Vec], side: int, s: Vec) -> tuple[Vec, Vec]:
    """Any reachable arm configuration (the elbow bent at most 150 degrees)."""
    del hp
    upper = direction(side, _u(rng, 0, 180), _u(rng, -60, 150))
    while True:
        fore = direction(side, _u(rng, 0, 180), _u(rng, -60, 150))
        if float(np.dot(upper, fore)) > math.cos(math.radians(150)):
            break
    return free_arm(s, upper, fore, _lengths(body))


@dataclass(frozen=True)
class SampleSpec:
    """How to draw one pose (or one negative): the arms, and what may hide them.

    Attributes:
        active: the arm that makes the pose.
        other: the other arm (the same function for symmetric poses).
        random_side: put the active arm on either side at random; otherwise it is the
            right arm (e.g. finger_on_lips: the left hand is recognised through the mirror).
        occlusion: extra drop probability per joint (foreshortened or hidden points).
        seated: legs folded forward.
        pose_id: the pose this draws (its definition must hold: see :mod:`.generators`);
            None for a negative, which is redrawn while it satisfies any definition.
        yaw_deg: the body's turn away from the camera drawn from this range (either
            direction) instead of the view's usual spread (walking past: side on).
        clear_of_poses: a negative kept clear of every pose's definition by wider margins
            (the random families: "clearly no pose", the near misses have their own).
    """

    active: ArmFn
    other: ArmFn
    random_side: bool = True
    occlusion: dict[Joint, float] = field(default_factory=dict)
    seated: bool = False
    pose_id: str | None = None
    yaw_deg: tuple[float, float] | None = None
    clear_of_poses: bool = False


# Joints that foreshortened or hidden arms lose (the generators' and negatives' occlusions).
ARM_JOINTS = (Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST, Joint.LEFT_ELBOW, Joint.LEFT_WRIST)
WRISTS = (Joint.RIGHT_WRIST, Joint.LEFT_WRIST)

# Negative kinds and their relative weights in the `none` class.
NEGATIVE_SPECS: dict[str, tuple[SampleSpec, float]] = {
    "stand": (SampleSpec(arm_relaxed, arm_relaxed), 16),
    "a_pose": (SampleSpec(arm_a, arm_a), 6),
    "t_pose": (SampleSpec(arm_t, arm_t), 8),
    "one_arm_up": (SampleSpec(arm_up, arm_relaxed), 8),
    "one_arm_side": (SampleSpec(arm_t, arm_relaxed), 4),
    "one_arm_forward": (SampleSpec(arm_forward, arm_relaxed), 4),
    "low_forward": (SampleSpec(arm_low_forward, arm_low_forward), 4),
    "up_and_side": (SampleSpec(arm_up, arm_t), 3),
    "salute": (SampleSpec(arm_salute, arm_relaxed), 5),
    "one_hand_on_head": (SampleSpec(arm_on_head, arm_relaxed), 3),
    "one_hand_on_shoulder": (SampleSpec(arm_on_shoulder, arm_relaxed), 3),
    "one_hand_on_hip": (SampleSpec(arm_on_hip, arm_relaxed), 3),
    "one_arm_across": (SampleSpec(arm_crossed, arm_relaxed), 3),
    "head_and_hip": (SampleSpec(arm_on_head, arm_on_hip), 2),
    "up_and_hip": (SampleSpec(arm_up, arm_on_hip), 2),
    "wave": (SampleSpec(arm_wave, arm_relaxed), 5),
    "clasped_low": (SampleSpec(arm_clasped_low, arm_clasped_low), 3),
    "seated_lap": (SampleSpec(arm_lap, arm_lap, seated=True), 5),
    "behind_back": (SampleSpec(arm_behind, arm_behind, occlusion=dict.fromkeys(WRISTS, 0.5)), 2),
    "walk_past": (SampleSpec(arm_swing, arm_swing, yaw_deg=(55.0, 90.0)), 4),
    "jog": (SampleSpec(arm_jog, arm_jog), 4),
    "random": (SampleSpec(arm_random, arm_random, clear_of_poses=True), 5),
    "random_one_arm": (SampleSpec(arm_random, arm_relaxed, clear_of_poses=True), 3),
}


def is_asymmetric(spec: SampleSpec) -> bool:
    """Whether the two arms do different things (so the pose and its mirror differ)."""
    return spec.active is not spec.other
