"""A real session (real rhymes, simulated robot on its worker) with a scripted child."""

from __future__ import annotations

import asyncio
from collections.abc import Callable, Coroutine
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from server.events import Publish
from server.game.manager import SessionManager
from server.game.session.engine import GameSession, SessionSettings
from server.game.trials.records import InMemoryTrialStore, TrialRecord
from server.game.virtual_time import VirtualTimeLoop, run_virtual
from server.library.loading import load_library
from server.paths import RHYMES_DIR
from server.robot.backends.sim.robot import SimulatedRobot
from server.robot.worker import RobotWorker
from server.safety.heading import Heading
from server.safety.stop import StopLatch
from server.vision.observation import PoseObservation
from server.vision.recognition.classifier import PoseScores
from server.vision.skeleton import Skeleton

# What the child does: given the state and the seconds since the response window opened
# (None outside one), a pose id, "none" (in view, no pose) or None (out of view).
Policy = Callable[[dict[str, Any], float | None], str | None]
# The child's skeleton to go with the policy's label (state, seconds into the window, label);
# None: no skeleton (the recogniser's labels only).
Body = Callable[[dict[str, Any], float | None, str | None], Skeleton | None]
CAMERA_SIZE = (640, 480)  # the image the skeletons' pixels refer to


def imitate_after(delay: float) -> Policy:
    """A child who does the target pose ``delay`` s into every response window."""

    def policy(state: dict[str, Any], since: float | None) -> str | None:
        if since is not None and since >= delay and state["line"]:
            return str(state["line"]["pose_id"])
        return "none"

    return policy


def scores_for(label: str) -> PoseScores:
    """Recogniser output that is sure of ``label``."""
    if label == "none":
        return PoseScores("none", 0.9, {"hands_up": 0.05})
    return PoseScores(label, 0.9, {label: 0.9})


