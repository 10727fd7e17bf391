"""Synthetic takes of the whole-body movements: jump, march, jumping jacks, bow, touch toes
(see people.py)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from server.vision.skeleton import Joint
from server.vision.synthetic.body import (
    LEFT,
    RIGHT,
    Vec,
    ViewRange,
    rot_x,
)
from server.vision.synthetic.clips import Sequence
from server.vision.synthetic.kinematics import (
    direction,
    free_arm,
    reach,
)
from server.vision.synthetic.moves.people import (
    GRAVITY,
    LEAD_S,
    Arms,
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
    _to_trunk,
    _u,
)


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
