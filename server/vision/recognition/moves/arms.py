"""Movement recognisers (arms): clap, flap, swim and climb; see window.py for the design.

All lengths are in shoulder widths (sw) from the neck, y down in the image; "height" below
is measured upward. The person's right arm is the COCO right_* joints (the image's left
for a person facing the camera); every recogniser accepts the movement mirrored.

Clap (what counts): both hands meet in front of the trunk and part again, at least twice
within the 3 s window, at any height from the belly to above the head, in either of two
ways, the better of which scores: side by side (palms facing, the hands closing and
opening sideways: most claps) or one over the other (a toddler's clap: one hand coming
down on the other, held palm up, the hands closing and opening up and down). Measured on
the gap between the wrists along that way (side by side: left wrist x minus right wrist x;
one over the other: how far one wrist is above the other), so that

1. a *meeting* is a valley of that gap, reached after the gap fell and followed by the gap
   opening again by at least :data:`CLAP_PART_SW` (the wrists sit a hand's width apart
   when the palms touch, so the valley itself may be up to :data:`CLAP_MEET_SW`);
2. at the valley the hands are in front of the trunk (midpoint near the body's midline,
   from the head down to the belly: :data:`CLAP_ABOVE_HIPS_SW` above the body's own
   hips' line, a child's trunk being longer for its shoulders than an adult's) and level
   with each other the other way: side by side at about the same height
   (:data:`CLAP_SAME_HEIGHT_SW`), one over the other stacked, the upper wrist about
   above the lower (:data:`CLAP_STACKED_SW`);
3. the arms are not crossed at the valley (crossing the arms takes the sideways gap
   below zero);
4. between two meetings the hands part by a small amount: more than a hand's width
   (:data:`CLAP_PARTED_SW`) but not wide out to the sides (:data:`CLAP_OPEN_SW`);
5. a meeting over the head with the arms straight is a jumping jack's, not a clap's
   (:data:`CLAP_OVERHEAD_SW`, :data:`CLAP_STRAIGHT`); one hand over the other with
   straight arms is hands hanging or on the hips, the wrists passing as the body twists
   (a hand coming down on the other bends both elbows); two meetings less than
   :data:`CLAP_MIN_APART_S` apart are one.

Hands held together (no valley-and-opening) or rubbed (the relative motion is tiny or
across the way they meet) do not count; neither does one hand moving on its own: both
wrists must move along the way they meet (:data:`CLAP_BALANCE`), mirror-wise
(:data:`CLAP_MIRROR`: boxing moves both fists sideways the same way, one going out as the
other comes back). The hands move toward each other, not up and down together
(:data:`CLAP_SIDEWAYS`): arm curls lift both hands at once, their gap hardly changing.
Pushing with both hands keeps the wrists' gap about constant. A breaststroke brings the
hands together in front and then sweeps them wide (2.5+ sw): not a clap. Jumping jacks
meet over the head with straight arms and part down to the hips: not a clap.

Flap (what counts): both arms out at the sides go up and down together at least twice, the
hands rising to about shoulder height or above and coming down again. Each wrist's height
above its own shoulder must swing from below (:data:`FLAP_DOWN`) to about shoulder height
(:data:`FLAP_UP`) at least twice, for both arms (one arm alone, a single raise to the side,
the letter T held still: none counts); the two heights move together (correlation); when
up, the wrists are out beyond the shoulders, not in front of the body or over the head
(jumping jacks bring the hands together over the head; a two-handed push or boxing keeps
them in front). A beat is a rise of :data:`FLAP_SWING_SW` or more to about shoulder
height, wherever it starts from (small beats around the shoulders count). Wings never
fold in front: hands together in front of the chest for more than a moment
(:data:`FLAP_FOLDED_SHARE`) is a breaststroke or a clap, not a flap.

Swim (what counts): arm strokes, at least twice, in either of two styles, the better of
which scores:

- breaststroke: both hands reach forward together (close together in front of the chest)
  and sweep out to the sides (wide apart), at chest-to-shoulder height, at least twice
  (a clap never opens wide at chest height; rolling hands stay close; jumping jacks meet
  over the head, not in front of the chest; arms raised and lowered at the sides never
  close in front of the chest);
- breaststroke needs both arms alike (each wrist travels sideways about as much as the
  other): one hand waving across the chest opens and closes the gap alone;
- crawl: the arms in turn reach up above the head and pull back down to the hips, three
  strokes in all and each arm at least once, one arm up while the other is down (jumping
  jacks lift both at once), the straight arm going over and round: while up, the wrist
  is out past its own shoulder for at least a quarter of the time (:data:`SWIM_ROUND_SW`
  at :data:`SWIM_ROUND_PCT`), not straight above it all along as on a ladder's rail (an
  arm coming up at the side and crossing over the head toward the other side is out past
  its shoulder only on the way up). Three, not two: one raise of each arm (a jump's arm swing,
  lifting one hand then the other) makes two, and is not yet a repeated stroke.

Climb (what counts): the hands take turns at being up above the head (wrist at least
:data:`CLIMB_HIGH` above the neck) and the higher hand by :data:`CLIMB_APART_SW` or more,
each hand at least two turns (right, left, right, left: four reaches). A hand up again
without the other having had its turn is the same reach ("in turn"). How low the other
hand comes is not asked: a gripping hand may stay at head height (hand over hand) or pull
down to the chest or hips. The reaching hand goes up about above its own shoulder, the
hands about shoulder-width apart like a ladder's rails (:data:`CLIMB_RAIL_SW`). Both hands
up together (jumping jacks, arms raised), one hand reaching alone, or hands that never
rise above the head do not count. The legs are not looked at (they "may" lift).

In 2D from the front a crawl whose hands go above the head looks much like a ladder
climb whose hands pull down to the hips; what tells them apart is where the top hand is:
above its shoulder (a rail: climb, on the median of the reaching frames) or out past it
for part of the way (an arm going over and round: crawl, on their upper quarter). A
reach mostly above its shoulder that is out past it a quarter of the time may score as
both; the game then takes the better score, and climb at a tie (moves/__init__.py).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from server.vision.recognition.moves.signals import correlation, swings
from server.vision.recognition.moves.window import FrameWindow, WindowRecogniser, ramp
from server.vision.skeleton import Joint

Track = NDArray[np.float64]

# --- clap ---
# The wrists are a hand's width apart when the palms meet (Kinect/OpenPose wrists are at
# the base of the palm): a valley of the gap up to 0.7 sw is a meeting, fully so under 0.5.
CLAP_MEET_SW = (0.9, 0.6)
# The gap must open again by at least this much after a meeting (and have closed by as
# much before it). Quick adult claps part by only 0.15-0.3 sw in a 30 fps skeleton; a
# pose estimator's jitter on a still hand is a few hundredths: 0.12 keeps both margins.
CLAP_PART_SW = 0.12
# Palms meeting with the forearms toward the camera show the wrists overlapping by up to a
# hand's width (-0.5 sw and more); crossed arms put each wrist near the other shoulder
# (-1); -0.6 splits the two.
CLAP_CROSSED_SW = -0.6
# Hands meeting are at about the same height (a vertical offset under half a sw).
CLAP_SAME_HEIGHT_SW = 0.6
# One hand coming down on the other: the hands stacked, the upper wrist within a hand's
# width sideways of the lower (0.35 sw: a child's palm is about a third of its shoulders;
# boxing's fists and arm curls' hands, side by side, are 0.5 sw apart and more).
CLAP_STACKED_SW = 0.35
# In front of the trunk: the hands' midpoint within 0.8 sw of the neck sideways, from a
# sw above the neck (clapping above the head) to 1.0 sw below (the belly; the hips are
# 1.0-1.3 below, where hands on the hips meet when the body twists; claps here meet no
# lower than 0.4 sw below the neck).
CLAP_MID_X_SW = 0.8
CLAP_Y_RANGE_SW = (-1.2, 1.0)
# ... the belly's lower end measured on the body when its hips are seen: a quarter of a sw
# above the hips' line (a child's trunk is longer for its shoulders than an adult's: its
# hips are 1.3-1.8 sw below the neck, so 1.0 would cut off its belly).
CLAP_ABOVE_HIPS_SW = 0.25
# Part again by a small amount: between two meetings the wrists open to at most about
# the shoulders' width (claps here open 0.4-0.9 sw); a breaststroke sweeps the hands wide
# out to the sides (2.5-3 sw) and jumping jacks part them down to the hips (3.5+ sw).
# Full up to 1.4 sw, nothing from 1.8 sw (wrists beyond the shoulders on both sides).
CLAP_OPEN_SW = (1.8, 1.4)
# ... and part: the wrists more than a hand's width apart between two meetings (palms
# touching put them 0.3-0.5 sw apart; claps here open to 0.4 sw at least; arms crossed
# and held, or hands held together, jitter around one gap).
CLAP_PARTED_SW = (0.2, 0.35)
# Two meetings closer than 0.15 s apart are one (a clap rate of over 6 Hz is faster than
# hands can clap; it is the pose estimator's jitter on hands held overlapping).
CLAP_MIN_APART_S = 0.15
# Over the head with the arms straight is a jumping jack's meeting, not a clap (the
# elbows are bent when clapping): hands' midpoint more than 0.8 sw above the neck (at the
# crown) and the arms' straightness (shoulder-wrist chord over the arm's length) above
# 0.8 (claps here 0.2-0.6, jumping jacks 0.85-0.95).
CLAP_OVERHEAD_SW = 0.8
CLAP_STRAIGHT = 0.8
# Both wrists take part: the smaller wrist's share of the gap's changes (along the way
# the hands meet).
CLAP_BALANCE = (0.1, 0.25)
# The hands close and open together, mirror-wise: the correlation of the wrists' moves
# along the way they meet (right's against minus left's) between the meetings. Boxing
# (one fist at a time, both moving sideways the same way) is about 0; at 0.1 the two
# wrists are as good as unrelated (1 % of one's moves explained by the other's), full
# from 0.3, where a clap's hands keep to each other however unevenly they move.
CLAP_MIRROR = (0.1, 0.3)
# ... on the moves over 0.1 s, not from frame to frame: a hand moves a few pixels a frame,
# as much as the pose estimator's jitter, which decorrelates a real clap's two wrists;
# over 0.1 s (three frames at 30 a second, still under half of a quick 4 Hz clap's
# closing) the moves stand out of the jitter.
CLAP_STEP_S = 0.1
# The hands move toward each other, not up and down together: the gap's travel over the
# hands' vertical travel between the meetings (side by side: both wrists' vertical paths;
# one over the other: twice their midpoint's, the part they travel together). Arm curls
# travel mostly vertically, both hands at once.
CLAP_SIDEWAYS = (0.4, 0.7)

# --- flap ---
# Wrist height above its own shoulder (sw, up positive): "down" at half a sw below the
# shoulder (the arm hangs at 1.2-1.5 sw below), "up" at about shoulder height (0.15 below,
# the margin for "about").
FLAP_DOWN = -0.5
FLAP_UP = -0.15
# "Coming down again": a beat is a rise to FLAP_UP or above by at least this much from
# where the wrist came down to (the old FLAP_UP - FLAP_DOWN), wherever the bottom is: a
# small wing beat around shoulder height counts as well as one from the hips. A third of
# a sw is a hand's length, ten times a still wrist's jitter.
FLAP_SWING_SW = FLAP_UP - FLAP_DOWN
# Out at the sides: when up, the wrist's outward reach past its shoulder (a straight arm
# held out reaches 1.2 sw; a bent "wing" about half that; hands in front or over the head
# are at or inside the shoulder).
FLAP_OUT_SW = (0.2, 0.5)
# Most of the time the hands are up, they are out at the sides.
FLAP_OUT_SHARE = (0.6, 0.85)
# A wrist more than 1.1 sw above its shoulder is over the head (an arm is about 1.3 sw);
# a wing beat may overshoot there for a few frames, not for most of the up time.
FLAP_OVERHEAD_SW = 1.1
FLAP_OVERHEAD_SHARE = (0.4, 0.2)
# Out at the sides, never folded in front: the share of the window's frames with the
# hands together in front of the chest (wrists' gap under a shoulder width, at chest
# height, as SWIM_CLOSE_SW / SWIM_Y_RANGE_SW), full up to 5%, nothing from 15% (wings
# here: never; a breaststroke's hands meet in front for 10-30% of the time).
FLAP_FOLDED_SHARE = (0.15, 0.05)
# Together: the two wrists' heights move as one (in turn is about -1).
FLAP_TOGETHER = (0.3, 0.6)

# --- climb ---
# Wrist height above the neck: a reach "above the head" tops at least 0.75 sw above the
# neck (the head's top is about 0.8 sw above the neck in adults, more in children, whose
# heads are bigger for their shoulders; the climbs here top at 0.85-1.6). Fists raised to
# the face (boxing uppercuts, 0.7) are not above the head.
# A hand's turn: above the head (CLIMB_HIGH) and the higher of the two by CLIMB_APART_SW
# (a hand's length is about 0.6 sw; the next rung is a forearm up, so 0.4 keeps margin for
# a child's short reaches while jitter between two hands held level is a few hundredths).
CLIMB_HIGH = 0.75
# While one hand is up, the other is lower by at least this (sw), on most such frames.
CLIMB_APART_SW = 0.4
CLIMB_IN_TURN = (0.4, 0.7)
# A ladder's rails: the reaching hand goes up about straight above its own shoulder (the
# hands stay about shoulder-width apart). The median outward offset of the upper wrist
# past its shoulder while reaching: full up to 0.25 sw, nothing from 0.45 sw (climbs here
# -0.15 to 0.1; a crawl's arm goes over and round, out past the shoulder: 0.2 to 0.7).
CLIMB_RAIL_SW = (0.25, 0.1)

# --- swim ---
# Breaststroke: hands "forward" = wrists close together in front (horizontal gap under
# 1.0 sw; reaching forward toward the camera brings them within a shoulder width), then
# "out to the sides" = wider than 1.9 sw (beyond the shoulders on each side); both at
# chest-to-shoulder height: hands' midpoint from 0.6 sw above the neck to 1.0 below (the
# hips are 1.0-1.3 below, so hands hanging down do not count).
SWIM_CLOSE_SW = 1.0
SWIM_WIDE_SW = 1.9
SWIM_Y_RANGE_SW = (-0.6, 1.0)
# Both arms take part alike: the smaller wrist's sideways travel over the larger's.
SWIM_BOTH = (0.35, 0.6)
# Crawl: a wrist reaches above the head (0.6 sw above the neck) and pulls back down below
# the chest, to the hips (0.9 sw below the neck; the hips are 1.0-1.3 below); one is up while the other is 0.5 sw lower or more.
SWIM_CRAWL_HIGH = 0.6
SWIM_CRAWL_LOW = -0.9
SWIM_APART_SW = 0.5
SWIM_IN_TURN = (0.4, 0.7)
# Crawl: the straight arm goes over and round, so at the top the wrist is out past its
# shoulder (see CLIMB_RAIL_SW): nothing at 0.05 sw, full from 0.25 sw. Between the two
# ramps' ends (0.05-0.45) climb and crawl may both score; below 0.05 only climb can.
SWIM_ROUND_SW = (0.1, 0.25)
# ... on the upper quarter of the reaching frames' offsets, not their median: an arm going
# over and round is out past its shoulder on the way up (or down) at the side and may
# cross over the head toward the other side at the top, inside its shoulder most of the
# time it is up (a ladder's rail stays above its shoulder all along).
SWIM_ROUND_PCT = 75.0


def _reps(count: float, needed: float) -> float:
    """The ramp for a repetition count: nothing at one fewer than needed, full at needed."""
    return ramp(count, (needed - 1.0, needed))


def _valleys(values: Track, amplitude: float) -> list[int]:
    """Indices of the track's valleys that it reached after falling by ``amplitude`` and
    left by rising by ``amplitude`` (a hysteresis turning-point search; NaN skipped)."""
    idx = np.flatnonzero(np.isfinite(values))
    out: list[int] = []
    if len(idx) < 3:
        return out
    v = values[idx]
    hi = float(v[0])  # highest since the last confirmed valley
    lo = math.inf
    lo_i = -1
    falling = False  # a fall of ``amplitude`` seen, looking for the valley
    for k in range(1, len(v)):
        x = float(v[k])
        if not falling:
            hi = max(hi, x)
            if hi - x >= amplitude:
                falling, lo, lo_i = True, x, k
        else:
            if x < lo:
                lo, lo_i = x, k
            elif x - lo >= amplitude:
                out.append(int(idx[lo_i]))
                falling, hi = False, x
    return out


def _arm_tracks(window: FrameWindow) -> dict[str, Track]:
    """The tracks every arm movement uses, in sw from the neck (y down)."""
    # As window.relative, with the window's shoulder width worked out once.
    sw = window.shoulder_width()
    neck = window.joint(Joint.NECK)
    rw = (window.joint(Joint.RIGHT_WRIST) - neck) / sw
    lw = (window.joint(Joint.LEFT_WRIST) - neck) / sw
    rs = (window.joint(Joint.RIGHT_SHOULDER) - neck) / sw
    ls = (window.joint(Joint.LEFT_SHOULDER) - neck) / sw
    return {
        "rwx": rw[:, 0],
        "rwy": rw[:, 1],
        "lwx": lw[:, 0],
        "lwy": lw[:, 1],
        "rsx": rs[:, 0],
        "rsy": rs[:, 1],
        "lsx": ls[:, 0],
        "lsy": ls[:, 1],
    }


def _nanmedian(values: Track) -> float:
    good = values[np.isfinite(values)]
    return float(np.median(good)) if len(good) else math.nan


def _side(right: float, left: float) -> float:
    """0 when the right arm did the most, 1 the left, 2 both about alike."""
    if right > 1.5 * left:
        return 0.0
    if left > 1.5 * right:
        return 1.0
    return 2.0


class ClapRecogniser(WindowRecogniser):
    """Clapping: both hands meet in front of the trunk and part, twice within 3 s."""

    generator = "clap"
    # "at least twice within about three seconds".
    window_s = 3.0
    min_frames = 10

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """The better of the two ways hands meet; see the module docstring."""
        tr = _arm_tracks(window)
        side_score, side = _clap(window, tr, sideways=True)
        down_score, down = _clap(window, tr, sideways=False)
        if down_score > side_score:
            return down_score, {**down, "down": 1.0}
        return side_score, {**side, "down": 0.0}


def _clap(
    window: FrameWindow, tr: dict[str, Track], *, sideways: bool
) -> tuple[float, dict[str, float]]:
    """A clap's score and parts with the hands meeting side by side (``sideways``: palms
    facing, measured on the wrists' horizontal gap) or one over the other (a toddler's
    hand coming down on the other, measured on their vertical gap)."""
    # ``along``: the axis the hands close and open on; ``across``: the other one.
    if sideways:
        r_along, l_along, r_across, l_across = tr["rwx"], tr["lwx"], tr["rwy"], tr["lwy"]
        gap = l_along - r_along  # crossing the arms takes it below zero
    else:
        r_along, l_along, r_across, l_across = tr["rwy"], tr["lwy"], tr["rwx"], tr["lwx"]
        gap = np.abs(l_along - r_along)  # either hand may be the upper one
    offset = np.abs(l_across - r_across)
    mid_x = (tr["lwx"] + tr["rwx"]) / 2
    mid_y = (tr["lwy"] + tr["rwy"]) / 2
    lowest = _belly(window)
    # Side by side the hands meet at about the same height; one over the other, stacked
    # (the upper hand's wrist about above the lower's: boxing's fists, side by side, are
    # not stacked).
    across_limit = CLAP_SAME_HEIGHT_SW if sideways else CLAP_STACKED_SW
    meets: list[int] = []
    for i in _valleys(gap, CLAP_PART_SW):
        if not CLAP_CROSSED_SW <= gap[i] <= CLAP_MEET_SW[0]:
            continue
        if offset[i] > across_limit or abs(mid_x[i]) > CLAP_MID_X_SW:
            continue
        if not CLAP_Y_RANGE_SW[0] <= mid_y[i] <= lowest:
            continue
        if meets and window.t[i] - window.t[meets[-1]] < CLAP_MIN_APART_S:
            continue
        # Over the head with straight arms is a jumping jack's meeting; one hand over the
        # other with straight arms is hands hanging or on the hips, the wrists passing
        # as the body twists (a hand coming down on the other bends both elbows).
        overhead = -mid_y[i] > CLAP_OVERHEAD_SW
        if (overhead or not sideways) and _straightness(window, [i]) > CLAP_STRAIGHT:
            continue
        meets.append(i)
    reps = float(len(meets))
    closest = max((float(gap[i]) for i in meets), default=math.nan)
    # How much each wrist moved along the meeting's axis across the meetings: both hands
    # take part, mirror-wise.
    if len(meets) >= 2:
        # From a little before the first meeting counted to a little after the last.
        lo, hi = max(meets[-2] - 3, 0), min(meets[-1] + 4, len(gap))
        r_move = _path(r_along[lo:hi])
        l_move = _path(l_along[lo:hi])
        balance = min(r_move, l_move) / max(r_move + l_move, 1e-9)
        lag = _lag(window, CLAP_STEP_S)
        mirror = correlation(_steps(r_along[lo:hi], lag), -_steps(l_along[lo:hi], lag))
        if sideways:
            # Toward each other, not up and down (arm curls travel mostly vertically).
            vertical = _path(tr["rwy"][lo:hi]) + _path(tr["lwy"][lo:hi])
        else:
            # Toward each other, not up and down together (arm curls lift both at once):
            # the hands' common vertical travel, twice the midpoint's.
            vertical = 2.0 * _path(mid_y[lo:hi])
        toward = _path(gap[lo:hi]) / max(vertical, 1e-9)
    else:
        balance = mirror = toward = 0.0
    amplitude = _opening(gap, meets)
    if len(meets) >= 2:
        between = gap[meets[-2] : meets[-1] + 1]
        open_sw = float(np.nanmax(between))
        meet_up = float(-np.nanmin(mid_y[meets]))
        straight = _straightness(window, meets)
    else:
        open_sw = meet_up = straight = math.nan
    parts = {
        "count": _reps(reps, 2.0),
        "meet": ramp(closest, CLAP_MEET_SW) if meets else 0.0,
        "small_opening": ramp(open_sw, CLAP_OPEN_SW) if meets else 0.0,
        "parted": ramp(open_sw, CLAP_PARTED_SW) if meets else 0.0,
        "balance": ramp(balance, CLAP_BALANCE),
        "mirror": ramp(mirror, CLAP_MIRROR),
        "sideways": ramp(toward, CLAP_SIDEWAYS),
    }
    score = float(np.prod(list(parts.values())))
    return score, {
        **parts,
        "reps": reps,
        "reps_needed": 2.0,
        "amplitude_sw": amplitude,
        "amplitude_needed_sw": CLAP_PART_SW,
        "hz": _rate(window, meets),
        "side": 2.0,
        "balance_ratio": balance,
        "mirror_corr": mirror,
        "sideways_ratio": toward,
        "open_sw": open_sw,
        "meet_up_sw": meet_up,
        "straight": straight,
    }


def _lag(window: FrameWindow, seconds: float) -> int:
    """How many frames of the window make about ``seconds`` (at least one)."""
    if len(window.t) < 2:
        return 1
    dt = float(np.median(np.diff(window.t)))
    return max(1, round(seconds / dt)) if dt > 0 else 1


def _steps(values: Track, lag: int) -> Track:
    """The track's moves over ``lag`` frames (NaN where either end is unseen)."""
    if len(values) <= lag:
        return np.array([], dtype=np.float64)
    return values[lag:] - values[:-lag]


