"""The first tables: therapists, children, sessions, trials, pose samples, classifier models.

Revision ID: 0001
Revises:
Create Date: 2026-12-14
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

from server.store.migrations.schema import UTC_DATETIME, foreign_key, primary_key, unique

revision: str = "0001"
down_revision: str | None = None


def upgrade() -> None:
    """Create every table."""
    op.create_table(
        "therapists",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("name", sa.String(120), nullable=False),
        sa.Column("created_at", UTC_DATETIME, nullable=False),
        primary_key("therapists"),
    )
    op.create_table(
        "children",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("code", sa.String(32), nullable=False),
        sa.Column("display_name", sa.String(60), nullable=False),
        sa.Column("birth_year", sa.Integer(), nullable=True),
        sa.Column("notes", sa.Text(), nullable=False),
        sa.Column("preferred_language", sa.String(8), nullable=True),
        sa.Column("response_window_s", sa.Double(), nullable=True),
        sa.Column("hold_s", sa.Double(), nullable=True),
        sa.Column("created_at", UTC_DATETIME, nullable=False),
        primary_key("children"),
        unique("children", "code"),
    )
    op.create_table(
        "sessions",
        sa.Column("id", sa.String(32), nullable=False),
        sa.Column("child_id", sa.Integer(), nullable=True),
        sa.Column("therapist_id", sa.Integer(), nullable=True),
        sa.Column("child_name", sa.String(60), nullable=False),
        sa.Column("rhyme_id", sa.String(80), nullable=False),
        sa.Column("language", sa.String(8), nullable=False),
        sa.Column("settings", sa.JSON(), nullable=False),
        sa.Column("status", sa.String(16), nullable=False),
        sa.Column("line_index", sa.Integer(), nullable=False),
        sa.Column("line_count", sa.Integer(), nullable=False),
        sa.Column("created_at", UTC_DATETIME, nullable=False),
        sa.Column("started_at", UTC_DATETIME, nullable=True),
        sa.Column("ended_at", UTC_DATETIME, nullable=True),
        foreign_key("sessions", "child_id", "children", ondelete="CASCADE"),
        foreign_key("sessions", "therapist_id", "therapists", ondelete="SET NULL"),
        primary_key("sessions"),
    )
    op.create_index(op.f("ix_sessions_child_id"), "sessions", ["child_id"])
    op.create_index(op.f("ix_sessions_status"), "sessions", ["status"])
    op.create_table(
        "trials",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("session_id", sa.String(32), nullable=False),
        sa.Column("index", sa.Integer(), nullable=False),
        sa.Column("line_index", sa.Integer(), nullable=False),
        sa.Column("pose_id", sa.String(40), nullable=False),
        sa.Column("prompt_level", sa.Integer(), nullable=False),
        sa.Column("outcome", sa.String(24), nullable=False),
        sa.Column("latency_s", sa.Double(), nullable=True),
        sa.Column("confidence", sa.Double(), nullable=True),
        sa.Column("overridden_by", sa.String(120), nullable=True),
        sa.Column("override_from", sa.String(24), nullable=True),
        sa.Column("response_pose", sa.String(40), nullable=True),
        sa.Column("started_at", UTC_DATETIME, nullable=False),
        sa.Column("ended_at", UTC_DATETIME, nullable=False),
        foreign_key("trials", "session_id", "sessions", ondelete="CASCADE"),
        primary_key("trials"),
        unique("trials", "session_id", "index"),
    )
    op.create_table(
        "pose_samples",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("child_id", sa.Integer(), nullable=False),
        sa.Column("session_id", sa.String(32), nullable=True),
        sa.Column("pose_id", sa.String(40), nullable=False),
        sa.Column("skeleton", sa.JSON(), nullable=False),
        sa.Column("confirmed_by", sa.String(120), nullable=True),
        sa.Column("captured_at", UTC_DATETIME, nullable=False),
        foreign_key("pose_samples", "child_id", "children", ondelete="CASCADE"),
        foreign_key("pose_samples", "session_id", "sessions", ondelete="SET NULL"),
        primary_key("pose_samples"),
    )
    op.create_index(op.f("ix_pose_samples_child_id"), "pose_samples", ["child_id"])
    op.create_table(
        "classifier_models",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("child_id", sa.Integer(), nullable=True),
        sa.Column("name", sa.String(80), nullable=False),
        sa.Column("params", sa.JSON(), nullable=False),
        sa.Column("evaluation", sa.JSON(), nullable=False),
        sa.Column("active", sa.Boolean(), nullable=False),
        sa.Column("created_at", UTC_DATETIME, nullable=False),
        foreign_key("classifier_models", "child_id", "children", ondelete="CASCADE"),
        primary_key("classifier_models"),
    )
    op.create_index(op.f("ix_classifier_models_child_id"), "classifier_models", ["child_id"])


def downgrade() -> None:
    """Drop every table."""
    op.drop_index(op.f("ix_classifier_models_child_id"), table_name="classifier_models")
    op.drop_table("classifier_models")
    op.drop_index(op.f("ix_pose_samples_child_id"), table_name="pose_samples")
    op.drop_table("pose_samples")
    op.drop_table("trials")
    op.drop_index(op.f("ix_sessions_status"), table_name="sessions")
    op.drop_index(op.f("ix_sessions_child_id"), table_name="sessions")
    op.drop_table("sessions")
    op.drop_table("children")
    op.drop_table("therapists")
