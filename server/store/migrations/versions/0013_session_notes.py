"""The therapist's note on a session: free text kept with it, each edit a row of its own
(who, when, the text), so that its history is kept.

Sessions stored before have no note: nothing to fill in.
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

from server.store.migrations.schema import UTC_DATETIME, foreign_key, primary_key

revision: str = "0013"
down_revision: str | None = "0012"


def upgrade() -> None:
    """Create the notes' table, indexed by session."""
    op.create_table(
        "session_notes",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("session_id", sa.String(32), nullable=False),
        sa.Column("text", sa.Text(), nullable=False),
        sa.Column("written_at", UTC_DATETIME, nullable=False),
        sa.Column("written_by", sa.String(120), nullable=False),
        foreign_key("session_notes", "session_id", "sessions", ondelete="CASCADE"),
        primary_key("session_notes"),
    )
    op.create_index(op.f("ix_session_notes_session_id"), "session_notes", ["session_id"])


def downgrade() -> None:
    """Drop the table."""
    op.drop_index(op.f("ix_session_notes_session_id"), table_name="session_notes")
    op.drop_table("session_notes")