def _belly(window: FrameWindow) -> float:
    """How low (sw below the neck) a clap may meet: a little above the hips' line when the
    hips are seen, else :data:`CLAP_Y_RANGE_SW`'s lower end."""
    neck = window.joint(Joint.NECK)[:, 1]
    hips = (window.joint(Joint.RIGHT_HIP)[:, 1] + window.joint(Joint.LEFT_HIP)[:, 1]) / 2
    level = _nanmedian((hips - neck) / window.shoulder_width())
    if not math.isfinite(level):
        return CLAP_Y_RANGE_SW[1]
    return level - CLAP_ABOVE_HIPS_SW


def _straightness(window: FrameWindow, at: list[int]) -> float:
    """How straight the arms look at the frames ``at``: the shoulder-to-wrist distance
    over the upper arm's plus the forearm's length (1 straight, lower bent or foreshortened
    toward the camera), the median over both arms and the frames."""
    vals = []
    for sh, el, wr in (
        (Joint.RIGHT_SHOULDER, Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST),
        (Joint.LEFT_SHOULDER, Joint.LEFT_ELBOW, Joint.LEFT_WRIST),
    ):
        s, e, w = window.joint(sh)[at], window.joint(el)[at], window.joint(wr)[at]
        chord = np.linalg.norm(w - s, axis=1)
        limb = np.linalg.norm(e - s, axis=1) + np.linalg.norm(w - e, axis=1)
        vals.append(chord / np.maximum(limb, 1e-9))
    return _nanmedian(np.concatenate(vals))


