"""${message}"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op
${imports if imports else ""}

import server.store.models

revision: str = ${repr(up_revision)}
down_revision: str | None = ${repr(down_revision)}
# Alembic reads branch_labels and depends_on when a revision has them (none so far).


def upgrade() -> None:
    """Apply this revision."""
    ${upgrades if upgrades else "pass"}


def downgrade() -> None:
    """Undo this revision."""
    ${downgrades if downgrades else "pass"}
