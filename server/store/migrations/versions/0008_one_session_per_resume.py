"""A resumed session is one session: fold the sessions that resumed an interrupted one into it.

Before this revision a resume wrote a new session row (``resumed_from`` naming the
interrupted one), so a session interrupted once showed as two in the history and the
reports. Now a resume reopens the interrupted row itself. This folds each old chain into its
first session: the later rows' trials join it, numbered on; it takes the last row's status,
line, end and therapist; the time between an interruption and the resume counts as paused
(the report's duration is the time played); the later rows are deleted.
"""

from __future__ import annotations

from datetime import datetime

import sqlalchemy as sa
from alembic import op

from server.store.models import UtcDateTime

revision: str = "0008"
down_revision: str | None = "0007"

# The tables as this revision knows them (not the models, which move on).
SESSIONS = sa.table(
    "sessions",
    sa.column("id", sa.String),
    sa.column("resumed_from", sa.String),
    sa.column("status", sa.String),
    sa.column("line_index", sa.Integer),
    sa.column("therapist_id", sa.Integer),
    sa.column("server_id", sa.String),
    sa.column("created_at", UtcDateTime()),
    sa.column("started_at", UtcDateTime()),
    sa.column("ended_at", UtcDateTime()),
    sa.column("paused_at", UtcDateTime()),
    sa.column("paused_s", sa.Float),
)
TRIALS = sa.table("trials", sa.column("session_id", sa.String), sa.column("index", sa.Integer))
SAMPLES = sa.table("pose_samples", sa.column("session_id", sa.String))


def _gap_s(interrupted_at: datetime | None, went_on_at: datetime | None) -> float:
    """Seconds from an interruption to the start of the session that went on."""
    if interrupted_at is None or went_on_at is None:
        return 0.0
    return max(0.0, (went_on_at - interrupted_at).total_seconds())


def upgrade() -> None:
    """Fold every chain of resumed sessions into its first session."""
    db = op.get_bind()
    s = SESSIONS.c
    later = db.execute(
        sa.select(SESSIONS).where(s.resumed_from.is_not(None)).order_by(s.created_at, s.id)
    ).all()
    first_of: dict[str, str] = {}  # a resumed row's id -> the chain's first session
    for row in later:  # a resume is always created after the session it resumes
        first = first_of.get(row.resumed_from, row.resumed_from)
        first_of[row.id] = first
        head = db.execute(sa.select(SESSIONS).where(s.id == first)).one()
        after = db.scalar(
            sa.select(sa.func.coalesce(sa.func.max(TRIALS.c.index) + 1, 0)).where(
                TRIALS.c.session_id == first
            )
        )
        db.execute(
            sa.update(TRIALS)
            .where(TRIALS.c.session_id == row.id)
            .values(session_id=first, index=TRIALS.c.index + after)
        )
        db.execute(
            sa.update(SAMPLES).where(SAMPLES.c.session_id == row.id).values(session_id=first)
        )
        # A pause open when it was interrupted lasted until the resume too.
        gap = _gap_s(head.paused_at or head.ended_at, row.started_at or row.created_at)
        db.execute(
            sa.update(SESSIONS)
            .where(s.id == first)
            .values(
                status=row.status,
                line_index=row.line_index,
                therapist_id=row.therapist_id,
                server_id=row.server_id,
                ended_at=row.ended_at,
                paused_at=row.paused_at,
                paused_s=(head.paused_s or 0.0) + gap + (row.paused_s or 0.0),
                started_at=head.started_at or row.started_at,
            )
        )
        db.execute(sa.delete(SESSIONS).where(s.id == row.id))


def downgrade() -> None:
    """Nothing to undo: a folded session stays one session (the older code reads it)."""
