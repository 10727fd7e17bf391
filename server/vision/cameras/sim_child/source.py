"""The simulated child: imitates the current line after a random delay, sometimes wrongly,
sometimes not at all, sometimes walking out of view; for demos and tests without a person.

It produces skeletons directly (no images) from the synthetic body generator
(server/vision/synthetic): one posture is drawn per pose the child takes, brought to the
same place and size in the image (the generator draws a new person and camera each time),
then jittered a little on every frame, so the child looks like one steady person. Rolling
hands, a movement the static generator does not make, is drawn here: the wrists circle in
anti-phase in front of the chest.

Every other movement of the library (wave, clap, jump...) is a take of its clip generator
(server/vision/synthetic/moves/), drawn when the child decides to make it: the child's
own way of making it (tempo, amplitude, hand), starting from standing still when its delay
is over and going on at its own pace while it keeps at it. The take is brought to the
child's place and size in the image by one scaling for the whole take (so a jump still
rises), smaller where the movement needs the room (the legs of a jump or a march, arms
over the head), and shown as the estimator gave it (its noise, a joint lost now and then;
a frame it lost entirely shows the one before, as the child is still there).
"""

from __future__ import annotations

import bisect
import dataclasses
import logging
import math
import threading
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from server.library.shipped import movement_pose_id, shipped_poses
from server.snapshot import Snapshot
from server.vision.cameras.base import Pacer, SkeletonSource
from server.vision.recognition.movement import RollingHandsRecogniser
from server.vision.skeleton import Joint, Skeleton
from server.vision.synthetic import class_rng
from server.vision.synthetic.body import ViewRange
from server.vision.synthetic.generators import POSE_SPECS
from server.vision.synthetic.moves import MOVE_GENERATORS
from server.vision.synthetic.poses import NEGATIVE_SPECS
from server.vision.synthetic.sampling import sample_pose

logger = logging.getLogger(__name__)

NEUTRAL = "none"
ROLLING = movement_pose_id(RollingHandsRecogniser.generator)  # the movement drawn here
NECK_PX = (320.0, 190.0)
SHOULDER_PX = 120.0
TYPICAL_OF = 9
# A child standing upright, facing the robot from about 1.5-2 m.
VIEW = ViewRange(
    yaw_sd_deg=5.0, max_yaw_deg=12.0, roll_sd_deg=1.0, distance_m=(1.5, 2.2), lean_share=0.0
)
# The movements' takes: the same child, seen by a level camera.
MOVE_VIEW = dataclasses.replace(VIEW, pitch_deg=(-5.0, 5.0))
IMAGE_SIZE = (640, 480)
MARGIN_PX = 10.0
# Each movement the clip generators of moves.py draw, by its pose id, with its generator.
MOVES: dict[str, str] = {
    p.id: p.generator
    for p in shipped_poses().values()
    if p.kind == "movement" and p.generator in MOVE_GENERATORS
}


@dataclass(frozen=True)
class _Take:
    """A movement as the child makes it: skeletons from the take's start (seconds)."""

    times: tuple[float, ...]
    frames: tuple[Skeleton, ...]

    def at(self, tau: float) -> Skeleton:
        """The frame shown ``tau`` seconds into the take (the last one after its end)."""
        i = bisect.bisect_right(self.times, tau) - 1
        return self.frames[max(0, i)]

    @property
    def length(self) -> float:
        return self.times[-1]


@dataclass(frozen=True)
class SimChildConfig:
    """How the simulated child behaves at each opportunity (one response window).

    Attributes:
        seed: random seed: the same seed and the same game give the same child.
        p_correct: chance of doing the target pose at the first, independent try.
        prompt_boost: added to ``p_correct`` per prompt rung (prompts help).
        p_wrong: chance of doing another pose instead.
        p_leave: chance of walking out of view for a while.
        delay_s: range of the delay before responding.
        hold_s: range of how long a pose is kept.
        away_s: range of how long the child stays out of view.
    """

    seed: int = 0
    p_correct: float = 0.6
    prompt_boost: float = 0.15
    p_wrong: float = 0.15
    p_leave: float = 0.05
    delay_s: tuple[float, float] = (0.8, 3.5)
    hold_s: tuple[float, float] = (2.0, 4.0)
    away_s: tuple[float, float] = (3.0, 9.0)


