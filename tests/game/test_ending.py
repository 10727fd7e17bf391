"""How a session ends (issue 21, point 3): praise what was done, and end a short or failed
session gently. A real session on virtual time with a scripted child."""

from __future__ import annotations

from typing import Any

from tests.game.harness import Harness, imitate_after, never, play


async def _to_the_end(h: Harness) -> None:
    await h.session.start()
    await h.wait_for(lambda: h.session.status == "ended", within=3600)


def _ending(h: Harness) -> Any:
    return h.topics("state")[-1]["ending"]


def test_a_child_who_did_every_line_hears_the_rhymes_own_praise() -> None:
    h = play(_to_the_end, imitate_after(1.0), prompt_rungs=0)
    assert _ending(h) == "complete"
    assert "tu as super bien joué" in h.robot_said()[-1]


def test_a_child_who_did_no_line_is_thanked_not_praised() -> None:
    h = play(_to_the_end, never, prompt_rungs=0, response_window_s=1.0)
    assert [r.outcome for r in h.records()] == ["no_response"] * 8
    assert _ending(h) == "tried"
    goodbye = h.robot_said()[-1]
    assert goodbye.startswith("C'est fini pour aujourd'hui, Léo") and "Merci" in goodbye
    assert "bien joué" not in goodbye and "Bravo" not in goodbye


def test_a_child_who_did_a_few_lines_hears_how_many() -> None:
    def two_lines(state: dict[str, Any], since: float | None) -> str | None:
        if state["line_index"] < 2:
            return imitate_after(0.5)(state, since)
        return "none"

    h = play(_to_the_end, two_lines, prompt_rungs=0, response_window_s=3.0)
    assert _ending(h) == "tried"
    assert "Tu as fait 2 gestes avec moi" in h.robot_said()[-1]


def test_a_session_stopped_after_one_line_ends_quietly() -> None:
    async def one_line(h: Harness) -> None:
        await h.session.start()
        await h.wait_for(lambda: len(h.records()) == 1)
        await h.session.stop()

    h = play(one_line, imitate_after(1.0), prompt_rungs=0)
    assert _ending(h) == "stopped"
    said = h.robot_said()
    assert not any("bien joué" in s or s.startswith("C'est fini") for s in said), said
