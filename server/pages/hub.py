"""The WebSocket hub: fans engine events out to the tablet and dashboard pages.

Every message is ``{"topic": str, "payload": {...}}``. Each connected page has its own bounded
send queue drained by its own sender task, so a slow or dead page never delays the others:
when its queue overflows or a send times out, that page alone is dropped (it reconnects by
itself and is resynced with the current state on connect). Each role has an allow-list of
topics it may send and of topics it receives; anything else gets an ``error`` reply and the
connection stays up.

A page's messages are handled in the order they came, one at a time, by a task of their own,
so the socket keeps being read while one is handled: an urgent message (the emergency stop)
is seen and acted on at once, ahead of the messages still waiting, never behind a slow one.
"""

from __future__ import annotations

import asyncio
import itertools
import json
import logging
import threading
import time
from collections import deque
from collections.abc import Awaitable, Callable
from contextlib import suppress
from dataclasses import dataclass, field
from typing import Any, Literal

from starlette.websockets import WebSocket, WebSocketDisconnect

from server.snapshot import PRIVATE_FIELDS, TABLET_FIELDS

logger = logging.getLogger(__name__)

Role = Literal["tablet", "dashboard"]

# What each role may send. Commands only come from the therapist's dashboard; a tablet only
# greets, says it is ready, or (browser camera mode) sends its camera frames.
ALLOWED_INCOMING: dict[Role, frozenset[str]] = {
    "tablet": frozenset({"hello", "ready", "camera_frame"}),
    "dashboard": frozenset({"hello", "command", "camera_frame"}),
}
# What each role receives; None means every topic. The child's tablet gets no skeletons,
# scores, alerts or trial data: it needs only what it shows.
OUTGOING: dict[Role, frozenset[str] | None] = {
    "tablet": frozenset({"state", "praise", "robot", "error", "hello"}),
    "dashboard": None,
}
# How many of the latest alerts a connecting dashboard is sent again.
ALERT_HISTORY = 50
# What a dashboard gets while the session playing is not one its account sees (the child of
# another therapist): that a session plays, where it stands, and the robot's safety state
# (the state's fields: server/snapshot.py), so that its Pause and Stop work.
PRIVATE_TOPICS = frozenset({"state", "clients", "error", "hello"})


def view(role: Role, topic: str, payload: dict[str, Any]) -> dict[str, Any]:
    """The part of an event's payload a page of ``role`` receives."""
    if role == "tablet" and topic == "state":
        return {k: v for k, v in payload.items() if k in TABLET_FIELDS}
    return payload


def private_view(topic: str, payload: dict[str, Any]) -> dict[str, Any] | None:
    """What a dashboard sees of an event of a session its account does not see (None:
    nothing at all)."""
    if topic not in PRIVATE_TOPICS:
        return None
    if topic == "state":
        kept = {k: v for k, v in payload.items() if k in PRIVATE_FIELDS}
        return {**kept, "private": True, "child_name": None, "line": None}
    return payload


MessageHandler = Callable[["HubClient", str, dict[str, Any]], Awaitable[None]]
# Called as each message is read, before it waits its turn; True: it was handled (at once).
UrgentHandler = Callable[["HubClient", str, dict[str, Any]], bool]
# Messages of one page waiting for their turn; more is a page flooding the server.
INBOX_SIZE = 64
# A large message (a camera frame) costs the loop milliseconds to unmask, decode and check:
# the pages together get at most LARGE_PER_S of them a second, their sockets read no faster
# (their own sending slows down with it). A browser camera sends 8 a second. Four tablets
# flooding 2.4 MB frames once held the loop, and the stop with it, for seconds, and 2 GB;
# paced per page, four pages still held it 400 ms at a time.
LARGE_CHARS = 64 * 1024
LARGE_PER_S = 12.0
StateProvider = Callable[[], dict[str, Any]]


def _json_default(value: object) -> object:
    """Encode the few non-JSON values an event may carry (numpy scalars and arrays)."""
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        return tolist()
    return str(value)


def encode(topic: str, payload: dict[str, Any]) -> str:
    """One wire message. NaN and infinities become null: browsers' JSON.parse rejects them."""
    text = json.dumps({"topic": topic, "payload": payload}, default=_json_default)
    if "NaN" in text or "Infinity" in text:
        text = json.dumps(
            {"topic": topic, "payload": _finite(payload)}, default=_json_default, allow_nan=False
        )
    return text


def _finite(value: Any) -> Any:
    if isinstance(value, float):
        return value if value == value and abs(value) != float("inf") else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    tolist = getattr(value, "tolist", None)
    return _finite(tolist()) if callable(tolist) else value