def _path(values: Track) -> float:
    """The total distance a track travelled (NaN skipped)."""
    good = values[np.isfinite(values)]
    return float(np.abs(np.diff(good)).sum()) if len(good) > 1 else 0.0


def _opening(gap: Track, meets: list[int]) -> float:
    """The median opening of the gap after each meeting (up to the next one or 0.5 s)."""
    sizes = []
    for k, i in enumerate(meets):
        j = meets[k + 1] if k + 1 < len(meets) else min(i + 15, len(gap))
        seg = gap[i : max(j, i + 1)]
        seg = seg[np.isfinite(seg)]
        if len(seg):
            sizes.append(float(seg.max() - gap[i]))
    return float(np.median(sizes)) if sizes else 0.0


def _rate(window: FrameWindow, events: list[int]) -> float:
    """Events per second between the first and the last (0 for fewer than two)."""
    if len(events) < 2:
        return 0.0
    dt = float(window.t[events[-1]] - window.t[events[0]])
    return (len(events) - 1) / dt if dt > 0 else 0.0


class FlapRecogniser(WindowRecogniser):
    """Flapping: both arms out at the sides go up and down together, twice."""

    generator = "flap"
    # Two wing beats of a slow child (about 1 s each) and the way in.
    window_s = 3.0
    min_frames = 10

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """Each arm's wrist height above its shoulder, counted; see the module docstring."""
        tr = _arm_tracks(window)
        hr = tr["rsy"] - tr["rwy"]  # up positive
        hl = tr["lsy"] - tr["lwy"]
        out_r = tr["rsx"] - tr["rwx"]  # the right arm's outside is the image's left
        out_l = tr["lwx"] - tr["lsx"]
        beats_r = float(_beats(hr))
        beats_l = float(_beats(hl))
        reps = min(beats_r, beats_l)
        up = (hr >= FLAP_UP) & (hl >= FLAP_UP)
        # The share of the up frames with both wrists out at the sides (jumping jacks pass
        # through the sides on the way to meeting over the head).
        out_share = (
            float(np.mean((out_r[up] >= FLAP_OUT_SW[1]) & (out_l[up] >= FLAP_OUT_SW[1])))
            if up.any()
            else 0.0
        )
        # Wings beat at the sides, not over the head: the share of the up frames with a
        # wrist a whole arm above its shoulder (jumping jacks' hands meet up there).
        overhead = (
            float(np.mean((hr[up] > FLAP_OVERHEAD_SW) | (hl[up] > FLAP_OVERHEAD_SW)))
            if up.any()
            else 0.0
        )
        out = min(_nanmedian(out_r[up]), _nanmedian(out_l[up])) if up.any() else math.nan
        together = correlation(hr, hl)
        amp = min(_range(hr), _range(hl))
        gap = tr["lwx"] - tr["rwx"]
        mid_y = (tr["lwy"] + tr["rwy"]) / 2
        folded = float(
            np.mean(
                (gap < SWIM_CLOSE_SW)
                & (mid_y >= SWIM_Y_RANGE_SW[0])
                & (mid_y <= SWIM_Y_RANGE_SW[1])
            )
        )
        parts = {
            "count": _reps(reps, 2.0),
            "out": ramp(out, FLAP_OUT_SW) * ramp(out_share, FLAP_OUT_SHARE),
            "together": ramp(together, FLAP_TOGETHER),
            "at_sides": ramp(overhead, FLAP_OVERHEAD_SHARE),
            "not_folded": ramp(folded, FLAP_FOLDED_SHARE),
        }
        score = float(np.prod(list(parts.values())))
        return score, {
            **parts,
            "reps": reps,
            "reps_needed": 2.0,
            "amplitude_sw": amp,
            "amplitude_needed_sw": FLAP_UP - FLAP_DOWN,
            "hz": reps / window.span if window.span > 0 else 0.0,
            "side": _side(beats_r, beats_l),
            "out_sw": out,
            "together_corr": together,
            "folded_share": folded,
        }


