"""Synthetic movement sequences: the rhyme's *moulinet* and movements that are not it.

A sequence is a list of ``(t, Skeleton | None)`` frames at a random frame rate, one person
and one viewpoint per sequence, with estimator noise and dropped frames. Kinds:

- ``rolling_hands``: forearms in front of the chest, the wrists circling around each other
  about half a turn apart (the loop's plane from facing the camera to turned 65 degrees
  away, tipped a little; either direction).
- negatives: ``still`` (any static pose held, with tremor), ``wave`` (one hand waving high
  or low), ``walk_past`` (turned sideways, crossing the image, arms swinging), ``walk_toward``,
  ``clap``, ``fidget`` (slow random drift of the hands), ``drum`` (wrists bobbing up and
  down in turn, without circling).
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Callable

import numpy as np

from server.library.shipped import movement_pose_id
from server.vision.recognition.movement import RollingHandsRecogniser
from server.vision.synthetic.body import (
    LEFT,
    RIGHT,
    Body,
    Camera,
    Vec,
    ViewRange,
    head_points,
    render,
    sample_noise,
    sample_person,
)
from server.vision.synthetic.clips import MOVEMENT_VIEW, Frame, Sequence
from server.vision.synthetic.generators import POSE_SPECS
from server.vision.synthetic.kinematics import assemble, free_arm, frontal_down, reach
from server.vision.synthetic.poses import NEGATIVE_SPECS, arm_relaxed

Rng = np.random.Generator
MOVEMENT_NEGATIVE_KINDS: tuple[str, ...] = (
    "still",
    "wave",
    "walk_past",
    "walk_toward",
    "clap",
    "fidget",
    "drum",
)


def _u(rng: Rng, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _shoulders(body: Body) -> dict[int, Vec]:
    return {side: body.shoulder(side) for side in (RIGHT, LEFT)}


def _clip(
    rng: Rng,
    body: Body,
    cam: Camera,
    times: list[float],
    joints_at: list[Vec],
    *,
    drop_frame: float = 0.03,
) -> list[Frame]:
    """Render 3D joints per time; some frames are lost (the estimator found nobody)."""
    noise = sample_noise(rng)
    frames: list[Frame] = []
    for t, joints in zip(times, joints_at, strict=True):
        frames.append((t, None if rng.random() < drop_frame else render(joints, cam, noise, rng)))
    del body
    return frames


def _times(rng: Rng, duration: float) -> list[float]:
    fps = _u(rng, 10.0, 30.0)
    n = int(duration * fps)
    jitter = rng.normal(0.0, 0.1 / fps, size=n)
    return [max(0.0, i / fps + float(j)) for i, j in zip(range(n), jitter, strict=True)]


def rolling_hands(
    rng: Rng,
    duration: float,
    view: ViewRange | None = None,
    *,
    period_s: tuple[float, float] = (0.45, 1.3),
    radius: tuple[float, float] = (0.035, 0.08),
    plane_turn_deg: tuple[float, float] = (0.0, 65.0),
    child_fraction: float = 0.5,
) -> Sequence:
    """The moulinet: wrists circling around each other in front of the chest.

    The variants span what counts (server/vision/recognition/movement.py) rather than one way of doing
    it: a turn every 0.45-1.3 s (one or two turns per beat of the slow song, faster when a
    child hurries), loops of 3.5-8 % of the body height (a small child's small circles to an
    adult's wide ones), centred 10-20 % of the height below the neck and 10-22 % in front,
    the wrists half a turn apart give or take 23 degrees, either direction, the loop plane
    turned up to 65 degrees from facing the camera (beyond, its loop closes in the image),
    children and adults, every viewpoint of :class:`ViewRange`.

    Args:
        rng: the random source.
        duration: clip length in seconds.
        view: viewpoints to draw from.
        period_s: range of the time for one turn.
        radius: range of the loop radius, in body heights.
        plane_turn_deg: range of the loop plane's turn away from facing the camera, about
            the vertical axis (0: a circle in the image; 90: edge-on, a sagittal roll seen
            from straight in front, which looks like drumming in 2D).
        child_fraction: probability that the person is a child.
    """
    body, head, cam = sample_person(rng, view or MOVEMENT_VIEW, child_fraction)
    h = body.height
    centre = h * np.array([_u(rng, -0.03, 0.03), -_u(rng, 0.10, 0.20), _u(rng, 0.10, 0.22)])
    r = _u(rng, *radius) * h
    period = _u(rng, *period_s)
    sign = 1.0 if rng.random() < 0.5 else -1.0
    # The loop's plane: frontal (x-y) turned about the vertical axis toward sagittal (y-z),
    # and tipped a little forward or back.
    turn = math.radians(_u(rng, *plane_turn_deg)) * (1 if rng.random() < 0.5 else -1)
    tip = math.radians(_u(rng, -20.0, 20.0))
    axis_a = np.array([0.0, math.cos(tip), math.sin(tip)])
    axis_b = np.array([math.cos(turn), 0.0, math.sin(turn)])
    gap = {side: side * _u(rng, 0.0, 0.06) * h for side in (RIGHT, LEFT)}
    # Half a turn apart, give or take: the hands go round each other.
    lag = math.pi + _u(rng, -0.4, 0.4)
    phase0 = _u(rng, 0.0, 2 * math.pi)
    times = _times(rng, duration)
    poses = []
    for t in times:
        ph = phase0 + sign * 2 * math.pi * t / period
        sway = h * 0.01 * np.array([math.sin(0.7 * t), 0.0, 0.0])
        shoulders = _shoulders(body)
        arms = {}
        for side in (RIGHT, LEFT):
            p = ph + (lag if side == LEFT else 0.0)
            offset = r * (math.cos(p) * axis_a + math.sin(p) * axis_b)
            wrist = centre + sway + np.array([gap[side], 0.0, 0.0]) + offset
            arms[side] = reach(
                shoulders[side], wrist, np.array([side, -1.0, 0.0]), (body.upper_arm, body.forearm)
            )
        poses.append(assemble(body, head, arms, shoulders))
    label = movement_pose_id(RollingHandsRecogniser.generator)
    return Sequence(label, RollingHandsRecogniser.generator, _clip(rng, body, cam, times, poses))


def drum(rng: Rng, duration: float, view: ViewRange | None = None) -> Sequence:
    """Drumming: forearms pivoting at the elbows, wrists bobbing up and down in turn.

    The wrists go up and down in anti-phase (as in rolling seen edge-on) without circling:
    each along an arc about its elbow, sometimes slanted sideways, with at most a slight
    natural looseness (a loop a tenth as wide as it is tall). One clip in five pats with
    both hands together instead.
    """
    body, head, cam = sample_person(rng, view or MOVEMENT_VIEW)
    freq = _u(rng, 0.8, 4.0)
    amp = math.radians(_u(rng, 12.0, 35.0))
    lift = math.radians(_u(rng, -10.0, 25.0))  # forearms' mean angle above horizontal
    lag = math.pi + _u(rng, -0.4, 0.4) if rng.random() < 0.8 else _u(rng, -0.4, 0.4)
    slant = _u(rng, -0.3, 0.3)  # sideways part of the bob
    loose = _u(rng, 0.0, 0.1)
    elbow_dir = {side: frontal_down(side, _u(rng, 0, 25), _u(rng, 0, 40)) for side in (RIGHT, LEFT)}
    inward = _u(rng, 0.1, 0.6)
    phase0 = _u(rng, 0.0, 2 * math.pi)
    times = _times(rng, duration)
    poses = []
    for t in times:
        shoulders = _shoulders(body)
        arms = {}
        for side in (RIGHT, LEFT):
            ph = phase0 + 2 * math.pi * freq * t + (lag if side == LEFT else 0.0)
            a = lift + amp * math.sin(ph)
            sideways = amp * (slant * math.sin(ph) + loose * math.cos(ph))
            fore = np.array([-side * inward + sideways, math.sin(a), math.cos(a)])
            fore = fore / np.linalg.norm(fore)
            arms[side] = free_arm(
                shoulders[side], elbow_dir[side], fore, (body.upper_arm, body.forearm)
            )
        poses.append(assemble(body, head, arms, shoulders))
    return Sequence("none", "drum", _clip(rng, body, cam, times, poses))


def still(rng: Rng, duration: float, view: ViewRange | None = None) -> Sequence:
    """Any static pose (a rhyme pose or a negative) held with a little tremor."""
    specs = [*POSE_SPECS.values(), *(s for s, _ in NEGATIVE_SPECS.values())]
    spec = specs[int(rng.integers(len(specs)))]
    body, head, cam = sample_person(rng, view or MOVEMENT_VIEW)
    hp = head_points(body, head)
    shoulders = _shoulders(body)
    arms = {
        side: (spec.active if side == RIGHT else spec.other)(rng, body, hp, side, shoulders[side])
        for side in (RIGHT, LEFT)
    }
    base = assemble(body, head, arms, shoulders, seated=spec.seated)
    times = _times(rng, duration)
    poses = [base + rng.normal(0.0, 0.004 * body.height, size=base.shape) for _ in times]
    return Sequence("none", "still", _clip(rng, body, cam, times, poses))


def wave(rng: Rng, duration: float, view: ViewRange | None = None) -> Sequence:
    """One hand waving, high (forearm up) or low (in front of the chest); the other down."""
    body, head, cam = sample_person(rng, view or MOVEMENT_VIEW)
    hp = head_points(body, head)
    side = RIGHT if rng.random() < 0.5 else LEFT
    other = -side
    high = rng.random() < 0.6
    freq, amp = _u(rng, 1.0, 3.0), math.radians(_u(rng, 20, 45))
    shoulders = _shoulders(body)
    down = arm_relaxed(rng, body, hp, other, shoulders[other])
    elbow_dir = frontal_down(
        side,
        _u(rng, 60, 100) if high else _u(rng, 10, 30),
        _u(rng, 0, 40) if high else _u(rng, 40, 70),
    )
    times = _times(rng, duration)
    poses = []
    for t in times:
        swing = amp * math.sin(2 * math.pi * freq * t)
        if high:
            fore = np.array([side * math.sin(swing), math.cos(swing), 0.1])
        else:
            fore = np.array([-side * math.cos(swing) * 0.8, math.sin(swing) * 0.4, 0.6])
        fore = fore / np.linalg.norm(fore)
        arms = {
            other: down,
            side: free_arm(shoulders[side], elbow_dir, fore, (body.upper_arm, body.forearm)),
        }
        poses.append(assemble(body, head, arms, shoulders))
    return Sequence("none", "wave", _clip(rng, body, cam, times, poses))


def walk(
    rng: Rng, duration: float, view: ViewRange | None = None, *, past: bool = True
) -> Sequence:
    """Walking past (turned sideways, crossing the image) or toward the camera; arms swing."""
    body, head, base_cam = sample_person(rng, view or MOVEMENT_VIEW)
    yaw = (
        math.radians(_u(rng, 60, 95) * (1 if rng.random() < 0.5 else -1))
        if past
        else math.radians(_u(rng, -15, 15))
    )
    speed = _u(rng, 0.6, 1.4)  # m/s
    step_period = _u(rng, 0.9, 1.3)
    swing = math.radians(_u(rng, 15, 35))
    times = _times(rng, duration)
    width = base_cam.image_size[0]
    start_u = _u(rng, 0.1, 0.4) * width
    poses, cams = [], []
    for t in times:
        ph = 2 * math.pi * t / step_period
        shoulders = _shoulders(body)
        arms = {}
        for side in (RIGHT, LEFT):
            a = swing * math.sin(ph) * (1 if side == RIGHT else -1)
            upper = np.array([side * 0.05, -math.cos(a), math.sin(a)])
            fore = np.array([side * 0.05, -math.cos(a * 1.4 + 0.2), math.sin(a * 1.4 + 0.2)])
            arms[side] = free_arm(
                shoulders[side],
                upper / np.linalg.norm(upper),
                fore / np.linalg.norm(fore),
                (body.upper_arm, body.forearm),
            )
        poses.append(assemble(body, head, arms, shoulders))
        if past:
            du = speed * t * base_cam.focal / base_cam.distance
            neck = (start_u + du, base_cam.neck_px[1])
            dist = base_cam.distance
        else:
            dist = max(1.0, base_cam.distance + 1.0 - speed * t)
            neck = base_cam.neck_px
        cams.append(
            Camera(
                yaw,
                base_cam.lean,
                base_cam.cam_pitch,
                base_cam.cam_roll,
                dist,
                base_cam.focal,
                neck,
                base_cam.image_size,
            )
        )
    noise = sample_noise(rng)
    frames: list[Frame] = [
        (t, render(j, c, noise, rng)) for t, j, c in zip(times, poses, cams, strict=True)
    ]
    return Sequence("none", "walk_past" if past else "walk_toward", frames)


def clap(rng: Rng, duration: float, view: ViewRange | None = None) -> Sequence:
    """Clapping in front of the chest: the wrists meet and part sideways."""
    body, head, cam = sample_person(rng, view or MOVEMENT_VIEW)
    h = body.height
    centre = h * np.array([0.0, -_u(rng, 0.10, 0.25), _u(rng, 0.12, 0.22)])
    freq, amp = _u(rng, 1.5, 3.5), _u(rng, 0.04, 0.12) * h
    times = _times(rng, duration)
    poses = []
    for t in times:
        half = 0.01 * h + amp * (0.5 + 0.5 * math.sin(2 * math.pi * freq * t))
        shoulders = _shoulders(body)
        arms = {
            side: reach(
                shoulders[side],
                centre + np.array([side * half, 0.0, 0.0]),
                np.array([side, -1.0, 0.0]),
                (body.upper_arm, body.forearm),
            )
            for side in (RIGHT, LEFT)
        }
        poses.append(assemble(body, head, arms, shoulders))
    return Sequence("none", "clap", _clip(rng, body, cam, times, poses))


def fidget(rng: Rng, duration: float, view: ViewRange | None = None) -> Sequence:
    """Hands drifting slowly and independently in front of the body."""
    body, head, cam = sample_person(rng, view or MOVEMENT_VIEW)
    h = body.height
    times = _times(rng, duration)
    params = {
        side: (rng.uniform(-1, 1, size=3) * h * 0.08, _u(rng, 0.1, 0.5), _u(rng, 0, 6.3))
        for side in (RIGHT, LEFT)
    }
    base = {side: h * np.array([side * 0.06, -_u(rng, 0.15, 0.3), 0.12]) for side in (RIGHT, LEFT)}
    poses = []
    for t in times:
        shoulders = _shoulders(body)
        arms = {}
        for side in (RIGHT, LEFT):
            amp, f, ph = params[side]
            target = base[side] + amp * math.sin(2 * math.pi * f * t + ph)
            arms[side] = reach(
                shoulders[side], target, np.array([side, -1.0, 0.0]), (body.upper_arm, body.forearm)
            )
        poses.append(assemble(body, head, arms, shoulders))
    return Sequence("none", "fidget", _clip(rng, body, cam, times, poses))


def _walk_past(rng: Rng, duration: float, view: ViewRange | None = None) -> Sequence:
    return walk(rng, duration, view, past=True)


def _walk_toward(rng: Rng, duration: float, view: ViewRange | None = None) -> Sequence:
    return walk(rng, duration, view, past=False)


def generate_sequences(
    seed: int,
    n_positive: int,
    n_negative: int,
    *,
    duration: float = 3.0,
    view: ViewRange | None = None,
    moves: int | None = None,
) -> list[Sequence]:
    """Rolling-hands clips and negative clips (spread evenly over the negative kinds), then
    ``moves`` clips (default ``n_positive``) of every other movement of the library
    (server/vision/synthetic/moves/, each labelled with its movement: a negative here is
    a negative for the moulinet).

    Seeded: the same arguments always give the same clips; the moulinet's and the
    negatives' do not depend on ``moves``.
    """
    from server.vision.synthetic.moves import MOVE_GENERATORS

    rng = np.random.default_rng([seed, 7177])
    out = [rolling_hands(rng, duration, view) for _ in range(n_positive)]
    makers: dict[str, Callable[[Rng, float, ViewRange | None], Sequence]] = {
        "still": still,
        "wave": wave,
        "walk_past": _walk_past,
        "walk_toward": _walk_toward,
        "clap": clap,
        "fidget": fidget,
        "drum": drum,
    }
    for i in range(n_negative):
        kind = MOVEMENT_NEGATIVE_KINDS[i % len(MOVEMENT_NEGATIVE_KINDS)]
        out.append(makers[kind](rng, duration, view))
    for name, make in MOVE_GENERATORS.items():
        move_rng = np.random.default_rng([seed, 7177, zlib.crc32(name.encode())])
        out.extend(
            make(move_rng, duration, view) for _ in range(n_positive if moves is None else moves)
        )
    return out
