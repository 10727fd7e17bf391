"""Temporal recognisers for movements, starting with the rhyme's *moulinet* (rolling hands).

A movement cannot be told from one frame: a recogniser keeps a sliding window of frames
and scores it in [0, 1]. New movements implement :class:`MovementRecogniser`.

Rolling hands (what counts): the forearms roll around each other in front of the chest, so
each wrist goes round a loop and the two go round each other, half a turn apart. Drumming
(wrists bobbing up and down in turn), clapping, waving, fidgeting and holding still do not
count, however fast. Over the window, in the body frame of
:func:`server.vision.recognition.features.to_body_frame` (neck origin, shoulder-width units, shoulder
line level), the recogniser asks that

1. both wrists are seen, in front of the chest and near each other, on most frames, with
   the body roughly facing the camera (walking past fails here);
2. the wrists' motion has one clear rhythm in the 0.5-3 Hz band and spans at least one
   cycle (slow drifting and jitter fail here);
3. at that rhythm each wrist traces a loop, not a line: the trajectory's ellipse (from its
   rotary components, see :func:`_ellipse`) is open, its minor axis a real share of its
   major one, both wrists turning the same way (drumming and clapping fail here: their
   wrists go back and forth along a line, whatever its direction);
4. both wrists move as much as each other, half a turn apart (waving one hand, or both
   hands circling together, fail here).

The loop is measured in the image, so a loop seen edge-on (its plane pointing at the
camera, e.g. forearms rolling in a sagittal plane seen from straight in front) looks like
drumming and is not counted; foreshortened loops are counted down to a minor axis about
a fifth of the major one, i.e. a loop plane turned up to about 75 degrees from the camera.
The fitting works on the frames' own times, so dropped frames and a changing frame rate
only thin the data.
"""

from __future__ import annotations

import logging
import threading
from collections import deque
from dataclasses import dataclass
from typing import ClassVar, Protocol

import numpy as np
from numpy.typing import NDArray

from server.library.shipped import movement_pose_id
from server.vision.recognition.features import to_body_frame
from server.vision.skeleton import Joint, Skeleton

logger = logging.getLogger(__name__)


