"""Therapist commands on a session, shared by the REST routes and the dashboard socket."""

from __future__ import annotations

import logging
from collections.abc import Awaitable, Callable
from typing import Any

from pydantic import ValidationError

from server.api.schemas.sessions import Override, UndoOverride
from server.game.session.engine import GameSession, InvalidAction

logger = logging.getLogger(__name__)

# (session, the command's fields, the stop's generation when it came)
Action = Callable[[GameSession, dict[str, Any], int | None], Awaitable[object]]


async def _override(session: GameSession, body: dict[str, Any], stamp: int | None) -> None:
    try:
        override = Override.model_validate(body)
    except ValidationError as exc:
        raise InvalidAction(f"override needs an outcome: {exc.errors()[0]['msg']}") from None
    await session.override(
        override.outcome, override.by, trial=override.trial, reason=override.reason, stamp=stamp
    )


async def _undo_override(session: GameSession, body: dict[str, Any], stamp: int | None) -> None:
    try:
        undo = UndoOverride.model_validate(body)
    except ValidationError as exc:
        raise InvalidAction(f"undo needs the trial: {exc.errors()[0]['msg']}") from None
    await session.undo_override(undo.trial, undo.by, stamp=stamp)


ACTIONS: dict[str, Action] = {
    "start": lambda s, _, stamp: s.start(stamp=stamp),
    "pause": lambda s, _, _stamp: s.pause(),  # never refused: it only makes things safer
    "resume": lambda s, _, stamp: s.resume(stamp=stamp),
    "repeat": lambda s, _, stamp: s.repeat_line(stamp=stamp),
    "skip": lambda s, _, stamp: s.skip_line(stamp=stamp),
    "previous": lambda s, _, stamp: s.previous_line(stamp=stamp),
    "stop": lambda s, _, stamp: s.stop(stamp=stamp),
    "emergency-stop": lambda s, _, _stamp: s.emergency_stop(),
    "override": _override,
    "undo-override": _undo_override,
}


async def run_action(
    session: GameSession, action: str, body: dict[str, Any], stamp: int | None = None
) -> None:
    """Apply one therapist command.

    Args:
        session: the session it applies to.
        action: one of :data:`ACTIONS` ("emergency_stop" is accepted for "emergency-stop").
        body: the command's fields (override: ``outcome``, ``by``).
        stamp: the stop's generation when the command arrived (default: now); a stop or
            release since refuses it.

    Raises:
        KeyError: no such action.
        InvalidAction: the action makes no sense in the session's state.
    """
    handler = ACTIONS[action.replace("_", "-")]
    logger.info("session %s: %s", session.session_id, action)
    await handler(session, body, stamp)
