"""What every part of a session shares: its collaborators, its state and how it speaks out.

The session's owner (server/game/session/owner.py), its script and its handlers hold the one
:class:`SessionContext` of their session; it publishes the ``state``, ``alert`` and ``trial``
topics and records trials. Only the owner's handlers and its current script task change what
it holds (the owner's docstring states the rule).

Trials are kept here, in memory, in the order they were recorded: the engine decides from
these (the last outcome, the trial an override changes) and never reads the database back on
the loop. Each record is also written through the manager's :class:`StoreWriter`, off the
loop and in order, and the ``trial`` topic announces it only once it is committed: a page
never shows a trial that a crash at that moment would lose. A write that fails is logged and
raised as an alert; the game goes on.
"""

from __future__ import annotations

import asyncio
import functools
import logging
import random
import time
from collections.abc import Callable

from server.events import Publish, alert_payload
from server.game.prompting.attention import AttentionWatch, TrialClock
from server.game.prompting.guided import Clearance, Guided
from server.game.prompting.praise import Praise, PraiseGiver
from server.game.session.clock import Clock
from server.game.session.ending import Ending, correct_lines, ending_of
from server.game.session.getters import RECALL_EVERY_S, GetterLadder
from server.game.session.settings import SessionSettings
from server.game.session.state import SessionState, TrialDraft, build_snapshot
from server.game.session.timer import SessionTimer
from server.game.trials.records import Outcome, TrialRecord, TrialStore, VerdictChange
from server.game.trials.writer import StoreWriter
from server.i18n.catalogue import N_
from server.library.loading import RhymeLibrary
from server.library.rhymes import Rhyme
from server.robot.worker import RobotWorker
from server.snapshot import Snapshot

logger = logging.getLogger(__name__)


