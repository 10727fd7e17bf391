"""Synthetic takes of the two-arm movements: clap, flap, swim, climb (see people.py)."""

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
    reach,
)
from server.vision.synthetic.moves.people import (
    LEAD_S,
    Rng,
    _figure,
    _label,
    _lengths,
    _lifted_leg,
    _person,
    _rise,
    _shoulders,
    _smooth,
    _take,
    _tempo,
    _u,
    _within_reach,
)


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
    takes), one hand coming down on the other (a toddler's clap, the elbows bent: the hands
    within three quarters of the arm's reach) or on a slant; 1.2-3.5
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
    if style == "down":
        # A hand coming down on the other is held before the belly with both elbows bent
        # (straight arms meeting low are hands hanging, the wrists passing: not a clap).
        centre = _within_reach(body, centre, 0.75)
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
    hand lower meanwhile; the knees may lift in turn too. Spans: the reaching arm 160-178
    degrees up, straight ahead or turned out by up to 12 degrees (about above its own
    shoulder, like holding a ladder's rail); the lower hand holding a rung at shoulder
    to face height, a rung (12 % of the height) or more below the other (the upper arm
    50-95 degrees up, the forearm up); a full cycle (both
    hands) every 1-2.2 s, at least 2.6; in four takes in ten the knees lift in turn as
    well (then the whole body is in view).
    """
    knees = bool(rng.random() < 0.4)
    p, cut = _person(rng, view, top=0.4, bottom=-0.35, whole_body=knees)
    body = p.body
    # The reaching hand about straight above its own shoulder, like holding a rail: at
    # most 20 degrees off vertical, and then straight ahead or turned out by up to 12
    # degrees (its wrist within a tenth of a shoulder width outside the shoulder).
    up_e, up_a = _u(rng, 160.0, 178.0), _u(rng, 78.0, 90.0)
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
