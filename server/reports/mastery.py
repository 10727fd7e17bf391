"""Targets and mastery: each gesture a child has been scored on is a target, and where it
stands is computed from the stored trials each time, never kept as a second truth.

A target's sessions are the child's sessions that scored it (a session where the gesture was
not played neither adds to a streak nor breaks it). Its status, in order:

- ``baseline``: scored in one session only, its first (the baseline probe);
- ``acquisition``: from its second session, until the criterion holds;
- ``mastered``: on the session where the criterion first holds: at least ``share`` of its
  trials independent correct in each of ``sessions`` consecutive sessions, each with at least
  ``min_trials`` scored trials (a session under the minimum breaks the streak);
- ``maintenance``: once a session after mastery scored it again (a probe). Two failed probes
  (no independent correct response) in its last three send it back to ``acquisition``, and
  the criterion is counted afresh from there.

The criterion has a version, which every target names: a report says which criterion held.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime
from typing import Literal

from server.game.trials.score import SCORED_OUTCOMES
from server.reports.stats import ChildReport, SessionStats

Status = Literal["baseline", "acquisition", "mastered", "maintenance"]
# Failed probes among the last probes that send a mastered target back to acquisition.
FAILED_PROBES, OF_PROBES = 2, 3


@dataclass(frozen=True)
class Criterion:
    """When a target is mastered.

    Attributes:
        share: the least share of a session's scored trials of the gesture that are
            independent correct.
        min_trials: the least scored trials of the gesture a session needs to count.
        sessions: how many such sessions in a row.
        version: its name in reports (a change of any figure is a new version).
    """

    share: float = 0.9
    min_trials: int = 4
    sessions: int = 3
    version: str = "90%-4-3"


# The default, which the literature on discrete-trial teaching supports, and a looser preset.
DEFAULT = Criterion()
PRESETS: dict[str, Criterion] = {
    DEFAULT.version: DEFAULT,
    "80%-5-2": Criterion(share=0.8, min_trials=5, sessions=2, version="80%-5-2"),
}


@dataclass(frozen=True)
class Target:
    """Where one (child, gesture) target stands.

    Attributes:
        gesture: the pose or movement id.
        status: see the module's docstring.
        since: when the session that gave it that status started.
        criterion_version: the criterion's version it was computed with.
        streak: the sessions in a row that met the criterion, up to now.
        why_not_yet: what is missing before mastery, in English (None once mastered).
    """

    gesture: str
    status: Status
    since: datetime
    criterion_version: str
    streak: int
    why_not_yet: str | None


@dataclass(frozen=True)
class _Scored:
    """One session's scored trials of a gesture."""

    date: datetime
    scored: int
    independent: int


def _per_session(session: SessionStats, gesture: str) -> _Scored | None:
    outcomes = [
        t.outcome for t in session.trials if t.pose_id == gesture and t.outcome in SCORED_OUTCOMES
    ]
    if not outcomes:
        return None
    independent = sum(1 for outcome in outcomes if outcome == "independent_correct")
    return _Scored(session.date, len(outcomes), independent)


def _why_not_yet(criterion: Criterion, streak: int, last: _Scored) -> str:
    """ "2 of 3 sessions; last session had 3 trials, 4 needed"."""
    said = f"{streak} of {criterion.sessions} sessions"
    if last.scored < criterion.min_trials:
        trials = "trial" if last.scored == 1 else "trials"
        return f"{said}; last session had {last.scored} {trials}, {criterion.min_trials} needed"
    if last.independent < criterion.share * last.scored:
        percent = round(100 * last.independent / last.scored)
        return (
            f"{said}; last session {percent} % independent, {round(100 * criterion.share)} % needed"
        )
    return said


def target(report: ChildReport, gesture: str, criterion: Criterion = DEFAULT) -> Target | None:
    """Where ``gesture`` stands for the child of ``report`` (None: never scored)."""
    scored = [s for s in (_per_session(session, gesture) for session in report.sessions) if s]
    if not scored:
        return None
    status: Status = "baseline"
    since, streak, probes = scored[0].date, 0, []
    for number, session in enumerate(scored):
        met = (
            session.scored >= criterion.min_trials
            and session.independent >= criterion.share * session.scored
        )
        if status in ("mastered", "maintenance"):
            probes.append(session.independent > 0)
            if probes[-OF_PROBES:].count(False) >= FAILED_PROBES:
                status, since, streak, probes = "acquisition", session.date, 0, []
            elif status == "mastered":
                status, since = "maintenance", session.date
            continue
        streak = streak + 1 if met else 0
        if streak >= criterion.sessions:
            status, since = "mastered", session.date
        elif number == 1:
            status, since = "acquisition", session.date
    why = (
        None
        if status in ("mastered", "maintenance")
        else _why_not_yet(criterion, streak, scored[-1])
    )
    return Target(gesture, status, since, criterion.version, streak, why)


def targets(report: ChildReport, criterion: Criterion = DEFAULT) -> list[Target]:
    """Every gesture the child has been scored on, in the order first played."""
    found = (target(report, pose.pose_id, criterion) for pose in report.poses)
    return [t for t in found if t is not None]
