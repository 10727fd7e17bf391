"""The attention-getters: an escalating, bounded ladder that tries to win the child back.

While a response window is open and the child's attention has dropped (out of view, or
facing away: server/game/prompting/attention.py), each "recall" of the attention watch tries the next
rung, least intrusive first: 1 call the child's name, 2 wave (the library's ``wave`` gesture,
rhymes/gestures.yaml) and say hello, 3 a short friendly sound (web/static/sounds/chime.wav,
scripts/make_chime.py), 4 only when the session's settings allow it, a small turn of the
base toward the child, then the name. Rungs 2 to 4 are for a child in view, facing away, with
nobody else near: a child out of view may be beside an adult the camera does not see, so they
hear their name only (server/game/prompting/guided.py). Then it stops escalating: the name
again, at most every :data:`NAME_REPEAT_S`, until the child is back or the long-absence pause
(server/game/session/devices.py) stops the session. A rung that cannot be done (no wave gesture, the
child already in the middle of the picture, the turn budget spent) is skipped; a new drop starts again from
the name. Every attempt goes into the trial's ``attention`` list, out as an ``attention``
alert (the dashboard's alert history) and into the ``state`` payload.

The base turn is a rotation only, bounded per turn (:data:`server.safety.envelope.MAX_TURN_RAD`),
in total from where the robot was set down (the robot's own heading, across sessions:
server/safety/heading.py) and in speed; it goes through the robot worker like every motion,
so the emergency stop refuses or cuts it, and the session's end turns the robot back.
"""

from __future__ import annotations

import functools
import logging
import math
import wave
from typing import TYPE_CHECKING, Literal

from server.events import alert_payload
from server.game.head.head_follow import PEPPER_HFOV_DEG
from server.game.prompting.prompts import phrase
from server.i18n.catalogue import N_
from server.paths import WEB_DIR
from server.safety.envelope import MAX_TURN_RAD
from server.safety.heading import within_bound
from server.vision.skeleton import Joint, Skeleton

if TYPE_CHECKING:
    from server.game.session.context import SessionContext

logger = logging.getLogger(__name__)

GetterKind = Literal["name", "wave", "sound", "turn"]
RUNGS: tuple[GetterKind, ...] = ("name", "wave", "sound", "turn")
RECALL_EVERY_S = 5.0  # one rung this often while the child stays away
NAME_REPEAT_S = 10.0  # past the last rung, the name at most this often
WAVE_GESTURE = "wave"
SOUND_URL = "/static/sounds/chime.wav"
SOUND_FILE = WEB_DIR / "static" / "sounds" / "chime.wav"
# Only a side and a rough bearing are needed: Pepper's head camera's field of view (a
# webcam's is near enough for that).
CAMERA_HFOV_RAD = math.radians(PEPPER_HFOV_DEG)
MIN_TURN_RAD = math.radians(3.0)  # smaller is not worth moving for
TURN_SPEED_RAD_S = math.radians(20.0)  # under the backends' cap: slow, never startling
WAVE_HOLD_S = 0.3  # the hand stays up this long before going back to rest


def child_x(skeleton: Skeleton, width: int) -> float | None:
    """Where the child stands across the image, 0 (left edge) to 1 (right edge).

    From the neck (or the mean of the points seen); None when no point is seen.
    """
    if width <= 0:
        return None
    neck = skeleton.point(Joint.NECK)
    if neck is not None:
        return min(1.0, max(0.0, neck[0] / width))
    xs = [p[0] for p in (skeleton.point(j) for j in Joint) if p is not None]
    return min(1.0, max(0.0, sum(xs) / len(xs) / width)) if xs else None


def turn_toward(x: float | None, heading: float | None) -> float | None:
    """The base turn (radians, positive to the robot's left) toward a child in view at ``x``.

    A child left of the image's centre is on the robot's left; the turn brings them to the
    middle. Bounded per turn and so that the heading stays within the bound of
    :func:`server.safety.heading.within_bound` from where the robot was set down.

    Args:
        x: the child's position across the image (0..1), None if never seen.
        heading: the robot's heading, radians (None: unknown, no turn).

    Returns:
        The turn, or None when there is none worth making.
    """
    if x is None or heading is None:
        return None
    bearing = (0.5 - x) * CAMERA_HFOV_RAD
    angle = within_bound(heading, max(-MAX_TURN_RAD, min(MAX_TURN_RAD, bearing)))
    return angle if abs(angle) >= MIN_TURN_RAD else None


