"""Temporal recognisers for movements, starting with the rhyme's *moulinet* (rolling hands).

A movement cannot be told from one frame: a recogniser keeps a sliding window of frames
and scores it in [0, 1]. New movements implement :class:`MovementRecogniser`.

Rolling hands: the forearms roll around each other in front of the chest, so in the
image the two wrists circle (or bob up and down) in anti-phase around their midpoint. Over
the window, in the body frame of :func:`server.vision.features.to_body_frame` (neck origin,
shoulder-width units, shoulder line level), the recogniser asks that

1. both wrists are seen, in front of the chest and near each other, on most frames, with
   the body roughly facing the camera (walking past fails here);
2. the vertical offset between the wrists oscillates with a real amplitude (still poses
   and clapping fail here);
3. most of that oscillation lies in the 0.6-3 Hz band and spans at least one cycle
   (slow drifting and jitter fail here);
4. both wrists move, in anti-phase (waving one hand fails here).
"""

from __future__ import annotations

import logging
from collections import deque
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from server.vision.features import to_body_frame
from server.vision.skeleton import Joint, Skeleton

logger = logging.getLogger(__name__)

ROLLING_HANDS = "rolling_hands"


class MovementRecogniser(Protocol):
    """Scores one movement over a sliding window of frames."""

    pose_id: str

    def update(self, t: float, sk: Skeleton | None) -> float:
        """Add the frame at time ``t`` (seconds; None when nobody was seen); return the score."""
        ...

    def reset(self) -> None:
        """Forget every frame (e.g. at the start of a new line of the rhyme)."""
        ...


@dataclass(frozen=True)
class RollingHandsConfig:
    """Thresholds of :class:`RollingHandsRecogniser` (lengths in shoulder widths).

    Attributes:
        window_s: length of the sliding window.
        min_coverage: share of the window's frames that must show both wrists in place.
        min_frames: fewest usable frames in the window.
        max_wrist_gap: widest horizontal gap between the wrists.
        max_wrist_height_gap: largest vertical gap between the wrists (one hand down at
            the side while the other moves is not rolling).
        max_wrist_x: farthest a wrist may be from the body's midline.
        wrist_y_range: from how far above to how far below the neck a wrist may be.
        min_frontal_ratio: least shoulder width over neck-to-nose distance (turned sideways
            bodies, e.g. walking past, have overlapping shoulders).
        amplitude: (zero, full) score ramp of the wrists' vertical offset amplitude.
        band_hz: frequencies that count as rolling.
        band_power: (zero, full) ramp of the share of oscillation power in the band.
        balance: (zero, full) ramp of the smaller wrist's motion over the larger's.
        anti_phase: (zero, full) ramp of minus the correlation of the wrists' heights.
        cycles: (zero, full) ramp of the number of oscillation cycles in the window.
        resample_hz: the window is resampled at this rate before analysis.
    """

    window_s: float = 2.0
    min_coverage: float = 0.7
    min_frames: int = 8
    max_wrist_gap: float = 1.1
    max_wrist_height_gap: float = 1.0
    max_wrist_x: float = 1.0
    wrist_y_range: tuple[float, float] = (-0.4, 1.6)
    min_frontal_ratio: float = 0.9
    amplitude: tuple[float, float] = (0.08, 0.18)
    band_hz: tuple[float, float] = (0.6, 3.0)
    band_power: tuple[float, float] = (0.35, 0.6)
    balance: tuple[float, float] = (0.45, 0.65)
    anti_phase: tuple[float, float] = (0.3, 0.6)
    cycles: tuple[float, float] = (0.7, 1.2)
    resample_hz: float = 20.0


def _ramp(value: float, bounds: tuple[float, float]) -> float:
    lo, hi = bounds
    return float(np.clip((value - lo) / (hi - lo), 0.0, 1.0))


