"""The WebSocket hub on its own: fan-out, allow-lists, slow and dead pages, one speaker.

The sockets are stand-ins for Starlette's (outside the project): a page that reads normally,
one that never finishes a send (a stuck network), one whose connection is gone.
"""

from __future__ import annotations

import asyncio
import json
import threading
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

import pytest

from server.pages.hub import LARGE_CHARS, LARGE_PER_S, Hub, HubClient, Role


class FakeSocket:
    """Just enough of starlette's WebSocket: the page side is two queues."""

    def __init__(self, *, stuck: bool = False, dead: bool = False) -> None:
        self.sent: list[dict[str, Any]] = []
        self.incoming: asyncio.Queue[dict[str, Any]] = asyncio.Queue()
        self.stuck = stuck
        self.dead = dead
        self.closed = False
        self.got = asyncio.Event()

    async def accept(self) -> None:
        return None

    async def send_text(self, text: str) -> None:
        if self.dead:
            raise RuntimeError("connection reset by peer")
        if self.stuck:
            await asyncio.Event().wait()
        self.sent.append(json.loads(text))
        self.got.set()

    async def receive(self) -> dict[str, Any]:
        return await self.incoming.get()

    async def close(self, code: int = 1000, reason: str | None = None) -> None:
        """As Starlette's WebSocket.close."""
        self.closed = True
        self.close_code, self.close_reason = code, reason

    def say(self, text: str) -> None:
        self.incoming.put_nowait({"type": "websocket.receive", "text": text})

    def hang_up(self) -> None:
        self.incoming.put_nowait({"type": "websocket.disconnect", "code": 1000})

    def topics(self) -> list[str]:
        return [m["topic"] for m in self.sent]

    async def wait_for(self, topic: str, limit_s: float = 2.0) -> dict[str, Any]:
        async def find() -> dict[str, Any]:
            while True:
                for m in self.sent:
                    if m["topic"] == topic:
                        return m
                self.got.clear()
                await self.got.wait()

        return await asyncio.wait_for(find(), limit_s)


async def _noop(client: HubClient, topic: str, payload: dict[str, Any]) -> None:
    del client, topic, payload


def _connect(hub: Hub, sock: FakeSocket, role: Role = "dashboard") -> asyncio.Task[None]:
    return asyncio.create_task(hub.serve(sock, role, _noop))  # type: ignore[arg-type]


@asynccontextmanager
async def _pages(hub: Hub, *roles: Role) -> AsyncIterator[list[FakeSocket]]:
    """A page connecting to ``hub`` for each of ``roles`` (the test waits for what it needs);
    they all hang up, and their connections end, when the block ends."""
    pages = [FakeSocket() for _ in roles]
    tasks = [_connect(hub, page, role) for page, role in zip(pages, roles, strict=True)]
    yield pages
    for page in pages:
        page.hang_up()
    await asyncio.gather(*tasks)


@asynccontextmanager
async def _page(hub: Hub, role: Role = "dashboard") -> AsyncIterator[FakeSocket]:
    """A page connected to ``hub`` as ``role``, once it has its first state; it hangs up, and
    its connection ends, when the block ends."""
    async with _pages(hub, role) as (page,):
        await page.wait_for("state")
        yield page


def _hub(**kwargs: Any) -> Hub:
    hub = Hub(**kwargs)
    hub.bind(asyncio.get_running_loop(), lambda: {"session_id": None, "status": "idle"})
    return hub


async def _settle() -> None:
    for _ in range(5):
        await asyncio.sleep(0)


def test_a_page_gets_the_state_on_connect() -> None:
    async def main() -> None:
        async with _page(_hub(), "tablet") as page:
            state = await page.wait_for("state")
            assert state["payload"]["status"] == "idle"

    asyncio.run(main())


def test_a_stuck_page_is_dropped_and_never_delays_the_others() -> None:
    async def main() -> None:
        hub = _hub(queue_size=16, send_timeout_s=5.0)
        stuck, good = FakeSocket(stuck=True), FakeSocket()
        stuck_task = _connect(hub, stuck)
        good_task = _connect(hub, good)
        await _settle()
        loop = asyncio.get_running_loop()
        start = loop.time()
        for i in range(40):
            hub.publish("trial", {"index": i})
            await asyncio.sleep(0.002)
        # The good page got every event at once, while the stuck one's queue filled up.
        for _ in range(100):
            if len([m for m in good.sent if m["topic"] == "trial"]) == 40:
                break
            await asyncio.sleep(0.01)
        assert len([m for m in good.sent if m["topic"] == "trial"]) == 40
        assert loop.time() - start < 0.5
        await asyncio.wait_for(stuck_task, 2.0)
        assert stuck.closed
        assert [c.websocket for c in hub.clients] == [good]
        good.hang_up()
        await good_task

    asyncio.run(main())