@dataclass(frozen=True)
class _Plan:
    pose: str | None  # None: out of view
    start: float
    end: float
    take: _Take | None = None  # a movement of moves.py: how the child makes it


class SimChild:
    """Decides what to do at each opportunity and draws the matching skeleton."""

    def __init__(self, config: SimChildConfig | None = None) -> None:
        self.config = config or SimChildConfig()
        self._rng = np.random.default_rng(self.config.seed)
        self._lock = threading.Lock()
        self._plan: _Plan | None = None
        self._postures: dict[str, Skeleton] = {}
        self._last_key: tuple[Any, ...] | None = None
        self.target: str | None = None

    def follow_state(self, state: Snapshot) -> None:
        """Follow the game's ``state`` payload: a new response window is a new opportunity."""
        responding = state.phase == "respond" and state.status == "running"
        key = (state.session_id, state.line_index, state.prompt_level) if responding else None
        if key == self._last_key:
            return
        self._last_key = key
        pose_id = state.line.pose_id if responding and state.line is not None else None
        self.set_target(pose_id, int(state.prompt_level or 0))

    def set_target(self, pose_id: str | None, rung: int = 0, now: float | None = None) -> None:
        """A new opportunity to imitate ``pose_id`` (None: no window open, stand still).

        Args:
            pose_id: the pose the robot asks for.
            rung: the prompt rung (0 independent); prompts make success likelier.
            now: the time (``time.monotonic`` by default).
        """
        t = time.monotonic() if now is None else now
        cfg = self.config
        with self._lock:
            self.target = pose_id
            if pose_id is None:
                plan = self._plan
                if plan is not None and plan.pose is None and plan.end > t:
                    return  # still away: walking back takes its time
                self._plan = None
                return
            roll = float(self._rng.random())
            delay = float(self._rng.uniform(*cfg.delay_s))
            p_correct = min(1.0, cfg.p_correct + rung * cfg.prompt_boost)
            if roll < cfg.p_leave:
                self._plan = _Plan(
                    None, t + delay, t + delay + float(self._rng.uniform(*cfg.away_s))
                )
            elif roll < cfg.p_leave + p_correct:
                hold = float(self._rng.uniform(*cfg.hold_s))
                self._plan = self._doing(pose_id, t + delay, hold)
            elif roll < cfg.p_leave + p_correct + cfg.p_wrong:
                others = [p for p in (*POSE_SPECS, ROLLING, *MOVES) if p != pose_id]
                other = others[int(self._rng.integers(len(others)))]
                hold = float(self._rng.uniform(*cfg.hold_s))
                self._plan = self._doing(other, t + delay, hold)
            else:
                self._plan = None
            logger.debug("sim child, target %s rung %s: %s", pose_id, rung, self._plan)

    def _doing(self, pose: str, start: float, hold: float) -> _Plan:
        """The plan of making ``pose`` from ``start`` for about ``hold`` seconds: a movement
        of moves.py is drawn now, as this child makes it, and goes on as long as its take
        (a movement needing more repetitions than fit in ``hold`` takes longer)."""
        if pose not in MOVES:
            return _Plan(pose, start, start + hold)
        seed = int(self._rng.integers(2**32))
        take = _draw_take(MOVES[pose], np.random.default_rng([self.config.seed, seed]), hold)
        return _Plan(pose, start, start + max(hold, take.length), take)

    def skeleton_at(self, t: float) -> Skeleton | None:
        """What the camera sees at ``t``: the child's skeleton, or None when out of view."""
        with self._lock:
            plan = self._plan
            pose = NEUTRAL
            if plan is not None and plan.start <= t < plan.end:
                if plan.pose is None:
                    return None
                if plan.take is not None:
                    return plan.take.at(t - plan.start)
                pose = plan.pose
            base = self._posture(ROLLING if pose == ROLLING else pose)
            jitter = self._rng.normal(0.0, 1.5, size=(18, 2)).astype(np.float32)
        kp = base.keypoints.copy()
        kp[:, :2] += jitter
        if pose == ROLLING:
            _roll_wrists(kp, t)
        return Skeleton(kp, base.threshold)

    def _posture(self, pose: str) -> Skeleton:
        if pose not in self._postures:
            # Neutral, and the base of rolling hands, is a child standing.
            spec = POSE_SPECS[pose] if pose in POSE_SPECS else NEGATIVE_SPECS["stand"][0]
            rng = class_rng(self.config.seed, f"sim-child/{pose}")
            # The generator spans every way of making a pose; a steady demo child makes
            # a typical one: the draw nearest the mean of a few.
            drawn = [
                _normalise(_complete(sample_pose(rng, spec, child_fraction=1.0, view=VIEW)))
                for _ in range(TYPICAL_OF)
            ]
            mean = np.mean([sk.keypoints[:, :2] for sk in drawn], axis=0)
            # Fewest missing joints first (a steady child in full view), then the most typical.
            self._postures[pose] = min(
                drawn,
                key=lambda sk: (
                    int((~sk.present).sum()),
                    float(np.abs(sk.keypoints[:, :2] - mean).sum()),
                ),
            )
        return self._postures[pose]


