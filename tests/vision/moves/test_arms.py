"""Tests of the arm movement recognisers (clap, flap, swim, climb): real takes when the
shared data is present, and made-up skeleton sequences at the definitions' edges."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from server.paths import SHARED_DATA_DIR
from server.vision.recognition.hysteresis import HoldTimer
from server.vision.recognition.moves.arms import (
    ClapRecogniser,
    ClimbRecogniser,
    FlapRecogniser,
    SwimRecogniser,
)
from server.vision.recognition.moves.window import WindowRecogniser
from server.vision.skeleton import NUM_JOINTS, Joint, Skeleton
from server.vision.takes import Take, read_takes

DATA = SHARED_DATA_DIR / "kinect-moves-dev"
FPS = 30.0
SW = 60.0  # shoulder width of the made-up body, pixels
NECK = (320.0, 160.0)

# --- made-up skeletons -------------------------------------------------------------------

Pose = dict[Joint, tuple[float, float]]


def _body(rw: tuple[float, float], lw: tuple[float, float]) -> Pose:
    """A standing body facing the camera, wrists at (x, y) in sw from the neck (y down)."""
    rel: Pose = {
        Joint.NOSE: (0.0, -0.4),
        Joint.NECK: (0.0, 0.0),
        Joint.RIGHT_SHOULDER: (-0.5, 0.05),
        Joint.LEFT_SHOULDER: (0.5, 0.05),
        Joint.RIGHT_ELBOW: ((-0.5 + rw[0]) / 2 - 0.1, (0.05 + rw[1]) / 2),
        Joint.LEFT_ELBOW: ((0.5 + lw[0]) / 2 + 0.1, (0.05 + lw[1]) / 2),
        Joint.RIGHT_WRIST: rw,
        Joint.LEFT_WRIST: lw,
        Joint.RIGHT_HIP: (-0.35, 1.15),
        Joint.LEFT_HIP: (0.35, 1.15),
        Joint.RIGHT_KNEE: (-0.35, 1.9),
        Joint.LEFT_KNEE: (0.35, 1.9),
        Joint.RIGHT_ANKLE: (-0.35, 2.6),
        Joint.LEFT_ANKLE: (0.35, 2.6),
    }
    return rel


def _bent(rel: Pose) -> Pose:
    """The same body with both elbows bent out and down beside the trunk (hands held in
    front of the belly, as a child holds them to clap one on the other)."""
    return {**rel, Joint.RIGHT_ELBOW: (-0.7, 0.55), Joint.LEFT_ELBOW: (0.7, 0.55)}


def _skeleton(rel: Pose, drop: tuple[Joint, ...] = ()) -> Skeleton:
    kp = np.zeros((NUM_JOINTS, 3), dtype=np.float32)
    for j, (x, y) in rel.items():
        if j in drop:
            continue
        kp[int(j)] = (NECK[0] + x * SW, NECK[1] + y * SW, 0.9)
    return Skeleton(kp)


Wrists = Callable[[float], tuple[tuple[float, float], tuple[float, float]]]


def _run(
    rec: WindowRecogniser,
    wrists: Wrists,
    seconds: float,
    nobody: float = -1.0,
    shape: Callable[[Pose], Pose] = lambda rel: rel,
) -> float:
    """Feed ``seconds`` of frames; return the best score (frames before ``nobody`` s are
    empty when given; ``shape`` changes each frame's body)."""
    rec.reset()
    best = 0.0
    for i in range(int(seconds * FPS)):
        t = i / FPS
        sk = None if t < nobody else _skeleton(shape(_body(*wrists(t))))
        best = max(best, rec.update(t, sk))
    return best


def _mirror(wrists: Wrists) -> Wrists:
    """The same movement with the arms' roles swapped (mirrored)."""

    def f(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
        (rx, ry), (lx, ly) = wrists(t)
        return (-lx, ly), (-rx, ry)

    return f


def still(_t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    return (-0.6, 1.4), (0.6, 1.4)


def clap(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Claps at 2 Hz at chest height: the gap goes 0.1 <-> 0.8 sw."""
    half = 0.05 + 0.35 * (1 - math.cos(2 * math.pi * 2.0 * t)) / 2
    return (-half, 0.5), (half, 0.5)


def hands_together(_t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    return (-0.05, 0.5), (0.05, 0.5)


def rubbing(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Palms together sliding up and down against each other."""
    d = 0.15 * math.sin(2 * math.pi * 2.0 * t)
    return (-0.05, 0.5 + d), (0.05, 0.5 - d)


def boxing(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Fists at the chin, one then the other going out and back (never both)."""
    ph = (t * 1.5) % 1.0
    r = 0.4 * math.sin(2 * math.pi * ph) if ph < 0.5 else 0.0
    left = 0.4 * math.sin(2 * math.pi * (ph - 0.5)) if ph >= 0.5 else 0.0
    return (-0.15 - r, 0.3), (0.15 + left, 0.3)


def one_clap(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    return clap(t) if t < 0.5 else ((-0.4, 0.5), (0.4, 0.5))


def flap(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Straight arms out at the sides, up to shoulder height and down, at 1 Hz."""
    a = math.radians(20 + 80 * (1 - math.cos(2 * math.pi * t)) / 2)  # from the body
    return (-0.5 - 1.3 * math.sin(a), 0.05 + 1.3 * math.cos(a)), (
        0.5 + 1.3 * math.sin(a),
        0.05 + 1.3 * math.cos(a),
    )


def flap_one_arm(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    return flap(t)[0], (0.6, 1.4)


def letter_t(_t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    return (-1.8, 0.05), (1.8, 0.05)


def arms_over_head(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Jumping-jack arms: from down at the sides to meeting over the head, together."""
    a = math.radians(20 + 150 * (1 - math.cos(2 * math.pi * t)) / 2)
    return (-0.5 - 1.3 * math.sin(a), 0.05 + 1.3 * math.cos(a)), (
        0.5 + 1.3 * math.sin(a),
        0.05 + 1.3 * math.cos(a),
    )


def climb(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Hands reach above the head in turn (0.8 Hz), pulling down to the chest."""
    up_r = (1 - math.cos(2 * math.pi * 0.8 * t)) / 2
    up_l = 1 - up_r
    return (-0.4, 0.3 - 1.4 * up_r), (0.4, 0.3 - 1.4 * up_l)


def breaststroke(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Hands together in front of the chest, then out wide, at 0.8 Hz."""
    half = 0.15 + 1.1 * (1 - math.cos(2 * math.pi * 0.8 * t)) / 2
    return (-half, 0.3), (half, 0.3)


def crawl(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Straight arms over and round in turn (0.6 Hz): each wrist circles on a 1.3 sw arm
    about its shoulder, out past it at the side, over the head at the top, at the hip at
    the bottom."""
    a = 2 * math.pi * 0.6 * t

    def arm(phase: float, side: float) -> tuple[float, float]:
        # Angle from hanging down, through out at the side, to up over the head.
        th = math.pi * (1 - math.cos(phase)) / 2
        return (
            side * (0.5 + 0.5 * math.sin(th) + 0.2 * (1 - math.cos(th)) / 2),
            0.05 + 1.3 * math.cos(th),
        )

    return arm(a, -1.0), arm(a + math.pi, 1.0)


def clap_then_sweep(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """A quick breaststroke: the hands meet in front of the chest (gap 0.2 sw) and sweep
    wide out to the sides (2.6 sw), 1.5 times a second."""
    half = 0.1 + 1.2 * (1 - math.cos(2 * math.pi * 1.5 * t)) / 2
    return (-half, 0.3), (half, 0.3)


def clap_overhead_straight(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Jumping-jack hands: straight arms meet over the head and part a little."""
    half = 0.1 + 0.3 * (1 - math.cos(2 * math.pi * 1.5 * t)) / 2
    return (-half, -1.3), (half, -1.3)


def curls(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Both forearms curled up to the shoulders and down, the wrists going up and down."""
    up = (1 - math.cos(2 * math.pi * 1.0 * t)) / 2
    return (-0.55, 1.3 - 1.1 * up), (0.55, 1.3 - 1.1 * up)


def down_clap(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """A toddler's clap: the right hand comes down on the left, held palm up in front of
    the belly and rising a little to meet it, twice a second (the wrists stacked,
    0.25 <-> 0.85 sw apart vertically)."""
    up = (1 - math.cos(2 * math.pi * 2.0 * t)) / 2
    return (-0.05, 0.5 - 0.45 * up), (0.05, 0.75 + 0.15 * up)


def hands_passing_at_the_hips(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Straight arms hanging, the wrists passing one over the other as the body twists."""
    d = 0.35 * math.sin(2 * math.pi * 1.0 * t)
    return (-0.05, 1.1 + d), (0.05, 1.1 - d)


def crawl_crossing_over(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """A crawl as seen from the front (0.6 Hz, the arms half a stroke apart): each arm
    comes up at the side, out past its shoulder, and pulls down through the front, inside
    it (its hand crossing toward the middle): out past the shoulder for under half of the
    time it is up."""

    def arm(phase: float, side: float) -> tuple[float, float]:
        p = phase % 1.0
        if p < 0.35:  # up at the side
            up, out = (1 - math.cos(math.pi * p / 0.35)) / 2, 0.4
        else:  # down through the front
            up, out = (1 + math.cos(math.pi * (p - 0.35) / 0.65)) / 2, -0.3
        return side * (0.5 + out), 1.3 - 2.55 * up

    return arm(0.6 * t, -1.0), arm(0.6 * t + 0.5, 1.0)


# --- definition edges ---------------------------------------------------------------------


@pytest.mark.parametrize("cls", [ClapRecogniser, FlapRecogniser, SwimRecogniser, ClimbRecogniser])
def test_standing_still_scores_zero(cls: type[WindowRecogniser]) -> None:
    assert _run(cls(), still, 4.0) == 0.0


@pytest.mark.parametrize("cls", [ClapRecogniser, FlapRecogniser, SwimRecogniser, ClimbRecogniser])
def test_nobody_in_view_does_not_crash(cls: type[WindowRecogniser]) -> None:
    rec = cls()
    for i in range(60):
        assert rec.update(i / FPS, None) == 0.0
    # People come into view after an empty stretch; a wrist missing now and then.
    for i in range(60, 150):
        drop = (Joint.LEFT_WRIST,) if i % 7 == 0 else ()
        rec.update(i / FPS, _skeleton(_body(*clap(i / FPS)), drop))


@pytest.mark.parametrize(
    ("cls", "move"),
    [
        (ClapRecogniser, clap),
        (FlapRecogniser, flap),
        (SwimRecogniser, breaststroke),
        (ClimbRecogniser, climb),
        (SwimRecogniser, crawl),
    ],
)
def test_movement_counts_and_mirrored(cls: type[WindowRecogniser], move: Wrists) -> None:
    assert _run(cls(), move, 4.0) >= 0.9
    assert _run(cls(), _mirror(move), 4.0) >= 0.9


def test_clap_small_body_counts() -> None:
    """A child's smaller claps (gap 0.2 <-> 0.5 sw) still count."""

    def small(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
        half = 0.1 + 0.15 * (1 - math.cos(2 * math.pi * 2.5 * t)) / 2
        return (-half, 0.6), (half, 0.6)

    assert _run(ClapRecogniser(), small, 3.0) >= 0.9


def _jittered(wrists: Wrists, sd: float, seed: int = 3) -> Wrists:
    """The movement with a pose estimator's jitter on each wrist (``sd`` sw a frame)."""
    rng = np.random.default_rng(seed)
    noise: dict[float, tuple[float, float, float, float]] = {}

    def f(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
        (rx, ry), (lx, ly) = wrists(t)
        n = noise.setdefault(t, tuple(float(v) for v in rng.normal(0.0, sd, 4)))  # type: ignore[arg-type]
        return (rx + n[0], ry + n[1]), (lx + n[2], ly + n[3])

    return f


def test_a_quick_clap_counts_through_the_estimators_jitter() -> None:
    """A quick clap (4 Hz, the wrists 0.2 <-> 0.6 sw apart) moves the wrists a few
    hundredths of a sw a frame, as much as the skeleton's jitter: still a clap, while
    boxing under the same jitter is still not."""

    def quick(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
        half = 0.1 + 0.2 * (1 - math.cos(2 * math.pi * 4.0 * t)) / 2
        return (-half, 0.5), (half, 0.5)

    assert _run(ClapRecogniser(), _jittered(quick, 0.03), 3.0) >= 0.9
    assert _run(ClapRecogniser(), _jittered(boxing, 0.03), 4.0) < 0.5


def test_a_childs_down_clap_counts() -> None:
    """One hand coming down on the other (a toddler's clap) is a clap, either hand on top,
    however low a child's long trunk puts its belly."""
    assert _run(ClapRecogniser(), down_clap, 3.0, shape=_bent) >= 0.9
    assert _run(ClapRecogniser(), _mirror(down_clap), 3.0, shape=_bent) >= 0.9


def test_a_down_clap_at_a_childs_belly_counts() -> None:
    """A child's hips are 1.3-1.8 shoulder widths below its neck: hands meeting 1.2 below
    are still at its belly."""

    def low(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
        (rx, ry), (lx, ly) = down_clap(t)
        return (rx, ry + 0.45), (lx, ly + 0.45)

    rec = ClapRecogniser()
    best = 0.0
    for i in range(int(3.0 * FPS)):
        t = i / FPS
        body = _body(*low(t))
        # The long trunk: the elbows bent beside it lower down, the hips lower still.
        body[Joint.RIGHT_ELBOW], body[Joint.LEFT_ELBOW] = (-0.75, 0.85), (0.75, 0.85)
        for hip in (Joint.RIGHT_HIP, Joint.LEFT_HIP):
            body[hip] = (body[hip][0], 1.7)
        best = max(best, rec.update(t, _skeleton(body)))
    assert best >= 0.9


@pytest.mark.parametrize("move", [curls, hands_passing_at_the_hips])
def test_hands_rising_together_or_hanging_are_not_a_down_clap(move: Wrists) -> None:
    """Arm curls lift both hands at once (the gap between them hardly changes); straight
    arms hanging pass the wrists one over the other without the hands meeting."""
    for shape in (lambda rel: rel, _bent):
        assert _run(ClapRecogniser(), move, 4.0, shape=shape) < 0.5
        assert _run(ClapRecogniser(), _mirror(move), 4.0, shape=shape) < 0.5


@pytest.mark.parametrize(
    "move",
    [
        hands_together,
        rubbing,
        one_clap,
        boxing,
        curls,
        still,
        breaststroke,
        clap_then_sweep,
        clap_overhead_straight,
    ],
)
def test_clap_near_misses(move: Wrists) -> None:
    assert _run(ClapRecogniser(), move, 4.0) < 0.5


@pytest.mark.parametrize("move", [flap_one_arm, letter_t, arms_over_head, clap, climb])
def test_flap_near_misses(move: Wrists) -> None:
    assert _run(FlapRecogniser(), move, 4.0) < 0.5


@pytest.mark.parametrize("move", [clap, letter_t, flap, hands_together, curls, climb])
def test_swim_near_misses(move: Wrists) -> None:
    assert _run(SwimRecogniser(), move, 4.0) < 0.5


@pytest.mark.parametrize("move", [arms_over_head, flap, breaststroke, still, crawl])
def test_climb_near_misses(move: Wrists) -> None:
    """Both arms up together (jumping jacks) is not climbing, nor a crawl's arms going
    over and round out past the shoulders (a ladder's rails are above the shoulders)."""
    assert _run(ClimbRecogniser(), move, 4.0) < 0.5


def test_a_crawl_crossing_over_the_head_is_a_swim() -> None:
    """The arm goes out past its shoulder on its way up (over a quarter of the time it is
    up) and comes down through the front, inside it: a crawl's arm going over and
    round."""
    assert _run(SwimRecogniser(), crawl_crossing_over, 5.0) >= 0.9
    assert _run(SwimRecogniser(), _mirror(crawl_crossing_over), 5.0) >= 0.9


def test_climb_one_hand_only_does_not_count() -> None:
    def one(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
        return climb(t)[0], (0.6, 1.4)

    assert _run(ClimbRecogniser(), one, 5.0) < 0.5


def test_climb_hands_kept_up_alternating_counts() -> None:
    """On a ladder the gripping hand may stay at head height: the hands take turns at
    being the higher one above the head, neither coming down to the shoulders."""

    def grip(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
        up_r = (1 - math.cos(2 * math.pi * 0.8 * t)) / 2
        return (-0.4, -0.5 - 0.8 * up_r), (0.4, -0.5 - 0.8 * (1 - up_r))

    assert _run(ClimbRecogniser(), grip, 4.0) >= 0.9
    assert _run(ClimbRecogniser(), _mirror(grip), 4.0) >= 0.9


# --- real takes ---------------------------------------------------------------------------

CLASSES: dict[str, type[WindowRecogniser]] = {
    "clap": ClapRecogniser,
    "flap": FlapRecogniser,
    "swim": SwimRecogniser,
    "climb": ClimbRecogniser,
}


@pytest.fixture(scope="module")
def verdicts() -> list[tuple[str, dict[str, bool]]]:
    """Per take, its label and whether each of the four recognisers accepted it: the
    game's judgement on the first 8 s (the score held >= 0.5 for 0.5 s, HoldTimer), all
    four fed the same frames in one pass over the take."""
    if not DATA.is_dir():
        pytest.skip(f"{DATA} is absent (the shared data is not on this machine)")
    takes: list[Take] = read_takes(DATA)
    out = []
    for take in takes:
        recs = {k: c() for k, c in CLASSES.items()}
        holds = {k: HoldTimer(0.5, 0.5) for k in CLASSES}
        ok = dict.fromkeys(CLASSES, False)
        for t, sk in take.timed():
            if t > 8.0 or all(ok.values()):
                break
            for k, rec in recs.items():
                if ok[k]:
                    continue
                s = rec.update(t, sk)
                held = holds[k].update(t, rec.pose_id if s >= 0.5 else "none", s)
                ok[k] = held not in (None, "none")
        out.append((take.label, ok))
    return out


@pytest.mark.parametrize("label", sorted(CLASSES))
def test_real_takes_recall(verdicts: list[tuple[str, dict[str, bool]]], label: str) -> None:
    own = [ok[label] for lab, ok in verdicts if lab == label]
    assert own, f"no {label} takes"
    recall = sum(own) / len(own)
    # The target is 0.90; the floor here is what the recogniser reaches now on the dev
    # set, so a regression fails (climb: two takes never raise a hand above the head;
    # swim: one take keeps the hands at the hips, one crawl's top is barely out past the
    # shoulders; clap: three short takes whose skeletons swap or sway the hands).
    floor = {"clap": 0.8, "flap": 0.9, "swim": 0.8, "climb": 0.8}[label]
    assert recall >= floor, f"{label}: recall {recall:.2f}"


@pytest.mark.parametrize("label", sorted(CLASSES))
def test_real_takes_false_accepts(verdicts: list[tuple[str, dict[str, bool]]], label: str) -> None:
    """Every other label's takes, none included."""
    others = [ok[label] for lab, ok in verdicts if lab != label]
    rate = sum(others) / len(others)
    assert rate <= 0.05, f"{label}: false accepts {rate:.3f}"


def test_data_path_is_a_path() -> None:
    assert isinstance(DATA, Path)