def _beats(height: Track) -> int:
    """Wing beats of one wrist: rises to :data:`FLAP_UP` or above by at least
    :data:`FLAP_SWING_SW` from the lowest point since the wrist last came down by as much
    (the first rise counts from where the window starts)."""
    count = 0
    armed = True  # the wrist has come down: a rise of FLAP_SWING_SW now counts
    lo = hi = math.inf
    for v in height[np.isfinite(height)]:
        x = float(v)
        if armed:
            lo = min(lo, x)
            if x >= FLAP_UP and x - lo >= FLAP_SWING_SW:
                count, armed, hi = count + 1, False, x
        else:
            hi = max(hi, x)
            if hi - x >= FLAP_SWING_SW:
                armed, lo = True, x
    return count


def _range(values: Track) -> float:
    """The track's 5-95 percentile range (0 when empty)."""
    good = values[np.isfinite(values)]
    if not len(good):
        return 0.0
    return float(np.percentile(good, 95) - np.percentile(good, 5))


def _reach_out(tr: dict[str, Track], high: float, apart: float, pct: float = 50.0) -> float:
    """A percentile (``pct``, the median by default) of the outward offset (sw) of the
    upper wrist past its own shoulder on the frames where one wrist is at least ``high``
    above the neck and ``apart`` above the other (NaN when there is no such frame)."""
    ur, ul = -tr["rwy"], -tr["lwy"]
    r_up = (ur >= high) & (ur - ul >= apart)
    l_up = (ul >= high) & (ul - ur >= apart)
    out = np.concatenate(
        [(tr["rsx"] - tr["rwx"])[r_up], (tr["lwx"] - tr["lsx"])[l_up]]
    )  # the right arm's outside is the image's left
    good = out[np.isfinite(out)]
    return float(np.percentile(good, pct)) if len(good) else math.nan


