"""A session that begins at a line: what a resumed session does, on virtual time."""

from __future__ import annotations

from typing import Any

import pytest

from server.game.manager import AlreadyResumed
from server.game.session.engine import SessionSettings
from server.game.session.state import Resume
from server.game.virtual_time import VirtualTimeLoop, run_virtual
from server.library.rhymes import Rhyme
from server.snapshot import Snapshot
from tests.game.harness import Harness


class Journal:
    """Keeps what the manager tells a journal."""

    def __init__(self) -> None:
        self.seen: list[dict[str, Any]] = []

    def opened(
        self,
        session_id: str,
        settings: SessionSettings,
        rhyme: Rhyme,
        language: str,
        *,
        start_line: int = 0,
        resumed_from: str | None = None,
    ) -> None:
        del settings, rhyme, language
        self.seen.append(
            {"session_id": session_id, "start_line": start_line, "resumed_from": resumed_from}
        )

    def changed(self, session_id: str, state: Snapshot) -> None:
        del session_id, state


def test_a_resumed_session_goes_on_at_its_start_line_as_the_same_session() -> None:
    """Same id, trials numbered on from the 5 it had, its clock going on, no new greeting."""
    journal = Journal()

    async def main(loop: VirtualTimeLoop) -> Harness:
        harness = Harness(loop)
        harness.manager._journal = journal
        settings = SessionSettings(child_name="Léo", rhyme_id="mains-en-lair", seed=1)
        resume = Resume("old1", trial_count=5, played_s=40.0, paused_s=3.0)
        harness.session = await harness.manager.create(settings, start_line=5, resume=resume)
        async with harness as h:
            first = h.session.snapshot().payload()
            assert first["session_id"] == "old1" and first["trial_count"] == 5
            assert first["timer"]["played_s"] == 40.0 and first["timer"]["paused_s"] == 3.0
            assert first["line_index"] == 5 and first["line"]["pose_id"] == "hands_on_hips"
            assert first["start_line"] == 5 and first["resumed_from"] == "old1"
            with pytest.raises(AlreadyResumed):
                await h.manager.create(settings, start_line=5, resume=resume)
            await h.session.start()
            await h.wait_for(lambda: h.session.status == "ended")
        return harness

    h = run_virtual(main)
    records = h.records()
    assert [r.line_index for r in records] == [5, 6, 7]
    assert [r.index for r in records] == [5, 6, 7]
    assert {r.session_id for r in records} == {"old1"}
    assert [r.outcome for r in records] == ["independent_correct"] * 3
    said = h.robot_said()
    assert said[0].startswith("Re-bonjour Léo") and "continue" in said[0]
    assert not any(s.startswith("Bonjour") for s in said)
    assert "Mains en l'air" not in said and "Sur les côtés" in said
    assert journal.seen[-1] == {"session_id": "old1", "start_line": 5, "resumed_from": "old1"}


def test_a_start_line_outside_the_rhyme_is_refused() -> None:
    async def main(loop: VirtualTimeLoop) -> None:
        async with Harness(loop) as h:
            settings = SessionSettings(child_name="Léo", rhyme_id="mains-en-lair")
            for bad in (-1, 8):
                with pytest.raises(ValueError, match="not a line"):
                    await h.manager.create(settings, start_line=bad)
            assert h.manager.list() == [h.session]
            assert h.session.start_line == 0 and h.session.resumed_from is None

    run_virtual(main)
