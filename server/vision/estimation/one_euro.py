"""The One Euro filter on a person's landmarks, as mediapipe smooths BlazePose's.

Casiez, Roussel and Vogel, "1 Euro Filter" (CHI 2012): a low-pass filter whose cutoff rises
with the (smoothed) speed, so a held pose stops flickering while a fast move is followed
with little lag. mediapipe's pose_landmark_filtering graph uses it with ``min_cutoff`` 0.05 Hz,
``beta`` 80 and ``derivate_cutoff`` 1 Hz, the speed measured in person sizes per second (its
``value_scale`` is 1 / the landmarks' box size): the same defaults here, so the filter
behaves alike for a small child far away and an adult close by.

Vectorised over every coordinate of the person (the published ``OneEuroFilter`` package
filters one scalar per object; 33 x 2 of them per frame per person would cost more than the
filter's arithmetic). Confidences are not filtered.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

MIN_CUTOFF_HZ = 0.05
BETA = 80.0
DERIVATE_CUTOFF_HZ = 1.0


@dataclass(frozen=True, slots=True)
class OneEuroParams:
    """The filter's parameters.

    Attributes:
        min_cutoff: cutoff frequency (Hz) at rest; lower is smoother when still.
        beta: how much the cutoff rises with speed (per person size per second); higher
            lags less on fast moves.
        derivate_cutoff: cutoff (Hz) of the speed estimate itself.
    """

    min_cutoff: float = MIN_CUTOFF_HZ
    beta: float = BETA
    derivate_cutoff: float = DERIVATE_CUTOFF_HZ


def _alpha(cutoff: NDArray[np.float64] | float, dt: float) -> NDArray[np.float64]:
    tau = 1.0 / (2.0 * math.pi * np.asarray(cutoff, np.float64))
    return np.asarray(1.0 / (1.0 + tau / dt), np.float64)


class OneEuroFilter:
    """Filters an (N, D) array of coordinates over time; one instance per tracked person."""

    def __init__(self, params: OneEuroParams | None = None) -> None:
        self.params = params or OneEuroParams()
        self._x: NDArray[np.float64] | None = None
        self._dx: NDArray[np.float64] | None = None
        self._t = 0.0

    def reset(self) -> None:
        """Forget the history: the next value passes unfiltered (a track was lost)."""
        self._x = None
        self._dx = None

    def __call__(self, t: float, x: NDArray[np.floating], scale: float) -> NDArray[np.float32]:
        """The filtered coordinates at time ``t``.

        Args:
            t: seconds (any monotonic clock).
            x: coordinates, pixels; a new shape resets the filter.
            scale: the person's size in the same unit (pixels), which makes the speed
                relative; under 1 it is taken as 1.

        Returns:
            The filtered coordinates, same shape, float32.
        """
        value = np.asarray(x, np.float64)
        dt = t - self._t
        if self._x is None or self._x.shape != value.shape or not dt > 0:
            if self._x is None or self._x.shape != value.shape:
                self._x = value.copy()
                self._dx = np.zeros_like(value)
                self._t = t
            return self._x.astype(np.float32)
        assert self._dx is not None
        p = self.params
        speed = (value - self._x) / dt / max(scale, 1.0)
        a_d = _alpha(p.derivate_cutoff, dt)
        self._dx = self._dx + a_d * (speed - self._dx)
        cutoff = p.min_cutoff + p.beta * np.abs(self._dx)
        a = _alpha(cutoff, dt)
        self._x = self._x + a * (value - self._x)
        self._t = t
        return self._x.astype(np.float32)
