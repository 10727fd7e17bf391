"""The figures of a progress report on a known set of trials."""

from __future__ import annotations

import pytest

from server.reports.stats import child_report, session_summary
from server.store import Store
from tests.reports.helpers import DAY_A, DAY_B, seed


@pytest.mark.parametrize("filed", [True, False])
def test_sessions_are_counted_with_skipped_lines_left_out(store: Store, filed: bool) -> None:
    seeded = seed(store.sessions, filed=filed)
    with store.sessions() as db:
        report = child_report(db, seeded.child_id)
    assert report.code == "C-017"
    assert [s.session_id for s in report.sessions] == ["sess-a", "sess-b"]  # not Tom's, not by name
    a, b = report.sessions
    assert a.date == DAY_A and b.date == DAY_B
    assert a.tally.counts == {
        "independent_correct": 1,
        "prompted_correct": 1,
        "incorrect": 1,
        "no_response": 1,
        "skipped": 1,
    }
    assert a.tally.scored == 4
    assert a.tally.share("independent_correct") == 0.25
    assert a.tally.share("prompted_correct") == 0.25
    assert a.tally.success == 0.5
    assert a.mean_prompt_level == 2.0  # (0 + 2 + 3 + 3) / 4: the skipped line's 0 left out
    assert a.median_latency_s == 2.0  # of the two correct responses, 1.0 and 3.0
    assert a.duration_s == 5 * 60
    assert b.tally.share("independent_correct") == 0.5
    assert b.mean_prompt_level == 1.0
    assert b.median_latency_s == 1.2


def test_success_per_pose_splits_independent_and_prompted(store: Store) -> None:
    seeded = seed(store.sessions)
    with store.sessions() as db:
        report = child_report(db, seeded.child_id)
    poses = {p.pose_id: p.tally for p in report.poses}
    assert list(poses) == [
        "hands_up",
        "hands_on_head",
        "hands_on_shoulders",
        "arms_forward",
        "arms_crossed",
    ]
    assert poses["hands_up"].success == 1.0
    assert poses["hands_up"].share("independent_correct") == 1.0
    assert poses["hands_on_head"].success == 1.0
    assert poses["hands_on_head"].share("prompted_correct") == 0.5
    assert poses["hands_on_shoulders"].success == 0.5
    assert poses["arms_forward"].success == 0.0
    assert poses["arms_crossed"].scored == 0 and poses["arms_crossed"].success is None
    assert report.total.scored == 8 and report.total.counts["skipped"] == 1


def test_a_session_summary_lists_each_trial_numbered_from_one(store: Store) -> None:
    seed(store.sessions)
    with store.sessions() as db:
        summary = session_summary(db, "sess-a")
    assert [(t.number, t.line, t.pose_id, t.outcome) for t in summary.trials][:2] == [
        (1, 1, "hands_up", "independent_correct"),
        (2, 2, "hands_on_head", "prompted_correct"),
    ]
    assert summary.trials[3].overridden_by == "Dr Martin"


def test_unknown_ids_raise_key_error(store: Store) -> None:
    with store.sessions() as db, pytest.raises(KeyError):
        child_report(db, 404)
    with store.sessions() as db, pytest.raises(KeyError):
        session_summary(db, "nope")


def test_a_child_without_sessions_has_an_empty_report(store: Store) -> None:
    seeded = seed(store.sessions)
    with store.sessions.begin() as db:
        from server.store.models import Child

        db.add(Child(code="C-099", display_name="Noé"))
    with store.sessions() as db:
        child = db.query(Child).filter_by(code="C-099").one()
        report = child_report(db, child.id)
    assert report.sessions == [] and report.poses == [] and report.total.success is None
    assert seeded.child_id != child.id
