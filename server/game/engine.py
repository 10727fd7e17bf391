"""One game session: an asyncio state machine playing a rhyme line by line with one child.

Flow: intro (greets the child by name), then per line: demonstrate (the line's audio or
speech, the gesture, the picture on the tablet), a response window, and on failure the
bounded prompt ladder (server/game/prompts.py); praise on success; one trial record per line.

Control: a runner task plays the script from the current position (line, rung). Every
therapist command that changes the position (pause, repeat, skip, previous, override, stop)
cancels the runner, moves the position, and starts a new runner when the session runs, so a
command takes effect at once whatever the robot is doing. Observations arrive through
:meth:`GameSession.observe` on the loop and never block.
"""

from __future__ import annotations

import asyncio
import logging
import random
import time
from collections.abc import Awaitable, Callable
from contextlib import suppress
from dataclasses import dataclass
from datetime import datetime
from typing import Any, Literal

from server.game.attention import AttentionEvent, AttentionWatch, TrialClock
from server.game.clock import Clock, LoopClock
from server.game.events import PoseObservation, Publish, alert_payload
from server.game.judge import ResponseJudge, Verdict
from server.game.praise import Praise, PraiseGiver
from server.game.prompts import PromptStep, ladder_step, phrase
from server.game.records import OUTCOMES, Outcome, TrialRecord, TrialStore
from server.game.settings import InvalidAction, SessionSettings
from server.rhymes import Line, Rhyme, RhymeLibrary
from server.robot.worker import RobotCallError, RobotWorker

__all__ = ["GameSession", "InvalidAction", "SessionSettings", "Status", "Phase"]

logger = logging.getLogger(__name__)

Status = Literal["ready", "running", "paused", "ended"]
Phase = Literal[
    "idle", "intro", "demonstrate", "respond", "prompt", "praise", "between", "paused", "ended"
]
# Reasons a session is paused; the device ones clear by themselves when the device is back.
DEVICE_REASONS = frozenset({"camera", "robot"})
TICK_S = 0.1  # how often the response window checks its clock and the child's absence
MODEL_HOLD_S = 0.6  # the robot holds the final pose this long before going back to rest


@dataclass
class _Trial:
    index: int
    started_at: datetime
    best_confidence: float | None = None
    failure: Literal["incorrect", "no_response"] = "no_response"
    response_pose: str | None = None


