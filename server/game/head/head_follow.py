"""Where the head should look to face the child: angles from the child's face in the image.

From the locked child's skeleton (nose, else the eyes' or ears' midpoint, else the neck), a
pinhole camera with square pixels gives the child's direction from the camera's axis:
``yaw = -atan((x - w/2) / f)`` (the image's right is the robot's right: negative yaw) and
``pitch = atan((y - h/2) / f)`` (below the centre: look down), ``f = (w/2) / tan(hfov/2)``.

Two cameras, two geometries (the assumption the camera spec decides, :func:`camera_view`):

- **Pepper's head camera** (``--camera naoqi``) turns with the head, so the child's direction
  is the head's angle *when the frame was taken* plus the angle in the image. The follower
  keeps the motions it commanded (:class:`~server.robot.head.HeadGlide`) and uses only
  frames taken once the last one is over (plus :data:`SETTLE_S`): the head's angle is then
  known (the target it was sent to), and a still child gives the same target whatever the
  head did before, so the loop never chases its own motion (no oscillation). Frames taken
  while the head turns are skipped: where exactly a real head is mid-turn is not known
  (NAOqi's setAngles profile is its own), and a wrong guess is what makes a follower
  overshoot and come back. The model's duration is the slow, eased one: Pepper's head,
  limited to the same peak speed, gets there first.
- **A fixed camera** (webcam, video, browser, replayed skeletons) is assumed to sit at the
  robot's head, looking where the robot looks at rest (head yaw 0, pitch 0): the angle in
  the image is the head's target. A camera set up elsewhere gives a constant offset.

No jitter: the target is low-passed (time constant :data:`SMOOTHING_S`) and a new command
goes out only when it moved more than :data:`DEADBAND_RAD` from the last one, at most every
:data:`MIN_INTERVAL_S`; each command asks the head for :data:`FOLLOW_SPEED` rad/s, well
under the speed cap, and every target is within the head's limits.
"""

from __future__ import annotations

import logging
import math
from collections import deque
from dataclasses import dataclass

from server.robot.head import NEUTRAL_HEAD, HeadGlide, HeadPose
from server.safety.envelope import clamp
from server.vision.skeleton import Joint, Skeleton

logger = logging.getLogger(__name__)

# Pepper's top head camera: 57.2 deg horizontal (44.3 deg vertical at 4:3), Aldebaran's
# Pepper 2D cameras page. A webcam's is usually 55-70 deg: 60 unless the setting says.
PEPPER_HFOV_DEG = 57.2
DEFAULT_HFOV_DEG = 60.0
# Skeleton-only sources (sim-child, replay) give no frame: their pixels are a VGA frame's.
DEFAULT_IMAGE_SIZE = (640, 480)

FOLLOW_SPEED = 1.0  # rad/s asked of the head: calm, 2.5x under MAX_JOINT_SPEED
DEADBAND_RAD = 0.06  # about 3.5 deg: a child fidgeting in place does not move the head
SMOOTHING_S = 0.3  # low-pass time constant of the target
MIN_INTERVAL_S = 0.2  # at most five head commands a second
HISTORY_S = 2.0  # commanded motions kept to know where the head was at a frame's capture
SETTLE_S = 0.15  # a moving camera's frames count again this long after a head motion ends


@dataclass(frozen=True)
class CameraView:
    """The camera the skeletons come from, as the follower needs it.

    Attributes:
        hfov_rad: horizontal field of view (square pixels: the vertical one follows).
        moves_with_head: the camera turns with the head (Pepper's head camera).
    """

    hfov_rad: float
    moves_with_head: bool

    def angles(self, x: float, y: float, size: tuple[int, int]) -> tuple[float, float]:
        """(yaw, pitch) of the pixel (x, y) from the camera's axis (module docstring)."""
        width, height = size
        focal = (width / 2.0) / math.tan(self.hfov_rad / 2.0)
        return -math.atan((x - width / 2.0) / focal), math.atan((y - height / 2.0) / focal)


def camera_view(kind: str, hfov_deg: float | None = None) -> CameraView:
    """The view of a kind of camera: ``naoqi`` is Pepper's head camera, anything else fixed.

    Args:
        kind: the server's camera's kind (``naoqi``, ``webcam``, ...).
        hfov_deg: the horizontal field of view, when known better than the default.
    """
    moving = kind == "naoqi"
    default = PEPPER_HFOV_DEG if moving else DEFAULT_HFOV_DEG
    return CameraView(math.radians(hfov_deg or default), moving)