@dataclass
class Harness:
    """Wires the pieces; ``events`` keeps every published (topic, payload)."""

    loop: VirtualTimeLoop
    policy: Policy = field(default_factory=lambda: imitate_after(1.0))
    settings: dict[str, Any] = field(default_factory=dict)
    events: list[tuple[str, dict[str, Any]]] = field(default_factory=list)
    store: InMemoryTrialStore = field(default_factory=InMemoryTrialStore)  # the trials' store
    # The robot backend, given the harness's publish (a simulated robot speaking instantly).
    make_robot: Callable[[Publish], SimulatedRobot] | None = None
    body: Body | None = None  # the child's skeletons (none by default)
    latch: StopLatch | None = None  # the stop's latch (default: in memory)
    heading: Path | None = None  # where the robot's heading is kept (default: in memory)

    def __post_init__(self) -> None:
        self.library = load_library(RHYMES_DIR)
        make = self.make_robot or (lambda publish: SimulatedRobot(publish, time_scale=0.0))
        self.robot = make(self.publish)
        self.worker = RobotWorker(
            self.robot,
            latch=self.latch,
            heading=Heading(self.heading),
            poll_s=0.05,
            reconnect_max_s=0.2,
        )
        # Real work on the robot's and the store's threads: virtual time waits for it.
        self.loop.busy = lambda: self.worker.busy or self.manager.writer.busy
        self.trials = self.store
        self.manager = SessionManager(self.library, self.worker, self.trials, self.publish)
        # Created on entering (creation awaits the session's row): unless a test set one.
        self._session: GameSession | None = None
        self._respond_since: float | None = None
        self._driver: asyncio.Task[None] | None = None

    @property
    def session(self) -> GameSession:
        """The session under test (created by ``async with``, or set by the test)."""
        if self._session is None:
            raise AssertionError("no session yet: enter the harness (async with) first")
        return self._session

    @session.setter
    def session(self, session: GameSession) -> None:
        self._session = session

    def publish(self, topic: str, payload: dict[str, Any]) -> None:
        self.events.append((topic, payload))
        if topic == "state":
            in_window = payload["phase"] == "respond"
            if in_window and self._respond_since is None:
                self._respond_since = self.loop.time()
            elif not in_window:
                self._respond_since = None

    def topics(self, topic: str) -> list[dict[str, Any]]:
        return [p for t, p in self.events if t == topic]

    def robot_said(self) -> list[str]:
        return [p["text"] for p in self.topics("robot") if p["action"] == "speak"]

    def records(self) -> list[TrialRecord]:
        return self.trials.list(self.session.session_id)

    async def __aenter__(self) -> Harness:
        if self._session is None:
            base = {"child_name": "Léo", "rhyme_id": "mains-en-lair", "seed": 1}
            self._session = await self.manager.create(SessionSettings(**(base | self.settings)))
        self.worker.start(self.loop)
        await self.real_wait(lambda: self.session.robot_connected)
        self._driver = asyncio.create_task(self._drive())
        return self

    async def __aexit__(self, *exc: object) -> None:
        if self._driver is not None:
            self._driver.cancel()
        await self.manager.close()
        self.worker.stop()

    async def _drive(self) -> None:
        # The camera watched before the session started (its first frame before any line):
        # a session starts knowing whether the child is seen.
        while True:
            now = self.loop.time()
            state = self.session.snapshot().payload()
            since = None if self._respond_since is None else now - self._respond_since
            label = self.policy(state, since)
            skeleton = None
            if self.body is not None and label is not None:
                skeleton = self.body(state, since, label)
            obs = PoseObservation(
                now,
                label is not None,
                skeleton,
                None if label is None else scores_for(label),
                image_size=CAMERA_SIZE,
            )
            self.manager.observe(obs)
            await asyncio.sleep(0.1)

    async def real_wait(self, condition: Callable[[], bool], within: float = 5.0) -> None:
        """Wait in real time (virtual time stands still) for the robot worker's thread."""
        busy, self.loop.busy = self.loop.busy, lambda: True
        try:
            for _ in range(int(within / 0.01)):
                if condition():
                    return
                await asyncio.sleep(0)
                await asyncio.sleep(0.01)
            raise AssertionError(
                f"timed out (real time); state: {self.session.snapshot().payload()}"
            )
        finally:
            self.loop.busy = busy

    async def wait_for(self, condition: Callable[[], bool], within: float = 600.0) -> None:
        """Wait (virtual seconds) until ``condition()``; fail the test after ``within``."""
        end = self.loop.time() + within
        while not condition():
            if self.loop.time() > end:
                raise AssertionError(f"timed out; state: {self.session.snapshot().payload()}")
            await asyncio.sleep(0.05)

    async def lose_camera(self) -> None:
        """The camera is lost; wait until the session is paused."""
        self.manager.set_camera_connected(False)
        await self.wait_for(lambda: self.session.status == "paused")

    async def start_until(self, phase: str, line: int) -> None:
        """Start the session, then wait until it reaches ``phase`` on ``line`` (see
        ``until_phase``)."""
        await self.session.start()
        await self.until_phase(phase, line)

    async def until_phase(
        self, phase: str, line: int | None = None, *, since: int | None = None
    ) -> None:
        """Wait until a state with this phase (and line) has been published from now on
        (or since the ``since``-th event: a command may return after the game moved on).

        Speech takes no virtual time here, so a phase may come and go between two polls.
        """
        start = len(self.events) if since is None else since

        def reached() -> bool:
            return any(
                t == "state" and p["phase"] == phase and (line is None or p["line_index"] == line)
                for t, p in self.events[start:]
            )

        await self.wait_for(reached)


Scenario = Callable[[Harness], Coroutine[Any, Any, None]]


def never(_state: dict[str, Any], _since: float | None) -> str | None:
    """A child who never does any pose."""
    return "none"


def play(
    scenario: Scenario,
    policy: Policy | None = None,
    make_robot: Callable[[Publish], SimulatedRobot] | None = None,
    body: Body | None = None,
    heading: Path | None = None,
    **settings: Any,
) -> Harness:
    """Run ``scenario`` against a fresh harness on virtual time; return the harness (the
    robot's heading kept in ``heading``, when given)."""

    async def main(loop: VirtualTimeLoop) -> Harness:
        harness = Harness(
            loop, settings=settings, make_robot=make_robot, body=body, heading=heading
        )
        if policy is not None:
            harness.policy = policy
        async with harness:
            await scenario(harness)
        return harness

    return run_virtual(main)
