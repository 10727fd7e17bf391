"""The simulated child: imitates after a delay, sometimes not, sometimes out of view."""

from __future__ import annotations

from server.vision.cameras.sim_child.source import SimChild, SimChildConfig, SimChildSource
from server.vision.recognition.classifier import load_classifier
from server.vision.recognition.recogniser import Recogniser
from tests.snapshots import snapshot

ALWAYS = SimChildConfig(
    seed=0, p_correct=1.0, p_wrong=0.0, p_leave=0.0, delay_s=(1.0, 1.0), hold_s=(10.0, 10.0)
)


def labels_over(child: SimChild, start: float, end: float) -> list[str]:
    recogniser = Recogniser(load_classifier("mains-en-lair"))
    out = []
    t = start
    while t < end:
        out.append(recogniser.update(t, child.skeleton_at(t)).label)
        t += 1 / 15
    return out


def test_the_child_stands_still_until_asked_then_imitates_after_its_delay() -> None:
    child = SimChild(ALWAYS)
    assert set(labels_over(child, 0.0, 1.0)) == {"none"}
    child.set_target("hands_on_head", now=10.0)
    assert child.skeleton_at(10.5) is not None
    before = labels_over(child, 10.0, 10.9)
    after = labels_over(child, 11.2, 12.5)
    assert "hands_on_head" not in before
    assert after.count("hands_on_head") > 0.8 * len(after)


def test_the_child_rolls_its_hands_for_the_moulinet() -> None:
    child = SimChild(ALWAYS)
    child.set_target("rolling_hands", now=0.0)
    labels = labels_over(child, 1.0, 5.0)
    assert labels[-15:].count("rolling_hands") >= 12


def test_a_child_may_not_respond_or_walk_away() -> None:
    lazy = SimChild(SimChildConfig(p_correct=0.0, p_wrong=0.0, p_leave=0.0))
    lazy.set_target("hands_up", now=0.0)
    assert set(labels_over(lazy, 0.0, 6.0)) == {"none"}
    leaver = SimChild(SimChildConfig(p_leave=1.0, delay_s=(1.0, 1.0), away_s=(3.0, 3.0)))
    leaver.set_target("hands_up", now=0.0)
    assert leaver.skeleton_at(0.5) is not None
    assert leaver.skeleton_at(2.0) is None and leaver.skeleton_at(3.9) is None
    assert leaver.skeleton_at(4.1) is not None


def test_the_same_seed_gives_the_same_child() -> None:
    def run(seed: int) -> list[object]:
        child = SimChild(SimChildConfig(seed=seed))
        plans: list[object] = []
        for i, pose in enumerate(["hands_up", "arms_crossed", "hands_on_hips"] * 4):
            child.set_target(pose, now=10.0 * i)
            plans.append(child._plan)
        return plans

    assert run(3) == run(3)
    assert run(3) != run(4)


def test_the_child_follows_the_games_state() -> None:
    child = SimChild(ALWAYS)
    state = {
        "session_id": "s",
        "status": "running",
        "phase": "respond",
        "line_index": 2,
        "prompt_level": 0,
        "line": {"pose_id": "arms_crossed"},
    }
    child.follow_state(snapshot(**state))
    assert child.target == "arms_crossed"
    child.follow_state(snapshot(**state | {"phase": "praise"}))
    assert child.target is None


def test_the_source_paces_skeletons() -> None:
    source = SimChildSource(SimChild(ALWAYS), fps=50.0)
    got = [source.wait_skeletons(1.0) for _ in range(6)]
    times = [g[0] for g in got if g is not None]
    assert len(times) == 6 and times[-1] - times[0] >= 5 * 0.02 - 0.005
    assert all(g is not None and len(g[1]) == 1 for g in got)


def test_every_joint_the_child_shows_belongs_to_its_body() -> None:
    # A joint the generator dropped must stay missing, not be drawn at the image corner:
    # then a bone to it would be far longer than any limb.
    import numpy as np

    from server.vision.skeleton import BONES, Joint

    for seed in range(4):
        child = SimChild(SimChildConfig(seed=seed))
        for pose in ("none", "hands_up", "arms_crossed", "finger_on_lips", "hands_on_hips"):
            sk = child._posture(pose)
            kp = sk.keypoints
            width = float(
                np.linalg.norm(kp[Joint.LEFT_SHOULDER, :2] - kp[Joint.RIGHT_SHOULDER, :2])
            )
            for a, b in BONES:
                if sk.present[a] and sk.present[b]:
                    bone = float(np.linalg.norm(kp[a, :2] - kp[b, :2]))
                    # Raised arms narrow the shoulder points by up to a quarter and shrug
                    # them up, so the trunk can reach 2.6 shoulder widths; no limb reaches 3.
                    assert bone < 3.0 * width, (seed, pose, a.name, b.name)