class RollingHandsRecogniser:
    """The *moulinet*: forearms rolling around each other in front of the chest."""

    pose_id: str = ROLLING_HANDS

    def __init__(self, config: RollingHandsConfig | None = None) -> None:
        """Args:
        config: thresholds; the defaults fit children and adults at 10-30 fps.
        """
        self.config = config or RollingHandsConfig()
        # (t, wrists as [rx, ry, lx, ly] or None when the frame is unusable)
        self._frames: deque[tuple[float, NDArray[np.float64] | None]] = deque()
        self.last_details: dict[str, float] = {}

    def reset(self) -> None:
        """Forget every frame."""
        self._frames.clear()
        self.last_details = {}

    def update(self, t: float, sk: Skeleton | None) -> float:
        """Add a frame and return the rolling score of the window ending at ``t``."""
        if self._frames and t < self._frames[-1][0]:
            logger.debug("time went back from %s to %s: window reset", self._frames[-1][0], t)
            self.reset()
        self._frames.append((t, self._wrists(sk)))
        while self._frames and self._frames[0][0] < t - self.config.window_s:
            self._frames.popleft()
        return self._score(t)

    def _wrists(self, sk: Skeleton | None) -> NDArray[np.float64] | None:
        """Both wrists in the body frame, or None when the frame cannot show rolling."""
        cfg = self.config
        if sk is None:
            return None
        rs, ls, nose, neck = (
            sk.point(Joint.RIGHT_SHOULDER),
            sk.point(Joint.LEFT_SHOULDER),
            sk.point(Joint.NOSE),
            sk.point(Joint.NECK),
        )
        if rs is None or ls is None:
            return None
        if nose is not None and neck is not None:
            head = float(np.hypot(nose[0] - neck[0], nose[1] - neck[1]))
            width = float(np.hypot(ls[0] - rs[0], ls[1] - rs[1]))
            if head > 0 and width / head < cfg.min_frontal_ratio:
                return None
        pts = to_body_frame(sk, (Joint.RIGHT_WRIST, Joint.LEFT_WRIST))
        if pts is None or np.isnan(pts).any():
            return None
        (rx, ry), (lx, ly) = pts
        lo, hi = cfg.wrist_y_range
        if abs(rx - lx) > cfg.max_wrist_gap or max(abs(rx), abs(lx)) > cfg.max_wrist_x:
            return None
        if abs(ry - ly) > cfg.max_wrist_height_gap:
            return None
        if not (lo <= ry <= hi and lo <= ly <= hi):
            return None
        return np.array([rx, ry, lx, ly])

    def _score(self, now: float) -> float:
        cfg = self.config
        self.last_details = {}
        good = [(t, w) for t, w in self._frames if w is not None]
        if len(good) < cfg.min_frames or len(good) < cfg.min_coverage * len(self._frames):
            return 0.0
        t0, t1 = good[0][0], good[-1][0]
        if t1 - t0 < cfg.min_coverage * cfg.window_s or now - t1 > 0.3 * cfg.window_s:
            return 0.0
        ts = np.array([t for t, _ in good])
        ws = np.stack([w for _, w in good])
        grid = np.arange(t0, t1, 1.0 / cfg.resample_hz)
        if grid.size < 8:
            return 0.0
        series = np.stack([np.interp(grid, ts, ws[:, i]) for i in range(4)], axis=1)
        ry, ly = series[:, 1] - series[:, 1].mean(), series[:, 3] - series[:, 3].mean()
        rel = ry - ly
        amplitude = float(np.sqrt(2.0) * rel.std())
        spectrum = np.abs(np.fft.rfft(rel * np.hanning(rel.size), n=4 * rel.size)) ** 2
        freqs = np.fft.rfftfreq(4 * rel.size, d=1.0 / cfg.resample_hz)
        total = float(spectrum[1:].sum())
        in_band = (freqs >= cfg.band_hz[0]) & (freqs <= cfg.band_hz[1])
        band = float(spectrum[in_band].sum()) / total if total > 0 else 0.0
        cycles = _cycles(rel)
        sr, sl = float(ry.std()), float(ly.std())
        balance = min(sr, sl) / max(sr, sl) if max(sr, sl) > 0 else 0.0
        corr = (
            float(np.dot(ry, ly) / (np.linalg.norm(ry) * np.linalg.norm(ly)))
            if sr > 0 and sl > 0
            else 0.0
        )
        parts = {
            "amplitude": _ramp(amplitude, cfg.amplitude),
            "band": _ramp(band, cfg.band_power),
            "cycles": _ramp(cycles, cfg.cycles),
            "balance": _ramp(balance, cfg.balance),
            "anti_phase": _ramp(-corr, cfg.anti_phase),
        }
        score = float(np.prod(list(parts.values())))
        self.last_details = {
            **parts,
            "amplitude_sw": amplitude,
            "band_share": band,
            "n_cycles": cycles,
            "balance_ratio": balance,
            "correlation": corr,
        }
        return score


def _cycles(signal: NDArray[np.float64]) -> float:
    """Oscillation cycles in a centred signal: half the crossings between +/- a third of its peak."""
    peak = float(np.abs(signal).max())
    if peak <= 0:
        return 0.0
    level = peak / 3.0
    state, crossings = 0, 0
    for v in signal:
        s = 1 if v > level else (-1 if v < -level else 0)
        if s and s != state:
            crossings += state != 0
            state = s
    return crossings / 2.0
