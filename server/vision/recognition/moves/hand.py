"""Movement recognisers (one hand): wave, beckon, knock; see window.py for the design.

All three are one hand moving back and forth, so all three look at each arm on its own
(the person's right arm, then the left: either hand counts, as every definition allows) and
keep the better-scoring arm. Positions are the wrist and elbow from their own shoulder, in
shoulder widths, y down. The camera sees the image plane only: motion toward or away from
it (a knock's rap, a beckon's draw) shows as the forearm's image length changing
(foreshortening) and the wrist's image position shifting a little, so those two use the
forearm length and the wrist's height as well as its sideways position.

A *stroke* is one monotone move of a measure between two turning points at least a given
size apart (a zigzag filter, :func:`_strokes`): jitter smaller than that size counts
nothing, a move and its return are two strokes, and a stroke is counted once it has
turned (the one under way is not, so a count never drops while the hand keeps moving).
Strokes are counted within one run of frames where the hand is in the movement's place
(a frame out of place ends the run), and only in the longest run of *regular* strokes:
each about the size and duration of the one before (within 2.5 times; 4 for beckon). A
back-and-forth repeats itself; raising the hand into place, a punch's reach, a letter's
loops do not.

Wave (what counts): one hand raised -- the wrist above its elbow and at most 0.15 shoulder
widths under its shoulder (the hand then at shoulder height or higher) -- swinging from
side to side: three regular sideways strokes of at least 0.1 shoulder width (full credit
from 0.15), either hand or both, at under 3.5 back-and-forths a second, the sideways
strokes at least three quarters the size of the wrist's up-and-down or toward-the-camera
strokes (forearm length) while raised. What does not: a
hand held up still, a hand moved across once or across and back (a swipe, a letter C:
the definition's "at least twice" read as across, back and across again, since two
strokes let those through), a hand swinging low at the side (not raised), raps or draws
toward the camera (knock, beckon: larger depth strokes than sideways ones), and a wave
made toward the camera rather than sideways (a few adults wave so; missed).

Beckon (what counts): one hand held out in front of the body at chest or waist height (the
wrist at most 0.6 shoulder widths outside its shoulder, from 0.1 to 1.2 under it, not more
than 0.15 under its elbow) and drawn in toward the body and out again: three regular
turning strokes (in, out, in) of the forearm's image length or the wrist's height of at
least 0.12 shoulder width (full from 0.18), at most ~2.2 back-and-forths a second, the
forearm pivoting at a still elbow (the elbow's range at most half a stroke), the wrist's
sideways range at most 1.2 strokes, the other wrist moving at most half as much. What does
not: a hand pushed away and held (stop), pointing, a button push or a punch (one reach and
return, the whole arm moving), a hand raised at the shoulder or higher (knock, wave, stop:
beckon gives way to them there), a hand out to the side, a sideways swipe, two hands
moving alike (a push, boxing), quick raps (too fast), and finger beckoning that moves
neither wrist nor forearm (the skeleton has no fingers). The adults of the development
set beckon with the hand raised at shoulder height, the elbow moving with it: missed, on
purpose (the same skeletons are made by knocks, waves toward the camera and points).

Knock (what counts): one fist raised at about shoulder or head height (the wrist from 1.3
above its shoulder to 0.3 under it, at most 0.8 outside it, not under its elbow), the
elbow bent so that the forearm stands up in front (its image length at least 0.5 shoulder
width, most of a forearm's), rapping forward and back: three regular turning strokes
(within 3.5 times of each other: the first raps after the fist comes up are larger) of the
forearm's image length or the wrist's height of at least 0.05 shoulder width (full from
0.08), at 2.2 to about 6 back-and-forths a second, the wrist's sideways range under 0.5 shoulder
width, the other wrist moving at most half as much. What does not: a hand held up (no
strokes), an arm stretched toward the camera -- pointing, a "stop" palm, a punch held --
whose tracked joints wobble (the forearm foreshortened under 0.4), the joints' jitter
from frame to frame (7.5 a second and more), a slow draw (beckon) or a wide sideways
swing (wave), a punch or a button push (one reach and return), a hand low or out to the
side, both hands moving. Most raps are made toward the camera and show little in the
image: the development set's knocks last about a second and some show no more than one
rap (missed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from server.vision.recognition.moves.window import FrameWindow, WindowRecogniser, ramp
from server.vision.skeleton import Joint

_ARMS: tuple[tuple[Joint, Joint, Joint, float], ...] = (
    # shoulder, elbow, wrist, the image x direction pointing away from the body (the
    # person's right arm is on the image's left for a person facing the camera)
    (Joint.RIGHT_SHOULDER, Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST, -1.0),
    (Joint.LEFT_SHOULDER, Joint.LEFT_ELBOW, Joint.LEFT_WRIST, 1.0),
)


@dataclass(frozen=True)
class _Arm:
    """One arm over the window, from its shoulder, in shoulder widths (y down).

    Attributes:
        side: 0 the person's right arm, 1 the left.
        wx: the wrist's sideways offset, positive away from the body's midline.
        wy: the wrist's height under the shoulder (negative: above it).
        ey: the elbow's height under the shoulder.
        fa: the forearm's image length (shortens as it points at the camera).
    """

    side: int
    wx: NDArray[np.float64]
    wy: NDArray[np.float64]
    ey: NDArray[np.float64]
    ex: NDArray[np.float64]
    fa: NDArray[np.float64]


def _arms(window: FrameWindow) -> list[_Arm]:
    size = window.shoulder_width()
    arms = []
    for side, (shoulder, elbow, wrist, out) in enumerate(_ARMS):
        w = window.relative(wrist, shoulder)
        e = window.relative(elbow, shoulder)
        fa = np.hypot(*(window.joint(wrist) - window.joint(elbow)).T) / size
        arms.append(_Arm(side, w[:, 0] * out, w[:, 1], e[:, 1], e[:, 0] * out, fa))
    return arms


@dataclass(frozen=True)
class _Strokes:
    """The strokes of one measure: how many, their median size and their tempo."""

    count: int
    size: float
    hz: float


def _strokes(
    values: NDArray[np.float64], t: NDArray[np.float64], amp: float, regular: float = 2.5
) -> _Strokes:
    """The strokes of at least ``amp`` in a track, within its runs of seen frames (a NaN
    frame ends a run: strokes are never joined across a gap); the run with most strokes.

    A zigzag filter: a turning point is confirmed once the track has come back ``amp``
    from it. The tempo is back-and-forth cycles a second over the strokes' time span
    (two strokes to a cycle). Only the track's local extrema are visited, so the loop is
    short.
    """
    ok = np.isfinite(values)
    if ok.sum() < 3:
        return _Strokes(0, 0.0, 0.0)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], ok.astype(np.int8), [0]))))
    best = _Strokes(0, 0.0, 0.0)
    for a, b in zip(edges[::2].tolist(), edges[1::2].tolist(), strict=True):
        if b - a >= 3:
            run = _run_strokes(values[a:b], t[a:b], amp, regular)
            if (run.count, run.size) > (best.count, best.size):
                best = run
    return best


def _run_strokes(
    v: NDArray[np.float64], t: NDArray[np.float64], amp: float, regular: float
) -> _Strokes:
    # the local extrema (and both ends): every turning point of the zigzag is one of them
    d = np.sign(np.diff(v))
    keep = np.concatenate(([True], (d[1:] != d[:-1]) | (d[1:] == 0), [True]))
    ev, et = v[keep].tolist(), t[keep].tolist()
    turns: list[tuple[float, float]] = []  # (value, time) of each confirmed turning point
    lo = hi = 0
    direction = 0
    for i in range(1, len(ev)):
        x = ev[i]
        if direction == 0:
            if x > ev[hi]:
                hi = i
            if x < ev[lo]:
                lo = i
            if ev[hi] - ev[lo] >= amp:
                first, ext = (lo, hi) if hi > lo else (hi, lo)
                turns.append((ev[first], et[first]))
                direction = 1 if hi > lo else -1
                ext_i = ext
            continue
        if (direction > 0 and x > ev[ext_i]) or (direction < 0 and x < ev[ext_i]):
            ext_i = i
        elif abs(x - ev[ext_i]) >= amp:
            turns.append((ev[ext_i], et[ext_i]))
            direction = -direction
            ext_i = i
    # the stroke still under way (from the last turning point to the latest extreme) is
    # counted only once it turns: counts then never fall while its end keeps moving
    if len(turns) < 2:
        return _Strokes(0, 0.0, 0.0)
    tv = np.array([p[0] for p in turns])
    tt = np.array([p[1] for p in turns])
    sizes, times = np.abs(np.diff(tv)), np.diff(tt)
    # The longest run of regular strokes: each of about the size and duration of the one
    # before (within ``regular`` times). A back-and-forth movement repeats itself; raising the
    # hand into place, a punch's reach or a letter's loops do not.
    best = (0, 0)
    start = 0
    for i in range(1, len(sizes) + 1):
        if i == len(sizes) or not (
            sizes[i] <= regular * sizes[i - 1]
            and sizes[i - 1] <= regular * sizes[i]
            and times[i] <= regular * times[i - 1]
            and times[i - 1] <= regular * times[i]
        ):
            if i - start > best[1] - best[0]:
                best = (start, i)
            start = i
    a, b = best
    # the tempo from the strokes' median duration: two strokes to a back-and-forth
    duration = float(np.median(times[a:b]))
    hz = 1.0 / (2.0 * duration) if duration > 0 else 0.0
    return _Strokes(b - a, float(np.median(sizes[a:b])), hz)


def _activity(arm: _Arm) -> float:
    """How much the wrist moved over the window: its wider 10-90 percentile range."""
    return max(_spread(arm.wx), _spread(arm.wy))


def _one_hand(arms: list[_Arm]) -> list[float]:
    """Per arm, the other wrist's movement over this one's (0: the other hand still)."""
    act = [_activity(arm) for arm in arms]
    return [act[1 - i] / act[i] if act[i] > 0 else math.inf for i in range(len(arms))]


def _spread(values: NDArray[np.float64]) -> float:
    """A track's 10-90 percentile range (0 when fewer than three frames were seen)."""
    good = values[np.isfinite(values)]
    if len(good) < 3:
        return 0.0
    good = np.sort(good)
    n = len(good) - 1
    return float(good[round(0.9 * n)] - good[round(0.1 * n)])


