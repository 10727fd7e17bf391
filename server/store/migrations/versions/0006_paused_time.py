"""A session's paused time, so its duration can leave the pauses out."""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

from server.store.migrations.schema import UTC_DATETIME

revision: str = "0006"
down_revision: str | None = "0005"


def upgrade() -> None:
    """Add the paused seconds (0 for older sessions: their pauses were not kept) and when
    the current pause began."""
    with op.batch_alter_table("sessions") as batch:
        batch.add_column(
            sa.Column("paused_s", sa.Double(), nullable=False, server_default=sa.text("0"))
        )
        batch.add_column(sa.Column("paused_at", UTC_DATETIME, nullable=True))


def downgrade() -> None:
    """Drop the two columns."""
    with op.batch_alter_table("sessions") as batch:
        batch.drop_column("paused_at")
        batch.drop_column("paused_s")
