"""Why a trial failed and how close it came: a trial's cause, similarity, the fix to name, and
the attention-getters tried during it.
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision: str = "0005"
down_revision: str | None = "0004"


def upgrade() -> None:
    """Add the four columns; trials recorded before keep no cause and no attempts."""
    with op.batch_alter_table("trials") as batch:
        batch.add_column(sa.Column("cause", sa.String(24), nullable=True))
        batch.add_column(sa.Column("similarity", sa.Double(), nullable=True))
        batch.add_column(sa.Column("fix", sa.String(60), nullable=True))
        batch.add_column(
            sa.Column("attention", sa.JSON(), nullable=False, server_default=sa.text("'[]'"))
        )


def downgrade() -> None:
    """Drop the four columns."""
    with op.batch_alter_table("trials") as batch:
        batch.drop_column("attention")
        batch.drop_column("fix")
        batch.drop_column("similarity")
        batch.drop_column("cause")
