"""A child's programme read from the store in one go: the criteria that held, the targets
computed from the trials (server/reports/mastery.py), and the overrides with their state
(server/reports/overrides.py). Blocking: call it from a plain ``def`` route or a thread.
"""

from __future__ import annotations

from dataclasses import dataclass

from server.reports.mastery import Criterion, CriterionPeriod, Target, periods, targets
from server.reports.overrides import Override, in_force, override_states
from server.reports.stats import child_report
from server.store.criteria import criterion_changes
from server.store.engine import DbSession
from server.store.target_overrides import child_overrides


@dataclass(frozen=True)
class TargetView:
    """A computed target and the override in force on it, if any."""

    target: Target
    override: Override | None


@dataclass(frozen=True)
class ProgrammeView:
    """A child's programme.

    Attributes:
        child_id: the child.
        criterion: the criterion in force now (or the what-if one asked for).
        criteria: the criteria that held, oldest first (the child's own history).
        targets: each gesture scored, in the order first played.
        overrides: every override, oldest first, with its state.
    """

    child_id: int
    criterion: Criterion
    criteria: list[CriterionPeriod]
    targets: list[TargetView]
    overrides: list[Override]

    def target(self, gesture: str) -> TargetView | None:
        """The target of ``gesture`` (None: never scored)."""
        return next((t for t in self.targets if t.target.gesture == gesture), None)


def programme_of(db: DbSession, child_id: int, what_if: Criterion | None = None) -> ProgrammeView:
    """The child's programme, each session judged by the criterion in force on its day, or
    every session by ``what_if`` (the child's setting unchanged).

    Raises:
        KeyError: no such child.
    """
    report = child_report(db, child_id)
    history = periods(criterion_changes(db, child_id))
    found = targets(report, what_if if what_if is not None else history)
    overrides = override_states(child_overrides(db, child_id), found)
    return ProgrammeView(
        child_id=child_id,
        criterion=what_if if what_if is not None else history[-1].criterion,
        criteria=history,
        targets=[TargetView(t, in_force(overrides, t.gesture)) for t in found],
        overrides=overrides,
    )
