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


def _best_score(child: SimChild, pose: str, start: float, end: float) -> float:
    from server.vision.recognition.moves import MOVEMENT_CLASSES

    rec = next(cls() for cls in MOVEMENT_CLASSES if cls().pose_id == pose)
    best, t = 0.0, start
    while t < end:
        best = max(best, rec.update(t, child.skeleton_at(t)))
        t += 1 / 15
    return best


def test_the_child_claps_and_jumps_when_a_line_asks_for_it() -> None:
    # Checked with the movements' own recognisers (server/vision/recognition/moves).
    recognised: dict[str, int] = {"clap": 0, "jump": 0}
    for seed in range(3):
        for pose in ("clap", "jump"):
            child = SimChild(SimChildConfig(**{**ALWAYS.__dict__, "seed": seed}))
            child.set_target(pose, now=0.0)
            plan = child._plan
            assert plan is not None and plan.pose == pose and plan.start == 1.0
            recognised[pose] += _best_score(child, pose, 0.0, plan.end) >= 0.5
            # Before its delay is over the child stands: not the movement yet.
            assert _best_score(child, pose, 0.0, 0.95) < 0.5
    # Seed 1 draws a toddler's clap low at its belly (one hand coming down on the other):
    # a clap by the definition, and by the recogniser (which measures the belly against
    # the child's own hips).
    assert recognised == {"clap": 3, "jump": 3}


def test_the_child_waves_a_raised_hand_side_to_side() -> None:
    # The wave recogniser still misses some of the generator's waves, so the definition's
    # facts are measured here: one wrist raised to the shoulder or above (image y down),
    # swinging side to side at least twice.
    import numpy as np

    from server.vision.skeleton import Joint

    for seed in range(3):
        child = SimChild(SimChildConfig(**{**ALWAYS.__dict__, "seed": seed}))
        child.set_target("wave", now=0.0)
        plan = child._plan
        assert plan is not None and plan.take is not None
        ts = np.arange(plan.start + 0.6, plan.end, 1 / 15)
        best = 0
        for wrist, shoulder in (
            (Joint.RIGHT_WRIST, Joint.RIGHT_SHOULDER),
            (Joint.LEFT_WRIST, Joint.LEFT_SHOULDER),
        ):
            rel = []
            for t in ts:
                sk = child.skeleton_at(float(t))
                assert sk is not None
                if sk.present[wrist] and sk.present[shoulder]:
                    rel.append(sk.keypoints[wrist, :2] - sk.keypoints[shoulder, :2])
            if len(rel) < 0.7 * len(ts):
                continue
            d = np.array(rel) / 120.0  # SHOULDER_PX at most
            if np.mean(d[:, 1] < 0.15) < 0.8:
                continue  # not the raised hand
            x, swings, armed = d[:, 0] - np.median(d[:, 0]), 0, False
            for v in x:
                if v < -0.08:
                    armed = True
                elif v > 0.08 and armed:
                    swings, armed = swings + 1, False
            best = max(best, swings)
        assert best >= 2, seed


def test_a_child_may_make_the_wrong_movement_or_none() -> None:
    wrong = SimChild(SimChildConfig(seed=1, p_correct=0.0, p_wrong=1.0, p_leave=0.0))
    made = set()
    for i in range(40):
        wrong.set_target("clap", now=10.0 * i)
        assert wrong._plan is not None and wrong._plan.pose != "clap"
        made.add(wrong._plan.pose)
    assert "jump" in made or "wave" in made or "march" in made
    lazy = SimChild(SimChildConfig(p_correct=0.0, p_wrong=0.0, p_leave=0.0))
    lazy.set_target("clap", now=0.0)
    assert _best_score(lazy, "clap", 0.0, 6.0) < 0.5
