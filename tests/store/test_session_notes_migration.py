"""Migration 0013 (the therapist's session notes) on a clinic's database at 0012: a session
stored then takes a note through the real app, its versions kept, and its printed summary
shows it."""

from __future__ import annotations

from pathlib import Path

from alembic import command
from sqlalchemy import text

from server.store.engine import make_engine
from server.store.migrate import alembic_config, current_revision, head_revision
from tests.conftest import fast_settings, open_client

AT = "2026-11-02 10:00:00+00:00"


def test_a_session_stored_at_0012_takes_a_note_after_the_upgrade(tmp_path: Path) -> None:
    settings = fast_settings(tmp_path)
    data = tmp_path / "var"
    data.mkdir()
    engine = make_engine(f"sqlite:///{data / 'comptine.db'}")
    try:
        command.upgrade(alembic_config(engine), "0012")
        with engine.begin() as db:
            db.execute(
                text(
                    "INSERT INTO children (id, code, display_name, notes, created_at) "
                    "VALUES (1, 'C-NOE1', 'Noé', '', :at)"
                ),
                {"at": AT},
            )
            db.execute(
                text(
                    "INSERT INTO sessions (id, child_id, child_name, rhyme_id, language, settings,"
                    " status, line_index, line_count, created_at, started_at, ended_at, paused_s,"
                    " start_line, ending, interruptions, interrupted_s) VALUES ('old-1', 1, 'Noé',"
                    " 'mains-en-lair', 'fr', '{}', 'ended', 0, 8, :at, :at, :at, 0, 0,"
                    " 'complete', 0, 0)"
                ),
                {"at": AT},
            )
            db.execute(
                text(
                    'INSERT INTO trials (session_id, "index", line_index, pose_id, prompt_level,'
                    " start_rung, delay_s, outcome, attention, started_at, ended_at, changes)"
                    " VALUES ('old-1', 0, 0, 'hands_up', 1, 1, 2.0, 'prompted_correct', '[]',"
                    " :at, :at, '[]')"
                ),
                {"at": AT},
            )
    finally:
        engine.dispose()

    with open_client(settings) as client:
        empty = client.get("/api/history/old-1/note")
        assert empty.status_code == 200, empty.text
        assert (empty.json()["text"], empty.json()["versions"]) == ("", [])
        for words in ("Calm today.", "Calm today; tired after line 6."):
            saved = client.put("/api/history/old-1/note", json={"text": words})
            assert saved.status_code == 200, saved.text
        note = client.get("/api/history/old-1/note").json()
        assert note["text"] == "Calm today; tired after line 6."
        assert [v["text"] for v in note["versions"]] == [
            "Calm today.",
            "Calm today; tired after line 6.",
        ]
        assert note["written_by"] == note["versions"][-1]["written_by"] != ""
        page = client.get("/reports/sessions/old-1?lang=en")
        assert page.status_code == 200 and "Calm today; tired after line 6." in page.text

    engine = make_engine(f"sqlite:///{data / 'comptine.db'}")
    try:
        assert current_revision(engine) == head_revision()
    finally:
        engine.dispose()
