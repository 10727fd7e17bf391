"""`comptine rhymes validate [PATH] [--classifier M]`: check rhyme files, name every error;
`comptine rhymes list [--json]`: every rhyme and its lines' gestures.

Every rhyme names its ``source`` (where its text comes from and why it is free to use); a
line's pose missing from the library, a missing picture or audio file and a missing or
empty source are each an error naming the file and the field.

Besides the files themselves, every line's pose must be one the classifier (the shipped
one by default) or a movement recogniser can tell, and every pose must have its parts: the
generator it names (server/vision/synthetic/generators.py, or a movement's recogniser) and
its pictogram (docs/poses.md).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

from server.library.files import RhymeError
from server.library.loading import load_library
from server.library.poses import POSES_FILE, Pose, load_poses, pictogram_errors
from server.library.rhymes import RHYME_FILE, Recognisable, load_rhyme
from server.paths import PICTOGRAMS_DIR, RHYMES_DIR
from server.vision.recognition.classifier import ClassifierLoadError, load_classifier
from server.vision.recognition.recogniser import Recogniser
from server.vision.synthetic.check import generator_errors

logger = logging.getLogger(__name__)
DEFAULT_CLASSIFIER = "mains-en-lair"


def missing_parts(path: Path, poses: dict[str, Pose]) -> list[RhymeError]:
    """The poses of ``path`` (a poses.yaml) lacking their generator or their pictogram."""
    return generator_errors(path, poses) + pictogram_errors(path, poses, PICTOGRAMS_DIR)


def _check(path: Path, known: Recognisable | None = None) -> tuple[int, list[RhymeError]]:
    """(rhymes that loaded, errors) for a rhymes folder, one rhyme folder or one rhyme.yaml."""
    if path.is_file() and path.name == POSES_FILE:
        poses, errors, _ = load_poses(path)
        return 0, errors + missing_parts(path, poses)
    if path.is_file():
        path = path.parent
    if (path / RHYME_FILE).is_file():
        poses, errors, refused = load_poses(path.parent / POSES_FILE)
        rhyme, rhyme_errors = load_rhyme(path, poses, refused, known)
        return int(rhyme is not None), errors + rhyme_errors
    library = load_library(path, known)
    return len(library.rhymes), library.errors + missing_parts(path / POSES_FILE, library.poses)


def validate(args: argparse.Namespace) -> int:
    """Print each error as ``FILE: FIELD: MESSAGE (yaml line N)``; exit 1 when there is one.

    Args:
        args: ``path``: a rhymes folder (default: the shipped one), a rhyme folder, a
            rhyme.yaml or a poses.yaml; ``classifier``: the classifier whose poses the
            lines may ask for (name or path).

    Returns:
        0 when everything is valid, 1 otherwise (2: the classifier does not load).
    """
    path: Path = args.path or RHYMES_DIR
    if not path.exists():
        print(f"{path}: no such file or folder")
        return 1
    name = str(getattr(args, "classifier", None) or DEFAULT_CLASSIFIER)
    try:
        clf = load_classifier(name)
    except ClassifierLoadError as exc:
        print(f"error: {exc}")
        return 2
    loaded, errors = _check(path, Recognisable(Recogniser(clf).pose_ids, name))
    for error in errors:
        print(error)
    refused = len({e.path for e in errors})
    print(f"{loaded} rhyme(s) valid, {len(errors)} error(s) in {refused} file(s)")
    return 1 if errors else 0


def list_rhymes(args: argparse.Namespace) -> int:
    """Every rhyme of the library, its language and its lines' gestures; with ``--json`` one
    JSON array of :meth:`~server.library.loading.RhymeLibrary.listing` entries.

    Returns:
        0; 1 when a rhyme file was refused (its error printed on stderr, the rest listed).
    """
    library = load_library(RHYMES_DIR)
    listed = [library.listing(rhyme) for rhyme in library.rhymes.values()]
    for error in library.errors:
        print(error, file=sys.stderr)
    if args.json:
        print(json.dumps(listed, ensure_ascii=False, indent=2))
    else:
        for entry in listed:
            moves = sum(1 for line in entry["lines"] if line["kind"] == "movement")
            gestures = ", ".join(dict.fromkeys(line["pose"] for line in entry["lines"]))
            print(
                f"{entry['id']}  {entry['title']} ({entry['language']}, level {entry['level']})  "
                f"{len(entry['lines'])} lines, {moves} movement(s): {gestures}"
            )
    return 1 if library.errors else 0
