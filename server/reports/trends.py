"""Each target's course over the sessions, for the report a clinic files: per session, the
share of the gesture's scored trials that were independent correct and the rung they started
on; where its status changed (the phase lines of a chart); and how many targets were
mastered after each session.

The statuses are the programme's own (server/reports/mastery.py), never a second rule: the
status a target had after a session is the one :func:`server.reports.mastery.target`
computes from the sessions up to that one, judged by the criteria the child had (kept in the
report, :attr:`server.reports.stats.ChildReport.criterion_changes`). A target's last status is
then exactly what GET /api/children/{id}/programme says. Pure: takes a report, reads nothing.
"""

from __future__ import annotations

import dataclasses
import statistics
from dataclasses import dataclass
from datetime import datetime

from server.game.trials.score import SCORED_OUTCOMES
from server.reports.mastery import Status, Target, periods, target, targets
from server.reports.overrides import Override, in_force, override_states
from server.reports.stats import ChildReport, SessionStats

# The statuses a target counts as mastered in: mastered, and kept up by probes since.
MASTERED: frozenset[Status] = frozenset({"mastered", "maintenance"})


@dataclass(frozen=True)
class TrendPoint:
    """One session's trials of a gesture.

    Attributes:
        place: the session's place among the report's scored sessions (from 0), where the
            charts draw it.
        session_id: the session.
        date: when it started.
        scored: the gesture's scored trials in it.
        independent: of those, the independent correct ones.
        start_rung: the mean rung those trials started on (0 independent).
        status: the target's status after this session.
    """

    place: int
    session_id: str
    date: datetime
    scored: int
    independent: int
    start_rung: float
    status: Status

    @property
    def share(self) -> float:
        """The share of the scored trials independent correct (0 to 1)."""
        return self.independent / self.scored


@dataclass(frozen=True)
class PhaseChange:
    """A status a target took on a session (its first session gives its first status)."""

    place: int
    session_id: str
    date: datetime
    status: Status


@dataclass(frozen=True)
class TargetTrend:
    """One target's course.

    Attributes:
        target: where it stands now (as the programme says).
        override: the therapist's override in force on it, if any.
        points: each session that scored it, oldest first.
        phases: each status it took, with the session it took it on, oldest first.
    """

    target: Target
    override: Override | None
    points: list[TrendPoint]
    phases: list[PhaseChange]


@dataclass(frozen=True)
class MasteredCount:
    """The targets after one session.

    Attributes:
        place: the session's place among the scored sessions.
        session_id: the session.
        date: when it started.
        targets: targets scored up to this session.
        mastered: targets mastered so far (once mastered, counted: a cumulative record).
        held: of those, the ones mastered or in maintenance after this session (less when a
            target went back to acquisition).
    """

    place: int
    session_id: str
    date: datetime
    targets: int
    mastered: int
    held: int


@dataclass(frozen=True)
class Trends:
    """Every target's course and the mastered count, over ``sessions``."""

    sessions: list[SessionStats]
    targets: list[TargetTrend]
    mastered: list[MasteredCount]


def _point(place: int, session: SessionStats, gesture: str, status: Status) -> TrendPoint | None:
    trials = [t for t in session.trials if t.pose_id == gesture and t.outcome in SCORED_OUTCOMES]
    if not trials:
        return None
    independent = sum(1 for t in trials if t.outcome == "independent_correct")
    rung = statistics.fmean(t.start_rung for t in trials)
    return TrendPoint(
        place, session.session_id, session.date, len(trials), independent, rung, status
    )


def _phases(points: list[TrendPoint]) -> list[PhaseChange]:
    phases: list[PhaseChange] = []
    for point in points:
        if not phases or phases[-1].status != point.status:
            phases.append(PhaseChange(point.place, point.session_id, point.date, point.status))
    return phases


def trends(report: ChildReport) -> Trends:
    """Every target's course over the child's scored sessions, and the mastered count."""
    history = periods(report.criterion_changes)
    sessions = [s for s in report.sessions if s.tally.scored]
    gestures = [p.pose_id for p in report.poses]
    # statuses[g][k]: the status of g after the k-th scored session (None: not yet scored).
    statuses: dict[str, list[Status | None]] = {g: [] for g in gestures}
    for k in range(len(sessions)):
        upto = dataclasses.replace(report, sessions=sessions[: k + 1])
        for gesture in gestures:
            found = target(upto, gesture, history)
            statuses[gesture].append(found.status if found is not None else None)
    now = targets(report, history)
    overrides = override_states(report.overrides, now)
    courses = []
    for found in now:
        points = [
            point
            for k, session in enumerate(sessions)
            if (status := statuses[found.gesture][k]) is not None
            and (point := _point(k, session, found.gesture, status)) is not None
        ]
        courses.append(
            TargetTrend(found, in_force(overrides, found.gesture), points, _phases(points))
        )
    counts = []
    ever: set[str] = set()
    for k, session in enumerate(sessions):
        after = {g: s[k] for g, s in statuses.items() if s[k] is not None}
        held = {g for g, status in after.items() if status in MASTERED}
        ever |= held
        counts.append(
            MasteredCount(k, session.session_id, session.date, len(after), len(ever), len(held))
        )
    return Trends(sessions, courses, counts)
