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

Which criterion judges: the criterion is a setting of the child, and each change of it is
kept with its date (server/store/criteria.py); before the first change the default holds.
**Each session is judged by the criterion in force on the day it was played**, so a change
never rewrites what a report said before it: a target mastered under the old criterion stays
mastered, and its status names the version that gave it (``criterion_version``: the one in
force at ``since``). A change counts the streak afresh: sessions that met another criterion
do not count toward the new one, and until the next session a target's why-not-yet is
against the criterion in force now. The override of a status by the therapist is a record
of its own beside these, with its own rule (server/reports/overrides.py).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from datetime import datetime
from typing import Literal

from server.game.trials.score import SCORED_OUTCOMES
from server.reports.stats import ChildReport, SessionStats
from server.store.criteria import CriterionChange, CriterionSetting

Status = Literal["baseline", "acquisition", "mastered", "maintenance"]
STATUSES: tuple[Status, ...] = ("baseline", "acquisition", "mastered", "maintenance")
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


def setting_of(criterion: Criterion) -> CriterionSetting:
    """The criterion as the store keeps a change of it."""
    return CriterionSetting(
        criterion.version, criterion.share, criterion.min_trials, criterion.sessions
    )


@dataclass(frozen=True)
class CriterionPeriod:
    """A criterion and from when it held.

    Attributes:
        criterion: the criterion.
        since: when the therapist chose it (None: from the start, the default).
        by: who chose it (None: the default, chosen by no one).
    """

    criterion: Criterion
    since: datetime | None
    by: str | None


def periods(changes: Sequence[CriterionChange]) -> list[CriterionPeriod]:
    """The criteria that held, oldest first: the default, then each change (the last holds
    now). A change's figures are read as stored, whatever a preset of its name says now."""
    found = [CriterionPeriod(DEFAULT, None, None)]
    for change in changes:
        chosen = change.setting
        criterion = Criterion(chosen.share, chosen.min_trials, chosen.sessions, chosen.version)
        found.append(CriterionPeriod(criterion, change.changed_at, change.changed_by))
    return found


def in_force(history: Sequence[CriterionPeriod], when: datetime) -> Criterion:
    """The criterion that held at ``when`` (the first of ``history`` before any change)."""
    held = history[0].criterion
    for period in history:
        if period.since is None or period.since <= when:
            held = period.criterion
    return held


# One criterion for every session (a what-if, or a test), or the child's history of them.
Judging = Criterion | Sequence[CriterionPeriod]


def _history(judging: Judging) -> Sequence[CriterionPeriod]:
    if isinstance(judging, Criterion):
        return [CriterionPeriod(judging, None, None)]
    return judging or [CriterionPeriod(DEFAULT, None, None)]


@dataclass(frozen=True)
class WhyNotYet:
    """What is missing before mastery, as figures (the pages say it in their language).

    Attributes:
        streak: sessions in a row that met the criterion in force now.
        sessions: how many it needs.
        last_trials: scored trials of the gesture in its last session.
        min_trials: how many a session needs.
        last_percent: the share of those independent correct, in percent.
        share_percent: the share needed, in percent.
    """

    streak: int
    sessions: int
    last_trials: int
    min_trials: int
    last_percent: int
    share_percent: int

    @property
    def too_few(self) -> bool:
        """The last session had fewer scored trials than a session needs."""
        return self.last_trials < self.min_trials

    @property
    def too_prompted(self) -> bool:
        """The last session had enough trials but too few independent correct."""
        return not self.too_few and self.last_percent < self.share_percent

    def english(self) -> str:
        """ "2 of 3 sessions; last session had 3 trials, 4 needed"."""
        said = f"{self.streak} of {self.sessions} sessions"
        if self.too_few:
            trials = "trial" if self.last_trials == 1 else "trials"
            return f"{said}; last session had {self.last_trials} {trials}, {self.min_trials} needed"
        if self.too_prompted:
            return (
                f"{said}; last session {self.last_percent} % independent, "
                f"{self.share_percent} % needed"
            )
        return said


@dataclass(frozen=True)
class Target:
    """Where one (child, gesture) target stands.

    Attributes:
        gesture: the pose or movement id.
        status: see the module's docstring.
        since: when the session that gave it that status started.
        criterion_version: the version of the criterion in force at ``since`` (the one that
            gave the status).
        streak: the sessions in a row that met the criterion, up to now.
        why: what is missing before mastery (None once mastered).
    """

    gesture: str
    status: Status
    since: datetime
    criterion_version: str
    streak: int
    why: WhyNotYet | None

    @property
    def why_not_yet(self) -> str | None:
        """What is missing before mastery, in English (None once mastered)."""
        return self.why.english() if self.why is not None else None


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


def _why_not_yet(criterion: Criterion, streak: int, last: _Scored) -> WhyNotYet:
    return WhyNotYet(
        streak=streak,
        sessions=criterion.sessions,
        last_trials=last.scored,
        min_trials=criterion.min_trials,
        # Floored: 89.6 % of trials is not "90 %" against a 90 % criterion.
        last_percent=100 * last.independent // last.scored,
        share_percent=round(100 * criterion.share),
    )


def target(report: ChildReport, gesture: str, judging: Judging = DEFAULT) -> Target | None:
    """Where ``gesture`` stands for the child of ``report`` (None: never scored), each
    session judged by the criterion in force on its day (see the module's docstring)."""
    history = _history(judging)
    scored = [s for s in (_per_session(session, gesture) for session in report.sessions) if s]
    if not scored:
        return None
    status: Status = "baseline"
    since, streak, probes = scored[0].date, 0, []
    version = in_force(history, since).version
    judged_by: Criterion | None = None
    for number, session in enumerate(scored):
        criterion = in_force(history, session.date)
        if criterion != judged_by:
            streak, judged_by = 0, criterion
        met = (
            session.scored >= criterion.min_trials
            and session.independent >= criterion.share * session.scored
        )
        if status in ("mastered", "maintenance"):
            probes.append(session.independent > 0)
            if probes[-OF_PROBES:].count(False) >= FAILED_PROBES:
                status, since, streak, probes = "acquisition", session.date, 0, []
                version = criterion.version
            elif status == "mastered":
                status, since, version = "maintenance", session.date, criterion.version
            continue
        streak = streak + 1 if met else 0
        if streak >= criterion.sessions:
            status, since, version = "mastered", session.date, criterion.version
        elif number == 1:
            status, since, version = "acquisition", session.date, criterion.version
    why = None
    if status not in ("mastered", "maintenance"):
        now = history[-1].criterion
        # Sessions judged by another criterion do not count toward the one in force now.
        streak = streak if now == judged_by else 0
        why = _why_not_yet(now, streak, scored[-1])
    return Target(gesture, status, since, version, streak, why)


def targets(report: ChildReport, judging: Judging = DEFAULT) -> list[Target]:
    """Every gesture the child has been scored on, in the order first played."""
    found = (target(report, pose.pose_id, judging) for pose in report.poses)
    return [t for t in found if t is not None]
