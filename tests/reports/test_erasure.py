"""Erasing a child leaves no row about them, and nothing of anyone else goes."""

from __future__ import annotations

from datetime import timedelta

import pytest
from sqlalchemy import func, select, update

from server.store import Store
from server.store.erasure import ChildInPlay, erase_child, remaining
from server.store.models import (
    Child,
    ClassifierModel,
    PoseSample,
    ServerInstance,
    SessionNoteRow,
    SessionRow,
    TrialRow,
    utcnow,
)
from server.store.session_notes import note_versions, write_note
from tests.reports.helpers import seed


@pytest.mark.parametrize("filed", [True, False])
def test_erasure_deletes_every_row_of_the_child_only(store: Store, filed: bool) -> None:
    seeded = seed(store.sessions, filed=filed)
    erased = erase_child(store.sessions, seeded.child_id)
    assert (erased.sessions, erased.trials, erased.pose_samples, erased.classifier_models) == (
        2,
        9,
        1,
        1,
    )
    with store.sessions() as db:
        assert set(remaining(db, seeded.child_id).values()) == {0}
        assert db.get(Child, seeded.child_id) is None
        left = set(db.scalars(select(SessionRow.id)))
        assert left == {"sess-tom", "sess-name"}  # the other child's, and the name-only one
        assert db.scalar(select(func.count()).select_from(TrialRow)) == 4 + 5
        tom_sample = db.scalars(select(PoseSample)).one()
        assert tom_sample.child_id == seeded.other_child_id and tom_sample.session_id is None
        assert [m.name for m in db.scalars(select(ClassifierModel))] == ["shared"]


def test_erasing_an_unknown_child_raises_key_error(store: Store) -> None:
    with pytest.raises(KeyError):
        erase_child(store.sessions, 12345)


def test_a_child_being_played_on_another_server_is_not_erased(store: Store) -> None:
    """Two servers on one database: B erasing a child A plays with left A's trials failing."""
    seeded = seed(store.sessions)
    with store.sessions.begin() as db:
        db.add(ServerInstance(id="server-a", name="robot-a:8000"))
        session = db.get(SessionRow, "sess-a")
        assert session is not None
        session.status, session.server_id = "running", "server-a"
    with pytest.raises(ChildInPlay, match="sess-a"):
        erase_child(store.sessions, seeded.child_id)
    with store.sessions() as db:
        assert db.get(Child, seeded.child_id) is not None, "nothing was erased"
    # Server A died long ago (no heartbeat): its row is a crash's leftover, not a game.
    with store.sessions.begin() as db:
        db.execute(update(ServerInstance).values(heartbeat_at=utcnow() - timedelta(seconds=600)))
    assert erase_child(store.sessions, seeded.child_id).sessions == 2


def test_the_notes_on_the_child_s_sessions_go_with_every_version(store: Store) -> None:
    seeded = seed(store.sessions)
    write_note(store.sessions, "sess-a", "Calm.", by="Dr Martin")
    write_note(store.sessions, "sess-a", "Calm; tired at the end.", by="Dr Martin")
    write_note(store.sessions, "sess-tom", "Tom's note.", by="Dr Martin")
    write_note(store.sessions, "sess-name", "A named child's note.", by="Dr Martin")
    erased = erase_child(store.sessions, seeded.child_id)
    assert erased.session_notes == 2
    with store.sessions() as db:
        assert remaining(db, seeded.child_id)["session_notes"] == 0
        assert db.scalar(select(func.count()).select_from(SessionNoteRow)) == 2
        assert [v.text for v in note_versions(db, "sess-tom")] == ["Tom's note."]
        assert [v.text for v in note_versions(db, "sess-name")] == ["A named child's note."]
