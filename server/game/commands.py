"""The therapist's commands on a session: start, pause, resume, move, override, stop.

Each takes the session's lock, refuses with :class:`InvalidAction` what makes no sense in
the current state, and otherwise cancels the runner, changes the position and starts a new
runner when the session runs. :class:`server.game.engine.GameSession` documents each one.

A command that records a trial (skip, override) answers once the trial is committed, so a
caller reading the trial list next finds it; it waits for that after releasing the lock, so
an emergency stop is never held up behind a slow database.
"""

from __future__ import annotations

import logging
from collections.abc import Callable

from server.game.context import SessionContext
from server.game.records import OUTCOMES, Outcome, TrialRecord
from server.game.runner import Runner
from server.game.settings import InvalidAction
from server.game.state import DEVICE_REASONS

logger = logging.getLogger(__name__)

# A session can claim the robot and camera only while no other session plays.
Claim = Callable[[], None]


class TherapistCommands:
    """What the dashboard (or the REST API) asks of one session."""

    def __init__(self, ctx: SessionContext, runner: Runner, claim: Claim | None) -> None:
        """Args:
        ctx: the session's shared context.
        runner: its runner (and lock).
        claim: called by :meth:`start`; raises InvalidAction when another session plays.
        """
        self._ctx = ctx
        self._runner = runner
        self._claim = claim

    async def start(self) -> None:
        """Start playing (paused at once while a device is missing)."""
        ctx, state = self._ctx, self._ctx.state
        async with self._runner.lock:
            self._runner.require("ready", verb="start")
            if self._claim is not None:
                self._claim()
            state.status = "running"
            pending = [r for r in DEVICE_REASONS if not state.connected(r)]
            if pending:
                state.reasons.update(pending)
                state.status, state.phase = "paused", "paused"
                ctx.publish_state()
                return
            self._runner.start()
            ctx.publish_state()

    async def pause(self) -> None:
        """Pause for the therapist."""
        async with self._runner.lock:
            self._runner.require("running", verb="pause")
            await self._runner.enter_pause("therapist")

    async def resume(self) -> None:
        """Resume from the current line's current rung, once every device is back."""
        state = self._ctx.state
        async with self._runner.lock:
            self._runner.require("paused", verb="resume")
            missing = sorted(state.reasons & DEVICE_REASONS)
            if missing:
                raise InvalidAction(
                    f"cannot resume: the {' and '.join(missing)} is disconnected; the game "
                    "resumes by itself when it is back"
                )
            state.reasons.clear()
            self._ctx.clear_alert()
            self._runner.leave_pause()

    async def _navigate(self, verb: str, move: Callable[[], None]) -> None:
        ctx, state = self._ctx, self._ctx.state
        async with self._runner.lock:
            self._runner.require("running", "paused", verb=verb)
            move()
            await self._runner.stop()
            state.intro_done = True
            state.highlight = False
            ctx.clear_alert("prompt_request")
            if state.status == "running":
                self._runner.start()
            ctx.publish_state()
        await ctx.records_saved()

    async def repeat_line(self) -> None:
        """Play the current line again from rung 0."""
        state = self._ctx.state
        await self._navigate("repeat the line", lambda: state.goto(state.line_index))

    async def skip_line(self) -> None:
        """Record the current line as skipped (unless already recorded) and go on."""
        ctx, state = self._ctx, self._ctx.state

        def move() -> None:
            if not state.line_done:
                ctx.record("skipped", latency_s=None, confidence=None)
            state.pending_praise = None
            # A running session moves on after its "between" pause; a paused one plays
            # nothing, so it moves now and the dashboard shows the line that comes next.
            # On the last line it stays there, recorded: resuming plays the outro.
            if state.status == "paused" and state.line_index + 1 < len(ctx.rhyme.lines):
                state.goto(state.line_index + 1)

        await self._navigate("skip the line", move)

    async def previous_line(self) -> None:
        """Go back one line (an unfinished trial is dropped)."""
        state = self._ctx.state
        if state.line_index == 0 and state.status in ("running", "paused"):
            raise InvalidAction("cannot go back: this is the first line")
        await self._navigate("go back a line", lambda: state.goto(state.line_index - 1))

    async def override(self, outcome: str, by: str) -> TrialRecord:
        """Set the verdict of the current trial (ending it now) or else of the last one."""
        ctx, state = self._ctx, self._ctx.state
        if outcome not in OUTCOMES:
            raise InvalidAction(f"unknown outcome {outcome!r}: choose one of {', '.join(OUTCOMES)}")
        verdict: Outcome = outcome
        async with self._runner.lock:
            in_progress = state.trial is not None and not state.line_done
            if in_progress and state.status in ("running", "paused"):
                await self._runner.stop()
                record = ctx.record(verdict, None, None, by=by, override_from="pending")
                if verdict in ("independent_correct", "prompted_correct"):
                    state.pending_praise = ctx.praise(strong=verdict == "independent_correct")
                if state.status == "running":
                    self._runner.start()
                ctx.publish_state()
            else:
                if not ctx.records:
                    raise InvalidAction("there is no trial to override yet")
                last = ctx.records[-1]
                record = ctx.amend_last(
                    outcome=verdict, overridden_by=by, override_from=last.outcome
                )
        await ctx.records_saved()
        return record

    async def stop(self) -> None:
        """End the session (an unfinished trial is not recorded)."""
        async with self._runner.lock:
            self._runner.require("ready", "running", "paused", verb="stop")
            await self._runner.stop()
            self._ctx.end()
            await self._ctx.hush()

    async def emergency_stop(self) -> None:
        """Halt the robot now; a playing session pauses. Never refused."""
        ctx, state = self._ctx, self._ctx.state
        ctx.robot.emergency_stop()
        async with self._runner.lock:
            if state.status == "running":
                await self._runner.stop()
                state.paused_for("emergency")
            ctx.set_alert(
                "emergency_stop",
                "Emergency stop: the robot has stopped. Resume to go on, or stop the session.",
            )
