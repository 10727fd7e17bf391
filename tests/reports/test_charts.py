"""The charts: valid SVG, dated sessions, legend in words, the same bytes every time."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from server.reports.charts import CHART_NAMES, render_chart
from server.reports.stats import ChildReport, child_report
from server.store import Store
from tests.reports.helpers import seed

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
        "02/03/2026",
        "09/03/2026",
        "Independent",
        "Prompted",
        "Incorrect",
        "No response",
    ):
        assert words in english
    french = _texts(render_chart("outcomes", report, LABELS, "fr"))
    assert "Avec aide" in french and "Pas de réponse" in french


def test_pose_bars_name_the_poses(report: ChildReport) -> None:
    text = _texts(render_chart("poses", report, LABELS, "fr"))
    assert "Mains en l'air" in text and "Sur la tête" in text and "arms_forward" in text
    assert "100 %" in text


def test_progress_lines_are_dated(report: ChildReport) -> None:
    text = _texts(render_chart("progress", report, LABELS, "en"))
    assert "09/03/2026" in text and "Mean prompt level" in text and "gestural" in text


@pytest.mark.parametrize("name", CHART_NAMES)
def test_charts_are_deterministic(report: ChildReport, name: str) -> None:
    first = render_chart(name, report, LABELS, "en")
    assert first == render_chart(name, report, LABELS, "en")
    assert b"<dc:date>" not in first
    assert render_chart(name, report, LABELS, "en", "png").startswith(b"\x89PNG")
