"""The one-hand movement recognisers (wave, beckon, knock): real takes and made-up edges."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

import numpy as np
import pytest

from server.paths import SHARED_DATA_DIR
from server.vision.recognition.hysteresis import HoldTimer
from server.vision.recognition.moves.hand import (
    BeckonRecogniser,
    KnockRecogniser,
    WaveRecogniser,
)
from server.vision.recognition.moves.window import WindowRecogniser
from server.vision.skeleton import Joint, Skeleton
from server.vision.takes import Take, read_takes

DATA = SHARED_DATA_DIR / "kinect-moves-dev"
CLASSES: tuple[type[WindowRecogniser], ...] = (WaveRecogniser, BeckonRecogniser, KnockRecogniser)

# -- made-up skeletons -----------------------------------------------------------------
SW = 60.0  # shoulder width, pixels
NECK = (320.0, 150.0)
FPS = 30.0

# A person facing the camera: their right side is on the image's left.
_REST: dict[Joint, tuple[float, float]] = {
    Joint.NOSE: (0.0, -0.8),
    Joint.NECK: (0.0, 0.0),
    Joint.RIGHT_SHOULDER: (-0.5, 0.0),
    Joint.RIGHT_ELBOW: (-0.6, 0.8),
    Joint.RIGHT_WRIST: (-0.6, 1.5),
    Joint.LEFT_SHOULDER: (0.5, 0.0),
    Joint.LEFT_ELBOW: (0.6, 0.8),
    Joint.LEFT_WRIST: (0.6, 1.5),
    Joint.RIGHT_HIP: (-0.3, 2.6),
    Joint.RIGHT_KNEE: (-0.3, 3.8),
    Joint.RIGHT_ANKLE: (-0.3, 5.0),
    Joint.LEFT_HIP: (0.3, 2.6),
    Joint.LEFT_KNEE: (0.3, 3.8),
    Joint.LEFT_ANKLE: (0.3, 5.0),
}

# An arm pose: (elbow, wrist) from the shoulder in shoulder widths, x away from the body.
ArmPose = Callable[[float], tuple[tuple[float, float], tuple[float, float]]]


def _skeleton(t: float, arm: ArmPose | None, left: bool = False) -> Skeleton:
    """A standing body at time ``t`` with one arm (the right, or the left) posed by ``arm``."""
    kp = np.zeros((18, 3), dtype=np.float32)
    for joint, (x, y) in _REST.items():
        kp[joint] = (NECK[0] + x * SW, NECK[1] + y * SW, 0.9)
    if arm is not None:
        (ex, ey), (wx, wy) = arm(t)
        shoulder, elbow, wrist, out = (
            (Joint.LEFT_SHOULDER, Joint.LEFT_ELBOW, Joint.LEFT_WRIST, 1.0)
            if left
            else (Joint.RIGHT_SHOULDER, Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST, -1.0)
        )
        sx, sy = kp[shoulder, 0], kp[shoulder, 1]
        kp[elbow] = (sx + out * ex * SW, sy + ey * SW, 0.9)
        kp[wrist] = (sx + out * wx * SW, sy + wy * SW, 0.9)
    return Skeleton.from_array(kp)


def _frames(
    arm: ArmPose | None, seconds: float = 4.0, left: bool = False
) -> list[tuple[float, Skeleton | None]]:
    return [(i / FPS, _skeleton(i / FPS, arm, left)) for i in range(int(seconds * FPS))]


def _accepted(rec: WindowRecogniser, frames: Iterable[tuple[float, Skeleton | None]]) -> bool:
    """Whether the score is held at 0.5 or more for 0.5 s (the game's hold)."""
    rec.reset()
    hold = HoldTimer(0.5, 0.5)
    for t, sk in frames:
        s = rec.update(t, sk)
        if hold.update(t, rec.pose_id if s >= 0.5 else "none", s) not in (None, "none"):
            return True
    return False


def _peak(rec: WindowRecogniser, frames: Iterable[tuple[float, Skeleton | None]]) -> float:
    rec.reset()
    return max(rec.update(t, sk) for t, sk in frames)


def _wave(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # forearm upright, the wrist swinging 0.4 sw either side of the elbow at 1.5 Hz
    return (0.4, 0.1), (0.4 + 0.4 * math.sin(2 * math.pi * 1.5 * t), -0.6)


def _wave_low(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # the same swing with the hand hanging under the elbow, at hip height
    return (0.2, 0.8), (0.2 + 0.4 * math.sin(2 * math.pi * 1.5 * t), 1.5)


def _swipe(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # the raised hand moved across once, then held
    x = 0.8 - 1.2 * min(1.0, max(0.0, t - 1.0) / 0.6)
    return (0.4, 0.1), (x, -0.6)


def _knock(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # the fist at head height rapping at 4 Hz: leaning toward the door, the forearm
    # foreshortens and the wrist drops a little in the image
    lean = 0.5 + 0.5 * math.cos(2 * math.pi * 4.0 * t) if 1.0 <= t <= 2.0 else 0.0
    return (0.3, 0.0), (0.2, -0.8 + 0.25 * lean)


def _point_at_camera(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # the arm stretched toward the camera at head height, the forearm foreshortened to a
    # third of its length, the tracker's wobble moving the wrist as a rap would (4 Hz)
    wobble = 0.5 + 0.5 * math.cos(2 * math.pi * 4.0 * t) if 1.0 <= t <= 2.5 else 0.0
    return (0.1, -0.1), (0.05, -0.35 + 0.15 * wobble)


def _small_knock(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # a child's knock: small raps (0.1 shoulder width in the image) at 3 a second
    lean = 0.5 + 0.5 * math.cos(2 * math.pi * 3.0 * t) if 1.0 <= t <= 2.5 else 0.0
    return (0.3, 0.1), (0.25, -0.6 + 0.1 * lean)


def _jitter(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # a raised fist held still, the joints jumping 0.1 shoulder width every other frame
    # (7.5 strokes a second at 30 fps): faster than any hand raps
    step = 0.1 if round(t * FPS) % 2 else 0.0
    return (0.3, 0.0), (0.2, -0.8 + step)


def _hand_held_up(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    del t
    return (0.3, 0.0), (0.2, -0.8)


def _beckon(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # the hand in front at chest height, the forearm drawn in (up, long in the image) and
    # out (toward the camera, short) once a second
    draw = 0.5 - 0.5 * math.cos(2 * math.pi * 1.0 * t)
    return (0.1, 0.9), (0.0, 0.85 - 0.4 * draw)


def _beckon_high(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # the same draws made with the hand raised at the shoulder: where knocks and waves are
    draw = 0.5 - 0.5 * math.cos(2 * math.pi * 1.0 * t)
    return (0.1, 0.5), (0.0, 0.0 - 0.35 * draw)


def _push_pull(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # the whole arm pushed out and pulled back at chest height (a push, a punch): the
    # elbow moves as much as the wrist
    push = 0.5 - 0.5 * math.cos(2 * math.pi * 1.0 * t)
    return (0.1 + 0.3 * push, 0.9 - 0.3 * push), (0.0 + 0.3 * push, 0.85 - 0.4 * push)


def _stop(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    # the hand pushed out toward the camera once and held there (the forearm shortens once)
    push = min(1.0, max(0.0, t - 1.0) / 0.4)
    return (0.1, 0.5), (0.0, -0.1 + 0.35 * push)


def test_standing_still_scores_zero() -> None:
    for cls in CLASSES:
        assert _peak(cls(), _frames(None)) == 0.0, cls.__name__


def test_nobody_in_view_does_not_crash() -> None:
    frames: list[tuple[float, Skeleton | None]] = [(i / FPS, None) for i in range(60)]
    frames += _frames(_wave)[:30]
    frames += [(3.0 + i / FPS, None) for i in range(30)]
    for cls in CLASSES:
        rec = cls()
        for t, sk in frames:
            assert 0.0 <= rec.update(t, sk) <= 1.0


def test_wave_counts_with_either_hand() -> None:
    assert _accepted(WaveRecogniser(), _frames(_wave))
    assert _accepted(WaveRecogniser(), _frames(_wave, left=True))
    rec = WaveRecogniser()
    _accepted(rec, _frames(_wave, left=True))
    assert rec.last_details["side"] == 1.0


def test_wave_near_misses() -> None:
    assert not _accepted(WaveRecogniser(), _frames(_wave_low))
    assert not _accepted(WaveRecogniser(), _frames(_swipe))
    assert not _accepted(WaveRecogniser(), _frames(_hand_held_up))


def test_knock_counts_with_either_hand() -> None:
    assert _accepted(KnockRecogniser(), _frames(_knock))
    assert _accepted(KnockRecogniser(), _frames(_knock, left=True))


def test_knock_near_misses() -> None:
    assert not _accepted(KnockRecogniser(), _frames(_hand_held_up))
    assert not _accepted(KnockRecogniser(), _frames(_stop))
    # a wave's wide sideways swing is not a knock, nor is a beckon's slow draw
    assert not _accepted(KnockRecogniser(), _frames(_wave))
    assert not _accepted(KnockRecogniser(), _frames(_beckon))


def test_a_childs_small_knock_counts() -> None:
    assert _accepted(KnockRecogniser(), _frames(_small_knock))


def test_pointing_at_the_camera_is_not_a_knock() -> None:
    # the forearm is foreshortened (it points at the camera), not raised with the elbow
    # bent, so the wobble of the pointing hand is not read as raps
    assert not _accepted(KnockRecogniser(), _frames(_point_at_camera))


def test_joint_jitter_faster_than_raps_is_not_a_knock() -> None:
    assert not _accepted(KnockRecogniser(), _frames(_jitter))


def test_beckon_counts_with_either_hand() -> None:
    assert _accepted(BeckonRecogniser(), _frames(_beckon))
    assert _accepted(BeckonRecogniser(), _frames(_beckon, left=True))


def test_beckon_near_misses() -> None:
    assert not _accepted(BeckonRecogniser(), _frames(_stop))
    assert not _accepted(BeckonRecogniser(), _frames(_hand_held_up))
    # quick raps at head height are a knock, not a beckon
    assert not _accepted(BeckonRecogniser(), _frames(_knock))
    assert not _accepted(BeckonRecogniser(), _frames(_wave))
    # a hand raised at the shoulder is a knock's or a wave's place, not a beckon's
    assert not _accepted(BeckonRecogniser(), _frames(_beckon_high))
    # the forearm pivots at a still elbow: the whole arm pushed and pulled is not a beckon
    assert not _accepted(BeckonRecogniser(), _frames(_push_pull))


# -- real takes ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def takes() -> list[Take]:
    if not DATA.is_dir():
        pytest.skip(f"{DATA} is absent (the shared data folder is not installed)")
    return read_takes(DATA)


def _rates(cls: type[WindowRecogniser], takes: list[Take]) -> tuple[float, float]:
    """(recall on the movement's takes, false accepts on every other take), first 8 s."""
    rec = cls()
    hits = {True: 0, False: 0}
    counts = {True: 0, False: 0}
    for take in takes:
        mine = take.label == rec.pose_id
        counts[mine] += 1
        hits[mine] += _accepted(rec, ((t, sk) for t, sk in take.timed() if t <= 8.0))
    return hits[True] / max(counts[True], 1), hits[False] / max(counts[False], 1)


@pytest.fixture(scope="module")
def rates(takes: list[Take]) -> dict[type[WindowRecogniser], tuple[float, float]]:
    """Each recogniser's (recall, false accepts), measured once for the module."""
    return {cls: _rates(cls, takes) for cls in CLASSES}


# Ratchets at what was measured on kinect-moves-dev (recall, false accepts), one-vs-all:
# wave 0.75, 0.025; beckon 0.00, 0.000 (its adults beckon with the hand raised at the
# shoulder, where knocks and waves are made: missed on purpose, see hand.py); knock 0.69,
# 0.041 (0.56, 0.053 before its forearm had to stand up and its raps be at most 6 a second). The floors below, a take or so under those, guard against getting worse; the issue's
# targets (recall >= 0.90, false accepts <= 0.05, per subject too) are not met yet.
FLOORS = {
    WaveRecogniser: (0.72, 0.03),
    BeckonRecogniser: (0.0, 0.01),
    KnockRecogniser: (0.62, 0.05),
}


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.generator)
def test_real_takes_no_worse_than_measured(
    cls: type[WindowRecogniser], rates: dict[type[WindowRecogniser], tuple[float, float]]
) -> None:
    recall, false_accept = rates[cls]
    floor_recall, ceiling_fa = FLOORS[cls]
    assert recall >= floor_recall
    assert false_accept <= ceiling_fa


@pytest.mark.xfail(reason="targets not met yet: see the report on hand.py", strict=False)
@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.generator)
def test_real_takes_meet_the_targets(
    cls: type[WindowRecogniser], rates: dict[type[WindowRecogniser], tuple[float, float]]
) -> None:
    recall, false_accept = rates[cls]
    assert recall >= 0.90
    assert false_accept <= 0.05
