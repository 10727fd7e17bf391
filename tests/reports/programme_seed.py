"""A child with six weekly sessions whose targets change status (issue 31 point 5): rows
written straight into the store, as tests/reports/helpers.py writes them."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta
from typing import Any

from sqlalchemy.orm import Session, sessionmaker

from server.store.models import Child
from tests.reports.helpers import add_session

FIRST_DAY = datetime(2026, 9, 7, 10, 0, tzinfo=UTC)
# Per gesture, per session: (independent correct, scored trials, starting rung); None: not
# played that session. hands_up is mastered in session 5 (90 % in 3, 4 and 5) and probed in
# 6 (maintenance); hands_on_shoulders is mastered in 3, fails its probes in 4 and 5 and goes
# back to acquisition; arms_forward is never learned; hands_on_head is near its mastery.
COURSES: dict[str, list[tuple[int, int, int] | None]] = {
    "hands_up": [(2, 5, 2), (3, 5, 2), (5, 5, 1), (5, 5, 0), (5, 5, 0), (1, 1, 0)],
    "hands_on_shoulders": [(5, 5, 0), (5, 5, 0), (5, 5, 0), (0, 1, 0), (0, 1, 0), (4, 4, 1)],
    "hands_on_head": [(0, 5, 3), (1, 5, 3), (2, 5, 2), (4, 5, 2), (5, 5, 1), (5, 5, 0)],
    "arms_forward": [(0, 5, 3), (0, 5, 3), (0, 5, 3), (0, 5, 3), (0, 4, 3), (0, 4, 3)],
}
SESSIONS = 6


def session_id(number: int) -> str:
    """The id of session ``number`` (from 1)."""
    return f"prog-{number}"


def _trials(number: int) -> tuple[list[tuple[str, int, str, float | None]], list[dict[str, Any]]]:
    trials: list[tuple[str, int, str, float | None]] = []
    details: list[dict[str, Any]] = []
    for gesture, course in COURSES.items():
        played = course[number]
        if played is None:
            continue
        independent, scored, rung = played
        for i in range(scored):
            if i < independent:
                trials.append((gesture, rung, "independent_correct", 1.0))
            elif rung < 3:
                trials.append((gesture, 3, "incorrect", None))
            else:
                trials.append((gesture, 3, "prompted_correct", 2.5))
            details.append({"start_rung": rung, "delay_s": 2.0 if rung else 0.0})
    # The line numbers run on: a line may be played again in a session plan.
    for i, detail in enumerate(details):
        detail["line_index"] = i % 8
    return trials, details


def seed_programme(sessions: sessionmaker[Session], *, language: str = "en") -> int:
    """Maël (C-040) with the six sessions of COURSES, a week apart; returns his id."""
    with sessions.begin() as db:
        child = Child(code="C-040", display_name="Maël", preferred_language=language)
        db.add(child)
        db.flush()
        for number in range(SESSIONS):
            trials, details = _trials(number)
            start = FIRST_DAY + timedelta(weeks=number)
            add_session(db, session_id(number + 1), child.id, start, trials, details=details)
        return child.id
