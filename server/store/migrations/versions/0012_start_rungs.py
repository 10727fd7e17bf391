"""Where each trial started on the prompt ladder, and the time delay before its first prompt.

Before this revision every trial started independent (the prompts were not faded across
sessions): the trials stored before read 0 and 0, which is what they were.
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision: str = "0012"
down_revision: str | None = "0011"


def _columns() -> list[sa.Column[object]]:
    return [
        sa.Column("start_rung", sa.Integer(), nullable=False, server_default=sa.text("0")),
        sa.Column("delay_s", sa.Double(), nullable=False, server_default=sa.text("0")),
    ]


def upgrade() -> None:
    """Add the two columns."""
    with op.batch_alter_table("trials") as batch:
        for column in _columns():
            batch.add_column(column)


def downgrade() -> None:
    """Drop the two columns."""
    with op.batch_alter_table("trials") as batch:
        for column in reversed(_columns()):
            batch.drop_column(column.name)
