"""`comptine robot`: the robot's own records in the data folder."""

from __future__ import annotations

import argparse
import logging
import math
import sys

from pydantic import ValidationError

from server.config import Settings
from server.safety.heading import HEADING_FILE, Heading

logger = logging.getLogger(__name__)


def set_down(args: argparse.Namespace) -> int:
    """`comptine robot set-down`: the robot stands facing its place (its heading is zero).

    Said by the therapist once they have put the robot back where it belongs: a heading that
    was unknown (its record missing or damaged, a turn the robot could not measure) allows
    base turns again. A running server reads it before its next turn.

    Args:
        args: unused.

    Returns:
        0 once written, 2 on bad settings.
    """
    del args
    try:
        settings = Settings()
    except ValidationError as exc:
        print(f"comptine robot set-down: bad settings: {exc}", file=sys.stderr)
        return 2
    path = settings.data_dir / HEADING_FILE
    heading = Heading(path)
    before = heading.rad
    heading.set_down()
    was = "unknown" if before is None else f"{math.degrees(before):.0f}°"
    print(f"{path}: the robot faces its place (heading 0°, was {was})")
    return 0
