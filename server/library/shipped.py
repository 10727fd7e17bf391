"""The shipped pose library (``rhymes/poses.yaml`` beside the package), read once, for the
code that needs facts about poses: the synthetic generators, the recognisers, the simulated
child.

Takes nothing (the file is :data:`server.paths.RHYMES_DIR`'s); gives the poses that load,
in the file's order, and the facts vision reads from them instead of lists of pose ids:
which poses are static and which generator draws each, which keep the hands near the
body, what BlazePose's extra points must show for each, which movement a generator stands for. A pose refused by the loader is left out
here; `comptine rhymes validate` and the build's check name its errors.
"""

from __future__ import annotations

from functools import cache

from server.library.poses import POSES_FILE, Evidence, Pose, load_poses
from server.paths import RHYMES_DIR


@cache
def shipped_poses() -> dict[str, Pose]:
    """Every pose of the shipped library that loads, by id, in the file's order."""
    poses, _, _ = load_poses(RHYMES_DIR / POSES_FILE)
    return poses


def static_generators() -> dict[str, str]:
    """Each static pose's id and the name of the generator that draws its samples."""
    return {p.id: p.generator for p in shipped_poses().values() if p.kind == "static"}


def near_body_poses() -> frozenset[str]:
    """The static poses that keep both wrists near the body in depth (``near_body``)."""
    return frozenset(p.id for p in shipped_poses().values() if p.near_body)


def poses_needing(evidence: Evidence) -> frozenset[str]:
    """The poses whose extra points must show ``evidence`` (their ``evidence`` field)."""
    return frozenset(p.id for p in shipped_poses().values() if p.evidence == evidence)


def movement_pose_id(generator: str) -> str:
    """The id of the movement pose drawn (and recognised) by ``generator``.

    Raises:
        LookupError: no movement of the shipped library names that generator.
    """
    for pose in shipped_poses().values():
        if pose.kind == "movement" and pose.generator == generator:
            return pose.id
    raise LookupError(f"no movement pose in {RHYMES_DIR / POSES_FILE} has generator {generator!r}")
