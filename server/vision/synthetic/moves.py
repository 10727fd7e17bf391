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

Every generator returns a :class:`~server.vision.synthetic.sequences.Sequence` labelled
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
from server.vision.synthetic.kinematics import (
    assemble,
    direction,
    free_arm,
    frontal_up,
    reach,
)
from server.vision.synthetic.poses import arm_relaxed
from server.vision.synthetic.sequences import MOVEMENT_VIEW, Sequence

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


def wave(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Waving: a raised hand swinging from side to side.

    Definition: one hand raised (the wrist above the elbow, the hand at shoulder height or
    higher) swings from side to side at least twice, either hand or both. Spans: either
    hand (mirrored takes) or both (three takes in ten, swinging the same way or toward
    each other); the forearm swinging about a raised elbow (upper arm 45-110 degrees up,
    out to the side or forward; the forearm up, tilted 10 degrees in to 25 out) or the whole
    arm swinging high over the head (a child's big wave, up to 30 degrees); 1-3 swings a second of 15-40
    degrees; at least 2.5 swings. The hand is kept at or over the shoulder and over the
    elbow throughout (a pose failing it is drawn again).
    """
    p, cut = _person(rng, view, top=0.36, bottom=-0.3, whole_body=False)
    body = p.body
    both = bool(rng.random() < 0.3)
    whole_arm = bool(rng.random() < 0.35)
    freq = _u(rng, 1.0, 3.0)
    amp = _u(rng, 15.0, 40.0)
    cycles = _tempo(rng, freq)
    toward = bool(rng.random() < 0.5)  # both hands: swinging toward each other, or alike
    ua, fa = _lengths(body)
    for _ in range(30):
        elev, azim = _u(rng, 45.0, 110.0), _u(rng, 0.0, 60.0)
        centre, fwd = _u(rng, -10.0, 25.0), _u(rng, 0.0, 30.0)
        if whole_arm:
            break
        low_fore = math.cos(math.radians(abs(centre) + amp)) * math.cos(math.radians(fwd))
        if -ua * math.cos(math.radians(elev)) + fa * low_fore > 0.02 * body.height:
            break
    else:
        elev = 100.0
    out0 = _u(rng, 10.0, 35.0)
    if whole_arm:
        amp = min(amp, 30.0)  # the hand stays over the shoulder: at most 74 degrees out
    shoulders = _shoulders(body)

    def arm(side: int, swing: float) -> tuple[Vec, Vec]:
        if whole_arm:
            upper = frontal_up(side, out0 + swing, fwd)
            fore = frontal_up(side, out0 + 1.3 * swing, fwd)
            return free_arm(shoulders[side], upper, fore, (ua, fa))
        return free_arm(
            shoulders[side],
            direction(side, elev, azim),
            frontal_up(side, centre + swing, fwd),
            (ua, fa),
        )

    def pose_at(tau: float) -> Vec:
        s = amp * math.sin(2 * math.pi * cycles(tau))
        arms = {
            RIGHT: arm(RIGHT, s),
            LEFT: arm(LEFT, s if toward else -s) if both else p.rest[LEFT],
        }
        return assemble(body, p.head, arms, shoulders)

    variant = (
        ("both" if both else "one")
        + ("-arm" if whole_arm else "-forearm")
        + ("-cut" if cut else "")
    )
    return _take(
        rng, _label("wave"), variant, p, pose_at, max(duration, 2.5 / freq + 0.5), lead_s=lead_s
    )


def beckon(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Come here: one hand in front of the body, the forearm drawn in and out again.

    Definition: one hand in front of the body, the forearm or fingers drawn in toward the
    body and out again at least twice. Spans: either hand (mirrored takes), the other arm
    at rest; the upper arm 15-90 degrees up and pointing forward (40-90 degrees from the
    side), palm up; the elbow bending from 10-50 degrees to 35-80 more and back, 0.7-2
    times a second, at least 2.5 times. A beckon of the fingers alone moves no point of a
    COCO-18 skeleton, so the smallest beckons drawn here move the forearm by 35 degrees.
    """
    p, cut = _person(rng, view, top=0.2, bottom=-0.35, whole_body=False)
    body = p.body
    elev, azim = _u(rng, 15.0, 90.0), _u(rng, 40.0, 90.0)
    out_bend = _u(rng, 10.0, 50.0)
    in_bend = min(150.0, out_bend + _u(rng, 35.0, 80.0))
    freq = _u(rng, 0.7, 2.0)
    cycles = _tempo(rng, freq)
    shoulders = _shoulders(body)
    upper = direction(RIGHT, elev, azim)
    # The forearm bends toward the face: up, orthogonal to the upper arm.
    up = np.array([0.0, 1.0, 0.0]) - float(upper[1]) * upper
    up = up / np.linalg.norm(up)

    def pose_at(tau: float) -> Vec:
        bend = math.radians(out_bend + (in_bend - out_bend) * _rise(cycles(tau)))
        fore = math.cos(bend) * upper + math.sin(bend) * up
        arms = {RIGHT: free_arm(shoulders[RIGHT], upper, fore, _lengths(body)), LEFT: p.rest[LEFT]}
        return assemble(body, p.head, arms, shoulders)

    variant = ("reach" if elev > 55 else "low") + ("-cut" if cut else "")
    return _take(
        rng, _label("beckon"), variant, p, pose_at, max(duration, 2.5 / freq + 0.4), lead_s=lead_s
    )


def knock(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Knocking on a door: a raised fist rapping forward and back in quick bursts.

    Definition: one hand raised in front of the body at about shoulder or head height,
    rapping forward and back at least three times in quick succession, either hand.
    Spans: either hand (mirrored takes), the other at rest; the fist from just under the
    shoulders to head height, 15-28 % of the height in front, in front of its shoulder or
    toward the midline; bursts of 3-6 raps at 2.5-5 a second with pauses of 0.3-0.8 s,
    each rap 2-5 % of the height forward (toward the door, often the camera: seen from the
    front it barely moves in the image) and a little down, as a forearm pivoting at the
    elbow does.
    """
    p, cut = _person(rng, view, top=0.25, bottom=-0.3, whole_body=False)
    body = p.body
    h = body.height
    base = np.array(
        [RIGHT * _u(rng, -0.02, 0.12) * h, _u(rng, -0.03, 0.17) * h, _u(rng, 0.15, 0.28) * h]
    )
    base[0] += RIGHT * body.shoulder_width / 2 * _u(rng, 0.0, 1.0)
    amp = _u(rng, 0.02, 0.05) * h
    base = _within_reach(body, base, 0.92 - amp / (body.upper_arm + body.forearm))
    along = np.array([0.0, -_u(rng, 0.3, 1.0), 1.0])
    along = along / np.linalg.norm(along)
    rate = _u(rng, 2.5, 5.0)
    burst = int(rng.integers(3, 7))
    pause = _u(rng, 0.3, 0.8)
    period = burst / rate + pause
    shoulders = _shoulders(body)
    hint = np.array([RIGHT * 0.6, -1.0, -0.2])

    def pose_at(tau: float) -> Vec:
        k = tau % period
        rap = 0.0 if k >= burst / rate else math.sin(math.pi * k * rate) ** 2
        wrist = base + amp * rap * along
        arms = {RIGHT: reach(shoulders[RIGHT], wrist, hint, _lengths(body)), LEFT: p.rest[LEFT]}
        return assemble(body, p.head, arms, shoulders)

    variant = f"{burst}-raps" + ("-cut" if cut else "")
    return _take(
        rng, _label("knock"), variant, p, pose_at, max(duration, period + 0.3), lead_s=lead_s
    )


# --- arm movements -------------------------------------------------------------------------


def clap(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Clapping: both hands meeting in front of the body and parting again.

    Definition: both hands meet in front of the body and part again at least twice within
    about three seconds, at any height in front of the trunk. Spans: the hands meeting
    from belly to face height, 12-25 % of the height in front; parting sideways (most
    takes), one hand coming down on the other (a toddler's clap) or on a slant; 1.2-3.5
    claps a second, the tempo wandering; the wrists 2-4 % of the height apart when the
    palms meet and 8-20 % at the widest; at least three claps.
    """
    p, cut = _person(rng, view, top=0.2, bottom=-0.4, whole_body=False)
    body = p.body
    h = body.height
    centre = h * np.array([_u(rng, -0.03, 0.03), _u(rng, -0.35, 0.02), _u(rng, 0.12, 0.25)])
    centre = _within_reach(body, centre, 0.9)
    freq = _u(rng, 1.2, 3.5)
    cycles = _tempo(rng, freq)
    meet, wide = _u(rng, 0.02, 0.04) * h, _u(rng, 0.08, 0.2) * h
    style = str(rng.choice(["side", "side", "side", "side", "down", "slant"]))
    axis = {
        "side": np.array([1.0, 0.0, 0.0]),
        "down": np.array([0.15, 1.0, 0.0]),
        "slant": np.array([1.0, _u(rng, 0.4, 1.0), 0.0]),
    }[style]
    axis = axis / np.linalg.norm(axis)
    shoulders = _shoulders(body)

    def pose_at(tau: float) -> Vec:
        gap = meet + (wide - meet) * _rise(cycles(tau)) ** 0.7
        arms = {
            side: reach(
                shoulders[side],
                centre + side * gap / 2 * axis,
                np.array([side, -1.0, -0.3]),
                _lengths(body),
            )
            for side in (RIGHT, LEFT)
        }
        return assemble(body, p.head, arms, shoulders)

    variant = style + ("-cut" if cut else "")
    return _take(
        rng, _label("clap"), variant, p, pose_at, max(duration, 3.0 / freq + 0.5), lead_s=lead_s
    )


def flap(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Flapping like a bird: both arms out at the sides going up and down together.

    Definition: both arms out at the sides, going up and down together at least twice
    like wings, the hands rising to about shoulder height or above and coming down again.
    Spans: the arms in the side plane or up to 30 degrees forward, from 10-45 degrees up to
    95-150 degrees; the elbows straight or the forearm trailing the upper arm (a whip, up
    to a twelfth of a beat); the two arms together within a twentieth of a beat; 0.8-2.5
    beats a second, at least 2.5 beats.
    """
    p, cut = _person(rng, view, top=0.34, bottom=-0.35, whole_body=False)
    body = p.body
    low, high = _u(rng, 10.0, 45.0), _u(rng, 95.0, 150.0)
    azim = _u(rng, -10.0, 30.0)
    whip = _u(rng, 0.0, 0.08)
    lag = _u(rng, -0.05, 0.05)
    freq = _u(rng, 0.8, 2.5)
    cycles = _tempo(rng, freq)
    shoulders = _shoulders(body)

    def pose_at(tau: float) -> Vec:
        c = cycles(tau)
        arms = {}
        for side in (RIGHT, LEFT):
            ph = c + (lag if side == LEFT else 0.0)
            upper = direction(side, low + (high - low) * _rise(ph), azim)
            fore = direction(side, low + (high - low) * _rise(ph - whip), azim)
            arms[side] = free_arm(shoulders[side], upper, fore, _lengths(body))
        return assemble(body, p.head, arms, shoulders)

    variant = ("whip" if whip > 0.04 else "straight") + ("-cut" if cut else "")
    return _take(
        rng, _label("flap"), variant, p, pose_at, max(duration, 2.5 / freq + 0.4), lead_s=lead_s
    )


def _loop(points: list[Vec], shares: list[float], phase: float) -> Vec:
    """A closed path through ``points``, each leg taking its share of the cycle, eased."""
    x = phase % 1.0
    for i, share in enumerate(shares):
        if x < share or i == len(shares) - 1:
            w = _smooth(min(x / share, 1.0))
            return points[i] + w * (points[(i + 1) % len(points)] - points[i])
        x -= share
    return points[0]


def swim(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Swimming strokes, standing: breaststroke (both arms together) or crawl (in turn).

    Definition: arm strokes as if swimming, standing: the hands reach forward or up and
    pull back or sweep out to the sides, at least twice, both arms together
    (breaststroke) or in turn (crawl). Spans: breaststroke (half the takes): the hands
    from the chest reach forward (or forward and up) 22-32 % of the height, sweep out to
    the sides 18-32 % and come back, a stroke every 1-2.5 s; crawl: each arm reaching up
    over the head and pulling down through the front and back past the hip, then coming
    round by the side, the arms half a stroke apart, a stroke every 1.2-2.5 s; at least
    2.6 strokes.
    """
    p, cut = _person(rng, view, top=0.36, bottom=-0.4, whole_body=False)
    body = p.body
    h = body.height
    crawl = bool(rng.random() < 0.5)
    period = _u(rng, 1.2, 2.5) if crawl else _u(rng, 1.0, 2.5)
    cycles = _tempo(rng, 1.0 / period)
    shoulders = _shoulders(body)
    ua, fa = _lengths(body)
    chest = np.array([0.03 * h, -_u(rng, 0.08, 0.15) * h, _u(rng, 0.08, 0.13) * h])
    ahead = np.array([0.03 * h, _u(rng, -0.1, 0.12) * h, _u(rng, 0.22, 0.32) * h])
    out = np.array([_u(rng, 0.18, 0.32) * h, -_u(rng, 0.0, 0.12) * h, _u(rng, 0.05, 0.15) * h])
    shares = [0.35, 0.35, 0.30]
    bend = _u(rng, 5.0, 30.0)
    # The crawl arm's (elevation, azimuth) over one stroke: up, pull down in front and
    # back past the hip, round by the side.
    keys = [(172.0, 90.0), (95.0, 90.0), (0.0, 90.0), (40.0, -90.0), (100.0, 0.0), (172.0, 90.0)]
    at = [0.0, 0.2, 0.4, 0.55, 0.8, 1.0]

    def crawl_arm(side: int, ph: float) -> tuple[Vec, Vec]:
        x = ph % 1.0
        i = max(k for k in range(len(at) - 1) if at[k] <= x)
        w = _smooth((x - at[i]) / (at[i + 1] - at[i]))
        e = keys[i][0] + w * (keys[i + 1][0] - keys[i][0])
        az0, az1 = keys[i][1], keys[i + 1][1]
        a = az0 + w * (az1 - az0)
        upper = direction(side, e, a)
        fore = direction(side, min(180.0, e + bend), a)
        return free_arm(shoulders[side], upper, fore, (ua, fa))

    def pose_at(tau: float) -> Vec:
        c = cycles(tau)
        arms = {}
        for side in (RIGHT, LEFT):
            if crawl:
                arms[side] = crawl_arm(side, c + (0.5 if side == LEFT else 0.0))
            else:
                pts = [pt * np.array([side, 1.0, 1.0]) for pt in (chest, ahead, out)]
                target = _loop(pts, shares, c)
                arms[side] = reach(shoulders[side], target, np.array([side, -1.0, 0.0]), (ua, fa))
        return assemble(body, p.head, arms, shoulders)

    variant = ("crawl" if crawl else "breaststroke") + ("-cut" if cut else "")
    return _take(
        rng, _label("swim"), variant, p, pose_at, max(duration, 2.6 * period + 0.3), lead_s=lead_s
    )


def climb(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Climbing an imaginary ladder: the hands reaching up above the head in turn.

    Definition: the hands reach up in turn above the head, each at least twice, the other
    hand lower meanwhile; the knees may lift in turn too. Spans: the reaching arm 155-178
    degrees up, straight ahead or a little out; the lower hand holding a rung at shoulder
    to face height, a rung (12 % of the height) or more below the other (the upper arm
    50-95 degrees up, the forearm up); a full cycle (both
    hands) every 1-2.2 s, at least 2.6; in four takes in ten the knees lift in turn as
    well (then the whole body is in view).
    """
    knees = bool(rng.random() < 0.4)
    p, cut = _person(rng, view, top=0.4, bottom=-0.35, whole_body=knees)
    body = p.body
    up_e, up_a = _u(rng, 155.0, 178.0), _u(rng, 50.0, 90.0)
    low_a = _u(rng, 60.0, 90.0)
    ua, fa = _lengths(body)
    up_y = (ua + fa) * -math.cos(math.radians(up_e))
    for _ in range(30):
        # The lower hand a rung or more below (12 % of the height at least).
        low_e, low_fore = _u(rng, 50.0, 95.0), _u(rng, 100.0, 160.0)
        low_y = -ua * math.cos(math.radians(low_e)) - fa * math.cos(math.radians(low_fore))
        if low_y < up_y - 0.12 * body.height:
            break
    else:
        low_e, low_fore = 60.0, 100.0
    period = _u(rng, 1.0, 2.2)
    cycles = _tempo(rng, 1.0 / period)
    lift = _u(rng, 25.0, 60.0)
    same = bool(rng.random() < 0.5)  # the knee lifting with the hand of its side or the other
    shoulders = _shoulders(body)

    def pose_at(tau: float) -> Vec:
        c = cycles(tau)
        arms = {}
        lifted = {}
        for side in (RIGHT, LEFT):
            s = _rise(c + (0.5 if side == LEFT else 0.0))  # 1: this hand up
            e = low_e + s * (up_e - low_e)
            a = low_a + s * (up_a - low_a)
            fe = low_fore + s * (up_e - low_fore)
            arms[side] = free_arm(
                shoulders[side], direction(side, e, a), direction(side, fe, a), _lengths(body)
            )
            lifted[side if same else -side] = s
        if not knees:
            return assemble(body, p.head, arms, shoulders)
        feet = {
            side: _lifted_leg(p, side, lift * max(0.0, 2 * lifted[side] - 1), 10.0 * lifted[side])
            for side in (RIGHT, LEFT)
        }
        return _figure(p, arms, feet=feet)

    variant = ("knees" if knees else "arms") + ("-cut" if cut else "")
    return _take(
        rng, _label("climb"), variant, p, pose_at, max(duration, 2.6 * period + 0.3), lead_s=lead_s
    )


# --- whole-body movements ------------------------------------------------------------------


def jump(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Jumping: the body crouches, springs up off both feet and lands, once or a few times.

    Definition: the whole body springs up and comes down: both feet leave the floor, the
    hips rising clearly above where they stood, at least once. Spans: 1-3 jumps (bouncing
    hops in a row or jumps with a pause of up to a second), each a crouch of 3-10 % of the
    height (0.2-0.5 s), a push, a flight lifting the hips and the feet 4-14 % of the height
    (a small child's hop to an adult's jump; the flight lasts as long as that height takes
    to fall), a landing crouch and the stand again; the arms swinging back then up (six
    takes in ten) or hanging; the trunk leaning forward in the crouch.
    """
    p, cut = _person(rng, view, top=0.5, bottom=-1.0, whole_body=True)
    body = p.body
    h = body.height
    hops = bool(rng.random() < 0.4)
    n = int(rng.integers(1, 4))
    swing = bool(rng.random() < 0.6)
    swing_up = _u(rng, 70.0, 170.0)
    lean = math.radians(_u(rng, 10.0, 30.0))
    # One jump's phases: (seconds, hip height at the end); the flight is a parabola.
    plans = []
    for _ in range(n):
        crouch, rise = _u(rng, 0.03, 0.10) * h, _u(rng, 0.04, 0.14) * h
        flight = 2.0 * math.sqrt(2.0 * rise / GRAVITY)
        plans.append(
            (
                _u(rng, 0.2, 0.5) if not hops else _u(rng, 0.12, 0.25),  # down
                _u(rng, 0.1, 0.2),  # push
                flight,
                _u(rng, 0.15, 0.3),  # landing
                _u(rng, 0.25, 0.5),  # standing up
                0.0 if hops else _u(rng, 0.0, 1.0),  # rest
                crouch,
                rise,
            )
        )
    shoulders = _shoulders(body)

    def state(tau: float) -> tuple[float, float]:
        """Hip height (from standing) and arm swing (-1 back, 1 up) at ``tau``."""
        if tau < 0:
            return 0.0, 0.0
        for down, push, flight, land, up, rest, crouch, rise in plans:
            for dur, f in (
                (down, lambda x, c=crouch: (-c * _smooth(x), -_smooth(x))),
                (push, lambda x, c=crouch: (-c * (1 - _smooth(x)), -1 + 2 * _smooth(x))),
                (flight, lambda x, r=rise: (4 * r * x * (1 - x), 1.0)),
                (land, lambda x, c=crouch: (-c * _smooth(x), 1 - 1.5 * _smooth(x))),
                (up, lambda x, c=crouch: (-c * (1 - _smooth(x)), -0.5 + 0.5 * _smooth(x))),
                (rest, lambda _x: (0.0, 0.0)),
            ):
                if tau < dur:
                    y, s = f(tau / dur)
                    return y, s
                tau -= dur
        return 0.0, 0.0

    def pose_at(tau: float) -> Vec:
        y, s = state(tau)
        crouching = max(0.0, -y) / (0.1 * h)
        arms = p.rest
        if swing:
            e = 20.0 + max(0.0, s) * (swing_up - 20.0) if s >= 0 else 20.0 - 40.0 * s
            a = 90.0 if s >= 0 else -90.0
            arms = {
                side: free_arm(
                    shoulders[side],
                    direction(side, e, a),
                    direction(side, e + 10.0, a),
                    _lengths(body),
                )
                for side in (RIGHT, LEFT)
            }
        pelvis = np.array([0.0, y, 0.0])
        feet = {side: p.ankles[side] + np.array([0.0, max(0.0, y), 0.0]) for side in (RIGHT, LEFT)}
        return _figure(p, arms, bend=lean * min(1.0, crouching), pelvis=pelvis, feet=feet)

    total = sum(sum(plan[:6]) for plan in plans)
    variant = ("hops" if hops else "jumps") + ("-swing" if swing else "") + ("-cut" if cut else "")
    return _take(
        rng,
        _label("jump"),
        variant,
        p,
        pose_at,
        max(duration, total + 0.2),
        blend_s=(0.0, 0.0),
        lead_s=lead_s,
    )


def march(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Marching on the spot: the knees lifting in turn, the feet leaving the floor.

    Definition: walking in place: the knees lift in turn, each at least twice, the feet
    coming off the floor and down again, the body staying where it is. Spans: the thigh
    lifted 45-85 degrees (small steps to high knees), the shin hanging a little back; a
    step of each leg every 0.8-1.6 s, at least 2.6; the pelvis dipping a little as the weight
    passes from foot to foot (never while a knee is up, the standing leg straight); the arms
    swinging in opposition to the legs (six takes in ten), or hanging; either leg first
    (mirrored takes).
    """
    p, cut = _person(rng, view, top=0.3, bottom=-1.0, whole_body=True)
    body = p.body
    h = body.height
    period = _u(rng, 0.8, 1.6)
    cycles = _tempo(rng, 1.0 / period)
    lift = _u(rng, 45.0, 85.0)
    shin_back = _u(rng, 0.0, 25.0)
    swing = bool(rng.random() < 0.6)
    swing_amp, elbow = _u(rng, 15.0, 45.0), _u(rng, 20.0, 90.0)
    bob = _u(rng, 0.005, 0.015) * h
    shoulders = _shoulders(body)

    def pose_at(tau: float) -> Vec:
        c = cycles(max(0.0, tau))
        on = 1.0 if tau >= 0 else 0.0
        raise_ = {
            side: on * max(0.0, math.sin(2 * math.pi * (c + (0.5 if side == LEFT else 0.0)))) ** 0.8
            for side in (RIGHT, LEFT)
        }
        feet = {
            side: _lifted_leg(p, side, lift * raise_[side], shin_back * raise_[side])
            for side in (RIGHT, LEFT)
        }
        arms = p.rest
        if swing:
            arms = {}
            for side in (RIGHT, LEFT):
                # The arm swings forward with the other leg.
                a = on * swing_amp * math.sin(2 * math.pi * (c + (0.0 if side == LEFT else 0.5)))
                upper = direction(side, abs(a) + 3.0, 90.0 if a >= 0 else -90.0)
                fore_e = abs(a) + elbow if a >= 0 else max(0.0, elbow - abs(a))
                fore = direction(side, fore_e, 90.0)
                arms[side] = free_arm(shoulders[side], upper, fore, _lengths(body))
        # The standing leg is straight while the other knee is up: the pelvis dips as the
        # weight passes from one foot to the other (both feet down), not at the lift.
        pelvis = np.array([0.0, -on * bob * (1.0 - abs(math.sin(2 * math.pi * c))), 0.0])
        return _figure(p, arms, pelvis=pelvis, feet=feet)

    variant = ("swing" if swing else "hang") + ("-cut" if cut else "")
    return _take(
        rng,
        _label("march"),
        variant,
        p,
        pose_at,
        max(duration, 2.6 * period + 0.3),
        blend_s=(0.0, 0.0),
        lead_s=lead_s,
    )


def jumping_jacks(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Jumping jacks: the arms swinging from the sides to above the head as the feet jump
    apart, and back down as they jump together.

    Definition: the arms swing from the sides up above the head and back down at least
    twice, the feet jumping apart as the arms go up and together as they come down.
    Spans: the arms from 5-30 degrees up to 155-180 (above the head), in the side plane or
    a little forward, straight or a little bent; each foot 8-20 % of the height out; a hop
    of 2-6 % of the height as the feet go out and in (the feet leave the floor then); the
    legs up to a tenth of a cycle ahead of or behind the arms (a child's coordination); a
    cycle every 0.8-1.7 s, at least 2.6.
    """
    p, cut = _person(rng, view, top=0.45, bottom=-1.0, whole_body=True)
    body = p.body
    h = body.height
    low, high = _u(rng, 5.0, 30.0), _u(rng, 155.0, 180.0)
    azim, bend = _u(rng, -10.0, 20.0), _u(rng, 0.0, 20.0)
    spread = _u(rng, 0.08, 0.2) * h
    hop = _u(rng, 0.02, 0.06) * h
    lag = _u(rng, -0.1, 0.1)
    period = _u(rng, 0.8, 1.7)
    cycles = _tempo(rng, 1.0 / period)
    shoulders = _shoulders(body)
    leg = body.thigh + body.shin

    def pose_at(tau: float) -> Vec:
        if tau < 0:
            return _figure(p, p.rest)
        c = cycles(tau)
        s = _rise(c)
        arms = {}
        for side in (RIGHT, LEFT):
            e = low + s * (high - low)
            arms[side] = free_arm(
                shoulders[side],
                direction(side, e, azim),
                direction(side, min(180.0, e + bend * s), azim),
                _lengths(body),
            )
        s_leg = _rise(c + lag)
        air = hop * max(0.0, math.sin(2 * math.pi * (c + lag)) ** 2 - 0.4) / 0.6
        dx = spread * s_leg
        drop = leg - math.sqrt(max(leg * leg - dx * dx, 0.0))
        feet = {side: p.ankles[side] + np.array([side * dx, air, 0.0]) for side in (RIGHT, LEFT)}
        pelvis = np.array([0.0, air - drop, 0.0])
        return _figure(p, arms, pelvis=pelvis, feet=feet)

    variant = ("wide" if spread > 0.14 * h else "narrow") + ("-cut" if cut else "")
    return _take(
        rng,
        _label("jumping_jacks"),
        variant,
        p,
        pose_at,
        max(duration, 2.6 * period + 0.3),
        blend_s=(0.0, 0.0),
        lead_s=lead_s,
    )


def _bend_plan(
    rng: Rng, n: int, down: tuple[float, float], hold: tuple[float, float]
) -> tuple[Callable[[float], float], float]:
    """How far down (0 standing, 1 the deepest) over time for ``n`` bends, and how long."""
    legs = []
    for i in range(n):
        legs.append(
            (
                _u(rng, *down),
                _u(rng, *hold),
                _u(rng, *down),
                _u(rng, 0.4, 1.2) if i < n - 1 else 0.0,
            )
        )
    total = sum(sum(leg) for leg in legs)

    def depth(tau: float) -> float:
        if tau < 0:
            return 0.0
        for d, h, u, rest in legs:
            if tau < d:
                return _smooth(tau / d)
            tau -= d
            if tau < h:
                return 1.0
            tau -= h
            if tau < u:
                return 1.0 - _smooth(tau / u)
            tau -= u
            if tau < rest:
                return 0.0
            tau -= rest
        return 0.0

    return depth, total


def bow(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Bowing: bending forward from the hips, head and shoulders going down, then back up.

    Definition: bending forward from the hips, the head and shoulders going down clearly
    toward the knees, then coming back up; the hands stay above the knees. Spans: one or
    two bows of 40-85 degrees, going down in 0.6-1.5 s, held 0.2-1 s, coming up as slowly;
    the hips going back as the trunk goes forward, the knees straight or a little bent, the
    head looking down; the hands on the hips, on the belly and behind the back (a formal
    bow), clasped in front, sliding down the front of the thighs or hanging from the
    shoulders (only in bows shallow enough that they stay above the knees). A take whose
    wrists would come below the knees is drawn again with the hands on the hips.
    """
    p, cut = _person(rng, view, top=0.3, bottom=-1.0, whole_body=True)
    body = p.body
    h = body.height
    n = 1 if rng.random() < 0.6 else 2
    depth, total = _bend_plan(rng, n, (0.6, 1.5), (0.2, 1.0))
    deepest = math.radians(_u(rng, 40.0, 85.0))
    back = _u(rng, 0.05, 0.12) * h
    knee_drop = _u(rng, 0.0, 0.02) * h
    look = math.radians(_u(rng, 10.0, 35.0))
    style = str(rng.choice(["hips", "belly_back", "front", "thighs", "hang"]))
    shoulders = _shoulders(body)
    ua, fa = _lengths(body)
    hip_y = -body.torso
    targets = {
        "hips": {
            s: np.array([s * body.hip_width / 2 * 1.1, hip_y + 0.04 * h, 0.02 * h])
            for s in (RIGHT, LEFT)
        },
        "belly_back": {
            RIGHT: np.array([0.0, hip_y + 0.09 * h, 0.09 * h]),
            LEFT: np.array([0.02 * h, hip_y + 0.06 * h, -0.09 * h]),
        },
        "front": {s: np.array([s * 0.015 * h, hip_y + 0.02 * h, 0.12 * h]) for s in (RIGHT, LEFT)},
    }

    def arms_at(style: str, bend: float, pelvis: Vec, frac: float) -> Arms:
        if style in targets:
            hint = {"hips": 0.0, "belly_back": -0.5, "front": 0.0}[style]
            return {
                s: reach(shoulders[s], targets[style][s], np.array([s, -0.3, hint]), (ua, fa))
                for s in (RIGHT, LEFT)
            }
        arms = {}
        for s in (RIGHT, LEFT):
            if style == "thighs":
                hip = body.hip(s) + pelvis
                knee = p.ankles[s] + np.array([0.0, body.shin, 0.0]) + pelvis * 0.5
                goal = hip + (0.15 + 0.55 * frac) * (knee - hip) + np.array([0.0, 0.0, 0.06 * h])
            else:  # hanging from the shoulders
                goal_down = np.array([s * 0.02 * h, -(ua + fa), 0.03 * h])
                shoulder_w = hip_c + rot_x(bend) @ (shoulders[s] - hip_c) + pelvis
                goal = shoulder_w + goal_down
            arms[s] = reach(
                shoulders[s], _to_trunk(p, goal, bend, pelvis), np.array([s, -0.5, -0.2]), (ua, fa)
            )
        return arms

    hip_c = (body.hip(RIGHT) + body.hip(LEFT)) / 2.0

    def make(style: str) -> Callable[[float], Vec]:
        def pose_at(tau: float) -> Vec:
            d = depth(tau)
            bend = deepest * d
            pelvis = np.array([0.0, -knee_drop * d, -back * math.sin(bend)])
            feet = dict(p.ankles)
            arms = p.rest if d <= 0 and style == "hang" else arms_at(style, bend, pelvis, d)
            return _figure(p, arms, bend=bend, pelvis=pelvis, feet=feet, head_pitch=-look * d)

        return pose_at

    pose_at = make(style)
    # The definition as a check: at the deepest, the wrists stay above the knees.
    j = pose_at(_deepest_time(depth, total))
    if (
        min(j[Joint.RIGHT_WRIST, 1], j[Joint.LEFT_WRIST, 1])
        < max(j[Joint.RIGHT_KNEE, 1], j[Joint.LEFT_KNEE, 1]) + 0.07 * h
    ):
        style = "hips"
        pose_at = make(style)
    variant = style + ("-twice" if n == 2 else "") + ("-cut" if cut else "")
    return _take(
        rng,
        _label("bow"),
        variant,
        p,
        pose_at,
        max(duration, total + 0.2),
        blend_s=(0.0, 0.0),
        lead_s=lead_s,
    )


def _deepest_time(depth: Callable[[float], float], total: float) -> float:
    ts = np.linspace(0.0, total, 200)
    return float(ts[int(np.argmax([depth(float(t)) for t in ts]))])


def touch_toes(
    rng: Rng,
    duration: float = 3.0,
    view: ViewRange | None = None,
    *,
    lead_s: tuple[float, float] = LEAD_S,
) -> Sequence:
    """Touching the toes: bending down until a hand reaches below the knees, standing up.

    Definition: bending down until one hand or both reach below the knees (the shins, the
    feet or the floor), the legs straight or bent, then standing up again. Spans: the legs
    straight (a little bent at most) or bent in a squat (the hips 8-25 % of the height
    lower, the knees forward); both hands (seven takes in ten) or one, the other hanging
    or on its knee; the hands on the shins (from just under the knee to the ankle), on the
    feet or on the floor in front of them; the trunk bending as far as that needs (up to
    150 degrees; a bend too deep for straight legs bends the knees); one or two times,
    going down in 0.7-1.6 s, staying 0.3-1.5 s, the head looking down.
    """
    p, cut = _person(rng, view, top=0.3, bottom=-1.0, whole_body=True)
    body = p.body
    h = body.height
    ua, fa = _lengths(body)
    squat = bool(rng.random() < 0.45)
    both = bool(rng.random() < 0.7)
    spot = str(rng.choice(["shin", "foot", "floor"]))
    frac = _u(rng, 0.2, 1.0)
    floor_z = _u(rng, 0.06, 0.2) * h
    extra = math.radians(_u(rng, 0.0, 8.0))
    look = math.radians(_u(rng, 15.0, 40.0))
    n = 1 if rng.random() < 0.6 else 2
    depth, total = _bend_plan(rng, n, (0.7, 1.6), (0.3, 1.5))
    shoulders = _shoulders(body)
    hip_c = (body.hip(RIGHT) + body.hip(LEFT)) / 2.0
    other_style = str(rng.choice(["hang", "knee"]))

    def legs(drop: float) -> tuple[Vec, dict[int, tuple[Vec, Vec]]]:
        pelvis = np.array([0.0, -drop, -0.5 * drop])
        out = {}
        for s in (RIGHT, LEFT):
            knee, ankle = reach(
                body.hip(s) + pelvis,
                p.ankles[s],
                np.array([0.15 * s, 0.0, 1.0]),
                (body.thigh, body.shin),
            )
            out[s] = (knee, ankle)
        return pelvis, out

    def goal_of(s: int, lg: dict[int, tuple[Vec, Vec]]) -> Vec:
        knee, ankle = lg[s]
        fwd = np.array([0.0, 0.0, 0.05 * h])
        if spot == "shin":
            return np.asarray(
                knee + frac * (ankle - knee) + fwd - np.array([0.0, 0.03 * h, 0.0]),
                dtype=np.float64,
            )
        if spot == "foot":
            return np.asarray(ankle + np.array([0.0, 0.01 * h, 0.08 * h]), dtype=np.float64)
        return np.array([s * body.hip_width / 2, ankle[1] - 0.02 * h, floor_z])

    def shoulder_w(s: int, bend: float, pelvis: Vec) -> Vec:
        return np.asarray(hip_c + rot_x(bend) @ (shoulders[s] - hip_c) + pelvis, dtype=np.float64)

    # The deepest pose: the trunk bent until the hands reach their goal.
    for drop_frac in ([0.0, 0.01, 0.02] if not squat else [_u(rng, 0.08, 0.25)]) + [0.1, 0.2, 0.3]:
        drop = drop_frac * h
        pelvis_d, lg = legs(drop)
        reach_sides = (RIGHT, LEFT) if both else (RIGHT,)
        found = None
        for deg in range(30, 152, 2):
            b = math.radians(deg)
            if all(
                np.linalg.norm(goal_of(s, lg) - shoulder_w(s, b, pelvis_d)) < 0.97 * (ua + fa)
                for s in reach_sides
            ):
                found = b
                break
        if found is not None:
            break
    else:
        found, drop = math.radians(150.0), 0.3 * h
    deepest, deepest_drop = found + extra, drop
    squat = squat or deepest_drop > 0.05 * h

    def pose_at(tau: float) -> Vec:
        d = depth(tau)
        if d <= 0:
            return _figure(p, p.rest)
        bend = deepest * d
        pelvis, lg = legs(deepest_drop * d)
        feet = {s: lg[s][1] for s in (RIGHT, LEFT)}
        arms: Arms = {}
        for s in (RIGHT, LEFT):
            sh = shoulder_w(s, bend, pelvis)
            hang = sh + np.array([s * 0.02 * h, -0.95 * (ua + fa), 0.04 * h])
            if s == RIGHT or both:
                _, lg_full = legs(deepest_drop)
                target = hang + _smooth(d) * (goal_of(s, lg_full) - hang)
            elif other_style == "knee":
                target = lg[s][0] + np.array([0.0, 0.03 * h, 0.05 * h])
            else:
                target = hang
            arms[s] = reach(
                shoulders[s],
                _to_trunk(p, target, bend, pelvis),
                np.array([s, -0.4, -0.3]),
                (ua, fa),
            )
        return _figure(p, arms, bend=bend, pelvis=pelvis, feet=feet, head_pitch=-look * d)

    variant = (
        ("squat" if squat else "straight")
        + ("-both" if both else "-one")
        + f"-{spot}"
        + ("-cut" if cut else "")
    )
    return _take(
        rng,
        _label("touch_toes"),
        variant,
        p,
        pose_at,
        max(duration, total + 0.2),
        blend_s=(0.0, 0.0),
        lead_s=lead_s,
    )


MOVE_GENERATORS: dict[str, MoveGenerator] = {
    "wave": wave,
    "clap": clap,
    "flap": flap,
    "swim": swim,
    "jump": jump,
    "march": march,
    "climb": climb,
    "beckon": beckon,
    "jumping_jacks": jumping_jacks,
    "bow": bow,
    "touch_toes": touch_toes,
    "knock": knock,
}
"""Each movement's generator, by the generator name its pose entry gives
(rhymes/poses.yaml); the moulinet's is in sequences.py."""
