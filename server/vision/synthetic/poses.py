"""The static poses of *Mains en l'air*, and the negative poses that must give `none`.

Each pose is a pair of arm generators (active arm, other arm) drawn with natural
variation: angles for free arms, wrist targets on the body for contact poses. Negatives
cover what a child does between lines (standing, T-pose, one arm raised, salutes, hands on
the lap, random arm configurations filtered so none of them looks like a real pose).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from server.vision.skeleton import NUM_JOINTS, Joint, Skeleton
from server.vision.synthetic.body import (
    LEFT,
    RIGHT,
    Body,
    Vec,
    ViewRange,
    head_points,
    render,
    sample_body,
    sample_camera,
    sample_head,
    sample_noise,
)
from server.vision.synthetic.definitions import satisfied
from server.vision.synthetic.kinematics import (
    assemble,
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
    (a push, the hands together). Rounded (four in ten), held about level (25 under to 22
    over): the elbow out to the side, 10-40 degrees off straight ahead, the forearm turning
    back in by 15-55 degrees and a little under or over the upper arm, so the hand is ahead
    of the shoulder or nearer the midline (a hug, holding a big ball; the elbow bent up to
    about 60 degrees). Seen from the front both are short arms, and reaching forward brings
    the shoulder points forward and in (see ``_shoulder_follows_arm``)."""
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
    # Rounded: the elbow out, the forearm turning back in (a hug), held about level.
    e, a = float(rng.triangular(65, 90, 112)), _u(rng, 50, 80)
    return free_arm(
        s,
        direction(side, e, a),
        direction(side, e + float(rng.triangular(-30, 0, 20)), min(130.0, a + _u(rng, 15, 55))),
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
class PoseSpec:
    """How to draw one pose.

    Attributes:
        active: the arm that makes the pose.
        other: the other arm (the same function for symmetric poses).
        random_side: put the active arm on either side at random; otherwise it is the
            right arm (e.g. finger_on_lips: the left hand is recognised through the mirror).
        occlusion: extra drop probability per joint (foreshortened or hidden points).
        seated: legs folded forward.
        pose_id: the pose this draws (its definition in :mod:`.definitions` must hold);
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


# Share of people twisting the shoulders over the hips, and how far (the features hold no
# hip, so a twist shows only through what rests on the pelvis: hands on the hips, the lap).
TWIST_SHARE = 0.35
MAX_TWIST_DEG = 45.0
_ARM_JOINTS = (Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST, Joint.LEFT_ELBOW, Joint.LEFT_WRIST)
_WRISTS = (Joint.RIGHT_WRIST, Joint.LEFT_WRIST)

# Pose id -> how to draw it. Every pose of rhymes/poses.yaml with `kind: static` has one
# (tests/vision/test_pose_definitions.py checks it), and its definition in .definitions.
POSE_SPECS: dict[str, PoseSpec] = {
    "hands_up": PoseSpec(arm_up, arm_up, pose_id="hands_up"),
    "hands_on_head": PoseSpec(arm_on_head, arm_on_head, pose_id="hands_on_head"),
    "hands_on_shoulders": PoseSpec(arm_on_shoulder, arm_on_shoulder, pose_id="hands_on_shoulders"),
    "arms_forward": PoseSpec(
        arm_forward, arm_forward, occlusion=dict.fromkeys(_ARM_JOINTS, 0.08), pose_id="arms_forward"
    ),
    # Crossed arms hide a hand (or both) under the other arm.
    "arms_crossed": PoseSpec(
        arm_crossed, arm_crossed, occlusion=dict.fromkeys(_WRISTS, 0.2), pose_id="arms_crossed"
    ),
    "hands_on_hips": PoseSpec(arm_on_hip, arm_on_hip, pose_id="hands_on_hips"),
    "finger_on_lips": PoseSpec(
        arm_finger_on_lips, arm_relaxed, random_side=False, pose_id="finger_on_lips"
    ),
}

# Negative kinds and their relative weights in the `none` class.
NEGATIVE_SPECS: dict[str, tuple[PoseSpec, float]] = {
    "stand": (PoseSpec(arm_relaxed, arm_relaxed), 16),
    "a_pose": (PoseSpec(arm_a, arm_a), 6),
    "t_pose": (PoseSpec(arm_t, arm_t), 8),
    "one_arm_up": (PoseSpec(arm_up, arm_relaxed), 8),
    "one_arm_side": (PoseSpec(arm_t, arm_relaxed), 4),
    "one_arm_forward": (PoseSpec(arm_forward, arm_relaxed), 4),
    "low_forward": (PoseSpec(arm_low_forward, arm_low_forward), 4),
    "up_and_side": (PoseSpec(arm_up, arm_t), 3),
    "salute": (PoseSpec(arm_salute, arm_relaxed), 5),
    "one_hand_on_head": (PoseSpec(arm_on_head, arm_relaxed), 3),
    "one_hand_on_shoulder": (PoseSpec(arm_on_shoulder, arm_relaxed), 3),
    "one_hand_on_hip": (PoseSpec(arm_on_hip, arm_relaxed), 3),
    "one_arm_across": (PoseSpec(arm_crossed, arm_relaxed), 3),
    "head_and_hip": (PoseSpec(arm_on_head, arm_on_hip), 2),
    "up_and_hip": (PoseSpec(arm_up, arm_on_hip), 2),
    "wave": (PoseSpec(arm_wave, arm_relaxed), 5),
    "clasped_low": (PoseSpec(arm_clasped_low, arm_clasped_low), 3),
    "seated_lap": (PoseSpec(arm_lap, arm_lap, seated=True), 5),
    "behind_back": (PoseSpec(arm_behind, arm_behind, occlusion=dict.fromkeys(_WRISTS, 0.5)), 2),
    "walk_past": (PoseSpec(arm_swing, arm_swing, yaw_deg=(55.0, 90.0)), 4),
    "jog": (PoseSpec(arm_jog, arm_jog), 4),
    "random": (PoseSpec(arm_random, arm_random, clear_of_poses=True), 5),
    "random_one_arm": (PoseSpec(arm_random, arm_relaxed, clear_of_poses=True), 3),
}


def _shoulder_follows_arm(
    rng: Rng, body: Body, side: int, shoulder: Vec, elbow: Vec, wrist: Vec
) -> tuple[Vec, tuple[Vec, Vec]]:
    """Move the shoulder point as a raised arm moves it, carrying the arm along.

    Raising an arm lifts the shoulder, and overhead the estimator's shoulder point slides
    toward the neck: on real skeletons with both hands up the shoulder width is about a
    quarter narrower than standing (measured on the pose-classification-kit). Reaching
    forward brings the shoulder forward and in (the shoulder blade protracts).
    """
    a, b = body.upper_arm, body.forearm
    rise = float(np.clip((wrist[1] - shoulder[1]) / (a + b), 0.0, 1.0))
    upper = (elbow - shoulder) / a
    overhead = float(np.clip((upper[1] - 0.3) / 0.7, 0.0, 1.0))  # from ~20 deg over horizontal
    # Reaching forward protracts the shoulder blade: the shoulder joint comes forward and
    # in around the rib cage, so arms held out in front have narrower shoulders (up to
    # about a quarter), from the wrist half an arm's length in front of the shoulder on.
    forward = float(np.clip(((wrist[2] - shoulder[2]) / (a + b) - 0.5) / 0.4, 0.0, 1.0))
    shift = np.array(
        [
            # Kinect's shoulder joints do not slide in at all: the range starts at 0.
            -side * overhead * _u(rng, 0.0, 0.22) * body.shoulder_width
            - side * forward * _u(rng, 0.0, 0.12) * body.shoulder_width,
            # Shrugging while reaching up: up to a third of a shoulder width (Kinect-like
            # shoulder joints rise with the arm).
            rise * _u(rng, 0.0, 0.07) * body.height,
            forward * _u(rng, 0.0, 0.03) * body.height,
        ]
    )
    return shoulder + shift, (elbow + shift, wrist + shift)


def _estimator_style(rng: Rng, body: Body, joints: Vec) -> Vec:
    """Where different estimators put the points: a 2D model's nose is the nose, Kinect's
    (head joint) sits up to a third of a head higher and back toward the head's centre."""
    out = joints.copy()
    if rng.random() < 0.35:
        out[Joint.NOSE] += np.array(
            [0.0, _u(rng, 0.05, 0.35) * body.head_height, -_u(rng, 0.0, 0.4) * body.head_width]
        )
    return out


def is_asymmetric(spec: PoseSpec) -> bool:
    """Whether the two arms do different things (so the pose and its mirror differ)."""
    return spec.active is not spec.other


def sample_pose(
    rng: Rng,
    spec: PoseSpec,
    *,
    child_fraction: float = 0.5,
    view: ViewRange | None = None,
    active_side: int | None = None,
) -> Skeleton:
    """One random person making a pose, seen by a random camera, as a COCO-18 Skeleton.

    A pose is redrawn (up to 50 times) until it satisfies its definition, a negative until
    it satisfies none (see :mod:`.definitions`). ``active_side`` (RIGHT or LEFT) puts the
    active arm on that side; by default it follows ``spec.random_side``.
    """
    body = sample_body(rng, child_fraction)
    if rng.random() < TWIST_SHARE:
        # Twisting at the waist: the shoulders turn, the hands on the hips stay put.
        body = replace(body, twist=math.radians(_u(rng, -MAX_TWIST_DEG, MAX_TWIST_DEG)))
    head = sample_head(rng)
    hp = head_points(body, head)
    if active_side is None:
        active_side = LEFT if spec.random_side and rng.random() < 0.5 else RIGHT
    for _ in range(50):
        shoulders = {
            side: body.shoulder(side) + body.height * rng.normal(0.0, 0.008, size=3)
            for side in (RIGHT, LEFT)
        }
        arms: dict[int, tuple[Vec, Vec]] = {}
        for side in (RIGHT, LEFT):
            fn = spec.active if side == active_side else spec.other
            elbow, wrist = fn(rng, body, hp, side, shoulders[side])
            shoulders[side], arms[side] = _shoulder_follows_arm(
                rng, body, side, shoulders[side], elbow, wrist
            )
        joints = assemble(body, head, arms, shoulders, seated=spec.seated)
        poses = satisfied(body, hp, joints, loose=spec.clear_of_poses)
        if (spec.pose_id in poses) if spec.pose_id is not None else not poses:
            break
    joints = _estimator_style(rng, body, joints)
    cam = sample_camera(rng, body, view, yaw_deg=spec.yaw_deg)
    extra = np.zeros(NUM_JOINTS)
    for joint, p in spec.occlusion.items():
        extra[joint] = p
    return render(joints, cam, sample_noise(rng), rng, extra)
