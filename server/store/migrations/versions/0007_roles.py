"""Roles and shared children: an account's role, a child's owner, the grants that share a
child with another therapist.

Before roles every account could do everything. After the upgrade the bootstrap account
(``admin``) is an admin, or the oldest account when there is none; every other account is a
therapist. A child belongs to the therapist of its first stored session; a child with no
session yet belongs to no one (admins see it and can share it).
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

from server.store.migrations.schema import UTC_DATETIME, foreign_key, primary_key

revision: str = "0007"
down_revision: str | None = "0006"


def upgrade() -> None:
    """Add the role and owner columns and the grants table, and fill them in."""
    with op.batch_alter_table("therapists") as batch:
        batch.add_column(
            sa.Column("role", sa.String(16), nullable=False, server_default="therapist")
        )
    with op.batch_alter_table("children") as batch:
        batch.add_column(sa.Column("owner_id", sa.Integer(), nullable=True))
        batch.create_foreign_key(
            op.f("fk_children_owner_id_therapists"),
            "therapists",
            ["owner_id"],
            ["id"],
            ondelete="SET NULL",
        )
        batch.create_index(op.f("ix_children_owner_id"), ["owner_id"])
    op.create_table(
        "child_grants",
        sa.Column("child_id", sa.Integer(), nullable=False),
        sa.Column("therapist_id", sa.Integer(), nullable=False),
        sa.Column("granted_by", sa.Integer(), nullable=True),
        sa.Column("created_at", UTC_DATETIME, nullable=False),
        foreign_key("child_grants", "child_id", "children", ondelete="CASCADE"),
        foreign_key("child_grants", "therapist_id", "therapists", ondelete="CASCADE"),
        foreign_key("child_grants", "granted_by", "therapists", ondelete="SET NULL"),
        primary_key("child_grants", "child_id", "therapist_id"),
    )
    op.create_index(
        op.f("ix_child_grants_therapist_id"), "child_grants", ["therapist_id"], unique=False
    )
    op.execute("UPDATE therapists SET role = 'admin' WHERE username = 'admin'")
    op.execute(
        "UPDATE therapists SET role = 'admin' WHERE id = (SELECT MIN(id) FROM therapists) "
        "AND NOT EXISTS (SELECT 1 FROM therapists WHERE role = 'admin')"
    )
    # The earliest session's therapist owns the child (ids order sessions' rows poorly:
    # created_at does).
    op.execute(
        "UPDATE children SET owner_id = (SELECT s.therapist_id FROM sessions s "
        "WHERE s.child_id = children.id AND s.therapist_id IS NOT NULL "
        "ORDER BY s.created_at LIMIT 1)"
    )


def downgrade() -> None:
    """Drop the grants, the owner and the role."""
    op.drop_index(op.f("ix_child_grants_therapist_id"), table_name="child_grants")
    op.drop_table("child_grants")
    with op.batch_alter_table("children") as batch:
        batch.drop_index(op.f("ix_children_owner_id"))
        batch.drop_constraint(op.f("fk_children_owner_id_therapists"), type_="foreignkey")
        batch.drop_column("owner_id")
    with op.batch_alter_table("therapists") as batch:
        batch.drop_column("role")