def _complete(sk: Skeleton) -> Skeleton:
    """A steady child is seen with confidence: every joint the generator placed stays visible.

    Joints it dropped or that fell outside the image are written as (0, 0): they stay missing
    rather than be revived at the image corner.
    """
    kp = sk.keypoints.copy()
    placed = np.any(kp[:, :2] != 0.0, axis=1)
    kp[placed, 2] = np.maximum(kp[placed, 2], 0.9)
    return Skeleton(kp, sk.threshold)


def _normalise(sk: Skeleton) -> Skeleton:
    """Put the neck at NECK_PX with SHOULDER_PX between the shoulders."""
    kp = sk.keypoints.copy()
    neck = kp[Joint.NECK, :2].copy()
    width = float(np.linalg.norm(kp[Joint.LEFT_SHOULDER, :2] - kp[Joint.RIGHT_SHOULDER, :2]))
    scale = SHOULDER_PX / width if width > 1e-3 else 1.0
    kp[:, :2] = (kp[:, :2] - neck) * scale + np.array(NECK_PX, dtype=np.float32)
    return Skeleton(kp, sk.threshold)


def _draw_take(generator: str, rng: np.random.Generator, duration: float) -> _Take:
    """One take of a movement of moves.py, with no still start (the child has stood still
    through its delay) and nothing out of the image, brought to the child's place and size
    in the image.

    One scaling and shift for the whole take: the neck where the child's stands
    (:data:`NECK_PX`) at the take's start, :data:`SHOULDER_PX` between the shoulders, or
    smaller (and the neck higher or lower) where the take's joints would leave the image.
    """
    for _ in range(20):
        seq = MOVE_GENERATORS[generator](rng, duration, MOVE_VIEW, lead_s=(0.0, 0.0))
        if not seq.kind.endswith("-cut"):
            break  # a steady child in full view, not one with a hand or the feet cut off
    seen = [(t, sk) for t, sk in seq.frames if sk is not None]
    first = next(
        sk
        for _, sk in seen
        if sk.present[[Joint.NECK, Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER]].all()
    )
    neck = first.keypoints[Joint.NECK, :2].astype(np.float64)
    width = float(
        np.linalg.norm(
            first.keypoints[Joint.LEFT_SHOULDER, :2] - first.keypoints[Joint.RIGHT_SHOULDER, :2]
        )
    )
    pts = np.concatenate([sk.keypoints[sk.present, :2] for _, sk in seen]).astype(np.float64)
    lo, hi = pts.min(axis=0) - neck, pts.max(axis=0) - neck  # the take's extent about the neck
    w, h = IMAGE_SIZE
    room = np.array([w, h], dtype=np.float64) - 2 * MARGIN_PX
    scale = min(SHOULDER_PX / max(width, 1e-3), *(room / np.maximum(hi - lo, 1e-3)))
    target = np.array(NECK_PX, dtype=np.float64)
    # The neck moved (least) so that the whole take stays in the image.
    for axis, size in ((0, w), (1, h)):
        low, high = MARGIN_PX - scale * lo[axis], size - MARGIN_PX - scale * hi[axis]
        target[axis] = min(max(target[axis], low), high)
    times: list[float] = []
    frames: list[Skeleton] = []
    for t, sk in seq.frames:
        if sk is None:
            if frames:  # a frame the estimator lost: the child is still there
                times.append(t)
                frames.append(frames[-1])
            continue
        kp = sk.keypoints.copy()
        pres = sk.present
        kp[pres, :2] = ((kp[pres, :2] - neck) * scale + target).astype(np.float32)
        kp[~pres] = 0.0
        times.append(t)
        frames.append(Skeleton(kp, sk.threshold))
    times[0] = 0.0
    return _Take(tuple(times), tuple(frames))


