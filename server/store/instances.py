"""Server processes sharing one database (e.g. two robots, one PostgreSQL): each registers
a row and refreshes its heartbeat; a session is swept ``interrupted`` only when the server
running it is dead.

A server is dead when its heartbeat is older than ``dead_after_s``, when its row is gone, or
when a newer process of the same *name* has started (a server restarted after a crash must
not wait out the timeout to find its own sessions interrupted). Sessions with no server
(rows older than this table) count as a dead server's.

Times are the servers' own UTC clocks: keep them in sync (NTP), well within ``dead_after_s``.
"""

from __future__ import annotations

import logging
import socket
import threading
import uuid
from dataclasses import dataclass
from datetime import datetime, timedelta

from sqlalchemy import delete, or_, select, update
from sqlalchemy.exc import SQLAlchemyError
from sqlalchemy.orm import Session, sessionmaker

from server.store.models import ServerInstance, SessionRow, utcnow

logger = logging.getLogger(__name__)

# What a session was doing when its server died: it can be resumed, not continued.
UNFINISHED = ("running", "paused")
# How often a running server says it is alive, and after how long without news it is dead:
# several missed beats, so a busy database does not get a live server's sessions swept.
HEARTBEAT_S = 5.0
DEAD_AFTER_S = 30.0


@dataclass(frozen=True)
class ServerIdentity:
    """Who this server process is in the database.

    Attributes:
        id: unique to this process (a new one at every start).
        name: stable across restarts of the same server (``host:port`` by default); two
            servers running at once on one database must not share it.
    """

    id: str
    name: str

    @classmethod
    def new(cls, name: str | None = None) -> ServerIdentity:
        """A fresh process id under ``name`` (the host's name when None)."""
        return cls(uuid.uuid4().hex, name or socket.gethostname())


def register(sessions: sessionmaker[Session], me: ServerIdentity) -> None:
    """Write this server's row, its heartbeat fresh (at start-up, before any session)."""
    now = utcnow()
    with sessions.begin() as db:
        db.add(ServerInstance(id=me.id, name=me.name, started_at=now, heartbeat_at=now))


def beat(sessions: sessionmaker[Session], me: ServerIdentity) -> None:
    """Refresh this server's heartbeat (its row written again if another server pruned it)."""
    now = utcnow()
    with sessions.begin() as db:
        done = db.execute(
            update(ServerInstance).where(ServerInstance.id == me.id).values(heartbeat_at=now)
        )
        if done.rowcount == 0:  # type: ignore[attr-defined]
            logger.warning("server %s was taken for dead: registering again", me.name)
            db.add(ServerInstance(id=me.id, name=me.name, started_at=now, heartbeat_at=now))


def forget(sessions: sessionmaker[Session], me: ServerIdentity) -> None:
    """Remove this server's row (clean shutdown: its sessions are interrupted already)."""
    with sessions.begin() as db:
        db.execute(delete(ServerInstance).where(ServerInstance.id == me.id))


def sweep(
    sessions: sessionmaker[Session],
    me: ServerIdentity | None,
    *,
    dead_after_s: float = DEAD_AFTER_S,
    now: datetime | None = None,
) -> list[str]:
    """Mark ``interrupted`` the running or paused sessions of dead servers, and drop the
    dead servers' rows.

    Args:
        sessions: the store's session factory.
        me: this server (always alive; its name's other processes are dead), or None to
            judge by heartbeats alone.
        dead_after_s: a heartbeat older than this is a dead server's.
        now: the time to judge by (the clock's by default).

    Returns:
        The sessions marked interrupted.
    """
    now = now or utcnow()
    alive = ServerInstance.heartbeat_at >= now - timedelta(seconds=dead_after_s)
    if me is not None:
        alive = or_(ServerInstance.id == me.id, alive & (ServerInstance.name != me.name))
    live_servers = select(ServerInstance.id).where(alive)
    with sessions.begin() as db:
        # One statement, one snapshot: a server that registered before creating its session
        # is seen alive by any sweep that sees the session.
        ids = list(
            db.scalars(
                select(SessionRow.id).where(
                    SessionRow.status.in_(UNFINISHED),
                    or_(SessionRow.server_id.is_(None), SessionRow.server_id.not_in(live_servers)),
                )
            )
        )
        if ids:
            db.execute(
                update(SessionRow)
                .where(SessionRow.id.in_(ids))
                .values(status="interrupted", ended_at=now)
            )
        db.execute(delete(ServerInstance).where(ServerInstance.id.not_in(live_servers)))
    for session_id in ids:
        logger.warning("session %s was interrupted (its server stopped)", session_id)
    return ids


class Heartbeat:
    """A thread that refreshes this server's heartbeat every ``interval_s`` and sweeps the
    sessions of servers that died since (every ``sweep_every_s``).

    Its own thread, not the store writer: a long queue of game writes must not make a live
    server look dead, and the loop never waits on it.
    """

    def __init__(
        self,
        sessions: sessionmaker[Session],
        me: ServerIdentity,
        *,
        interval_s: float = HEARTBEAT_S,
        dead_after_s: float = DEAD_AFTER_S,
        sweep_every_s: float | None = None,
    ) -> None:
        """Args:
        sessions: the store's session factory.
        me: this server (registered already).
        interval_s: between two heartbeats.
        dead_after_s: a heartbeat older than this is a dead server's.
        sweep_every_s: between two sweeps (``dead_after_s`` by default).
        """
        self._sessions, self.me = sessions, me
        self._interval_s, self._dead_after_s = interval_s, dead_after_s
        self._sweep_every_s = dead_after_s if sweep_every_s is None else sweep_every_s
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def start(self) -> None:
        """Start beating (idempotent)."""
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, name="heartbeat", daemon=True)
            self._thread.start()

    def stop(self, *, forget_me: bool = True) -> None:
        """Stop beating and, on a clean shutdown, remove this server's row.

        Args:
            forget_me: remove the row (its sessions must be interrupted already).
        """
        self._stop.set()
        if self._thread is not None:
            self._thread.join(self._interval_s + 5.0)
            self._thread = None
        if forget_me:
            try:
                forget(self._sessions, self.me)
            except SQLAlchemyError:
                logger.exception("server %s: row not removed", self.me.name)

    def _run(self) -> None:
        next_sweep = self._sweep_every_s
        elapsed = 0.0
        while not self._stop.wait(self._interval_s):
            elapsed += self._interval_s
            try:
                beat(self._sessions, self.me)
                if elapsed >= next_sweep:
                    next_sweep = elapsed + self._sweep_every_s
                    sweep(self._sessions, self.me, dead_after_s=self._dead_after_s)
            except SQLAlchemyError:  # the database is away: say so, try again next beat
                logger.exception("server %s: heartbeat not written", self.me.name)
