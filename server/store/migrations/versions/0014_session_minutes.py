"""A child's session length: the time cap of their planned sessions.

Before this revision every plan was capped at the default ten minutes: a child without the
setting (every child stored before) keeps it (null).
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision: str = "0014"
down_revision: str | None = "0013"


def upgrade() -> None:
    """Add the column."""
    with op.batch_alter_table("children") as batch:
        batch.add_column(sa.Column("session_minutes", sa.Integer(), nullable=True))


def downgrade() -> None:
    """Drop the column."""
    with op.batch_alter_table("children") as batch:
        batch.drop_column("session_minutes")
