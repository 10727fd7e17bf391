"""Why a child did not respond, on the real engine with the simulated robot: each cause from
an observation stream made for it, the ladder's answer to it, and the trial's record."""

from __future__ import annotations

from typing import Any

import numpy as np

from server.game.prompting.causes import WindowAnalysis
from server.game.prompting.likeness import LikenessFeed
from server.game.session.settings import SessionSettings
from server.library.loading import load_library
from server.paths import RHYMES_DIR
from server.vision.child.facing import facing
from server.vision.recognition.similarity import Likeness
from server.vision.skeleton import Joint, Skeleton
from server.vision.synthetic.sequences import rolling_hands
from tests.game.harness import Body, Harness, imitate_after, never, play, scores_for
from tests.vision.arms2d import REST, child

# Short windows and one prompt rung: every scenario is two windows (more with recalls).
SETTINGS: dict[str, Any] = {"response_window_s": 3.0, "prompt_rungs": 1}
ENCOURAGE = "Tu peux le faire, Léo ! Essaie avec moi."
LOOK = "Léo, regarde-moi ! Je te montre."


async def first_line(h: Harness) -> None:
    await h.session.start()
    await h.wait_for(lambda: len(h.records()) == 1)
    await h.session.stop()


def still_child(**kwargs: Any) -> Body:
    """A child standing still, arms down, with the estimator's jitter."""
    rng = np.random.default_rng(3)

    def body(_state: dict[str, Any], _since: float | None, _label: str | None) -> Skeleton:
        return child(REST, REST, jitter=1.5, rng=rng, **kwargs)

    return body


def windows(h: Harness) -> int:
    """How many response windows opened (a window's first state carries its deadline)."""
    count, open_ = 0, False
    for state in h.topics("state"):
        now_open = state["phase"] == "respond"
        count += now_open and not open_
        open_ = now_open
    return count


def test_a_still_child_facing_the_robot_is_no_movement_and_gets_encouragement() -> None:
    h = play(first_line, never, body=still_child(), **SETTINGS)
    (record,) = h.records()
    assert record.outcome == "no_response" and record.cause == "no_movement"
    # Arms down against hands up: far off, both arms to raise.
    assert record.similarity is not None and record.similarity < 0.3
    assert record.fix == "arms_higher"
    said = h.robot_said()
    assert said.count(ENCOURAGE) == 1
    assert said.index(ENCOURAGE) < said.index("Allez Léo, fais comme moi : Mains en l'air !")


def test_a_child_facing_away_is_called_back_once_per_rung_before_the_ladder_climbs() -> None:
    # (a long absence pause later than the two rungs take, so the windows end inattentive)
    h = play(
        first_line, never, body=still_child(facing_away=True), **SETTINGS, absence_pause_s=120.0
    )
    (record,) = h.records()
    assert record.cause == "inattentive" and record.prompt_level == 1
    said = h.robot_said()
    assert said.count(LOOK) == 2, said  # once at rung 0, once at rung 1: bounded
    # Each rung is shown again after the call: 2 rungs x 2 windows.
    assert windows(h) == 4
    first_look = said.index(LOOK)
    assert said.index("Allez Léo, fais comme moi : Mains en l'air !") > first_look
    # "Je te montre": after each call the gesture is shown again (the verbal rung too).
    # (the attention-getters' wave, while they look away, is not a demonstration)
    wave = h.library.gestures["wave"].to_payload()
    demos = [p for p in h.topics("robot") if p["action"] == "gesture" and p["gesture"] != wave]
    assert len(demos) == 4
    assert ENCOURAGE not in said


def test_a_child_raising_the_arms_halfway_attempted_and_hears_the_fix_with_a_slow_demo() -> None:
    def raising(_state: dict[str, Any], since: float | None, _label: str | None) -> Skeleton:
        # From hanging to level-and-a-bit during the first 2 s of each window.
        angle = 8.0 + 46.0 * min(since or 0.0, 2.0)
        return child((angle, 5.0), (angle, 5.0))

    h = play(first_line, never, body=raising, **SETTINGS)
    (record,) = h.records()
    assert record.outcome == "no_response" and record.cause == "attempted"
    assert record.response_pose is None  # they moved, but no other pose was recognised
    assert record.fix == "arms_higher"
    # Half way up from hanging, held: partly there, and under the verdict's threshold (it was
    # never recognised as the pose: server/game/prompting/closeness.py).
    threshold = SessionSettings(child_name="x", rhyme_id="x").confidence_threshold
    assert record.similarity is not None and 0.3 < record.similarity < threshold
    said = h.robot_said()
    fix = said.index("Lève les bras plus haut !")
    assert said.index("Allez Léo, fais comme moi : Mains en l'air !") > fix
    # The verbal rung shows the gesture again, slowly, after an attempt.
    speeds = [p["speed"] for p in h.topics("robot") if p["action"] == "gesture"]
    assert speeds == [1.0, 0.6]
    # The dashboard saw how close the child came while the window was open, in French.
    live = [s["likeness"] for s in h.topics("state") if s["likeness"] is not None]
    assert live, "no live likeness published"
    assert all(s["phase"] == "respond" for s in h.topics("state") if s["likeness"] is not None)
    assert live[-1]["fix"] == "arms_higher" and live[-1]["advice"] == "Lève les bras plus haut !"
    # Bounded rate: at most two updates a second over two 3 s windows (plus the first).
    assert len(live) <= 2 * 2 * 3 + 2, len(live)


