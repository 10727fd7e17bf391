"""Why a response window went without a correct response, from what the camera saw in it.

The script feeds :class:`WindowAnalysis` every observation of an open window (the child in
view or not, their skeleton, the recogniser's label) and asks it at the end:

- ``absent``: the child was out of view for more than :data:`ABSENT_SHARE` of the window
  (a child at the edge of the picture, flickering in and out; a child gone for long pauses
  the trial clock and then the session instead, server/game/prompting/attention.py);
- ``inattentive``: in view, but facing away (server/vision/child/facing.py) for at least
  :data:`AWAY_SHARE` of the frames where the face could be judged (a hand at the face, as
  in "finger on lips", hides face points without turning the head: such a frame is not
  judged);
- ``attempted``: a wrong pose was held (the judge's verdict), another pose was seen for at
  least :data:`OTHER_POSE_S`, or the arms moved (a wrist or elbow strayed more than
  :data:`MOVED_SW` shoulder widths from where it mostly was);
- ``no_movement``: in view, facing the robot, still: neither the arms moved nor the held pose
  came more than :data:`STILL_CLOSENESS` of the way to the target (its "how close" then
  reads as not moved, server/game/prompting/closeness.py).

Without any skeleton in view (a recogniser that gives labels only) nothing but ``absent``
and a wrong pose can be told: the cause is then None rather than a guess.

It also scores how close the child came (server/vision/recognition/similarity.py): each frame's
likeness to the target, smoothed over :data:`SMOOTH_FRAMES` frames so one noisy frame
cannot claim the best, or for a movement how close its recogniser's window came (the
rolling's speed and regularity; another movement's times, size and definition) from a
recogniser of its own fed the same frames; read through the recogniser and held
for the verdict's hold time, so that it agrees with the outcome (server/game/prompting/closeness.py).
"""

from __future__ import annotations

import logging
from collections import deque
from dataclasses import dataclass

import numpy as np

from server.game.prompting.closeness import HeldCloseness
from server.game.trials.records import Cause
from server.library.poses import Pose
from server.library.targets import PoseTarget
from server.vision.child.facing import facing
from server.vision.recognition.classifier import NONE_LABEL, PoseScores
from server.vision.recognition.features import to_body_frame
from server.vision.recognition.movement import MovementRecogniser
from server.vision.recognition.moves import recogniser_for
from server.vision.recognition.similarity import (
    Likeness,
    likeness,
    movement_similarity,
    rolling_similarity,
)
from server.vision.skeleton import Joint, Skeleton

logger = logging.getLogger(__name__)

# Out of view for more than half the window: the child was not there to respond.
ABSENT_SHARE = 0.5
# Facing away for half the judged frames or more: they were not looking at the robot.
AWAY_SHARE = 0.5
# Keypoint jitter stays within ~0.1 shoulder widths; a real arm movement takes a wrist
# half a shoulder width or more. 0.35 sits between, for wrists and elbows alike.
MOVED_SW = 0.35
# Another pose recognised this long in all (not necessarily held): the child tried one.
OTHER_POSE_S = 0.3
# A frame stands for the time since the previous one, capped (a stalled camera's gap says
# nothing about what the child did).
MAX_FRAME_S = 0.5
FIRST_FRAME_S = 0.1
SMOOTH_FRAMES = 3
# A held pose this far of the way to the target (from where the child stood) is an attempt,
# however small the arms' movement: keypoint jitter alone stays under it.
STILL_CLOSENESS = 0.15

_LIMBS = (Joint.RIGHT_ELBOW, Joint.RIGHT_WRIST, Joint.LEFT_ELBOW, Joint.LEFT_WRIST)


@dataclass(frozen=True)
class Finding:
    """What the analysis concludes about a failed window.

    Attributes:
        cause: the likely cause, None when it cannot be told.
        response_pose: the other pose the child did, if one was seen.
        likeness: the best likeness reached in the window (None when never judged).
    """

    cause: Cause | None
    response_pose: str | None
    likeness: Likeness | None


