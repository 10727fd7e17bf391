"""Reproducible synthetic skeletons for training and testing pose recognisers.

No labelled recordings of the rhyme's poses exist, so the shipped classifier learns from
a parametric upper body (adult and child proportions, camera angles, joint noise, missing
joints) seen by a pinhole camera in a 640x480 image. Everything is drawn from a seeded
random generator: the same :class:`SyntheticConfig` always gives the same skeletons.
"""

from __future__ import annotations

import logging
import zlib
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from server.vision.openpose_json import write_openpose
from server.vision.skeleton import Skeleton
from server.vision.synthetic.body import LEFT, RIGHT, ViewRange
from server.vision.synthetic.generators import POSE_SPECS
from server.vision.synthetic.poses import NEGATIVE_SPECS, is_asymmetric
from server.vision.synthetic.sampling import sample_pose

logger = logging.getLogger(__name__)

NONE_LABEL = "none"
STATIC_POSE_IDS: tuple[str, ...] = tuple(POSE_SPECS)


@dataclass(frozen=True)
class SyntheticConfig:
    """What to generate.

    Attributes:
        seed: the random seed; each class draws from its own stream derived from it, so
            changing one class's count leaves the others unchanged.
        samples_per_pose: skeletons per static pose.
        negatives: skeletons in the `none` class, split over the negative kinds by weight.
        child_fraction: share of children among the people drawn.
        view: the spread of viewpoints.
        poses: which static poses to generate (default: all of them).
    """

    seed: int = 0
    samples_per_pose: int = 500
    negatives: int = 2500
    child_fraction: float = 0.5
    view: ViewRange = field(default_factory=ViewRange)
    poses: tuple[str, ...] = STATIC_POSE_IDS

    def to_dict(self) -> dict[str, Any]:
        """Plain values, for model cards and metadata."""
        return asdict(self)


def class_rng(seed: int, label: str) -> np.random.Generator:
    """The random stream of one class (stable across Python runs and platforms)."""
    return np.random.default_rng([seed, zlib.crc32(label.encode("utf-8"))])


def generate_pose(label: str, n: int, config: SyntheticConfig) -> list[Skeleton]:
    """``n`` skeletons of one static pose id.

    Raises:
        KeyError: for a pose the generator does not know.
    """
    spec = POSE_SPECS[label]
    rng = class_rng(config.seed, label)
    return [
        sample_pose(rng, spec, child_fraction=config.child_fraction, view=config.view)
        for _ in range(n)
    ]


def generate_negative_families(n: int, config: SyntheticConfig) -> dict[str, list[Skeleton]]:
    """About ``n`` skeletons that must be rejected, per family ``none/<kind>`` (by weight).

    A family whose arms do different things (one arm up, the other at the side) is two
    families, ``none/<kind>_r`` and ``none/<kind>_l`` by the side of the active arm: each
    is one shape, while together they are two, and one Gaussian fitted on both sides puts
    its mean between them, on a symmetric pose (a Y between "right up, left out" and
    "left up, right out") that the family then wrongly claims.
    """
    total = sum(w for _, w in NEGATIVE_SPECS.values())
    out: dict[str, list[Skeleton]] = {}
    for kind, (spec, weight) in NEGATIVE_SPECS.items():
        count = round(n * weight / total)
        split = is_asymmetric(spec) and spec.random_side
        sides: list[tuple[str, int | None, int]] = (
            [(f"{kind}_r", RIGHT, count - count // 2), (f"{kind}_l", LEFT, count // 2)]
            if split
            else [(kind, None, count)]
        )
        for name, side, k in sides:
            label = f"{NONE_LABEL}/{name}"
            rng = class_rng(config.seed, label)
            out[label] = [
                sample_pose(
                    rng,
                    spec,
                    child_fraction=config.child_fraction,
                    view=config.view,
                    active_side=side,
                )
                for _ in range(k)
            ]
    return out


def generate_negatives(n: int, config: SyntheticConfig) -> list[Skeleton]:
    """About ``n`` skeletons that must be rejected, all families together."""
    return [sk for fam in generate_negative_families(n, config).values() for sk in fam]


def generate_pose_dataset(
    config: SyntheticConfig | None = None, *, negative_families: bool = True
) -> dict[str, list[Skeleton]]:
    """Skeletons per label: every pose of ``config.poses`` plus the negatives.

    Args:
        config: what to generate.
        negative_families: label the negatives ``none/<kind>`` (one rejection mixture per
            family, as the shipped model is trained); otherwise all ``none``.
    """
    config = config or SyntheticConfig()
    data = {label: generate_pose(label, config.samples_per_pose, config) for label in config.poses}
    if config.negatives > 0:
        if negative_families:
            data.update(generate_negative_families(config.negatives, config))
        else:
            data[NONE_LABEL] = generate_negatives(config.negatives, config)
    logger.info(
        "generated %s synthetic skeletons (seed %s)", sum(map(len, data.values())), config.seed
    )
    return data


def write_dataset(data: dict[str, list[Skeleton]], out_dir: Path) -> int:
    """Write ``out_dir/<label>/<name>_NNNNN.json`` (COCO-18 OpenPose JSON), one person each.

    A family label ``none/<kind>`` goes to ``out_dir/none/<kind>/``, the layout
    `comptine train` reads as negative families.

    Returns:
        the number of files written.
    """
    count = 0
    for label, skeletons in data.items():
        folder = out_dir / label
        folder.mkdir(parents=True, exist_ok=True)
        stem = label.replace("/", "_")
        for i, sk in enumerate(skeletons):
            write_openpose(folder / f"{stem}_{i:05d}.json", [sk])
            count += 1
    return count
