"""Where the robot looks during the game: at the child, at its tablet, or straight ahead.

One :class:`GazeDirector` per server (one robot, one head). It hears the active session's
every ``state`` payload (the manager's ``on_state`` followers) and every observation, and
sends head targets through the robot worker (:meth:`RobotWorker.look_at`: refused by the
emergency stop's latch like every motion, the latest target replacing one still queued).

What the head does, from the session's state (:func:`gaze_for`):

- **child** — the response window is open (``respond``, also while the child is away and
  the clock waits) and a verbal prompt is said: the head follows the locked child's face
  (server/game/head/head_follow.py). A child out of view leaves the head where it is.
- **tablet** — the robot demonstrates the line or the picture is highlighted (the gestural
  and therapist prompts): head straight and down toward the tablet on its chest,
  :data:`TABLET_POSE` (Pepper's head cannot bend far enough to see its own tablet; the
  bowed head is the cue a child follows).
- **neutral** — intro, praise, between lines, the outro: the rest posture's head.
- **nothing** — the session is not running (paused: the owner has cut the robot and rests
  it; ended; ready), the emergency stop is latched, or the ``head_follow`` setting is off.

A target is sent when the gaze changes, so it is in the worker's queue before the script's
next robot call (the demonstration's gesture and speech come after the head's turn). The
child gaze starts from the neutral head: the script's ``rest()`` ends every demonstration
and a pause rests the robot. After the therapist's rung (the picture highlighted, no
demonstration) the head is still bowed, so with Pepper's head camera the first target is
off by the bow; targets are absolute angles, so the next one, from a frame taken once the
head got there, is right again.
"""

from __future__ import annotations

import asyncio
import logging
import time
from collections.abc import Callable
from typing import Literal

from server.game.head.head_follow import HeadFollower
from server.robot.head import NEUTRAL_HEAD, HeadPose
from server.robot.worker import RobotCallError, RobotWorker
from server.snapshot import Snapshot
from server.vision.observation import PoseObservation

logger = logging.getLogger(__name__)

Gaze = Literal["child", "tablet", "neutral"]

# Head straight, bowed toward the tablet: 0.5 rad (29 deg) of Pepper's 0.637 down.
TABLET_POSE = HeadPose(0.0, 0.5)


def gaze_for(state: Snapshot) -> Gaze | None:
    """Where the head looks in this ``state`` payload; None: leave the head alone."""
    if state.stop_latched or state.status != "running":
        return None
    phase = state.phase
    if phase == "demonstrate" or (phase == "prompt" and state.highlight):
        return "tablet"
    if phase in ("respond", "prompt"):
        return "child"
    return "neutral"


class GazeDirector:
    """Points the robot's head as the game goes (module docstring)."""

    def __init__(
        self,
        robot: RobotWorker,
        follower: HeadFollower,
        *,
        enabled: bool = True,
        now: Callable[[], float] = time.monotonic,
    ) -> None:
        """Args:
        robot: the robot worker.
        follower: turns the child's skeletons into head targets (knows the camera).
        enabled: the ``head_follow`` setting: False sends nothing, ever.
        now: the observations' clock (``PoseObservation.t`` is ``time.monotonic()``).
        """
        self._robot = robot
        self._follower = follower
        self._enabled = enabled
        self._now = now
        self._gaze: Gaze | None = None

    @property
    def gaze(self) -> Gaze | None:
        """Where the head looks now (None: left alone)."""
        return self._gaze

    def follow_state(self, state: Snapshot) -> None:
        """The active session's ``state``: turn the head when the gaze changes (on the loop)."""
        gaze = gaze_for(state) if self._enabled else None
        if gaze == self._gaze:
            return
        self._gaze = gaze
        if gaze == "child":
            self._follower.reset(NEUTRAL_HEAD, self._now())
        elif gaze == "tablet":
            self._send(TABLET_POSE)
        elif gaze == "neutral":
            self._send(NEUTRAL_HEAD)

    def observe(self, obs: PoseObservation) -> None:
        """One observation: while the gaze is on the child, maybe a new head target."""
        if self._gaze != "child" or self._robot.stop_latched:
            return
        target = self._follower.update(obs.skeleton, obs.image_size, obs.t, self._now())
        if target is not None:
            self._send(target)

    def _send(self, pose: HeadPose) -> None:
        try:
            future = self._robot.look_at(pose.yaw, pose.pitch, self._follower.speed)
        except RobotCallError as exc:  # the stop is latched, or the worker is gone
            logger.debug("head target not sent: %s", exc)
            return
        future.add_done_callback(_settled)


def _settled(future: asyncio.Future[None]) -> None:
    """A head target's end: a cut or refused one is no news (the game hears of the stop)."""
    if not future.cancelled() and future.exception() is not None:
        logger.debug("head target: %s", future.exception())