def test_a_dead_page_is_dropped_and_the_broadcast_goes_on() -> None:
    async def main() -> None:
        hub = _hub()
        dead, good = FakeSocket(dead=True), FakeSocket()
        dead_task = _connect(hub, dead)
        good_task = _connect(hub, good)
        await asyncio.wait_for(dead_task, 2.0)  # its first send (the state) fails
        hub.publish("alert", {"kind": "camera_lost", "message": "camera lost"})
        alert = await good.wait_for("alert")
        assert alert["payload"]["kind"] == "camera_lost"
        assert len(hub.clients) == 1
        good.hang_up()
        await good_task

    asyncio.run(main())


@pytest.mark.parametrize(
    ("role", "text", "reason"),
    [
        ("dashboard", "not json", "not JSON"),
        ("dashboard", "[1, 2]", "topic"),
        ("dashboard", '{"topic": 3}', "topic"),
        ("dashboard", '{"topic": "command", "payload": [1]}', "payload"),
        ("dashboard", '{"topic": "shutdown", "payload": {}}', "may not send"),
        ("tablet", '{"topic": "command", "payload": {"action": "skip"}}', "may not send"),
    ],
)
def test_a_bad_message_gets_an_error_and_the_page_stays(role: Role, text: str, reason: str) -> None:
    async def main() -> None:
        hub = _hub()
        page = FakeSocket()
        task = _connect(hub, page, role)
        await page.wait_for("state")
        page.say(text)
        error = await page.wait_for("error")
        assert reason in error["payload"]["reason"]
        hub.publish("state", {"session_id": "s1", "status": "running"})
        for _ in range(50):
            if page.topics().count("state") == 2:
                break
            await asyncio.sleep(0.01)
        assert page.topics().count("state") == 2
        assert not task.done()
        page.hang_up()
        await task

    asyncio.run(main())


def test_the_tablet_gets_no_skeletons_or_trials() -> None:
    async def main() -> None:
        hub = _hub()
        async with _pages(hub, "tablet", "dashboard") as (tablet, dashboard):
            await _settle()
            hub.publish("observation", {"skeleton": None})
            hub.publish("trial", {"index": 0})
            hub.publish("praise", {"text": "Bravo"})
            await dashboard.wait_for("praise")
            await tablet.wait_for("praise")
            assert "observation" in dashboard.topics() and "trial" in dashboard.topics()
            assert "observation" not in tablet.topics() and "trial" not in tablet.topics()

    asyncio.run(main())


def test_exactly_one_page_speaks_the_robot_and_the_tablet_first() -> None:
    async def main() -> None:
        hub = _hub()
        dashboard, tablet = FakeSocket(), FakeSocket()
        tasks = [_connect(hub, dashboard), _connect(hub, tablet, "tablet")]
        await _settle()
        hub.publish("robot", {"action": "speak", "text": "Bonjour"})
        assert (await tablet.wait_for("robot"))["payload"]["speak"] is True
        assert (await dashboard.wait_for("robot"))["payload"]["speak"] is False
        tablet.hang_up()
        await tasks[1]
        hub.publish("robot", {"action": "speak", "text": "Encore"})
        await asyncio.sleep(0.05)
        said = [m for m in dashboard.sent if m["topic"] == "robot"]
        assert said[-1]["payload"]["speak"] is True  # no tablet left: the dashboard speaks
        dashboard.say('{"topic": "hello", "payload": {"speech": false}}')  # muted
        await asyncio.sleep(0.05)
        hub.publish("robot", {"action": "speak", "text": "Chut"})
        await asyncio.sleep(0.05)
        said = [m for m in dashboard.sent if m["topic"] == "robot"]
        assert said[-1]["payload"]["speak"] is False
        dashboard.hang_up()
        await tasks[0]

    asyncio.run(main())


def test_publish_from_another_thread_reaches_the_pages() -> None:
    async def main() -> None:
        hub = _hub()
        async with _page(hub) as page:
            thread = threading.Thread(target=hub.publish, args=("robot", {"action": "rest"}))
            thread.start()
            thread.join()
            msg = await page.wait_for("robot")
            assert msg["payload"]["action"] == "rest"

    asyncio.run(main())


def test_nan_never_reaches_a_page() -> None:
    async def main() -> None:
        hub = _hub()
        async with _page(hub) as page:
            hub.publish("observation", {"confidence": float("nan"), "scores": {"hands_up": 0.5}})
            msg = await page.wait_for("observation")
            assert msg["payload"] == {"confidence": None, "scores": {"hands_up": 0.5}}

    asyncio.run(main())


def test_a_dashboard_connecting_gets_the_latest_alerts_again_and_the_tablet_none() -> None:
    async def main() -> None:
        hub = _hub()
        hub.publish("alert", {"kind": "emergency_stop", "message": "stopped"})
        hub.publish("alert", {"kind": "camera_lost", "message": "camera lost"})
        async with _pages(hub, "dashboard", "tablet") as (dashboard, tablet):
            await dashboard.wait_for("clients")
            await tablet.wait_for("state")
            await _settle()
            alerts = [m["payload"] for m in dashboard.sent if m["topic"] == "alert"]
            # In order, numbered (a page reconnecting skips those it has) and timed.
            assert [a["kind"] for a in alerts] == ["emergency_stop", "camera_lost"]
            assert alerts[0]["id"] < alerts[1]["id"] and alerts[0]["at"] > 0
            assert "alert" not in tablet.topics()

    asyncio.run(main())


