"""The plan a child's next session proposes, from their programme.

Takes the child's targets (server/reports/programme.py: statuses computed from the trials,
overrides applied), their trials by gesture and session (server/reports/start_points.py)
and the rhyme to play; gives a :class:`~server.game.session.plan.SessionPlan`:

- targets being taught first (``acquisition``; a gesture never played is a ``baseline``),
  each as often as the mastery criterion's trial minimum, taken in turn so that the same
  line does not come twice in a row;
- mastered targets as short maintenance probes, one trial each and at most a quarter of
  the trials: a probe in each of the two sessions after mastery, then every third session;
  a mastered gesture not yet met in this rhyme is probed too (does it hold in new
  material?);
- the last trial on the gesture most likely to succeed (the most independent responses so
  far), so the session ends on a success;
- the pacing: the child's time cap, a break on an easy, mastered gesture after 3 failures
  in a row, the end after the second break.

A rhyme with nothing to teach or probe is played as written. Blocking: call it from a
thread.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from datetime import datetime

from server.game.prompting.fading import Attempt
from server.game.session.plan import DEFAULT_CAP_S, PlanStep, SessionPlan
from server.game.trials.score import SCORED_OUTCOMES
from server.library.rhymes import Rhyme
from server.reports.overrides import shown_status
from server.reports.programme import ProgrammeView, programme_of
from server.reports.start_points import gesture_history
from server.store.engine import SessionFactory
from server.store.report_queries import child_row, child_session_rows

PROBE_SHARE = 0.25  # probes are at most this share of a session's trials
PROBE_EVERY_FIRST = 2  # sessions in a row probed after mastery ...
PROBE_EVERY = 3  # ... then one session in this many
TAUGHT = frozenset({"baseline", "acquisition"})
KEPT_UP = frozenset({"mastered", "maintenance"})


@dataclass(frozen=True)
class _Gesture:
    """One gesture of the rhyme as the plan sees it."""

    pose: str
    line: int  # its first line in the rhyme
    status: str | None  # None: never played
    independent: int  # independent correct responses so far
    scored: int
    probe_due: bool
    met_in_rhyme: bool


def propose_plan(
    sessions: SessionFactory, child_id: int, rhyme: Rhyme, *, cap_s: float | None = None
) -> SessionPlan:
    """The plan for the child's next session of ``rhyme``, capped at ``cap_s`` (the child's
    session length by default, else ten minutes).

    Raises:
        KeyError: no such child.
    """
    with sessions() as db:
        if cap_s is None:
            minutes = child_row(db, child_id).session_minutes
            cap_s = DEFAULT_CAP_S if minutes is None else 60.0 * minutes
        programme = programme_of(db, child_id)
        rows = child_session_rows(db, child_id, in_order=True)
        played_rhymes = {(row.rhyme_id, row.id) for row in rows}
    history = gesture_history(sessions, child_id)
    session_starts = [row.created_at for row in rows]
    gestures = _gestures(rhyme, programme, history, session_starts, played_rhymes)
    return plan_for(gestures, min_trials=programme.criterion.min_trials, cap_s=cap_s, rhyme=rhyme)


def _gestures(
    rhyme: Rhyme,
    programme: ProgrammeView,
    history: dict[str, list[list[Attempt]]],
    session_starts: list[datetime],
    played_rhymes: set[tuple[str, str]],
) -> list[_Gesture]:
    found: dict[str, _Gesture] = {}
    met_here = any(rid == rhyme.id for rid, _ in played_rhymes)
    for i, line in enumerate(rhyme.lines):
        if line.pose in found:
            continue
        view = programme.target(line.pose)
        status = None if view is None else shown_status(view.target, view.override)
        attempts = [a for s in history.get(line.pose, []) for a in s]
        since = None if view is None else view.target.since
        after = 0 if since is None else sum(1 for start in session_starts if start > since)
        upcoming = after + 1  # the session being planned, counted from mastery
        due = upcoming <= PROBE_EVERY_FIRST or (upcoming - PROBE_EVERY_FIRST) % PROBE_EVERY == 0
        found[line.pose] = _Gesture(
            pose=line.pose,
            line=i,
            status=status,
            independent=sum(1 for a in attempts if a.outcome == "independent_correct"),
            scored=sum(1 for a in attempts if a.outcome in SCORED_OUTCOMES),
            probe_due=due,
            met_in_rhyme=met_here,
        )
    return list(found.values())


def plan_for(
    gestures: Sequence[_Gesture], *, min_trials: int, cap_s: float, rhyme: Rhyme
) -> SessionPlan:
    """The plan from the rhyme's gestures as the programme sees them (see the module)."""
    taught = [g for g in gestures if g.status is None or g.status in TAUGHT]
    kept = [g for g in gestures if g.status in KEPT_UP]
    steps: list[PlanStep] = []
    for _ in range(min_trials):  # in turn: A B C A B C ...
        for g in taught:
            steps.append(
                PlanStep(line=g.line, purpose="baseline" if g.status is None else "acquisition")
            )
    probes = [g for g in kept if g.probe_due or not g.met_in_rhyme]
    room = int(len(steps) * PROBE_SHARE / (1 - PROBE_SHARE)) if steps else len(probes)
    steps.extend(PlanStep(line=g.line, purpose="probe") for g in probes[: max(room, 0)])
    if not steps:  # nothing to teach or probe: the rhyme as written
        steps = [PlanStep(line=i, purpose="probe") for i in range(len(rhyme.lines))]
    likeliest = max(gestures, key=_likelihood)
    steps.append(PlanStep(line=likeliest.line, purpose="last"))
    easy = max(kept, key=_likelihood) if kept else None
    return SessionPlan(steps=steps, cap_s=cap_s, easy_line=None if easy is None else easy.line)


def _likelihood(g: _Gesture) -> tuple[int, float, int]:
    """How likely an independent response is: mastered first, then the share so far."""
    share = g.independent / g.scored if g.scored else 0.0
    return (1 if g.status in KEPT_UP else 0, share, -g.line)
