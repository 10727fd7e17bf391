"""A fake Pepper: NAOqi's services on loopback over the real qi protocol, in its own process.

Run ``python tests/robot/fake_naoqi.py [--port N] [--video PATH] [--speech-scale X]``; it
prints ``URL tcp://127.0.0.1:PORT`` on stdout once it serves, and stops when its stdin
closes. Services keep NAOqi 2.5's names, method names and positional argument order;
blocking calls last as long as on the robot (``angleInterpolation`` for its keyframe times,
``say`` for the time to speak it, scaled by ``--speech-scale``). The ``FakeControl`` service
lets a test read every call (service, method, args, wall-clock time) and how each blocking
call ended (in full or cut by a stop), make a method fail, touch the head, or make the robot
vanish: at once, after a delay, or a chosen time into the next call of a method (the process
exits inside the blocking call, like a robot losing power mid-sentence).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar, cast

os.environ.setdefault("QI_EVENTLOOP_THREAD_COUNT", "16")  # blocking calls must not starve stops

import cv2
import numpy as np
import qi

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # run as a script: find `server`
from server.safety.envelope import NEUTRAL_POSTURE  # noqa: E402

logger = logging.getLogger(__name__)

F = TypeVar("F", bound=Callable[..., Any])


def bind(returns: Any, params: Any) -> Callable[[F], F]:
    """``qi.bind`` with a type: the signature qi serves (positional arguments only)."""
    return cast(Callable[[F], F], qi.bind(returns, params))


AUDIO_S = 0.5  # how long every fake sound lasts
K_RGB = 11
K_YUV422 = 9
SIZES = {0: (160, 120), 1: (320, 240), 2: (640, 480)}


class Recorder:
    """Every call the fake robot received, and the failures it was told to give."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.calls: list[dict[str, Any]] = []
        self.ends: list[dict[str, Any]] = []
        self.failures: dict[str, str] = {}
        self.deaths: dict[str, float] = {}  # "Service.method" -> seconds into its next call

    def record(self, service: str, method: str, *args: Any) -> None:
        """Log the call; raise if the test asked this method to fail; arm a death."""
        what = f"{service}.{method}"
        entry = {"service": service, "method": method, "args": _plain(args), "t": time.time()}
        with self.lock:
            self.calls.append(entry)
            message = self.failures.get(what)
            death = self.deaths.pop(what, None)
        if death is not None:
            die_in(death)
        if message is not None:
            raise RuntimeError(message)

    def ended(self, service: str, method: str, *, cut: bool) -> None:
        """Log the end of a blocking call: in full, or cut short by a stop."""
        entry = {"service": service, "method": method, "cut": cut, "t": time.time()}
        with self.lock:
            self.ends.append(entry)


def die_in(seconds: float) -> None:
    """Exit the process ``seconds`` from now, whatever it is doing (no goodbye)."""
    threading.Timer(max(0.0, seconds), os._exit, [0]).start()


def _plain(value: Any) -> Any:
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (bytes, bytearray)):
        return f"<{len(value)} bytes>"
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value
    return str(value)


class _Stoppable:
    """Blocking calls wait on an event that the stop calls set."""

    def __init__(self, rec: Recorder, name: str) -> None:
        self.rec = rec
        self.name = name
        self.interrupt = threading.Event()

    def _block(self, seconds: float, method: str) -> None:
        self.interrupt.clear()
        cut = self.interrupt.wait(max(0.0, seconds))
        self.rec.ended(self.name, method, cut=cut)


