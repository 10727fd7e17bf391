"""What the reports make of each trial's analysis: skipped trials counted, pauses left out of
the duration, causes per session and per pose, similarity per pose and session, revisits."""

from __future__ import annotations

import csv
import io
from datetime import UTC, datetime, timedelta

import pytest
from sqlalchemy import update

from server.reports.charts import render_chart
from server.reports.export import CSV_HEADER, child_trials_csv
from server.reports.stats import child_report, session_summary
from server.reports.views import report_json, session_json
from server.reports.words import fix_text
from server.store import Store
from server.store.models import SessionRow, TrialRow
from server.store.trials import correct_trial
from tests.reports.helpers import PAUSED_A_S, seed, seed_analysed

NO_CAUSE = {"absent": 0, "inattentive": 0, "attempted": 0, "no_movement": 0}


def test_skipped_trials_are_counted_among_the_trials(store: Store) -> None:
    child_id = seed_analysed(store.sessions)
    with store.sessions() as db:
        report = report_json(child_report(db, child_id), {}, language="en")
    assert (report["total"]["total"], report["total"]["skipped"]) == (9, 1)
    assert report["total"]["scored"] == 8  # rates stay over the trials with a chance to respond
    first = report["sessions"][0]
    assert (first["total"], first["skipped"], first["scored"]) == (5, 1, 4)
    shoulders = next(p for p in report["poses"] if p["pose_id"] == "hands_on_shoulders")
    assert (shoulders["total"], shoulders["skipped"]) == (3, 1)


def test_the_duration_leaves_the_paused_time_out(store: Store) -> None:
    seed_analysed(store.sessions)
    with store.sessions() as db:
        a, b = session_summary(db, "ana-a"), session_summary(db, "ana-b")
    assert a.duration_s == 5 * 60 - PAUSED_A_S and a.paused_s == PAUSED_A_S
    assert b.duration_s == 4 * 60 and b.paused_s == 0


def test_causes_are_counted_per_session_and_per_pose(store: Store) -> None:
    child_id = seed_analysed(store.sessions)
    with store.sessions() as db:
        report = child_report(db, child_id)
    a, b = report.sessions
    assert a.causes == NO_CAUSE | {"attempted": 1, "absent": 1, "no_movement": 1}
    assert b.causes == NO_CAUSE | {"attempted": 1, "inattentive": 1}
    poses = {p.pose_id: p.causes for p in report.poses}
    assert poses["hands_up"] == NO_CAUSE
    assert poses["hands_on_head"] == NO_CAUSE | {"attempted": 1}
    assert poses["hands_on_shoulders"] == NO_CAUSE | {"absent": 1, "attempted": 1}
    assert poses["arms_forward"] == NO_CAUSE | {"no_movement": 1, "inattentive": 1}


def test_similarity_is_averaged_per_pose_and_session(store: Store) -> None:
    child_id = seed_analysed(store.sessions)
    with store.sessions() as db:
        a, b = child_report(db, child_id).sessions
    assert a.similarity == {"hands_up": 0.95, "hands_on_head": 0.4, "arms_forward": 0.2}
    assert b.similarity == {"hands_up": 0.98, "hands_on_head": 0.85, "hands_on_shoulders": 0.6}


def test_each_trial_carries_its_analysis_in_words_and_its_visit(store: Store) -> None:
    seed_analysed(store.sessions)
    with store.sessions() as db:
        summary = session_json(session_summary(db, "ana-a"), {}, language="en", trials=True)
    trials = summary["trials"]
    assert [(t["line"], t["visit"]) for t in trials] == [(1, 1), (2, 1), (3, 1), (3, 2), (4, 1)]
    attempted = trials[1]
    assert (attempted["cause_label"], attempted["similarity"]) == ("tried another pose", 0.4)
    assert (attempted["fix"], attempted["fix_text"]) == ("left_arm_higher", "left arm higher")
    absent = trials[3]
    assert absent["cause_label"] == "not in view"
    assert absent["attention"] == ["name", "wave", "sound"]
    assert absent["attention_text"] == "called the name, waved, played a sound"
    assert trials[0]["cause"] is None and trials[0]["cause_label"] == ""


def test_a_fix_reads_from_the_phrase_table_when_there_is_one() -> None:
    phrases = {"left_arm_higher": "Lève le bras gauche plus haut !"}
    assert fix_text("left_arm_higher", phrases) == "Lève le bras gauche plus haut !"
    assert fix_text("elbows_bent", phrases) == "elbows bent"  # not in the table: plain words
    assert fix_text(None) == ""


