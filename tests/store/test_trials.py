"""SqlTrialStore and the session rows: what a therapist's records look like once stored."""

from __future__ import annotations

from collections.abc import Iterator
from datetime import UTC, datetime, timedelta, timezone

import pytest
from sqlalchemy.exc import IntegrityError

from server.game.session.settings import SessionSettings
from server.game.trials.records import TrialRecord
from server.library.loading import load_library
from server.library.rhymes import Rhyme
from server.paths import RHYMES_DIR
from server.snapshot import Snapshot
from server.store import Store, open_store
from server.store.trials import NotCorrectable, correct_trial
from tests.snapshots import snapshot


@pytest.fixture
def store(db_url: str) -> Iterator[Store]:
    """A migrated, open store."""
    opened = open_store(db_url)
    yield opened
    opened.close()


@pytest.fixture(scope="module")
def rhyme() -> Rhyme:
    """The study's rhyme."""
    return load_library(RHYMES_DIR).rhyme("mains-en-lair")


def _record(index: int, **changes: object) -> TrialRecord:
    start = datetime(2026, 12, 14, 9, 0, tzinfo=UTC) + timedelta(seconds=10 * index)
    values: dict[str, object] = {
        "session_id": "s1",
        "index": index,
        "line_index": index,
        "pose_id": "hands_up",
        "prompt_level": 1,
        "outcome": "prompted_correct",
        "latency_s": 2.5,
        "confidence": 0.875,
        "response_pose": "hands_up",
        "started_at": start,
        "ended_at": start + timedelta(seconds=4.25),
    }
    values.update(changes)
    return TrialRecord.model_validate(values)


def _open_session(store: Store, rhyme: Rhyme, session_id: str = "s1") -> None:
    settings = SessionSettings(child_name="Léa", rhyme_id=rhyme.id)
    store.session_log.opened(session_id, settings, rhyme, "fr")


def test_records_come_back_as_they_went_in(store: Store, rhyme: Rhyme) -> None:
    _open_session(store, rhyme)
    paris = timezone(timedelta(hours=1))
    records = [
        _record(1, outcome="no_response", latency_s=None, response_pose=None),
        _record(0, started_at=datetime(2026, 12, 14, 10, 0, tzinfo=paris)),  # same instant back
    ]
    for record in records:
        store.trials.add(record)
    assert store.trials.list("s1") == sorted(records, key=lambda r: r.index)
    assert store.trials.list("s1")[0].started_at.tzinfo is not None
    assert store.trials.list("nobody") == []


def test_an_override_replaces_the_stored_verdict(store: Store, rhyme: Rhyme) -> None:
    _open_session(store, rhyme)
    store.trials.add(_record(0, outcome="incorrect", response_pose="arms_crossed"))
    fixed = _record(
        0, outcome="prompted_correct", overridden_by="Dr Martin", override_from="incorrect"
    )
    store.trials.replace(fixed)
    assert store.trials.list("s1") == [fixed]
    with pytest.raises(KeyError):
        store.trials.replace(_record(5))


def test_a_trial_needs_its_session_and_a_free_number(store: Store, rhyme: Rhyme) -> None:
    with pytest.raises(IntegrityError):
        store.trials.add(_record(0, session_id="ghost"))
    _open_session(store, rhyme)
    store.trials.add(_record(0))
    with pytest.raises(IntegrityError):
        store.trials.add(_record(0))
    assert len(store.trials.list("s1")) == 1


def test_trials_outlive_the_connection(db_url: str, rhyme: Rhyme) -> None:
    first = open_store(db_url)
    _open_session(first, rhyme)
    first.trials.add(_record(0))
    first.close()
    second = open_store(db_url)
    try:
        assert second.trials.list("s1") == [_record(0)]
    finally:
        second.close()


def _state(status: str, line_index: int) -> Snapshot:
    return snapshot(status=status, line_index=line_index)


def test_a_session_row_follows_the_game_until_it_ends(store: Store, rhyme: Rhyme) -> None:
    log = store.session_log
    _open_session(store, rhyme)
    assert log.status("s1") == "ready"
    log.changed("s1", _state("running", 0))
    log.changed("s1", _state("paused", 2))
    point = log.resume_point("s1")
    assert (point.status, point.next_line, point.line_count) == ("paused", 2, len(rhyme.lines))
    log.changed("s1", _state("ended", 2))
    assert log.status("s1") == "ended"
    with pytest.raises(KeyError):
        log.resume_point("nobody")


def test_a_crash_leaves_sessions_interrupted_and_resumable(db_url: str, rhyme: Rhyme) -> None:
    first = open_store(db_url)
    for session_id in ("playing", "paused", "done", "unstarted"):
        _open_session(first, rhyme, session_id)
    first.session_log.changed("playing", _state("running", 1))
    first.session_log.changed("paused", _state("paused", 0))
    first.session_log.changed("done", _state("ended", 0))
    # "playing" recorded lines 0 and 1 and was killed before moving on to line 2.
    first.trials.add(_record(0, session_id="playing"))
    first.trials.add(_record(1, session_id="playing"))
    first.close()  # as a SIGKILL would: nothing marks the sessions ended

    second = open_store(db_url)
    try:
        assert sorted(second.interrupted) == ["paused", "playing"]
        log = second.session_log
        statuses = {s: log.status(s) for s in ("playing", "paused", "done", "unstarted")}
        assert statuses == {
            "playing": "interrupted",
            "paused": "interrupted",
            "done": "ended",
            "unstarted": "ready",
        }
        point = log.resume_point("playing")
        assert (point.next_line, point.trial_count) == (2, 2)
        assert log.resume_point("paused").next_line == 0
    finally:
        second.close()


def test_a_stored_trial_is_corrected_unless_its_session_may_be_playing_elsewhere(
    store: Store, rhyme: Rhyme
) -> None:
    _open_session(store, rhyme)  # "ready": another server may be running it
    store.trials.add(_record(0, outcome="incorrect"))
    at = datetime(2026, 12, 14, 11, 0, tzinfo=UTC)
    with pytest.raises(NotCorrectable, match="another server"):
        correct_trial(store.sessions, "s1", 0, "prompted_correct", by="Ana", at=at, reason="r")
    store.session_log.changed("s1", _state("ended", 0))
    with pytest.raises(KeyError, match="no trial 2"):
        correct_trial(store.sessions, "s1", 1, "prompted_correct", by="Ana", at=at, reason="r")
    fixed = correct_trial(
        store.sessions, "s1", 0, "prompted_correct", by="Ana", at=at, reason="she tried"
    )
    [back] = store.trials.list("s1")
    assert back == fixed and back.outcome == "prompted_correct"
    assert [(c.by, c.from_outcome, c.reason, c.at) for c in back.changes] == [
        ("Ana", "incorrect", "she tried", at)
    ]
