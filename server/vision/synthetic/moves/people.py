"""Synthetic clips of the library's movements beyond the moulinet, one generator each.

Each generator draws one take of its movement as rhymes/poses.yaml defines it, with the
spread a real population shows: a child's or an adult's proportions and size in the image
(:func:`~server.vision.synthetic.body.sample_person`), tempo (and a tempo that wanders a
little within the take), amplitude, one arm or both where the definition allows, the
take mirrored half the time (so a one-handed movement is made with either hand, and an
alternating one starts with either side), frame rates of 10-30 a second with jitter, the
estimator's noise and lost frames, a wrist lost for a few frames now and then, and the
legs or a hand sometimes out of the image. A take starts with the person standing still
(1-3 s, ``lead_s``) before the movement comes.

Whole-body movements (jump, march, jumping jacks, bow, touch toes) move the hips, knees and
ankles: the body is placed in a fixed frame, the standing body's (origin at the standing
neck, x to the person's left, y up, z forward; see body.py), with the trunk pivoting about
the hips, the pelvis moving and each leg a two-bone chain from its hip to its foot (the
foot planted on the floor or lifted); the camera is drawn as for every clip and then
moved back far enough for the whole body, and the room the movement needs, to fit in the
image (a few takes cut the ankles off).

Every generator returns a :class:`~server.vision.synthetic.clips.Sequence` labelled
with the movement's pose id; its ``kind`` is ``"<label>/<variant>"`` (e.g. ``clap/side``).
The arguments are those of the rolling-hands generator: ``duration`` is how long the
movement goes on after the still start (lengthened where the definition needs more
repetitions than fit), ``view`` the viewpoints.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from server.library.shipped import movement_pose_id
from server.vision.skeleton import MIRROR_PERMUTATION, NUM_JOINTS, Joint, Skeleton
from server.vision.synthetic.body import (
    LEFT,
    RIGHT,
    Body,
    Camera,
    Head,
    Noise,
    Vec,
    ViewRange,
    head_points,
    render,
    rot_x,
    sample_noise,
    sample_person,
)
from server.vision.synthetic.clips import MOVEMENT_VIEW, Sequence
from server.vision.synthetic.kinematics import (
    assemble,
    reach,
)
from server.vision.synthetic.poses import arm_relaxed

Rng = np.random.Generator
Arms = dict[int, tuple[Vec, Vec]]


class MoveGenerator(Protocol):
    """A movement's generator: one take, ``duration`` seconds of movement after a still
    start of ``lead_s`` seconds (drawn from the range)."""

    def __call__(
        self,
        rng: Rng,
        duration: float = 3.0,
        view: ViewRange | None = None,
        *,
        lead_s: tuple[float, float] = ...,
    ) -> Sequence: ...


# The still start of a take: the person stands still this long before the movement.
LEAD_S: tuple[float, float] = (1.0, 3.0)
# Share of takes framed so that part of the body the movement uses is out of the image.
P_CUT = 0.15
# Share of takes losing one wrist for a few frames (an estimator's miss, a blurred hand).
P_WRIST_LOST = 0.3
GRAVITY = 9.81
_UPPER = [
    Joint.NOSE,
    Joint.NECK,
    Joint.RIGHT_SHOULDER,
    Joint.RIGHT_ELBOW,
    Joint.RIGHT_WRIST,
    Joint.LEFT_SHOULDER,
    Joint.LEFT_ELBOW,
    Joint.LEFT_WRIST,
    Joint.RIGHT_EYE,
    Joint.LEFT_EYE,
    Joint.RIGHT_EAR,
    Joint.LEFT_EAR,
]
_LEGS = [
    Joint.RIGHT_HIP,
    Joint.RIGHT_KNEE,
    Joint.RIGHT_ANKLE,
    Joint.LEFT_HIP,
    Joint.LEFT_KNEE,
    Joint.LEFT_ANKLE,
]


def _u(rng: Rng, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _smooth(x: float) -> float:
    """0 before 0, 1 after 1, an S between (smoothstep)."""
    x = min(max(x, 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


def _rise(phase: float) -> float:
    """0 at whole cycles, 1 half-way: one smooth out-and-back per cycle."""
    return 0.5 - 0.5 * math.cos(2.0 * math.pi * phase)


def _lengths(body: Body) -> tuple[float, float]:
    return body.upper_arm, body.forearm


def _shoulders(body: Body) -> dict[int, Vec]:
    return {side: body.shoulder(side) for side in (RIGHT, LEFT)}


def _tempo(rng: Rng, freq: float) -> Callable[[float], float]:
    """Cycles done after ``tau`` seconds at about ``freq`` a second: the tempo wanders up to
    15 % within the take, as a person's does, and never stops."""
    wobble = _u(rng, 0.0, 0.15) * freq
    omega = 2.0 * math.pi * _u(rng, 0.15, 0.5)
    c = _u(rng, 0.0, 2.0 * math.pi)

    def cycles(tau: float) -> float:
        return freq * tau + wobble / omega * (math.sin(omega * tau + c) - math.sin(c))

    return cycles