def _in_turn(up_a: Track, up_b: Track, high: float, apart: float) -> float:
    """On the frames where one wrist is at least ``high`` (height, up positive), the share
    where the other is at least ``apart`` lower (NaN heights never count)."""
    either = (up_a >= high) | (up_b >= high)
    if not either.any():
        return 0.0
    diff = np.abs(up_a - up_b)[either]
    return float(np.mean(np.nan_to_num(diff, nan=0.0) >= apart))


class SwimRecogniser(WindowRecogniser):
    """Swimming strokes, standing: breaststroke or crawl, twice."""

    generator = "swim"
    # Two strokes of about 1.5 s each.
    window_s = 3.5
    min_frames = 10

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """The better of breaststroke and crawl; see the module docstring."""
        tr = _arm_tracks(window)
        gap = tr["lwx"] - tr["rwx"]
        mid_y = (tr["lwy"] + tr["rwy"]) / 2
        at_chest = (mid_y >= SWIM_Y_RANGE_SW[0]) & (mid_y <= SWIM_Y_RANGE_SW[1])
        close = at_chest & (gap <= SWIM_CLOSE_SW) & (gap >= CLAP_CROSSED_SW)
        wide = at_chest & (gap >= SWIM_WIDE_SW)
        state = np.where(close, -1.0, np.where(wide, 1.0, 0.0))
        strokes_b = float(swings(state, -0.5, 0.5))
        # Both arms stroke, mirror-wise: each wrist travels sideways about as much as the
        # other (one hand waving across the chest opens and closes the gap alone).
        r_path, l_path = _path(tr["rwx"]), _path(tr["lwx"])
        both = min(r_path, l_path) / max(r_path, l_path, 1e-9)
        breast = _reps(strokes_b, 2.0) * ramp(both, SWIM_BOTH)

        ur, ul = -tr["rwy"], -tr["lwy"]  # wrist height above the neck
        strokes_r = float(swings(ur, SWIM_CRAWL_LOW, SWIM_CRAWL_HIGH))
        strokes_l = float(swings(ul, SWIM_CRAWL_LOW, SWIM_CRAWL_HIGH))
        strokes_c = strokes_r + strokes_l
        in_turn = _in_turn(ur, ul, SWIM_CRAWL_HIGH, SWIM_APART_SW)
        round_out = _reach_out(tr, SWIM_CRAWL_HIGH, SWIM_APART_SW, SWIM_ROUND_PCT)
        crawl = (
            _reps(strokes_c, 3.0)
            * _reps(min(strokes_r, strokes_l), 1.0)
            * ramp(in_turn, SWIM_IN_TURN)
            * ramp(round_out, SWIM_ROUND_SW)
        )
        crawl_wins = crawl > breast
        score = max(breast, crawl)
        return score, {
            "breaststroke": breast,
            "crawl": crawl,
            "in_turn": ramp(in_turn, SWIM_IN_TURN),
            "round": ramp(round_out, SWIM_ROUND_SW),
            "reach_out_sw": round_out,
            "reps": strokes_c if crawl_wins else strokes_b,
            "reps_needed": 3.0 if crawl_wins else 2.0,
            "both_ratio": both,
            "amplitude_sw": _range(gap) if not crawl_wins else min(_range(ur), _range(ul)),
            "amplitude_needed_sw": (
                SWIM_WIDE_SW - SWIM_CLOSE_SW if not crawl_wins else SWIM_CRAWL_HIGH - SWIM_CRAWL_LOW
            ),
            "hz": (strokes_c if crawl_wins else strokes_b) / window.span if window.span else 0.0,
            "side": _side(strokes_r, strokes_l) if crawl_wins else 2.0,
        }


