"""Rolling hands over time: fires on the moulinet, not on drumming, clapping, waving, etc."""

from __future__ import annotations

import threading
from collections.abc import Callable

import numpy as np
import pytest

from server.vision.recognition.classifier import load_classifier
from server.vision.recognition.movement import RollingHandsRecogniser
from server.vision.recognition.recogniser import Recogniser
from server.vision.skeleton import Skeleton
from server.vision.synthetic.body import ViewRange
from server.vision.synthetic.clips import Sequence
from server.vision.synthetic.sequences import (
    clap,
    drum,
    fidget,
    generate_sequences,
    rolling_hands,
    still,
    walk,
    wave,
)
from tests.snapshots import snapshot

Maker = Callable[[np.random.Generator, float], Sequence]


def _fired(frames: list[tuple[float, Skeleton | None]]) -> bool:
    rec = RollingHandsRecogniser()
    end = frames[-1][0]
    return any(rec.update(t, sk) >= 0.5 and t >= end - 1.0 for t, sk in frames)


def _rate(make: Maker, n: int, seed: int) -> float:
    rng = np.random.default_rng(seed)
    return float(np.mean([_fired(make(rng, 3.0).frames) for _ in range(n)]))


# Measured on 300 clips each: 82-97 % (scripts/movement_rates.py); the bound leaves room.
@pytest.mark.parametrize(
    "make",
    [
        pytest.param(lambda r, d: rolling_hands(r, d), id="any"),
        pytest.param(lambda r, d: rolling_hands(r, d, period_s=(1.0, 1.6)), id="slow"),
        pytest.param(lambda r, d: rolling_hands(r, d, period_s=(0.35, 0.5)), id="fast"),
        pytest.param(lambda r, d: rolling_hands(r, d, radius=(0.025, 0.04)), id="small-loops"),
        pytest.param(lambda r, d: rolling_hands(r, d, plane_turn_deg=(0, 30)), id="facing"),
        pytest.param(lambda r, d: rolling_hands(r, d, plane_turn_deg=(50, 70)), id="turned"),
        pytest.param(
            lambda r, d: rolling_hands(r, d, ViewRange(yaw_sd_deg=30.0, max_yaw_deg=40.0)),
            id="body-turned",
        ),
        pytest.param(
            lambda r, d: rolling_hands(r, d, ViewRange(distance_m=(2.5, 3.5))), id="far-away"
        ),
        pytest.param(lambda r, d: rolling_hands(r, d, child_fraction=1.0), id="children"),
        pytest.param(lambda r, d: rolling_hands(r, d, child_fraction=0.0), id="adults"),
    ],
)
def test_fires_on_rolling_hands(make: Maker) -> None:
    assert _rate(make, 20, 11) >= 0.75


@pytest.mark.parametrize(
    "make",
    [
        pytest.param(drum, id="drumming"),
        pytest.param(clap, id="clapping"),
        pytest.param(wave, id="waving"),
        pytest.param(fidget, id="fidgeting"),
        pytest.param(still, id="still"),
        pytest.param(lambda r, d: walk(r, d, past=True), id="walking-past"),
        pytest.param(lambda r, d: walk(r, d, past=False), id="walking-toward"),
    ],
)
def test_does_not_fire_on_other_movements(make: Maker) -> None:
    assert _rate(make, 30, 12) == 0.0


def test_drumming_as_fast_and_wide_as_rolling_still_does_not_count() -> None:
    # Drumming satisfies the old rule (anti-phase vertical wrist oscillation at 0.6-3 Hz):
    # what tells them apart is that the wrists go back and forth along a line.
    rng = np.random.default_rng(15)
    for _ in range(20):
        seq = drum(rng, 3.0)
        rec = RollingHandsRecogniser()
        for t, sk in seq.frames:
            assert rec.update(t, sk) < 0.5
        if rec.last_details:
            assert rec.last_details["roundness_ratio"] < 0.2


def test_still_fires_with_a_third_of_the_frames_lost() -> None:
    rng = np.random.default_rng(16)
    hits = 0
    for _ in range(12):
        seq = rolling_hands(rng, 3.0, plane_turn_deg=(0, 45))
        lost = rng.random(len(seq.frames)) < 0.33
        frames = [(t, None if gone else sk) for (t, sk), gone in zip(seq.frames, lost, strict=True)]
        hits += _fired(frames)
    assert hits >= 9


