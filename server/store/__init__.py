"""The database: SQLAlchemy models, Alembic migrations, and the stores the game writes to.

``open_store(url)`` gives a :class:`Store`; ``comptine db upgrade`` migrates without serving.
"""

from __future__ import annotations

from server.store.database import Store, open_store
from server.store.session_log import ResumePoint, SqlSessionLog
from server.store.trials import SqlTrialStore

__all__ = ["ResumePoint", "SqlSessionLog", "SqlTrialStore", "Store", "open_store"]
