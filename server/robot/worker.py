"""One thread that makes every robot call, one at a time, with async wrappers for the game.

Robot SDKs block (a NAOqi ``say`` returns when the sentence is over) and are not safe to call
from several threads at once, so calls queue here in order. Three actions skip the queue and
act from the caller's thread: :meth:`RobotWorker.stop_now` (latches and drops what is waiting
at once, under a lock and nothing else; the backend's stop runs on the stop's own thread,
never a shared pool), :meth:`RobotWorker.release_stop` (the only way out of the latch) and
:meth:`RobotWorker.interrupt` (pause, skip: drops what is waiting and cuts the call in
progress; the backend's cut runs on a thread of its own, and no call starts before it is
done). A head target (:meth:`RobotWorker.look_at`) queues like a call but never behind
another head target: the latest replaces one still waiting. While idle the worker watches
the connection and reconnects with a growing delay.

The latch is a :class:`~server.safety.stop.StopLatch`, kept on disk when the server gives it
a file: a worker started on a latched file comes up stopped. Connecting never moves the robot
(it is only reached; the next motion call wakes it), and a connection made while the stop is
latched is sent the stop again, so a stop pressed during a reconnect reaches the robot.

One lock guards the queue, the latch and the call in progress: the worker takes the next
call, checks the latch and marks the call running under it, so a stop or an interrupt either
comes before that check (the call is dropped) or after it (the call is cut).
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import logging
import math
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from server.library.gestures import Gesture
from server.robot.backends.base import UNREACHABLE, Robot, StopReport, check_speed
from server.robot.head import check_look
from server.safety.envelope import check_keyframes, check_turn
from server.safety.heading import Heading
from server.safety.stop import PRESSED, StopLatch

logger = logging.getLogger(__name__)

ConnectionListener = Callable[[bool], None]

# Calls that neither move the robot nor make a sound: they still run while the stop is
# latched. The tablet is allowed so that it keeps showing the game's page (e.g. the
# "stopped" screen) after a reconnect.
SAFE_WHILE_STOPPED = frozenset({"stop_audio", "show_on_tablet"})
# The longest the worker holds calls back for a backend's cut (NAOqi's returns at once).
CUT_WAIT_S = 2.0
# How long after its last call the robot may still be moving: a gesture's call returns once
# it has started, and the longest gesture, slowed down for a prompt, lasts a few seconds.
MOTION_TAIL_S = 10.0
# The most steps the way home takes (each measured, the next making up what it missed).
HOME_STEPS = 4
# How long shutdown waits for the robot to be put at rest and let go: a real robot's rest
# may take up to 20 s (server/robot/backends/naoqi/robot.py's disconnect), and a server that exits sooner
# would leave the robot moving with nobody to stop it from here.
SHUTDOWN_WAIT_S = 25.0

__all__ = [
    "SAFE_WHILE_STOPPED",
    "ConnectionListener",
    "RobotCallError",
    "RobotInterrupted",
    "RobotStopped",
    "RobotWorker",
    "StopReport",
]


class RobotCallError(RuntimeError):
    """A robot call raised; the message names the call and the cause, for an alert."""


class RobotStopped(RobotCallError):
    """A call refused, dropped or cut because the emergency stop is latched."""


class RobotInterrupted(RobotCallError):
    """A call dropped or cut by :meth:`RobotWorker.interrupt` (pause, skip)."""


Cut = Literal["stopped", "interrupted"]


@dataclass(eq=False)  # compared by identity: two equal calls are two calls
class _Call:
    name: str
    args: tuple[Any, ...]
    future: asyncio.Future[None]
    loop: asyncio.AbstractEventLoop
    cut: Cut | None = None  # set (under the lock) when a stop or an interrupt hit it running


def _release_refusal(latch: StopLatch, stop_id: int | None) -> str:
    """Why ``stop_id`` cannot be released now ("" when it can)."""
    if latch.stop_id is None:
        return "nothing to release: the emergency stop is not latched"
    if stop_id != latch.stop_id:
        return (
            "not released: the emergency stop was pressed again since; check the child and "
            "the robot, then release the stop that holds now"
        )
    return ""


def _bound_refusal(heading: Heading) -> str:
    """Why a turn is refused by the heading (past the bound, or where the base faces is
    unknown)."""
    if heading.rad is None:
        return f"robot turn_base: refused, where the base faces is unknown ({heading.why_unknown})"
    return "robot turn_base: refused, past the robot's heading bound"


def _wrapped(angle_rad: float) -> float:
    """An angle brought within (-pi, pi] (odometry's yaw wraps round)."""
    return math.remainder(angle_rad, math.tau)


class RobotWorker:
    """Serialises calls to one robot on its own thread; owns the emergency stop's latch."""

    def __init__(
        self,
        robot: Robot,
        *,
        latch: StopLatch | None = None,
        heading: Heading | None = None,
        poll_s: float = 1.0,
        reconnect_max_s: float = 15.0,
    ) -> None:
        """Args:
        robot: the backend.
        latch: the emergency stop's latch (default: in memory only; the server gives one
            kept in its data folder, so that a restart stays stopped).
        heading: the base's heading and its bound (default: in memory only; the server
            keeps it in its data folder).
        poll_s: how often the idle worker checks the connection.
        reconnect_max_s: the longest wait between two reconnection attempts.
        """
        self.robot = robot
        self._poll_s = poll_s
        self._reconnect_max_s = reconnect_max_s
        self._lock = threading.Lock()
        self._wakeup = threading.Condition(self._lock)
        self._queue: deque[_Call] = deque()
        self._running: _Call | None = None
        self._latch = latch if latch is not None else StopLatch()
        self._heading = heading if heading is not None else Heading()
        # The stop's own thread: the backend's stop never waits behind other work.
        self._stopper = concurrent.futures.ThreadPoolExecutor(1, "robot-stop")
        self._closing = False
        # Backend cuts under way (see interrupt): no call starts while one is, until the
        # deadline (a backend stuck in its cut must not hold every later call for ever).
        self._cuts = 0
        self._cut_deadline = 0.0
        self._cut_overdue = False
        self._cutter: concurrent.futures.ThreadPoolExecutor | None = None
        self._last_call_end = -MOTION_TAIL_S  # monotonic: when the last call returned
        self._thread: threading.Thread | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._listeners: list[ConnectionListener] = []
        self._submit_listeners: list[Callable[[], None]] = []
        self._connected = False
        self._connections = 0  # how many times the connection changed (see connection_epoch)

    @property
    def is_connected(self) -> bool:
        """The robot was connected at the last check."""
        return self._connected

    @property
    def connection_epoch(self) -> int:
        """Changes whenever the robot is lost or back: work planned before a loss (a rest
        after a pause) is not done on a robot that came back (it waits for the therapist)."""
        return self._connections

    @property
    def busy(self) -> bool:
        """A call is queued or running, or the backend is cutting one."""
        with self._lock:
            return bool(self._queue) or self._running is not None or self._cuts > 0

    @property
    def may_be_moving(self) -> bool:
        """A call is queued or running, or one ended less than :data:`MOTION_TAIL_S` ago
        (the robot may still be moving or speaking): what the loop's watchdog guards."""
        with self._lock:
            busy = bool(self._queue) or self._running is not None
            return busy or time.monotonic() - self._last_call_end < MOTION_TAIL_S

    @property
    def stop_latched(self) -> bool:
        """The emergency stop holds: nothing moves or sounds until :meth:`release_stop`."""
        with self._lock:
            return self._latch.latched

    @property
    def stop_reason(self) -> str:
        """Why the stop is latched ("" when it is not)."""
        with self._lock:
            return self._latch.reason

    @property
    def stop_id(self) -> int | None:
        """The stop that holds, for a release to name (None when none holds)."""
        with self._lock:
            return self._latch.stop_id

    @property
    def stop_generation(self) -> int:
        """How many stops and releases there have been: a command is stamped with it when
        it arrives, and refused if it has changed by the time it is handled."""
        with self._lock:
            return self._latch.generation

    @property
    def stop_unsaved(self) -> str:
        """Why the latched stop is not kept on disk ("" when it is, or none holds): a restart
        would lose it, so it is not released until it is."""
        with self._lock:
            return self._latch.unsaved

    def add_connection_listener(self, listener: ConnectionListener) -> None:
        """Call ``listener(connected)`` on the event loop whenever the connection changes."""
        self._listeners.append(listener)

    def add_submit_listener(self, listener: Callable[[], None]) -> None:
        """Call ``listener()`` on the loop right after each call is queued: the stop guard
        hears that the robot may move before the loop can freeze, not at its next beat."""
        self._submit_listeners.append(listener)

    def start(self, loop: asyncio.AbstractEventLoop | None = None) -> None:
        """Connect and start the thread; listeners are called on ``loop`` (default: running)."""
        if self._thread is not None:
            return
        self._loop = loop or asyncio.get_running_loop()
        with self._lock:
            self._closing = False
            latched = self._latch.latched
        if latched:  # kept from before a restart: the backend's own flag is set too
            self._stopper.submit(self._resend_stop)
        self._thread = threading.Thread(target=self._run, name="robot-worker", daemon=True)
        self._thread.start()

    def stop(self, timeout: float = SHUTDOWN_WAIT_S) -> None:
        """Shut down: halt what moves now, then put the robot at rest, disconnect, join.

        The call in progress is cut first (a gesture or a turn halts where it is) and the
        queued ones are dropped; the worker's thread then waits for that cut, asks the
        backend to rest and disconnect, and this waits for it, at most ``timeout``.
        """
        if self._thread is None:
            return
        with self._lock:
            self._closing = True
            self._drop_queued(lambda c: RobotCallError(f"robot {c.name}: the worker stopped"))
            shutdown_cut = self._begin_cut()
            self._wakeup.notify_all()
        shutdown_cut.submit(self._cut_backend, concurrent.futures.Future())
        self._thread.join(timeout)
        if self._thread.is_alive():
            logger.error("the robot was not at rest %.0f s after shutdown began", timeout)
        self._thread = None
        with self._lock:
            cutter, self._cutter = self._cutter, None
        if cutter is not None:
            cutter.shutdown(wait=False)  # a cut still blocked on the robot ends on its own

    # ----- calls -----

    async def call(self, name: str, *args: Any) -> None:
        """Queue ``robot.<name>(*args)`` and wait for it.

        Cancelling the awaiter drops the call if it has not started (it never runs); a call
        already running goes on (an :meth:`interrupt` cuts it).

        Raises:
            RobotStopped: the emergency stop is latched (refused at once, or dropped/cut).
            RobotInterrupted: dropped or cut by :meth:`interrupt`.
            RobotCallError: the call raised (or the worker is not running).
        """
        item = self._submit(name, args)
        try:
            await item.future  # cancelling the awaiter cancels it: the worker skips it
        except asyncio.CancelledError:
            with self._lock:
                if item in self._queue:
                    self._queue.remove(item)  # not started: it never runs
            raise

    def _submit(self, name: str, args: tuple[Any, ...], *, latest: bool = False) -> _Call:
        """Queue a call now (on the loop); with ``latest``, it replaces a queued one of its name.

        The replaced call never runs: its future settles as done (a newer target took its
        place in the queue, so the newer one is not delayed behind the calls queued since).
        """
        loop = asyncio.get_running_loop()
        if self._thread is None:
            raise RobotCallError(f"robot {name}: the robot worker is not running")
        item = _Call(name, args, loop.create_future(), loop)
        with self._lock:
            if self._latch.latched and name not in SAFE_WHILE_STOPPED:
                raise RobotStopped(f"robot {name}: refused, the emergency stop is on")
            older = next((c for c in self._queue if c.name == name), None) if latest else None
            if older is not None:
                self._queue[self._queue.index(older)] = item
                self._settle(older, None)
            else:
                self._queue.append(item)
            self._wakeup.notify_all()
        for listener in self._submit_listeners:
            listener()
        return item

    async def speak(self, text: str, language: str) -> None:
        """Say ``text``; returns when it has been said."""
        await self.call("speak", text, language)

    async def play_audio(self, path: Path, start_s: float | None, end_s: float | None) -> None:
        """Play a sound (or a span of it); returns when it is over."""
        await self.call("play_audio", path, start_s, end_s)

    async def stop_audio(self) -> None:
        """Cut speech or sound (queued; :meth:`interrupt` is the immediate one)."""
        await self.call("stop_audio")

    async def perform_gesture(self, gesture: Gesture, speed: float) -> None:
        """Start a gesture (returns once it has started).

        Checked here against the robot's envelope (server/safety/envelope.py), whatever the
        backend, and never queued when outside it: a gesture built or changed after its
        rhyme was loaded is held to the same limits.

        Raises:
            RobotCallError: the gesture leaves the envelope, or the speed is not in (0, 1].
        """
        try:
            check_keyframes([(kf.t, kf.angles) for kf in gesture.keyframes])
            check_speed(speed)
        except ValueError as exc:
            raise RobotCallError(f"robot perform_gesture: refused, {exc}") from None
        await self.call("perform_gesture", gesture, speed)

    async def rest(self) -> None:
        """Back to the neutral posture."""
        await self.call("rest")

    def look_at(self, yaw: float, pitch: float, speed: float) -> asyncio.Future[None]:
        """Queue a head target now and return its future (await it, or not).

        Not a coroutine, so the target is in the queue before the caller's next robot call.
        The latest target wins: one still queued is replaced in place (it never runs). Head
        motions are non-blocking on every backend, so one never holds the queue for long;
        pause, skip and the stop skip the queue anyway. Refused like every motion while the
        emergency stop is latched.

        Raises:
            ValueError: a non-finite angle or a speed that is not positive (never queued).
            RobotStopped: the emergency stop is latched.
            RobotCallError: the worker is not running.
        """
        check_look(yaw, pitch, speed)
        return self._submit("look_at", (yaw, pitch, speed), latest=True).future

    @property
    def heading_rad(self) -> float | None:
        """How far the base stands turned from where it was set down (None: unknown)."""
        return self._heading.rad

    @property
    def heading_unknown(self) -> str:
        """Why the heading is unknown ("" when it is known): no base turn until set down."""
        return self._heading.why_unknown if self._heading.rad is None else ""

    def set_down(self) -> None:
        """The therapist has put the robot back facing its place: its heading is zero and
        known again (blocks on the record's file lock: call it off the loop)."""
        self._heading.set_down()

    async def turn_base(self, angle_rad: float, speed_rad_s: float) -> None:
        """Rotate the base on the spot (refused and cut by the stop like every motion),
        within the robot's heading bound (server/safety/heading.py).

        Raises:
            RobotCallError: too large or too fast (:func:`server.safety.envelope.check_turn`), or
                past the robot's heading bound; never sent.
        """
        try:  # before it is counted: a refused turn is never made
            check_turn(angle_rad, speed_rad_s)
        except ValueError as exc:
            raise RobotCallError(f"robot turn_base: {exc}") from None
        if not self._heading.allows(angle_rad):
            raise RobotCallError(_bound_refusal(self._heading))
        await self.call("turn_base", angle_rad, speed_rad_s)

    async def turn_home(self, speed_rad_s: float) -> None:
        """Turn the base back to where it was set down, in turns of one turn's bound at most
        (nothing when it never turned or stands where it is unknown). Each step is measured,
        so the next one makes up what the last one missed (a few at most)."""
        for _ in range(HOME_STEPS):
            steps = self._heading.steps_home()  # as last counted (each turn reads the record)
            if not steps:
                return
            await self.turn_base(steps[0], speed_rad_s)

    async def play_sound(self, url_path: str, duration_s: float) -> None:
        """Play one of the server's own sounds; returns when it is over."""
        await self.call("play_sound", url_path, duration_s)

    async def show_on_tablet(self, url: str) -> None:
        """Show a page on the robot's tablet (allowed while the stop is latched)."""
        await self.call("show_on_tablet", url)

    # ----- around the queue -----

    def stop_now(self, reason: str = PRESSED) -> concurrent.futures.Future[StopReport]:
        """Latch, drop every queued call and mark the running one cut, now; any thread.

        Takes the worker's lock and nothing else (no pool, no disk, no network), so it is
        done when it returns, however busy the rest of the server is: no call taken from the
        queue afterwards reaches the robot. Then, on the stop's own thread, the latch is
        written to disk (flushed) and the backend's stop halts every motion and sound, in
        that order. Pressing again is a new stop (a release must name it) and sends the stop
        again; the first reason stays.

        Args:
            reason: why, for the therapist (e.g. the watchdog's "the server did not answer").

        Returns:
            Done when the backend has answered: whether the robot acknowledged the stop.
        """
        with self._lock:
            self._latch.set(reason)
            self._drop_queued(
                lambda c: RobotStopped(f"robot {c.name}: dropped by the emergency stop")
            )
            if self._running is not None:
                self._running.cut = "stopped"
        return self._stopper.submit(self._stop_backend)

    def emergency_stop(self, reason: str = PRESSED) -> StopReport:
        """:meth:`stop_now`, then wait for the robot's answer (about a second at most for
        NAOqi): for threads and scripts; the event loop awaits :meth:`stop_now`'s future."""
        return self.stop_now(reason).result()

    def _stop_backend(self) -> StopReport:
        # On disk before the robot is told: a robot slow to answer (a second, for a silent
        # NAOqi) must not leave a window in which a killed server forgets the stop.
        self._keep()
        try:
            report = self.robot.emergency_stop()
        except Exception as exc:
            logger.exception("emergency stop failed")
            report = StopReport(False, f"{UNREACHABLE} ({exc})")
        log = logger.warning if report.acknowledged else logger.error
        log("emergency stop: %s", report.message)
        return report

    def _keep(self) -> str:
        """Write the latch as it is now (on the stop's thread, where every write is made, in
        order); "" once on disk, else why not, which a latched stop remembers."""
        with self._lock:
            record = self._latch.record()
        error = self._latch.write(record)  # off the lock: a stop never waits for the disk
        with self._lock:
            if self._latch.generation == record["generation"]:
                self._latch.unsaved = error if self._latch.latched else ""
        return error

    def _resend_stop(self) -> None:
        """The stop again (on the stop's thread), unless it was released meanwhile.

        The release runs on this thread too, so a stop sent again after a reconnect can never
        land after the release and halt a robot the worker takes for free.
        """
        if self.stop_latched:
            self._stop_backend()

    def release_now(self, stop_id: int | None = None) -> concurrent.futures.Future[str]:
        """Clear the stop ``stop_id`` (default: the one that holds now), on the stop's thread
        after every stop sent before (the event loop awaits the future). The only way out of
        an emergency stop; moves nothing.

        A stop pressed after the one named is not cleared: a release queued behind it can
        never swallow it.

        Returns:
            Done with "" once released, or the reason it was not (for the therapist): no stop
            holds, a newer stop holds, or the stop could not be kept on disk.
        """
        if stop_id is None:
            stop_id = self.stop_id
        return self._stopper.submit(self._release, stop_id)

    def release_stop(self, stop_id: int | None = None) -> str:
        """:meth:`release_now`, waited for (for threads and scripts)."""
        return self.release_now(stop_id).result()

    def _release(self, stop_id: int | None) -> str:
        with self._lock:
            refusal = _release_refusal(self._latch, stop_id)
            unsaved = self._latch.unsaved
        if refusal:
            return refusal
        if unsaved and self._keep():
            # Released now, a restart would find no stop on disk: that would be the first
            # time anyone knew it was lost. The folder is mended first.
            return (
                f"the emergency stop could not be kept on disk ({self.stop_unsaved}); it stays "
                "latched until the server's data folder can be written"
            )
        with self._lock:  # the latch and the backend's own flag clear together
            refusal = _release_refusal(self._latch, stop_id)
            if refusal:
                return refusal
            self._latch.clear(stop_id if stop_id is not None else -1)
            self.robot.release_stop()
            record = self._latch.record()
        # Written off the lock; a failed write leaves the latched file, so a restart comes
        # back stopped and the therapist releases again: the safe side.
        self._latch.write(record)
        logger.warning("emergency stop %s released", stop_id)
        return ""

    def interrupt(self) -> concurrent.futures.Future[None]:
        """Pause or skip: drop queued calls and cut the running one; does not latch.

        What is queued or running now is dropped or marked cut at once, under the lock; each
        raises :class:`RobotInterrupted` to its awaiter. The backend's own cut (stop the
        speech or sound, halt the gesture) may block on the network, so it runs on a thread
        of its own, and the worker starts no call until it is done (or :data:`CUT_WAIT_S`
        has passed: a backend stuck in its cut is logged and no longer waited for): a call
        queued after this returns is never dropped or cut by it. Returns at once, from any
        thread.

        Returns:
            Done when the backend has cut (its error, if any, is logged, never raised).
        """
        with self._lock:
            self._drop_queued(lambda c: RobotInterrupted(f"robot {c.name}: interrupted"))
            cutter = self._begin_cut()
        done: concurrent.futures.Future[None] = concurrent.futures.Future()
        cutter.submit(self._cut_backend, done)
        return done

    def _begin_cut(self) -> concurrent.futures.ThreadPoolExecutor:
        """Mark the running call cut and hold calls back for the backend's cut; return the
        thread the cut is to run on (the lock is held)."""
        running = self._running
        if running is not None and running.cut is None:
            running.cut = "interrupted"
        self._cuts += 1
        self._cut_deadline = time.monotonic() + CUT_WAIT_S
        self._cut_overdue = False
        if self._cutter is None:  # one thread: cuts reach the backend in order
            self._cutter = concurrent.futures.ThreadPoolExecutor(1, "robot-cut")
        return self._cutter

    def _cut_backend(self, done: concurrent.futures.Future[None]) -> None:
        try:
            self.robot.interrupt()
        except Exception:
            logger.exception("robot interrupt failed")
        finally:
            # Told before the worker may start the next call: whoever waits for the cut (the
            # rest after a pause) is on its way before the worker looks idle. The other way
            # round, a moment with no call queued, none running and the cut's news not yet
            # delivered lets a virtual clock jump ahead of that rest (server/game/virtual_time.py).
            done.set_result(None)
            with self._lock:
                self._cuts -= 1
                self._wakeup.notify_all()  # the next call may start

    # ----- the thread -----

    def _drop_queued(self, error: Callable[[_Call], Exception]) -> None:
        """Fail every queued call (the lock is held)."""
        while self._queue:
            item = self._queue.popleft()
            self._settle(item, error(item))

    def _settle(self, call: _Call, error: BaseException | None) -> None:
        def settle() -> None:
            if call.future.done():
                return
            if error is None:
                call.future.set_result(None)
            else:
                call.future.set_exception(error)

        try:
            call.loop.call_soon_threadsafe(settle)
        except RuntimeError:
            logger.debug("loop closed before robot %s finished", call.name)

    def _set_connected(self, connected: bool) -> None:
        if connected == self._connected:
            return
        self._connected = connected
        self._connections += 1
        logger.info("robot %s", "connected" if connected else "disconnected")
        loop = self._loop
        for listener in self._listeners:
            if loop is not None and not loop.is_closed():
                loop.call_soon_threadsafe(listener, connected)

    def _try_connect(self) -> None:
        with self._lock:
            if self._cutting():  # a cut under way would cut the connection's moves: next time
                return
            # Like a call: an interrupt from before (a pause, then the loss) must not cut it.
            self.robot.clear_interrupt()
        try:
            # Never moves: after a start, a restart of either side or a release, the robot
            # stays as it is until a therapist starts or resumes (the next motion wakes it).
            self.robot.connect(move=False)
        except Exception as exc:
            logger.warning("robot connection failed: %s", exc)
        connected = self.robot.is_connected
        if connected and self.stop_latched:
            # A stop pressed while the robot was away (or before a restart) may never have
            # reached this connection: send it again.
            self._stopper.submit(self._resend_stop)
        self._set_connected(connected)

    def _take(self, timeout: float) -> _Call | None | Literal["closing"]:
        """The next call to run (marked running), None after ``timeout`` idle, or "closing"."""
        with self._lock:
            if (not self._queue or self._cutting()) and not self._closing:
                self._wakeup.wait(timeout)
            while not self._closing and self._queue and not self._cutting():
                item = self._queue.popleft()
                if self._latch.latched and item.name not in SAFE_WHILE_STOPPED:
                    self._settle(item, RobotStopped(f"robot {item.name}: refused, stop latched"))
                    continue
                self._running = item
                # After every backend cut asked for so far: it cannot cut this call.
                self.robot.clear_interrupt()
                return item
            return "closing" if self._closing else None

    def _cutting(self) -> bool:
        """A backend cut is under way and still within its time (the lock is held)."""
        if not self._cuts:
            return False
        if time.monotonic() < self._cut_deadline:
            return True
        if not self._cut_overdue:
            self._cut_overdue = True
            logger.error("robot interrupt not done after %.0f s: calls go on", CUT_WAIT_S)
        return False

    def _execute(self, item: _Call) -> None:
        failure: Exception | None = None
        try:
            if item.name == "turn_base":
                self._turn(float(item.args[0]), float(item.args[1]))
            else:
                getattr(self.robot, item.name)(*item.args)
        except Exception as exc:
            failure = exc
        with self._lock:
            self._running = None
            self._last_call_end = time.monotonic()
            cut = item.cut
        error: RobotCallError | None = None
        if cut == "stopped":
            error = RobotStopped(f"robot {item.name}: cut by the emergency stop")
        elif cut == "interrupted":
            error = RobotInterrupted(f"robot {item.name}: interrupted")
        elif failure is not None:
            logger.warning("robot %s failed: %s", item.name, failure)
            error = RobotCallError(f"robot {item.name} failed: {failure}")
        self._set_connected(self.robot.is_connected)
        self._settle(item, error)

    def _turn(self, angle_rad: float, speed_rad_s: float) -> None:
        """Turn the base and count what it turned, as the robot measured it before and after
        (its bound checked again on the kept record: another server may have turned it)."""
        self._heading.refresh()  # off the worker's lock: a stop never waits for the disk
        if not self._heading.allows(angle_rad):
            raise RobotCallError(_bound_refusal(self._heading))
        before = self.robot.base_heading()
        if before is None:
            self._heading.add(None, "the robot could not say where its base faced")
            raise RobotCallError("the robot cannot say where its base faces: no turn")
        try:
            self.robot.turn_base(angle_rad, speed_rad_s)
        finally:
            after = self.robot.base_heading()
            if after is None:
                self._heading.add(None, "the robot could not say how far a turn went")
            else:
                self._heading.add(_wrapped(after - before))

    def _run(self) -> None:
        self._try_connect()
        backoff = self._poll_s
        while True:
            item = self._take(self._poll_s if self._connected else backoff)
            if item == "closing":
                break
            if item is None:
                if self.robot.is_connected:
                    self._set_connected(True)
                    backoff = self._poll_s
                else:
                    self._set_connected(False)
                    self._try_connect()
                    if not self._connected:
                        backoff = min(backoff * 2, self._reconnect_max_s)
                continue
            assert not isinstance(item, str)
            self._execute(item)
        with self._lock:  # the shutdown's cut first: the rest must not be cut by it
            while self._cutting():
                self._wakeup.wait(0.05)
        try:
            self.robot.disconnect()
        except Exception:
            logger.exception("robot disconnect failed")
        self._set_connected(False)
