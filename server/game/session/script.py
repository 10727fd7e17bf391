"""The script a session plays: intro, then per line demonstrate, respond, prompt and praise.

:meth:`LineScript.play` runs from the session's current position (line, rung) to the outro,
as the owner's script task (server/game/session/owner.py, whose docstring states the rule it keeps):
the owner cancels it whenever a command moves the position and plays it again from there.
Each line climbs the bounded prompt ladder (server/game/prompting/prompts.py) until a correct response
or the last rung, and leaves one trial record. While a response window is open, the owner
feeds observations to :meth:`LineScript.judge`, and the child's attention stops the clock or
makes the robot call them back. A robot call that fails ends the script with its
RobotCallError: the owner pauses the session.

A failed window's likely cause (server/game/prompting/causes.py) shapes the next rung
(:func:`server.game.prompting.prompts.coached`): a child facing away is called back and shown the
same rung once more (once per rung, so the ladder stays bounded); an attempt gets the fix
for the part furthest off and a slow demonstration; a still child, encouragement. While a
window is open, how close the child is comes to the dashboard in the ``state`` payload
(``likeness``, server/game/prompting/likeness.py).
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Callable
from contextlib import suppress
from dataclasses import replace

from server.game.prompting.causes import Finding, WindowAnalysis
from server.game.prompting.judge import ResponseJudge, Verdict
from server.game.prompting.likeness import LikenessFeed, likeness_payload
from server.game.prompting.prompts import PromptStep, coached, ladder_step, phrase
from server.game.session.context import SessionContext
from server.game.session.ending import farewell
from server.game.session.getters import TURN_SPEED_RAD_S, attract
from server.game.session.inbox import Message, Tick
from server.game.session.plan import pacing
from server.game.session.state import TrialDraft
from server.i18n.catalogue import N_
from server.library.rhymes import Line
from server.vision.recognition.classifier import PoseScores
from server.vision.recognition.similarity import Likeness
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)

TICK_S = 0.1  # how often the response window checks its clock and the child's absence
REST_S = 10.0  # a break without an easy gesture to play: this long, then on with the plan
MODEL_HOLD_S = 0.6  # the robot holds the final pose this long before going back to rest


class LineScript:
    """Plays the rhyme from the session's position; judges the child's responses."""

    def __init__(self, ctx: SessionContext, *, post: Callable[[Message], None]) -> None:
        """Args:
        ctx: the session's collaborators and state.
        post: hands news to the session's owner (the response window's clock ticks).
        """
        self._ctx = ctx
        self._post = post
        self._wake = asyncio.Event()
        self._judge: ResponseJudge | None = None
        self._verdict: Verdict | None = None
        self._recall_due = False
        self.last_skeleton: Skeleton | None = None
        self._analysis: WindowAnalysis | None = None
        self._feed = LikenessFeed()

    # ----- what the owner tells it -----

    def forget_window(self) -> None:
        """Forget the open response window (the script task is being cancelled), keeping the
        best score the target pose reached in it for the trial's record."""
        self._keep_best_confidence()
        self._verdict = None
        self._analysis = None
        self._ctx.state.likeness = None

    def judge(
        self, now: float, scores: PoseScores | None, skeleton: Skeleton | None = None
    ) -> None:
        """One observation while the session runs (``scores`` None: nobody in view).

        ``skeleton`` is the child's, when in view: kept as :attr:`last_skeleton`.
        """
        self.last_skeleton = skeleton
        judge = self._judge
        if judge is not None and self._verdict is None:
            analysis = self._analysis
            if analysis is not None:
                analysis.update(now, scores, skeleton)
                self._show_likeness(now, analysis)
            verdict = judge.update(now, scores)
            if verdict is not None:
                self._verdict = verdict
                self._wake.set()

    def _show_likeness(self, now: float, analysis: WindowAnalysis) -> None:
        ctx = self._ctx
        if self._feed.offer(now, analysis.current):
            ctx.state.likeness = likeness_payload(analysis.current, ctx.library, ctx.language)
            ctx.publish_state()

    def call_back(self) -> None:
        """The child is away: the open window tries the next attention-getter."""
        self._recall_due = True
        self._wake.set()

    # ----- the script -----

    def _fill(self, template: str) -> str:
        return template.replace("{name}", self._ctx.settings.child_name)

    async def play(self) -> None:
        """Play from the current position through the outro (the caller then ends it)."""
        ctx, state = self._ctx, self._ctx.state
        unknown = ctx.robot.heading_unknown
        if ctx.settings.allow_base_turn and unknown:
            ctx.set_alert(
                "heading_unknown",
                N_(
                    "The robot will not turn its base this session: where it faces is unknown "
                    "({why}). Put it back facing its place, then say so: the dashboard's "
                    "button, POST /api/robot/set-down or `comptine robot set-down`."
                ),
                why=unknown,
            )
        if not state.intro_done:
            state.phase = "intro"
            ctx.publish_state()
            # A session resumed after a crash goes on where the child left off: no new greeting.
            name = ctx.settings.child_name
            greeting = ctx.rhyme.intro or phrase("intro", ctx.language, name=name)
            if state.resumed_from is not None:
                greeting = phrase("go_on", ctx.language, name=name)
            await ctx.say(self._fill(greeting))
            state.intro_done = True
        while state.line_index < len(ctx.rhyme.lines):
            if state.line_done:
                await self._after_line()
            else:
                await self._play_line()
        ending = ctx.settle_ending()
        state.phase = "ended"
        ctx.publish_state()
        outro = ctx.rhyme.outro or phrase("outro", ctx.language)
        name, correct = ctx.settings.child_name, len(ctx.correct_lines())
        goodbye = farewell(ending, outro=outro, language=ctx.language, name=name, correct=correct)
        await ctx.say(self._fill(goodbye))
        await ctx.robot.rest()
        if not ctx.guided.words_only(ctx.clock.now()):  # the base stays beside an adult
            await ctx.robot.turn_home(TURN_SPEED_RAD_S)  # facing where it was set down again

    async def _play_line(self) -> None:
        ctx, state = self._ctx, self._ctx.state
        line = ctx.rhyme.lines[state.line_index]
        first: PromptStep | None = None
        if state.trial is None:
            state.trial = TrialDraft(state.trial_count, ctx.clock.wall())
            start = ctx.settings.start_point(line.pose)
            if start.rung > 0:
                state.trial.start_rung, state.trial.delay_s = start.rung, start.delay_s
                first = await self._before_first_prompt(line, start.delay_s)
                if first is None:
                    return  # answered on their own within the delay
                state.rung = start.rung
        recalled: set[int] = set()  # rungs at which a child facing away was called back
        coach: Finding | None = None
        while True:
            step = first or coached(
                ladder_step(state.rung),
                coach,
                fix_text=self._fix_text(coach),
                encourage=phrase("encourage", ctx.language, name=ctx.settings.child_name),
            )
            first = None
            await self._present(step, line)
            verdict = await self._respond(line)
            trial = state.trial
            if verdict is not None and verdict.kind == "correct":
                self._record_correct(verdict)
                return
            if verdict is not None:
                trial.failure, trial.response_pose = "incorrect", verdict.label
            else:
                trial.failure, trial.response_pose = "no_response", None
            coach = self._conclude(verdict)
            if coach.cause == "inattentive" and state.rung not in recalled:
                recalled.add(state.rung)
                await ctx.say(phrase("look", ctx.language, name=ctx.settings.child_name))
                continue  # the same rung once more, shown again: they did not see it
            if state.rung >= ctx.settings.prompt_rungs:
                ctx.record(trial.failure, None, trial.best_confidence)
                return
            state.rung += 1

    async def _before_first_prompt(self, line: Line, delay_s: float) -> PromptStep | None:
        """A trial that starts above independent: the line shown, then ``delay_s`` for the
        child to answer on their own (recorded as independent: None is returned), then the
        start rung's prompt, which this returns. With no delay the prompt comes with the
        line itself, shown once: errorless teaching."""
        state = self._ctx.state
        step = ladder_step(state.trial.start_rung if state.trial is not None else 0)
        if delay_s <= 0:
            return replace(step, demonstrate=True)
        await self._present(ladder_step(0), line)
        verdict = await self._respond(line, window_s=delay_s)
        if verdict is not None and verdict.kind == "correct":
            self._record_correct(verdict)
            return None
        self._analysis = None  # waiting is not failing: no coaching from the delay
        return step

    def _record_correct(self, verdict: Verdict) -> None:
        """Record the line's trial as correct: independent at rung 0, else prompted."""
        ctx, state = self._ctx, self._ctx.state
        analysis, self._analysis = self._analysis, None
        if state.trial is not None:
            _keep_likeness(state.trial, analysis.best if analysis is not None else None)
        independent = state.rung == 0
        latency = round(max(0.0, ctx.trial_clock.elapsed(verdict.onset_t)), 3)
        ctx.record(
            "independent_correct" if independent else "prompted_correct",
            latency,
            verdict.confidence,
            response_pose=verdict.label,
        )
        state.pending_praise = ctx.praise(strong=independent)

    def _conclude(self, verdict: Verdict | None) -> Finding:
        """The failed window's cause, kept in the trial draft for its record."""
        analysis, self._analysis = self._analysis, None
        trial = self._ctx.state.trial
        wrong = verdict.label if verdict is not None else None
        finding = analysis.conclude(wrong) if analysis is not None else Finding(None, None, None)
        if trial is not None:
            trial.cause = finding.cause
            trial.response_pose = wrong or finding.response_pose
            _keep_likeness(trial, finding.likeness)
        logger.info("session %s: window failed, cause %s", self._ctx.session_id, finding.cause)
        return finding

    def _fix_text(self, finding: Finding | None) -> str | None:
        best = finding.likeness if finding is not None else None
        if best is None:
            return None
        return self._ctx.library.fix_phrase(best.fix, self._ctx.language)

    async def _present(self, step: PromptStep, line: Line) -> None:
        ctx, state = self._ctx, self._ctx.state
        name = ctx.settings.child_name
        label = ctx.library.poses[line.pose].label(ctx.language)
        state.highlight = step.highlight
        state.phase = "demonstrate" if step.rung == 0 else "prompt"
        ctx.guided.therapist_rung = step.ask_therapist
        if step.ask_therapist:
            ctx.set_alert(
                "prompt_request",
                N_("Please help {name} with '{label}': show it, or guide their arms gently."),
                name=name,
                label=label,
            )
        else:
            ctx.publish_state()
        if step.coach:
            await ctx.say(step.coach)
        if step.say_before:
            await ctx.say(phrase(step.say_before, ctx.language, name=name))
        if step.demonstrate and ctx.guided.words_only(ctx.clock.now()):
            # An adult is at the child's side: the line is said, the arms stay still.
            await ctx.say(line.words, ctx.rhyme.language)
        elif step.demonstrate:
            await self._demonstrate(line, step.speed)
        await ctx.say(phrase(step.say_after, ctx.language, name=name, label=label))

    async def _demonstrate(self, line: Line, speed: float) -> None:
        ctx = self._ctx
        timed = ctx.library.timed_line(ctx.rhyme, line)
        started = ctx.clock.now()
        await ctx.robot.perform_gesture(timed.gesture, speed)
        if timed.words_at_s > 0:  # a movement's reach first, then the words over its cycles
            await ctx.clock.sleep(timed.words_at_s / speed)
        audio = ctx.library.audio_for(ctx.rhyme, line)
        if audio is not None:
            await ctx.robot.play_audio(*audio)
        else:
            await ctx.say(line.words, ctx.rhyme.language)
        remaining = timed.duration_s / speed + MODEL_HOLD_S - (ctx.clock.now() - started)
        if remaining > 0:
            await ctx.clock.sleep(remaining)
        await ctx.robot.rest()

    async def _respond(self, line: Line, window_s: float | None = None) -> Verdict | None:
        ctx, state = self._ctx, self._ctx.state
        self._verdict, self._recall_due = None, False
        pose = ctx.library.poses[line.pose]
        self._judge = ResponseJudge(
            line.pose,
            hold_s=ctx.settings.hold_s,
            threshold=ctx.settings.confidence_threshold,
            mirror_ok=pose.mirror_ok,
        )
        self._analysis = WindowAnalysis.for_pose(
            pose, hold_s=ctx.settings.hold_s, threshold=ctx.settings.confidence_threshold
        )
        self._feed.reset()
        state.likeness = None
        ctx.window_s = ctx.settings.response_window_s if window_s is None else window_s
        state.phase = "respond"
        ctx.trial_clock.start(ctx.clock.now(), running=not ctx.attention.out_of_view)
        self._recall_due = ctx.attention.away  # they left during the demonstration
        ctx.publish_state()
        try:
            while True:
                if self._verdict is not None:
                    return self._verdict
                now = ctx.clock.now()
                self._post(Tick(now))
                if self._recall_due:
                    self._recall_due = False
                    await attract(ctx, now)  # the next attention-getter
                    continue
                remaining = ctx.window_s - ctx.trial_clock.elapsed(now)
                if remaining <= 1e-3:
                    return None
                self._wake.clear()
                timeout = min(remaining, TICK_S) if ctx.trial_clock.running else TICK_S
                # asyncio.timeout, not wait_for: on 3.11 wait_for can swallow a cancellation
                # that arrives as the wait ends (CPython gh-86296), and the owner's would be lost.
                with suppress(TimeoutError):
                    async with asyncio.timeout(timeout):
                        await self._wake.wait()
        finally:
            self._keep_best_confidence()
            state.likeness = None

    def _keep_best_confidence(self) -> None:
        judge, self._judge = self._judge, None
        trial = self._ctx.state.trial
        if judge is not None and trial is not None:
            seen = judge.best_target_confidence
            if seen is not None:
                best = trial.best_confidence
                trial.best_confidence = seen if best is None else max(best, seen)

    async def _after_line(self) -> None:
        ctx, state = self._ctx, self._ctx.state
        praise, state.pending_praise = state.pending_praise, None
        state.highlight = False
        if praise is not None:
            state.phase = "praise"
            ctx.publish("praise", praise.to_payload())
            ctx.publish_state()
            shown = ctx.clock.now()
            await ctx.say(praise.text)
            # A short "Bravo" must not end the praise on the tablet before the child saw it.
            remaining = ctx.settings.praise_s - (ctx.clock.now() - shown)
            if remaining > 0:
                await ctx.clock.sleep(remaining)
        elif ctx.last_outcome() not in (None, "skipped"):
            state.phase = "between"
            ctx.publish_state()
            await ctx.say(phrase("move_on", ctx.language, name=ctx.settings.child_name))
        state.phase = "between"
        ctx.publish_state()
        await ctx.clock.sleep(ctx.settings.between_lines_s)
        state.goto(await self._paced_next())

    async def _paced_next(self) -> int:
        """The line after the one just played: the next, or as the plan's pacing says (a
        break on its easy line inserted next, the last step once the time is up, the end
        after the last break)."""
        ctx, state = self._ctx, self._ctx.state
        following, plan = state.line_index + 1, ctx.settings.plan
        if plan is None:
            return following
        lines = list(ctx.rhyme.lines)
        move = pacing(
            plan,
            [r.outcome for r in ctx.records[state.rested_at :]],  # failures since a rest
            played_s=ctx.timer.played(ctx.clock.now()),
            breaks_taken=state.breaks,
            at_last=following >= len(lines),
        )
        logger.info("session %s: after line %d, %s", ctx.session_id, state.line_index + 1, move)
        if move == "end":
            return len(lines)
        if move == "break":
            # An easy, mastered gesture next, then on with the plan (after the last break
            # the session ends on it: pacing says "end" once it is recorded).
            state.breaks, state.rested_at = state.breaks + 1, len(ctx.records)
            if plan.easy_line is None:  # nothing mastered to rest on: a pause, then on
                if state.breaks >= plan.breaks:
                    return len(lines)
                await ctx.say(phrase("rest", ctx.language, name=ctx.settings.child_name))
                await ctx.clock.sleep(REST_S)
                return following
            easy = ctx.library.rhyme(ctx.settings.rhyme_id).lines[plan.easy_line]
            lines.insert(following, easy)
            ctx.rhyme = ctx.rhyme.model_copy(update={"lines": lines})
            if state.purposes is not None:
                state.purposes.insert(following, "break")
            return following
        if move == "last":
            return len(lines) - 1
        return following


def _keep_likeness(trial: TrialDraft | None, best: Likeness | None) -> None:
    """The window's best likeness goes to the trial's record (the last window's counts)."""
    if trial is not None:
        trial.similarity = best.score if best is not None else None
        trial.fix = best.fix if best is not None else None
