"""The session manager: creation, lookup, one playing session, observation routing."""

from __future__ import annotations

import pytest

from server.events import Publish
from server.game.session.engine import InvalidAction, SessionSettings
from server.game.virtual_time import VirtualTimeLoop, run_virtual
from server.robot.backends.sim.robot import SimulatedRobot
from server.snapshot import Snapshot
from server.vision.observation import PoseObservation
from tests.game.harness import Harness, never, play, scores_for


def test_sessions_are_created_found_and_only_one_plays_at_a_time() -> None:
    seen: list[Snapshot] = []

    async def main(loop: VirtualTimeLoop) -> None:
        async with Harness(loop) as h:
            manager = h.manager
            manager._on_state = seen.append  # what a simulated child would follow
            with pytest.raises(ValueError, match="unknown rhyme 'nope'"):
                await manager.create(SessionSettings(child_name="A", rhyme_id="nope"))
            with pytest.raises(KeyError):
                manager.get("missing")
            other = await manager.create(SessionSettings(child_name="Sam", rhyme_id="hands-up"))
            assert manager.get(other.session_id) is other
            assert manager.list() == [h.session, other]
            assert manager.active is None
            await h.session.start()
            assert manager.active is h.session
            with pytest.raises(InvalidAction, match="is playing"):
                await other.start()
            await h.session.stop()
            await other.start()
            assert manager.active is other
            assert seen[-1].child_name == "Sam" and seen[-1].language == "en"
            await manager.close()
            assert other.status == "ended"

    run_virtual(main)


def test_observations_are_published_at_most_ten_times_a_second() -> None:
    async def main(loop: VirtualTimeLoop) -> Harness:
        async with Harness(loop) as h:
            h.events.clear()
            for i in range(30):
                h.manager.observe(
                    PoseObservation(100.0 + i / 30, True, None, scores_for("hands_up"))
                )
            return h

    h = run_virtual(main)
    published = h.topics("observation")
    assert 9 <= len(published) <= 11
    assert published[0]["label"] == "hands_up" and published[0]["scores"] == {"hands_up": 0.9}


def test_the_next_session_starts_while_the_last_one_says_goodbye() -> None:
    async def scenario(h: Harness) -> None:
        first = h.session
        await first.start()
        for i in range(8):
            await h.until_phase("respond", i)
            await first.skip_line()  # after the last line: the outro begins
        await h.wait_for(lambda: first.phase == "ended")
        assert first.status == "running"
        second = await h.manager.create(SessionSettings(child_name="Sam", rhyme_id="hands-up"))
        with pytest.raises(InvalidAction, match="is playing"):
            await second.start()  # the session itself still refuses: one owner, one robot
        await h.manager.start(second)  # the manager ends the goodbye first
        assert first.snapshot().payload()["status"] == "ended"
        assert h.manager.active is second and second.status == "running", (
            second.snapshot().payload()
        )
        # A session still playing its lines is never ended for another.
        third = await h.manager.create(SessionSettings(child_name="Noé", rhyme_id="hands-up"))
        with pytest.raises(InvalidAction, match="is playing"):
            await h.manager.start(third)
        assert second.status == "running", second.snapshot().payload()
        await second.stop()

    h = play(scenario, never, make_robot=LongGoodbyeRobot)
    assert [r.outcome for r in h.records()] == ["skipped"] * 8


class LongGoodbyeRobot(SimulatedRobot):
    """A simulated robot saying everything at once but its goodbye, which lasts until cut
    (the test never races the end of the outro)."""

    def __init__(self, publish: Publish) -> None:
        super().__init__(publish, time_scale=0.0)

    def speak(self, text: str, language: str) -> None:
        super().speak(text, language)
        if text.startswith("C'est fini"):  # the French outro
            self._interrupt.wait(60.0)
