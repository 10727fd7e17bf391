"""Synthetic takes of the one-hand movements: wave, beckon, knock (see people.py)."""

from __future__ import annotations

import math

import numpy as np

from server.vision.synthetic.body import (
    LEFT,
    RIGHT,
    Vec,
    ViewRange,
)
from server.vision.synthetic.clips import Sequence
from server.vision.synthetic.kinematics import (
    assemble,
    direction,
    free_arm,
    frontal_up,
    reach,
)
from server.vision.synthetic.moves.people import (
    LEAD_S,
    Rng,
    _label,
    _lengths,
    _person,
    _rise,
    _shoulders,
    _take,
    _tempo,
    _u,
    _within_reach,
)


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

    Definition: one fist raised in front of the body at about shoulder or head height, the
    elbow bent and the forearm up, rapping forward and back at least three times in quick
    succession, either hand.
    Spans: either hand (mirrored takes), the other at rest; the fist from just under the
    shoulders to head height, 10-18 % of the height in front (the elbow bent forward and
    down, so the forearm stands up rather than pointing at the camera), in front of its
    shoulder or toward the midline; bursts of 3-6 raps at 2.5-5 a second with pauses of
    0.3-0.8 s, each rap 2-5 % of the height forward (toward the door, often the camera: seen from the
    front it barely moves in the image) and a little down, as a forearm pivoting at the
    elbow does.
    """
    p, cut = _person(rng, view, top=0.25, bottom=-0.3, whole_body=False)
    body = p.body
    h = body.height
    base = np.array(
        [RIGHT * _u(rng, -0.02, 0.12) * h, _u(rng, -0.03, 0.17) * h, _u(rng, 0.1, 0.18) * h]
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
    hint = np.array([RIGHT * 0.6, -1.0, 0.4])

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
