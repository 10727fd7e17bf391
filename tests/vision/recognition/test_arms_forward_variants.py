"""Arms held forward: the variants the generator draws and the negatives just past them.

Seen from the front, arms held toward the camera are short; people hold them straight or
a little rounded (the elbows a little out, the forearms turning back in), a little raised or
lowered, the hands apart or together, and reaching forward brings the shoulders forward
and in. Arms held lower than the definition allows (reaching down, balancing while kicking)
are a negative family of their own, so `none` claims them rather than arms_forward.
"""

from __future__ import annotations

import math

import numpy as np

from server.vision.synthetic.body import LEFT, RIGHT, Body, Head, head_points, sample_body
from server.vision.synthetic.definitions import arm_forward as is_arm_forward
from server.vision.synthetic.definitions import arms_of
from server.vision.synthetic.generators import POSE_SPECS, satisfied
from server.vision.synthetic.kinematics import assemble, direction, free_arm
from server.vision.synthetic.poses import NEGATIVE_SPECS, arm_forward
from server.vision.synthetic.sampling import _shoulder_follows_arm, sample_pose
from tests.vision.recognition.test_pose_definitions import ADULT  # the same measured adult

LENGTHS = (ADULT.upper_arm, ADULT.forearm)


def _both(upper: tuple[float, float], fore: tuple[float, float]) -> list[str]:
    """The poses both arms satisfy, given (elevation, azimuth) of upper arm and forearm."""
    arms = {
        side: free_arm(
            ADULT.shoulder(side), direction(side, *upper), direction(side, *fore), LENGTHS
        )
        for side in (RIGHT, LEFT)
    }
    shoulders = {side: ADULT.shoulder(side) for side in (RIGHT, LEFT)}
    joints = assemble(ADULT, Head(), arms, shoulders)
    return satisfied(ADULT, head_points(ADULT, Head()), joints)


def _draws(n: int, seed: int = 0) -> list[tuple[float, float, bool]]:
    """(upper arm's angle off straight ahead, elbow bend, definition holds) per arm drawn."""
    rng = np.random.default_rng(seed)
    hp = head_points(ADULT, Head())
    out = []
    for _ in range(n):
        side = RIGHT if rng.random() < 0.5 else LEFT
        body = sample_body(rng)
        s = body.shoulder(side)
        elbow, wrist = arm_forward(rng, body, hp, side, s)
        arm = arms_of(_joints_with(body, side, s, elbow, wrist))[0 if side == RIGHT else 1]
        u = elbow - s
        off_ahead = math.degrees(math.atan2(side * u[0], u[2]))
        out.append((off_ahead, arm.bend_deg, is_arm_forward(body, hp, arm)))
    return out


def _joints_with(
    body: Body, side: int, s: np.ndarray, elbow: np.ndarray, wrist: np.ndarray
) -> np.ndarray:
    """All joints with this arm, the other hanging."""
    other = -side
    so = body.shoulder(other)
    arms = {side: (elbow, wrist), other: (so + np.array([0, -0.3, 0]), so + np.array([0, -0.5, 0]))}
    return assemble(body, Head(), arms, {side: s, other: so})


def test_straight_and_a_little_rounded_arms_count_as_arms_forward_a_hug_does_not() -> None:
    assert _both((90, 90), (90, 90)) == ["arms_forward"]  # straight, level
    assert _both((90, 72), (88, 100)) == ["arms_forward"]  # elbows a little out, hands in
    # A hug: elbows well out, forearms folded back in. Seen from the front it has the look
    # of hands on the hips or on the head, which arms forward must not take.
    assert "arms_forward" not in _both((90, 55), (85, 125))
    assert _both((72, 90), (70, 95)) == ["arms_forward"]  # a little lowered
    assert _both((110, 88), (112, 100)) == ["arms_forward"]  # a little raised


def test_arms_held_low_in_front_or_bent_at_the_chest_are_not_arms_forward() -> None:
    assert _both((40, 90), (40, 90)) == []  # 50 degrees under level: reaching down
    assert _both((80, 40), (95, 150)) == []  # forearm folded across the chest


def test_the_generator_draws_straight_and_a_little_rounded_arms_within_the_definition() -> None:
    draws = _draws(1500)
    off = np.array([d[0] for d in draws])
    bend = np.array([d[1] for d in draws])
    holds = np.array([d[2] for d in draws])
    rounded = (off > 8) & (bend > 15)
    straight = bend < 20
    assert rounded.mean() > 0.15, rounded.mean()
    assert straight.mean() > 0.25, straight.mean()
    # Raw draws before the redraw: nearly all already satisfy the definition.
    assert holds.mean() > 0.9, holds.mean()
    assert np.percentile(bend[holds], 99) < 50.0


def test_reaching_forward_brings_the_shoulders_forward_and_in() -> None:
    rng = np.random.default_rng(3)
    narrower, moved_down_arm = [], []
    for _ in range(200):
        for side in (RIGHT, LEFT):
            s = ADULT.shoulder(side)
            e, w = free_arm(s, direction(side, 90, 90), direction(side, 90, 90), LENGTHS)
            new_s, _ = _shoulder_follows_arm(rng, ADULT, side, s, e, w)
            narrower.append(side * (s[0] - new_s[0]))  # toward the midline: positive
            assert new_s[2] >= s[2]
            e, w = free_arm(s, direction(side, 5, 0), direction(side, 5, 0), LENGTHS)
            hang_s, _ = _shoulder_follows_arm(rng, ADULT, side, s, e, w)
            moved_down_arm.append(abs(hang_s[0] - s[0]))
    assert 0.0 < np.mean(narrower) < 0.12 * ADULT.shoulder_width
    assert max(narrower) <= 0.12 * ADULT.shoulder_width + 1e-9
    assert max(moved_down_arm) < 1e-9


def test_arms_held_low_in_front_are_a_negative_family_never_satisfying_a_pose() -> None:
    spec, weight = NEGATIVE_SPECS["low_forward"]
    assert weight > 0 and spec.pose_id is None
    rng = np.random.default_rng(5)
    for _ in range(30):
        sk = sample_pose(rng, spec)
        assert sk.present.any()
    assert POSE_SPECS["arms_forward"].pose_id == "arms_forward"
