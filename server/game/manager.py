"""All sessions of the server, and the one bound to the robot and camera."""

from __future__ import annotations

import logging
import uuid
from collections.abc import Callable
from typing import Any, Protocol

from server.game.clock import Clock
from server.game.engine import GameSession
from server.game.events import PoseObservation, Publish
from server.game.records import TrialStore
from server.game.settings import InvalidAction, SessionSettings
from server.game.writer import StoreWriter
from server.rhymes import Rhyme, RhymeLibrary
from server.robot.worker import RobotWorker

logger = logging.getLogger(__name__)

StateListener = Callable[[dict[str, Any]], None]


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
        """A session was created (before its first ``state``), beginning at ``start_line``
        and going on from the interrupted session ``resumed_from``, if any."""

    def changed(self, session_id: str, state: dict[str, Any]) -> None:
        """The session published this ``state`` payload (called on the manager's writer
        thread, in publication order)."""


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
        on_state: also called with the active session's every ``state`` payload (e.g.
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
        self.camera_connected = True
        robot.add_connection_listener(self.set_robot_connected)

    def create(
        self,
        settings: SessionSettings,
        *,
        start_line: int = 0,
        resumed_from: str | None = None,
    ) -> GameSession:
        """A new session, ready to start.

        Args:
            settings: how it plays.
            start_line: the line it begins at (a resumed session goes on there).
            resumed_from: the interrupted session it goes on from, if any.

        Raises:
            ValueError: the rhyme is unknown or was refused, or ``start_line`` is not one
                of its lines.
        """
        try:
            rhyme = self.library.rhyme(settings.rhyme_id)
        except KeyError:
            known = ", ".join(sorted(self.library.rhymes)) or "none"
            raise ValueError(f"unknown rhyme {settings.rhyme_id!r} (known: {known})") from None
        session_id = uuid.uuid4().hex[:12]

        def publish(topic: str, payload: dict[str, Any]) -> None:
            self._publish(topic, payload)
            if topic == "state" and self._journal is not None:
                self.writer.post(self._journal.changed, session_id, payload)
            active = self.active
            if topic == "state" and self._on_state is not None:
                mine = active is None or active.session_id == session_id
                if mine:
                    self._on_state(payload)

        session = GameSession(
            session_id,
            settings,
            rhyme,
            self.robot,
            self.trials,
            publish,
            self._clock,
            library=self.library,
            claim=self._claim,
            start_line=start_line,
            resumed_from=resumed_from,
            writer=self.writer,
        )
        session.camera_connected = self.camera_connected
        if self._journal is not None:
            self._journal.opened(
                session_id,
                settings,
                rhyme,
                session.language,
                start_line=start_line,
                resumed_from=resumed_from,
            )
        self._sessions[session_id] = session
        logger.info("session %s created: %s for %s", session_id, rhyme.id, settings.child_name)
        session._publish_state()
        return session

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

    def list(self) -> list[GameSession]:
        """Every session, oldest first."""
        return list(self._sessions.values())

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
        active = self.active
        if active is not None:
            active.observe(obs)

    def set_camera_connected(self, connected: bool) -> None:
        """The camera was lost or is back: every live session hears it."""
        self.camera_connected = connected
        for session in self._sessions.values():
            session.set_camera_connected(connected)

    def set_robot_connected(self, connected: bool) -> None:
        """The robot was lost or is back: every live session hears it."""
        for session in self._sessions.values():
            session.set_robot_connected(connected)

    async def close(self) -> None:
        """Stop every session that has not ended, then finish the store writes."""
        for session in self._sessions.values():
            if session.status != "ended":
                await session.stop()
        await self.writer.close()