def _roll_wrists(kp: np.ndarray[Any, np.dtype[np.float32]], t: float, hz: float = 1.5) -> None:
    """Wrists circling in anti-phase in front of the chest (image y grows downwards)."""
    cx, cy = NECK_PX[0], NECK_PX[1] + 0.9 * SHOULDER_PX
    r = 0.28 * SHOULDER_PX
    phase = 2 * math.pi * hz * t
    for wrist, elbow, shoulder, sign in (
        (Joint.RIGHT_WRIST, Joint.RIGHT_ELBOW, Joint.RIGHT_SHOULDER, -1.0),
        (Joint.LEFT_WRIST, Joint.LEFT_ELBOW, Joint.LEFT_SHOULDER, 1.0),
    ):
        angle = phase + (0.0 if sign < 0 else math.pi)
        kp[wrist, 0] = cx + sign * 0.15 * SHOULDER_PX + r * math.cos(angle)
        kp[wrist, 1] = cy + r * math.sin(angle)
        kp[elbow, 0] = kp[shoulder, 0] + sign * 0.1 * SHOULDER_PX
        kp[elbow, 1] = kp[shoulder, 1] + 0.8 * SHOULDER_PX
        kp[[wrist, elbow], 2] = 0.95


class SimChildSource(SkeletonSource):
    """The simulated child as a camera: its skeleton at ``fps``."""

    def __init__(self, child: SimChild, *, fps: float = 15.0) -> None:
        self.child = child
        self._stop = threading.Event()
        # A reader away for more than a second (a paused pipeline) gets the child as it is
        # now, not the frames it missed.
        self._pacer = Pacer(fps, self._stop, catch_up_s=1.0)

    def follow_state(self, state: Snapshot) -> None:
        """Forward the game state to the child (see :meth:`SimChild.follow_state`)."""
        self.child.follow_state(state)

    def stop(self) -> None:
        """Wake a waiting reader."""
        self._stop.set()

    def wait_skeletons(self, timeout: float) -> tuple[float, list[Skeleton]] | None:
        """The child's skeleton (an empty list when out of view), paced at ``fps``."""
        if not self._pacer.wait_turn(timeout):
            return None
        t = time.monotonic()
        sk = self.child.skeleton_at(t)
        return t, ([] if sk is None else [sk])
