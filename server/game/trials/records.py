"""Trial records in the shape of an ABA data sheet, behind a store interface.

One record per line played: the prompt level that produced the response, the outcome, the
latency to a correct response and the recogniser's confidence, plus any therapist override.
A :class:`TrialStore` keeps them (the database's, server/store/trials.py, or one in memory for
tests); it is plain blocking code: the game calls it only from its writer thread
(server/game/trials/writer.py), never on the event loop, and keeps its own records in memory.
"""

from __future__ import annotations

import logging
import threading
from datetime import datetime
from typing import Literal, Protocol

from pydantic import BaseModel, ConfigDict, Field

logger = logging.getLogger(__name__)

Outcome = Literal["independent_correct", "prompted_correct", "incorrect", "no_response", "skipped"]
OUTCOMES: tuple[Outcome, ...] = (
    "independent_correct",
    "prompted_correct",
    "incorrect",
    "no_response",
    "skipped",
)

# Why a trial ended without a correct response, from what the camera saw in its window(s).
Cause = Literal["absent", "inattentive", "attempted", "no_movement"]
CAUSES: tuple[Cause, ...] = ("absent", "inattentive", "attempted", "no_movement")


class VerdictChange(BaseModel):
    """One change of a trial's verdict: an override, its undo, or a correction afterwards."""

    model_config = ConfigDict(frozen=True)

    at: datetime
    by: str = Field(description="the therapist who changed it")
    from_outcome: Outcome | Literal["pending"] = Field(
        description="the verdict before ('pending': the trial was still in progress)"
    )
    to_outcome: Outcome
    reason: str | None = Field(default=None, description="why, in the therapist's words")


class TrialRecord(BaseModel):
    """One trial: one line of the rhyme, from its first demonstration to its verdict."""

    model_config = ConfigDict(frozen=True)

    session_id: str
    index: int = Field(ge=0, description="trial number in the session, from 0")
    line_index: int = Field(ge=0)
    pose_id: str
    prompt_level: int = Field(ge=0, description="0 independent; n = the n-th prompt rung")
    start_rung: int = Field(
        default=0, ge=0, description="the rung the trial started at (prompts faded over sessions)"
    )
    delay_s: float = Field(
        default=0.0, ge=0, description="seconds the robot waited before that first prompt"
    )
    outcome: Outcome
    latency_s: float | None = Field(
        default=None, description="seconds from the invitation to the correct response"
    )
    confidence: float | None = Field(
        default=None,
        description="recogniser confidence: of the pose held for a success, else the best "
        "score the target pose reached during the trial",
    )
    overridden_by: str | None = Field(
        default=None, description="who last changed the verdict, while it differs from the first"
    )
    override_from: str | None = Field(
        default=None,
        description="the first verdict, which the overrides replaced ('pending': the "
        "therapist's verdict ended the trial); null while the verdict is the first one",
    )
    response_pose: str | None = Field(
        default=None, description="the pose the child held (for an incorrect one: which)"
    )
    cause: Cause | None = Field(
        default=None,
        description="for a trial without a correct response, its likely cause: absent (not "
        "in view), inattentive (in view, facing away), attempted (moved or held another pose: "
        "see response_pose and similarity), no_movement (in view, facing the robot, still)",
    )
    similarity: float | None = Field(
        default=None,
        ge=0.0,
        le=1.0,
        description="how close the child's held pose (or rolling) came to the target, from "
        "joint angles, mirror-aware: 1 is the target itself",
    )
    fix: str | None = Field(
        default=None,
        description="the body part furthest off the target, as a fix key (e.g. "
        "'left_arm_higher'); its sentence is in the pose library's phrase table",
    )
    attention: list[str] = Field(
        default_factory=list,
        description="the attention-getters the robot tried during this trial, in order "
        "(e.g. 'name', 'wave', 'sound', 'turn')",
    )
    started_at: datetime
    ended_at: datetime
    changes: list[VerdictChange] = Field(
        default_factory=list, description="every change of the verdict, oldest first"
    )

    def changed(self, outcome: Outcome, by: str, at: datetime, reason: str | None) -> TrialRecord:
        """This record with its verdict changed to ``outcome``, the change kept.

        ``override_from`` keeps the first verdict, so a change back to it reads as no override.
        """
        first = self.override_from or self.outcome
        change = VerdictChange(
            at=at, by=by, from_outcome=self.outcome, to_outcome=outcome, reason=reason
        )
        back = outcome == first
        return self.model_copy(
            update={
                "outcome": outcome,
                "overridden_by": None if back else by,
                "override_from": None if back else first,
                "changes": [*self.changes, change],
            }
        )

    def undone(self, by: str, at: datetime) -> TrialRecord:
        """This record with its last change undone, the undo kept as a change.

        A verdict that ended the trial in progress had no verdict before it: undone, the
        trial is ``skipped`` (not scored), since the line was cut short.

        Raises:
            ValueError: the verdict was never changed.
        """
        if not self.changes:
            raise ValueError(f"trial {self.index + 1}'s verdict was never changed")
        before = self.changes[-1].from_outcome
        return self.changed("skipped" if before == "pending" else before, by, at, "undo")


class TrialStore(Protocol):
    """Where trial records are kept."""

    def add(self, record: TrialRecord) -> None:
        """Keep a new record."""

    def list(self, session_id: str) -> list[TrialRecord]:
        """A session's records in trial order."""

    def replace(self, record: TrialRecord) -> None:
        """Replace the record with the same session and index.

        Raises:
            KeyError: there is none.
        """


class InMemoryTrialStore:
    """Records in a dict per session; thread-safe (REST handlers run in a thread pool)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._records: dict[str, list[TrialRecord]] = {}

    def add(self, record: TrialRecord) -> None:
        """Keep a new record."""
        with self._lock:
            self._records.setdefault(record.session_id, []).append(record)

    def list(self, session_id: str) -> list[TrialRecord]:
        """A session's records in trial order (empty for an unknown session)."""
        with self._lock:
            return sorted(self._records.get(session_id, []), key=lambda r: r.index)

    def replace(self, record: TrialRecord) -> None:
        """Replace the record with the same session and index.

        Raises:
            KeyError: there is none.
        """
        with self._lock:
            records = self._records.get(record.session_id, [])
            for i, old in enumerate(records):
                if old.index == record.index:
                    records[i] = record
                    return
        raise KeyError(f"no trial {record.index} in session {record.session_id}")
