"""How close a held pose is to its target: 1 for the target, falling as an arm moves away,
mirror-aware, the part furthest off named in the child's own left and right."""

from __future__ import annotations

import numpy as np
import pytest

from server.library.loading import load_library
from server.library.targets import ArmTarget, PoseTarget
from server.paths import RHYMES_DIR
from server.vision.recognition.movement import RollingHandsRecogniser
from server.vision.recognition.similarity import Likeness, likeness, rolling_similarity
from server.vision.skeleton import Joint, Skeleton
from server.vision.synthetic import STATIC_POSE_IDS, SyntheticConfig, generate_pose
from server.vision.synthetic.sequences import rolling_hands, still
from tests.vision.arms2d import child

LIBRARY = load_library(RHYMES_DIR)


def target_of(pose_id: str) -> PoseTarget:
    target = LIBRARY.poses[pose_id].target
    assert target is not None
    held = target.pose_target()
    assert held is not None
    return held


def score(sk: Skeleton, pose_id: str, *, mirror_ok: bool = True) -> Likeness:
    found = likeness(sk, target_of(pose_id), mirror_ok=mirror_ok)
    assert found is not None
    return found


def test_the_target_itself_scores_one_with_nothing_to_fix() -> None:
    up = child(right=(165, 10), left=(165, 10))
    assert score(up, "hands_up") == Likeness(1.0, None)
    on_head = child(right=(150, 95), left=(150, 95))
    assert score(on_head, "hands_on_head") == Likeness(1.0, None)


def test_the_score_falls_steadily_as_one_arm_comes_down_and_names_that_arm() -> None:
    scores, fixes = [], []
    for angle in range(165, -1, -15):
        found = score(child(right=(165, 10), left=(angle, 10)), "hands_up")
        scores.append(found.score)
        fixes.append(found.fix)
    assert scores[0] == 1.0
    assert all(b <= a for a, b in zip(scores, scores[1:], strict=False)), scores
    assert scores[-1] < 0.5 < scores[2], scores
    # The child's left arm is the one the image shows on the right: named left all the same.
    assert fixes[:3] == [None] * 3  # 165, 150, 135 degrees: still "up" (from 130)
    assert set(fixes[3:]) == {"left_arm_higher"}, fixes


def test_the_part_furthest_off_is_named() -> None:
    # One elbow bent while the arms are up: straighten that one (the child's right).
    assert score(child(right=(165, 80), left=(165, 10)), "hands_up").fix == "right_elbow_straighten"
    # Both elbows bent alike: one sentence for both.
    assert score(child(right=(165, 80), left=(165, 85)), "hands_up").fix == "elbows_straighten"
    # Straight arms up when the hands should be on the head: bend the elbows.
    assert score(child(right=(165, 5), left=(165, 5)), "hands_on_head").fix == "elbows_bend"
    # Hands up when they should be on the hips: bring the arms down.
    assert score(child(right=(165, 5), left=(160, 5)), "hands_on_hips").fix == "arms_lower"


def test_crossed_arms_and_hands_on_the_hips_are_told_apart_by_where_the_wrists_are() -> None:
    crossed = child((-15, -100), (-15, -100))
    on_hips = child((45, -100), (45, -100))
    assert score(crossed, "arms_crossed").score == 1.0
    assert score(on_hips, "hands_on_hips").score == 1.0
    wrong_way = score(on_hips, "arms_crossed")
    assert wrong_way.score < 0.7 and wrong_way.fix == "arms_across"
    off = score(crossed, "hands_on_hips")
    assert off.score < 0.7 and off.fix == "arms_out"


def test_a_pose_and_its_mirror_score_the_same_where_mirroring_is_allowed() -> None:
    # Right arm up, left arm out: an asymmetric target makes the mirror matter.
    salute = PoseTarget(((ArmTarget(shoulder=(150, 180)), ArmTarget(shoulder=(80, 100))),))
    done = child(right=(165, 10), left=(90, 10))
    mirrored = done.mirrored()
    assert likeness(done, salute, mirror_ok=True) == Likeness(1.0, None)
    assert likeness(mirrored, salute, mirror_ok=True) == likeness(done, salute, mirror_ok=True)
    only_as_shown = likeness(mirrored, salute, mirror_ok=False)
    assert only_as_shown is not None and only_as_shown.score < 0.8
    # The shipped poses too, held imperfectly: the same score, the fix on the other arm
    # (the mirror swaps which arm is off).
    uneven = child(right=(120, 40), left=(150, 70))
    for pose_id in ("hands_up", "hands_on_head", "hands_on_hips", "finger_on_lips"):
        assert score(uneven, pose_id).score == score(uneven.mirrored(), pose_id).score
    assert score(uneven, "hands_up").fix == "left_elbow_straighten"
    assert score(uneven.mirrored(), "hands_up").fix == "right_elbow_straighten"


