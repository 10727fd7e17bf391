"""Movement recognisers (body): jump, march, jumping jacks, bow and touch the toes.

These are whole-body movements: a jump moves the neck and the hips together, so a
per-frame body frame (neck origin) does not see it. Every measure here is taken against
the window's own *standing body*: a joint's standing level is a quantile of its track
over the window (most of a window is spent standing, or near it), lengths in the window's
shoulder width (:meth:`FrameWindow.shoulder_width`), y down as in the image. The
thresholds are set from the definitions (rhymes/poses.yaml) with a margin both ways, for
children (smaller amplitude, any pace) as for adults; they are not fitted to any data.
A movement whose facts need the legs (all of these) cannot be judged while the legs are
out of view (a child close to the camera): it then scores 0.

Jump (what counts): both feet leave the floor and the hips rise clearly above where they
stood, in the same frames, at least once, and come back down. Against the window's
standing level (the hips' median height, the ankles' floor level), the recogniser asks that

1. both ankles rise off their floor level together (>= 0.15 shoulder widths: a child's
   small hop lifts the feet a few centimetres, Kinect and OpenPose ankle jitter is a few
   hundredths);
2. in those frames the hips are >= 0.3 shoulder widths above their standing height
   (a bob of the knees or a squat only lowers the hips; standing up from a chair raises
   them but leaves the feet on the floor);
3. the hips come back down afterwards (most of the way to standing);
4. the body does not land with the feet wide apart and the arms over the head in the same
   frame (that is a jumping jack, which contains a jump); arms swung up to take off, or
   feet spread in the air, are a jump's.

March (what counts): walking in place, the knees lifting in turn, each at least twice,
the feet coming off the floor, the body staying where it is. The step is the difference
of the two legs' heights (ankle and knee, the left's above the right's): it swings one
way when the left leg lifts and the other way when the right does, and cancels the body's
bob, which moves both legs together. The recogniser asks that this alternation swings
>= 0.045 shoulder widths each way with each leg lifting at least twice (one knee bob, a
kick or a lunge lift one knee once; a jump or a squat bends both together), that each
foot rises off the floor (>= 0.06), that the body stays upright (no lunge or squat), the
feet under it and the hands below the head (a hand over the head for more than a moment
is climbing a ladder), and that the hips do not travel (walking across the room is not
marching).
Swinging the arms counts for nothing either way. The count of each leg's lifts includes
the share of the lift under way, so a march that goes on keeps its score while its
oldest step leaves the window and the next is still rising. A march whose steps the
skeleton does not show (the legs' alternation at the camera's jitter, 0.01-0.03
shoulder widths) is not recognised: nothing in the picture tells it from standing. Nor
does the rest of the body: the trunk sways from foot to foot (0.05-0.2 shoulder widths)
and the arms swing in such takes, but a body swaying or swinging its arms standing does
the same, and the sway keeps no steady timing with the legs' faint alternation.

Jumping jacks (what counts): the arms swing from the sides (wrists below the shoulders)
to above the head (wrists >= 0.5 shoulder widths above the neck, about the top of the
head) and back at least twice, both arms, and the feet jump apart as the arms go up and
together as they come down: the ankles' gap opens by >= 0.5 shoulder widths at least
twice, in step with the arms. Raising the arms alone (the letter Y, flapping, climbing)
is not a jumping jack, nor is stepping the feet apart alone. The count grows with the
second jack (the share of the way up its arms and feet have come), so the score reaches
0.5 half-way through the second jack and the game's hold ends as it completes: a jack
contains arm flaps, and the first movement held takes the take.

Bow (what counts): bending forward from the hips, the head going down toward the hips and
knees, then coming back up; the hands stay above the knees. The lean is how much the
head-to-hips height shrinks from standing (a forward bend seen from the front shortens
it; a lunge, a squat or a knee bob lower head and hips together and do not): it must
shrink by >= 30% (about 30 degrees of bending) with standing before and after, and
the lower hand must stay above the standing knees all the while. Sitting down and
standing up is not a bow (the hips go down with the head).

Touch the toes (what counts): bending down until a hand reaches below the knees (shins,
feet, floor), legs straight or bent, then standing up again. The lower wrist must go
>= 0.1 shoulder widths below the standing knees' height, the head going down >= 0.8
shoulder widths from standing (a real bend, not a hand dropped to the knee), with standing
before and after (rising from a chair is not touching the toes).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from server.vision.recognition.moves.signals import correlation, swings
from server.vision.recognition.moves.window import FrameWindow, WindowRecogniser, ramp
from server.vision.skeleton import Joint

Track = NDArray[np.float64]

# Fewest frames with the legs seen, as a share of the window, before a leg movement is
# judged (legs out of view for most of the window: cannot be judged).
LEGS_SEEN = (0.4, 0.6)


_SCALED: dict[int, tuple[FrameWindow, NDArray[np.float64]]] = {}


def _scaled(window: FrameWindow) -> NDArray[np.float64]:
    """The window's joints in shoulder widths, shape (N, 18, 2), computed once a window."""
    key = id(window)
    hit = _SCALED.get(key)
    if hit is not None and hit[0] is window:
        return hit[1]
    scaled = window.xy / window.shoulder_width()
    _SCALED.clear()
    _SCALED[key] = (window, scaled)
    return scaled


