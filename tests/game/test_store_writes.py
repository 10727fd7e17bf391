"""The game's database writes, off the event loop: a stalled store holds up neither the game
nor the emergency stop, a trial is reported only once stored, writes keep their order, and a
failed write is an alert while the game goes on."""

from __future__ import annotations

import asyncio
import threading
from collections.abc import Callable, Coroutine
from dataclasses import dataclass, field
from typing import Any

from server.game.trials.records import InMemoryTrialStore, TrialRecord
from server.game.virtual_time import VirtualTimeLoop, run_virtual
from tests.game.harness import Harness, imitate_after

GATE_TIMEOUT_S = 10.0  # a test that forgets to open the gate fails instead of hanging


class GatedStore(InMemoryTrialStore):
    """A store whose writes wait until the test opens the gate, like a stalled disk; it
    notes each write it completes, in order."""

    def __init__(self) -> None:
        super().__init__()
        self.gate = threading.Event()
        self.entered = threading.Event()
        self.done: list[tuple[str, int, str]] = []

    def _wait(self) -> None:
        self.entered.set()
        if not self.gate.wait(GATE_TIMEOUT_S):
            raise TimeoutError("the test never opened the gate")

    def add(self, record: TrialRecord) -> None:
        self._wait()
        super().add(record)
        self.done.append(("add", record.index, record.outcome))

    def replace(self, record: TrialRecord) -> None:
        self._wait()
        super().replace(record)
        self.done.append(("replace", record.index, record.outcome))


class FailingStore(InMemoryTrialStore):
    """A store that cannot write the first trial (a full disk, a lost database)."""

    def add(self, record: TrialRecord) -> None:
        if record.index == 0:
            raise OSError("disk full")
        super().add(record)


@dataclass
class CheckedHarness(Harness):
    """Notes, for each ``trial`` event, whether the store held that trial when it went out
    (as reported, or already in a later version: an override written meanwhile)."""

    stored_when_reported: list[bool] = field(default_factory=list)

    def publish(self, topic: str, payload: dict[str, Any]) -> None:
        if topic == "trial":
            stored = {r.index for r in self.store.list(payload["session_id"])}
            self.stored_when_reported.append(payload["index"] in stored)
        super().publish(topic, payload)


Scenario = Callable[[CheckedHarness], Coroutine[Any, Any, None]]


def play(scenario: Scenario, store: InMemoryTrialStore) -> CheckedHarness:
    async def main(loop: VirtualTimeLoop) -> CheckedHarness:
        harness = CheckedHarness(loop, policy=imitate_after(1.0), store=store)
        async with harness:
            await scenario(harness)
        return harness

    try:
        return run_virtual(main)
    finally:
        if isinstance(store, GatedStore):
            store.gate.set()  # never leave the writer thread waiting


def test_a_stalled_database_holds_up_neither_the_game_nor_the_emergency_stop() -> None:
    store = GatedStore()

    async def scenario(h: CheckedHarness) -> None:
        await h.session.start()
        await h.real_wait(store.entered.is_set)  # the first trial is being written
        # The write is stuck; the game praises the child and the therapist can stop the robot.
        await h.until_phase("praise", 0, since=0)
        await h.session.emergency_stop()
        assert h.topics("robot")[-1]["action"] == "stop"
        assert h.session.status == "paused"
        assert h.session.snapshot().payload()["alert"]["kind"] == "emergency_stop"
        # Nothing reported that a crash now would lose.
        assert h.topics("trial") == [] and h.records() == []
        store.gate.set()
        await h.real_wait(lambda: len(h.topics("trial")) == 1)
        assert h.topics("trial") == [h.records()[0].model_dump(mode="json")]

    h = play(scenario, store)
    assert h.stored_when_reported == [True]
    assert store.done == [("add", 0, "independent_correct")]


def test_an_override_of_a_trial_still_being_written_is_written_after_it() -> None:
    store = GatedStore()

    async def scenario(h: CheckedHarness) -> None:
        s = h.session
        await h.start_until("respond", 0)
        await s.pause()  # a skip while paused starts no new trial: the override is the skip's
        skip = asyncio.create_task(s.skip_line())
        await h.real_wait(store.entered.is_set)
        # The session knows its trial before the database does: it can be overridden now.
        override = asyncio.create_task(s.override("prompted_correct", "Dr Martin"))
        await asyncio.sleep(0.5)
        assert not skip.done() and not override.done()  # each answers once stored
        assert h.topics("trial") == []
        store.gate.set()
        fixed = await override
        await skip
        assert (fixed.outcome, fixed.override_from) == ("prompted_correct", "skipped")
        await s.stop()

    h = play(scenario, store)
    assert store.done[:2] == [("add", 0, "skipped"), ("replace", 0, "prompted_correct")]
    reported = [(t["index"], t["outcome"]) for t in h.topics("trial")]
    assert reported[:2] == [(0, "skipped"), (0, "prompted_correct")]
    assert all(h.stored_when_reported)
    assert h.records()[0].overridden_by == "Dr Martin"


def test_every_reported_trial_was_stored_first_and_states_keep_their_order() -> None:
    async def scenario(h: CheckedHarness) -> None:
        await h.session.start()
        await h.wait_for(lambda: h.session.status == "ended")

    h = play(scenario, InMemoryTrialStore())
    assert len(h.stored_when_reported) == 8 and all(h.stored_when_reported)
    assert [t["index"] for t in h.topics("trial")] == list(range(8))
    assert [r.line_index for r in h.records()] == list(range(8))


def test_a_trial_that_cannot_be_saved_is_an_alert_and_the_game_goes_on() -> None:
    async def scenario(h: CheckedHarness) -> None:
        await h.session.start()
        await h.wait_for(lambda: any(a["kind"] == "store_error" for a in h.topics("alert")))
        await h.wait_for(lambda: len(h.records()) == 1)
        await h.session.stop()

    h = play(scenario, FailingStore())
    alert = next(a for a in h.topics("alert") if a["kind"] == "store_error")
    assert "Trial 1 (line 1, independent correct) could not be saved" in alert["message"]
    assert "disk full" in alert["message"]
    # The next line played and was stored and reported; the lost one was never reported.
    assert [r.index for r in h.records()] == [1]
    assert [t["index"] for t in h.topics("trial")] == [1]
    assert all(h.stored_when_reported)
