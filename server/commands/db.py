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
    from sqlalchemy.exc import SQLAlchemyError

    from server.store.engine import make_engine
    from server.store.migrate import upgrade as migrate

    url = getattr(args, "url", None)
    if url is None:
        try:
            url = Settings().store_url()
        except ValidationError as exc:
            print(f"comptine db upgrade: bad settings: {exc}", file=sys.stderr)
            return 2
    engine = make_engine(url)
    try:
        before, after = migrate(engine)
    except SQLAlchemyError as exc:
        print(f"comptine db upgrade: {exc}", file=sys.stderr)
        return 1
    finally:
        engine.dispose()
    where = engine.url.render_as_string(hide_password=True)
    if before == after:
        print(f"{where}: already at revision {after}")
    else:
        print(f"{where}: upgraded from {before or 'empty'} to {after}")
    return 0
