"""Measures the movement recognisers share, on one track of a window (NumPy arrays).

Each takes a track with NaN where the joint was not seen and leaves those frames out.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray


def swings(values: NDArray[np.float64], low: float, high: float) -> int:
    """How many times the track went from at or under ``low`` to at or over ``high``
    (a hysteresis count: jitter around one level counts nothing).

    Counting both directions is the caller's choice: ``swings(x, a, b)`` counts the
    rises, ``swings(-x, -b, -a)`` the falls.
    """
    count = 0
    armed = False
    for v in values[np.isfinite(values)]:
        if v <= low:
            armed = True
        elif v >= high and armed:
            count += 1
            armed = False
    return count


def reversals(values: NDArray[np.float64], amplitude: float) -> int:
    """How many times the track changed direction after moving at least ``amplitude`` the
    other way (a back-and-forth of that size counts 2: out and back)."""
    good = values[np.isfinite(values)]
    if len(good) < 2:
        return 0
    count = 0
    direction = 0  # 0 until the first move of ``amplitude``, then +1 rising, -1 falling
    hi = lo = float(good[0])
    for raw in good[1:]:
        v = float(raw)
        if direction >= 0:
            hi = max(hi, v)
        if direction <= 0:
            lo = min(lo, v)
        if direction >= 0 and hi - v >= amplitude:
            count += direction > 0
            direction, lo = -1, v
        elif direction <= 0 and v - lo >= amplitude:
            count += direction < 0
            direction, hi = 1, v
    return count


def spread(values: NDArray[np.float64], lo_pct: float = 10.0, hi_pct: float = 90.0) -> float:
    """The track's range between two percentiles (robust to a stray frame); NaN if empty."""
    good = values[np.isfinite(values)]
    if not len(good):
        return math.nan
    return float(np.percentile(good, hi_pct) - np.percentile(good, lo_pct))


def share(mask: NDArray[np.bool_]) -> float:
    """The share of frames where ``mask`` holds (0 for no frame)."""
    return float(mask.mean()) if len(mask) else 0.0


def correlation(a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    """Pearson correlation of two tracks on the frames where both were seen (0 when either
    is flat or too short)."""
    ok = np.isfinite(a) & np.isfinite(b)
    if ok.sum() < 3:
        return 0.0
    x, y = a[ok] - a[ok].mean(), b[ok] - b[ok].mean()
    den = float(np.sqrt((x * x).sum() * (y * y).sum()))
    return float((x * y).sum() / den) if den > 0 else 0.0
