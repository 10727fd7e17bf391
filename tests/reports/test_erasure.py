"""Erasing a child leaves no row about them, and nothing of anyone else goes."""

from __future__ import annotations

import pytest
from sqlalchemy import func, select

from server.reports.erasure import erase_child, remaining
from server.store import Store
from server.store.models import Child, ClassifierModel, PoseSample, SessionRow, TrialRow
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
