"""The engine's parts on their own: ladder, praise, attention, judge, trial store."""

from __future__ import annotations

import random
from datetime import UTC, datetime

import pytest

from server.game.prompting.attention import AttentionWatch, TrialClock
from server.game.prompting.judge import ResponseJudge
from server.game.prompting.praise import PraiseGiver
from server.game.prompting.prompts import ladder_step, phrase
from server.game.trials.records import InMemoryTrialStore, TrialRecord
from server.vision.recognition.classifier import PoseScores


def test_the_ladder_goes_from_least_to_most_help() -> None:
    steps = [ladder_step(r) for r in range(5)]
    assert [s.kind for s in steps] == [
        "independent",
        "verbal",
        "gestural",
        "therapist",
        "therapist",
    ]
    assert steps[0].demonstrate and not steps[1].demonstrate
    assert steps[2].demonstrate and steps[2].speed < 1.0 and steps[2].highlight
    assert steps[3].ask_therapist and not steps[1].ask_therapist
    with pytest.raises(ValueError):
        ladder_step(-1)


def test_phrases_speak_the_sessions_language_with_the_childs_name() -> None:
    assert phrase("verbal", "fr", name="Léo", label="Sur la tête") == (
        "Allez Léo, fais comme moi : Sur la tête !"
    )
    assert phrase("invite", "en", name="Sam") == "Your turn, Sam!"
    assert phrase("invite", "de", name="Sam") == "Your turn, Sam!", "unknown language: English"


def test_praise_varies_names_the_child_and_is_stronger_when_independent() -> None:
    giver = PraiseGiver(random.Random(3))
    texts = [giver.praise("Léo", "fr", strong=True).text for _ in range(12)]
    assert all("Léo" in t for t in texts)
    assert all(a != b for a, b in zip(texts, texts[1:], strict=False)), "never twice in a row"
    weak = giver.praise("Sam", "en", strong=False)
    assert not weak.strong and weak.picture_url.endswith("reward.svg")
    assert weak.to_payload()["text"] == weak.text


def test_the_trial_clock_stops_while_paused() -> None:
    clock = TrialClock()
    clock.start(10.0)
    clock.pause(12.0)
    assert clock.elapsed(20.0) == 2.0
    clock.resume(20.0)
    assert clock.elapsed(21.5) == 3.5


def test_attention_away_recall_back_and_long_absence() -> None:
    watch = AttentionWatch(grace_s=1.0, recall_every_s=5.0, absence_pause_s=20.0)
    assert watch.update(0.0, True) == []
    assert watch.update(0.5, False) == []
    assert watch.update(1.6, False) == ["away", "recall"]
    assert watch.update(3.0, None) == []
    assert watch.update(6.7, None) == ["recall"]
    assert watch.update(10.0, True) == ["back"]
    assert watch.update(11.0, False) == []
    events = [e for t in range(12, 33) for e in watch.update(float(t), False)]
    assert events.count("long_absence") == 1
    assert watch.absent_for(32.0) == 21.0


def _scores(label: str, conf: float = 0.9, *, mirrored: bool = False) -> PoseScores:
    return PoseScores(label, conf, {"hands_up": conf if label == "hands_up" else 0.1}, mirrored)


def test_the_judge_wants_the_target_held_over_the_threshold() -> None:
    judge = ResponseJudge("hands_up", hold_s=0.5, threshold=0.5, mirror_ok=True)
    assert judge.update(0.0, _scores("hands_up", 0.4)) is None  # under the threshold
    assert judge.update(0.1, _scores("hands_up")) is None
    assert judge.update(0.4, _scores("hands_up")) is None
    verdict = judge.update(0.65, _scores("hands_up"))
    assert verdict is not None and verdict.kind == "correct" and verdict.onset_t == 0.1
    assert judge.best_target_confidence == 0.9


def test_the_judge_calls_a_wrong_pose_held_wrong() -> None:
    judge = ResponseJudge("hands_up", hold_s=0.5, threshold=0.5, mirror_ok=True)
    for t in (0.0, 0.2, 0.4):
        assert judge.update(t, _scores("arms_crossed")) is None
    verdict = judge.update(0.6, _scores("arms_crossed"))
    assert verdict is not None and (verdict.kind, verdict.label) == ("wrong", "arms_crossed")


def test_a_mirrored_pose_counts_only_when_the_pose_allows_it() -> None:
    strict = ResponseJudge("hands_up", hold_s=0.2, threshold=0.5, mirror_ok=False)
    lenient = ResponseJudge("hands_up", hold_s=0.2, threshold=0.5, mirror_ok=True)
    for t in (0.0, 0.1, 0.3):
        s = _scores("hands_up", mirrored=True)
        strict_verdict, lenient_verdict = strict.update(t, s), lenient.update(t, s)
    assert strict_verdict is None
    assert lenient_verdict is not None and lenient_verdict.kind == "correct"


def _record(index: int, outcome: str = "no_response") -> TrialRecord:
    now = datetime.now(UTC)
    return TrialRecord.model_validate(
        {
            "session_id": "s1",
            "index": index,
            "line_index": index,
            "pose_id": "hands_up",
            "prompt_level": 0,
            "outcome": outcome,
            "started_at": now,
            "ended_at": now,
        }
    )


def test_the_trial_store_keeps_order_and_replaces_by_index() -> None:
    store = InMemoryTrialStore()
    store.add(_record(1))
    store.add(_record(0))
    assert [r.index for r in store.list("s1")] == [0, 1]
    store.replace(_record(1, "skipped"))
    assert store.list("s1")[1].outcome == "skipped"
    assert store.list("other") == []
    with pytest.raises(KeyError):
        store.replace(_record(7))
    assert store.list("s1")[0].model_dump(mode="json")["started_at"].endswith("Z")
