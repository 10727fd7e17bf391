"""The start points a child's next session proposes: where each gesture's trials start on
the prompt ladder, from every session the child played it in (any rhyme, any language: a
gesture is one target wherever it is asked for).

Takes the store's session factory and a child; gives
:class:`~server.game.prompting.fading.StartPoint` values by gesture, computed by
:func:`~server.game.prompting.fading.next_start` from the stored trials each time (nothing
kept beside them). Blocking: call it from a thread.
"""

from __future__ import annotations

from collections.abc import Iterable

from server.game.prompting.fading import Attempt, StartPoint, next_start
from server.store.engine import SessionFactory
from server.store.report_queries import child_session_rows, trials_by_session


def gesture_history(sessions: SessionFactory, child_id: int) -> dict[str, list[list[Attempt]]]:
    """Each gesture's trials, one list per session that played it, oldest session first."""
    with sessions() as db:
        rows = child_session_rows(db, child_id, in_order=True)
        trials = trials_by_session(db, [row.id for row in rows])
        history: dict[str, list[list[Attempt]]] = {}
        for row in rows:
            played: dict[str, list[Attempt]] = {}
            for trial in trials[row.id]:
                attempt = Attempt(trial.start_rung, trial.prompt_level, trial.outcome, trial.cause)
                played.setdefault(trial.pose_id, []).append(attempt)
            for gesture, attempts in played.items():
                history.setdefault(gesture, []).append(attempts)
    return history


def proposed_start_points(
    sessions: SessionFactory, child_id: int, gestures: Iterable[str], top: int
) -> dict[str, StartPoint]:
    """The start point of each of ``gestures`` above independent (those not named start
    independent), on a ladder of ``top`` prompt rungs."""
    history = gesture_history(sessions, child_id)
    proposed: dict[str, StartPoint] = {}
    for gesture in dict.fromkeys(gestures):
        start = next_start(history.get(gesture, []), top)
        if start.rung > 0:
            proposed[gesture] = start
    return proposed