def test_another_pose_held_is_an_attempt_naming_that_pose_and_its_fix() -> None:
    def head(_state: dict[str, Any], since: float | None) -> str | None:
        return "hands_on_head" if since is not None and since > 1.0 else "none"

    def body(_state: dict[str, Any], _since: float | None, label: str | None) -> Skeleton:
        return child((150.0, 95.0), (150.0, 95.0)) if label == "hands_on_head" else child()

    h = play(first_line, head, body=body, **SETTINGS)
    (record,) = h.records()
    assert record.outcome == "incorrect" and record.cause == "attempted"
    assert record.response_pose == "hands_on_head"
    assert record.fix == "elbows_straighten"
    assert record.similarity is not None and record.similarity < 0.8
    assert "Tends bien les bras !" in h.robot_said()


def test_a_child_mostly_out_of_view_is_absent_and_the_ladder_is_unchanged() -> None:
    def flickering(_state: dict[str, Any], since: float | None) -> str | None:
        # Seen 0.2 s in each second: never away long enough to stop the clock.
        if since is None:
            return "none"
        return "none" if since % 1.0 < 0.2 else None

    h = play(first_line, flickering, body=still_child(), **SETTINGS)
    (record,) = h.records()
    assert record.outcome == "no_response" and record.cause == "absent"
    said = h.robot_said()
    assert LOOK not in said and ENCOURAGE not in said
    speeds = [p["speed"] for p in h.topics("robot") if p["action"] == "gesture"]
    assert speeds == [1.0]


def test_without_skeletons_the_cause_is_not_guessed() -> None:
    h = play(first_line, never, **SETTINGS)
    (record,) = h.records()
    assert record.cause is None and record.similarity is None and record.fix is None
    assert ENCOURAGE not in h.robot_said()


def test_keypoint_jitter_is_not_movement_but_a_waving_hand_is() -> None:
    rng = np.random.default_rng(8)
    jittery = WindowAnalysis("hands_up", None, mirror_ok=True)
    waving = WindowAnalysis("hands_up", None, mirror_ok=True)
    for i in range(80):  # 8 s at 10 frames a second
        t = i * 0.1
        # 4 px of noise on a 120 px shoulder width: more than a good estimator's.
        jittery.update(t, scores_for("none"), child(jitter=4.0, rng=rng))
        wave = 120.0 + 30.0 * np.sin(2 * np.pi * t)
        waving.update(t, scores_for("none"), child(right=(wave, 40.0)))
    assert jittery.conclude().cause == "no_movement"
    assert waving.conclude().cause == "attempted"


def test_the_live_likeness_is_published_only_on_a_real_change_and_at_a_bounded_rate() -> None:
    feed = LikenessFeed()
    assert not feed.offer(0.0, None)  # nothing to show yet
    assert feed.offer(0.1, Likeness(0.5, "arms_higher"))
    assert not feed.offer(0.3, Likeness(0.9, "arms_higher"))  # too soon after the last
    assert not feed.offer(0.7, Likeness(0.52, "arms_higher"))  # jitter, not a change
    assert feed.offer(0.8, Likeness(0.6, "arms_higher"))
    assert feed.offer(1.4, Likeness(0.6, "elbows_straighten"))  # another fix
    assert feed.offer(2.0, None)  # the child can no longer be judged


def test_a_success_keeps_how_close_the_held_pose_was_and_no_cause() -> None:
    def body(_state: dict[str, Any], _since: float | None, label: str | None) -> Skeleton:
        return child((165.0, 10.0), (160.0, 15.0)) if label == "hands_up" else child()

    h = play(first_line, imitate_after(1.0), body=body, **SETTINGS)
    (record,) = h.records()
    assert record.outcome == "independent_correct" and record.cause is None
    # Held as long as the verdict needed: at least as close as the recogniser was sure (0.9),
    # the target itself once the smoothing caught up.
    assert record.similarity is not None and record.similarity >= 0.9 and record.fix is None


def test_a_rolling_is_scored_on_its_speed_and_a_slow_one_is_told_to_go_faster() -> None:
    pose = load_library(RHYMES_DIR).poses["rolling_hands"]
    rng = np.random.default_rng(2)
    found = []
    for period in ((0.6, 0.9), (2.6, 2.8)):
        analysis = WindowAnalysis.for_pose(pose)
        for t, sk in rolling_hands(rng, 4.0, period_s=period).frames:
            analysis.update(t, None if sk is None else scores_for("none"), sk)
        found.append(analysis.conclude())
    steady, slow = found
    assert steady.cause == "attempted" and steady.likeness is not None
    assert steady.likeness.score >= 0.8
    assert slow.cause == "attempted" and slow.likeness is not None
    assert slow.likeness.fix == "roll_faster" and slow.likeness.score < steady.likeness.score


def test_a_hand_hiding_the_nose_is_not_a_turned_head() -> None:
    # Finger on lips: the hand covers the nose, the eyes still look at the robot.
    kp = child((20.0, 150.0), REST, hide=(Joint.NOSE,)).keypoints.copy()
    kp[Joint.RIGHT_WRIST] = (318.0, 150.0, 0.9)  # at the lips, under the hidden nose
    shush = Skeleton(kp)
    turned = child(REST, REST, facing_away=True)
    assert facing(shush) == "unknown" and facing(turned) == "away"
    analysis = WindowAnalysis("finger_on_lips", None, mirror_ok=True)
    for i in range(30):
        analysis.update(i * 0.1, scores_for("none"), shush)
    assert analysis.conclude().cause == "no_movement"
