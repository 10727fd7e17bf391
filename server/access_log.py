"""uvicorn's logging, with the secrets in request addresses blanked out.

The tablet is paired by opening ``/tablet?pair=TOKEN`` and its socket is ``/ws/tablet?pair=``
too: uvicorn's access log (and its "WebSocket ... [accepted]" lines) would write the token in
full to every log file and journal that keeps the server's output.
"""

from __future__ import annotations

import copy
import logging
import re
from typing import Any

import uvicorn.config

logger = logging.getLogger(__name__)

# Query parameters that carry a credential, or a child's code (an erasure's confirmation:
# the log would keep who was erased).
SECRET_PARAMS = ("pair", "token", "password", "secret", "confirm")
_SECRET = re.compile(r"([?&](?:" + "|".join(SECRET_PARAMS) + r")=)[^&\s\"']*", re.IGNORECASE)
REDACTED = "[redacted]"


def redact(text: str) -> str:
    """``text`` with the value of every secret query parameter replaced."""
    return _SECRET.sub(r"\1" + REDACTED, text)


class RedactSecrets(logging.Filter):
    """Blanks out secret query parameters in a record's message and arguments."""

    def filter(self, record: logging.LogRecord) -> bool:
        if isinstance(record.msg, str):
            record.msg = redact(record.msg)
        if isinstance(record.args, tuple):
            record.args = tuple(redact(a) if isinstance(a, str) else a for a in record.args)
        elif isinstance(record.args, dict):
            record.args = {
                k: redact(v) if isinstance(v, str) else v for k, v in record.args.items()
            }
        return True


def logging_config() -> dict[str, Any]:
    """uvicorn's own logging configuration, with :class:`RedactSecrets` on its handlers."""
    config: dict[str, Any] = copy.deepcopy(uvicorn.config.LOGGING_CONFIG)
    config.setdefault("filters", {})["redact_secrets"] = {"()": RedactSecrets}
    for handler in config["handlers"].values():
        handler.setdefault("filters", []).append("redact_secrets")
    return config
