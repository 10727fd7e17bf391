"""The One Euro filter: a held pose stops flickering, a fast move is still followed."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from server.vision.estimation.one_euro import OneEuroFilter

FPS = 30.0
SIZE = 300.0  # the person's size in pixels


def still_with_jitter(frames: int, sigma: float = 2.0) -> npt.NDArray[np.float64]:
    rng = np.random.default_rng(0)
    base = np.array([[320.0, 100.0], [300.0, 200.0], [340.0, 200.0]], dtype=np.float64)
    jitter: npt.NDArray[np.float64] = rng.normal(0.0, sigma, (frames, *base.shape))
    return base[None] + jitter


def test_a_held_pose_flickers_much_less() -> None:
    raw = still_with_jitter(90)
    flt = OneEuroFilter()
    out = np.stack([flt(i / FPS, x, SIZE) for i, x in enumerate(raw)])
    # After the first second, frame-to-frame motion of the smoothed points.
    raw_step = np.abs(np.diff(raw[30:], axis=0)).mean()
    out_step = np.abs(np.diff(out[30:], axis=0)).mean()
    assert out_step < raw_step / 3, (raw_step, out_step)


def test_a_fast_move_is_followed_with_little_lag() -> None:
    flt = OneEuroFilter()
    still = still_with_jitter(30)
    for i, x in enumerate(still):
        flt(i / FPS, x, SIZE)
    # A wrist raised by one person size in a third of a second (10 frames), then held.
    start = still[-1]
    out = None
    for k in range(1, 16):
        target = start + np.array([0.0, -SIZE]) * min(k / 10.0, 1.0)
        out = flt((30 + k) / FPS, target, SIZE)
    assert out is not None
    lag = np.abs(out - (start + np.array([0.0, -SIZE]))).max()
    assert lag < 0.05 * SIZE, lag


def test_reset_forgets_the_history() -> None:
    flt = OneEuroFilter()
    flt(0.0, np.zeros((2, 2)), SIZE)
    flt.reset()
    jumped = flt(0.1, np.full((2, 2), 500.0), SIZE)
    assert np.allclose(jumped, 500.0), "a person found again starts where they are"
