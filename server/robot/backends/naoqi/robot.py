"""A real Pepper over NAOqi (``qi``): arms and head, voice, speakers, tablet, head touch.

Only this backend (and its ``naoqi_*`` helpers) imports ``qi``, when it is chosen. Calls come
one at a time from the robot worker's thread; :meth:`NaoqiRobot.interrupt`,
:meth:`NaoqiRobot.emergency_stop` and :meth:`NaoqiRobot.release_stop` may come from any thread
at any time and never wait for a call in progress (they fire their own asynchronous calls).
Every blocking call has a deadline and stops waiting when the robot is lost, interrupted or
stopped, so a vanished robot is noticed within a second: by the session's ``disconnected``
signal when the connection drops, by a heartbeat when it goes silent. Reconnecting is the
worker's job: :meth:`NaoqiRobot.connect` may be called again and starts from a fresh session;
with ``move=False`` it moves nothing, and the robot is woken by the next motion call.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import quote

from server.devices.errors import RobotError
from server.devices.pepper.net import NaoqiTarget, tablet_base_url
from server.devices.pepper.session import (
    CallTimeout,
    close_session,
    import_qi,
    open_session,
    wait_future,
)
from server.library.gestures import Gesture
from server.library.timing import speech_duration_s
from server.robot.backends.base import (
    UNREACHABLE,
    StopReport,
    rhyme_audio_name,
)
from server.robot.backends.naoqi.motion import MotionPlan, plan_gesture, plan_move
from server.robot.head import HEAD_JOINTS, check_pose, fraction_max_speed
from server.safety.envelope import NEUTRAL_POSTURE, check_turn

logger = logging.getLogger(__name__)

LANGUAGES = {
    "fr": "French",
    "en": "English",
    "es": "Spanish",
    "de": "German",
    "it": "Italian",
    "nl": "Dutch",
    "pt": "Portuguese",
}
TOUCH_KEYS = ("FrontTactilTouched", "MiddleTactilTouched", "RearTactilTouched")
STIFF_CHAINS = ["Head", "LArm", "RArm"]
REQUIRED = ("ALMotion", "ALTextToSpeech")
OPTIONAL = ("ALAudioPlayer", "ALTabletService", "ALMemory", "ALAutonomousLife")
REFUSAL_WAIT_S = 0.1  # a refused motion errors at once: wait this long for it
# What halts the robot: every motion task, the base, speech, sound. Sent by the emergency
# stop (and, but for stopMove, by an interrupt) without waiting for the call in progress.
STOP_CALLS = (
    ("ALMotion", "killAll"),
    ("ALMotion", "stopMove"),
    ("ALTextToSpeech", "stopAll"),
    ("ALAudioPlayer", "stopAll"),
)
INTERRUPT_CALLS = tuple(c for c in STOP_CALLS if c != ("ALMotion", "stopMove"))
# Pepper's own movements (ALAutonomousLife's autonomous abilities, NAOqi 2.5 and later):
# turning toward sounds, faces and movement (BasicAwareness, which turns the base too), the
# idle sway (BackgroundMovement), the gestures while listening or speaking. Switched off they
# move nothing by themselves, and stay off until told otherwise; turning them off moves
# nothing either (unlike ALAutonomousLife.setState("disabled"), which may crouch the robot).
QUIET_ABILITIES = ("BasicAwareness", "BackgroundMovement", "ListeningMovement", "SpeakingMovement")
STOP_MOVE = (("ALMotion", "stopMove"),)
# A base turn may take this much longer than angle / speed (acceleration, deceleration)
# before the backend gives up waiting and stops the base itself.
TURN_SLACK = 1.5

TouchListener = Callable[[str], object]


def fire_quiet_life(life: Any, why: str) -> None:
    """Switch Pepper's own movements off through an ALAutonomousLife proxy (None: the robot
    has none), without waiting for the answers."""
    if life is None:
        return
    for ability in QUIET_ABILITIES:
        try:
            life.setAutonomousAbilityEnabled(ability, False, _async=True)
        except Exception as exc:
            logger.warning("%s: %s not switched off: %s", why, ability, exc)


@dataclass
class _Link:
    """One connection: the session, its service proxies and its own stop flags."""

    session: Any
    services: dict[str, Any]
    lost: threading.Event = field(default_factory=threading.Event)
    closed: threading.Event = field(default_factory=threading.Event)
    ready: bool = False
    awake: bool = False  # woken, stiff, in a known posture (a motion-free connect is not)
    language: str | None = None
    watcher: threading.Thread | None = None


class NaoqiRobot:
    """The :class:`server.robot.backends.base.Robot` of a Pepper (NAOqi 2.5 or 2.9)."""

    def __init__(
        self,
        target: NaoqiTarget,
        *,
        tablet_base_url: str | None = None,
        server_port: int = 8000,
        robot_audio_dir: str | None = None,
        tablet_token: str = "",
        connect_timeout_s: float = 5.0,
        call_timeout_s: float = 10.0,
        poll_s: float = 0.1,
        heartbeat_timeout_s: float = 2.0,
        stop_ack_timeout_s: float = 1.0,
        restore_life: bool = False,
    ) -> None:
        """Args:
        target: the robot's URL (and NAOqi 2.9 login).
        tablet_base_url: the server as the tablet reaches it; guessed (this machine's
            address toward the robot, ``server_port``) when None.
        server_port: the port the server listens on (for the guess).
        robot_audio_dir: a folder on the robot holding a copy of the rhymes' folders; line
            audio then plays from there (and may start mid-song); else it is streamed.
        tablet_token: the pairing token the tablet's page address carries (none: unpaired).
        connect_timeout_s: give up reaching the robot after this long.
        call_timeout_s: deadline of a short call (longer ones get their duration on top).
        poll_s: how often the head's touch sensors are read (also the heartbeat).
        heartbeat_timeout_s: a robot silent this long is lost.
        stop_ack_timeout_s: how long the emergency stop waits for the robot's answer.
        restore_life: on disconnect, give the robot its own movements and autonomous life
            back (off by default: a Pepper in "solitary" moves by itself, nobody watching).

        Raises:
            BackendUnavailable: ``qi`` is not installed (the message says how to install it).
        """
        import_qi()
        self.target = target
        self._tablet_base = tablet_base_url
        self._server_port = server_port
        self._audio_dir = robot_audio_dir.rstrip("/") if robot_audio_dir else None
        self._tablet_query = f"?pair={quote(tablet_token)}" if tablet_token else ""
        self._connect_timeout_s = connect_timeout_s
        self._call_timeout_s = call_timeout_s
        self._poll_s = poll_s
        self._heartbeat_timeout_s = heartbeat_timeout_s
        self._stop_ack_timeout_s = stop_ack_timeout_s
        self._link: _Link | None = None
        self._lock = threading.RLock()
        self._halt = threading.Event()  # the stop's defensive latch: only release_stop clears it
        self._cut = threading.Event()  # an interrupt: cleared by the worker before each call
        self._life_before: str | None = None
        self._restore_life = restore_life
        self._touch_listeners: list[TouchListener] = []
        self.base_url: str | None = None

    # ----- connection -----

    @property
    def is_connected(self) -> bool:
        """Connected, awake, and not lost since."""
        link = self._link
        return link is not None and link.ready and not link.lost.is_set()

    @property
    def tablet_url(self) -> str | None:
        """The page the tablet shows (known once connected)."""
        return f"{self.base_url}/tablet{self._tablet_query}" if self.base_url else None

    def add_touch_listener(self, listener: TouchListener) -> None:
        """Call ``listener(sensor)`` (e.g. "FrontTactilTouched") when the head is touched.

        It runs on the sensor thread: hop to asyncio with ``loop.call_soon_threadsafe``.
        """
        self._touch_listeners.append(listener)

    def connect(self, *, move: bool = True) -> None:
        """Open a fresh session and switch off Pepper's own movements (the autonomous
        abilities, which moves nothing); when ``move``, also disable autonomous life, wake,
        stiffen, neutral.

        Safe to call again (after a loss): the old session is closed first. With
        ``move=False``, or once the stop is latched (even midway), nothing that moves is
        sent: disabling autonomous life can send Pepper to its rest posture and waking stands
        it up, so both wait for the next motion call after the stop is released.

        Raises:
            RobotError: the robot cannot be reached, or refused to wake up.
        """
        with self._lock:
            self._drop(self._link)
            session = open_session(self.target, self._connect_timeout_s)
            link = _Link(session, {})
            self._link = link
            try:
                session.disconnected.connect(lambda reason: self._lose(link, str(reason)))
                self._open_services(link)
                self.base_url = tablet_base_url(
                    self._tablet_base, self.target.host, self._server_port
                )
            except Exception:
                self._drop(link)
                raise
            # Whatever else: a robot this server holds does not move by itself.
            self._quiet_life(link)
            if move and not self._halt.is_set():
                try:
                    self._wake(link)
                except RobotError:
                    if not self._halt.is_set():
                        self._drop(link)
                        raise
                    logger.warning("the emergency stop cut the wake-up: the robot stays put")
            link.ready = True
            link.watcher = threading.Thread(
                target=self._watch, args=(link,), name="naoqi-touch", daemon=True
            )
            link.watcher.start()
        logger.info("connected to the robot at %s", self.target.url)
        self._show_page(link)

    def disconnect(self) -> None:
        """Cut what moves or sounds, hide the page, rest (crouch, arms limp; not while
        stopped), close. Autonomous life stays as the game left it (its own movements off),
        unless the robot's ``restore_life`` setting asks for it back and the stop is not
        latched: in "solitary" a Pepper turns its head, body and base by itself."""
        with self._lock:
            link = self._link
            if link is None:
                return
            if link.ready and not link.lost.is_set():
                # The cut, awaited this time: one fired before (the worker's, at shutdown)
                # could otherwise land on the rest below and kill it.
                for service, method in INTERRUPT_CALLS:
                    self._try(link, service, method)
                self._try(link, "ALTabletService", "hideWebview")
                self._try(link, "ALAudioPlayer", "stopAll")
                if not self._halt.is_set():  # stopped: nothing moves, not even to rest
                    self._try(link, "ALMotion", "rest", timeout_s=20.0)
                if self._restore_life and not self._halt.is_set():
                    self._bring_life_back(link)
            self._drop(link)
        logger.info("disconnected from the robot at %s", self.target.url)

    def _open_services(self, link: _Link) -> None:
        for name in REQUIRED + OPTIONAL:
            try:
                proxy = self._service(link, name)
            except RobotError as exc:
                if name in REQUIRED:
                    raise RobotError(f"the robot has no {name} service ({exc})") from exc
                logger.warning("the robot has no %s service: %s", name, exc)
                continue
            link.services[name] = proxy

    def _service(self, link: _Link, name: str) -> Any:
        """The proxy of the robot's ``name`` service (RobotError: not there, or no answer)."""
        return wait_future(link.session.service(name, _async=True), self._call_timeout_s, name)

    def _find_late_life(self, link: _Link) -> None:
        """Look again for ALAutonomousLife when the connect did not find it: a NAOqi still
        starting registers its services one by one, and a robot whose life is not quieted
        moves by itself. Looked for before each wake-up (once a connection: it wakes once)."""
        if "ALAutonomousLife" in link.services:
            return
        try:
            proxy = self._service(link, "ALAutonomousLife")
        except RobotError:
            return  # a robot without it (a simulator): nothing of its own to quiet
        link.services["ALAutonomousLife"] = proxy
        logger.info("the robot's ALAutonomousLife is there now: its own movements go quiet")
        self._quiet_life(link)

    def _quiet_life(self, link: _Link) -> None:
        """Switch Pepper's own movements off (a robot without them is logged, not refused)."""
        if "ALAutonomousLife" not in link.services:
            return
        for ability in QUIET_ABILITIES:
            self._try(link, "ALAutonomousLife", "setAutonomousAbilityEnabled", ability, False)

    def _bring_life_back(self, link: _Link) -> None:
        """The robot's own life as it was before the game (the ``restore_life`` setting)."""
        for ability in QUIET_ABILITIES:
            self._try(link, "ALAutonomousLife", "setAutonomousAbilityEnabled", ability, True)
        if self._life_before is not None:
            self._try(link, "ALAutonomousLife", "setState", self._life_before)
            self._life_before = None

    def _wake(self, link: _Link) -> None:
        """Quiet autonomous life, wake up, stiffen, neutral posture (interruptible)."""
        self._find_late_life(link)
        if "ALAutonomousLife" in link.services:
            state = str(self._call(link, "ALAutonomousLife", "getState"))
            if state != "disabled":
                self._life_before = state  # after a NAOqi restart: the robot's own default
                self._call(link, "ALAutonomousLife", "setState", "disabled", timeout_s=30.0)
        self._call(link, "ALMotion", "wakeUp", timeout_s=30.0)
        self._call(link, "ALMotion", "setStiffnesses", STIFF_CHAINS, [1.0] * len(STIFF_CHAINS))
        self._move(link, plan_move(NEUTRAL_POSTURE, self._angles(link, list(NEUTRAL_POSTURE))))
        link.awake = True

    def _show_page(self, link: _Link) -> None:
        url = self.tablet_url
        if url is None or "ALTabletService" not in link.services:
            return
        try:
            self.show_on_tablet(url)
        except RobotError as exc:
            logger.warning("the tablet does not show %s: %s", url, exc)

    def _drop(self, link: _Link | None) -> None:
        if link is None:
            return
        link.closed.set()
        link.ready = False
        close_session(link.session)
        if link.watcher is not None and link.watcher is not threading.current_thread():
            link.watcher.join(2.0)
        if self._link is link:
            self._link = None

    def _lose(self, link: _Link, reason: str) -> None:
        if link.closed.is_set() or link.lost.is_set():
            return
        link.lost.set()
        logger.warning("lost the robot at %s: %s", self.target.url, reason)

    def _watch(self, link: _Link) -> None:
        """Read the head's touch sensors (signals are unreliable on 2.5); silence = loss."""
        memory = link.services.get("ALMemory")
        before = [False] * len(TOUCH_KEYS)
        while not link.closed.wait(self._poll_s):
            if link.lost.is_set() or memory is None:
                continue
            try:
                values = wait_future(
                    memory.getListData(list(TOUCH_KEYS), _async=True),
                    self._heartbeat_timeout_s,
                    "ALMemory.getListData",
                    abort=link.closed.is_set,
                )
            except CallTimeout as exc:
                self._lose(link, str(exc))
                continue
            except RobotError as exc:
                if not link.closed.is_set() and not link.session.isConnected():
                    self._lose(link, str(exc))
                continue
            now = [bool(v) for v in values]
            for key, was, touched in zip(TOUCH_KEYS, before, now, strict=True):
                if touched and not was:
                    self._touched(key)
            before = now

    def _touched(self, key: str) -> None:
        logger.info("the robot's head was touched (%s)", key)
        for listener in list(self._touch_listeners):
            try:
                listener(key)
            except Exception:
                logger.exception("touch listener failed")

    # ----- calls -----

    def _require(self, *, moves: bool = True) -> _Link:
        """The live link; a moving or sounding call also needs no stop and no interrupt."""
        link = self._link
        if link is None or not link.ready or link.lost.is_set():
            raise RobotError("the robot is not connected")
        if moves and self._halt.is_set():
            raise RobotError("the emergency stop is on")
        if moves and self._cut.is_set():
            raise RobotError("interrupted")
        return link

    def _require_awake(self) -> _Link:
        """The live link of a woken robot: a motion after a motion-free connect wakes it."""
        link = self._require()
        if not link.awake:
            self._wake(link)
        return link

    def _call(
        self,
        link: _Link,
        service: str,
        method: str,
        *args: Any,
        timeout_s: float | None = None,
        interruptible: bool = True,
    ) -> Any:
        """``service.method(*args)``, positional, waited for with a deadline.

        Raises:
            RobotError: a missing service or method, an error from the robot, no answer,
                or the robot lost meanwhile.
        """
        what = f"{service}.{method}"
        proxy = link.services.get(service)
        if proxy is None:
            raise RobotError(f"the robot has no {service} service")
        try:
            future = getattr(proxy, method)(*args, _async=True)
        except (AttributeError, RuntimeError) as exc:
            raise RobotError(f"{what} is not available on this robot: {exc}") from exc

        def halted() -> bool:
            return interruptible and (self._halt.is_set() or self._cut.is_set())

        def abort() -> bool:
            return link.lost.is_set() or halted()

        if halted():
            # The stop or interrupt came between the check and the send: undo at once.
            self._fire(link, INTERRUPT_CALLS, "interrupt")
        try:
            return wait_future(future, timeout_s or self._call_timeout_s, what, abort=abort)
        except RobotError as exc:
            if link.lost.is_set():
                raise RobotError(f"lost the robot during {what}") from exc
            logger.warning("%s", exc)
            raise

    def _try(
        self, link: _Link, service: str, method: str, *args: Any, timeout_s: float = 3.0
    ) -> None:
        try:
            self._call(link, service, method, *args, timeout_s=timeout_s, interruptible=False)
        except RobotError as exc:
            logger.warning("%s", exc)

    def _angles(self, link: _Link, names: list[str]) -> dict[str, float]:
        values = self._call(link, "ALMotion", "getAngles", names, True)
        return {n: float(v) for n, v in zip(names, values, strict=True)}

    def _move(self, link: _Link, plan: MotionPlan) -> None:
        self._call(
            link,
            "ALMotion",
            "angleInterpolation",
            plan.names,
            plan.angles,
            plan.times,
            True,
            timeout_s=plan.duration_s + self._call_timeout_s,
        )

    # ----- the Robot protocol -----

    def speak(self, text: str, language: str) -> None:
        """Say ``text`` with the robot's voice for ``language``; returns when said.

        Raises:
            RobotError: no such voice, or the robot failed or was lost.
        """
        link = self._require()
        voice = LANGUAGES.get(language, language)
        if link.language != voice:
            self._call(link, "ALTextToSpeech", "setLanguage", voice)
            link.language = voice
        timeout = 3 * speech_duration_s(text) + self._call_timeout_s
        self._call(link, "ALTextToSpeech", "say", text, timeout_s=timeout)

    def play_audio(self, path: Path, start_s: float | None, end_s: float | None) -> None:
        """Play a rhyme's sound: from the robot's copy, or streamed from the server.

        Raises:
            RobotError: a span starting mid-song without a copy on the robot (streams cannot
                seek), or the robot failed or was lost.
        """
        link = self._require()
        name = rhyme_audio_name(path)
        start = start_s or 0.0
        duration = end_s - start if end_s is not None else None
        if self._audio_dir is not None:
            where = f"{self._audio_dir}/{name}"
            args: tuple[Any, ...] = (where, start, 1.0, 0.0)
            method = "playFileFromPosition"
        elif start > 0:
            raise RobotError(
                f"{name} from {start:.1f} s: a stream cannot start mid-song; copy the rhymes "
                "to the robot and set its audio folder"
            )
        else:
            args = (f"{self.base_url}/rhymes/{quote(name)}", 1.0, 0.0)
            method = "playWebStream"
        try:
            self._call(
                link,
                "ALAudioPlayer",
                method,
                *args,
                timeout_s=duration if duration is not None else 600.0,
            )
        except CallTimeout:
            if duration is None:
                raise
            self._try(link, "ALAudioPlayer", "stopAll")  # the span is over

    def stop_audio(self) -> None:
        """Cut speech and sound now (allowed while stopped)."""
        link = self._require(moves=False)
        self._try(link, "ALTextToSpeech", "stopAll")
        self._try(link, "ALAudioPlayer", "stopAll")

    def perform_gesture(self, gesture: Gesture, speed: float) -> None:
        """Start the gesture from where the arms are and return at once.

        Raises:
            ValueError: speed not in (0, 1].
            RobotError: the robot refused the motion or was lost.
        """
        link = self._require_awake()
        plan = plan_gesture(gesture, speed, self._angles(link, gesture.names))
        what = "ALMotion.angleInterpolation"
        future = link.services["ALMotion"].angleInterpolation(
            plan.names, plan.angles, plan.times, True, _async=True
        )
        self._started(link, what, future)

    def _started(self, link: _Link, what: str, future: Any) -> None:
        """A motion just sent without waiting: undone if stopped meanwhile, raised if refused.

        Raises:
            RobotError: the robot refused it at once, or was lost.
        """
        if self._halt.is_set() or self._cut.is_set():
            self._fire(link, INTERRUPT_CALLS, "interrupt")  # stopped while it was being sent
        try:
            wait_future(future, REFUSAL_WAIT_S, what, abort=link.lost.is_set)
        except CallTimeout:
            future.addCallback(lambda f: self._log_late_failure(f, what, link))  # moving
        except RobotError as exc:
            logger.warning("%s", exc)
            raise

    def rest(self) -> None:
        """Back to the neutral posture (arms down), still awake; returns when there."""
        link = self._require_awake()
        self._move(link, plan_move(NEUTRAL_POSTURE, self._angles(link, list(NEUTRAL_POSTURE))))

    def look_at(self, yaw: float, pitch: float, speed: float) -> None:
        """Start the head toward (yaw, pitch) with ``ALMotion.setAngles`` and return at once.

        setAngles is NAOqi's reactive joint call: non-blocking, and a new target replaces
        the one being reached with a smooth change of speed (what a follower needs). Its
        fractionMaxSpeed bounds each joint's speed by that fraction of the joint's own top
        speed, so :func:`~server.robot.head.fraction_max_speed` keeps both under the cap.
        ``killAll`` (interrupt, stop) ends its task like any motion's.

        Raises:
            ValueError: a non-finite angle or a speed that is not positive.
            RobotError: the robot refused the motion or was lost.
        """
        target = check_pose(yaw, pitch)
        fraction = fraction_max_speed(speed)
        link = self._require_awake()
        future = link.services["ALMotion"].setAngles(
            list(HEAD_JOINTS), [target.yaw, target.pitch], fraction, _async=True
        )
        self._started(link, "ALMotion.setAngles", future)

    def turn_base(self, angle_rad: float, speed_rad_s: float) -> None:
        """Rotate on the spot: ``ALMotion.moveTo(0, 0, theta, [["MaxVelTheta", speed]])``.

        x and y are always 0 (no translation). ``MaxVelTheta`` is the move config's angular
        speed cap (rad/s on Pepper). A turn cut by an interrupt, the stop, or its own
        deadline is ended with ``stopMove`` (the emergency stop also sends it).

        Raises:
            ValueError: see :func:`server.safety.envelope.check_turn`.
            RobotError: the robot refused, was stopped or lost.
        """
        check_turn(angle_rad, speed_rad_s)
        link = self._require_awake()
        config = [["MaxVelTheta", float(speed_rad_s)]]
        timeout = TURN_SLACK * abs(angle_rad) / speed_rad_s + self._call_timeout_s
        try:
            self._call(
                link, "ALMotion", "moveTo", 0.0, 0.0, float(angle_rad), config, timeout_s=timeout
            )
        except RobotError:
            self._fire(link, STOP_MOVE, "base turn cut")
            raise
        if self._halt.is_set() or self._cut.is_set():
            # The interrupt's killAll may end the call before the base has stopped.
            self._fire(link, STOP_MOVE, "base turn cut")

    def base_heading(self) -> float | None:
        """The base's yaw by its odometry: ``ALMotion.getRobotPosition(True)``'s theta (moves
        nothing; read while stopped too). None when the robot cannot say."""
        try:
            link = self._require(moves=False)
            position = self._call(link, "ALMotion", "getRobotPosition", True, interruptible=False)
            theta = float(position[2])
        except (RobotError, TypeError, ValueError, IndexError) as exc:
            logger.warning("where the base faces is unknown: %s", exc)
            return None
        return theta if math.isfinite(theta) else None

    def play_sound(self, url_path: str, duration_s: float) -> None:
        """Stream one of the server's sounds (``/static/...``) to the robot's speakers.

        Raises:
            RobotError: no address for the server yet, or the robot failed or was lost.
        """
        link = self._require()
        if self.base_url is None:
            raise RobotError(f"cannot play {url_path}: the server's address is not known")
        url = f"{self.base_url}{url_path}"
        timeout = duration_s + self._call_timeout_s
        self._call(link, "ALAudioPlayer", "playWebStream", url, 1.0, 0.0, timeout_s=timeout)

    def show_on_tablet(self, url: str) -> None:
        """Show a web page on the tablet.

        Raises:
            RobotError: no tablet, or it refused.
        """
        link = self._require(moves=False)
        if self._call(link, "ALTabletService", "showWebview", url, interruptible=False) is False:
            raise RobotError(f"the tablet refused to show {url}")
        logger.info("the tablet shows %s", url)

    def hide_tablet(self) -> None:
        """Hide the web page (the tablet shows the robot's own screen again)."""
        link = self._require(moves=False)
        self._call(link, "ALTabletService", "hideWebview", interruptible=False)

    def interrupt(self) -> None:
        """Cut speech and sound and kill the gesture now, without waiting (any thread).

        The call in progress stops waiting at once; calls refuse until the worker's next
        :meth:`clear_interrupt`.
        """
        self._cut.set()
        link = self._link
        if link is not None and not link.closed.is_set():
            self._fire(link, INTERRUPT_CALLS, "interrupt")

    def clear_interrupt(self) -> None:
        """Accept calls again after an interrupt (the worker calls it before each call)."""
        self._cut.clear()

    def emergency_stop(self) -> StopReport:
        """Latch, kill every motion task, cut speech and sound; report the robot's answer.

        Sent whenever a qi session exists, even one the heartbeat gave up on (a motion may
        still be running there). Waits at most ``stop_ack_timeout_s`` for the answers, on
        this thread, without waiting for the call in progress. The arms stay stiff where
        they stopped: nothing moves again until the stop is released and a motion is asked.

        Returns:
            Acknowledged when ALMotion.killAll was answered without error.
        """
        self._halt.set()
        self._cut.set()
        link = self._link
        if link is None or link.closed.is_set():
            return StopReport(False, f"{UNREACHABLE} (not connected)")
        futures = self._fire(link, STOP_CALLS, "emergency stop")
        # Pepper's own movements too (fired, not waited for: killAll is the acknowledgement).
        fire_quiet_life(link.services.get("ALAutonomousLife"), "emergency stop")
        deadline = time.monotonic() + self._stop_ack_timeout_s
        answered: dict[str, bool] = {}
        for what, future in futures.items():
            try:
                wait_future(future, max(0.0, deadline - time.monotonic()), what)
                answered[what] = True
            except RobotError as exc:
                logger.warning("emergency stop: %s", exc)
                answered[what] = False
        if answered.get("ALMotion.killAll"):
            missed = [w for w, ok in answered.items() if not ok]
            note = f" ({', '.join(missed)} unanswered)" if missed else ""
            return StopReport(True, f"the robot has stopped{note}")
        return StopReport(False, f"{UNREACHABLE} (it did not answer the stop)")

    def release_stop(self) -> None:
        """Clear the stop's latch. Moves nothing: the next motion call wakes the robot."""
        self._halt.clear()
        self._cut.clear()

    def _fire(self, link: _Link, calls: tuple[tuple[str, str], ...], why: str) -> dict[str, Any]:
        """Send argument-less calls without waiting; their futures, by "Service.method"."""
        futures: dict[str, Any] = {}
        for service, method in calls:
            proxy = link.services.get(service)
            if proxy is None:
                continue
            what = f"{service}.{method}"
            try:
                futures[what] = getattr(proxy, method)(_async=True)
            except Exception as exc:
                logger.warning("%s: %s failed: %s", why, what, exc)
        return futures

    @staticmethod
    def _log_late_failure(future: Any, what: str, link: _Link) -> None:
        if link.closed.is_set() or link.lost.is_set():
            return  # cut short by a disconnection, already reported
        try:
            if future.hasError():
                logger.warning("%s failed: %s", what, future.error())
        except Exception as exc:
            logger.debug("%s: %s", what, exc)