class MovementRecogniser(Protocol):
    """Scores one movement over a sliding window of frames."""

    # The name the movement's pose entry gives as its generator (rhymes/poses.yaml).
    generator: ClassVar[str]
    pose_id: str
    last_details: dict[str, float]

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
        search_hz: the frequencies searched for the rhythm (wider than the band, so that a
            slower or faster motion is found as such and refused).
        band_hz: the rhythms that count as rolling.
        periodicity: (zero, full) ramp of the share of the wrists' motion the rhythm explains.
        cycles: (zero, full) ramp of the number of cycles in the window.
        amplitude: (zero, full) ramp of the smaller wrist's loop semi-major axis.
        roundness: (zero, full) ramp of the smaller wrist's minor over major axis, signed
            by the common turning direction (a line is 0, a circle 1).
        minor: (zero, full) ramp of the smaller wrist's semi-minor axis.
        significance: (zero, full) ramp of that semi-minor axis over its standard error
            (from the jitter left after the fit and the number of frames): a line seen
            through jitter at a low frame rate opens into a loop by chance.
        balance: (zero, full) ramp of the smaller wrist's loop over the larger's.
        opposition: (zero, full) ramp of minus the cosine of the phase between the wrists
            on their loops (1: half a turn apart, going round each other).
    """

    window_s: float = 2.0
    min_coverage: float = 0.6
    min_frames: int = 12
    max_wrist_gap: float = 1.6
    max_wrist_height_gap: float = 1.2
    max_wrist_x: float = 1.3
    wrist_y_range: tuple[float, float] = (-0.5, 2.0)
    min_frontal_ratio: float = 0.9
    search_hz: tuple[float, float, float] = (0.25, 5.0, 0.05)
    band_hz: tuple[float, float] = (0.5, 3.0)
    periodicity: tuple[float, float] = (0.3, 0.5)
    cycles: tuple[float, float] = (0.9, 1.2)
    amplitude: tuple[float, float] = (0.04, 0.08)
    roundness: tuple[float, float] = (0.12, 0.22)
    minor: tuple[float, float] = (0.01, 0.02)
    significance: tuple[float, float] = (2.5, 4.0)
    balance: tuple[float, float] = (0.35, 0.55)
    opposition: tuple[float, float] = (0.2, 0.6)


def _ramp(value: float, bounds: tuple[float, float]) -> float:
    lo, hi = bounds
    return float(np.clip((value - lo) / (hi - lo), 0.0, 1.0))


class RollingHandsRecogniser:
    """The *moulinet*: forearms rolling around each other in front of the chest.

    :meth:`update` runs on the camera thread; :meth:`reset` may be called from any thread
    (the game clears the window when a line's response window opens).
    """

    # The name its pose entry gives as its generator (rhymes/poses.yaml): the pose it answers
    # is that entry's, whatever the library calls it.
    generator: ClassVar[str] = "rolling_hands"

    def __init__(self, config: RollingHandsConfig | None = None) -> None:
        """Args:
        config: thresholds; the defaults fit children and adults at 10-30 fps.
        """
        self.pose_id = movement_pose_id(self.generator)
        self.config = config or RollingHandsConfig()
        # (t, wrists as [rx, ry, lx, ly] or None when the frame is unusable)
        self._frames: deque[tuple[float, NDArray[np.float64] | None]] = deque()
        self._lock = threading.Lock()
        self.last_details: dict[str, float] = {}

    def reset(self) -> None:
        """Forget every frame: the next score only sees frames given after this call."""
        with self._lock:
            self._frames.clear()
            self.last_details = {}

    def update(self, t: float, sk: Skeleton | None) -> float:
        """Add a frame and return the rolling score of the window ending at ``t``."""
        wrists = self._wrists(sk)
        with self._lock:
            if self._frames and t < self._frames[-1][0]:
                logger.debug("time went back from %s to %s: window reset", self._frames[-1][0], t)
                self._frames.clear()
            self._frames.append((t, wrists))
            while self._frames and self._frames[0][0] < t - self.config.window_s:
                self._frames.popleft()
            frames = list(self._frames)
        score, details = self._score(t, frames)
        self.last_details = details
        return score

    def _wrists(self, sk: Skeleton | None) -> NDArray[np.float64] | None:
        """Both wrists in the body frame, or None when the frame cannot show rolling."""
        cfg = self.config
        if sk is None:
            return None
        rs, ls, nose, neck = sk.points(
            Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER, Joint.NOSE, Joint.NECK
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

    def _score(
        self, now: float, frames: list[tuple[float, NDArray[np.float64] | None]]
    ) -> tuple[float, dict[str, float]]:
        cfg = self.config
        good = [(t, w) for t, w in frames if w is not None]
        if len(good) < cfg.min_frames or len(good) < cfg.min_coverage * len(frames):
            return 0.0, {}
        t0, t1 = good[0][0], good[-1][0]
        if t1 - t0 < cfg.min_coverage * cfg.window_s or now - t1 > 0.3 * cfg.window_s:
            return 0.0, {}
        ts = np.array([t for t, _ in good])
        ws = np.stack([w for _, w in good])
        freq, coeffs, explained, sigma = _rhythm(ts, ws, np.arange(*cfg.search_hz))
        right = _ellipse(coeffs[0], coeffs[1])
        left = _ellipse(coeffs[2], coeffs[3])
        # The turning direction both wrists share (the sign of their summed minor axes).
        turn = 1.0 if right.minor + left.minor >= 0 else -1.0
        small = min(right.major, left.major)
        roundness = min(turn * right.minor / right.major, turn * left.minor / left.major)
        minor = min(turn * right.minor, turn * left.minor)
        # Least squares: each cos/sin amplitude has a standard error of sigma sqrt(2 / n).
        minor_se = sigma * float(np.sqrt(2.0 / len(good)))
        balance = small / max(right.major, left.major) if small > 0 else 0.0
        # Where each wrist is on its loop: the phase of its co-rotating component.
        pr, pl = (right.ccw, left.ccw) if turn > 0 else (right.cw, left.cw)
        opposition = -float(np.cos(np.angle(pr) - np.angle(pl))) if pr and pl else 0.0
        in_band = 1.0 if cfg.band_hz[0] <= freq <= cfg.band_hz[1] else 0.0
        parts = {
            "band": in_band,
            "periodicity": _ramp(explained, cfg.periodicity),
            "cycles": _ramp(freq * (t1 - t0), cfg.cycles),
            "amplitude": _ramp(small, cfg.amplitude),
            "roundness": _ramp(roundness, cfg.roundness) if small > 0 else 0.0,
            "minor": _ramp(minor, cfg.minor),
            "significance": _ramp(minor / minor_se, cfg.significance) if minor_se > 0 else 1.0,
            "balance": _ramp(balance, cfg.balance),
            "opposition": _ramp(opposition, cfg.opposition),
        }
        score = float(np.prod(list(parts.values())))
        details = {
            **parts,
            "freq_hz": freq,
            "explained_share": explained,
            "semi_major_sw": small,
            "roundness_ratio": roundness,
            "semi_minor_sw": minor,
            "semi_minor_se": minor_se,
            "balance_ratio": balance,
            "opposition_cos": opposition,
        }
        return score, details


@dataclass(frozen=True)
class _Loop:
    """The ellipse a 2D point traces at one frequency.

    Attributes:
        major: semi-major axis (>= 0).
        minor: semi-minor axis, positive when turning one way, negative the other.
        ccw: the rotary component turning with increasing angle (complex amplitude).
        cw: the component turning the other way.
    """

    major: float
    minor: float
    ccw: complex
    cw: complex


def _ellipse(px: complex, py: complex) -> _Loop:
    """The loop of x(t) = Re(px e^{iwt}), y(t) = Re(py e^{iwt}).

    As a complex path z = x + iy = c+ e^{iwt} + c- e^{-iwt} (rotary components, as in
    oceanography's rotary spectra): a circle has one component only, a line oscillation
    two of equal size; the semi-axes are |c+| + |c-| and |c+| - |c-|.
    """
    ccw = (px + 1j * py) / 2
    cw = (px.conjugate() + 1j * py.conjugate()) / 2
    return _Loop(abs(ccw) + abs(cw), abs(ccw) - abs(cw), ccw, cw)


def _rhythm(
    ts: NDArray[np.float64], series: NDArray[np.float64], freqs: NDArray[np.float64]
) -> tuple[float, NDArray[np.complex128], float, float]:
    """The frequency that best explains every series at once (least squares, on the
    samples' own times, each series' mean and linear drift removed first).

    Returns:
        the frequency, each series' complex amplitude ``a - ib`` at it (the series is
        ``a cos + b sin``), the share of the detrended variance it explains, and the
        standard deviation of what it leaves.
    """
    tc = ts - ts.mean()
    trend = np.stack([np.ones_like(tc), tc], axis=1)
    basis, _ = np.linalg.qr(trend)  # orthonormal constant + drift
    resid = series - basis @ (basis.T @ series)
    total = float((resid**2).sum())
    if total <= 0:
        return 0.0, np.zeros(series.shape[1], dtype=np.complex128), 0.0, 0.0
    arg = 2 * np.pi * freqs[:, None] * tc[None, :]
    cos, sin = np.cos(arg), np.sin(arg)
    # The sinusoids without their constant and drift parts, like the series.
    cos -= (cos @ basis) @ basis.T
    sin -= (sin @ basis) @ basis.T
    cc, ss, cs = (cos * cos).sum(1), (sin * sin).sum(1), (cos * sin).sum(1)
    cx, sx = cos @ resid, sin @ resid  # (F, series)
    det = cc * ss - cs * cs
    ok = det > 1e-9 * np.maximum(cc * ss, 1e-12)
    det = np.where(ok, det, 1.0)
    a = (ss[:, None] * cx - cs[:, None] * sx) / det[:, None]
    b = (cc[:, None] * sx - cs[:, None] * cx) / det[:, None]
    fitted = (a * cx + b * sx).sum(1)  # explained sum of squares, all series
    fitted = np.where(ok, fitted, 0.0)
    best = int(np.argmax(fitted))
    # Per sample and series: 4 parameters (mean, drift, cos, sin) fitted to each.
    dof = max(resid.size - 4 * series.shape[1], 1)
    sigma = float(np.sqrt(max(total - float(fitted[best]), 0.0) / dof))
    return float(freqs[best]), a[best] - 1j * b[best], float(fitted[best] / total), sigma