def _y(window: FrameWindow, joint: Joint) -> Track:
    """One joint's height track in shoulder widths (y down), NaN where unseen."""
    return _scaled(window)[:, int(joint), 1]


def _x(window: FrameWindow, joint: Joint) -> Track:
    """One joint's horizontal track in shoulder widths, NaN where unseen."""
    return _scaled(window)[:, int(joint), 0]


def _mid(a: Track, b: Track) -> Track:
    """The mean of two tracks, either alone where the other is unseen."""
    both = np.isfinite(a) & np.isfinite(b)
    out = np.where(np.isfinite(a), a, b)
    out[both] = (a[both] + b[both]) / 2
    return out


def _pct(values: Track, q: float) -> float:
    """A percentile of the seen values (NaN when none)."""
    good = np.sort(values[np.isfinite(values)])
    if not len(good):
        return math.nan
    return float(good[min(len(good) - 1, int(round(q / 100 * (len(good) - 1))))])


def _robust_max(values: Track, k: int = 2) -> float:
    """The ``k``-th largest seen value (a one-frame glitch does not make a peak)."""
    good = values[np.isfinite(values)]
    if not len(good):
        return math.nan
    return float(np.partition(good, len(good) - min(k, len(good)))[len(good) - min(k, len(good))])


def _dip(values: Track) -> tuple[float, float, int]:
    """A track going down and back up (y down: "down" is the track falling here, the
    caller passes e.g. a height above something).

    Returns the dip's depth (the smaller of the standing levels before and after the
    lowest frame, minus the lowest value), the depth before it and the lowest frame's
    index. (NaN, NaN, -1) when nothing is seen.
    """
    good = np.isfinite(values)
    if good.sum() < 3:
        return math.nan, math.nan, -1
    filled = np.where(good, values, np.inf)
    low = int(np.argmin(filled))
    before = float(np.nanmax(values[: low + 1]))
    after = float(np.nanmax(values[low:]))
    bottom = float(values[low])
    return min(before, after) - bottom, before - bottom, low


def _seen_share(window: FrameWindow, *joints: Joint) -> float:
    """The share of the window's frames where all of ``joints`` were seen."""
    mask = window.seen(*joints)
    return float(mask.mean()) if len(mask) else 0.0


def _arms_up(window: FrameWindow) -> tuple[Track, Track]:
    """Each wrist's height above the neck, shoulder widths (positive above)."""
    neck = _y(window, Joint.NECK)
    return neck - _y(window, Joint.RIGHT_WRIST), neck - _y(window, Joint.LEFT_WRIST)


