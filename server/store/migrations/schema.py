"""What the migrations build their tables from, so that each piece is spelled once.

Takes nothing; gives the column type of a UTC timestamp and the named constraints
(``pk_<table>``, ``fk_<table>_<column>_<target>``) the models' naming convention gives.
Migrations are history: what these return must never change, or every migration that uses
them would build another schema (tests/store/test_migrations.py compares the result with the
models); a new shape gets a new function.
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

# The models' UtcDateTime stores this type; migrations spell it out so they never change
# when the models do.
UTC_DATETIME = sa.DateTime(timezone=True)


def primary_key(table: str, *columns: str) -> sa.PrimaryKeyConstraint:
    """The primary key of ``table`` on ``columns`` (``id`` when none are named)."""
    return sa.PrimaryKeyConstraint(*(columns or ("id",)), name=op.f(f"pk_{table}"))


def foreign_key(table: str, column: str, target: str, *, ondelete: str) -> sa.ForeignKeyConstraint:
    """``table.column`` refers to ``target.id``; ``ondelete``: "CASCADE" or "SET NULL"."""
    return sa.ForeignKeyConstraint(
        [column],
        [f"{target}.id"],
        name=op.f(f"fk_{table}_{column}_{target}"),
        ondelete=ondelete,
    )


def unique(table: str, *columns: str) -> sa.UniqueConstraint:
    """A unique constraint of ``table`` on ``columns``, named after the first of them."""
    return sa.UniqueConstraint(*columns, name=op.f(f"uq_{table}_{columns[0]}"))