class SessionContext:
    """One session's identity, collaborators and state, with the helpers its parts share."""

    def __init__(
        self,
        session_id: str,
        settings: SessionSettings,
        rhyme: Rhyme,
        *,
        robot: RobotWorker,
        trials: TrialStore,
        publish: Publish,
        clock: Clock,
        library: RhymeLibrary,
        writer: StoreWriter | None = None,
        clearance: Clearance | None = None,
        on_snapshot: Callable[[Snapshot], None] | None = None,
    ) -> None:
        """Args:
        session_id: unique id.
        settings: per-child settings.
        rhyme: the rhyme to play (from ``library``).
        robot: the robot worker.
        trials: where trial records go.
        publish: where events go.
        clock: the time source.
        library: poses, gestures and pictures of the rhyme.
        writer: the thread that makes the store's calls (the manager's; one of its own
            by default).
        clearance: whether the camera shows the child clear of everybody else (the
            manager's, fed every observation; server/game/prompting/guided.py). Without
            one, the session has its own, which :meth:`GameSession.observe
            <server.game.session.engine.GameSession.observe>` feeds.
        on_snapshot: called with each ``state`` snapshot just after it is published.
        """
        self.session_id = session_id
        self.settings = settings
        self.rhyme = rhyme
        self.language = settings.language or rhyme.language
        self.robot = robot
        self.trials = trials
        self.writer = writer or StoreWriter()
        self.records: list[TrialRecord] = []  # this session's trials, as last recorded
        self._last_write: asyncio.Future[None] | None = None
        self.publish = publish
        self.on_snapshot = on_snapshot
        self.clock = clock
        self.library = library
        self.praiser = PraiseGiver(random.Random(settings.seed))
        self.attention = AttentionWatch(
            recall_every_s=RECALL_EVERY_S, absence_pause_s=settings.absence_pause_s
        )
        self.getters = GetterLadder()  # the attention-getters (server/game/session/getters.py)
        # When the robot moves nothing (server/game/prompting/guided.py).
        self.guided = Guided(clearance)
        self.owns_clearance = clearance is None
        self.trial_clock = TrialClock()
        # The open window's length: the session's, or a time delay's before a first prompt.
        self.window_s = settings.response_window_s
        self.state = SessionState(robot_connected=robot.is_connected)
        if settings.plan is not None:  # why each line of the session's script is played
            self.state.purposes = [step.purpose for step in settings.plan.steps]
        self.timer = SessionTimer()
        # How news reaches the owner from a callback (the owner sets it).
        self.alert_later: Callable[[str, str, dict[str, object]], None] = (
            lambda kind, message, values: self.set_alert(kind, message, **values)
        )

    # ----- what the pages see -----

    def deadline(self) -> float | None:
        """Epoch seconds when the open response window closes (None when none is counting)."""
        if self.state.phase != "respond" or not self.trial_clock.running:
            return None
        remaining = self.window_s - self.trial_clock.elapsed(self.clock.now())
        return round(time.time() + max(0.0, remaining), 3)

    def snapshot(self) -> Snapshot:
        """The ``state`` topic's snapshot."""
        return build_snapshot(
            session_id=self.session_id,
            settings=self.settings,
            rhyme=self.rhyme,
            language=self.language,
            library=self.library,
            state=self.state,
            deadline=self.deadline(),
            stop_latched=self.robot.stop_latched,
            stop_id=self.robot.stop_id,
            timer=self.timer.payload(self.clock.now()),
            outcomes=[r.outcome for r in self.records],
        )

    def publish_state(self) -> None:
        """Publish the ``state`` topic (every change of status is published: the timer
        counts from here)."""
        self.timer.note(self.state.status, self.clock.now())
        snapshot = self.snapshot()
        self.publish("state", snapshot.payload())
        if self.on_snapshot is not None:
            self.on_snapshot(snapshot)

    def set_alert(self, kind: str, message: str, /, **values: object) -> None:
        """Raise an alert on the dashboard (the ``alert`` topic, then the state): ``message``
        an English sentence marked for the catalogue, its ``{placeholders}`` from ``values``."""
        self.state.alert = alert_payload(kind, message, values)
        logger.info("session %s alert %s: %s", self.session_id, kind, self.state.alert["message"])
        self.publish("alert", self.state.alert)
        self.publish_state()

    def clear_alert(self, *kinds: str) -> None:
        """Drop the current alert if it is one of ``kinds`` (any alert when none given)."""
        alert = self.state.alert
        if alert is not None and (not kinds or alert["kind"] in kinds):
            self.state.alert = None

    def settle_ending(self) -> Ending:
        """How the session ends (decided once: at the outro, or when it is stopped)."""
        state = self.state
        if state.ending is None:
            last = len(self.rhyme.lines) - 1
            played_all = state.line_index > last or (state.line_index == last and state.line_done)
            state.ending = ending_of(
                played_all=played_all,
                correct=len(self.correct_lines()),
                line_count=len(self.rhyme.lines),
            )
        return state.ending

    def correct_lines(self) -> set[int]:
        """The lines done right, before a resume too."""
        return correct_lines(self.records) | self.state.correct_before

    def end(self) -> None:
        """Mark the session ended and say so."""
        state = self.state
        self.settle_ending()
        state.status, state.phase, state.highlight = "ended", "ended", False
        self.clear_alert("prompt_request")
        self.publish_state()

    # ----- the robot -----

    async def say(self, text: str, language: str | None = None) -> None:
        """The robot says ``text`` (in the session's language by default).

        Raises:
            RobotCallError: the robot could not (the owner pauses the session).
        """
        await self.robot.speak(text, language or self.language)

    # ----- trials -----

    def praise(self, *, strong: bool) -> Praise:
        """Praise for the child (``strong`` for an independent success)."""
        return self.praiser.praise(self.settings.child_name, self.language, strong=strong)

    def last_outcome(self) -> str | None:
        """The outcome of the session's last recorded trial, if any."""
        return self.records[-1].outcome if self.records else None

    def record(
        self,
        outcome: Outcome,
        latency_s: float | None,
        confidence: float | None,
        *,
        by: str | None = None,
        reason: str | None = None,
        response_pose: str | None = None,
    ) -> TrialRecord:
        """Record the current line's trial with ``outcome``; the line is then done.

        Args:
            outcome: the verdict.
            latency_s: seconds to a correct response, if one.
            confidence: the recogniser's confidence to store.
            by: the therapist whose verdict ends the trial, if one did (an override while
                the trial was in progress: kept as a change from "pending").
            reason: why, in their words.
            response_pose: the pose the child held (the draft's by default).

        Returns:
            The record, kept in :attr:`records` at once; it is published on the ``trial``
            topic once committed (see :meth:`records_saved`).
        """
        state = self.state
        trial = state.trial or TrialDraft(state.trial_count, self.clock.wall())
        record = TrialRecord(
            session_id=self.session_id,
            index=trial.index,
            line_index=state.line_index,
            pose_id=self.rhyme.lines[state.line_index].pose,
            prompt_level=state.rung,
            start_rung=trial.start_rung,
            delay_s=trial.delay_s,
            outcome=outcome,
            latency_s=latency_s,
            confidence=None if confidence is None else round(confidence, 3),
            overridden_by=by,
            override_from=None if by is None else "pending",
            response_pose=response_pose or trial.response_pose,
            # A cause explains a failure only; a success or a skip has none.
            cause=trial.cause if outcome in ("incorrect", "no_response") else None,
            # Kept as the data sheet writes it (3 decimals): every page reads the same value.
            similarity=None if trial.similarity is None else round(trial.similarity, 3),
            fix=trial.fix,
            attention=list(trial.attention),
            started_at=trial.started_at,
            ended_at=self.clock.wall(),
            changes=[]
            if by is None
            else [
                VerdictChange(
                    at=self.clock.wall(),
                    by=by,
                    from_outcome="pending",
                    to_outcome=outcome,
                    reason=reason,
                )
            ],
        )
        self.records.append(record)
        self._write(self.trials.add, record)
        state.trial_count = trial.index + 1
        state.trial, state.line_done = None, True
        self.clear_alert("prompt_request")
        self.publish_state()
        return record

    def recorded(self, index: int) -> TrialRecord | None:
        """The recorded trial numbered ``index`` (from 0), if there is one."""
        return next((r for r in self.records if r.index == index), None)

    def amend(self, record: TrialRecord) -> TrialRecord:
        """Keep a changed version of a recorded trial (an override, its undo, a correction).

        Returns:
            The record, kept at once and published once committed.

        Raises:
            KeyError: no trial with its number was recorded.
        """
        at = next((i for i, r in enumerate(self.records) if r.index == record.index), None)
        if at is None:
            raise KeyError(record.index)
        self.records[at] = record
        self._write(self.trials.replace, record)
        self.publish_state()  # the score changed
        return record

    async def records_saved(self) -> None:
        """Wait until every trial recorded so far is committed (or its write has failed).

        Being cancelled meanwhile does not stop the writes nor their ``trial`` events.
        """
        last = self._last_write
        if last is not None and not last.done():
            # asyncio.wait, not await: a cancelled waiter must not cancel the write's future.
            await asyncio.wait([last])

    def _write(self, call: Callable[[TrialRecord], None], record: TrialRecord) -> None:
        # One writer thread for every store call: this one runs after those queued before.
        try:
            future = self.writer.submit(call, record)
        except RuntimeError as exc:  # the server is shutting down
            kind, message, values = self._not_stored(record, exc)
            self.set_alert(kind, message, **values)
            return
        future.add_done_callback(functools.partial(self._written, record))
        self._last_write = future

    def _written(self, record: TrialRecord, future: asyncio.Future[None]) -> None:
        if future.cancelled():
            return
        exc = future.exception()
        if exc is None:
            self.publish("trial", record.model_dump(mode="json"))
        else:
            # A done-callback is not the owner: it hands the alert over (see owner.py).
            self.alert_later(*self._not_stored(record, exc))

    def _not_stored(
        self, record: TrialRecord, exc: BaseException
    ) -> tuple[str, str, dict[str, object]]:
        logger.error("session %s: trial %s not stored", self.session_id, record.index, exc_info=exc)
        return (
            "store_error",
            N_(
                "Trial {trial} (line {line}, {outcome}) could not be saved ({reason}). The game "
                "goes on; note this trial by hand."
            ),
            {
                "trial": record.index + 1,
                "line": record.line_index + 1,
                "outcome": record.outcome.replace("_", " "),
                "reason": _reason(exc),
            },
        )


def _reason(exc: BaseException) -> str:
    """A short why for the dashboard (a database error's text can hold a whole statement)."""
    first = (str(exc).strip().splitlines() or [""])[0]
    text = f"{type(exc).__name__}: {first}" if first else type(exc).__name__
    return text if len(text) <= 160 else text[:157] + "..."