# Jumping jacks and the jump's exclusion share these: wrists >= 0.5 shoulder widths above
# the neck are over the head (the head's top is 0.7-1 above the neck, the arms reach it at
# about 0.5 in a child's quick jack); below the shoulders (<= -0.1) is "from the sides".
ARM_DOWN, ARM_UP = -0.1, 0.5
# The ankles' gap opening by this much over its closed width is "apart" (a jack's stance
# is 1-2 shoulder widths wider; shuffling feet moves them a tenth or two).
FEET_OPEN = (0.2, 0.5)


class JumpRecogniser(WindowRecogniser):
    """Jump: both feet off the floor, the hips rising above standing, and landing."""

    generator = "jump"
    # A jump with its crouch and landing takes about a second; standing around it in the
    # window gives the standing level.
    window_s: ClassVar[float] = 3.0

    # Both feet rise off their floor level together, shoulder widths.
    FEET = (0.07, 0.15)
    # The hips rise above their standing height, shoulder widths ("clearly": a third of a
    # shoulder width, half of an adult's small hop; a knee bob only lowers them).
    HIPS = (0.15, 0.3)
    # The share of the rise the hips come back down after the peak.
    LANDING = (0.5, 0.8)
    # The longest a jump keeps the hips up, seconds: 0.6 s in the air is a 45 cm jump;
    # with the rise and fall around standing level, 0.8 s each side leaves a margin.
    AIRTIME_S = 0.8

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Score the window (see the module docstring)."""
        legs = ramp(_seen_share(window, Joint.RIGHT_ANKLE, Joint.LEFT_ANKLE), LEGS_SEEN)
        if legs == 0.0:
            return 0.0, {"legs_seen": 0.0}
        hips = _mid(_y(window, Joint.RIGHT_HIP), _y(window, Joint.LEFT_HIP))
        ar, al = _y(window, Joint.RIGHT_ANKLE), _y(window, Joint.LEFT_ANKLE)
        # Floor level: the ankles' lowest positions (the upper quantile of y, y down).
        feet = np.fmin(_pct(ar, 80) - ar, _pct(al, 80) - al)
        feet[~(np.isfinite(ar) & np.isfinite(al))] = np.nan
        # Standing height: a jump spends a fraction of a second in the air, a lunge or a
        # bend seconds lower down, so the upper quarter of the hips' heights is standing.
        rise = _pct(hips, 25) - hips
        # Both in the same frame: the weaker of the two facts, frame by frame.
        feet_part = np.clip((feet - self.FEET[0]) / (self.FEET[1] - self.FEET[0]), 0, 1)
        hips_part = np.clip((rise - self.HIPS[0]) / (self.HIPS[1] - self.HIPS[0]), 0, 1)
        both = np.fmin(feet_part, hips_part)
        if not np.isfinite(both).any():
            return 0.0, {"legs_seen": legs}
        both = np.where(np.isfinite(both), both, -1.0)
        peak = int(np.argmax(both))
        airborne = float(both[peak])
        height = float(rise[peak])
        # Up and down again within AIRTIME_S either side of the peak: a body that rises and
        # stays up (standing up from a bend, a lunge or a chair) has not jumped.
        near = np.abs(window.t - window.t[peak]) <= self.AIRTIME_S
        before = rise[: peak + 1][near[: peak + 1]]
        after = rise[peak:][near[peak:]]
        if height > 0:
            took_off = (height - float(np.nanmin(before))) / height
            landed = (height - float(np.nanmin(after))) / height
        else:
            took_off = landed = 0.0
        landing = ramp(min(took_off, landed), self.LANDING)
        # A jumping jack's landing: feet wide apart with the arms over the head.
        jack = _jack_landing(window, peak, rise)
        not_jack = 1.0 - jack
        score = legs * airborne * landing * not_jack
        return score, {
            "reps": 1.0 if airborne >= 0.5 and landing >= 0.5 else 0.0,
            "reps_needed": 1.0,
            "amplitude_sw": height,
            "amplitude_needed_sw": self.HIPS[1],
            "feet_sw": float(feet[peak]) if np.isfinite(feet[peak]) else 0.0,
            "legs_seen": legs,
            "airborne": airborne,
            "landing": landing,
            "not_jack": not_jack,
        }


def _jack_landing(window: FrameWindow, at: int, rise: Track) -> float:
    """How much the frames around ``at`` (half a second either side) look like a jumping
    jack's landing, in [0, 1]: in the same frame, the body down on its feet (the hips back
    within ``JumpRecogniser.HIPS[0]`` of standing), the feet apart and both arms over the
    head. Frame by frame, not over the half second: a jump swings the arms up to take off
    and may spread its feet in the air, but lands with the feet under it."""
    half = max(1, int(np.searchsorted(window.t, window.t[at] + 0.5) - at))
    lo, hi = max(0, at - half), min(len(window.t), at + half + 1)
    up_r, up_l = _arms_up(window)
    arms = np.clip((np.fmin(up_r[lo:hi], up_l[lo:hi]) - ARM_DOWN) / (ARM_UP - ARM_DOWN), 0, 1)
    sep = np.abs(_x(window, Joint.LEFT_ANKLE) - _x(window, Joint.RIGHT_ANKLE))
    opened = sep[lo:hi] - _pct(sep, 10)
    feet = np.clip((opened - FEET_OPEN[0]) / (FEET_OPEN[1] - FEET_OPEN[0]), 0, 1)
    down = rise[lo:hi] < JumpRecogniser.HIPS[0]
    landing = np.fmin(arms, feet)[down & np.isfinite(arms) & np.isfinite(feet)]
    return float(landing.max()) if len(landing) else 0.0


def _smooth(values: Track) -> Track:
    """A 3-frame moving mean (NaN where the frame or a neighbour is unseen): one frame's
    jitter of a pixel or two does not make a step."""
    if len(values) < 3:
        return values.copy()
    out = np.full_like(values, np.nan)
    out[1:-1] = (values[:-2] + values[1:-1] + values[2:]) / 3
    return out


def _turns(values: Track, level: float) -> tuple[float, float]:
    """How many times the track went over ``+level`` and how many times under
    ``-level``, counting a side again only after the other side was reached (a hysteresis
    count of the alternation: jitter around zero counts nothing), plus, for the side the
    track is heading to, the share of the way from zero to its level that the step under
    way has come (so the count does not drop by a whole step when the oldest step leaves
    the window while the next is under way: the score stays up while the march goes on)."""
    good = values[np.isfinite(values)]
    state = np.where(good >= level, 1, np.where(good <= -level, -1, 0))
    marked = np.flatnonzero(state)
    if not len(marked):
        return 0.0, 0.0
    runs = state[marked]
    starts = np.concatenate(([True], runs[1:] != runs[:-1]))
    ups, downs = float((runs[starts] > 0).sum()), float((runs[starts] < 0).sum())
    last = int(runs[-1])
    # The way the track has come since it left its last side toward the other one.
    tail = good[marked[-1] + 1 :]
    if len(tail):
        toward = float(np.max(-last * tail)) / level
        share = min(max(toward, 0.0), 1.0) * 0.99
        if last > 0:
            downs += share
        else:
            ups += share
    return ups, downs


# The levels a step's size and a foot's rise are measured on, shoulder widths (a
# twentieth of a centimetre's resolution is far finer than the joints' jitter).
STEP_LEVELS = np.arange(0.01, 0.2, 0.005)
FOOT_LEVELS = np.arange(0.01, 0.3, 0.005)


def _largest(levels: NDArray[np.float64], holds: Callable[[float], bool]) -> float:
    """The largest of ``levels`` (ascending) at which ``holds`` is true, 0 when none; the
    fact must hold below a level where it holds (a count over a threshold: the higher the
    threshold, the fewer), so a bisection finds it in a few tries."""
    lo, hi = 0, len(levels)  # holds at every index below lo; not at hi and above
    if not hi or not holds(float(levels[0])):
        return 0.0
    lo = 1
    while lo < hi:
        mid = (lo + hi) // 2
        if holds(float(levels[mid])):
            lo = mid + 1
        else:
            hi = mid
    return float(levels[lo - 1])


class MarchRecogniser(WindowRecogniser):
    """March: walking in place, the feet and knees lifting in turn, each at least twice."""

    generator = "march"
    # Two steps of each leg at a slow walking pace (1.2 s a stride) fit in 3 s.
    window_s: ClassVar[float] = 3.0

    # The step: how far one leg's ankle and knee rise above the other's, shoulder widths,
    # as half of the alternation's swing (the track goes from -LIFT to +LIFT and back).
    # The difference of the two legs cancels the body's bob (it moves both together),
    # so a small step is still seen: a foot lifted 3-4 cm off the floor by an adult (a
    # shoulder width is ~40 cm; a child's ~28 cm, its small step about as many shoulder
    # widths) swings the difference by 0.08-0.1; Kinect and pose jitter on the smoothed
    # difference is about 0.01-0.02.
    LIFT = (0.025, 0.045)
    # Each foot's rise off its floor level, shoulder widths: the foot leaving the floor (a
    # few centimetres: 0.05-0.1 shoulder widths; ankle jitter on the floor is 0.01-0.02).
    FOOT = (0.04, 0.06)
    # Each leg's lifts: the definition's "each at least twice" (R L R L: three changes of
    # the leading leg; the first lift may have begun before the window).
    REPS = (1.0, 2.0)
    # The body upright and the standing leg straight: the hips' height above the lower
    # ankle and the neck's above the hips stay this share of standing (a lunge or a squat
    # lowers the hips by a quarter or more, a bend shortens the trunk as much; lifting
    # the other knee does neither).
    UPRIGHT = (0.75, 0.85)
    # The feet stay under the body: the ankles' gap opening over its closed width, shoulder
    # widths (a jumping jack or a side step opens it by a shoulder width).
    FEET_APART = (0.7, 0.4)
    # The share of the window with a hand over the head (falling ramp): climbing a ladder
    # lifts the knees in turn too, a hand reaching over the head from the first rung (a
    # climber starting with the legs has a hand up a quarter of the window or more before
    # the other hand's turn); marching's arms swing at the sides or rest, below the head.
    # A tenth (0.3 s of the window) leaves room for a hand raised for a moment.
    HANDS_UP = (0.25, 0.1)
    # The hips' travel across the window, shoulder widths: walking in place sways a little.
    TRAVEL = (1.5, 0.8)

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Score the window (see the module docstring)."""
        legs = ramp(
            _seen_share(
                window, Joint.RIGHT_KNEE, Joint.LEFT_KNEE, Joint.RIGHT_ANKLE, Joint.LEFT_ANKLE
            ),
            LEGS_SEEN,
        )
        if legs == 0.0:
            return 0.0, {"legs_seen": 0.0}
        ar, al = _y(window, Joint.RIGHT_ANKLE), _y(window, Joint.LEFT_ANKLE)
        kr, kl = _y(window, Joint.RIGHT_KNEE), _y(window, Joint.LEFT_KNEE)
        # The left leg's ankle and knee above the right's (y down), around their usual
        # difference: positive when the left leg is up, negative when the right is.
        diff = _smooth(((ar - al) + (kr - kl)) / 2)
        diff = diff - _pct(diff, 50)

        # The step's size: the largest level at which each leg still lifts twice.
        def twice(level: float) -> bool:
            return min(_turns(diff, level)) >= self.REPS[1]

        amplitude = _largest(STEP_LEVELS, twice)
        reps = float(min(_turns(diff, self.LIFT[1])))
        # Each foot off the floor and down again: its ankle rising from its own floor level
        # (the ankle's lowest positions: a marching foot is down most of the time) and back,
        # the largest rise it makes so (the alternation above counts the steps).
        feet = []
        for ankle in (ar, al):
            rise = _smooth(_pct(ankle, 80) - ankle)

            def off(level: float, rise: Track = rise) -> bool:
                return swings(rise, level / 3, level) >= 1

            feet.append(_largest(FOOT_LEVELS, off))
        hips = _mid(_y(window, Joint.RIGHT_HIP), _y(window, Joint.LEFT_HIP))
        height = np.fmax(ar, al) - hips
        standing = _pct(height, 75)
        trunk = hips - _y(window, Joint.NECK)
        upright = min(
            _pct(height, 5) / standing if standing > 0 else math.nan,
            _pct(trunk, 5) / _pct(trunk, 75) if _pct(trunk, 75) > 0 else math.nan,
        )
        sep = np.abs(_x(window, Joint.LEFT_ANKLE) - _x(window, Joint.RIGHT_ANKLE))
        opened = _robust_max(sep, 3) - _pct(sep, 10)
        wrist_r, wrist_l = _arms_up(window)
        hands_up = float(np.mean(np.fmax(wrist_r, wrist_l) >= ARM_UP))
        hips_x = _mid(_x(window, Joint.RIGHT_HIP), _x(window, Joint.LEFT_HIP))
        travel = _pct(hips_x, 95) - _pct(hips_x, 5)
        parts = {
            "legs_seen": legs,
            "repetition": ramp(reps, self.REPS),
            "lift": ramp(amplitude, self.LIFT),
            "feet_off": ramp(min(feet), self.FOOT),
            "upright": ramp(upright, self.UPRIGHT),
            "feet_together": ramp(opened, self.FEET_APART),
            "hands_low": ramp(hands_up, self.HANDS_UP),
            "in_place": ramp(travel, self.TRAVEL),
        }
        score = float(np.prod(list(parts.values())))
        return score, {
            "reps": reps,
            "reps_needed": self.REPS[1],
            "amplitude_sw": amplitude,
            "amplitude_needed_sw": self.LIFT[1],
            **parts,
        }


