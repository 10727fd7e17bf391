"""The ABA data sheet (CSV) and the child's full JSON export."""

from __future__ import annotations

import csv
import io
import json
from datetime import UTC, datetime, timedelta

from server.reports.export import (
    CSV_HEADER,
    EXPORT_VERSION,
    child_document,
    child_trials_csv,
    session_trials_csv,
)
from server.store import Store
from tests.reports.helpers import DAY_B, SESSION_A, SESSION_B, add_session, seed

LABELS = {"hands_up": "Mains en l'air", "hands_on_head": "Sur la tête"}


def _rows(text: str) -> list[dict[str, str]]:
    reader = csv.reader(io.StringIO(text))
    header = next(reader)
    assert tuple(header) == CSV_HEADER
    return [dict(zip(header, row, strict=True)) for row in reader]


def test_the_child_sheet_has_one_row_per_trial_with_the_sheet_symbols(store: Store) -> None:
    seeded = seed(store.sessions)
    with store.sessions() as db:
        rows = _rows(child_trials_csv(db, seeded.child_id, LABELS))
    assert len(rows) == len(SESSION_A) + len(SESSION_B)
    assert [r["session"] for r in rows] == ["sess-a"] * 5 + ["sess-b"] * 4
    assert [r["outcome_code"] for r in rows[:5]] == ["+", "P", "-", "NR", "S"]
    first = rows[0]
    assert first["date"] == "2026-03-02 10:00:00"
    assert first["child_code"] == "C-017"
    assert first["rhyme"] == "mains-en-lair"
    assert (first["trial"], first["line"]) == ("1", "1")
    assert (first["target_pose"], first["target_label"]) == ("hands_up", "Mains en l'air")
    assert (first["prompt_level"], first["prompt"]) == ("0", "independent")
    assert first["latency_s"] == "1.00" and first["confidence"] == "0.900"
    assert rows[1]["target_label"] == "Sur la tête" and rows[1]["prompt"] == "gestural"
    assert rows[3]["overridden_by"] == "Dr Martin" and rows[3]["latency_s"] == ""
    assert rows[2]["target_label"] == "hands_on_shoulders"  # no label known: the id


def test_the_sheet_says_where_each_trial_started_on_the_ladder(store: Store) -> None:
    """Prompts faded across sessions: the start rung and the delay before the first prompt
    are the sheet's last columns (older trials: started independent, no delay)."""
    seeded = seed(store.sessions)
    with store.sessions() as db:
        add_session(
            db,
            "sess-faded",
            seeded.child_id,
            DAY_B + timedelta(days=7),
            [
                ("hands_up", 0, "independent_correct", 1.5),
                ("hands_on_head", 2, "prompted_correct", 2.0),
            ],
            details=[{"start_rung": 1, "delay_s": 2.0}, {"start_rung": 2, "delay_s": 0.0}],
        )
        db.commit()
        rows = _rows(session_trials_csv(db, "sess-faded", LABELS))
        older = _rows(session_trials_csv(db, "sess-b", LABELS))
    assert [(r["start_rung"], r["delay_s"]) for r in rows] == [("1", "2.0"), ("2", "0.0")]
    assert rows[0]["outcome"] == "independent_correct", "answered within the delay"
    assert {(r["start_rung"], r["delay_s"]) for r in older} == {("0", "0.0")}
    assert CSV_HEADER[-2:] == ("start_rung", "delay_s")


def test_the_session_sheet_holds_that_session_only(store: Store) -> None:
    seed(store.sessions)
    with store.sessions() as db:
        rows = _rows(session_trials_csv(db, "sess-b", LABELS))
        by_name = _rows(session_trials_csv(db, "sess-name", LABELS))
    assert [r["trial"] for r in rows] == ["1", "2", "3", "4"]
    assert {r["session"] for r in rows} == {"sess-b"}
    assert {r["child_code"] for r in by_name} == {""}  # played by name only: no code


def test_the_json_export_has_every_section(store: Store) -> None:
    seeded = seed(store.sessions)
    when = datetime(2026, 4, 1, 12, 0, tzinfo=UTC)
    with store.sessions() as db:
        document = child_document(db, seeded.child_id, exported_at=when)
    json.dumps(document)  # JSON-ready as it is
    assert document["format"] == "comptine-child-export"
    assert document["version"] == EXPORT_VERSION
    assert document["exported_at"] == "2026-04-01T12:00:00+00:00"
    assert document["child"]["code"] == "C-017" and document["child"]["display_name"] == "Léa"
    assert [s["id"] for s in document["sessions"]] == ["sess-a", "sess-b"]
    assert [t["index"] for t in document["sessions"][0]["trials"]] == [0, 1, 2, 3, 4]
    assert document["sessions"][0]["trials"][1]["outcome"] == "prompted_correct"
    assert document["sessions"][0]["settings"]["rhyme_id"] == "mains-en-lair"
    assert len(document["pose_samples"]) == 1
    assert document["pose_samples"][0]["skeleton"]["people"]
    assert [m["name"] for m in document["classifier_models"]] == ["lea-gmm"]  # not the shared one
    assert document["classifier_models"][0]["evaluation"]["accuracy"] == 0.93