def test_a_short_burst_and_nobody_in_view_score_zero() -> None:
    rec = RollingHandsRecogniser()
    seq = generate_sequences(13, 1, 0)[0]
    assert rec.update(seq.frames[0][0], seq.frames[0][1]) == 0.0
    rec.reset()
    assert all(rec.update(i / 10, None) == 0.0 for i in range(30))


def _final_score(frames: list[tuple[float, Skeleton | None]]) -> float:
    rec = RollingHandsRecogniser()
    return [rec.update(t, sk) for t, sk in frames][-1]


def _rolling_then_still() -> tuple[list[tuple[float, Skeleton | None]], float]:
    """A clip that fires, then a still pose right after it (times continue)."""
    rng = np.random.default_rng(17)
    clips = (rolling_hands(rng, 3.0, plane_turn_deg=(0, 20)) for _ in range(10))
    seq = next(s for s in clips if _final_score(s.frames) >= 0.5)
    end = seq.frames[-1][0]
    after = [(end + 0.05 + t, sk) for t, sk in still(rng, 1.0).frames]
    return seq.frames + after, end


def test_reset_clears_the_window_between_lines() -> None:
    frames, end = _rolling_then_still()
    kept, cleared = RollingHandsRecogniser(), RollingHandsRecogniser()
    scores = [(kept.update(t, sk), cleared.update(t, sk)) for t, sk in frames if t <= end]
    assert scores[-1][0] >= 0.5  # the moulinet of the line that just ended
    cleared.reset()  # the next line's response window opens
    after = [(t, sk) for t, sk in frames if t > end]
    # Without the reset the last line's rolling would still count in the next window.
    assert kept.update(*after[0]) >= 0.5
    assert all(cleared.update(t, sk) == 0.0 for t, sk in after)


def test_reset_from_another_thread_while_frames_arrive() -> None:
    rec = RollingHandsRecogniser()
    seq = rolling_hands(np.random.default_rng(18), 3.0)
    stop = threading.Event()

    def feed() -> None:
        while not stop.is_set():
            for t, sk in seq.frames:
                rec.update(t, sk)

    thread = threading.Thread(target=feed)
    thread.start()
    try:
        for _ in range(200):
            rec.reset()
    finally:
        stop.set()
        thread.join()
    rec.reset()
    assert rec.update(0.0, seq.frames[0][1]) == 0.0


def test_recogniser_labels_the_moulinet_and_its_reset_clears_it() -> None:
    rec = Recogniser(load_classifier("mains-en-lair"))
    assert "rolling_hands" in rec.pose_ids
    rng = np.random.default_rng(14)
    labels = []
    for _ in range(4):
        rec.reset()
        out = [rec.update(t, sk) for t, sk in rolling_hands(rng, 3.0).frames]
        labels.append(out[-1].label)
        assert "rolling_hands" in out[-1].scores
    assert labels.count("rolling_hands") >= 3
    rec.reset()
    assert rec.update(0.0, None).label == "none"
    assert rec.update(0.1, None).scores["rolling_hands"] == 0.0


def test_a_response_window_opening_clears_the_movement_window() -> None:
    rec = Recogniser(load_classifier("mains-en-lair"))
    frames, end = _rolling_then_still()
    rolling = [(t, sk) for t, sk in frames if t <= end]
    state = {"session_id": "s1", "line_index": 6, "trial_count": 3, "phase": "demonstrate"}
    rec.follow_state(snapshot(**state))
    out = [rec.update(t, sk) for t, sk in rolling]
    assert out[-1].scores["rolling_hands"] >= 0.5
    rec.follow_state(snapshot(**{**state, "phase": "respond"}))  # the window opens: start afresh
    assert rec.update(end + 0.05, rolling[-1][1]).scores["rolling_hands"] == 0.0
    # Within the same window other state payloads (an alert, a pause shown) keep it.
    again = [(end + 0.1 + t, sk) for t, sk in rolling]
    mid = len(again) // 2
    out = [rec.update(t, sk) for t, sk in again[:mid]]
    rec.follow_state(snapshot(**{**state, "phase": "respond", "alert": None}))
    out += [rec.update(t, sk) for t, sk in again[mid:]]
    assert out[-1].scores["rolling_hands"] >= 0.5
    # The next line's window (or a repeat, another trial) clears it again.
    rec.follow_state(snapshot(**{**state, "line_index": 7, "phase": "respond"}))
    assert rec.update(again[-1][0] + 0.05, None).scores["rolling_hands"] == 0.0