@qi.multiThreaded()
class Motion(_Stoppable):
    def __init__(self, rec: Recorder, rest_s: float = 0.2) -> None:
        super().__init__(rec, "ALMotion")
        self.rest_s = rest_s  # how long going to rest takes (a real Pepper's: seconds)
        self.angles: dict[str, float] = {}
        self.awake = False
        self.base_stop = threading.Event()  # set by stopMove and killAll: ends a move
        self.theta = 0.0  # the base's yaw by odometry
        self.turning: tuple[float, float, float] | None = None  # (start, seconds, angle)

    @bind(qi.Void, [])
    def wakeUp(self) -> None:  # noqa: N802
        self.rec.record(self.name, "wakeUp")
        time.sleep(0.2)
        self.awake = True

    @bind(qi.Void, [])
    def rest(self) -> None:
        """Goes to rest for ``rest_s`` (a motion: killAll cuts it)."""
        self.rec.record(self.name, "rest")
        self._block(self.rest_s, "rest")
        self.awake = False

    @bind(qi.Void, [qi.Dynamic, qi.Dynamic])
    def setStiffnesses(self, names: Any, stiffnesses: Any) -> None:  # noqa: N802
        self.rec.record(self.name, "setStiffnesses", names, stiffnesses)

    @bind(qi.List(qi.Float), [qi.Dynamic, qi.Bool])
    def getAngles(self, names: Any, use_sensors: bool) -> list[float]:  # noqa: N802
        self.rec.record(self.name, "getAngles", names, use_sensors)
        joints = [names] if isinstance(names, str) else list(names)
        return [self.angles.get(j, NEUTRAL_POSTURE.get(j, 0.0)) for j in joints]

    @bind(qi.Void, [qi.Dynamic, qi.Dynamic, qi.Dynamic, qi.Bool])
    def angleInterpolation(self, names: Any, angles: Any, times: Any, absolute: bool) -> None:  # noqa: N802
        self.rec.record(self.name, "angleInterpolation", names, angles, times, absolute)
        if not self.awake:
            raise RuntimeError("ALMotion: the robot is not awake")
        self._block(max(t[-1] for t in times), "angleInterpolation")
        for joint, keys in zip(names, angles, strict=True):
            self.angles[joint] = float(keys[-1])

    @bind(qi.Void, [qi.Dynamic, qi.Dynamic, qi.Float])
    def angleInterpolationWithSpeed(self, names: Any, angles: Any, speed: float) -> None:  # noqa: N802
        self.rec.record(self.name, "angleInterpolationWithSpeed", names, angles, speed)
        self._block(0.3, "angleInterpolationWithSpeed")

    @bind(qi.Void, [qi.Dynamic, qi.Dynamic, qi.Float])
    def setAngles(self, names: Any, angles: Any, fraction: float) -> None:  # noqa: N802
        # Non-blocking on the robot too: the joints head there at fraction x their top speed.
        self.rec.record(self.name, "setAngles", names, angles, fraction)
        if not self.awake:
            raise RuntimeError("ALMotion: the robot is not awake")
        joints = [names] if isinstance(names, str) else list(names)
        values = [angles] if isinstance(angles, (int, float)) else list(angles)
        for joint, value in zip(joints, values, strict=True):
            self.angles[joint] = float(value)

    @bind(qi.Void, [qi.Float, qi.Float, qi.Float, qi.Dynamic])
    def moveTo(self, x: float, y: float, theta: float, config: Any) -> None:  # noqa: N802
        """Lasts |theta| / MaxVelTheta (rad/s, 0.5 when not given) plus |x, y| at 0.35 m/s."""
        self.rec.record(self.name, "moveTo", x, y, theta, config)
        if not self.awake:
            raise RuntimeError("ALMotion: the robot is not awake")
        speed = {str(k): float(v) for k, v in config}.get("MaxVelTheta", 0.5)
        self.base_stop.clear()
        took = abs(theta) / speed + (x * x + y * y) ** 0.5 / 0.35
        started = time.monotonic()
        self.turning = (started, took, float(theta))
        cut = self.base_stop.wait(took)
        # The odometry: the part of the turn the base made before it was stopped.
        self.theta += self._turned(time.monotonic())
        self.turning = None
        self.rec.ended(self.name, "moveTo", cut=cut)

    def _turned(self, now: float) -> float:
        if self.turning is None:
            return 0.0
        started, took, theta = self.turning
        return theta if took <= 0 else theta * min(1.0, (now - started) / took)

    @bind(qi.List(qi.Float), [qi.Bool])
    def getRobotPosition(self, use_sensors: bool) -> list[float]:  # noqa: N802
        """[x, y, theta] by odometry: theta counts every turn made, mid-turn too."""
        del use_sensors
        with self.rec.lock:
            failure = self.rec.failures.get("ALMotion.getRobotPosition")
        if failure is not None:
            raise RuntimeError(failure)
        return [0.0, 0.0, self.theta + self._turned(time.monotonic())]

    @bind(qi.Void, [qi.Float, qi.Float, qi.Float])
    def moveToward(self, x: float, y: float, theta: float) -> None:  # noqa: N802
        self.rec.record(self.name, "moveToward", x, y, theta)

    @bind(qi.Void, [])
    def killAll(self) -> None:  # noqa: N802
        self.rec.record(self.name, "killAll")
        self.interrupt.set()
        self.base_stop.set()

    @bind(qi.Void, [])
    def stopMove(self) -> None:  # noqa: N802
        self.rec.record(self.name, "stopMove")
        self.base_stop.set()


