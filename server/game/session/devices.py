"""What the outside world does to a session, as handlers its owner runs (server/game/session/owner.py).

A lost camera or robot pauses a running session and says so. When it is back, nothing moves
by itself: a robot that comes back (it may have been restarted, or moved by someone) waits
for the therapist's Resume, and so does a camera lost for longer than
:data:`CAMERA_GRACE_S`; a camera back within that resumes the session, unless something else
(the therapist, the robot, a latched emergency stop) still holds it. A failing robot call pauses it too: for ``robot``
(it resumes the line from its start when the robot is back) when the robot is gone, for
``robot_error`` (the therapist resumes) when it still answers, unless the loss is noticed
just after (then it is ``robot`` after all). A child out of view (or facing away) for
longer than ``absence_pause_s`` pauses the session until the therapist resumes it; shorter
drops of attention stop the trial clock and bring on the attention-getters
(server/game/session/getters.py). The emergency stop pauses for ``emergency``, which only the
release takes away.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

from server.events import alert_payload
from server.game.prompting.attention import AttentionEvent
from server.game.session.getters import child_x
from server.game.session.state import Device
from server.i18n.catalogue import N_
from server.safety.stop import stop_message
from server.vision.child.facing import Facing, facing
from server.vision.recognition.classifier import PoseScores
from server.vision.skeleton import Skeleton

if TYPE_CHECKING:
    from server.game.session.owner import SessionOwner

logger = logging.getLogger(__name__)

# A camera back within this (a flicker, a cable jolt) lets the session go on by itself.
CAMERA_GRACE_S = 3.0


# What the dashboard is told when a device goes or comes back, by (device, what happened).
_DEVICE_WORDS: dict[tuple[Device, str], str] = {
    ("robot", "lost"): N_("The robot is lost: the game is paused until it is back."),
    ("camera", "lost"): N_("The camera is lost: the game is paused until it is back."),
    ("robot", "held"): N_("The robot is back: press Resume to go on."),
    ("camera", "held"): N_("The camera is back: press Resume to go on."),
    ("robot", "back"): N_("The robot is back."),
    ("camera", "back"): N_("The camera is back."),
}


def device_changed(owner: SessionOwner, device: Device, connected: bool) -> None:
    """``device`` was lost (pause and alert) or is back (resume unless held otherwise)."""
    ctx, state = owner.ctx, owner.ctx.state
    if state.connected(device) == connected:
        return
    state.set_connected(device, connected)
    now = ctx.clock.now()
    # When it was lost, before the start too: a camera missing since long before the Start
    # is a long loss when it comes back, and the therapist looks first.
    lost_at = state.lost_at.pop(device, None)
    if not connected and state.status != "ended":
        state.lost_at[device] = now
    if state.status in ("ready", "ended"):
        ctx.publish_state()
        return
    if not connected:
        ctx.set_alert(f"{device}_lost", _DEVICE_WORDS[device, "lost"])
        if state.status == "running":
            if device == "robot":
                _restart_line(owner)
            owner.pause(device)
        else:
            if device == "robot":  # a call that failed just before was the loss showing
                state.reasons.discard("robot_error")
            state.reasons.add(device)
            ctx.publish_state()
        return
    ctx.clear_alert(f"{device}_lost")
    held = device in state.reasons
    state.reasons.discard(device)
    if state.status == "paused" and not state.reasons and ctx.robot.stop_latched:
        state.reasons.add("emergency")  # a latch the session missed still holds it
    # A loss of unknown length (missing since before the session) is not short.
    short = device == "camera" and lost_at is not None and now - lost_at <= CAMERA_GRACE_S
    if held and not short and "emergency" not in state.reasons:  # the release says it then
        state.reasons.add("therapist")  # the therapist says when the game goes on
        ctx.set_alert(f"{device}_back", _DEVICE_WORDS[device, "held"])
    else:
        ctx.publish("alert", alert_payload(f"{device}_back", _DEVICE_WORDS[device, "back"]))
    if state.status == "paused" and not state.reasons:
        owner.resume()
    else:
        ctx.publish_state()


def robot_fault(owner: SessionOwner, exc: Exception) -> None:
    """A robot call of the script failed: pause, and play the line again from its start."""
    ctx, state = owner.ctx, owner.ctx.state
    _restart_line(owner)
    if not ctx.robot.is_connected:
        state.robot_connected = False
        owner.pause("robot")
        ctx.set_alert(
            "robot_lost",
            N_(
                "The robot stopped answering ({error}): the game is paused and plays the line "
                "again when it is back."
            ),
            error=exc,
        )
        return
    owner.pause("robot_error")
    ctx.set_alert(
        "robot_error",
        N_(
            "The robot could not do that ({error}): the game is paused; resume to play the line again."
        ),
        error=exc,
    )


def _restart_line(owner: SessionOwner) -> None:
    # The trial under way stays the same trial (same number, same start): it restarts at
    # the independent rung, and is recorded once.
    state = owner.ctx.state
    if not state.line_done:
        state.rung = 0


def emergency(owner: SessionOwner) -> None:
    """The emergency stop: a playing session pauses for ``emergency`` until the release."""
    ctx, state = owner.ctx, owner.ctx.state
    if state.status == "ended":
        return
    if state.status in ("running", "paused"):
        owner.pause("emergency")
    text, values = stop_message(ctx.robot.stop_reason)
    ctx.set_alert("emergency_stop", text, **values)


def observed(
    owner: SessionOwner,
    now: float,
    visible: bool,
    scores: PoseScores | None,
    skeleton: Skeleton | None = None,
    *,
    image_size: tuple[int, int] | None = None,
) -> None:
    """One observation: the child's attention, and the open response window's judge.

    ``skeleton`` is the child's, when in view (where they face, how close they came), in
    the pixels of an ``image_size`` (width, height) image when known (where they stand).
    Who else is near the child is the manager's clearance (server/game/prompting/guided.py).
    """
    if owner.ctx.state.status != "running":
        return
    faces: Facing | None = None
    if visible and skeleton is not None:
        faces = facing(skeleton)
        if image_size is not None:
            owner.ctx.getters.saw(child_x(skeleton, image_size[0]))
    attend(owner, now, visible, faces)
    if owner.ctx.state.status == "running":  # a long absence may have paused it
        owner.script.judge(now, scores if visible else None, skeleton if visible else None)


def attend(
    owner: SessionOwner, now: float, visible: bool | None, faces: Facing | None = None
) -> None:
    """Feed the attention watch (``visible`` None: a bare clock tick; ``faces``: where an
    in-view child faces) and act on its news."""
    if owner.ctx.state.status != "running":
        return
    for event in owner.ctx.attention.update(now, visible, faces):
        _on_attention(owner, event)
    _time_the_window(owner, now)


def _time_the_window(owner: SessionOwner, now: float) -> None:
    """The open response window's clock counts unless the child is out of view."""
    ctx = owner.ctx
    if ctx.state.status != "running" or ctx.state.phase != "respond":
        return
    if ctx.attention.out_of_view == ctx.trial_clock.running:
        if ctx.trial_clock.running:
            ctx.trial_clock.pause(now)
        else:
            ctx.trial_clock.resume(now)
        ctx.publish_state()


def _on_attention(owner: SessionOwner, event: AttentionEvent) -> None:
    ctx, state = owner.ctx, owner.ctx.state
    if state.status != "running":
        return
    if event == "long_absence":
        owner.pause("absence")
        if ctx.attention.cause == "facing_away":
            text = N_(
                "{name} has been looking away for over {s} s: the session is paused. Resume "
                "when they are back."
            )
        else:
            text = N_(
                "{name} has been out of view for over {s} s: the session is paused. Resume "
                "when they are back."
            )
        ctx.set_alert(
            "absence", text, name=ctx.settings.child_name, s=round(ctx.settings.absence_pause_s)
        )
        return
    if event == "away":
        ctx.getters.restart()  # a new drop: the least intrusive attempt first
    if state.phase == "respond" and event == "recall":
        owner.script.call_back()
