"""The child keeps their id and the lock through whole-body movements of real people (a
jump, jumping jacks, a bow, touching the toes), an adult standing beside them."""

from __future__ import annotations

import numpy as np
import pytest

from server.paths import SHARED_DATA_DIR
from server.vision.child.lock import ChildLock
from server.vision.estimation.tracking import SkeletonIds
from server.vision.skeleton import Skeleton
from server.vision.takes import read_take

MOVES_DEV = SHARED_DATA_DIR / "kinect-moves-dev"
pytestmark = pytest.mark.skipif(
    not MOVES_DEV.is_dir(), reason=f"{MOVES_DEV} is absent (shared data not mounted)"
)


def _beside(sk: Skeleton, dx: float) -> Skeleton:
    kp = sk.keypoints.copy()
    kp[:, 0] += dx
    return Skeleton(kp, sk.threshold)


@pytest.mark.parametrize("movement", ["jump", "jumping_jacks", "bow", "touch_toes"])
def test_the_child_keeps_their_id_through_every_real_take_of_a_whole_body_movement(
    movement: str,
) -> None:
    paths = sorted((MOVES_DEV / movement).glob("*.json"))
    assert paths
    for path in paths:
        take = read_take(path)
        first = next(sk for sk in take.frames if sk is not None)
        adult = _beside(first, 420.0)  # someone standing still beside, a little apart
        ids, lock = SkeletonIds(), ChildLock()
        child_ids: set[int] = set()
        kinds: list[str] = []
        for sk in take.frames:
            if sk is None:  # the camera gave no frame: nothing to match
                continue
            people = ids.assign([sk, adult])
            child, notices = lock.choose(people)
            kinds += [n.kind for n in notices]
            assert child is not None, f"{path.name}: the child unseen mid-movement"
            assert np.allclose(child.skeleton.keypoints, sk.keypoints), (
                f"{path.name}: the adult judged as the child"
            )
            child_ids.add(child.id)
        assert len(child_ids) == 1, f"{path.name}: the child's id changed ({child_ids})"
        assert kinds == ["child_chosen"], f"{path.name}: {kinds}"