class WindowAnalysis:
    """Accumulates one response window's observations; concludes its likely cause.

    Attributes:
        current: the likeness now (the dashboard's live "How close"), None when the child
            cannot be judged at the moment.
        best: the best likeness reached so far in the window (the trial's record).
    """

    def __init__(
        self,
        target_pose: str,
        target: PoseTarget | None,
        *,
        mirror_ok: bool,
        rolling_hz: tuple[float, float] | None = None,
        movement: str | None = None,
        hold_s: float = 0.0,
        threshold: float = 0.0,
    ) -> None:
        """Args:
        target_pose: the pose id the line asks for.
        target: its held target (None: a movement, or a pose without a target).
        mirror_ok: the mirror image counts.
        rolling_hz: a movement's target speed (the rolling hands'), for its line.
        movement: the generator of the movement the line asks for (None: a held pose).
        hold_s: how long the verdict needs a pose held (how close is held as long).
        threshold: the recogniser's confidence the verdict needs.
        """
        self.target_pose = target_pose
        self._target = target
        self._mirror_ok = mirror_ok
        self._rolling_hz = rolling_hz
        self._movement: MovementRecogniser | None = (
            recogniser_for(movement) if movement is not None else None
        )
        self._last_t: float | None = None
        self.total_s = 0.0
        self.absent_s = 0.0
        self.away_s = 0.0
        self.facing_judged_s = 0.0
        self.skeleton_s = 0.0
        self._other_s: dict[str, float] = {}
        self._limbs: list[np.ndarray] = []
        self._recent: deque[Likeness] = deque(maxlen=SMOOTH_FRAMES)
        self._close = HeldCloseness(
            target_pose, hold_s=hold_s, threshold=threshold, mirror_ok=mirror_ok
        )

    @property
    def current(self) -> Likeness | None:
        """How close the child is now (the dashboard's live "How close")."""
        return self._close.current

    @property
    def best(self) -> Likeness | None:
        """How close the child came, held for the verdict's hold time (the trial's record)."""
        return self._close.best

    @classmethod
    def for_pose(cls, pose: Pose, *, hold_s: float = 0.0, threshold: float = 0.0) -> WindowAnalysis:
        """The analysis of a window asking for ``pose`` (its target from the library), judged
        with the verdict's ``hold_s`` and ``threshold``."""
        target = pose.target
        return cls(
            pose.id,
            target.pose_target() if target is not None else None,
            mirror_ok=pose.mirror_ok,
            rolling_hz=target.hz if target is not None and pose.kind == "movement" else None,
            movement=pose.generator if pose.kind == "movement" else None,
            hold_s=hold_s,
            threshold=threshold,
        )

    def update(self, t: float, scores: PoseScores | None, skeleton: Skeleton | None) -> None:
        """One observation at ``t`` (``scores`` None: the child is not in view)."""
        dt = FIRST_FRAME_S if self._last_t is None else min(max(t - self._last_t, 0.0), MAX_FRAME_S)
        self._last_t = t
        self.total_s += dt
        if scores is None and skeleton is None:
            self.absent_s += dt
            self._close.update(t, None, None)
            return
        if scores is not None and scores.label not in (NONE_LABEL, self.target_pose):
            self._other_s[scores.label] = self._other_s.get(scores.label, 0.0) + dt
        if skeleton is None:
            self._close.update(t, None, scores)
            return
        self.skeleton_s += dt
        where = facing(skeleton)
        if where != "unknown":
            self.facing_judged_s += dt
            if where == "away":
                self.away_s += dt
        limbs = to_body_frame(skeleton, _LIMBS)
        if limbs is not None:
            self._limbs.append(limbs)
        self._close.update(t, self._likeness(t, skeleton), scores)

    def _likeness(self, t: float, skeleton: Skeleton) -> Likeness | None:
        """The frame's likeness to the target (smoothed), None when it cannot be judged."""
        if self._movement is not None:
            self._movement.update(t, skeleton)
            if self._rolling_hz is not None:
                return rolling_similarity(self._movement.last_details, self._rolling_hz)
            return movement_similarity(self._movement.last_details)
        if self._target is None:
            return None
        frame = likeness(skeleton, self._target, mirror_ok=self._mirror_ok)
        if frame is None:
            return None
        self._recent.append(frame)
        # The median frame of the last few, with its own fix.
        ranked = sorted(self._recent, key=lambda lk: lk.score)
        return ranked[len(ranked) // 2]

    def moved(self) -> bool:
        """Whether a wrist or elbow strayed over :data:`MOVED_SW` from its usual place."""
        if len(self._limbs) < 2:
            return False
        pts = np.stack(self._limbs)  # (frames, joints, 2), NaN where missing
        for j in range(pts.shape[1]):
            track = pts[:, j, :]
            track = track[~np.isnan(track).any(axis=1)]
            if len(track) < 2:
                continue
            centre = np.median(track, axis=0)
            if float(np.max(np.hypot(*(track - centre).T))) > MOVED_SW:
                return True
        return False

    def other_pose(self) -> str | None:
        """The other pose seen longest, when seen for :data:`OTHER_POSE_S` or more."""
        if not self._other_s:
            return None
        label, seconds = max(self._other_s.items(), key=lambda kv: kv[1])
        return label if seconds >= OTHER_POSE_S else None

    def conclude(self, wrong_pose: str | None = None) -> Finding:
        """The likely cause of the window's failure.

        Args:
            wrong_pose: the pose the judge saw held instead of the target, if it did.
        """
        other = wrong_pose or self.other_pose()
        if wrong_pose is not None:
            return Finding("attempted", other, self.best)
        if self.total_s <= 0.0:
            return Finding(None, None, None)
        if self.absent_s > ABSENT_SHARE * self.total_s:
            return Finding("absent", None, self.best)
        if self.facing_judged_s > 0 and self.away_s >= AWAY_SHARE * self.facing_judged_s:
            return Finding("inattentive", other, self.best)
        toward = self.best is not None and self.best.score > STILL_CLOSENESS
        if other is not None or self.moved() or toward:
            return Finding("attempted", other, self.best)
        if self.skeleton_s <= 0.0:
            return Finding(None, None, self.best)  # labels only: stillness cannot be told
        return Finding("no_movement", None, self.best)