def test_either_hand_counts_for_the_finger_on_lips() -> None:
    right_hand = child(right=(25, 160), left=(8, 5))
    left_hand = child(right=(8, 5), left=(25, 160))
    assert score(right_hand, "finger_on_lips").score == 1.0
    assert score(left_hand, "finger_on_lips").score == 1.0


def test_a_skeleton_that_cannot_be_judged_gives_no_score() -> None:
    up = target_of("hands_up")
    assert likeness(child(hide=(Joint.LEFT_SHOULDER,)), up, mirror_ok=True) is None
    assert likeness(child(hide=(Joint.LEFT_ELBOW, Joint.LEFT_WRIST)), up, mirror_ok=True) is None
    # A hidden wrist leaves the shoulder to judge (crossed arms may hide the hands).
    hidden_hands = child(right=(165, 10), left=(165, 10), hide=(Joint.RIGHT_WRIST,))
    assert score(hidden_hands, "hands_up").score == 1.0


@pytest.mark.parametrize("pose_id", STATIC_POSE_IDS)
def test_the_generators_samples_of_a_pose_score_high_against_its_own_target(
    pose_id: str,
) -> None:
    """The targets agree with the definitions the generator draws from (any viewpoint)."""
    samples = generate_pose(pose_id, 150, SyntheticConfig(seed=11))
    found = [likeness(sk, target_of(pose_id), mirror_ok=True) for sk in samples]
    scores = np.array([f.score for f in found if f is not None])
    assert len(scores) >= 0.9 * len(samples)
    assert np.mean(scores >= 0.8) >= 0.8, (pose_id, np.percentile(scores, [10, 25, 50]))


def _rolling_details(frames: list[tuple[float, Skeleton | None]]) -> dict[str, float]:
    rec = RollingHandsRecogniser()
    for t, sk in frames:
        rec.update(t, sk)
    return rec.last_details


def test_a_steady_rolling_at_the_songs_pace_scores_high_and_a_slow_one_is_told_faster() -> None:
    hz = LIBRARY.poses["rolling_hands"].target
    assert hz is not None and hz.hz is not None
    rng = np.random.default_rng(5)
    good = [
        rolling_similarity(_rolling_details(rolling_hands(rng, 3.0).frames), hz.hz)
        for _ in range(10)
    ]
    assert sum(g is not None and g.score >= 0.8 for g in good) >= 8, good
    slow = rolling_similarity(
        _rolling_details(rolling_hands(rng, 3.0, period_s=(2.6, 2.8)).frames), (1.0, 2.5)
    )
    assert slow is not None and slow.fix == "roll_faster" and slow.score < 0.9
    held = rolling_similarity(_rolling_details(still(rng, 3.0).frames), hz.hz)
    assert held is None or held.score < 0.6


@pytest.mark.parametrize("pose_id", STATIC_POSE_IDS)
def test_every_fix_the_similarity_names_is_one_of_the_poses_coaching_phrases(
    pose_id: str,
) -> None:
    """A pose entry's coaching phrases (``Pose.fix_keys``) cover what the similarity says."""
    pose = LIBRARY.poses[pose_id]
    others = [p for p in STATIC_POSE_IDS if p != pose_id]
    config = SyntheticConfig(seed=12)
    fixes = {
        found.fix
        for other in others
        for sk in generate_pose(other, 20, config)
        if (found := likeness(sk, target_of(pose_id), mirror_ok=pose.mirror_ok)) is not None
    }
    fixes.discard(None)
    assert fixes and fixes <= set(pose.fix_keys), fixes - set(pose.fix_keys)
    coaching = LIBRARY.coaching(pose_id, "fr")
    assert set(coaching) == set(pose.fix_keys) and all(coaching.values())