class GameSession:
    """The state machine of one session (see the module docstring)."""

    def __init__(
        self,
        session_id: str,
        settings: SessionSettings,
        rhyme: Rhyme,
        robot: RobotWorker,
        trials: TrialStore,
        publish: Publish,
        clock: Clock | None = None,
        *,
        library: RhymeLibrary,
        claim: Callable[[GameSession], None] | None = None,
    ) -> None:
        """Args:
        session_id: unique id.
        settings: per-child settings.
        rhyme: the rhyme to play (from ``library``).
        robot: the robot worker (shared by every session; one plays at a time).
        trials: where trial records go.
        publish: where events go (``state``, ``trial``, ``praise``, ``alert``).
        clock: the time source (the running loop's by default).
        library: poses, gestures and pictures of the rhyme.
        claim: called by :meth:`start`; raises InvalidAction when another session plays.
        """
        self.session_id = session_id
        self.settings = settings
        self.rhyme = rhyme
        self.language = settings.language or rhyme.language
        self._robot = robot
        self._trials = trials
        self._publish = publish
        self._clock = clock or LoopClock()
        self._library = library
        self._claim = claim
        self._praiser = PraiseGiver(random.Random(settings.seed))
        self._attention = AttentionWatch(absence_pause_s=settings.absence_pause_s)
        self._trial_clock = TrialClock()
        self._lock = asyncio.Lock()
        self._wake = asyncio.Event()
        self._task: asyncio.Task[None] | None = None
        self._background: set[asyncio.Task[None]] = set()

        self._status: Status = "ready"
        self._phase: Phase = "idle"
        self._reasons: set[str] = set()
        self._line_index = 0
        self._rung = 0
        self._line_done = False
        self._intro_done = False
        self._trial: _Trial | None = None
        self._trial_count = 0
        self._pending_praise: Praise | None = None
        self._judge: ResponseJudge | None = None
        self._verdict: Verdict | None = None
        self._recall_due = False
        self._highlight = False
        self._alert: dict[str, Any] | None = None
        self.robot_connected = robot.is_connected
        self.camera_connected = True

    # ----- state -----

    @property
    def status(self) -> Status:
        """ready, running, paused or ended."""
        return self._status

    @property
    def phase(self) -> Phase:
        """Where in the script the session is."""
        return self._phase

    @property
    def line_index(self) -> int:
        """The current line (0-based)."""
        return self._line_index

    @property
    def prompt_level(self) -> int:
        """The current prompt rung (0 independent)."""
        return self._rung

    def _current_line(self) -> Line | None:
        if 0 <= self._line_index < len(self.rhyme.lines):
            return self.rhyme.lines[self._line_index]
        return None

    def _deadline(self) -> float | None:
        if self._phase != "respond" or not self._trial_clock.running:
            return None
        now = self._clock.now()
        remaining = self.settings.response_window_s - self._trial_clock.elapsed(now)
        return round(time.time() + max(0.0, remaining), 3)

    def snapshot(self) -> dict[str, Any]:
        """The ``state`` payload: everything the pages show about this session."""
        line = self._current_line()
        line_payload = None
        if line is not None:
            pose = self._library.poses[line.pose]
            line_payload = {
                "words": line.words,
                "pose_id": line.pose,
                "label": pose.label(self.language),
                "kind": pose.kind,
                "picture_url": self._library.picture_url(self.rhyme, line),
            }
        return {
            "session_id": self.session_id,
            "status": self._status,
            "rhyme_id": self.rhyme.id,
            "rhyme_title": self.rhyme.title,
            "language": self.language,
            "child_name": self.settings.child_name,
            "line_index": self._line_index,
            "line_count": len(self.rhyme.lines),
            "line": line_payload,
            "phase": self._phase,
            "prompt_level": self._rung,
            "prompt_rungs": self.settings.prompt_rungs,
            "deadline": self._deadline(),
            "response_window_s": self.settings.response_window_s,
            "highlight": self._highlight,
            "robot_connected": self.robot_connected,
            "camera_connected": self.camera_connected,
            "paused_reasons": sorted(self._reasons),
            "alert": self._alert,
            "trial_count": self._trial_count,
        }

    def _publish_state(self) -> None:
        self._publish("state", self.snapshot())

    def _set_alert(self, kind: str, message: str) -> None:
        self._alert = alert_payload(kind, message)
        logger.info("session %s alert %s: %s", self.session_id, kind, message)
        self._publish("alert", self._alert)
        self._publish_state()

    def _clear_alert(self, *kinds: str) -> None:
        if self._alert is not None and (not kinds or self._alert["kind"] in kinds):
            self._alert = None

    # ----- runner control -----

    def _start_runner(self) -> None:
        self._task = asyncio.create_task(self._run(), name=f"session-{self.session_id}")
        self._task.add_done_callback(self._runner_done)

    def _runner_done(self, task: asyncio.Task[None]) -> None:
        if task.cancelled() or task.exception() is None:
            return
        logger.error("session %s runner failed", self.session_id, exc_info=task.exception())
        self._status, self._phase = "paused", "paused"
        self._reasons.add("error")
        self._set_alert("error", f"The game stopped on an internal error: {task.exception()}")

    async def _stop_runner(self) -> None:
        task, self._task = self._task, None
        self._judge, self._verdict = None, None
        if task is not None and not task.done():
            task.cancel()
            with suppress(asyncio.CancelledError):
                await task

    def _spawn(self, coro: Awaitable[None]) -> None:
        async def wrap() -> None:
            await coro

        task = asyncio.create_task(wrap())
        self._background.add(task)
        task.add_done_callback(self._background.discard)

    def _require(self, *statuses: Status, verb: str) -> None:
        if self._status not in statuses:
            raise InvalidAction(f"cannot {verb}: the session is {self._status}")

    async def _enter_pause(self, reason: str) -> None:
        await self._stop_runner()
        self._reasons.add(reason)
        self._status, self._phase = "paused", "paused"
        self._highlight = False
        self._trial_clock.pause(self._clock.now())
        if self.robot_connected:
            await self._robot_call(self._robot.stop_audio)
            await self._robot_call(self._robot.rest)
        self._publish_state()

    def _leave_pause(self) -> None:
        self._status = "running"
        self._attention.reset()
        self._start_runner()
        self._publish_state()

    # ----- therapist commands -----

    async def start(self) -> None:
        """Start playing.

        Raises:
            InvalidAction: already started, or another session holds the robot.
        """
        async with self._lock:
            self._require("ready", verb="start")
            if self._claim is not None:
                self._claim(self)
            self._status = "running"
            pending = [r for r in DEVICE_REASONS if not self._connected(r)]
            if pending:
                self._reasons.update(pending)
                self._status, self._phase = "paused", "paused"
                self._publish_state()
                return
            self._start_runner()
            self._publish_state()

    def _connected(self, device: str) -> bool:
        return self.camera_connected if device == "camera" else self.robot_connected

    async def pause(self) -> None:
        """Pause (the robot stops talking and rests; the current rung restarts on resume).

        Raises:
            InvalidAction: the session is not running.
        """
        async with self._lock:
            self._require("running", verb="pause")
            await self._enter_pause("therapist")

    async def resume(self) -> None:
        """Resume after a pause: the current line's current rung plays again.

        Raises:
            InvalidAction: not paused, or the camera or robot is still missing.
        """
        async with self._lock:
            self._require("paused", verb="resume")
            missing = sorted(self._reasons & DEVICE_REASONS)
            if missing:
                raise InvalidAction(
                    f"cannot resume: the {' and '.join(missing)} is disconnected; the game "
                    "resumes by itself when it is back"
                )
            self._reasons.clear()
            self._clear_alert()
            self._leave_pause()

    async def _navigate(self, verb: str, move: Callable[[], None]) -> None:
        async with self._lock:
            self._require("running", "paused", verb=verb)
            move()
            await self._stop_runner()
            self._intro_done = True
            self._highlight = False
            self._clear_alert("prompt_request")
            if self._status == "running":
                self._start_runner()
            self._publish_state()

    def _goto(self, index: int) -> None:
        self._line_index, self._rung, self._line_done = index, 0, False
        self._trial, self._pending_praise = None, None

    async def repeat_line(self) -> None:
        """Play the current line again from its first demonstration (rung 0).

        Raises:
            InvalidAction: the session is not running or paused.
        """
        await self._navigate("repeat the line", lambda: self._goto(self._line_index))

    async def skip_line(self) -> None:
        """Record the current line as skipped (unless already recorded) and go on.

        Raises:
            InvalidAction: the session is not running or paused.
        """

        def move() -> None:
            if not self._line_done:
                self._record("skipped", latency_s=None, confidence=None)
            self._pending_praise = None

        await self._navigate("skip the line", move)

    async def previous_line(self) -> None:
        """Go back one line (the current trial, if unfinished, is dropped).

        Raises:
            InvalidAction: not running or paused, or already on the first line.
        """
        if self._line_index == 0 and self._status in ("running", "paused"):
            raise InvalidAction("cannot go back: this is the first line")
        await self._navigate("go back a line", lambda: self._goto(self._line_index - 1))

    async def override(self, outcome: str, by: str) -> TrialRecord:
        """Set the verdict of the current trial (ending it now) or else of the last one.

        Args:
            outcome: one of the record outcomes.
            by: who overrides (the therapist's name or role).

        Returns:
            The record as stored.

        Raises:
            InvalidAction: unknown outcome, or no trial to override yet.
        """
        if outcome not in OUTCOMES:
            raise InvalidAction(f"unknown outcome {outcome!r}: choose one of {', '.join(OUTCOMES)}")
        verdict: Outcome = outcome
        async with self._lock:
            in_progress = self._trial is not None and not self._line_done
            if in_progress and self._status in ("running", "paused"):
                await self._stop_runner()
                record = self._record(verdict, None, None, by=by, override_from="pending")
                if verdict in ("independent_correct", "prompted_correct"):
                    strong = verdict == "independent_correct"
                    self._pending_praise = self._praiser.praise(
                        self.settings.child_name, self.language, strong=strong
                    )
                if self._status == "running":
                    self._start_runner()
                self._publish_state()
                return record
            records = self._trials.list(self.session_id)
            if not records:
                raise InvalidAction("there is no trial to override yet")
            last = records[-1]
            record = last.model_copy(
                update={"outcome": verdict, "overridden_by": by, "override_from": last.outcome}
            )
            self._trials.replace(record)
            self._publish("trial", record.model_dump(mode="json"))
            return record

    async def stop(self) -> None:
        """End the session (an unfinished trial is not recorded).

        Raises:
            InvalidAction: it has already ended.
        """
        async with self._lock:
            self._require("ready", "running", "paused", verb="stop")
            await self._stop_runner()
            self._end()
            if self.robot_connected:
                await self._robot_call(self._robot.stop_audio)
                await self._robot_call(self._robot.rest)

    def _end(self) -> None:
        self._status, self._phase, self._highlight = "ended", "ended", False
        self._clear_alert("prompt_request")
        self._publish_state()

    async def emergency_stop(self) -> None:
        """Halt all robot motion and sound now; a playing session pauses. Never refused."""
        self._robot.emergency_stop()
        async with self._lock:
            if self._status == "running":
                await self._stop_runner()
                self._reasons.add("emergency")
                self._status, self._phase = "paused", "paused"
                self._highlight = False
            self._set_alert(
                "emergency_stop",
                "Emergency stop: the robot has stopped. Resume to go on, or stop the session.",
            )

    # ----- devices -----

    def set_camera_connected(self, connected: bool) -> None:
        """The camera was lost (the game pauses and says so) or is back (it resumes)."""
        self._device_changed("camera", connected)

    def set_robot_connected(self, connected: bool) -> None:
        """The robot was lost (the game pauses and says so) or is back (it resumes)."""
        self._device_changed("robot", connected)

    def _device_changed(self, device: str, connected: bool) -> None:
        if self._connected(device) == connected:
            return
        if device == "camera":
            self.camera_connected = connected
        else:
            self.robot_connected = connected
        if self._status in ("ready", "ended"):
            self._publish_state()
            return
        if not connected:
            self._set_alert(
                f"{device}_lost", f"The {device} is lost: the game is paused until it is back."
            )
            if self._status == "running":
                self._spawn(self._device_pause(device))
            elif self._status == "paused":
                self._reasons.add(device)
        else:
            self._clear_alert(f"{device}_lost")
            self._publish("alert", alert_payload(f"{device}_back", f"The {device} is back."))
            self._spawn(self._device_resume(device))
        self._publish_state()

    async def _device_pause(self, device: str) -> None:
        async with self._lock:
            if self._status == "running" and not self._connected(device):
                await self._enter_pause(device)

    async def _device_resume(self, device: str) -> None:
        async with self._lock:
            self._reasons.discard(device)
            if self._status == "paused" and not self._reasons:
                self._leave_pause()
            else:
                self._publish_state()

    # ----- observations -----

    def observe(self, obs: PoseObservation) -> None:
        """One observation from the camera pipeline (on the loop; never blocks)."""
        if self._status != "running":
            return
        now = self._clock.now()
        for event in self._attention.update(now, obs.person_visible):
            self._on_attention(event, now)
        judge = self._judge
        if judge is not None and self._verdict is None:
            verdict = judge.update(now, obs.scores if obs.person_visible else None)
            if verdict is not None:
                self._verdict = verdict
                self._wake.set()

    def _on_attention(self, event: AttentionEvent, now: float) -> None:
        if event == "long_absence":
            self._spawn(self._absence_pause())
            return
        if self._phase != "respond":
            return
        if event == "away":
            self._trial_clock.pause(now)
            self._publish_state()
        elif event == "back":
            self._trial_clock.resume(now)
            self._publish_state()
        elif event == "recall":
            self._recall_due = True
            self._wake.set()

    async def _absence_pause(self) -> None:
        async with self._lock:
            if self._status != "running":
                return
            await self._enter_pause("absence")
            seconds = round(self.settings.absence_pause_s)
            self._set_alert(
                "absence",
                f"{self.settings.child_name} has been out of view for over {seconds} s: the "
                "session is paused. Resume when they are back.",
            )

    # ----- the script -----

    async def _robot_call(self, fn: Callable[..., Awaitable[None]], *args: Any) -> bool:
        try:
            await fn(*args)
        except RobotCallError as exc:
            self._set_alert("robot_error", f"The robot could not do that: {exc}")
            return False
        return True

    async def _say(self, text: str, language: str | None = None) -> None:
        await self._robot_call(self._robot.speak, text, language or self.language)

    def _fill(self, template: str) -> str:
        return template.replace("{name}", self.settings.child_name)

    async def _run(self) -> None:
        if not self._intro_done:
            self._phase = "intro"
            self._publish_state()
            await self._say(self._fill(self.rhyme.intro or phrase("intro", self.language)))
            self._intro_done = True
        while self._line_index < len(self.rhyme.lines):
            if self._line_done:
                await self._after_line()
            else:
                await self._play_line()
        self._phase = "ended"
        self._publish_state()
        await self._say(self._fill(self.rhyme.outro or phrase("outro", self.language)))
        await self._robot_call(self._robot.rest)
        self._task = None
        self._end()

    async def _play_line(self) -> None:
        line = self.rhyme.lines[self._line_index]
        if self._trial is None:
            self._trial = _Trial(self._trial_count, self._clock.wall())
        while True:
            step = ladder_step(self._rung)
            await self._present(step, line)
            verdict = await self._respond(line)
            trial = self._trial
            if verdict is not None and verdict.kind == "correct":
                independent = self._rung == 0
                latency = round(max(0.0, self._trial_clock.elapsed(verdict.onset_t)), 3)
                self._record(
                    "independent_correct" if independent else "prompted_correct",
                    latency,
                    verdict.confidence,
                    response_pose=verdict.label,
                )
                name = self.settings.child_name
                self._pending_praise = self._praiser.praise(name, self.language, strong=independent)
                return
            if verdict is not None:
                trial.failure, trial.response_pose = "incorrect", verdict.label
            else:
                trial.failure, trial.response_pose = "no_response", None
            if self._rung >= self.settings.prompt_rungs:
                self._record(trial.failure, None, trial.best_confidence)
                return
            self._rung += 1

    async def _present(self, step: PromptStep, line: Line) -> None:
        pose = self._library.poses[line.pose]
        self._highlight = step.highlight
        self._phase = "demonstrate" if step.rung == 0 else "prompt"
        if step.ask_therapist:
            name = self.settings.child_name
            self._set_alert(
                "prompt_request",
                f"Please help {name} with '{pose.label(self.language)}': show it, or guide "
                "their arms gently.",
            )
        else:
            self._publish_state()
        if step.say_before:
            await self._say(phrase(step.say_before, self.language, name=self.settings.child_name))
        if step.demonstrate:
            await self._demonstrate(line, step.speed)
        label = pose.label(self.language)
        await self._say(
            phrase(step.say_after, self.language, name=self.settings.child_name, label=label)
        )

    async def _demonstrate(self, line: Line, speed: float) -> None:
        gesture = self._library.gesture_for(line)
        started = self._clock.now()
        await self._robot_call(self._robot.perform_gesture, gesture, speed)
        audio = self._library.audio_for(self.rhyme, line)
        if audio is not None:
            await self._robot_call(self._robot.play_audio, *audio)
        else:
            await self._say(line.words, self.rhyme.language)
        remaining = gesture.duration_s / speed + MODEL_HOLD_S - (self._clock.now() - started)
        if remaining > 0:
            await self._clock.sleep(remaining)
        await self._robot_call(self._robot.rest)

    async def _respond(self, line: Line) -> Verdict | None:
        pose = self._library.poses[line.pose]
        self._verdict, self._recall_due = None, False
        self._judge = ResponseJudge(
            line.pose,
            hold_s=self.settings.hold_s,
            threshold=self.settings.confidence_threshold,
            mirror_ok=pose.mirror_ok,
        )
        self._phase = "respond"
        self._trial_clock.start(self._clock.now(), running=not self._attention.away)
        self._recall_due = self._attention.away  # they left during the demonstration
        self._publish_state()
        try:
            while True:
                if self._verdict is not None:
                    return self._verdict
                now = self._clock.now()
                for event in self._attention.update(now, None):
                    self._on_attention(event, now)
                if self._recall_due:
                    self._recall_due = False
                    await self._say(phrase("recall", self.language, name=self.settings.child_name))
                    continue
                remaining = self.settings.response_window_s - self._trial_clock.elapsed(now)
                if remaining <= 1e-3:
                    return None
                self._wake.clear()
                timeout = min(remaining, TICK_S) if self._trial_clock.running else TICK_S
                with suppress(TimeoutError):
                    await asyncio.wait_for(self._wake.wait(), timeout)
        finally:
            judge, self._judge = self._judge, None
            if judge is not None and self._trial is not None:
                best = self._trial.best_confidence
                seen = judge.best_target_confidence
                if seen is not None:
                    self._trial.best_confidence = seen if best is None else max(best, seen)

    async def _after_line(self) -> None:
        praise, self._pending_praise = self._pending_praise, None
        self._highlight = False
        if praise is not None:
            self._phase = "praise"
            self._publish("praise", praise.to_payload())
            self._publish_state()
            await self._say(praise.text)
        elif self._trials.list(self.session_id)[-1:] and self._last_outcome() != "skipped":
            self._phase = "between"
            self._publish_state()
            await self._say(phrase("move_on", self.language, name=self.settings.child_name))
        self._phase = "between"
        self._publish_state()
        await self._clock.sleep(self.settings.between_lines_s)
        self._goto(self._line_index + 1)

    def _last_outcome(self) -> str | None:
        records = self._trials.list(self.session_id)
        return records[-1].outcome if records else None

    def _record(
        self,
        outcome: Outcome,
        latency_s: float | None,
        confidence: float | None,
        *,
        by: str | None = None,
        override_from: str | None = None,
        response_pose: str | None = None,
    ) -> TrialRecord:
        trial = self._trial or _Trial(self._trial_count, self._clock.wall())
        record = TrialRecord(
            session_id=self.session_id,
            index=trial.index,
            line_index=self._line_index,
            pose_id=self.rhyme.lines[self._line_index].pose,
            prompt_level=self._rung,
            outcome=outcome,
            latency_s=latency_s,
            confidence=None if confidence is None else round(confidence, 3),
            overridden_by=by,
            override_from=override_from,
            response_pose=response_pose or trial.response_pose,
            started_at=trial.started_at,
            ended_at=self._clock.wall(),
        )
        self._trials.add(record)
        self._trial_count = trial.index + 1
        self._trial, self._line_done = None, True
        self._clear_alert("prompt_request")
        self._publish("trial", record.model_dump(mode="json"))
        self._publish_state()
        return record
