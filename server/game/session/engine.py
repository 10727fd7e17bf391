"""One game session: an asyncio state machine playing a rhyme line by line with one child.

Flow: intro (greets the child by name), then per line: demonstrate (the line's audio or
speech, the gesture, the picture on the tablet), a response window, and on failure the
bounded prompt ladder (server/game/prompting/prompts.py); praise on success; one trial record per line.

:class:`GameSession` is the entry point; its parts live beside it:

- server/game/session/owner.py: the one owner of the session's state (its docstring is the
  invariant), a task consuming the inbox (server/game/session/inbox.py);
- server/game/session/commands.py: the therapist's commands, as the owner's handlers;
- server/game/session/devices.py: lost and found devices, robot faults, the child's attention;
- server/game/session/script.py: the script (intro, demonstrate, respond, prompt, praise), run by
  the owner as a cancellable task;
- server/game/session/state.py: what the session knows, and the ``state`` payload;
- server/game/session/context.py: collaborators, publishing and trial records.

Every method here hands a message to the owner: commands wait for its answer (done, or
InvalidAction with a reason), news (observations, devices) never blocks.
"""

from __future__ import annotations

import asyncio
import logging
import math
from collections.abc import Callable

from server.game.session.context import SessionContext
from server.game.session.inbox import Command, DeviceChanged, Observed, Verb
from server.game.session.owner import SessionOwner
from server.game.session.settings import InvalidAction, SessionSettings
from server.game.session.state import Phase, Resume, Status, check_start_line
from server.game.trials.records import TrialRecord
from server.robot.worker import StopReport
from server.safety.stop import PRESSED
from server.snapshot import Snapshot
from server.vision.observation import PoseObservation

__all__ = ["GameSession", "InvalidAction", "SessionSettings", "Status", "Phase"]

logger = logging.getLogger(__name__)


