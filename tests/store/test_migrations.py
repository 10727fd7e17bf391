"""Migrations from an empty database to head, on a real file (and PostgreSQL when given)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from alembic import command
from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from sqlalchemy import Connection, Engine, inspect, text

from server.cli import main
from server.config import Settings
from server.store.engine import make_engine
from server.store.migrate import alembic_config, current_revision, head_revision, upgrade
from server.store.models import Base

TABLES = {
    "therapists",
    "children",
    "sessions",
    "trials",
    "pose_samples",
    "classifier_models",
    "api_tokens",
    "login_sessions",
    "device_pairings",
    "server_instances",
    "login_failures",
    "child_grants",
}


@pytest.fixture
def engine(db_url: str) -> Iterator[Engine]:
    """An engine on the test's empty database, disposed of after the test."""
    engine = make_engine(db_url)
    yield engine  # pytest runs the rest whatever the test did
    engine.dispose()


def test_upgrade_from_empty_creates_every_table(engine: Engine) -> None:
    assert current_revision(engine) is None
    before, after = upgrade(engine)
    assert (before, after) == (None, head_revision())
    assert TABLES | {"alembic_version"} <= set(inspect(engine).get_table_names())
    # A second start-up finds nothing to do.
    assert upgrade(engine) == (after, after)


def test_the_migrations_build_exactly_the_models(engine: Engine) -> None:
    upgrade(engine)
    with engine.connect() as connection:
        diff = compare_metadata(MigrationContext.configure(connection), Base.metadata)
    assert diff == []


def test_downgrade_to_empty_and_back(engine: Engine) -> None:
    upgrade(engine)
    command.downgrade(alembic_config(engine), "base")
    assert set(inspect(engine).get_table_names()) <= {"alembic_version"}
    upgrade(engine)
    assert set(inspect(engine).get_table_names()) >= TABLES


def test_a_sqlite_file_is_in_wal_mode_with_foreign_keys_on(tmp_path: Path) -> None:
    path = tmp_path / "deep" / "comptine.db"  # the folder is created
    engine = make_engine(f"sqlite:///{path}")
    try:
        upgrade(engine)
        with engine.connect() as connection:
            assert connection.execute(text("PRAGMA journal_mode")).scalar() == "wal"
            assert connection.execute(text("PRAGMA foreign_keys")).scalar() == 1
    finally:
        engine.dispose()
    assert path.is_file()


