"""Bodies of /api/children/{id}/shared-with: the therapists a child is shared with."""

from __future__ import annotations

from datetime import datetime

from pydantic import BaseModel


class SharedWith(BaseModel):
    """A therapist the child is shared with."""

    therapist_id: int
    username: str
    name: str
    created_at: datetime
