"""The demo session a newcomer sees: with the simulated child and the ``demo`` setting on, a
session with the demo child is prepared when the first page opens, and waits for the
therapist's Start (nothing plays before someone decides to). Not over an interrupted session
waiting to be resumed."""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Callable
from typing import Any

from server.game.manager import NotOpened, SessionManager
from server.game.session.engine import GameSession
from server.game.session.settings import SessionSettings

logger = logging.getLogger(__name__)

# The study's rhyme plays in the demo when it is there.
DEMO_RHYME = "mains-en-lair"


class Demo:
    """Prepares the demo session once, when the first page connects."""

    def __init__(
        self,
        manager: SessionManager,
        settings_for: Callable[[str], SessionSettings],
        *,
        enabled: bool,
        resumable: Callable[[], bool] = lambda: False,
    ) -> None:
        """Args:
        manager: the sessions.
        settings_for: the demo session's settings for a rhyme (chosen here: the study's,
            else the first that loaded).
        enabled: the simulated child plays and the ``demo`` setting is on.
        resumable: whether an interrupted session waits to be resumed (blocking: a
            database read, run in a thread); then there is no demo, which a Start or
            Space would play instead of resuming it.
        """
        self._manager = manager
        self._settings_for = settings_for
        self._enabled = enabled
        self._resumable = resumable
        self._tasks: set[asyncio.Task[Any]] = set()

    def on_page_connected(self, client: object) -> None:
        """A page opened (on the loop): the first one prepares the demo, when no session
        exists yet."""
        del client
        if not self._enabled:
            return
        self._enabled = False  # once
        if self._manager.list():
            return
        task = asyncio.get_running_loop().create_task(self.prepare())
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)

    async def prepare(self) -> GameSession | None:
        """Create the demo session, ready for Start; None when no rhyme loaded or an
        interrupted session waits."""
        try:
            waiting = await asyncio.to_thread(self._resumable)
        except Exception as exc:  # the database cannot say: no demo rather than one over it
            logger.warning("no demo: interrupted sessions unknown (%s)", exc)
            return None
        if waiting:
            logger.info("no demo: an interrupted session waits to be resumed")
            return None
        rhymes = self._manager.library.rhymes
        rhyme_id = DEMO_RHYME if DEMO_RHYME in rhymes else next(iter(rhymes), None)
        if rhyme_id is None:
            logger.warning("no demo: no rhyme loaded")
            return None
        try:
            session = await self._manager.create(self._settings_for(rhyme_id))
        except NotOpened as exc:
            logger.warning("no demo: %s", exc.message)
            return None
        logger.info("demo session %s ready (%s)", session.session_id, rhyme_id)
        return session
