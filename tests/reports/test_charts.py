"""The charts: valid SVG, dated sessions, legend in words, the same bytes every time, counts on
every bar, small samples marked, similarity points that never hide each other."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from server.reports.charts import CHART_NAMES, COLOURS, dodge, forget_charts, render_chart
from server.reports.stats import ChildReport, child_report
from server.store import Store
from server.store.models import Child
from tests.reports.helpers import DAY_A, DAY_B, add_session, seed

SVG = "{http://www.w3.org/2000/svg}"
LABELS = {"hands_up": "Mains en l'air", "hands_on_head": "Sur la tête"}


def _texts(svg: bytes) -> str:
    root = ET.fromstring(svg)
    assert root.tag == f"{SVG}svg"
    return " ".join("".join(node.itertext()) for node in root.iter(f"{SVG}text"))


@pytest.fixture
def report(store: Store) -> ChildReport:
    seeded = seed(store.sessions)
    with store.sessions() as db:
        return child_report(db, seeded.child_id)


def test_outcome_bars_are_dated_with_a_worded_legend(report: ChildReport) -> None:
    english = _texts(render_chart("outcomes", report, LABELS, "en"))
    for words in (
        "2026-03-02",  # as the report's tables write a day in English (issue 28, point 7)
        "2026-03-09",
        "Independent",
        "Prompted",
        "Incorrect",
        "No response",
    ):
        assert words in english
    french = _texts(render_chart("outcomes", report, LABELS, "fr"))
    assert "Avec aide" in french and "Pas de réponse" in french and "02/03/2026" in french


def test_pose_bars_name_the_poses(report: ChildReport) -> None:
    text = _texts(render_chart("poses", report, LABELS, "fr"))
    assert "Mains en l'air" in text and "Sur la tête" in text and "arms_forward" in text
    assert "100 %" in text


def test_progress_lines_are_dated(report: ChildReport) -> None:
    text = _texts(render_chart("progress", report, LABELS, "en"))
    assert "2026-03-09" in text and "Mean prompt level" in text and "gestural" in text


@pytest.mark.parametrize("name", CHART_NAMES)
def test_charts_are_deterministic(report: ChildReport, name: str) -> None:
    first = render_chart(name, report, LABELS, "en")
    forget_charts()  # drawn again, not handed out from the charts kept
    assert first == render_chart(name, report, LABELS, "en")
    assert b"<dc:date>" not in first
    assert render_chart(name, report, LABELS, "en", "png").startswith(b"\x89PNG")


# Issue 21 point 6: counts on every bar, small samples marked, similarity points apart.

XLINK = "{http://www.w3.org/1999/xlink}"
EIGHT = ["hands_up", "hands_on_head", "hands_on_shoulders", "arms_forward"] * 2


def _short_and_full(store: Store, *, similar: bool = False) -> ChildReport:
    """A child with a session of 2 trials then one of 8 (half of them failed, a cause each);
    with ``similar``, one session only, every pose held 90 % alike."""
    with store.sessions.begin() as db:
        child = Child(code="C-030", display_name="Noé")
        db.add(child)
        db.flush()
        failed = {"cause": "attempted", "similarity": 0.9 if similar else 0.4}
        trials = [
            (
                pose,
                0 if i % 2 == 0 else 3,
                "independent_correct" if i % 2 == 0 else "incorrect",
                1.0 if i % 2 == 0 else None,
            )
            for i, pose in enumerate(EIGHT)
        ]
        details = [{"similarity": 0.9} if i % 2 == 0 else failed for i in range(8)]
        if not similar:
            add_session(db, "short", child.id, DAY_A, trials[:2], details=details[:2])
        add_session(db, "full", child.id, DAY_B, trials, details=details)
        child_id = child.id
    with store.sessions() as db:
        return child_report(db, child_id)


def _groups(svg: bytes, prefix: str) -> dict[str, ET.Element]:
    root = ET.fromstring(svg)
    return {g.get("id", ""): g for g in root.iter(f"{SVG}g") if g.get("id", "").startswith(prefix)}


def test_every_outcome_bar_says_how_many_trials_it_is(store: Store) -> None:
    report = _short_and_full(store)
    text = _texts(render_chart("outcomes", report, LABELS, "en"))
    assert "n=2" in text and "n=8" in text
    assert "Small sample: fewer than 5 trials" in " ".join(text.split())
    french = " ".join(_texts(render_chart("outcomes", report, LABELS, "fr")).split())
    assert "Petit échantillon : moins de 5 essais" in french


def test_a_small_sample_is_lighter_and_framed_with_dashes(store: Store) -> None:
    report = _short_and_full(store)
    svg = render_chart("outcomes", report, LABELS, "en")
    frames = _groups(svg, "small-outcomes-")
    assert list(frames) == ["small-outcomes-0"]  # the 2-trial session, not the 8-trial one
    (outline,) = frames["small-outcomes-0"].iter(f"{SVG}path")
    assert "stroke-dasharray" in outline.get("style", "")
    # The 2-trial session's green is mixed with white; the 8-trial one keeps the full colour.
    full = COLOURS["independent_correct"].lower()
    light = "#99d8c7"  # 60 % of white into #009E73
    assert f"fill: {full}" in svg.decode() and f"fill: {light}" in svg.decode()
    assert not _groups(render_chart("outcomes", report, LABELS, "en"), "small-outcomes-1")


def test_pose_and_cause_bars_carry_their_counts_and_mark_small_ones(store: Store) -> None:
    report = _short_and_full(store)
    poses = render_chart("poses", report, LABELS, "en")
    text = _texts(poses)
    assert "100 % (3 of 3)" in text  # hands_up: once in the short session, twice in the full
    assert "0 % (0 of 2)" in text  # arms_forward: in the full session only, twice
    assert set(_groups(poses, "small-poses-")) == {f"small-poses-{i}" for i in range(4)}
    causes = render_chart("causes", report, LABELS, "en")
    lines = " ".join(_texts(causes).split())
    assert "1 of 2" in lines and "4 of 8" in lines  # failed of scored, per session
    assert "2 of 2" in lines  # arms_forward failed both times it was played
    assert list(_groups(causes, "small-causes-session-")) == ["small-causes-session-0"]


def test_one_session_s_poses_sit_side_by_side_not_on_top(store: Store) -> None:
    report = _short_and_full(store, similar=True)
    assert len(report.sessions) == 1
    svg = render_chart("similarity", report, LABELS, "en")
    points = {}
    for gid, group in _groups(svg, "similarity-").items():
        (mark,) = group.iter(f"{SVG}use")
        points[gid] = (float(mark.get("x", "nan")), float(mark.get("y", "nan")))
    assert len(points) == 4
    assert len({y for _, y in points.values()}) == 1  # all 90 %
    xs = sorted(x for x, _ in points.values())
    assert all(b - a > 20 for a, b in zip(xs, xs[1:], strict=False)), xs  # points apart
    text = _texts(svg)
    assert "Mains en l'air (n=2)" in text  # the mean is over two trials


def test_dodge_spreads_the_points_of_a_session_evenly_and_leaves_one_alone() -> None:
    assert dodge(0, 1) == 0.0
    places = [dodge(i, 4) for i in range(4)]
    assert places == sorted(places) and abs(places[0] + places[-1]) < 1e-9
    assert max(places) - min(places) <= 0.6


def test_a_chart_is_drawn_once_for_the_same_figures(store: Store) -> None:
    report = _short_and_full(store)
    forget_charts()
    first = render_chart("outcomes", report, LABELS, "en")
    assert render_chart("outcomes", report, LABELS, "en") is first  # kept, not redrawn
    assert render_chart("outcomes", report, LABELS, "fr") != first  # other words, other chart
    forget_charts()
    again = render_chart("outcomes", report, LABELS, "en")
    assert again == first and again is not first  # drawn anew, the same bytes
