"""The therapist's commands, as handlers the session's owner runs (server/game/session/owner.py).

Each handler runs to completion on the owner's task with no await: it refuses with
:class:`InvalidAction` (a sentence for the therapist) what makes no sense in the current
state, and otherwise does all it says before it returns: a skip has recorded the line and
moved on, a pause has cut the robot and stopped the script. :class:`server.game.session.engine.GameSession`
documents each command for its callers.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from server.events import alert_payload
from server.game.session.devices import emergency
from server.game.session.settings import InvalidAction
from server.game.session.state import DEVICE_REASONS
from server.game.trials.records import OUTCOMES, Outcome, TrialRecord
from server.i18n.catalogue import N_

if TYPE_CHECKING:
    from server.game.session.owner import SessionOwner

logger = logging.getLogger(__name__)

# The command's name in a refusal's words (the catalogue translates a value it has).
_COMMAND_WORDS = (
    N_("start"),
    N_("resume"),
    N_("repeat"),
    N_("skip"),
    N_("previous"),
    N_("override"),
)


# What a command from before the latest stop or release may still do: make things safer.
# Everything else it would do after the release, when nobody asked for it then.
UNSTAMPED = frozenset({"pause", "emergency_stop", "unconfirmed_stop", "release"})


def apply(owner: SessionOwner, verb: str, args: dict[str, Any], stamp: int | None = None) -> Any:
    """Run the command ``verb`` with ``args``.

    Args:
        owner: the session's owner.
        verb: the command.
        args: its fields.
        stamp: the stop's generation when it arrived (None: now).

    Returns:
        The command's outcome (a trial record for skip and override, else None).

    Raises:
        InvalidAction: refused, with the reason.
        KeyError: no such command.
    """
    handler = HANDLERS[verb]
    if stamp is not None and verb not in UNSTAMPED and not args.get("force"):
        _current(owner, verb, stamp)
    return handler(owner, **args)


def _current(owner: SessionOwner, verb: str, stamp: int) -> None:
    """Refuse a command sent before the latest emergency stop or release."""
    if stamp != owner.ctx.robot.stop_generation:
        raise InvalidAction(
            N_(
                "not done: this {verb} was sent before the emergency stop was pressed or "
                "released, and is not done after it; send it again if you still mean it"
            ),
            verb=verb,
        )


def _unlatched(owner: SessionOwner, verb: str, *, latched: bool = False) -> None:
    """Refuse ``verb`` while the emergency stop is latched (or the session holds for it:
    ``latched``): the game does not move either."""
    if latched or owner.ctx.robot.stop_latched:
        raise InvalidAction(
            N_(
                "cannot {verb}: the emergency stop is latched; release it first (the "
                "dashboard's Release button, or POST /api/robot/release)"
            ),
            verb=verb,
        )


def _start(owner: SessionOwner) -> None:
    ctx, state = owner.ctx, owner.ctx.state
    owner.require("ready", verb=N_("start"))
    _unlatched(owner, N_("start"))
    if owner.claim is not None:
        owner.claim()
    state.status = "running"
    pending = [r for r in sorted(DEVICE_REASONS) if not state.connected(r)]
    if pending:
        state.reasons.update(pending)
        state.status, state.phase = "paused", "paused"
    else:
        owner.play()
    ctx.publish_state()


def _pause(owner: SessionOwner) -> None:
    owner.require("running", verb=N_("pause"))
    owner.pause("therapist")


def _resume(owner: SessionOwner) -> None:
    ctx, state = owner.ctx, owner.ctx.state
    owner.require("paused", verb=N_("resume"))
    if ctx.robot.stop_latched or "emergency" in state.reasons:
        _unlatched(owner, N_("resume"), latched=True)
    missing = sorted(state.reasons & DEVICE_REASONS)
    if missing:
        if len(missing) > 1:
            raise InvalidAction(
                N_(
                    "cannot resume: the camera and the robot are disconnected; resume once they are back"
                )
            )
        raise InvalidAction(
            N_("cannot resume: the {device} is disconnected; resume once it is back"),
            device=missing[0],
        )
    state.reasons.clear()
    ctx.clear_alert()
    owner.resume()


def _navigate(owner: SessionOwner, verb: str, move: Callable[[], None]) -> None:
    """Stop what plays, ``move``, and play from there when the session runs."""
    ctx, state = owner.ctx, owner.ctx.state
    if owner.halt():
        owner.cut_robot()
    move()
    state.intro_done = True
    state.highlight = False
    ctx.clear_alert("prompt_request")
    if state.status == "running":
        owner.play()
    ctx.publish_state()
    logger.debug("session %s: %s", ctx.session_id, verb)


def _in_outro(owner: SessionOwner, verb: str) -> None:
    """Refuse ``verb`` once every line is played (the robot is saying goodbye)."""
    ctx = owner.ctx
    if ctx.state.line_index >= len(ctx.rhyme.lines):
        raise InvalidAction(
            N_("cannot {verb}: every line is played; the robot is saying goodbye"), verb=verb
        )


def _repeat(owner: SessionOwner) -> None:
    state = owner.ctx.state
    owner.require("running", "paused", verb=N_("repeat the line"))
    _unlatched(owner, N_("repeat the line"))
    _in_outro(owner, N_("repeat the line"))
    _navigate(owner, "repeat", lambda: state.goto(state.line_index))


def _skip(owner: SessionOwner) -> TrialRecord | None:
    ctx, state = owner.ctx, owner.ctx.state
    owner.require("running", "paused", verb=N_("skip the line"))
    _unlatched(owner, N_("skip the line"))
    _in_outro(owner, N_("skip the line"))
    last = state.line_index + 1 >= len(ctx.rhyme.lines)
    if state.status == "paused" and last and state.line_done:
        raise InvalidAction(
            N_("cannot skip: the last line is already recorded; resume to finish, or stop")
        )
    record: list[TrialRecord] = []

    def move() -> None:
        if not state.line_done:
            record.append(ctx.record("skipped", latency_s=None, confidence=None))
        state.pending_praise = None
        # A paused session shows the next line at once and plays it on resume; on the last
        # line it stays there, recorded, and resuming plays the outro.
        if state.status == "running" or not last:
            state.goto(state.line_index + 1)

    _navigate(owner, "skip", move)
    return record[0] if record else None


def _previous(owner: SessionOwner) -> None:
    state = owner.ctx.state
    owner.require("running", "paused", verb=N_("go back a line"))
    _unlatched(owner, N_("go back a line"))
    if state.line_index == 0:
        raise InvalidAction(N_("cannot go back: this is the first line"))
    _navigate(owner, "previous", lambda: state.goto(state.line_index - 1))


def _override(
    owner: SessionOwner,
    outcome: str,
    by: str,
    trial: int | None = None,
    reason: str | None = None,
) -> TrialRecord:
    """The therapist's verdict on the trial numbered ``trial`` (from 0).

    The trial in progress ends with it (the robot praises a success and goes on); a trial
    already recorded has its verdict changed and nothing else happens, however the game
    moved on since the therapist chose the trial. Without ``trial``: the one in progress,
    else the last recorded.
    """
    ctx, state = owner.ctx, owner.ctx.state
    if outcome not in OUTCOMES:
        raise InvalidAction(
            N_("unknown outcome {outcome}: choose one of {outcomes}"),
            outcome=repr(outcome),
            outcomes=", ".join(OUTCOMES),
        )
    verdict: Outcome = outcome
    current = state.trial_in_progress
    if trial is None:
        trial = current if current is not None else (ctx.records[-1].index if ctx.records else None)
    if trial is None:
        raise InvalidAction(N_("there is no trial to override yet"))
    if trial == current:
        _unlatched(owner, N_("end the trial in progress"))  # the game would move on
        if owner.halt():
            owner.cut_robot()
        record = ctx.record(verdict, None, None, by=by, reason=reason)
        if verdict in ("independent_correct", "prompted_correct"):
            state.pending_praise = ctx.praise(strong=verdict == "independent_correct")
        if state.status == "running":
            owner.play()
        ctx.publish_state()
        return record
    found = ctx.recorded(trial)
    if found is None:
        raise InvalidAction(N_("there is no trial {n} in this session yet"), n=trial + 1)
    if found.outcome == verdict:
        return found  # already so: no change to keep
    return ctx.amend(found.changed(verdict, by, ctx.clock.wall(), reason))


def _undo_override(owner: SessionOwner, trial: int, by: str) -> TrialRecord:
    """Undo the last change of the trial's verdict (kept as a change too)."""
    found = owner.ctx.recorded(trial)
    if found is None:
        raise InvalidAction(N_("there is no trial {n} in this session"), n=trial + 1)
    try:
        return owner.ctx.amend(found.undone(by, owner.ctx.clock.wall()))
    except ValueError as exc:
        raise InvalidAction(str(exc)) from None


