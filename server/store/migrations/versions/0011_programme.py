"""A child's programme: the mastery criterion as a setting of the child, each change kept
with its date, and the therapist's overrides of a target's status, each with its reason.

Before this revision the criterion was the default for every child (a report could be asked
for another, but nothing kept which one the therapist had chosen), and a status could not be
overridden. Trials stored before need nothing: statuses are computed from them, and a child
with no criterion row is on the default.
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

from server.store.migrations.schema import UTC_DATETIME, foreign_key, primary_key

revision: str = "0011"
down_revision: str | None = "0010"


def upgrade() -> None:
    """Create the criteria's history and the overrides, each indexed by child."""
    op.create_table(
        "mastery_criteria",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("child_id", sa.Integer(), nullable=False),
        sa.Column("version", sa.String(16), nullable=False),
        sa.Column("share", sa.Double(), nullable=False),
        sa.Column("min_trials", sa.Integer(), nullable=False),
        sa.Column("sessions", sa.Integer(), nullable=False),
        sa.Column("changed_at", UTC_DATETIME, nullable=False),
        sa.Column("changed_by", sa.String(120), nullable=False),
        foreign_key("mastery_criteria", "child_id", "children", ondelete="CASCADE"),
        primary_key("mastery_criteria"),
    )
    op.create_index(op.f("ix_mastery_criteria_child_id"), "mastery_criteria", ["child_id"])
    op.create_table(
        "target_overrides",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("child_id", sa.Integer(), nullable=False),
        sa.Column("gesture", sa.String(40), nullable=False),
        sa.Column("status", sa.String(16), nullable=False),
        sa.Column("reason", sa.Text(), nullable=False),
        sa.Column("made_at", UTC_DATETIME, nullable=False),
        sa.Column("made_by", sa.String(120), nullable=False),
        sa.Column("withdrawn_at", UTC_DATETIME, nullable=True),
        sa.Column("withdrawn_by", sa.String(120), nullable=True),
        foreign_key("target_overrides", "child_id", "children", ondelete="CASCADE"),
        primary_key("target_overrides"),
    )
    op.create_index(op.f("ix_target_overrides_child_id"), "target_overrides", ["child_id"])


def downgrade() -> None:
    """Drop both tables."""
    op.drop_index(op.f("ix_target_overrides_child_id"), table_name="target_overrides")
    op.drop_table("target_overrides")
    op.drop_index(op.f("ix_mastery_criteria_child_id"), table_name="mastery_criteria")
    op.drop_table("mastery_criteria")
