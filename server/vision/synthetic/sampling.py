"""Drawing one synthetic person making a pose (or a negative), seen by a random camera.

Takes a :class:`~.poses.SampleSpec` (the arms) and a random generator; gives a COCO-18
:class:`~server.vision.skeleton.Skeleton`, redrawn until it satisfies the pose's definition
(a negative until it satisfies none: :func:`.generators.satisfied`), with what estimators
do to the points (shoulders that follow the arm, Kinect's nose).
"""

from __future__ import annotations

import math
from dataclasses import replace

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
from server.vision.synthetic.generators import satisfied
from server.vision.synthetic.kinematics import assemble
from server.vision.synthetic.poses import Rng, SampleSpec


def _u(rng: Rng, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


# Share of people twisting the shoulders over the hips, and how far (the features hold no
# hip, so a twist shows only through what rests on the pelvis: hands on the hips, the lap).
TWIST_SHARE = 0.35
MAX_TWIST_DEG = 45.0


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
            [
                0.0,
                _u(rng, 0.05, 0.35) * body.head_height,
                -_u(rng, 0.0, 0.4) * body.head_width,
            ]
        )
    return out


def sample_pose(
    rng: Rng,
    spec: SampleSpec,
    *,
    child_fraction: float = 0.5,
    view: ViewRange | None = None,
    active_side: int | None = None,
) -> Skeleton:
    """One random person making a pose, seen by a random camera, as a COCO-18 Skeleton.

    A pose is redrawn (up to 50 times) until it satisfies its definition, a negative until
    it satisfies none (see :mod:`.generators`). ``active_side`` (RIGHT or LEFT) puts the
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
