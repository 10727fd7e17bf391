"""`comptine db`: database tools (migrations)."""

from __future__ import annotations

import argparse
import logging
import sys

from pydantic import ValidationError

from server.config import Settings

logger = logging.getLogger(__name__)


def upgrade(args: argparse.Namespace) -> int:
    """`comptine db upgrade [--url URL]`: bring the database to the newest revision.

    Args:
        args: ``url`` (None: the settings' database).

    Returns:
        0 when the database is at head, 2 on bad settings, 1 when migrating failed.
    """
    from server.store.migrate import MigrationFailed, upgrade_url

    url = getattr(args, "url", None)
    if url is None:
        try:
            url = Settings().store_url()
        except ValidationError as exc:
            print(f"comptine db upgrade: bad settings: {exc}", file=sys.stderr)
            return 2
    try:
        done = upgrade_url(url)
    except MigrationFailed as exc:
        print(f"comptine db upgrade: {exc}", file=sys.stderr)
        return 1
    if done.before == done.after:
        print(f"{done.where}: already at revision {done.after}")
    else:
        print(f"{done.where}: upgraded from {done.before or 'empty'} to {done.after}")
    return 0