# --- the person and the camera -------------------------------------------------------------


@dataclass(frozen=True)
class _Person:
    body: Body
    head: Head
    cam: Camera
    noise: Noise
    rest: Arms
    # Where the standing body's feet are (the floor), in the standing body's frame.
    ankles: dict[int, Vec]


def _fit(rng: Rng, cam: Camera, top: float, bottom: float, margin_px: float = 8.0) -> Camera:
    """The camera moved back (if need be) and aimed so that the heights from ``top`` down to
    ``bottom`` (metres, from the standing neck, up positive) fit in the image."""
    w, h = cam.image_size
    top, bottom = top * 1.12, bottom * 1.12  # room for the camera's pitch and the noise
    span = top - bottom
    need = cam.focal * span / (h - 2 * margin_px)
    distance = max(cam.distance, need * _u(rng, 1.0, 1.25))
    px = cam.focal / distance
    lo, hi = margin_px + px * top, h - margin_px + px * bottom
    neck_v = _u(rng, lo, hi) if hi > lo else (lo + hi) / 2
    return dataclasses.replace(cam, distance=distance, neck_px=(cam.neck_px[0], neck_v))


def _person(
    rng: Rng,
    view: ViewRange | None,
    *,
    top: float,
    bottom: float,
    whole_body: bool,
    child_fraction: float = 0.5,
) -> tuple[_Person, bool]:
    """A person, the viewpoint on them, the estimator's noise and their arms at rest.

    ``top`` and ``bottom`` are the heights (in body heights from the neck) the movement
    spans; the camera is aimed to show them, except in a share :data:`P_CUT` of takes
    (returned True) where it is left as drawn (an arm movement: often no legs, sometimes a
    hand leaving the top) or, for a whole-body movement, the ankles are cut off.
    """
    body, head, cam = sample_person(rng, view or MOVEMENT_VIEW, child_fraction)
    cut = bool(rng.random() < P_CUT)
    hgt = body.height
    if whole_body:
        # Cut: the image ends between the knees and the ankles.
        low = -(body.torso + body.thigh + (0.4 * body.shin if cut else body.shin + 0.03))
        cam = _fit(rng, cam, top * hgt, low)
    elif not cut:
        cam = _fit(rng, cam, top * hgt, bottom * hgt)
    noise = sample_noise(rng)
    if whole_body:
        # The legs are what the movement is: nobody jumps behind a table.
        p = noise.p_missing.copy()
        p[_LEGS] = np.minimum(p[_LEGS], 0.02)
        noise = Noise(noise.jitter, p)
    hp = head_points(body, head)
    rest = {side: arm_relaxed(rng, body, hp, side, body.shoulder(side)) for side in (RIGHT, LEFT)}
    ankles = {
        side: body.hip(side) + np.array([0.0, -(body.thigh + body.shin), 0.0])
        for side in (RIGHT, LEFT)
    }
    return _Person(body, head, cam, noise, rest, ankles), cut


# --- the whole body ------------------------------------------------------------------------


def _figure(
    p: _Person,
    arms: Arms,
    *,
    bend: float = 0.0,
    pelvis: Vec | None = None,
    feet: dict[int, Vec] | None = None,
    head_pitch: float = 0.0,
) -> Vec:
    """All 18 joints in the standing body's frame.

    Args:
        p: the person.
        arms: elbow and wrist per side in the trunk's own frame (as if upright).
        bend: the trunk bent forward about the hips (radians).
        pelvis: the pelvis moved from where it stands (metres; up is +y).
        feet: each ankle's place (default: where it stands); each leg is solved as a
            two-bone chain from its hip, the knee forward; a foot out of reach is drawn
            along the straight leg (the body in the air).
        head_pitch: the head nodding (negative: looking down).
    """
    body = p.body
    head = dataclasses.replace(p.head, pitch=p.head.pitch + head_pitch)
    j = assemble(body, head, arms, _shoulders(body))
    move = np.zeros(3) if pelvis is None else pelvis
    hip_c = (body.hip(RIGHT) + body.hip(LEFT)) / 2.0
    rot = rot_x(bend)
    j[_UPPER] = move + hip_c + (j[_UPPER] - hip_c) @ rot.T
    for side, hj, kj, aj in (
        (RIGHT, Joint.RIGHT_HIP, Joint.RIGHT_KNEE, Joint.RIGHT_ANKLE),
        (LEFT, Joint.LEFT_HIP, Joint.LEFT_KNEE, Joint.LEFT_ANKLE),
    ):
        hip = body.hip(side) + move
        foot = p.ankles[side] if feet is None else feet[side]
        knee, ankle = reach(hip, foot, np.array([0.15 * side, 0.0, 1.0]), (body.thigh, body.shin))
        j[hj], j[kj], j[aj] = hip, knee, ankle
    return j


