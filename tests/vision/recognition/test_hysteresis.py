"""HoldTimer: a pose counts once held long enough with enough confidence."""

from __future__ import annotations

import pytest

from server.vision.recognition.hysteresis import HoldTimer


def _feed(timer: HoldTimer, frames: list[tuple[float, str, float]]) -> list[str | None]:
    return [timer.update(t, label, conf) for t, label, conf in frames]


def _hands_up(*times: float) -> list[tuple[float, str, float]]:
    """Frames of hands_up at 0.9 confidence, at each of ``times``."""
    return [(t, "hands_up", 0.9) for t in times]


def test_a_pose_counts_after_half_a_second_by_default() -> None:
    timer = HoldTimer()
    out = _feed(timer, [(i / 10, "hands_up", 0.9) for i in range(8)])
    assert out[:5] == [None] * 5  # 0.0 .. 0.4 s
    assert out[5:] == ["hands_up"] * 3  # from 0.5 s on


def test_the_hold_time_is_configurable() -> None:
    timer = HoldTimer(hold_s=1.0)
    out = _feed(timer, [(i / 10, "hands_up", 0.9) for i in range(12)])
    assert out.index("hands_up") == 10


def test_low_confidence_and_none_never_count() -> None:
    timer = HoldTimer(grace_s=0.0)
    assert _feed(timer, [(i / 10, "hands_up", 0.5) for i in range(10)]) == [None] * 10
    assert _feed(timer, [(1 + i / 10, "none", 1.0) for i in range(10)]) == [None] * 10


def test_a_different_pose_restarts_the_hold() -> None:
    timer = HoldTimer()
    frames = [(i / 10, "hands_up", 0.9) for i in range(4)] + [
        (0.4 + i / 10, "hands_on_head", 0.9) for i in range(7)
    ]
    out = _feed(timer, frames)
    assert "hands_up" not in out
    assert out[-1] == "hands_on_head" and out[-3] is None  # counted 0.5 s after the switch at 0.4 s


def test_one_dropped_frame_is_forgiven_but_a_long_gap_is_not() -> None:
    timer = HoldTimer(grace_s=0.15)
    frames = [*_hands_up(0.0, 0.1), (0.2, "none", 0.9), *_hands_up(0.3, 0.4, 0.5)]
    assert _feed(timer, frames)[-1] == "hands_up"
    strict = HoldTimer(grace_s=0.0)
    assert _feed(strict, frames)[-1] is None
    gap = HoldTimer(grace_s=0.15)
    frames = [*_hands_up(0.0, 0.1), (0.2, "none", 0.0), (0.3, "none", 0.0), *_hands_up(0.4, 0.6)]
    assert _feed(gap, frames)[-1] is None


def test_progress_and_reset() -> None:
    timer = HoldTimer(hold_s=1.0)
    timer.update(0.0, "hands_up", 0.9)
    timer.update(0.5, "hands_up", 0.9)
    assert timer.progress(0.5) == pytest.approx(0.5)
    timer.reset()
    assert timer.candidate is None and timer.progress(0.6) == 0.0


def test_bad_settings_are_refused() -> None:
    with pytest.raises(ValueError):
        HoldTimer(hold_s=-1.0)
    with pytest.raises(ValueError):
        HoldTimer(threshold=1.5)


def test_a_slow_frame_rate_is_not_a_dropout() -> None:
    timer = HoldTimer()  # the study ran at about one frame per second
    assert _feed(timer, [(0.0, "hands_up", 0.9), (1.0, "hands_up", 0.9)]) == [None, "hands_up"]
