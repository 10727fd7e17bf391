"""Each target's course (issue 31 point 5): the status after every session is the
programme's own, the phase lines fall on the sessions that changed it, the mastered count
is cumulative, and the charts say it in words, counts and line styles."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from datetime import timedelta

import pytest

from server.reports.charts import render_chart
from server.reports.programme import programme_of
from server.reports.stats import ChildReport, child_report
from server.reports.trends import trends
from server.reports.views import report_json
from server.store import Store
from server.store.models import MasteryCriterionRow
from server.store.target_overrides import add_override
from tests.reports.programme_seed import FIRST_DAY, seed_programme, session_id

SVG = "{http://www.w3.org/2000/svg}"
LABELS = {"hands_up": "Hands up", "hands_on_head": "Hands on head"}


def _report(store: Store, child_id: int) -> ChildReport:
    with store.sessions() as db:
        return child_report(db, child_id)


@pytest.fixture
def child_id(store: Store) -> int:
    return seed_programme(store.sessions)


def _phases(report: ChildReport, gesture: str) -> list[tuple[str, str]]:
    course = next(c for c in trends(report).targets if c.target.gesture == gesture)
    return [(p.session_id, p.status) for p in course.phases]


def test_each_status_change_falls_on_the_session_that_made_it(store: Store, child_id: int) -> None:
    report = _report(store, child_id)
    assert _phases(report, "hands_up") == [
        (session_id(1), "baseline"),
        (session_id(2), "acquisition"),
        (session_id(5), "mastered"),  # 90 % in sessions 3, 4 and 5
        (session_id(6), "maintenance"),  # its first probe
    ]
    assert _phases(report, "hands_on_shoulders")[-1] == (session_id(5), "acquisition")
    assert _phases(report, "arms_forward") == [
        (session_id(1), "baseline"),
        (session_id(2), "acquisition"),
    ]
    head = next(c for c in trends(report).targets if c.target.gesture == "hands_on_head")
    assert [p.start_rung for p in head.points] == [3, 3, 2, 2, 1, 0]
    assert [(p.independent, p.scored) for p in head.points][:2] == [(0, 5), (1, 5)]
    counted = trends(report).mastered
    assert [c.mastered for c in counted] == [0, 0, 1, 1, 2, 2]  # never falls
    assert [c.held for c in counted] == [0, 0, 1, 1, 1, 1]  # shoulders went back


def test_the_last_statuses_are_the_programme_s_under_a_changed_criterion(
    store: Store, child_id: int
) -> None:
    # The looser criterion from before session 4: hands_on_head's 80 %, 100 % then counts.
    with store.sessions.begin() as db:
        db.add(
            MasteryCriterionRow(
                child_id=child_id,
                version="80%-5-2",
                share=0.8,
                min_trials=5,
                sessions=2,
                changed_at=FIRST_DAY + timedelta(weeks=3) - timedelta(days=1),
                changed_by="Dr Martin",
            )
        )
    report = _report(store, child_id)
    with store.sessions() as db:
        programme = programme_of(db, child_id)
    courses = {c.target.gesture: c for c in trends(report).targets}
    for view in programme.targets:
        course = courses[view.target.gesture]
        assert course.points[-1].status == view.target.status
        assert course.phases[-1].date == view.target.since
    assert _phases(report, "hands_on_head")[-2:] == [
        (session_id(5), "mastered"),  # 80 % in session 4, 100 % in 5: two in a row
        (session_id(6), "maintenance"),
    ]


def test_the_targets_chart_draws_phase_lines_counts_and_the_rung(
    store: Store, child_id: int
) -> None:
    svg = render_chart("targets", _report(store, child_id), LABELS, "en")
    root = ET.fromstring(svg)
    text = " ".join("".join(n.itertext()) for n in root.iter(f"{SVG}text"))
    for words in ("baseline", "acquisition", "mastered", "maintenance", "5/5", "0/1", "2/5"):
        assert words in text
    assert "Hands up: maintenance since 2026-10-12" in text
    assert "Starting rung" in text and "Status changed" in text and "3 model / physical" in text
    ids = {node.get("id") for node in root.iter()}
    # Hands up changed status three times after its baseline: three lines, and no fourth.
    assert {"phase-hands_up-1", "phase-hands_up-2", "phase-hands_up-3"} <= ids
    assert "phase-hands_up-4" not in ids
    assert {"independent-hands_up", "start-rung-hands_up", "phase-hands_on_shoulders-4"} <= ids
    french = render_chart("targets", _report(store, child_id), LABELS, "fr")
    assert "maîtrisé" in french.decode() and "Aide de départ" in french.decode()


def test_the_mastered_chart_counts_and_shows_a_target_gone_back(
    store: Store, child_id: int
) -> None:
    svg = render_chart("mastered", _report(store, child_id), LABELS, "en")
    root = ET.fromstring(svg)
    text = " ".join("".join(n.itertext()) for n in root.iter(f"{SVG}text"))
    assert "0 of 4" in text and "2 of 4" in text and "n=20" in text
    ids = {node.get("id") for node in root.iter()}
    assert {"mastered-count", "targets-scored", "mastered-held"} <= ids


def test_the_report_says_each_target_and_its_override(store: Store, child_id: int) -> None:
    add_override(
        store.sessions, child_id, "arms_forward", "mastered", "does it at home", by="Dr Martin"
    )
    report = _report(store, child_id)
    payload = report_json(report, LABELS, language="en")["programme"]
    targets = {t["gesture"]: t for t in payload["targets"]}
    arms = targets["arms_forward"]
    assert (arms["status"], arms["shown_status"]) == ("acquisition", "mastered")
    assert "Dr Martin" in arms["override"]["text"] and "does it at home" in arms["override"]["text"]
    assert targets["hands_on_head"]["why_text"] == (
        "2 of 3 sessions"  # 100 % in sessions 5 and 6
    )
    assert [p["status"] for p in targets["hands_up"]["phases"]] == [
        "baseline",
        "acquisition",
        "mastered",
        "maintenance",
    ]
    assert [c["mastered"] for c in payload["mastered"]] == [0, 0, 1, 1, 2, 2]
    svg = render_chart("targets", report, LABELS, "en").decode()
    assert "(set to mastered by the therapist)" in svg
