"""How close a response window came to the target, on the frames the verdict judged.

The trial log's "how close" must agree with its outcome and cause. Two things made it
disagree: it was the best single frame of the window (a child passing through the target on
the way to another pose read 100 %), and the joint-angle likeness alone (server/vision/
similarity.py) cannot tell some poses apart (arms hanging are 0.86 like arms held forward on
real adults, crossed arms 1.0 like a finger on the lips), while the recogniser that gives the
verdict can. So each frame's closeness is the likeness, read through the recogniser:

- a frame the recogniser takes for the target (at the verdict's threshold): at least as close
  as the recogniser is sure of it, and at least the threshold (with no fix to name, unless
  the likeness itself is that close);
- a frame it takes for another pose: no closer than its doubt about that pose (a pose held
  instead is not "nearly" the target);
- a frame it recognises as no pose: the share of the way from where the child stood when the
  window opened to the target, kept under the threshold (standing still reads 0 %, an arm on
  its way up reads as far as it went, and none of it reads as done).

A window's closeness is the best stretch of :attr:`HeldCloseness.hold_s` (the verdict's hold
time): the least close frame of that stretch, so a flicker never counts, and the fix to name
is that frame's. Like the verdict's hold (server/vision/recognition/hysteresis.py), a dropout of
unrecognised frames shorter than its grace inside the stretch does not count. A correct verdict held the target as long, so its closeness is at least the
threshold; a failed window never held it that long, so its closeness stays under it.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from server.vision.recognition.classifier import NONE_LABEL, PoseScores
from server.vision.recognition.hysteresis import GRACE_S
from server.vision.recognition.similarity import Likeness

# A frame stands for a stretch only when the frames around it are this close in time: a
# stalled camera's gap is no evidence the pose was held.
MAX_GAP_S = 0.5
# What was not recognised reads this much under the threshold at most.
UNDER = 0.01


@dataclass(frozen=True)
class _Frame:
    t: float
    likeness: Likeness
    recognised: bool  # the recogniser took it for the target


def _held(stretch: list[_Frame], grace_s: float) -> Likeness:
    """The least close frame of ``stretch``, leaving out the dropouts the verdict's hold
    forgives (unrecognised frames between two recognised ones, within ``grace_s``)."""
    counted: list[_Frame] = []
    i = 0
    while i < len(stretch):
        if stretch[i].recognised:
            counted.append(stretch[i])
            i += 1
            continue
        j = i
        while j < len(stretch) and not stretch[j].recognised:
            j += 1
        forgiven = i > 0 and j < len(stretch) and stretch[j].t - stretch[i].t <= grace_s
        if not forgiven:
            counted.extend(stretch[i:j])
        i = j
    # Of equals the latest: its smoothing caught up, its fix too.
    return min((f.likeness for f in reversed(counted)), key=lambda lk: lk.score)


class HeldCloseness:
    """Each frame's closeness (see the module), and the best one held for ``hold_s``.

    Attributes:
        current: the last frame's closeness (the dashboard's live "how close"), None when
            the child could not be judged at that frame.
        best: the best closeness held for ``hold_s`` so far (the trial's record), None until
            one stretch was judged throughout.
    """

    def __init__(
        self,
        target_pose: str,
        *,
        hold_s: float,
        threshold: float,
        mirror_ok: bool,
        grace_s: float = GRACE_S,
    ):
        """Args:
        target_pose: the pose the line asks for.
        hold_s: how long the verdict needs a pose held.
        threshold: the recogniser's confidence the verdict needs.
        mirror_ok: the mirror image of the pose counts (as for the verdict).
        grace_s: the dropout the verdict's hold forgives.
        """
        self.target_pose = target_pose
        self.hold_s = hold_s
        self.grace_s = grace_s
        self.threshold = threshold
        self.mirror_ok = mirror_ok
        self._start: float | None = None  # the likeness where the child stood at the start
        self._stretch: deque[_Frame] = deque()
        self.current: Likeness | None = None
        self.best: Likeness | None = None

    def update(self, t: float, raw: Likeness | None, scores: PoseScores | None) -> None:
        """One frame at ``t``: its likeness (None: not judged) and the recogniser's scores."""
        if raw is None:
            self.current = None
            self._stretch.clear()  # a stretch is judged throughout, or not at all
            return
        if self._start is None:
            self._start = raw.score
        score = self.closeness(raw.score, scores)
        # Lifted by the recogniser's certainty: the angles' fix is not what stood in the way.
        frame = Likeness(round(score, 3), raw.fix if score <= raw.score else None)
        self.current = frame
        if self._stretch and t - self._stretch[-1].t > MAX_GAP_S:
            self._stretch.clear()
        self._stretch.append(_Frame(t, frame, self.recognised(scores)))
        # Keep the last frame at or before the stretch's start, and every one after it.
        while len(self._stretch) >= 2 and self._stretch[1].t <= t - self.hold_s:
            self._stretch.popleft()
        if self._stretch[0].t <= t - self.hold_s or self.hold_s <= 0:
            held = _held(list(self._stretch), self.grace_s)
            if self.best is None or held.score > self.best.score:
                self.best = held

    def recognised(self, scores: PoseScores | None) -> bool:
        """Whether the recogniser took the frame for the target, as the verdict's hold counts
        it (over the threshold; a mirror image only when the pose allows it)."""
        if scores is None or scores.label != self.target_pose:
            return False
        if scores.mirrored and not self.mirror_ok:
            return False
        return float(scores.confidence) > self.threshold

    def closeness(self, raw: float, scores: PoseScores | None) -> float:
        """A frame's closeness, from its likeness ``raw`` and the recogniser's ``scores``."""
        label = scores.label if scores is not None else NONE_LABEL
        confidence = float(scores.confidence) if scores is not None else 0.0
        if self.recognised(scores):
            return max(raw, confidence, self.threshold)
        if label not in (NONE_LABEL, self.target_pose):
            return min(raw, 1.0 - confidence)
        start = self._start if self._start is not None else raw
        progress = 1.0 if start >= 1.0 else max(0.0, (raw - start) / (1.0 - start))
        # Under the threshold: what the recogniser did not take for the target never reads
        # as reached.
        below = self.threshold if self.threshold > 0 else 1.0
        return min(progress, below - UNDER)