@qi.multiThreaded()
class TextToSpeech(_Stoppable):
    def __init__(self, rec: Recorder, scale: float) -> None:
        super().__init__(rec, "ALTextToSpeech")
        self.scale = scale
        self.language = "English"

    @bind(qi.Void, [qi.String])
    def setLanguage(self, language: str) -> None:  # noqa: N802
        self.rec.record(self.name, "setLanguage", language)
        if language not in ("French", "English"):
            raise RuntimeError(f"ALTextToSpeech: language {language} is not installed")
        self.language = language

    @bind(qi.String, [])
    def getLanguage(self) -> str:  # noqa: N802
        return self.language

    @bind(qi.Void, [qi.String])
    def say(self, text: str) -> None:
        self.rec.record(self.name, "say", text)
        self._block((0.4 + len(text) / 12.0) * self.scale, "say")

    @bind(qi.Void, [])
    def stopAll(self) -> None:  # noqa: N802
        self.rec.record(self.name, "stopAll")
        self.interrupt.set()


@qi.multiThreaded()
class AudioPlayer(_Stoppable):
    def __init__(self, rec: Recorder) -> None:
        super().__init__(rec, "ALAudioPlayer")

    @bind(qi.Void, [qi.String, qi.Float, qi.Float])
    def playWebStream(self, url: str, volume: float, pan: float) -> None:  # noqa: N802
        self.rec.record(self.name, "playWebStream", url, volume, pan)
        self._block(AUDIO_S, "playWebStream")

    @bind(qi.Int32, [qi.String])
    def playFile(self, path: str) -> int:  # noqa: N802
        self.rec.record(self.name, "playFile", path)
        self._block(AUDIO_S, "playFile")
        return 1

    @bind(qi.Void, [qi.String, qi.Float, qi.Float, qi.Float])
    def playFileFromPosition(self, path: str, position: float, volume: float, pan: float) -> None:  # noqa: N802
        self.rec.record(self.name, "playFileFromPosition", path, position, volume, pan)
        self._block(AUDIO_S, "playFileFromPosition")

    @bind(qi.Void, [])
    def stopAll(self) -> None:  # noqa: N802
        self.rec.record(self.name, "stopAll")
        self.interrupt.set()


@qi.multiThreaded()
class TabletService:
    def __init__(self, rec: Recorder) -> None:
        self.rec = rec

    @bind(qi.Bool, [qi.String])
    def showWebview(self, url: str) -> bool:  # noqa: N802
        self.rec.record("ALTabletService", "showWebview", url)
        return True

    @bind(qi.Bool, [])
    def hideWebview(self) -> bool:  # noqa: N802
        self.rec.record("ALTabletService", "hideWebview")
        return True

    @bind(qi.String, [])
    def robotIp(self) -> str:  # noqa: N802
        return "198.18.0.1"


@qi.multiThreaded()
class Memory:
    def __init__(self, rec: Recorder) -> None:
        self.rec = rec
        self.data: dict[str, Any] = {}

    @bind(qi.Dynamic, [qi.String])
    def getData(self, key: str) -> Any:  # noqa: N802
        # Not recorded: the backend polls the head sensors ten times a second.
        return self.data.get(key, 0.0)

    @bind(qi.Dynamic, [qi.List(qi.String)])
    def getListData(self, keys: list[str]) -> Any:  # noqa: N802
        with self.rec.lock:
            failure = self.rec.failures.get("ALMemory.getListData")
        if failure is not None:
            raise RuntimeError(failure)
        return [self.data.get(k, 0.0) for k in keys]


