"""Targets and mastery computed from stored trials (server/reports/mastery.py): the status of
each gesture changes on the session where the criterion first holds, a session under the
trial minimum breaks the streak, failed probes send a mastered target back."""

from __future__ import annotations

from datetime import timedelta

from server.reports.mastery import PRESETS, target, targets
from server.reports.stats import child_report
from server.store import Store
from server.store.models import Child
from tests.reports.helpers import DAY_A, add_session

IND, PROMPTED, NONE = "independent_correct", "prompted_correct", "no_response"


def _child_with(store: Store, sessions: list[list[tuple[str, str]]], code: str = "C-100") -> int:
    """A child whose sessions, a week apart, had these (gesture, outcome) trials."""
    with store.sessions.begin() as db:
        child = Child(code=code, display_name="Noé")
        db.add(child)
        db.flush()
        for number, trials in enumerate(sessions):
            rows: list[tuple[str, int, str, float | None]] = [
                (pose, 0 if outcome == IND else 2, outcome, 1.0) for pose, outcome in trials
            ]
            add_session(db, f"{code}-{number}", child.id, DAY_A + timedelta(weeks=number), rows)
        return child.id


def _statuses(store: Store, child_id: int, gesture: str, upto: int) -> list[str]:
    """The gesture's status after each of the child's first sessions (recomputed each time
    from what was stored then, as the server would have)."""
    with store.sessions() as db:
        report = child_report(db, child_id)
    found: list[str] = []
    for count in range(1, upto + 1):
        partial = type(report)(
            report.child_id,
            report.code,
            report.display_name,
            report.sessions[:count],
            report.poses,
            report.total,
        )
        made = target(partial, gesture)
        found.append(made.status if made is not None else "-")
    return found


def test_a_gesture_is_mastered_on_the_third_session_in_a_row_at_90_percent(store: Store) -> None:
    good = [("hands_up", IND)] * 4
    child_id = _child_with(store, [good, good, good, good])
    assert _statuses(store, child_id, "hands_up", 4) == [
        "baseline",
        "acquisition",
        "mastered",
        "maintenance",
    ]
    with store.sessions() as db:
        [found] = targets(child_report(db, child_id))
    assert (
        found.gesture == "hands_up"
        and found.criterion_version == "90%-4-3"
        and found.why_not_yet is None
    )


def test_a_session_under_the_minimum_breaks_the_streak_and_says_why(store: Store) -> None:
    good, short = [("hands_up", IND)] * 4, [("hands_up", IND)] * 3
    child_id = _child_with(store, [good, good, short, good])
    with store.sessions() as db:
        found = target(child_report(db, child_id), "hands_up")
    assert found is not None and found.status == "acquisition" and found.streak == 1
    assert found.why_not_yet == "1 of 3 sessions"
    child_id_2 = _child_with(store, [good, short], code="C-101")
    with store.sessions() as db:
        found = target(child_report(db, child_id_2), "hands_up")
    assert found is not None
    assert found.why_not_yet == "0 of 3 sessions; last session had 3 trials, 4 needed"


def test_prompted_responses_do_not_count_and_failed_probes_send_it_back(store: Store) -> None:
    good = [("hands_up", IND)] * 4
    prompted = [("hands_up", IND)] * 3 + [("hands_up", PROMPTED)]  # 75 %: below 90 %
    failed_probe = [("hands_up", NONE)]
    child_id = _child_with(store, [good, prompted, good, good, good, failed_probe, failed_probe])
    assert _statuses(store, child_id, "hands_up", 7) == [
        "baseline",
        "acquisition",
        "acquisition",  # the streak began again after the prompted session
        "acquisition",
        "mastered",
        "maintenance",
        "acquisition",  # two failed probes of the last three
    ]


def test_the_looser_preset_masters_sooner(store: Store) -> None:
    five = [("hands_up", IND)] * 4 + [("hands_up", PROMPTED)]  # 80 % of 5
    child_id = _child_with(store, [five, five])
    with store.sessions() as db:
        report = child_report(db, child_id)
    strict, loose = target(report, "hands_up"), target(report, "hands_up", PRESETS["80%-5-2"])
    assert strict is not None and strict.status == "acquisition"
    assert loose is not None and loose.status == "mastered" and loose.criterion_version == "80%-5-2"