class ClimbRecogniser(WindowRecogniser):
    """Climbing a ladder: the hands reach up above the head in turn, each twice."""

    generator = "climb"
    # Four reaches (two per hand) of a slow child, about 1 s each.
    window_s = 4.0
    min_frames = 10

    def score(self, window: FrameWindow) -> tuple[float, dict[str, float]]:
        """The hands' turns at being up above the head and higher than the other, counted."""
        tr = _arm_tracks(window)
        ur, ul = -tr["rwy"], -tr["lwy"]  # wrist height above the neck
        d = ur - ul
        # Per frame: +1 the right hand is up and the higher by CLIMB_APART_SW, -1 the left,
        # 0 neither (NaN heights: neither). A reach is a run of one hand's turns: the same
        # hand up again without the other having been up is the same reach (in turn).
        r_up = (ur >= CLIMB_HIGH) & (d >= CLIMB_APART_SW)
        l_up = (ul >= CLIMB_HIGH) & (d <= -CLIMB_APART_SW)
        state = np.where(r_up, 1, np.where(l_up, -1, 0))
        turns = state[state != 0]
        if len(turns):
            runs = turns[np.r_[True, turns[1:] != turns[:-1]]]
            reach_r, reach_l = float((runs > 0).sum()), float((runs < 0).sum())
        else:
            reach_r = reach_l = 0.0
        reps = min(reach_r, reach_l)
        in_turn = _in_turn(ur, ul, CLIMB_HIGH, CLIMB_APART_SW)
        rail = _reach_out(tr, CLIMB_HIGH, CLIMB_APART_SW)
        parts = {
            "count": _reps(reps, 2.0),
            "in_turn": ramp(in_turn, CLIMB_IN_TURN),
            "on_rails": ramp(rail, CLIMB_RAIL_SW),
        }
        score = float(np.prod(list(parts.values())))
        return score, {
            **parts,
            "reps": reps,
            "reps_needed": 2.0,
            "amplitude_sw": min(_range(ur), _range(ul)),
            "amplitude_needed_sw": CLIMB_APART_SW,
            "hz": (reach_r + reach_l) / window.span if window.span > 0 else 0.0,
            "side": _side(reach_r, reach_l),
            "in_turn_share": in_turn,
            "reach_out_sw": rail,
        }