def _median(values: NDArray[np.float64]) -> float:
    """A track's median over its seen frames (NaN when none was seen)."""
    good = values[np.isfinite(values)]
    return float(np.median(good)) if len(good) else math.nan


def _only(values: NDArray[np.float64], mask: NDArray[np.bool_]) -> NDArray[np.float64]:
    return np.where(mask, values, np.nan)


def _best(
    parts_by_arm: list[tuple[float, dict[str, float]]],
) -> tuple[float, dict[str, float]]:
    return max(parts_by_arm, key=lambda p: p[0])


def _seconds(mask: NDArray[np.bool_], t: NDArray[np.float64]) -> float:
    """Roughly how long ``mask`` held, from the frames' own spacing."""
    if len(t) < 2:
        return 0.0
    dt = np.diff(t, append=t[-1])
    return float(dt[mask].sum())


# Consecutive strokes of one back-and-forth differ in size and duration by at most this
# factor (a child's swings are uneven; a raise, a reach or a loop differ by more).
REGULAR = 2.5
# A beckon's draws are uneven (the first from the raised hand, the finger curl between).
BECKON_REGULAR = 4.0

# "one hand" (beckon, knock): the other wrist moves at most half as much as this one over
# the window (a two-handed push, boxing, clapping, climbing move both alike).
ONE_HAND = (0.7, 0.5)