@qi.multiThreaded()
class AutonomousLife:
    def __init__(self, rec: Recorder) -> None:
        self.rec = rec
        self.state = "solitary"
        # A Pepper as it boots: its own movements on.
        self.abilities = dict.fromkeys(
            ("BasicAwareness", "BackgroundMovement", "ListeningMovement", "SpeakingMovement"), True
        )

    @bind(qi.String, [])
    def getState(self) -> str:  # noqa: N802
        self.rec.record("ALAutonomousLife", "getState")
        return self.state

    @bind(qi.Void, [qi.String])
    def setState(self, state: str) -> None:  # noqa: N802
        self.rec.record("ALAutonomousLife", "setState", state)
        self.state = state

    @bind(qi.Void, [qi.String, qi.Bool])
    def setAutonomousAbilityEnabled(self, ability: str, enabled: bool) -> None:  # noqa: N802
        self.rec.record("ALAutonomousLife", "setAutonomousAbilityEnabled", ability, enabled)
        self.abilities[ability] = bool(enabled)


@qi.multiThreaded()
class VideoDevice:
    """Frames of a video file (looped), or a moving gradient without one."""

    def __init__(self, rec: Recorder, video: str | None) -> None:
        self.rec = rec
        self.video = video
        self.cap: Any = None
        self.lock = threading.Lock()
        self.subscribers: dict[str, tuple[int, int, int]] = {}
        self.count = 0

    @bind(qi.String, [qi.String, qi.Int32, qi.Int32, qi.Int32, qi.Int32])
    def subscribeCamera(self, name: str, camera: int, resolution: int, space: int, fps: int) -> str:  # noqa: N802
        self.rec.record("ALVideoDevice", "subscribeCamera", name, camera, resolution, space, fps)
        if len([s for s in self.subscribers if s.startswith(name)]) >= 6:
            raise RuntimeError(f"ALVideoDevice: {name} is subscribed 6 times already")
        handle = f"{name}_{self.count}"
        self.count += 1
        self.subscribers[handle] = (camera, resolution, space)
        return handle

    @bind(qi.Bool, [qi.String])
    def unsubscribe(self, handle: str) -> bool:
        self.rec.record("ALVideoDevice", "unsubscribe", handle)
        return self.subscribers.pop(handle, None) is not None

    @bind(qi.List(qi.String), [])
    def getSubscribers(self) -> list[str]:  # noqa: N802
        self.rec.record("ALVideoDevice", "getSubscribers")
        return list(self.subscribers)

    @bind("(iiiiiiriffff)", [qi.String])
    def getImageRemote(self, handle: str) -> list[Any]:  # noqa: N802
        # Not recorded (30 calls a second); an unknown handle fails like the robot's.
        if handle not in self.subscribers:
            raise RuntimeError(f"ALVideoDevice: no subscriber {handle}")
        camera, resolution, space = self.subscribers[handle]
        width, height = SIZES.get(resolution, (640, 480))
        image = self._frame(width, height)
        layers = 3
        if space == K_RGB:
            image = cv2.cvtColor(image, cv2.COLOR_BGR2RGB)
        elif space == K_YUV422:
            image, layers = _yuyv(image), 2
        now = time.time()
        sec, usec = int(now), int((now % 1) * 1e6)
        return [
            width,
            height,
            layers,
            space,
            sec,
            usec,
            bytearray(image.tobytes()),
            camera,
            0.5,
            0.4,
            -0.5,
            -0.4,
        ]

    def _frame(self, width: int, height: int) -> np.ndarray[Any, Any]:
        with self.lock:
            if self.video is not None:
                if self.cap is None:
                    self.cap = cv2.VideoCapture(self.video)
                ok, image = self.cap.read()
                if not ok:
                    self.cap.set(cv2.CAP_PROP_POS_FRAMES, 0)
                    ok, image = self.cap.read()
                if ok:
                    return np.asarray(cv2.resize(image, (width, height)), dtype=np.uint8)
            shade = int(time.time() * 50) % 256
            return np.full((height, width, 3), shade, dtype=np.uint8)