class GetterLadder:
    """Which attention-getter comes next."""

    def __init__(self, *, name_repeat_s: float = NAME_REPEAT_S) -> None:
        """Args:
        name_repeat_s: past the last rung, the name is called at most this often.
        """
        self.name_repeat_s = name_repeat_s
        self.rung = 0
        self.last_seen_x: float | None = None
        self._last_name: float | None = None

    def restart(self) -> None:
        """A new drop of attention: start again from the name."""
        self.rung = 0

    def saw(self, x: float | None) -> None:
        """The child was seen at ``x`` across the image (0..1)."""
        if x is not None:
            self.last_seen_x = x

    def next(
        self, now: float, *, can_wave: bool, turn: float | None, can_sound: bool = True
    ) -> GetterKind | None:
        """The attempt to make now, or None (past the last rung, the name was just called).

        Args:
            now: the session clock.
            can_wave: the wave gesture is loaded (and may be made now).
            turn: the base turn to make, None when not allowed or not worth it.
            can_sound: the chime may be played now.
        """
        while self.rung < len(RUNGS):
            kind = RUNGS[self.rung]
            self.rung += 1
            skip = (kind == "wave" and not can_wave) or (kind == "turn" and turn is None)
            if skip or (kind == "sound" and not can_sound):
                continue
            if kind in ("name", "turn"):  # the turn ends with the name too
                self._last_name = now
            return kind
        if self._last_name is not None and now - self._last_name < self.name_repeat_s:
            return None
        self._last_name = now
        return "name"


@functools.cache
def sound_duration_s() -> float:
    """The length of the shipped chime."""
    with wave.open(str(SOUND_FILE), "rb") as sound:
        return sound.getnframes() / sound.getframerate()


async def attract(ctx: SessionContext, now: float) -> None:
    """Make the next attention-getter (if one is due), recorded and announced first.

    Raises:
        RobotCallError: a robot call failed, was interrupted or stopped (the owner pauses).
    """
    ladder, watch, settings = ctx.getters, ctx.attention, ctx.settings
    absent = watch.cause != "facing_away"
    # An adult helping the child, or a child not seen (server/game/prompting/guided.py): the name only,
    # nothing that moves or startles beside them.
    still = absent or ctx.guided.words_only(now)
    turn = None
    if settings.allow_base_turn and not still:
        turn = turn_toward(ladder.last_seen_x, ctx.robot.heading_rad)
    gesture = None if still else ctx.library.gestures.get(WAVE_GESTURE)
    kind = ladder.next(now, can_wave=gesture is not None, turn=turn, can_sound=not still)
    if kind is None:
        return
    name = settings.child_name
    values = {"name": name, "s": round(watch.absent_for(now))}
    call = phrase("recall" if absent else "look_here", ctx.language, name=name)
    if kind == "turn" and turn is not None:
        values["degrees"] = round(abs(math.degrees(turn)))
        _announce(ctx, kind, _GETTER_WORDS[kind, absent, turn > 0], values)
        await ctx.robot.turn_base(turn, TURN_SPEED_RAD_S)
        await ctx.say(call)
    elif kind == "wave" and gesture is not None:
        _announce(ctx, kind, _GETTER_WORDS[kind, absent, None], values)
        started = ctx.clock.now()
        await ctx.robot.perform_gesture(gesture, 1.0)
        await ctx.say(phrase("wave", ctx.language, name=name))
        remaining = gesture.duration_s + WAVE_HOLD_S - (ctx.clock.now() - started)
        if remaining > 0:
            await ctx.clock.sleep(remaining)
        await ctx.robot.rest()
    elif kind == "sound":
        _announce(ctx, kind, _GETTER_WORDS[kind, absent, None], values)
        await ctx.robot.play_sound(SOUND_URL, sound_duration_s())
    else:
        _announce(ctx, kind, _GETTER_WORDS[kind, absent, None], values)
        await ctx.say(call)


# What the dashboard is told of each attempt, by (kind, the child out of view rather than
# looking away, a turn to the left): whole sentences, for the catalogue to translate.
_GETTER_WORDS: dict[tuple[GetterKind, bool, bool | None], str] = {
    ("turn", True, True): N_("Turned {degrees}° left toward {name} (out of view {s} s)"),
    ("turn", True, False): N_("Turned {degrees}° right toward {name} (out of view {s} s)"),
    ("turn", False, True): N_("Turned {degrees}° left toward {name} (looking away {s} s)"),
    ("turn", False, False): N_("Turned {degrees}° right toward {name} (looking away {s} s)"),
    ("wave", True, None): N_("Waved at {name} (out of view {s} s)"),
    ("wave", False, None): N_("Waved at {name} (looking away {s} s)"),
    ("sound", True, None): N_("Played a short sound for {name} (out of view {s} s)"),
    ("sound", False, None): N_("Played a short sound for {name} (looking away {s} s)"),
    ("name", True, None): N_("Called {name}'s name (out of view {s} s)"),
    ("name", False, None): N_("Called {name}'s name (looking away {s} s)"),
}


def _announce(
    ctx: SessionContext, kind: GetterKind, message: str, values: dict[str, object]
) -> None:
    """Record the attempt in the trial, tell the dashboard, refresh the state."""
    trial = ctx.state.trial
    if trial is not None:
        trial.attention.append(kind)
    payload = alert_payload("attention", message, values)
    logger.info("session %s attention: %s", ctx.session_id, payload["message"])
    ctx.publish("alert", payload)
    ctx.publish_state()