def _rises(values: Track, low: float, high: float) -> float:
    """How many times the track went from at or under ``low`` to at or over ``high`` (as
    :func:`swings` counts them), plus the share of the way from ``low`` to ``high`` that
    the rise under way has come: the count grows as the movement is done, so the score
    rises with the second repetition instead of jumping when it ends, and the game's hold
    runs while the arms go up the second time."""
    count = 0.0
    good = values[np.isfinite(values)]
    # A window that opens with the track at least half-way down has seen it come from
    # down (the window cut the start of the rise off, or the body's resting level is a
    # little above ``low``: feet standing a little apart before the first jump).
    armed = bool(len(good)) and float(good[0]) <= (low + high) / 2
    top = max(low, float(good[0])) if armed else low
    for v in good:
        if v <= low:
            armed, top = True, low
        elif armed:
            if v >= high:
                count += 1.0
                armed = False
            else:
                top = max(top, float(v))
    if armed:
        count += (top - low) / (high - low)
    return count


class JumpingJacksRecogniser(WindowRecogniser):
    """Jumping jacks: arms from the sides to over the head and feet apart, twice."""

    generator = "jumping_jacks"
    # Two jacks at a child's slow pace (about 1.5 s each) with a little standing either side.
    window_s: ClassVar[float] = 4.0

    REPS = (1.0, 2.0)
    # The arms' height and the feet's gap in step (correlation over the window).
    TOGETHER = (0.1, 0.35)

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Score the window (see the module docstring)."""
        legs = ramp(_seen_share(window, Joint.RIGHT_ANKLE, Joint.LEFT_ANKLE), LEGS_SEEN)
        if legs == 0.0:
            return 0.0, {"legs_seen": 0.0}
        up_r, up_l = _arms_up(window)
        arm_reps = min(_rises(up_r, ARM_DOWN, ARM_UP), _rises(up_l, ARM_DOWN, ARM_UP))
        arms_height = np.fmin(up_r, up_l)
        sep = np.abs(_x(window, Joint.LEFT_ANKLE) - _x(window, Joint.RIGHT_ANKLE))
        closed = _pct(sep, 10)
        feet_reps = _rises(sep - closed, FEET_OPEN[0] / 2, FEET_OPEN[1])
        opened = _robust_max(sep, 3) - closed
        reps = float(min(arm_reps, feet_reps))
        in_step = correlation(arms_height, sep)
        parts = {
            "legs_seen": legs,
            "arm_reps": ramp(float(arm_reps), self.REPS),
            "feet_reps": ramp(float(feet_reps), self.REPS),
            "feet_apart": ramp(opened, FEET_OPEN),
            "in_step": ramp(in_step, self.TOGETHER),
        }
        score = float(np.prod(list(parts.values())))
        return score, {
            "reps": reps,
            "reps_needed": self.REPS[1],
            "amplitude_sw": opened,
            "amplitude_needed_sw": FEET_OPEN[1],
            "arms_sw": _robust_max(arms_height, 3),
            "side": 2.0,
            "correlation": in_step,
            **parts,
        }


# Both feet off the floor together, shoulder widths (falling ramp): a bend keeps the feet
# down; a jump's take-off lifts both, with the hips, by 0.15 and more; ankle jitter is a
# few hundredths.
FEET_DOWN = (0.15, 0.08)


class _BendRecogniser(WindowRecogniser):
    """What bow and touch the toes share: the body bending down and back up, measured
    against the window's standing body."""

    generator: ClassVar[str] = ""
    # Standing, bending down (a child may hold it), and standing up again take 2-5 s.
    window_s: ClassVar[float] = 6.0

    def _bend(self, window: FrameWindow) -> dict[str, float] | None:
        """The bend's measures, or None when the body or legs are not seen enough."""
        legs = ramp(_seen_share(window, Joint.NECK, Joint.RIGHT_KNEE, Joint.LEFT_KNEE), LEGS_SEEN)
        if legs == 0.0:
            return None
        neck = _y(window, Joint.NECK)
        nose = _y(window, Joint.NOSE)
        # The head: the nose, or where the nose usually is from the neck when it is unseen
        # (a face turned down to the floor).
        offset = _pct(nose - neck, 50)
        head = np.where(np.isfinite(nose), nose, neck + (offset if math.isfinite(offset) else 0))
        hips = _mid(_y(window, Joint.RIGHT_HIP), _y(window, Joint.LEFT_HIP))
        torso = hips - head
        standing = _pct(torso, 90)
        if not math.isfinite(standing) or standing <= 0:
            return None
        lean_depth, _, low = _dip(torso / standing)
        # The head's drop from standing (an absolute height, shoulder widths).
        drop_depth, _, _ = _dip(-head)
        knees = _pct(np.fmin(_y(window, Joint.RIGHT_KNEE), _y(window, Joint.LEFT_KNEE)), 10)
        wrists = np.fmax(_y(window, Joint.RIGHT_WRIST), _y(window, Joint.LEFT_WRIST))
        # The hands while bent (the head at least half way down).
        bent = head >= float(np.nanmax(head)) - 0.5 * drop_depth if drop_depth > 0 else None
        if bent is None or not np.isfinite(wrists[bent]).any():
            below = math.nan
        else:
            below = _robust_max(wrists[bent] - knees, 2)
        # Both feet off the floor with the hips above standing (a jump: its crouch and arm
        # swing look like a bend): the lower ankle's rise above its floor level, in frames
        # where the hips are up too (a deep bend may blur the ankles, never raises the hips).
        ar, al = _y(window, Joint.RIGHT_ANKLE), _y(window, Joint.LEFT_ANKLE)
        hips_up = _pct(hips, 25) - hips
        airborne = _robust_max(np.fmin(np.fmin(_pct(ar, 80) - ar, _pct(al, 80) - al), hips_up), 3)
        return {
            "legs_seen": legs,
            "airborne_sw": airborne if math.isfinite(airborne) else 0.0,
            "lean": lean_depth if math.isfinite(lean_depth) else 0.0,
            "drop_sw": drop_depth if math.isfinite(drop_depth) else 0.0,
            "hands_below_knees_sw": below,
            "low_frame": float(low),
        }


