"""Accounts and access: therapist logins, API tokens, login sessions, tablet pairing; sessions
remember the interrupted session they resume and the line they began at.
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

from server.store.migrations.schema import UTC_DATETIME, foreign_key, primary_key, unique

revision: str = "0002"
down_revision: str | None = "0001"


def upgrade() -> None:
    """Add the account columns and the access tables."""
    # Batch mode: SQLite rebuilds the table to add a unique, non-null column.
    with op.batch_alter_table("therapists") as batch:
        batch.add_column(sa.Column("username", sa.String(60), nullable=True))
        batch.add_column(
            sa.Column("password_hash", sa.String(255), nullable=False, server_default="")
        )
        batch.add_column(
            sa.Column(
                "must_change_password", sa.Boolean(), nullable=False, server_default=sa.false()
            )
        )
        batch.add_column(
            sa.Column("active", sa.Boolean(), nullable=False, server_default=sa.true())
        )
        batch.add_column(sa.Column("last_login_at", UTC_DATETIME, nullable=True))
    # Names kept before accounts existed get a username they can be given a password for.
    op.execute("UPDATE therapists SET username = 'therapist' || CAST(id AS VARCHAR(12))")
    with op.batch_alter_table("therapists") as batch:
        batch.alter_column("username", existing_type=sa.String(60), nullable=False)
        batch.alter_column("password_hash", server_default=None)
        batch.alter_column("must_change_password", server_default=None)
        batch.alter_column("active", server_default=None)
        batch.create_unique_constraint(op.f("uq_therapists_username"), ["username"])

    op.create_table(
        "api_tokens",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("therapist_id", sa.Integer(), nullable=False),
        sa.Column("name", sa.String(80), nullable=False),
        sa.Column("token_hash", sa.String(64), nullable=False),
        sa.Column("prefix", sa.String(12), nullable=False),
        sa.Column("created_at", UTC_DATETIME, nullable=False),
        sa.Column("last_used_at", UTC_DATETIME, nullable=True),
        sa.Column("revoked_at", UTC_DATETIME, nullable=True),
        foreign_key("api_tokens", "therapist_id", "therapists", ondelete="CASCADE"),
        primary_key("api_tokens"),
        unique("api_tokens", "token_hash"),
    )
    op.create_index(op.f("ix_api_tokens_therapist_id"), "api_tokens", ["therapist_id"])
    op.create_table(
        "login_sessions",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("therapist_id", sa.Integer(), nullable=False),
        sa.Column("token_hash", sa.String(64), nullable=False),
        sa.Column("created_at", UTC_DATETIME, nullable=False),
        sa.Column("expires_at", UTC_DATETIME, nullable=False),
        foreign_key("login_sessions", "therapist_id", "therapists", ondelete="CASCADE"),
        primary_key("login_sessions"),
        unique("login_sessions", "token_hash"),
    )
    op.create_index(op.f("ix_login_sessions_therapist_id"), "login_sessions", ["therapist_id"])
    op.create_table(
        "device_pairings",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("name", sa.String(80), nullable=False),
        sa.Column("token", sa.String(64), nullable=False),
        sa.Column("created_at", UTC_DATETIME, nullable=False),
        primary_key("device_pairings"),
        unique("device_pairings", "name"),
        unique("device_pairings", "token"),
    )
    with op.batch_alter_table("sessions") as batch:
        batch.add_column(sa.Column("resumed_from", sa.String(32), nullable=True))
        batch.add_column(sa.Column("start_line", sa.Integer(), nullable=False, server_default="0"))
        batch.create_foreign_key(
            op.f("fk_sessions_resumed_from_sessions"),
            "sessions",
            ["resumed_from"],
            ["id"],
            ondelete="SET NULL",
        )
    with op.batch_alter_table("sessions") as batch:
        batch.alter_column("start_line", server_default=None)


def downgrade() -> None:
    """Drop the access tables and the account columns."""
    with op.batch_alter_table("sessions") as batch:
        batch.drop_constraint(op.f("fk_sessions_resumed_from_sessions"), type_="foreignkey")
        batch.drop_column("start_line")
        batch.drop_column("resumed_from")
    op.drop_table("device_pairings")
    op.drop_index(op.f("ix_login_sessions_therapist_id"), table_name="login_sessions")
    op.drop_table("login_sessions")
    op.drop_index(op.f("ix_api_tokens_therapist_id"), table_name="api_tokens")
    op.drop_table("api_tokens")
    with op.batch_alter_table("therapists") as batch:
        batch.drop_constraint(op.f("uq_therapists_username"), type_="unique")
        batch.drop_column("last_login_at")
        batch.drop_column("active")
        batch.drop_column("must_change_password")
        batch.drop_column("password_hash")
        batch.drop_column("username")