# -- wave ------------------------------------------------------------------------------
# "the hand at shoulder height or higher": the hand reaches about 0.3 shoulder widths past
# the wrist, so a wrist up to 0.15 under the shoulder has its hand above shoulder height
# with margin (0.3 let hands at the chest through: claps, crossed arms, boxing).
WAVE_WRIST_Y_MAX = 0.15
# a sideways stroke: the hand swinging from one side to the other; adults swing 0.4-2
# shoulder widths, a small child's forearm swing is still 0.15; jitter is under 0.05, so
# 0.1 counts a stroke and 0.15 earns full credit.
WAVE_AMP = 0.1
WAVE_SIZE = (0.1, 0.15)
# "at least twice": three turned strokes (across, back, across again); one or two are a
# swipe, a swipe and its return, a letter's curve (two let those through on real takes).
WAVE_REPS = 3
WAVE_REPS_RAMP = (2.0, 3.0)
# a wave swings at 0.5-3 back-and-forths a second; quick raps (4 Hz and more) are not.
WAVE_HZ_MAX = (4.5, 3.5)
# "from side to side": the sideways strokes are larger than any up-and-down or
# toward-the-camera ones (a knock's raps, a beckon's draws, a throw's or a punch's reach).
WAVE_SIDEWAYS = (0.5, 0.75)