@dataclass(eq=False)
class HubClient:
    """One connected page.

    Attributes:
        id: a number unique in this process, for logs.
        role: which page it is.
        websocket: its socket.
        queue: the messages waiting to be sent to it.
        speech: whether this page offers to speak the simulated robot's lines.
    """

    id: int
    role: Role
    websocket: WebSocket
    queue: asyncio.Queue[str]
    speech: bool
    sender: asyncio.Task[None] | None = field(default=None, repr=False)
    reader: asyncio.Task[Any] | None = field(default=None, repr=False)
    waiting: bool = field(default=False, repr=False)
    dropped: bool = field(default=False, repr=False)
    # How the connection is closed when the server drops it (code, reason).
    close_with: tuple[int, str] = field(default=(1000, ""), repr=False)
    # Sees every session (a tablet has its own view; an admin's dashboard); else the page
    # is private (see private_view) until its account is found to see the session playing.
    trusted: bool = True
    private: bool = False

    def wants(self, topic: str) -> bool:
        """Whether this page receives ``topic``."""
        allowed = OUTGOING[self.role]
        return allowed is None or topic in allowed


class Hub:
    """Connected pages and the publish side the engine calls.

    Args:
        queue_size: messages queued per page before that page is dropped.
        send_timeout_s: a single send slower than this drops the page.
        speech: whether "robot" events are to be spoken by a page (simulated robot); when
            true, exactly one page gets ``speak: true`` on each "robot" event.
    """

    def __init__(
        self, *, queue_size: int = 256, send_timeout_s: float = 5.0, speech: bool = True
    ) -> None:
        self._queue_size = queue_size
        self._send_timeout_s = send_timeout_s
        self._speech = speech
        self._clients: list[HubClient] = []
        # Senders cancelled but not finished yet: a task only the dropped page's objects
        # refer to would be garbage-collected while pending ("Task was destroyed ...").
        self._ending: set[asyncio.Task[None]] = set()
        self._ids = itertools.count(1)
        self._loop: asyncio.AbstractEventLoop | None = None
        self._loop_thread: int | None = None
        self._state_provider: StateProvider = dict
        self._on_connect: Callable[[HubClient], None] | None = None
        # The latest alerts, numbered and timed: a page (re)connecting gets them again, so a
        # reload does not lose the alert history.
        self._alerts: deque[dict[str, Any]] = deque(maxlen=ALERT_HISTORY)
        self._alert_ids = itertools.count(1)
        # The session the pages follow (the last "state" published), and who judges again,
        # when it changes, which pages see it.
        self._session_id: str | None = None
        self._next_large = 0.0  # loop time the next large message may be read, any page's
        self._judge: Callable[[list[HubClient]], None] | None = None

    def bind(
        self,
        loop: asyncio.AbstractEventLoop,
        state_provider: StateProvider,
        on_connect: Callable[[HubClient], None] | None = None,
    ) -> None:
        """Attach the hub to the server's loop (called once by the lifespan).

        Args:
            loop: the loop the sockets run on; publishes from other threads hop onto it.
            state_provider: the current "state" payload, sent to every page on connect and
                on "hello" so a reconnecting page resyncs.
            on_connect: called on the loop after a page connected (e.g. a demo autostart).
        """
        self._loop = loop
        self._loop_thread = threading.get_ident()
        self._state_provider = state_provider
        self._on_connect = on_connect

    def judge_with(self, judge: Callable[[list[HubClient]], None]) -> None:
        """Who decides which untrusted pages see the session they follow: called on the
        loop with a page that connects, and with them all when the session changes; it
        answers each with :meth:`set_private` (until then they stay private)."""
        self._judge = judge

    @property
    def clients(self) -> list[HubClient]:
        """The pages connected now, oldest first."""
        return list(self._clients)

    def counts(self) -> dict[str, int]:
        """How many pages of each role are connected."""
        return {
            role: sum(1 for c in self._clients if c.role == role)
            for role in ("tablet", "dashboard")
        }

    def publish(self, topic: str, payload: dict[str, Any]) -> None:
        """Queue an event for every page that receives ``topic``; never blocks.

        Safe to call from any thread: the simulated robot publishes from the robot worker
        thread, and those calls hop onto the loop.
        """
        loop = self._loop
        if loop is not None and threading.get_ident() != self._loop_thread:
            with suppress(RuntimeError):  # the loop is closing: nobody left to tell
                loop.call_soon_threadsafe(self._publish_now, topic, payload)
            return
        self._publish_now(topic, payload)

    def send(self, client: HubClient, topic: str, payload: dict[str, Any]) -> None:
        """Queue one message for one page (a reply)."""
        shown = (
            private_view(topic, payload) if client.private else view(client.role, topic, payload)
        )
        if shown is not None:
            self._offer(client, encode(topic, shown))

    def set_private(self, client: HubClient, private: bool) -> None:
        """Whether a page sees the session playing; one that now does is sent its state."""
        if client.private and not private:
            client.private = False
            self.send(client, "state", self._state_provider())
            return
        client.private = private

    def send_error(
        self, client: HubClient, reason: str, words: tuple[str, dict[str, str]] | None = None
    ) -> None:
        """Tell one page its message was refused, and why (``words``: the reason as written,
        and its values, for the page to translate; see server/api/refusal.py)."""
        payload: dict[str, Any] = {"reason": reason}
        if words is not None:
            payload["words"] = {"text": words[0], "values": words[1]}
        self.send(client, "error", payload)

    def _publish_now(self, topic: str, payload: dict[str, Any]) -> None:
        if topic == "alert":
            payload = {**payload, "id": next(self._alert_ids), "at": time.time()}
            self._alerts.append(payload)
        if topic == "state":
            self._follow_session(payload.get("session_id"))
        targets = [c for c in self._clients if c.wants(topic)]
        if not targets:
            return
        if topic == "robot":
            speaker = self._speaker()
            for client in targets:
                if not client.private:
                    self._offer(client, encode(topic, {**payload, "speak": client is speaker}))
            return
        texts: dict[tuple[Role, bool], str | None] = {}
        for client in targets:
            key = (client.role, client.private)
            if key not in texts:
                shown = (
                    private_view(topic, payload)
                    if client.private
                    else view(client.role, topic, payload)
                )
                texts[key] = None if shown is None else encode(topic, shown)
            text = texts[key]
            if text is not None:
                self._offer(client, text)

    def _follow_session(self, session_id: object) -> None:
        """A state of another session than the last: every page that does not see all goes
        private at once (before this state is sent), and is judged again."""
        if session_id == self._session_id:
            return
        self._session_id = session_id if isinstance(session_id, str) else None
        untrusted = [c for c in self._clients if not c.trusted]
        for client in untrusted:
            client.private = self._session_id is not None
        if self._judge is not None and self._session_id is not None and untrusted:
            self._judge(untrusted)

    def _speaker(self) -> HubClient | None:
        """The one page that speaks the simulated robot: the oldest tablet, else dashboard."""
        if not self._speech:
            return None
        for role in ("tablet", "dashboard"):
            for client in self._clients:
                if client.role == role and client.speech:
                    return client
        return None

    def _offer(self, client: HubClient, text: str) -> None:
        try:
            client.queue.put_nowait(text)
        except asyncio.QueueFull:
            logger.warning(
                "dropping %s page %s: %s messages unsent", client.role, client.id, self._queue_size
            )
            self._drop(client)

    def end(self, client: HubClient, code: int, reason: str) -> None:
        """End a page's connection now, closing it with ``code`` and ``reason`` (e.g. its
        login ended: the page asks the therapist to log in again)."""
        client.close_with = (code, reason)
        logger.info("ending %s page %s: %s", client.role, client.id, reason)
        self._drop(client)

    def _drop(self, client: HubClient) -> None:
        """Forget a page now (it gets nothing more) and end its connection."""
        if client.dropped:
            return
        client.dropped = True
        self._forget(client)
        # Interrupt the reader only while it waits for the page: a command it is running
        # finishes first, then the read loop sees ``dropped`` and ends.
        if client.waiting and client.reader is not None:
            client.reader.cancel()

    def _forget(self, client: HubClient) -> None:
        if client in self._clients:
            self._clients.remove(client)
        sender = client.sender
        if sender is not None and sender is not asyncio.current_task() and not sender.done():
            sender.cancel()
            self._ending.add(sender)
            sender.add_done_callback(self._ending.discard)

    async def serve(
        self,
        websocket: WebSocket,
        role: Role,
        handler: MessageHandler,
        urgent: UrgentHandler | None = None,
        *,
        trusted: bool = True,
    ) -> None:
        """Run one page's connection until it closes or is dropped.

        Args:
            websocket: the page's socket, not yet accepted.
            role: which page it is; decides what it may send and receive.
            handler: called for each allowed message other than "hello", in order, one at a
                time; exceptions it raises become an error reply, the connection stays.
            urgent: called for each allowed message as soon as it is read (on the loop, no
                await); when it returns True the message is done and ``handler`` never sees
                it.
            trusted: the page sees every session; an untrusted page is private until
                ``on_connect`` (or ``on_session``) finds its account sees the session.
        """
        await websocket.accept()
        client = HubClient(
            id=next(self._ids),
            role=role,
            websocket=websocket,
            queue=asyncio.Queue(maxsize=self._queue_size),
            speech=True,
            reader=asyncio.current_task(),
            trusted=trusted,
            private=not trusted,
        )
        self._clients.append(client)
        logger.info("%s page %s connected", role, client.id)
        self.send(client, "state", self._state_provider())
        if client.wants("alert"):
            for alert in self._alerts:
                self.send(client, "alert", alert)
        self._publish_now("clients", self.counts())
        client.sender = asyncio.create_task(self._send_loop(client))
        if not client.trusted and self._judge is not None:
            self._judge([client])
        if self._on_connect is not None:
            self._on_connect(client)
        try:
            await self._read_loop(client, handler, urgent)
        except asyncio.CancelledError:
            if not client.dropped:
                raise  # the server is shutting down, not our drop
            current = asyncio.current_task()
            if current is not None:
                current.uncancel()
        finally:
            self._forget(client)
            logger.info("%s page %s disconnected", role, client.id)
            self._publish_now("clients", self.counts())
        if client.dropped:
            code, reason = client.close_with
            with suppress(Exception):  # the page may be gone already
                await websocket.close(code=code, reason=reason)

    async def close(self) -> None:
        """Drop every page (server shutdown)."""
        for client in list(self._clients):
            self._drop(client)
        await asyncio.sleep(0)

    async def _send_loop(self, client: HubClient) -> None:
        while True:
            text = await client.queue.get()
            try:
                await asyncio.wait_for(client.websocket.send_text(text), self._send_timeout_s)
            except Exception as exc:  # a dead or stuck page: drop it, never the others
                logger.info(
                    "dropping %s page %s: %s",
                    client.role,
                    client.id,
                    str(exc) or type(exc).__name__,
                )
                self._drop(client)
                return

    async def _read_loop(
        self, client: HubClient, handler: MessageHandler, urgent: UrgentHandler | None = None
    ) -> None:
        inbox: asyncio.Queue[tuple[str, dict[str, Any]]] = asyncio.Queue(INBOX_SIZE)
        turns = asyncio.create_task(self._take_turns(client, handler, inbox))
        try:
            while not client.dropped and not turns.done():
                client.waiting = True
                try:
                    message = await client.websocket.receive()
                finally:
                    client.waiting = False
                if message["type"] == "websocket.disconnect":
                    break
                text = message.get("text")
                if text is None:
                    self.send_error(client, "messages are JSON text, not binary")
                    continue
                if len(text) > LARGE_CHARS:
                    await self._pace_large()
                parsed = self._parse(client, text)
                if parsed is None:
                    continue
                topic, payload = parsed
                if topic == "hello":
                    self._hello(client, payload)
                elif urgent is not None and urgent(client, topic, payload):
                    continue
                elif inbox.full():
                    self.send_error(client, f"{topic} refused: {INBOX_SIZE} messages still wait")
                else:
                    inbox.put_nowait((topic, payload))
            # What the page sent before it left is still done, in order.
            if not turns.done():
                joined = asyncio.ensure_future(inbox.join())
                await asyncio.wait({joined, turns}, return_when=asyncio.FIRST_COMPLETED)
                joined.cancel()
        finally:
            turns.cancel()
            with suppress(asyncio.CancelledError):
                await turns

    async def _pace_large(self) -> None:
        """Hold this page's reading back so that the large messages of every page together
        come at most :data:`LARGE_PER_S` a second (each page takes the next free turn)."""
        now = asyncio.get_running_loop().time()
        turn = max(now, self._next_large)
        self._next_large = turn + 1.0 / LARGE_PER_S
        if turn > now:
            await asyncio.sleep(turn - now)

    async def _take_turns(
        self,
        client: HubClient,
        handler: MessageHandler,
        inbox: asyncio.Queue[tuple[str, dict[str, Any]]],
    ) -> None:
        while True:
            topic, payload = await inbox.get()
            try:
                await handler(client, topic, payload)
            except WebSocketDisconnect:
                return
            except Exception as exc:
                logger.exception("%s page %s: %s failed", client.role, client.id, topic)
                self.send_error(client, f"{topic} failed: {exc}")
            finally:
                inbox.task_done()

    def _parse(self, client: HubClient, text: str) -> tuple[str, dict[str, Any]] | None:
        try:
            data = json.loads(text)
        except ValueError:
            self.send_error(client, 'not JSON: send {"topic": ..., "payload": {...}}')
            return None
        if not isinstance(data, dict) or not isinstance(data.get("topic"), str):
            self.send_error(client, 'a message is an object with a string "topic"')
            return None
        payload = data.get("payload", {})
        if not isinstance(payload, dict):
            self.send_error(client, '"payload" must be an object')
            return None
        topic: str = data["topic"]
        if topic not in ALLOWED_INCOMING[client.role]:
            allowed = ", ".join(sorted(ALLOWED_INCOMING[client.role]))
            self.send_error(client, f"a {client.role} may not send {topic!r} (allowed: {allowed})")
            return None
        return topic, payload

    def _hello(self, client: HubClient, payload: dict[str, Any]) -> None:
        speech = payload.get("speech")
        if isinstance(speech, bool):
            client.speech = speech
        self.send(client, "state", self._state_provider())
        if client.wants("clients"):
            self.send(client, "clients", self.counts())
