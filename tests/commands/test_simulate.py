"""`comptine simulate --child learning --json`: whole planned sessions on the real engine,
checked against the programme's rules recomputed from the printed trials alone."""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from typing import Any

import pytest

from server.commands.simulate import simulate

pytestmark = pytest.mark.timeout(900)
CORRECT = {"independent_correct", "prompted_correct"}
FAILED = {"incorrect", "no_response"}
KEPT_UP = {"mastered", "maintenance"}


def run(capsys: pytest.CaptureFixture[str], sessions: int, seed: int) -> list[dict[str, Any]]:
    args = argparse.Namespace(
        child="learning",
        sessions=sessions,
        seed=seed,
        rhyme=None,
        never=None,
        data_dir=None,
        json=True,
    )
    assert simulate(args) == 0
    return [
        json.loads(line) for line in capsys.readouterr().out.splitlines() if line.startswith("{")
    ]


def first_mastery_by_recount(played: list[dict[str, Any]]) -> dict[str, int]:
    """The session (1-based) where each gesture first meets the default criterion (90 %
    independent, 4 scored trials, 3 sessions in a row), from the printed trials alone."""
    streak: dict[str, int] = defaultdict(int)
    mastered: dict[str, int] = {}
    for session in played:
        per: dict[str, list[str]] = defaultdict(list)
        for trial in session["trials"]:
            if trial["outcome"] in CORRECT | FAILED:
                per[trial["gesture"]].append(trial["outcome"])
        for gesture, outcomes in per.items():
            met = len(outcomes) >= 4 and outcomes.count("independent_correct") >= 0.9 * len(
                outcomes
            )
            streak[gesture] = streak[gesture] + 1 if met else 0
            if streak[gesture] >= 3 and gesture not in mastered:
                mastered[gesture] = session["session"]
    return mastered


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_six_sessions_follow_the_programme_rules(
    capsys: pytest.CaptureFixture[str], seed: int
) -> None:
    played = run(capsys, 6, seed)
    assert [s["session"] for s in played] == [1, 2, 3, 4, 5, 6]
    never = played[0]["never_learned"]
    recount = first_mastery_by_recount(played)
    assert recount, "the learning child masters something in six sessions"
    status_before: dict[str, str] = {}
    for session in played:
        statuses = {t["gesture"]: t["status"] for t in session["targets"]}
        # Mastered exactly on the session where the recount first meets the criterion.
        for gesture, status in statuses.items():
            if status == "mastered" and status_before.get(gesture) not in KEPT_UP:
                assert recount.get(gesture) == session["session"], (gesture, session["session"])
        for gesture, at in recount.items():
            if at == session["session"]:
                assert statuses[gesture] == "mastered", (gesture, at)
        # A target mastered before this session appears only as a probe (or to end or rest on).
        for trial in session["trials"]:
            if status_before.get(trial["gesture"]) in KEPT_UP:
                assert trial["purpose"] in {"probe", "last", "break"}, trial
        # Within the cap and one trial; the end on the plan's likeliest success.
        assert session["played_s"] <= session["plan"]["cap_s"] + 60.0
        assert session["trials"][-1]["purpose"] in {"last", "break"}
        # Three failures in a row: a break (the easy gesture) or the end.
        outcomes = [t["outcome"] for t in session["trials"]]
        for i in range(len(outcomes) - 3):
            if (
                all(o in FAILED for o in outcomes[i : i + 3])
                and session["plan"]["easy_line"] is not None
            ):
                assert session["trials"][i + 3]["purpose"] == "break", (session["session"], i)
        assert statuses.get(never) not in KEPT_UP, "the never-learned gesture is never mastered"
        status_before = statuses
    # The start rung never rises while the child keeps succeeding (and does fall).
    starts: dict[str, list[tuple[int, bool]]] = defaultdict(list)
    for session in played:
        per: dict[str, list[dict[str, Any]]] = defaultdict(list)
        for trial in session["trials"]:
            per[trial["gesture"]].append(trial)
        for gesture, trials in per.items():
            first = next(t for t in trials if t["purpose"] != "break")["start_rung"]
            # Succeeding: correct at the rung the trial started at, no failure within it.
            kept = all(
                t["outcome"] in CORRECT and t["prompt_level"] <= t["start_rung"] for t in trials
            )
            starts[gesture].append((first, kept))
    for gesture, course in starts.items():
        for (rung, all_correct), (following, _) in zip(course, course[1:], strict=False):
            if all_correct:
                assert following <= rung, (gesture, course)
    assert any(
        a > b
        for course in starts.values()
        for (a, _), (b, _) in zip(course, course[1:], strict=False)
    ), "some prompt faded"


def test_the_same_seed_gives_the_same_plans(capsys: pytest.CaptureFixture[str]) -> None:
    once = run(capsys, 2, 7)
    again = run(capsys, 2, 7)
    assert [s["plan"] for s in once] == [s["plan"] for s in again]
    assert [s["trials"] for s in once] == [s["trials"] for s in again]
    other = run(capsys, 2, 8)
    assert [s["trials"] for s in other] != [s["trials"] for s in once]
