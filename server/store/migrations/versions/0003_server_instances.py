"""Servers sharing a database: each server process has a row with a heartbeat, and each
session names the server running it, so a start-up sweeps only dead servers' sessions.
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

from server.store.migrations.schema import UTC_DATETIME, primary_key

revision: str = "0003"
down_revision: str | None = "0002"


def upgrade() -> None:
    """Add the server instances table and the sessions' server column."""
    op.create_table(
        "server_instances",
        sa.Column("id", sa.String(32), nullable=False),
        sa.Column("name", sa.String(120), nullable=False),
        sa.Column("started_at", UTC_DATETIME, nullable=False),
        sa.Column("heartbeat_at", UTC_DATETIME, nullable=False),
        primary_key("server_instances"),
    )
    # Older rows keep a null server: any start-up counts them as a dead server's.
    with op.batch_alter_table("sessions") as batch:
        batch.add_column(sa.Column("server_id", sa.String(32), nullable=True))


def downgrade() -> None:
    """Drop the sessions' server column and the server instances table."""
    with op.batch_alter_table("sessions") as batch:
        batch.drop_column("server_id")
    op.drop_table("server_instances")