def test_the_csv_appends_cause_similarity_fix_and_attention(store: Store) -> None:
    child_id = seed_analysed(store.sessions)
    with store.sessions() as db:
        text = child_trials_csv(db, child_id, {})
    reader = csv.reader(io.StringIO(text))
    header = next(reader)
    assert header[:15] == list(CSV_HEADER[:15])  # the older columns keep their places
    assert header[15:19] == ["cause", "similarity", "fix", "attention"]
    rows = [dict(zip(header, row, strict=True)) for row in reader]
    assert [r["cause"] for r in rows[:5]] == ["", "attempted", "", "absent", "no_movement"]
    assert (rows[1]["similarity"], rows[1]["fix"]) == ("0.400", "left_arm_higher")
    assert rows[3]["attention"] == "name;wave;sound"
    assert rows[3]["similarity"] == "" and rows[0]["similarity"] == "0.950"


@pytest.mark.parametrize("language", ["en", "fr"])
def test_the_cause_chart_names_each_cause_and_pose(store: Store, language: str) -> None:
    child_id = seed_analysed(store.sessions)
    with store.sessions() as db:
        report = child_report(db, child_id)
    svg = render_chart("causes", report, {"hands_on_head": "Hands on head"}, language).decode()
    expected = {
        "en": ["not in view", "looking away", "tried another pose", "did not move"],
        "fr": ["hors du champ", "regardait ailleurs", "a essayé une autre posture"],
    }[language]
    for name in expected:
        assert name in svg.replace("&#39;", "'")
    assert "Hands on head" in svg and "arms_forward" in svg
    assert "hands_up" not in svg  # never failed: no row of causes


def test_the_pose_bars_carry_their_counts(store: Store) -> None:
    child_id = seed_analysed(store.sessions)
    with store.sessions() as db:
        report = child_report(db, child_id)
    svg = render_chart("poses", report, {}, "en").decode()
    assert "100 % (2 of 2)" in svg  # hands_up
    assert "50 % (1 of 2)" in svg  # hands_on_head
    assert "0 % (0 of 2)" in svg  # hands_on_shoulders: the skipped visit not counted


def test_the_similarity_chart_has_a_line_per_pose_with_a_score(store: Store) -> None:
    child_id = seed_analysed(store.sessions)
    with store.sessions() as db:
        report = child_report(db, child_id)
    svg = render_chart("similarity", report, {"hands_up": "Hands up"}, "en").decode()
    assert "How close the pose came" in svg and "Hands up" in svg
    assert "hands_on_shoulders" in svg  # scored in the second session only
    assert "2026-03-02" in svg and "2026-03-09" in svg


def test_charts_without_analysis_say_so_rather_than_no_trials(store: Store) -> None:
    seeded = seed(store.sessions)  # trials recorded before causes and similarity were kept
    with store.sessions() as db:
        report = child_report(db, seeded.child_id)
    assert "No failed trial with a known cause" in render_chart("causes", report, {}).decode()
    assert "No similarity measured yet" in render_chart("similarity", report, {}).decode()


def test_a_pause_still_open_when_the_session_stopped_counts_as_paused(store: Store) -> None:
    seed_analysed(store.sessions)
    with store.sessions.begin() as db:  # a crash while paused: the pause never closed
        row = db.get(SessionRow, "ana-b")
        assert row is not None and row.ended_at is not None
        row.paused_at = row.ended_at - timedelta(seconds=60)
    with store.sessions() as db:
        summary = session_summary(db, "ana-b")
    assert (summary.paused_s, summary.duration_s) == (60.0, 4 * 60 - 60.0)


def test_a_csv_cell_that_would_run_as_a_formula_is_kept_as_text(store: Store) -> None:
    child_id = seed_analysed(store.sessions)
    name = '=HYPERLINK("http://example.invalid","click")'
    with store.sessions.begin() as db:
        db.execute(update(TrialRow).values(overridden_by=name))
        db.execute(update(TrialRow).where(TrialRow.index == 1).values(overridden_by="@Léa"))
    with store.sessions() as db:
        text = child_trials_csv(db, child_id, {})
    rows = list(csv.DictReader(io.StringIO(text)))
    assert rows[0]["overridden_by"] == "'" + name
    assert rows[1]["overridden_by"] == "'@Léa"
    assert rows[0]["latency_s"][0].isdigit(), "numbers stay numbers"


def test_a_corrected_verdict_keeps_its_history_in_the_csv(store: Store) -> None:
    """A stored trial corrected afterwards: the data sheet's outcome is the correction, the
    first verdict and every change stay readable in the two columns after the older ones."""
    child_id = seed_analysed(store.sessions)
    session_id = "ana-a"
    at = datetime(2026, 12, 24, 10, 7, 31, tzinfo=UTC)
    correct_trial(store.sessions, session_id, 0, "incorrect", by="Ana", at=at, reason="she pointed")
    with store.sessions() as db:
        text = child_trials_csv(db, child_id, {})
    rows = list(csv.DictReader(io.StringIO(text)))
    first = next(r for r in rows if r["session"] == session_id and r["trial"] == "1")
    assert first["outcome"] == "incorrect" and first["overridden_by"] == "Ana"
    assert first["first_outcome"] == "independent_correct"
    assert first["verdict_changes"] == (
        "2026-12-24T10:07:31 Ana: independent_correct>incorrect (she pointed)"
    )
