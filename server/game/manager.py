"""All sessions of the server, and the one bound to the robot and camera."""

from __future__ import annotations

import asyncio
import contextlib
import functools
import logging
import uuid
from collections.abc import Callable, Coroutine
from typing import Any, Protocol

from server.events import Publish, alert_payload
from server.game.prompting.guided import Clearance
from server.game.session.clock import Clock, LoopClock
from server.game.session.context import SessionContext
from server.game.session.engine import GameSession
from server.game.session.plan import planned_rhyme
from server.game.session.settings import InvalidAction, SessionSettings
from server.game.session.state import Resume, check_start_line
from server.game.trials.records import TrialRecord, TrialStore
from server.game.trials.writer import StoreWriter
from server.i18n.catalogue import N_
from server.library.loading import RhymeLibrary
from server.library.poses import Pose
from server.library.rhymes import Rhyme
from server.robot.worker import RobotWorker, StopReport
from server.safety.stop import PRESSED, stop_message
from server.snapshot import Snapshot
from server.vision.observation import PoseObservation

logger = logging.getLogger(__name__)

StateListener = Callable[[Snapshot], None]


class NotOpened(Exception):
    """The journal could not record a new session, so the session was not created."""

    def __init__(self, message: str) -> None:
        """Args:
        message: why, for the person who asked for the session.
        """
        super().__init__(message)
        self.message = message


class OpenConflict(NotOpened):
    """What the session refers to is gone (its child was erased meanwhile): a conflict."""


class JournalUnavailable(NotOpened):
    """The journal failed (the database is down or refused the write): try again later."""


class AlreadyResumed(Exception):
    """The interrupted session goes on already, or is being resumed by another request."""

    def __init__(self, session_id: str) -> None:
        """Args:
        session_id: the interrupted session.
        """
        super().__init__(f"session {session_id} was already resumed")
        self.session_id = session_id


class SessionJournal(Protocol):
    """Told of each session's life, e.g. to keep a database row per session."""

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
        """A session is being created, beginning at ``start_line``; or, with ``resumed_from``
        (then ``session_id`` itself), the interrupted session goes on (called on the manager's
        writer thread, before its first ``state``; the session exists only once this returns).

        Raises:
            NotOpened: it could not be recorded (the session is then not created).
        """

    def changed(self, session_id: str, state: Snapshot) -> None:
        """The session published this ``state`` (called on the manager's writer thread, in
        publication order)."""