class WaveRecogniser(WindowRecogniser):
    """Wave: a raised hand swinging side to side at least twice (module docstring)."""

    generator = "wave"
    window_s = 3.0

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """The better arm's product of: raised, swings counted, swing size, tempo."""
        return _best([self._arm(window, arm) for arm in _arms(window)])

    @staticmethod
    def _arm(window: FrameWindow, arm: _Arm) -> tuple[float, dict[str, float]]:
        raised = (arm.wy < arm.ey) & (arm.wy <= WAVE_WRIST_Y_MAX)
        st = _strokes(_only(arm.wx, raised), window.t, WAVE_AMP, REGULAR)
        # the same strokes toward the camera (forearm length) and up and down
        depth = max(
            (_strokes(_only(v, raised), window.t, WAVE_AMP, REGULAR) for v in (arm.fa, arm.wy)),
            key=lambda s: s.size if s.count >= 2 else 0.0,
        )
        sideways = st.size / depth.size if depth.count >= 2 and depth.size > 0 else math.inf
        parts = {
            "raised": ramp(_seconds(raised, window.t), (0.2, 0.5)),
            "reps_part": ramp(st.count, WAVE_REPS_RAMP),
            "amplitude_part": ramp(st.size, WAVE_SIZE),
            "tempo_part": ramp(st.hz, WAVE_HZ_MAX) if st.count else 0.0,
            "sideways_part": ramp(sideways, WAVE_SIDEWAYS),
        }
        score = math.prod(parts.values())
        return score, {
            **parts,
            "reps": float(st.count),
            "reps_needed": float(WAVE_REPS),
            "amplitude_sw": st.size,
            "amplitude_needed_sw": WAVE_SIZE[1],
            "hz": st.hz,
            "side": float(arm.side),
        }


