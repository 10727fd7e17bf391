"""The one owner of a session's state: a task that consumes the session's inbox.

Invariant (the one place it is written; every module of server/game relies on it):

A session's state (its :class:`~server.game.session.state.SessionState`, and the attention watch,
trial clock and trial list of its context) changes only

(a) in a handler of the owner's inbox (server/game/session/inbox.py: commands, observations, device
    news, the end of a script), run to completion on the owner's task, one message at a time
    in arrival order, with no ``await`` inside a handler; or
(b) in the owner's current script task (server/game/session/script.py), between two of its awaits.

There is at most one script task, started only by a handler. Any handler that changes the
status, the position or the pause reasons first cancels it; a cancelled task runs none of
its own code again (its ``finally`` clauses touch no state), so (a) and (b) never interleave
inside a change. From this follow the rules the dashboard and the tests see:

- the status is ``ready``; ``running`` (a script task plays); ``paused`` (no script task,
  and ``state.reasons`` says why); or ``ended`` (no script task);
- ``emergency`` enters the reasons with an emergency stop (or a robot call refused by the
  worker's latch) and leaves them only with the therapist's release, which leaves the session
  paused for ``therapist``: no device coming back and no other command resumes it, and no
  script starts while the worker's stop is latched;
- a line visit records at most one trial: a record marks the line done, and neither the
  script nor a command records a line that is done;
- every command is answered: done (the reply's value) or refused with a reason (InvalidAction).

Pausing, skipping and the like take effect at once: the handler cancels the script and tells
the robot worker to cut what it is doing (:meth:`RobotWorker.interrupt`: what is queued is
dropped at once, and the worker starts no call before the backend has cut), so a cut never
lands on a call queued after it, whichever session queued it.
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Callable
from contextlib import suppress
from typing import Any

from server.game.session import commands, devices
from server.game.session.context import SessionContext
from server.game.session.getters import TURN_SPEED_RAD_S
from server.game.session.inbox import (
    Alert,
    Command,
    DeviceChanged,
    Message,
    Observed,
    ScriptEnded,
    Tick,
)
from server.game.session.script import LineScript
from server.game.session.settings import InvalidAction
from server.game.session.state import Status
from server.i18n.catalogue import N_
from server.robot.worker import RobotCallError, RobotStopped

logger = logging.getLogger(__name__)

# How long closing waits for the robot to go back to rest.
CLOSE_REST_S = 5.0
# A session can claim the robot and camera only while no other session plays.
Claim = Callable[[], None]


class SessionOwner:
    """Consumes one session's inbox and keeps its script task (see the module docstring)."""

    def __init__(self, ctx: SessionContext, claim: Claim | None) -> None:
        """Args:
        ctx: the session's collaborators and state.
        claim: called on start; raises InvalidAction when another session plays.

        Must be built on the running loop: the owner's task starts at once.
        """
        self.ctx = ctx
        self.claim = claim
        self.script = LineScript(ctx, post=self.post)
        ctx.alert_later = lambda kind, text, values: self.post(Alert(kind, text, values))
        self._inbox: asyncio.Queue[Message] = asyncio.Queue()
        self._script_task: asyncio.Task[None] | None = None
        self._robot_task: asyncio.Task[None] | None = None  # a rest after a pause or stop
        self._cut: asyncio.Future[None] | None = None  # the last interrupt of the robot
        self._task = asyncio.get_running_loop().create_task(
            self._run(), name=f"session-owner-{ctx.session_id}"
        )

    # ----- the inbox -----

    async def ask(self, command: Command) -> Any:
        """Hand ``command`` to the owner and wait for its outcome.

        Raises:
            InvalidAction: the command was refused (the message says why).
        """
        self._inbox.put_nowait(command)
        return await asyncio.shield(command.reply)

    def post(self, message: Message) -> None:
        """Hand news to the owner (never blocks; on the loop)."""
        self._inbox.put_nowait(message)

    async def _run(self) -> None:
        while True:
            message = await self._inbox.get()
            try:
                self._handle(message)
            except Exception as exc:  # a bug: say so, never leave a waiter hanging
                logger.exception("session %s: %r failed", self.ctx.session_id, message)
                if isinstance(message, Command) and not message.reply.done():
                    message.reply.set_exception(exc)

    def _handle(self, message: Message) -> None:
        if isinstance(message, Command):
            try:
                result = commands.apply(self, message.verb, message.args, message.stamp)
            except InvalidAction as exc:
                if not message.reply.done():
                    message.reply.set_exception(exc)
            else:
                if not message.reply.done():
                    message.reply.set_result(result)
        elif isinstance(message, Observed):
            devices.observed(
                self,
                message.now,
                message.visible,
                message.scores,
                message.skeleton,
                image_size=message.image_size,
            )
        elif isinstance(message, Tick):
            devices.attend(self, message.now, None)
        elif isinstance(message, DeviceChanged):
            devices.device_changed(self, message.device, message.connected)
        elif isinstance(message, Alert):
            self.ctx.set_alert(message.kind, message.message, **message.values)
        else:
            self._script_ended(message.task)

    async def close(self) -> None:
        """Cancel the script, let the robot finish resting (a few seconds at most), and end
        the owner's task (the server is stopping)."""
        self.halt()
        rest = self._robot_task
        if rest is not None:
            await asyncio.wait([rest], timeout=CLOSE_REST_S)
        for task in (rest, self._task):
            if task is not None:
                task.cancel()
                with suppress(asyncio.CancelledError):
                    await task

    async def robot_settled(self) -> None:
        """Wait (:data:`CLOSE_REST_S` at most each) for the robot cut and the rest that this
        session's last stop or pause asked for, so the next session does not begin with
        the last one's rest between its sentences."""
        for pending in (self._cut, self._robot_task):
            if pending is not None and not pending.done():
                await asyncio.wait([pending], timeout=CLOSE_REST_S)

    # ----- the script task -----

    @property
    def playing(self) -> bool:
        """A script task plays."""
        return self._script_task is not None

    # The statuses in a refusal's words (the catalogue translates a value it has).
    _STATUS_WORDS = (N_("ready"), N_("running"), N_("paused"), N_("ended"))

    def require(self, *statuses: Status, verb: str) -> None:
        """Refuse a command unless the session is in one of ``statuses``.

        Raises:
            InvalidAction: it is not.
        """
        status = self.ctx.state.status
        if status not in statuses:
            raise InvalidAction(
                N_("cannot {verb}: the session is {status}"), verb=verb, status=status
            )

    def play(self) -> None:
        """Start the script from the current position (status ``running``)."""
        self.halt()
        self._cancel_robot_task()
        cut = self._cut

        async def run() -> None:
            if cut is not None:  # the robot has cut the last line: its queue is ours now
                await asyncio.wait([cut])
            await self.script.play()

        task = asyncio.get_running_loop().create_task(run(), name=f"session-{self.ctx.session_id}")
        task.add_done_callback(lambda t: self.post(ScriptEnded(t)))
        self._script_task = task

    def halt(self) -> bool:
        """Cancel the script task, if one plays (it runs no code of its own after this).

        Returns:
            Whether one played.
        """
        task, self._script_task = self._script_task, None
        self.script.forget_window()
        if task is None:
            return False
        task.cancel()
        return True

    def cut_robot(self) -> None:
        """Tell the robot to stop talking and moving now (never queued; the backend's cut
        runs off the loop)."""
        self._cancel_robot_task()
        self._cut = asyncio.wrap_future(self.ctx.robot.interrupt())

    def rest_robot(self, *, home: bool = False) -> None:
        """After the cut, the robot goes back to rest (not while stopped or missing) and,
        with ``home`` (the session ends), turns back to where it was set down."""
        cut = self._cut
        ctx = self.ctx
        # Stamped like a command: a stop (and its release) while the cut is under way leaves
        # the robot where the stop left it, for the therapist's word.
        stamp = ctx.robot.stop_generation
        # And a robot lost meanwhile, back now, stays as it came back, for the therapist too.
        epoch = ctx.robot.connection_epoch

        async def rest() -> None:
            if cut is not None:
                await asyncio.wait([cut])
            same = ctx.robot.stop_generation == stamp and ctx.robot.connection_epoch == epoch
            if ctx.robot.is_connected and same:
                with suppress(RobotCallError):  # a failing rest changes nothing for the game
                    await ctx.robot.rest()
                    # Not beside an adult or a hidden child (server/game/prompting/guided.py): the
                    # heading is kept, and the next session's end turns it back.
                    if home and ctx.guided.clearance.clear(ctx.clock.now()):
                        await ctx.robot.turn_home(TURN_SPEED_RAD_S)

        self._cancel_robot_task()
        self._robot_task = asyncio.get_running_loop().create_task(rest())

    def _cancel_robot_task(self) -> None:
        task, self._robot_task = self._robot_task, None
        if task is not None:
            task.cancel()  # a rest still queued on the worker is dropped with it

    # ----- pausing -----

    def pause(self, reason: str) -> None:
        """Pause for ``reason``: cancel the script, cut the robot, stop the response clock."""
        ctx, state = self.ctx, self.ctx.state
        self.halt()
        if reason == "emergency":  # the worker's stop halts the robot; nothing more moves
            self._cancel_robot_task()
        else:
            self.cut_robot()
            self.rest_robot()
        state.paused_for(reason)
        ctx.trial_clock.pause(ctx.clock.now())
        ctx.publish_state()

    def resume(self) -> None:
        """Run again from the current position (the caller cleared the reasons)."""
        state = self.ctx.state
        state.status = "running"
        self.ctx.attention.reset()
        self.play()
        self.ctx.publish_state()

    def _script_ended(self, task: asyncio.Task[None]) -> None:
        if task is not self._script_task:
            return  # cancelled and replaced: its end is no news
        self._script_task = None
        ctx = self.ctx
        exc = None if task.cancelled() else task.exception()
        if exc is None:
            ctx.end()
            return
        if isinstance(exc, RobotStopped):
            devices.emergency(self)
        elif isinstance(exc, RobotCallError):
            devices.robot_fault(self, exc)
        else:
            logger.error("session %s script failed", ctx.session_id, exc_info=exc)
            self.pause("error")
            ctx.set_alert("error", N_("The game stopped on an internal error: {error}"), error=exc)