def _stop(owner: SessionOwner, force: bool = False) -> None:
    owner.require("ready", "running", "paused", verb=N_("stop"))
    if not force:  # the server's own stop (shutdown) ends a session whatever the latch
        _unlatched(owner, N_("stop the session"))
    owner.halt()
    owner.cut_robot()
    owner.ctx.end()
    # Back to where it was set down, unless the server is shutting down: the heading is kept
    # and the next session's end turns it back (a turn cut by the shutdown would miscount).
    owner.rest_robot(home=not force)


def _emergency_stop(owner: SessionOwner) -> None:
    emergency(owner)


def _unconfirmed_stop(owner: SessionOwner, message: str) -> None:
    owner.ctx.set_alert(
        "robot_unreachable",
        N_("Robot unreachable: stop it by hand (the emergency stop was not confirmed: {error})."),
        error=message,
    )


def _release(owner: SessionOwner) -> None:
    ctx, state = owner.ctx, owner.ctx.state
    if "emergency" in state.reasons:
        state.reasons.discard("emergency")
        state.reasons.add("therapist")  # released, not resumed: the therapist says when
    ctx.clear_alert("emergency_stop", "robot_unreachable")
    if state.status in ("ready", "paused"):
        ctx.publish(
            "alert",
            alert_payload(
                "stop_released",
                N_("The emergency stop is released. The robot stays still until you resume."),
            ),
        )
    ctx.publish_state()


HANDLERS: dict[str, Callable[..., Any]] = {
    "start": _start,
    "pause": _pause,
    "resume": _resume,
    "repeat": _repeat,
    "skip": _skip,
    "previous": _previous,
    "override": _override,
    "undo_override": _undo_override,
    "stop": _stop,
    "emergency_stop": _emergency_stop,
    "unconfirmed_stop": _unconfirmed_stop,
    "release": _release,
}