def test_an_urgent_message_is_taken_at_once_while_the_page_s_earlier_commands_wait() -> None:
    async def main() -> None:
        hub = _hub()
        page = FakeSocket()
        slow_done = asyncio.Event()
        handled: list[str] = []
        urgent_seen: list[tuple[str, list[str]]] = []

        async def handler(client: HubClient, topic: str, payload: dict[str, Any]) -> None:
            del client, topic
            if payload["action"] == "slow":
                await slow_done.wait()  # a command waiting on something (a goodbye, a store)
            handled.append(payload["action"])

        def urgent(client: HubClient, topic: str, payload: dict[str, Any]) -> bool:
            del client, topic
            if payload["action"] != "stop":
                return False
            urgent_seen.append((payload["action"], list(handled)))
            return True

        task = asyncio.create_task(hub.serve(page, "dashboard", handler, urgent))  # type: ignore[arg-type]
        for action in ("slow", "pause", "stop", "skip"):
            page.say(json.dumps({"topic": "command", "payload": {"action": action}}))
        await _settle()
        # The stop was acted on while the slow command and those after it still waited.
        assert urgent_seen == [("stop", [])] and handled == []
        slow_done.set()
        await _settle()
        assert handled == ["slow", "pause", "skip"]  # the others in the order they came
        page.hang_up()
        await asyncio.wait_for(task, 2.0)

    asyncio.run(main())


def test_commands_sent_just_before_the_page_leaves_are_still_done() -> None:
    async def main() -> None:
        hub = _hub()
        page = FakeSocket()
        handled: list[str] = []

        async def handler(client: HubClient, topic: str, payload: dict[str, Any]) -> None:
            del client, topic
            await asyncio.sleep(0.05)
            handled.append(payload["action"])

        task = asyncio.create_task(hub.serve(page, "dashboard", handler))  # type: ignore[arg-type]
        for action in ("pause", "skip"):
            page.say(json.dumps({"topic": "command", "payload": {"action": action}}))
        page.hang_up()
        await asyncio.wait_for(task, 2.0)
        assert handled == ["pause", "skip"]

    asyncio.run(main())


def test_large_messages_of_every_page_together_are_paced() -> None:
    """Four pages flooding camera-sized frames get LARGE_PER_S a second between them, not
    each: the loop (and the stop with it) keeps most of its time."""

    async def main() -> None:
        hub = _hub()
        handled: list[float] = []

        async def handler(client: HubClient, topic: str, payload: dict[str, Any]) -> None:
            del client, topic, payload
            handled.append(asyncio.get_running_loop().time())

        big = json.dumps({"topic": "ready", "payload": {"x": "A" * (LARGE_CHARS + 1)}})
        pages = [FakeSocket() for _ in range(4)]
        tasks = [asyncio.create_task(hub.serve(p, "tablet", handler)) for p in pages]  # type: ignore[arg-type]
        for page in pages:
            for _ in range(6):
                page.say(big)
        await asyncio.sleep(1.0)
        # Per page, this would be 4 pages x 6 messages within a second.
        assert len(handled) <= LARGE_PER_S + 2, len(handled)
        assert len(handled) >= LARGE_PER_S / 2, "paced, not stopped"
        for page in pages:
            page.hang_up()
        await asyncio.wait_for(asyncio.gather(*tasks), 5)

    asyncio.run(main())


def test_an_untrusted_page_is_private_until_judged_and_when_the_session_changes() -> None:
    async def main() -> None:
        hub = _hub()
        judged: list[list[HubClient]] = []
        hub.judge_with(judged.append)
        page = FakeSocket()
        task = asyncio.create_task(hub.serve(page, "dashboard", _noop, trusted=False))  # type: ignore[arg-type]
        await page.wait_for("state")
        assert page.sent[0]["payload"]["private"] is True
        (client,) = judged.pop()
        hub.set_private(client, False)  # judged: its account sees the session
        await _settle()
        assert "private" not in page.sent[-1]["payload"]
        hub.publish("trial", {"session_id": "a", "outcome": "independent_correct"})
        await _settle()
        assert page.topics()[-1] == "trial"
        # Another session: private at once, before its first state is sent.
        hub.publish("state", {"session_id": "b", "status": "ready", "child_name": "Lina"})
        hub.publish("trial", {"session_id": "b", "outcome": "independent_correct"})
        hub.publish("robot", {"say": "Bravo Lina"})
        await _settle()
        assert judged and judged[-1] == [client]
        last = page.sent[-1]
        assert last["topic"] == "state" and last["payload"]["child_name"] is None
        assert "Lina" not in json.dumps(page.sent[-1])
        page.hang_up()
        await task

    asyncio.run(main())