class BowRecogniser(_BendRecogniser):
    """Bow: bending forward from the hips and back up, the hands above the knees."""

    generator = "bow"

    # The head-to-hips height shrinking, share of standing: 1 - cos(30 degrees) of the
    # torso is 0.13, but seen from the front the head also comes forward and down toward
    # the camera; 0.3 is a clear bow, 0.15 a nod or a slouch (a lunge shrinks it by 0.1-0.2,
    # the hips and head going down together).
    LEAN = (0.2, 0.3)
    # The lower hand above the standing knees' height, shoulder widths (falling ramp: at
    # the knees' height and below it is touching the toes).
    HANDS_ABOVE = (0.05, -0.1)
    # The head's drop from standing, shoulder widths: "clearly toward the knees". A 45-degree
    # bow brings the head down a third of the trunk and more, about a shoulder width; half
    # that is a nod with a slouch (arms swinging, the head ducking under them).
    DROP = (0.5, 0.75)

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Score the window (see the module docstring)."""
        bend = self._bend(window)
        if bend is None:
            return 0.0, {"legs_seen": 0.0}
        below = bend["hands_below_knees_sw"]
        parts = {
            "legs_seen": bend["legs_seen"],
            "lean_part": ramp(bend["lean"], self.LEAN),
            "drop_part": ramp(bend["drop_sw"], self.DROP),
            "feet_down": ramp(bend["airborne_sw"], FEET_DOWN),
            "hands_above": ramp(below, self.HANDS_ABOVE) if math.isfinite(below) else 0.0,
        }
        score = float(np.prod(list(parts.values())))
        return score, {
            "reps": 1.0 if parts["lean_part"] >= 0.5 else 0.0,
            "reps_needed": 1.0,
            "amplitude_sw": bend["drop_sw"],
            "amplitude_needed_sw": 0.0,
            "lean": bend["lean"],
            "lean_needed": self.LEAN[1],
            "hands_below_knees_sw": below if math.isfinite(below) else 0.0,
            **parts,
        }


class TouchToesRecogniser(_BendRecogniser):
    """Touch the toes: bending down until a hand is below the knees, and back up."""

    generator = "touch_toes"

    # The lower hand below the standing knees' height, shoulder widths (a hand on the
    # shin is 0.2-1 below; at the knee is not yet "below").
    HANDS_BELOW = (-0.05, 0.1)
    # The head's drop from standing, shoulder widths: reaching below the knees brings it
    # down by half the body's height, 2 or more shoulder widths; 0.8 leaves a wide margin
    # for a child bending the knees, and refuses a hand dropped to the knee standing.
    DROP = (0.5, 0.8)
    # The forward lean: the head-to-hips height shrinking, share of standing. Reaching
    # below the knees bends the trunk far over (half of its height and more); a lunge or a
    # crouch lowers the head and hips together (0.1-0.2).
    LEAN = (0.25, 0.35)

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Score the window (see the module docstring)."""
        bend = self._bend(window)
        if bend is None:
            return 0.0, {"legs_seen": 0.0}
        below = bend["hands_below_knees_sw"]
        parts = {
            "legs_seen": bend["legs_seen"],
            "drop_part": ramp(bend["drop_sw"], self.DROP),
            "lean_part": ramp(bend["lean"], self.LEAN),
            "feet_down": ramp(bend["airborne_sw"], FEET_DOWN),
            "hands_below": ramp(below, self.HANDS_BELOW) if math.isfinite(below) else 0.0,
        }
        score = float(np.prod(list(parts.values())))
        return score, {
            "reps": 1.0 if score >= 0.5 else 0.0,
            "reps_needed": 1.0,
            "amplitude_sw": below if math.isfinite(below) else 0.0,
            "amplitude_needed_sw": self.HANDS_BELOW[1],
            "drop_sw": bend["drop_sw"],
            "lean": bend["lean"],
            **parts,
        }
