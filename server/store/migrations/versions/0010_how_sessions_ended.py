"""How a session ended, and its interruptions kept apart from its pauses.

Before this revision a session stopped at line 4 of 8 read "ended" like a complete one, a
session interrupted by a crash and resumed was charted like any other, and the time between
the crash and the resume counted as paused, which the dashboard never showed.
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision: str = "0010"
down_revision: str | None = "0009"


def _columns() -> list[sa.Column[object]]:
    """The ending (null for older sessions: not known), the interruptions and their time (0
    for older sessions: a resumed one's wait stays in its paused time)."""
    return [
        sa.Column("ending", sa.String(16), nullable=True),
        sa.Column("interruptions", sa.Integer(), nullable=False, server_default=sa.text("0")),
        sa.Column("interrupted_s", sa.Double(), nullable=False, server_default=sa.text("0")),
    ]


def upgrade() -> None:
    """Add the three columns."""
    with op.batch_alter_table("sessions") as batch:
        for column in _columns():
            batch.add_column(column)


def downgrade() -> None:
    """Drop the three columns."""
    with op.batch_alter_table("sessions") as batch:
        for column in reversed(_columns()):
            batch.drop_column(column.name)
