"""Migration 0011 (the programme) on a clinic's database from before it: the trials stored
then give their statuses through the real app, the child starts on the default criterion,
and the new criterion and overrides are kept from there."""

from __future__ import annotations

from pathlib import Path

from alembic import command
from sqlalchemy import Connection, text

from server.store.engine import make_engine
from server.store.migrate import alembic_config, current_revision, head_revision
from tests.conftest import fast_settings, open_client

WEEKS = ("2026-11-02", "2026-11-09", "2026-11-16")


def _old_session(db: Connection, sid: str, day: str, poses: list[tuple[str, str]]) -> None:
    """An ended session of child 1, as revision 0010 stored it, with these trials."""
    at = f"{day} 10:00:00+00:00"
    db.execute(
        text(
            "INSERT INTO sessions (id, child_id, child_name, rhyme_id, language, settings,"
            " status, line_index, line_count, created_at, started_at, ended_at, paused_s,"
            " start_line, ending) VALUES (:id, 1, 'Noé', 'mains-en-lair', 'fr', '{}', 'ended',"
            " 7, 8, :at, :at, :at, 0, 0, 'complete')"
        ),
        {"id": sid, "at": at},
    )
    for index, (pose, outcome) in enumerate(poses):
        db.execute(
            text(
                'INSERT INTO trials (session_id, "index", line_index, pose_id, prompt_level,'
                " outcome, attention, started_at, ended_at) VALUES (:sid, :i, :i, :pose, 0,"
                " :outcome, '[]', :at, :at)"
            ),
            {"sid": sid, "i": index, "pose": pose, "outcome": outcome, "at": at},
        )


def test_statuses_come_from_the_trials_stored_before_the_programme(tmp_path: Path) -> None:
    settings = fast_settings(tmp_path)
    data = tmp_path / "var"
    data.mkdir()
    engine = make_engine(f"sqlite:///{data / 'comptine.db'}")
    try:
        command.upgrade(alembic_config(engine), "0010")
        with engine.begin() as db:
            db.execute(
                text(
                    "INSERT INTO children (id, code, display_name, notes, created_at) "
                    "VALUES (1, 'C-NOE1', 'Noé', '', '2026-10-01 10:00:00+00:00')"
                )
            )
            good = [("hands_up", "independent_correct")] * 4 + [("hands_on_head", "no_response")]
            for number, day in enumerate(WEEKS):
                _old_session(db, f"old-{number}", day, good)
    finally:
        engine.dispose()

    with open_client(settings) as client:
        body = client.get("/api/children/1/programme")
        assert body.status_code == 200, body.text
        programme = body.json()
        targets = {t["gesture"]: t for t in programme["targets"]}
        assert [c["version"] for c in programme["criteria"]] == ["90%-4-3"]
        assert (targets["hands_up"]["status"], targets["hands_up"]["criterion_version"]) == (
            "mastered",
            "90%-4-3",
        )
        assert targets["hands_up"]["since"].startswith(WEEKS[2])
        assert targets["hands_on_head"]["status"] == "acquisition"
        assert targets["hands_on_head"]["why_not_yet"] == (
            "0 of 3 sessions; last session had 1 trial, 4 needed"
        )
        # The new tables take the therapist's choices on the upgraded database.
        changed = client.patch("/api/children/1", json={"mastery_criterion": "80%-5-2"})
        assert changed.status_code == 200, changed.text
        made = client.post(
            "/api/children/1/programme/overrides",
            json={"gesture": "hands_on_head", "status": "mastered", "reason": "at home"},
        )
        assert made.status_code == 201, made.text
        again = client.get("/api/children/1/programme").json()
        assert [c["version"] for c in again["criteria"]] == ["90%-4-3", "80%-5-2"]
        head = {t["gesture"]: t for t in again["targets"]}["hands_on_head"]
        assert (head["status"], head["shown_status"]) == ("acquisition", "mastered")

    engine = make_engine(f"sqlite:///{data / 'comptine.db'}")
    try:
        assert current_revision(engine) == head_revision()
    finally:
        engine.dispose()
