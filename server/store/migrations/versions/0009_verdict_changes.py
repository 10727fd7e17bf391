"""Every change of a trial's verdict kept with the trial: who, when, from what, to what, why.

Before this revision a trial held only the last override (who, and the verdict replaced): a
second change lost the first, and an undo could not say what it undid.
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision: str = "0009"
down_revision: str | None = "0008"


def upgrade() -> None:
    """Add the changes, empty for older trials (their one override stays in its columns)."""
    with op.batch_alter_table("trials") as batch:
        batch.add_column(
            sa.Column("changes", sa.JSON(), nullable=False, server_default=sa.text("'[]'"))
        )


def downgrade() -> None:
    """Drop the changes."""
    with op.batch_alter_table("trials") as batch:
        batch.drop_column("changes")
