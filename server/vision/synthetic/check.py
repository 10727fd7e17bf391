"""Whether every pose of a library has the parts vision makes it from: its generator.

Takes the poses of a pose file; gives one :class:`~server.library.files.RhymeError` per
pose whose ``generator`` names nothing: a static pose needs the entry of that name in
:data:`~server.vision.synthetic.generators.GENERATORS` (how to draw it, its definition as a
test), a movement a recogniser answering to it (server/vision/recognition/movement.py). `comptine rhymes
validate` and the build (scripts/build_classifier.py) run it; docs/poses.md says how to add
the part it asks for.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from server.library.files import RhymeError
from server.library.poses import Pose
from server.vision.recognition.moves import MOVEMENT_GENERATORS
from server.vision.synthetic.generators import GENERATORS


def generator_errors(path: Path, poses: Mapping[str, Pose]) -> list[RhymeError]:
    """An error for each pose of ``path`` whose generator does not exist, naming it."""
    errors = []
    for pose in poses.values():
        loc = f"poses.{pose.id}.generator"
        if pose.kind == "static" and pose.generator not in GENERATORS:
            errors.append(
                RhymeError(
                    path,
                    loc,
                    f"pose {pose.id!r} names the generator {pose.generator!r}, which "
                    "server/vision/synthetic/generators.py does not define: add its entry to "
                    "GENERATORS (how to draw its arms, and its definition as a test; "
                    "docs/poses.md)",
                )
            )
        elif pose.kind == "movement" and pose.generator not in MOVEMENT_GENERATORS:
            errors.append(
                RhymeError(
                    path,
                    loc,
                    f"movement {pose.id!r} names the generator {pose.generator!r}, which no "
                    "movement recogniser answers to (server/vision/recognition/moves/ knows "
                    f"{', '.join(sorted(MOVEMENT_GENERATORS))})",
                )
            )
    return errors