# -- beckon ----------------------------------------------------------------------------
# "one hand in front of the body" at chest or waist height (the hand held out palm up and
# drawn in): the wrist at most 0.6 shoulder widths outside its shoulder, from 0.1 under the
# shoulder line (a hand at the chest; higher is where a knock, a wave, a point or a "stop"
# is made, and those took beckon's place when it was allowed) down to 1.2 under it (the
# waist), not under its elbow by more than 0.15 (the forearm held out or up, not hanging).
BECKON_WRIST_OUT_MAX = 0.6
BECKON_WRIST_Y = (0.1, 1.2)
BECKON_UNDER_ELBOW_MAX = 0.15
# "drawn in toward the body and out again at least twice": in, out, in (out) -- three
# turned strokes (two let one reach-and-return through: a point, a button push, a punch).
# A draw moves the forearm's image length or the wrist's height by 0.15-0.5 shoulder
# widths for adults; 0.12 keeps small children's, over jitter.
BECKON_AMP = 0.12
BECKON_SIZE = (0.12, 0.18)
BECKON_REPS = 3
BECKON_REPS_RAMP = (2.0, 3.0)
# a beckon is slow: up to ~2 draws a second; quicker strokes are a knock or a wave.
BECKON_HZ_MAX = (3.0, 2.2)
# "the forearm drawn in": it pivots at the elbow, which stays put -- the elbow's range is
# at most half the wrist's stroke (a push, a point, a punch move the whole arm).
BECKON_ELBOW_STILL = (0.8, 0.5)
# toward the body, not side to side: the wrist's sideways range is at most 1.2 times the
# stroke (a wave, a swipe, a letter move sideways more than in depth).
BECKON_SIDEWAYS = (1.6, 1.2)


class BeckonRecogniser(WindowRecogniser):
    """Beckon: a hand in front drawn in toward the body and out, twice (module docstring)."""

    generator = "beckon"
    window_s = 3.0

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """The better arm's product of: in front, draws counted, draw size, tempo, the
        elbow still, not sideways, the other hand still."""
        arms = _arms(window)
        others = _one_hand(arms)
        return _best([self._arm(window, arm, others[arm.side]) for arm in arms])

    @staticmethod
    def _arm(window: FrameWindow, arm: _Arm, other: float) -> tuple[float, dict[str, float]]:
        front = (
            (arm.wx <= BECKON_WRIST_OUT_MAX)
            & (arm.wy >= BECKON_WRIST_Y[0])
            & (arm.wy <= BECKON_WRIST_Y[1])
            & (arm.wy <= arm.ey + BECKON_UNDER_ELBOW_MAX)
        )
        st = max(
            (
                _strokes(_only(v, front), window.t, BECKON_AMP, BECKON_REGULAR)
                for v in (arm.fa, arm.wy)
            ),
            key=lambda s: (s.count, s.size),
        )
        size = st.size if st.size > 0 else math.inf
        elbow = max(_spread(_only(arm.ex, front)), _spread(_only(arm.ey, front)))
        parts = {
            "front": ramp(_seconds(front, window.t), (0.5, 1.0)),
            "reps_part": ramp(st.count, BECKON_REPS_RAMP),
            "amplitude_part": ramp(st.size, BECKON_SIZE),
            "tempo_part": ramp(st.hz, BECKON_HZ_MAX) if st.count else 0.0,
            "elbow_still_part": ramp(elbow / size, BECKON_ELBOW_STILL),
            "not_sideways_part": ramp(_spread(_only(arm.wx, front)) / size, BECKON_SIDEWAYS),
            "one_hand_part": ramp(other, ONE_HAND),
        }
        score = math.prod(parts.values())
        return score, {
            **parts,
            "reps": float(st.count),
            "reps_needed": float(BECKON_REPS),
            "amplitude_sw": st.size,
            "amplitude_needed_sw": BECKON_SIZE[1],
            "hz": st.hz,
            "side": float(arm.side),
        }