def test_comptine_db_upgrade(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    url = f"sqlite:///{tmp_path / 'clinic.db'}"
    assert main(["db", "upgrade", "--url", url]) == 0
    assert f"upgraded from empty to {head_revision()}" in capsys.readouterr().out
    assert main(["db", "upgrade", "--url", url]) == 0
    assert "already at revision" in capsys.readouterr().out


def test_comptine_db_upgrade_uses_the_data_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setenv("COMPTINE_DATA_DIR", str(tmp_path / "var"))
    monkeypatch.delenv("COMPTINE_DATABASE_URL", raising=False)
    assert main(["db", "upgrade"]) == 0
    assert "upgraded from empty" in capsys.readouterr().out
    assert (tmp_path / "var" / "comptine.db").is_file()


def test_a_database_url_setting_wins_over_the_data_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("COMPTINE_DATA_DIR", str(tmp_path / "var"))
    monkeypatch.delenv("COMPTINE_DATABASE_URL", raising=False)
    assert Settings().store_url() == f"sqlite:///{(tmp_path / 'var' / 'comptine.db').resolve()}"
    monkeypatch.setenv("COMPTINE_DATABASE_URL", "postgresql+psycopg://u:secret@db/comptine")
    settings = Settings()
    assert settings.store_url() == "postgresql+psycopg://u:secret@db/comptine"
    assert "secret" not in repr(settings)


def test_roles_come_to_a_database_made_before_them(db_url: str) -> None:
    """The bootstrap admin stays an admin, every other account becomes a therapist, and a
    child goes to the therapist of their first session (a child with none to no one)."""
    engine = make_engine(db_url)
    try:
        command.upgrade(alembic_config(engine), "0006")
        now = "2026-12-01 10:00:00+00:00"
        later = "2026-12-02 10:00:00+00:00"
        with engine.begin() as db:
            for id_, username in ((1, "admin"), (2, "ana"), (3, "ben")):
                db.execute(
                    text(
                        "INSERT INTO therapists (id, name, username, password_hash, "
                        "must_change_password, active, created_at) "
                        "VALUES (:id, :u, :u, '', false, true, :at)"
                    ),
                    {"id": id_, "u": username, "at": now},
                )
            for id_, code in ((1, "C-AAAA"), (2, "C-BBBB")):
                db.execute(
                    text(
                        "INSERT INTO children (id, code, display_name, notes, created_at) "
                        "VALUES (:id, :code, :code, '', :at)"
                    ),
                    {"id": id_, "code": code, "at": now},
                )
            for sid, therapist, at in (("s2", 3, later), ("s1", 2, now)):
                db.execute(
                    text(
                        "INSERT INTO sessions (id, child_id, therapist_id, child_name, rhyme_id,"
                        " language, settings, status, line_index, line_count, created_at, "
                        "paused_s, start_line) VALUES (:id, 1, :t, 'x', 'r', 'fr', '{}', "
                        "'ended', 0, 8, :at, 0, 0)"
                    ),
                    {"id": sid, "t": therapist, "at": at},
                )
        upgrade(engine)
        with engine.connect() as db:
            roles = {r[0]: r[1] for r in db.execute(text("SELECT username, role FROM therapists"))}
            owners = {r[0]: r[1] for r in db.execute(text("SELECT code, owner_id FROM children"))}
            kept = db.execute(text("SELECT count(*) FROM sessions")).scalar()
        assert kept == 2, "the sessions outlive the children table's rebuild"
        assert roles == {"admin": "admin", "ana": "therapist", "ben": "therapist"}
        assert owners == {"C-AAAA": 2, "C-BBBB": None}
    finally:
        engine.dispose()


def _old_session(db: Connection, sid: str, **row: object) -> None:
    values = {
        "resumed_from": None,
        "status": "interrupted",
        "line_index": 0,
        "created_at": "2026-12-01 10:00:00+00:00",
        "started_at": "2026-12-01 10:00:00+00:00",
        "ended_at": None,
        "paused_s": 0.0,
        **row,
    }
    db.execute(
        text(
            "INSERT INTO sessions (id, child_name, rhyme_id, language, settings, status,"
            " line_index, line_count, created_at, started_at, ended_at, paused_s, start_line,"
            " resumed_from) VALUES (:id, 'x', 'r', 'fr', '{}', :status, :line_index, 8,"
            " :created_at, :started_at, :ended_at, :paused_s, 0, :resumed_from)"
        ),
        {"id": sid, **values},
    )


def _old_trials(db: Connection, sid: str, lines: range) -> None:
    for index, line in enumerate(lines):
        db.execute(
            text(
                'INSERT INTO trials (session_id, "index", line_index, pose_id, prompt_level,'
                " outcome, attention, started_at, ended_at) VALUES (:sid, :i, :line, 'p', 0,"
                " 'independent_correct', '[]', '2026-12-01 10:00:00+00:00',"
                " '2026-12-01 10:00:00+00:00')"
            ),
            {"sid": sid, "i": index, "line": line},
        )


def test_a_session_resumed_before_resumes_kept_the_id_becomes_one_session(db_url: str) -> None:
    """Issue 21 point 1 for data stored before: a chain a -> b -> c (each resumed the one
    before) is folded into a: every trial, numbered on; the last one's end; the hours it
    stood interrupted counted as paused, so its duration is the time played."""
    engine = make_engine(db_url)
    try:
        command.upgrade(alembic_config(engine), "0007")
        with engine.begin() as db:
            _old_session(db, "a", line_index=2, ended_at="2026-12-01 10:05:00+00:00")
            _old_trials(db, "a", range(2))
            _old_session(
                db,
                "b",
                resumed_from="a",
                line_index=5,
                created_at="2026-12-01 12:00:00+00:00",
                started_at="2026-12-01 12:00:00+00:00",
                ended_at="2026-12-01 12:03:00+00:00",
                paused_s=10.0,
            )
            _old_trials(db, "b", range(2, 5))
            _old_session(
                db,
                "c",
                resumed_from="b",
                status="ended",
                line_index=7,
                created_at="2026-12-01 13:00:00+00:00",
                started_at="2026-12-01 13:00:00+00:00",
                ended_at="2026-12-01 13:02:00+00:00",
            )
            _old_trials(db, "c", range(5, 8))
            _old_session(db, "alone", status="ended", created_at="2026-12-02 10:00:00+00:00")
        upgrade(engine)
        with engine.connect() as db:
            sessions = db.execute(
                text("SELECT id, status, line_index, paused_s FROM sessions ORDER BY id")
            ).all()
            trials = db.execute(
                text('SELECT session_id, "index", line_index FROM trials ORDER BY "index"')
            ).all()
        # Interrupted 10:05 to 12:00 and 12:03 to 13:00, and b's own 10 s of pause: played
        # 5 + 3 + 2 minutes less those 10 s, from 10:00 to 13:02.
        assert [tuple(r) for r in sessions] == [
            ("a", "ended", 7, 6900 + 10.0 + 3420),
            ("alone", "ended", 0, 0.0),
        ]
        assert [tuple(r) for r in trials] == [("a", i, i) for i in range(8)]
    finally:
        engine.dispose()
