"""Property test of the session's invariants (issue 10): random interleavings of therapist
commands, camera and robot losses and returns, and what the child does, on the real engine
and robot worker with a virtual clock; the simulated robot is the backend.

Checked after every step:
- after an emergency stop (once it has answered) no motion or sound reaches the robot until
  the release;
- at most one trial per line visit (a second trial of a line needs a repeat or a previous in
  between), numbered in order, and none lost: every trial kept is stored and announced;
- the session is ready, running (a script plays), ended, or paused with a stated reason;
- no command raises anything but InvalidAction (which the REST layer answers with a 409).

Budget (fixed, derandomized so CI sees the same runs): ``MAX_EXAMPLES`` runs of up to
``STEPS`` steps each, about 20 s on a shared 2-core machine (19.3 s measured with other jobs
running). For a longer random search, set ``derandomize=False`` and raise ``MAX_EXAMPLES``
locally (300 random runs passed in 86 s).
"""

from __future__ import annotations

import asyncio
import concurrent.futures
from typing import Any

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, invariant, rule

from server.game.engine import InvalidAction
from server.game.records import OUTCOMES
from server.robot.base import StopReport
from server.robot.safety import PRESSED
from tests.game.harness import Harness
from tests.game.vtime import VirtualTimeLoop

MAX_EXAMPLES = 60
STEPS = 30
# Every robot call that moves or sounds (the head and the base too).
MOVES = frozenset({"speak", "audio", "gesture", "rest", "look", "turn_base"})
VERBS = ("pause", "resume", "skip", "repeat", "previous", "emergency_stop", "release", "stop")


