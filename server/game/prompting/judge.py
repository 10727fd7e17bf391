"""Judges the child's response within one window: the target pose held, or another one.

A pose counts when the recogniser gives it over the confidence threshold for ``hold_s``
(server.vision.recognition.hysteresis.HoldTimer, which forgives a one- or two-frame dropout); a mirrored
pose counts only when the pose allows it. Holding a wrong pose as long is a wrong response
(it climbs the prompt ladder like no response).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Literal

from server.vision.recognition.classifier import NONE_LABEL, PoseScores
from server.vision.recognition.hysteresis import HoldTimer

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class Verdict:
    """A response: the pose held, when it began and how sure the recogniser was."""

    kind: Literal["correct", "wrong"]
    label: str
    onset_t: float
    confidence: float


class ResponseJudge:
    """Feeds on recogniser scores; says when a pose has been held long enough."""

    def __init__(self, target: str, *, hold_s: float, threshold: float, mirror_ok: bool) -> None:
        self.target = target
        self.hold_s = hold_s
        self.threshold = threshold
        self.mirror_ok = mirror_ok
        self.best_target_confidence: float | None = None
        self._hold = HoldTimer(hold_s, threshold)
        self._candidate: str | None = None
        self._since = 0.0
        self._confidences: list[float] = []

    def _label_of(self, scores: PoseScores | None) -> str:
        if scores is None:
            return NONE_LABEL
        if scores.mirrored and scores.label == self.target and not self.mirror_ok:
            return NONE_LABEL
        return scores.label

    def update(self, t: float, scores: PoseScores | None) -> Verdict | None:
        """One observation at time ``t``; a verdict once a pose has been held ``hold_s``."""
        if scores is not None and self.target in scores.scores:
            conf = float(scores.scores[self.target])
            best = self.best_target_confidence
            self.best_target_confidence = conf if best is None else max(best, conf)
        label = self._label_of(scores)
        confidence = float(scores.confidence) if scores is not None else 0.0
        held = self._hold.update(t, label, confidence)
        if self._hold.candidate != self._candidate:
            self._candidate, self._since, self._confidences = self._hold.candidate, t, []
        if self._candidate is not None and label == self._candidate:
            self._confidences.append(confidence)
        if held is None:
            return None
        kind: Literal["correct", "wrong"] = "correct" if held == self.target else "wrong"
        mean = sum(self._confidences) / len(self._confidences) if self._confidences else confidence
        return Verdict(kind, held, self._since, round(mean, 3))
