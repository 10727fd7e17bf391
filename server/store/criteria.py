"""A child's mastery criterion over time: each change kept with its date and who made it.

Which criterion a change may choose, and what holds before the first, are the reports'
(server/reports/mastery.py); here are only the rows. Takes an open database session
(:data:`server.store.engine.DbSession`), so that a change is written in the transaction that
changes the child's other settings and a report reads everything in one. Blocking.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from dataclasses import dataclass
from datetime import datetime

from sqlalchemy import select
from sqlalchemy.orm import Session

from server.store.models import MasteryCriterionRow, utcnow

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class CriterionSetting:
    """A criterion's figures and name, as chosen (see server/reports/mastery.py's Criterion).

    Attributes:
        version: its name, e.g. 90%-4-3.
        share: the least share of a session's scored trials independent correct.
        min_trials: the least scored trials a session needs to count.
        sessions: how many such sessions in a row.
    """

    version: str
    share: float
    min_trials: int
    sessions: int


@dataclass(frozen=True)
class CriterionChange:
    """One change of a child's criterion: what was chosen, from when, by whom."""

    setting: CriterionSetting
    changed_at: datetime
    changed_by: str


def _change(row: MasteryCriterionRow) -> CriterionChange:
    setting = CriterionSetting(row.version, row.share, row.min_trials, row.sessions)
    return CriterionChange(setting, row.changed_at, row.changed_by)


def criterion_changes(db: Session, child_id: int) -> list[CriterionChange]:
    """The child's changes of criterion, oldest first (none: never changed)."""
    rows = db.scalars(
        select(MasteryCriterionRow)
        .where(MasteryCriterionRow.child_id == child_id)
        .order_by(MasteryCriterionRow.changed_at, MasteryCriterionRow.id)
    )
    return [_change(row) for row in rows]


def current_versions(db: Session, child_ids: Iterable[int]) -> dict[int, str]:
    """The version each child chose last; a child who never chose is left out."""
    ids = list(child_ids)
    if not ids:
        return {}
    rows = db.execute(
        select(MasteryCriterionRow.child_id, MasteryCriterionRow.version)
        .where(MasteryCriterionRow.child_id.in_(ids))
        .order_by(MasteryCriterionRow.changed_at, MasteryCriterionRow.id)
    )
    # Oldest first: the last row of each child wins.
    found: dict[int, str] = {}
    for child_id, version in rows:
        found[child_id] = version
    return found


def change_criterion(db: Session, child_id: int, setting: CriterionSetting, *, by: str) -> bool:
    """Choose ``setting`` for the child from now on, unless it is the one chosen already.

    Args:
        db: an open session, in the transaction that changes the child.
        child_id: the child (who must exist).
        setting: the criterion chosen.
        by: the therapist's name, kept with the change.

    Returns:
        Whether a change was recorded (False: the same criterion was chosen again).
    """
    changes = criterion_changes(db, child_id)
    if changes and changes[-1].setting == setting:
        return False
    db.add(
        MasteryCriterionRow(
            child_id=child_id,
            version=setting.version,
            share=setting.share,
            min_trials=setting.min_trials,
            sessions=setting.sessions,
            changed_at=utcnow(),
            changed_by=by,
        )
    )
    logger.info("child %s: mastery criterion %s from now on", child_id, setting.version)
    return True