class SessionManager:
    """Creates sessions, finds them by id, routes observations and device news to them.

    One robot, one camera: only one session plays at a time (the ``active`` one); others
    may be created (set up) meanwhile and started once it ends.
    """

    def __init__(
        self,
        library: RhymeLibrary,
        robot: RobotWorker,
        trials: TrialStore,
        publish: Publish,
        *,
        clock: Clock | None = None,
        on_state: StateListener | None = None,
        observation_hz: float = 10.0,
        journal: SessionJournal | None = None,
        writer: StoreWriter | None = None,
    ) -> None:
        """Args:
        library: rhymes and poses.
        robot: the robot worker (started by the caller).
        trials: the trial store.
        publish: where every session's events go.
        clock: the sessions' time source (the loop's by default).
        on_state: also called with the active session's every ``state`` snapshot (e.g.
            :meth:`server.vision.pipeline.PosePipeline.follow_state`, so a simulated child
            knows the pose to imitate).
        observation_hz: most ``observation`` events published per second.
        journal: told of every session's creation and ``state`` (none by default).
        writer: the one thread making every session's store calls, off the loop and in
            order (a new one by default; :meth:`close` closes it).
        """
        self.library = library
        self.robot = robot
        self.trials = trials
        self._publish = publish
        self._clock = clock
        self._on_state = on_state
        self._journal = journal
        self.writer = writer or StoreWriter()
        self._min_gap = 1.0 / observation_hz if observation_hz > 0 else 0.0
        self._last_obs_t = float("-inf")
        self._sessions: dict[str, GameSession] = {}
        # Interrupted sessions being resumed (their rows not yet reopened): claimed before the
        # await, so two resumes of one session cannot both pass.
        self._resuming: set[str] = set()
        self._tasks: set[asyncio.Task[Any]] = set()  # touch pauses, stops after a freeze
        self.camera_connected = True
        self.closing = False  # shutting down: no session starts (end_sessions)
        self._stops: set[asyncio.Future[None]] = set()  # emergency stops under way
        # Whether the child is clear of everybody else: one for the robot, fed every
        # observation, so that every session (its end too) asks the same camera.
        self.clearance = Clearance()
        robot.add_connection_listener(self.set_robot_connected)

    async def create(
        self,
        settings: SessionSettings,
        *,
        start_line: int = 0,
        resume: Resume | None = None,
    ) -> GameSession:
        """A new session, ready to start: its row written (on the writer, off the loop), then
        registered and its first ``state`` published. With ``resume``, the interrupted session
        goes on instead: same id, same row (reopened), its trials and clock going on.

        Args:
            settings: how it plays.
            start_line: the line it begins at (a resumed session goes on there).
            resume: the interrupted session it goes on with, if any.

        Raises:
            ValueError: the rhyme is unknown or was refused, or ``start_line`` is not one
                of its lines.
            AlreadyResumed: this server resumes that session already.
            NotOpened: the journal could not record it (nothing was created).
        """
        try:
            rhyme = planned_rhyme(self.library.rhyme(settings.rhyme_id), settings.plan)
        except KeyError:
            known = ", ".join(sorted(self.library.rhymes)) or "none"
            raise ValueError(f"unknown rhyme {settings.rhyme_id!r} (known: {known})") from None
        resumed_from = None if resume is None else resume.session_id
        session_id = resumed_from or uuid.uuid4().hex[:12]

        def followed(snapshot: Snapshot) -> None:
            # Just after the pages have it: the journal, then the session's followers.
            if self._journal is not None:
                self.writer.post(self._journal.changed, session_id, snapshot)
            active = self.active
            if self._on_state is not None and (active is None or active.session_id == session_id):
                self._on_state(snapshot)

        check_start_line(rhyme, start_line)
        language = settings.language or rhyme.language
        if resumed_from is not None:
            if self.resuming(resumed_from):
                raise AlreadyResumed(resumed_from)
            self._resuming.add(resumed_from)
        try:
            if self._journal is not None:
                opened = functools.partial(
                    self._journal.opened,
                    session_id,
                    settings,
                    rhyme,
                    language,
                    start_line=start_line,
                    resumed_from=resumed_from,
                )
                try:
                    written = self.writer.submit(opened)
                except RuntimeError as exc:  # the writer closed: the server is stopping
                    raise JournalUnavailable(f"the server is stopping: {exc}") from exc
                # Awaited before the session exists: its state writes, queued after, always
                # find the row, and a refused row leaves nothing half-created here.
                await asyncio.shield(written)
            # A resumed session holds the trials it had: its score counts them, as the
            # report does, and a verdict from before the interruption can still be changed.
            earlier: list[TrialRecord] = []
            if resumed_from is not None:
                earlier = await asyncio.shield(self.writer.submit(self.trials.list, resumed_from))
            # Built once the row is there, knowing the devices as they are now.
            context = SessionContext(
                session_id,
                settings,
                rhyme,
                robot=self.robot,
                trials=self.trials,
                publish=self._publish,
                clock=self._clock or LoopClock(),
                library=self.library,
                writer=self.writer,
                clearance=self.clearance,
                on_snapshot=followed,
            )
            context.records.extend(earlier)
            session = GameSession(
                context,
                claim=self._claim,
                start_line=start_line,
                resume=resume,
                camera_connected=self.camera_connected,
            )
        finally:
            if resumed_from is not None:
                self._resuming.discard(resumed_from)
        self._sessions[session_id] = session
        # Ids, never names, in the log: it outlives an erasure.
        who = f"child {settings.child_id}" if settings.child_id is not None else "a named child"
        logger.info("session %s created: %s for %s", session_id, rhyme.id, who)
        session._publish_state()
        return session

    def resuming(self, session_id: str) -> bool:
        """Whether this server has the session ``session_id`` live, or is resuming it."""
        return session_id in self._resuming or session_id in self._sessions

    async def start(self, session: GameSession, *, stamp: int | None = None) -> None:
        """Start ``session``; a session that played its last line and is only saying goodbye
        is ended first, so the next child's session starts from the form without a stop.

        Args:
            session: the session to start.
            stamp: the stop's generation when the command came (default: now, before the
                robot settles): a stop or release meanwhile refuses it.

        Raises:
            InvalidAction: another session is still playing its lines (or paused), or
                ``session`` cannot start (see :meth:`GameSession.start`).
        """
        if stamp is None:
            stamp = self.robot.stop_generation
        if self.closing:
            raise InvalidAction("cannot start: the server is shutting down")
        active = self.active
        if active is not None and active is not session and active.phase == "ended":
            logger.info(
                "session %s ends its goodbye: %s starts", active.session_id, session.session_id
            )
            with contextlib.suppress(InvalidAction):  # it ended meanwhile on its own
                await active.stop(force=True)
        # A session stopped or paused a moment ago may still be cutting and resting the robot:
        # the next child's greeting comes after that rest, not in the middle of it.
        for other in self.list():
            if other is not session:
                await other.robot_settled()
        await session.start(stamp=stamp)

    def _claim(self, session: GameSession) -> None:
        active = self.active
        if active is not None and active is not session:
            raise InvalidAction(
                f"session {active.session_id} is playing: stop it before starting another"
            )

    def get(self, session_id: str) -> GameSession:
        """The session with this id.

        Raises:
            KeyError: no such session.
        """
        return self._sessions[session_id]

    def forget_child(self, child_id: int) -> None:
        """Drop the ended sessions of an erased child from memory (their rows are gone)."""
        for session_id, session in list(self._sessions.items()):
            if session.settings.child_id == child_id and session.status == "ended":
                del self._sessions[session_id]

    def list(self) -> list[GameSession]:
        """Every session, oldest first."""
        return list(self._sessions.values())

    def current(self) -> GameSession | None:
        """The session the pages follow: the one playing, else the latest created."""
        return self.active or next(reversed(self._sessions.values()), None)

    def snapshot(self) -> Snapshot:
        """The "state" a page gets on connect: the current session's, or the idle server's."""
        session = self.current()
        if session is not None:
            return session.snapshot()
        return Snapshot.idle(
            robot_connected=self.robot.is_connected,
            camera_connected=self.camera_connected,
            stop_latched=self.robot.stop_latched,
            stop_id=self.robot.stop_id,
        )

    @property
    def active(self) -> GameSession | None:
        """The session holding the robot and camera (running or paused), if any."""
        for session in reversed(self._sessions.values()):
            if session.status in ("running", "paused"):
                return session
        return None

    def observe(self, obs: PoseObservation) -> None:
        """One observation: published (throttled) and given to the active session."""
        # 10 % slack: a 30 fps camera then gives every third frame, not every fourth.
        if obs.t - self._last_obs_t >= 0.9 * self._min_gap:
            self._last_obs_t = obs.t
            self._publish("observation", obs.to_payload())
        now = (self._clock or LoopClock()).now()
        self.clearance.observed(now, obs.person_visible, obs.people, obs.child_id)
        active = self.active
        if active is not None:
            active.observe(obs)

    def set_camera_connected(self, connected: bool) -> None:
        """The camera was lost or is back: every live session hears it."""
        self.camera_connected = connected
        for session in self._sessions.values():
            session.set_camera_connected(connected)

    def publish_state(self) -> None:
        """Tell the pages the current state (e.g. the robot's stop latched, no session)."""
        self._publish("state", self.snapshot().payload())

    def default_language(self) -> str:
        """The active session's language, else the first rhyme's, else French."""
        active = self.active
        if active is not None:
            return active.language
        first = next(iter(self.library.rhymes.values()), None)
        return first.language if first is not None else "fr"

    def live_session_of(self, child_id: int) -> GameSession | None:
        """A session of this child that has not ended (its data must not go meanwhile)."""
        return next(
            (
                s
                for s in self._sessions.values()
                if s.settings.child_id == child_id and s.status != "ended"
            ),
            None,
        )

    async def show_pose(self, pose: Pose, said: str, language: str) -> None:
        """Outside the sessions, the robot shows ``pose``, says ``said`` and rests (a
        therapist asking a child for a pose sample).

        Raises:
            InvalidAction: a session is playing (the robot is busy), or the robot is not
                connected.
            RobotCallError: the robot failed.
        """
        active = self.active
        if active is not None:
            raise InvalidAction(f"session {active.session_id} is playing: the robot is busy")
        if not self.robot.is_connected:
            raise InvalidAction("the robot is not connected")
        await self.robot.perform_gesture(pose.gesture, 1.0)
        await self.robot.speak(said, language)
        await self.robot.rest()

    def pause_on_touch(self, sensor: str) -> None:
        """The child or the therapist touched the robot's head: the playing session pauses
        (on the loop)."""
        active = self.active
        if active is None or active.status != "running":
            return
        logger.info("head touched (%s): pausing session %s", sensor, active.session_id)
        self._spawn(_pause_quietly(active))

    def after_watchdog_stop(self, silence: float) -> None:
        """The loop answers again after the watchdog stopped the robot: the playing session
        pauses for the stop like any other, and the pages are told why."""
        if not self.robot.stop_latched:
            return  # released meanwhile (or the silence did not reach the watchdog's limit)
        logger.error("the server was frozen for %.1f s: the robot is stopped", silence)
        self._spawn(self._stop_for(self.robot.stop_reason))

    async def _stop_for(self, reason: str) -> None:
        await self.emergency_stop(reason=reason)
        self.publish_state()

    def _spawn(self, work: Coroutine[Any, Any, Any]) -> None:
        """Run ``work`` as a task kept until it is done (call on the loop)."""
        task = asyncio.get_running_loop().create_task(work)
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)

    def set_robot_connected(self, connected: bool) -> None:
        """The robot was lost or is back: every live session hears it."""
        for session in self._sessions.values():
            session.set_robot_connected(connected)

    async def emergency_stop(self, reason: str = PRESSED) -> StopReport:
        """Latch the robot's emergency stop, session or not; the active session pauses.

        Args:
            reason: why (the first one stays while the stop is latched).

        Returns:
            Whether the robot acknowledged the stop (when not, an alert says to stop it by
            hand).
        """
        loop = asyncio.get_running_loop()
        in_flight: asyncio.Future[None] = loop.create_future()
        self._stops.add(in_flight)
        try:
            active = self.active
            if active is not None:
                report = await active.emergency_stop(reason)
            else:
                # Latched on this line, before any await; the robot's answer comes from the
                # stop's own thread.
                report = await asyncio.wrap_future(self.robot.stop_now(reason))
                if report.acknowledged:
                    text, values = stop_message(self.robot.stop_reason)
                    self._publish("alert", alert_payload("emergency_stop", text, values))
                else:
                    text = N_("Robot unreachable: stop it by hand ({error}).")
                    values = {"error": report.message}
                    self._publish("alert", alert_payload("robot_unreachable", text, values))
            unsaved = self.robot.stop_unsaved
            if unsaved:
                text = N_(
                    "The emergency stop could not be written to disk ({error}): it holds now, "
                    "but a restart would lose it, and it cannot be released until the data "
                    "folder can be written. Keep the robot stopped and call for help."
                )
                self._publish("alert", alert_payload("stop_not_kept", text, {"error": unsaved}))
            return report
        finally:
            self._stops.discard(in_flight)
            in_flight.set_result(None)

    async def set_robot_down(self) -> float | None:
        """The therapist has put the robot back facing its place: its heading is zero and
        known again (written off the loop), and no session says it is unknown any more.

        Returns:
            The heading counted before, radians (None: it was unknown).
        """
        was = self.robot.heading_rad
        await asyncio.to_thread(self.robot.set_down)
        for session in self._sessions.values():
            session.clear_alert("heading_unknown")
        return was

    async def release_stop(self, stop_id: int | None = None) -> None:
        """Release the robot's emergency stop ``stop_id`` (default: the one that holds now).
        Nothing moves: a session it paused stays paused for the therapist, who resumes it. A
        release pressed while a stop is still being made waits for it, so the session and the
        robot never disagree; a stop pressed after the one named is not released.

        Raises:
            InvalidAction: not released (no stop holds, a newer one does, or it could not be
                kept on disk), with the reason.
        """
        if stop_id is None:
            stop_id = self.robot.stop_id
        while self._stops:
            await asyncio.wait(list(self._stops))
        refusal = await asyncio.wrap_future(self.robot.release_now(stop_id))
        if refusal:
            raise InvalidAction(refusal)
        logger.info("emergency stop released")
        for session in self._sessions.values():
            if session.status != "ended":
                await session.released()

    async def end_sessions(self) -> None:
        """The server is shutting down: no session starts any more, every one that has not
        ended is stopped (its script halted, the robot cut), and the robot has settled."""
        self.closing = True
        for session in self.list():
            if session.status != "ended":
                await session.stop(force=True)
        for session in self.list():
            await session.robot_settled()

    async def close(self) -> None:
        """Stop every session that has not ended, then finish the store writes."""
        await self.end_sessions()
        for session in self._sessions.values():
            await session.close()
        await self.writer.close()


async def _pause_quietly(session: GameSession) -> None:
    try:
        await session.pause()
    except InvalidAction as exc:  # it ended or paused meanwhile
        logger.info("no pause on touch: %s", exc)