class GameSession:
    """The state machine of one session (see the module docstring)."""

    def __init__(
        self,
        ctx: SessionContext,
        *,
        claim: Callable[[GameSession], None] | None = None,
        start_line: int = 0,
        resume: Resume | None = None,
        camera_connected: bool = True,
    ) -> None:
        """Args:
        ctx: the session's id, settings and rhyme with its collaborators (the robot
            worker every session shares, the trial store, where events go, the clock, the
            library, the manager's store writer and clearance, who reads each snapshot),
            new: the session holds it from now on (server/game/session/context.py).
        claim: called by :meth:`start`; raises InvalidAction when another session plays.
        start_line: the line it begins at (a session resumed after a crash goes on there).
        resume: the interrupted session it goes on with, if any (its ``session_id`` is
            this one's).
        camera_connected: whether the camera gives frames now.

        Must be built on the running loop (the session's owner task starts at once).

        Raises:
            ValueError: ``start_line`` is not a line of the rhyme.
        """
        check_start_line(ctx.rhyme, start_line)
        self.session_id = ctx.session_id
        self.settings = ctx.settings
        self.rhyme = ctx.rhyme
        self._ctx = ctx
        self.language = ctx.language
        ctx.state.goto(start_line)
        ctx.state.start_line = start_line
        if resume is not None:
            ctx.state.resumed_from = resume.session_id
            ctx.state.trial_count = resume.trial_count  # its trials go on being numbered
            ctx.state.correct_before = resume.correct_lines
            ctx.timer.played_s, ctx.timer.paused_s = resume.played_s, resume.paused_s
        ctx.state.camera_connected = camera_connected
        if not camera_connected:  # missing since before this session: for how long, unknown
            ctx.state.lost_at["camera"] = -math.inf
        self._feeds_clearance = ctx.owns_clearance
        self._owner = SessionOwner(ctx, None if claim is None else lambda: claim(self))

    # ----- state -----

    @property
    def status(self) -> Status:
        """ready, running, paused or ended."""
        return self._ctx.state.status

    @property
    def phase(self) -> Phase:
        """Where in the script the session is."""
        return self._ctx.state.phase

    @property
    def line_index(self) -> int:
        """The current line (0-based)."""
        return self._ctx.state.line_index

    @property
    def start_line(self) -> int:
        """The line the session began at (0 unless it resumes an interrupted one)."""
        return self._ctx.state.start_line

    @property
    def resumed_from(self) -> str | None:
        """The interrupted session this one goes on with (its own id), if any."""
        return self._ctx.state.resumed_from

    @property
    def prompt_level(self) -> int:
        """The current prompt rung (0 independent)."""
        return self._ctx.state.rung

    @property
    def robot_connected(self) -> bool:
        """Whether the session believes the robot is connected."""
        return self._ctx.state.robot_connected

    @property
    def camera_connected(self) -> bool:
        """Whether the session believes the camera is connected."""
        return self._ctx.state.camera_connected

    def snapshot(self) -> Snapshot:
        """The ``state`` snapshot: everything the pages show about this session."""
        return self._ctx.snapshot()

    def clear_alert(self, kind: str) -> None:
        """Drop the current alert if it is of ``kind`` (what it said is no longer true), and
        tell the pages."""
        if self._ctx.state.alert is not None and self._ctx.state.alert["kind"] == kind:
            self._ctx.clear_alert(kind)
            self._ctx.publish_state()

    def _publish_state(self) -> None:
        # The manager announces a new session with it.
        self._ctx.publish_state()

    # ----- therapist commands -----

    async def _ask(self, verb: Verb, stamp: int | None = None, **args: object) -> object:
        """Hand a command to the owner, stamped with the stop's generation when it came
        (``stamp``, or now): one from before the latest stop or release is refused."""
        if stamp is None:
            stamp = self._ctx.robot.stop_generation
        return await self._owner.ask(Command(verb, dict(args), stamp))

    async def start(self, *, stamp: int | None = None) -> None:
        """Start playing (it waits, paused, while the camera or robot is missing).

        Args:
            stamp: the stop's generation when the command came (default: now); every
                command but pause takes one: sent before the latest emergency stop or
                release, it is refused.

        Raises:
            InvalidAction: already started, another session holds the robot, the
                emergency stop is latched, or it was sent before the latest stop or release.
        """
        await self._ask("start", stamp)

    async def pause(self) -> None:
        """Pause at once: the robot stops talking and moving, then rests; the current rung
        restarts on resume.

        Raises:
            InvalidAction: the session is not running.
        """
        await self._ask("pause")

    async def resume(self, *, stamp: int | None = None) -> None:
        """Resume after a pause: the current line's current rung plays again.

        Raises:
            InvalidAction: not paused, the camera or robot is still missing, or the
                emergency stop is latched (release it first).
        """
        await self._ask("resume", stamp)

    async def repeat_line(self, *, stamp: int | None = None) -> None:
        """Play the current line again from its first demonstration (rung 0).

        Raises:
            InvalidAction: the session is not running or paused, or every line is played.
        """
        await self._ask("repeat", stamp)

    async def skip_line(self, *, stamp: int | None = None) -> None:
        """Record the current line as skipped (unless already recorded) and go to the next
        one at once; answers once the trial is stored.

        While paused, the session moves to the next line at once (still paused) and plays
        it on resume; on the last line it stays there and resuming plays the outro.

        Raises:
            InvalidAction: not running or paused, every line is played (the outro), or the
                last line is recorded already while paused.
        """
        await self._ask("skip", stamp)
        await self._ctx.records_saved()

    async def previous_line(self, *, stamp: int | None = None) -> None:
        """Go back one line (the current trial, if unfinished, is dropped).

        Raises:
            InvalidAction: not running or paused, or already on the first line.
        """
        await self._ask("previous", stamp)

    async def override(
        self,
        outcome: str,
        by: str,
        *,
        trial: int | None = None,
        reason: str | None = None,
        stamp: int | None = None,
    ) -> TrialRecord:
        """Set the verdict of the trial numbered ``trial`` (from 0): the trial in progress
        ends with it; a recorded one has its verdict changed, the game left as it is.

        Args:
            outcome: one of the record outcomes.
            by: who overrides (the therapist's name or role).
            trial: the trial the therapist chose; None: the one in progress, else the last
                recorded (a script racing the game may hit the next one: name it).
            reason: why, in the therapist's words (kept with the change).

        Returns:
            The record as stored (the call answers once it is).

        Raises:
            InvalidAction: unknown outcome, no such trial, or ending the trial in progress
                while the emergency stop is latched.
        """
        record = await self._ask(
            "override", stamp, outcome=outcome, by=by, trial=trial, reason=reason
        )
        assert isinstance(record, TrialRecord)
        await self._ctx.records_saved()
        return record

    async def undo_override(self, trial: int, by: str, *, stamp: int | None = None) -> TrialRecord:
        """Undo the last change of a trial's verdict (the undo is kept as a change too; a
        verdict that ended the trial in progress leaves it ``skipped``).

        Raises:
            InvalidAction: no such trial, or its verdict was never changed.
        """
        record = await self._ask("undo_override", stamp, trial=trial, by=by)
        assert isinstance(record, TrialRecord)
        await self._ctx.records_saved()
        return record

    async def stop(self, *, force: bool = False, stamp: int | None = None) -> None:
        """End the session (an unfinished trial is not recorded); the robot rests.

        Args:
            force: end it even while the emergency stop is latched (the server shutting
                down; a therapist's stop is refused then, like every control but Release).

        Raises:
            InvalidAction: it has already ended, or the stop is latched (unless ``force``).
        """
        await self._ask("stop", stamp, force=force)

    async def robot_settled(self) -> None:
        """Wait (a few seconds at most) until the robot has done the cut and the rest this
        session's last stop or pause asked for (before another session uses the robot)."""
        await self._owner.robot_settled()

    async def emergency_stop(self, reason: str = PRESSED) -> StopReport:
        """Latch the robot's emergency stop and pause the session until it is released.

        The robot worker latches at once, on this line (no await before it), and halts the
        robot on the stop's own thread while the session pauses; never refused. An
        unconfirmed stop raises the ``robot_unreachable`` alert.

        Returns:
            Whether the robot acknowledged the stop.
        """
        stopping = asyncio.wrap_future(self._ctx.robot.stop_now(reason))
        await self._ask("emergency_stop")
        report = await stopping
        if not report.acknowledged:
            await self._ask("unconfirmed_stop", message=report.message)
        return report

    async def released(self) -> None:
        """The robot's stop was released: a session it paused stays paused for the
        therapist (see :meth:`server.game.manager.SessionManager.release_stop`)."""
        await self._ask("release")

    async def close(self) -> None:
        """Let the owner's task go (the server is stopping; call after :meth:`stop`)."""
        await self._owner.close()

    # ----- the outside world -----

    def set_camera_connected(self, connected: bool) -> None:
        """The camera was lost (the game pauses and says so) or is back (it resumes)."""
        self._owner.post(DeviceChanged("camera", connected))

    def set_robot_connected(self, connected: bool) -> None:
        """The robot was lost (the game pauses and says so) or is back (it resumes)."""
        self._owner.post(DeviceChanged("robot", connected))

    def observe(self, obs: PoseObservation) -> None:
        """One observation from the camera pipeline (on the loop; never blocks)."""
        if self._feeds_clearance:
            now = self._ctx.clock.now()
            self._ctx.guided.clearance.observed(now, obs.person_visible, obs.people, obs.child_id)
        if self._ctx.state.status != "running":
            return
        self._owner.post(
            Observed(
                self._ctx.clock.now(),
                obs.person_visible,
                obs.scores,
                obs.skeleton,
                obs.image_size,
            )
        )