class SessionMachine(RuleBasedStateMachine):
    """One session, started, under random news and commands."""

    def __init__(self) -> None:
        super().__init__()
        self.loop = VirtualTimeLoop()
        self.child = "correct"  # what the child does: correct, wrong, nobody
        self.h = Harness(self.loop, policy=self._policy, settings={"between_lines_s": 1.0})
        self.new_visits: list[int] = []  # trials recorded when a repeat/previous was accepted
        self._mark_the_latch()
        self._run(self.h.__aenter__())
        self._run(self.h.session.start())

    def _mark_the_latch(self) -> None:
        """Note in the events when the worker's latch holds: from just after it is set (the
        stop has reached the robot) to just before it is cleared."""
        worker, events = self.h.worker, self.h.events
        stop, release = worker.stop_now, worker.release_now

        def stop_now(reason: str = PRESSED) -> concurrent.futures.Future[StopReport]:
            answer = stop(reason)
            # Once the robot has had the stop (on the stop's own thread).
            answer.add_done_callback(lambda _: events.append(("test", {"action": "latched"})))
            return answer

        def release_now() -> concurrent.futures.Future[None]:
            events.append(("test", {"action": "released"}))
            return release()

        worker.stop_now = stop_now  # type: ignore[method-assign]
        worker.release_now = release_now  # type: ignore[method-assign]

    def _policy(self, state: dict[str, Any], since: float | None) -> str | None:
        if self.child == "nobody":
            return None
        line = state["line"]
        if since is None or line is None or since < 0.5:
            return "none"
        return str(line["pose_id"]) if self.child == "correct" else "arms_crossed"

    def _run(self, coro: Any) -> Any:
        return self.loop.run_until_complete(coro)

    def teardown(self) -> None:
        self._run(self.h.__aexit__(None, None, None))
        self.loop.close()

    # ----- steps -----

    async def _command(self, verb: str, outcome: str = "incorrect") -> None:
        s, m = self.h.session, self.h.manager
        count = len(s._ctx.records)
        try:
            if verb == "emergency_stop":
                await m.emergency_stop()
            elif verb == "release":
                await m.release_stop()
            elif verb == "override":
                await s.override(outcome, "therapist")
            else:
                await getattr(
                    s,
                    {"skip": "skip_line", "repeat": "repeat_line"}.get(verb, verb)
                    if verb not in ("previous",)
                    else "previous_line",
                )()
                if verb in ("repeat", "previous"):
                    # The visit begins when the owner applies the command: after the trials
                    # counted before the call, and at the latest after those counted once it
                    # returned (a command sent at the same moment may record one in between).
                    self.new_visits += [count, len(s._ctx.records)]
        except InvalidAction as exc:
            assert exc.message, "a refusal says why"

    @rule(verb=st.sampled_from(VERBS), wait=st.floats(0, 3))
    def command(self, verb: str, wait: float) -> None:
        self._run(self._then_wait(self._command(verb), wait))

    @rule(outcome=st.sampled_from([*OUTCOMES, "great"]))
    def override(self, outcome: str) -> None:
        self._run(self._command("override", outcome))

    @rule(first=st.sampled_from(VERBS), second=st.sampled_from(VERBS))
    def two_requests_at_once(self, first: str, second: str) -> None:
        async def both() -> None:
            await asyncio.gather(self._command(first), self._command(second))

        self._run(both())

    @rule(connected=st.booleans(), wait=st.floats(0, 5))
    def camera(self, connected: bool, wait: float) -> None:
        self.h.manager.set_camera_connected(connected)
        self._run(self._then_wait(asyncio.sleep(0), wait))

    @rule(reachable=st.booleans())
    def robot(self, reachable: bool) -> None:
        self.h.robot.set_reachable(reachable)
        # The worker notices on its own thread, in real time.
        self._run(self.h.real_wait(lambda: self.h.worker.is_connected == reachable, 2.0))

    @rule(does=st.sampled_from(["correct", "wrong", "nobody"]), wait=st.floats(0, 30))
    def child_does(self, does: str, wait: float) -> None:
        self.child = does
        self._run(self._then_wait(asyncio.sleep(0), wait))

    async def _then_wait(self, first: Any, seconds: float) -> None:
        await first
        await asyncio.sleep(seconds)
        await self.h.manager.writer.drain()

    async def _snapshot(self) -> dict[str, Any]:
        return self.h.session.snapshot()  # the deadline reads the running loop's clock

    # ----- invariants -----

    @invariant()
    def nothing_moves_between_a_stop_and_its_release(self) -> None:
        latched = False
        for topic, payload in self.h.events:
            action = payload.get("action")
            if topic == "test":
                latched = action == "latched"
                continue
            elif latched and topic == "robot":
                assert action not in MOVES, f"the robot did {action!r} while stopped"

    @invariant()
    def one_trial_per_line_visit_and_none_lost(self) -> None:
        kept = self.h.session._ctx.records
        assert [r.index for r in kept] == list(range(len(kept)))
        last_of_line: dict[int, int] = {}
        for i, record in enumerate(kept):
            before = last_of_line.get(record.line_index)
            if before is not None:
                assert any(before < n <= i for n in self.new_visits), (
                    f"line {record.line_index} recorded twice in one visit"
                )
            last_of_line[record.line_index] = i
        if not self.h.manager.writer.busy:
            stored = self.h.records()
            assert [r.index for r in stored] == [r.index for r in kept], "a trial was lost"
            announced = {t["index"] for t in self.h.topics("trial")}
            assert announced == {r.index for r in kept}

    @invariant()
    def ended_running_or_paused_with_a_reason(self) -> None:
        state = self._run(self._snapshot())
        status = state["status"]
        assert status in ("ready", "running", "paused", "ended")
        if status == "paused":
            assert state["paused_reasons"], "paused with no stated reason"
        if status == "running":
            assert not state["stop_latched"], "running while the stop is latched"
            assert self.h.session._owner.playing, "running with no script playing"


SessionMachine.TestCase.settings = settings(
    max_examples=MAX_EXAMPLES,
    stateful_step_count=STEPS,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
test_session_invariants = SessionMachine.TestCase
