"""A session's ``state`` snapshot for a test, from the few fields the test cares about."""

from __future__ import annotations

from typing import Any

from server.snapshot import Snapshot


def snapshot(**fields: Any) -> Snapshot:
    """A snapshot with ``fields`` (a running session by default; nested parts as dicts, a
    line needing only its ``pose_id``)."""
    line = fields.get("line")
    if isinstance(line, dict):
        blank = {"words": "", "label": "", "kind": "static", "picture_url": ""}
        fields = {**fields, "line": {**blank, **line}}
    return Snapshot.model_validate(
        {"session_id": "s1", "status": "running", "phase": "idle", **fields}
    )
