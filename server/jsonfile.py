"""Reading a JSON file: takes a path, gives the document it holds, or a ``ValueError`` whose
message says what is wrong (unreadable, or not JSON) for the caller to prefix with what the
file should have been (a skeleton file, a classifier)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any


def read_json(path: Path) -> Any:
    """The JSON document in the file at ``path`` (UTF-8).

    Raises:
        ValueError: ``cannot read: ...`` (missing, unreadable, not UTF-8) or
            ``not valid JSON: ...``, chained to the error underneath.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"cannot read: {exc}") from exc
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"not valid JSON: {exc}") from exc