def _yuyv(bgr: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    """BGR to the camera's YUV422 (Y0 U Y1 V: each pixel pair shares U and V)."""
    yuv = cv2.cvtColor(bgr, cv2.COLOR_BGR2YUV).astype(np.uint16)
    out = np.empty((*bgr.shape[:2], 2), np.uint8)
    out[:, :, 0] = yuv[:, :, 0]
    out[:, 0::2, 1] = (yuv[:, 0::2, 1] + yuv[:, 1::2, 1]) // 2
    out[:, 1::2, 1] = (yuv[:, 0::2, 2] + yuv[:, 1::2, 2]) // 2
    return out


@qi.multiThreaded()
class FakeControl:
    """What the test drives the fake with."""

    def __init__(self, rec: Recorder, memory: Memory) -> None:
        self.rec = rec
        self.memory = memory

    @bind(qi.String, [])
    def calls(self) -> str:
        with self.rec.lock:
            return json.dumps(self.rec.calls)

    @bind(qi.String, [])
    def ends(self) -> str:
        with self.rec.lock:
            return json.dumps(self.rec.ends)

    @bind(qi.Void, [])
    def clear(self) -> None:
        with self.rec.lock:
            self.rec.calls.clear()
            self.rec.ends.clear()

    @bind(qi.Void, [qi.String, qi.String])
    def fail(self, method: str, message: str) -> None:
        with self.rec.lock:
            if message:
                self.rec.failures[method] = message
            else:
                self.rec.failures.pop(method, None)

    @bind(qi.Void, [qi.String, qi.Float])
    def setData(self, key: str, value: float) -> None:  # noqa: N802
        self.memory.data[key] = value

    @bind(qi.Void, [])
    def vanish(self) -> None:
        # Like a robot that loses power: no goodbye, the connections just drop.
        die_in(0.05)

    @bind(qi.Void, [qi.Float])
    def vanishIn(self, seconds: float) -> None:  # noqa: N802
        die_in(seconds)

    @bind(qi.Void, [qi.String, qi.Float])
    def vanishDuring(self, method: str, seconds: float) -> None:  # noqa: N802
        """Exit ``seconds`` after the next call of ``Service.method`` starts."""
        with self.rec.lock:
            self.rec.deaths[method] = seconds


def serve(
    port: int, video: str | None, speech_scale: float, rest_s: float = 0.2, life_after: float = 0.0
) -> None:
    """Serve the fake robot until stdin closes (ALAutonomousLife ``life_after`` s late)."""
    qi.logging.setLevel(qi.logging.LogLevel.Error)
    rec = Recorder()
    memory = Memory(rec)
    session = qi.Session()
    session.listenStandalone(f"tcp://127.0.0.1:{port}")
    services: dict[str, Any] = {
        "ALMotion": Motion(rec, rest_s),
        "ALTextToSpeech": TextToSpeech(rec, speech_scale),
        "ALAudioPlayer": AudioPlayer(rec),
        "ALTabletService": TabletService(rec),
        "ALMemory": memory,
        "ALAutonomousLife": AutonomousLife(rec),
        "ALVideoDevice": VideoDevice(rec, video),
        "FakeControl": FakeControl(rec, memory),
    }
    life = services.pop("ALAutonomousLife")
    for name, service in services.items():
        session.registerService(name, service)
    if life_after > 0:  # a NAOqi still starting: this one comes later
        threading.Timer(life_after, session.registerService, ("ALAutonomousLife", life)).start()
    else:
        session.registerService("ALAutonomousLife", life)
    url = next(e for e in session.endpoints() if e.startswith("tcp://127.0.0.1"))
    print(f"URL {url}", flush=True)
    try:
        sys.stdin.read()
    finally:
        session.close()
    os._exit(0)  # qi's threads can abort a normal interpreter exit


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=0)
    parser.add_argument("--video", default=None)
    parser.add_argument("--speech-scale", type=float, default=1.0)
    parser.add_argument("--rest-s", type=float, default=0.2, help="how long ALMotion.rest takes")
    parser.add_argument("--life-after", type=float, default=0.0, help="ALAutonomousLife late, s")
    args = parser.parse_args()
    serve(args.port, args.video, args.speech_scale, args.rest_s, args.life_after)


if __name__ == "__main__":
    main()