def _lifted_leg(p: _Person, side: int, thigh_deg: float, shin_back_deg: float) -> Vec:
    """The ankle of a leg whose thigh is lifted ``thigh_deg`` forward from hanging, the shin
    hanging back ``shin_back_deg`` from vertical (standing body's frame, pelvis in place)."""
    a, b = math.radians(thigh_deg), math.radians(shin_back_deg)
    knee = p.body.hip(side) + p.body.thigh * np.array([0.0, -math.cos(a), math.sin(a)])
    return np.asarray(
        knee + p.body.shin * np.array([0.0, -math.cos(b), -math.sin(b)]), dtype=np.float64
    )


def _to_trunk(p: _Person, point: Vec, bend: float, pelvis: Vec) -> Vec:
    """A point of the standing body's frame in the trunk's own frame (the inverse of the
    trunk's bend and move in :func:`_figure`)."""
    hip_c = (p.body.hip(RIGHT) + p.body.hip(LEFT)) / 2.0
    return np.asarray(hip_c + rot_x(bend).T @ (point - pelvis - hip_c), dtype=np.float64)


# --- the take ------------------------------------------------------------------------------


def _times(rng: Rng, duration: float) -> list[float]:
    fps = _u(rng, 10.0, 30.0)
    n = int(duration * fps)
    jitter = rng.normal(0.0, 0.1 / fps, size=n)
    return [max(0.0, i / fps + float(j)) for i, j in zip(range(n), jitter, strict=True)]


def _mirror(joints: Vec) -> Vec:
    """The person's mirror image: left and right swapped, x reflected."""
    out = joints[list(MIRROR_PERMUTATION)].copy()
    out[:, 0] = -out[:, 0]
    return out


def _take(
    rng: Rng,
    label: str,
    variant: str,
    p: _Person,
    pose_at: Callable[[float], Vec],
    move_s: float,
    *,
    blend_s: tuple[float, float] = (0.25, 0.5),
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Render a take: still, then ``pose_at(tau)`` (``tau`` seconds into the movement).

    The still start is the person standing, arms at rest (``pose_at`` of a negative time
    when ``blend_s`` is 0, for whole-body movements that start from standing themselves);
    otherwise the arms go from rest into the movement over ``blend_s``. Half the takes
    are mirrored. A tremor and a slow sway ride on every frame.
    """
    body = p.body
    hgt = body.height
    lead = _u(rng, *lead_s)
    blend = _u(rng, *blend_s) if blend_s[1] > 0 else 0.0
    tail = _u(rng, 0.0, 0.5)
    times = _times(rng, lead + blend + move_s + tail)
    mirrored = bool(rng.random() < 0.5)
    rest = assemble(body, p.head, p.rest, _shoulders(body))
    sway_f, sway_a = _u(rng, 0.1, 0.4), _u(rng, 0.0, 0.01) * hgt
    lost: tuple[int, float, float] | None = None
    if rng.random() < P_WRIST_LOST:
        wrist = int(Joint.RIGHT_WRIST if rng.random() < 0.5 else Joint.LEFT_WRIST)
        start = lead + _u(rng, 0.0, max(0.1, move_s - 0.5))
        lost = (wrist, start, start + _u(rng, 0.15, 0.6))
    out: list[tuple[float, Skeleton | None]] = []
    for t in times:
        tau = t - lead
        if blend > 0:
            if tau < 0:
                joints = rest
            else:
                w = _smooth(tau / blend)
                joints = rest + w * (pose_at(tau) - rest)
        else:
            joints = pose_at(tau)
        joints = joints + np.array([sway_a * math.sin(2 * math.pi * sway_f * t), 0.0, 0.0])
        joints = joints + rng.normal(0.0, 0.003 * hgt, size=joints.shape)
        if mirrored:
            joints = _mirror(joints)
        extra = None
        if lost is not None and lost[1] <= t < lost[2]:
            extra = np.zeros(NUM_JOINTS)
            extra[lost[0]] = 1.0
        sk = None if rng.random() < 0.03 else render(joints, p.cam, p.noise, rng, extra)
        out.append((t, sk))
    return Sequence(label, f"{label}/{variant}", out)


def _within_reach(body: Body, point: Vec, share: float) -> Vec:
    """``point`` (in front of the body) brought toward the chest until both shoulders reach
    it with the arm at most ``share`` of its full length: a hand drawn there is not pulled
    back along a stretched arm."""
    arm = body.upper_arm + body.forearm
    p = point.copy()
    for _ in range(60):
        if max(float(np.linalg.norm(p - body.shoulder(s))) for s in (RIGHT, LEFT)) <= share * arm:
            break
        p = p * np.array([0.95, 0.95, 0.95])
    return p


def _label(generator: str) -> str:
    return movement_pose_id(generator)


# --- hand movements ------------------------------------------------------------------------
