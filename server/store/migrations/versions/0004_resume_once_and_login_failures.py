"""Several servers on one database: a session resumes once (a unique ``resumed_from``), and
failed logins are counted in the database (a restart or another server keeps the lockout).
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

from server.store.migrations.schema import UTC_DATETIME, primary_key

revision: str = "0004"
down_revision: str | None = "0003"

# Two servers may have resumed one session before this constraint: the later ones let go.
KEEP_FIRST_RESUME = sa.text(
    "UPDATE sessions SET resumed_from = NULL WHERE resumed_from IS NOT NULL AND EXISTS ("
    "SELECT 1 FROM sessions AS earlier WHERE earlier.resumed_from = sessions.resumed_from "
    "AND (earlier.created_at < sessions.created_at "
    "OR (earlier.created_at = sessions.created_at AND earlier.id < sessions.id)))"
)


def upgrade() -> None:
    """Make ``sessions.resumed_from`` unique; add the login failures table."""
    op.execute(KEEP_FIRST_RESUME)
    with op.batch_alter_table("sessions") as batch:
        batch.create_unique_constraint(op.f("uq_sessions_resumed_from"), ["resumed_from"])
    op.create_table(
        "login_failures",
        sa.Column("key", sa.String(200), nullable=False),
        sa.Column("window_start", UTC_DATETIME, nullable=False),
        sa.Column("failures", sa.Integer(), nullable=False),
        sa.Column("locked_until", UTC_DATETIME, nullable=True),
        sa.Column("lockouts", sa.Integer(), nullable=False),
        primary_key("login_failures", "key"),
    )


def downgrade() -> None:
    """Drop the login failures table and the constraint."""
    op.drop_table("login_failures")
    with op.batch_alter_table("sessions") as batch:
        batch.drop_constraint(op.f("uq_sessions_resumed_from"), type_="unique")