def face_point(sk: Skeleton) -> tuple[float, float] | None:
    """Where to look on the child: the nose, else the eyes' or ears' midpoint, else the neck."""
    nose = sk.point(Joint.NOSE)
    if nose is not None:
        return nose
    for right, left in ((Joint.RIGHT_EYE, Joint.LEFT_EYE), (Joint.RIGHT_EAR, Joint.LEFT_EAR)):
        a, b = sk.point(right), sk.point(left)
        if a is not None and b is not None:
            return ((a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0)
    return sk.point(Joint.NECK)


class HeadFollower:
    """Turns the child's skeletons into few, smooth head targets (module docstring)."""

    def __init__(
        self,
        view: CameraView,
        *,
        speed: float = FOLLOW_SPEED,
        deadband_rad: float = DEADBAND_RAD,
        smoothing_s: float = SMOOTHING_S,
        min_interval_s: float = MIN_INTERVAL_S,
    ) -> None:
        """Args:
        view: the camera's geometry.
        speed: rad/s asked of each head motion.
        deadband_rad: smallest change of target worth a command.
        smoothing_s: low-pass time constant of the target.
        min_interval_s: shortest time between two commands.
        """
        self.view = view
        self.speed = speed
        self._deadband = deadband_rad
        self._smoothing_s = smoothing_s
        self._min_interval_s = min_interval_s
        self._glides: deque[HeadGlide] = deque([HeadGlide.still(NEUTRAL_HEAD)])
        self._smoothed: HeadPose | None = None
        self._smoothed_t = 0.0
        self._last_command_t = -math.inf

    def reset(self, pose: HeadPose, t: float) -> None:
        """The head is at ``pose`` from ``t`` (it was sent there, or rested): start afresh."""
        self._glides = deque([HeadGlide.still(pose, t)])
        self._smoothed = None
        self._last_command_t = -math.inf

    def head_at(self, t: float) -> HeadPose:
        """Where the commanded motions had the head at time ``t``."""
        current = self._glides[0]
        for glide in self._glides:
            if glide.t0 <= t:
                current = glide
        return current.at(t)

    def update(
        self,
        skeleton: Skeleton | None,
        image_size: tuple[int, int] | None,
        t: float,
        now: float,
    ) -> HeadPose | None:
        """One frame of the child; the new head target to send, or None (keep the last).

        Args:
            skeleton: the locked child's skeleton (None: not in view, the head stays).
            image_size: the frame's (width, height); :data:`DEFAULT_IMAGE_SIZE` when unknown.
            t: the frame's capture time.
            now: the time the command would start (same clock as ``t``).
        """
        point = face_point(skeleton) if skeleton is not None else None
        if point is None or self._turning(t):
            return None
        d_yaw, d_pitch = self.view.angles(point[0], point[1], image_size or DEFAULT_IMAGE_SIZE)
        base = self.head_at(t) if self.view.moves_with_head else HeadPose(0.0, 0.0)
        raw = HeadPose(
            clamp("HeadYaw", base.yaw + d_yaw, warn=False),
            clamp("HeadPitch", base.pitch + d_pitch, warn=False),
        )
        smoothed = self._smooth(raw, t)
        commanded = self._glides[-1].target
        if smoothed.distance(commanded) < self._deadband:
            return None
        if now - self._last_command_t < self._min_interval_s:
            return None
        self._glides.append(HeadGlide.towards(self.head_at(now), smoothed, now, self.speed))
        while len(self._glides) > 1 and self._glides[1].t0 < now - HISTORY_S:
            self._glides.popleft()
        self._last_command_t = now
        return smoothed

    def _turning(self, t: float) -> bool:
        """A moving camera's frame taken while the head turned (or had not settled yet)."""
        last = self._glides[-1]
        return self.view.moves_with_head and t < last.t0 + last.duration_s + SETTLE_S

    def _smooth(self, raw: HeadPose, t: float) -> HeadPose:
        """The low-passed target (the first frame after a reset is taken as it is)."""
        last = self._smoothed
        if last is not None and t <= self._smoothed_t:
            return last  # a frame older than the last one: nothing new
        if last is None:
            smoothed = raw
        else:
            alpha = 1.0 - math.exp(-(t - self._smoothed_t) / self._smoothing_s)
            smoothed = HeadPose(
                last.yaw + alpha * (raw.yaw - last.yaw),
                last.pitch + alpha * (raw.pitch - last.pitch),
            )
        self._smoothed, self._smoothed_t = smoothed, t
        return smoothed