# -- knock -----------------------------------------------------------------------------
# "at about shoulder or head height": the wrist from 1.3 shoulder widths above the shoulder
# (a hand above the head) to 0.3 under it (a hand at shoulder height), not far out.
KNOCK_WRIST_Y = (-1.3, 0.3)
KNOCK_WRIST_OUT_MAX = 0.8
# a rap moves the knuckles a few centimetres toward the door: seen from the front, the
# forearm's image length or the wrist's height change by 0.08-0.3 shoulder widths;
# jitter is ~0.02, so 0.05 counts a stroke.
KNOCK_AMP = 0.05
KNOCK_SIZE = (0.05, 0.08)
# "at least three times": three raps out and two back are five strokes, but most of a rap
# is toward the camera and shows as little: three turned strokes are asked.
KNOCK_REPS = 3
KNOCK_REPS_RAMP = (1.5, 3.0)
# "in quick succession": 2.2 raps a second or more, ramping from 1.7 (adults rap at 2.5-5;
# a wave or a beckon made forward is slower).
KNOCK_HZ = (1.7, 2.2)
# ... but a hand raps at most ~6 times a second (the definition's "about 2 to 6"; a quick
# 5-a-second knock measures up to 6.5 when a stroke is cut short by a frame): faster
# strokes are the joints' jitter from frame to frame (two frames a stroke at 30 fps is 7.5,
# the tracker's wobble on an arm pointing at the camera), none credited from 8.
KNOCK_HZ_MAX = (8.0, 6.5)
# "a fist raised in front", the elbow bent: the forearm stands up nearly square to the
# camera, so its image length is most of its length (an adult's forearm is ~0.7 shoulder
# widths, a child's about as much of its own). An arm reaching toward the camera -- a
# point, a "stop" palm, a punch, a button push held -- shows its forearm foreshortened to
# under 0.45, and its tracker's wobble then reads as raps: none from 0.4, full from 0.5.
KNOCK_FOREARM_UP = (0.4, 0.5)
# The raps right after the fist comes up into place are larger than the next ones (the
# hand settles), by up to ~3 times: within 3.5 of each other counts as one run of raps,
# still far from a raise (1 shoulder width) followed by a jitter (0.05).
KNOCK_REGULAR = 3.5
# "forward and back", not side to side: the wrist's sideways range while raised stays under
# 0.5 shoulder widths (a wave swings it 0.4-2; a rap's sideways wobble is 0.1-0.4).
KNOCK_SIDEWAYS_MAX = (0.7, 0.5)


class KnockRecogniser(WindowRecogniser):
    """Knock: a raised hand rapping forward and back three times, quickly (module docstring)."""

    generator = "knock"
    window_s = 3.0

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """The better arm's product of: raised, raps counted, rap size, tempo, the other
        hand still."""
        arms = _arms(window)
        others = _one_hand(arms)
        return _best([self._arm(window, arm, others[arm.side]) for arm in arms])

    @staticmethod
    def _arm(window: FrameWindow, arm: _Arm, other: float) -> tuple[float, dict[str, float]]:
        raised = (
            (arm.wy >= KNOCK_WRIST_Y[0])
            & (arm.wy <= KNOCK_WRIST_Y[1])
            & (arm.wx <= KNOCK_WRIST_OUT_MAX)
            & (arm.wy <= arm.ey + 0.1)
        )
        st = max(
            (
                _strokes(_only(v, raised), window.t, KNOCK_AMP, KNOCK_REGULAR)
                for v in (arm.fa, arm.wy)
            ),
            key=lambda s: (s.count, s.size),
        )
        parts = {
            "raised": ramp(_seconds(raised, window.t), (0.2, 0.5)),
            "reps_part": ramp(st.count, KNOCK_REPS_RAMP),
            "amplitude_part": ramp(st.size, KNOCK_SIZE),
            "tempo_part": min(ramp(st.hz, KNOCK_HZ), ramp(st.hz, KNOCK_HZ_MAX)),
            "forearm_up_part": ramp(_median(_only(arm.fa, raised)), KNOCK_FOREARM_UP),
            "not_sideways_part": ramp(_spread(_only(arm.wx, raised)), KNOCK_SIDEWAYS_MAX),
            "one_hand_part": ramp(other, ONE_HAND),
        }
        score = math.prod(parts.values())
        return score, {
            **parts,
            "reps": float(st.count),
            "reps_needed": float(KNOCK_REPS),
            "amplitude_sw": st.size,
            "amplitude_needed_sw": KNOCK_SIZE[1],
            "hz": st.hz,
            "side": float(arm.side),
        }
