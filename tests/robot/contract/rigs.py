"""One rig per robot backend: the backend built from its config the way the server builds it,
aimed at a fake of what is outside the project (nothing for the simulated robot; the fake
Pepper over qi on loopback for NAOqi), and a way to see what reached the robot.

A new backend adds its rig here (docs/backends.md); the contract suite
(tests/robot/contract/test_backends.py) runs every rig and fails, naming the backend, when a
registered backend has none.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager
from dataclasses import dataclass, field
from typing import Any

from server.robot.backends.base import Robot, RobotWiring
from server.robot.backends.sim.config import SimRobotConfig


@dataclass
class Rig:
    """A backend under test.

    Attributes:
        robot: built, not connected.
        actions: what reached the robot so far that moves it or makes a sound (one string a
            call, in order; a backend's own names).
        cut_off: makes the robot unreachable (it vanishes): calls then raise ``RobotError``.
    """

    robot: Robot
    actions: Callable[[], list[str]]
    cut_off: Callable[[], None]
    notes: dict[str, Any] = field(default_factory=dict)


@contextmanager
def sim_rig() -> Iterator[Rig]:
    """The simulated robot: what it does is what it publishes for the pages to draw."""
    events: list[dict[str, Any]] = []

    def publish(topic: str, payload: dict[str, Any]) -> None:
        if topic == "robot":
            events.append(payload)

    robot = SimRobotConfig(time_scale=0.0).build(RobotWiring(publish))
    quiet = {"stop", "stop_audio", "tablet"}  # a stop moves nothing; the tablet is a page

    def actions() -> list[str]:
        return [str(e["action"]) for e in list(events) if e.get("action") not in quiet]

    def cut_off() -> None:
        robot.set_reachable(False)  # type: ignore[attr-defined]  # the sim's own switch

    yield Rig(robot, actions, cut_off)


# What moves Pepper or makes it sound, as the fake Pepper logs its calls.
NAOQI_MOVING = {
    "ALMotion.wakeUp",
    "ALMotion.rest",
    "ALMotion.setStiffnesses",
    "ALMotion.angleInterpolation",
    "ALMotion.setAngles",
    "ALMotion.moveTo",
    "ALMotion.move",
    "ALAutonomousLife.setState",
    "ALTextToSpeech.say",
    "ALAudioPlayer.playWebStream",
    "ALAudioPlayer.playFileFromPosition",
    "ALAudioPlayer.playFile",
}


@contextmanager
def naoqi_rig() -> Iterator[Rig]:
    """Pepper over NAOqi, against the fake Pepper in a process of its own."""
    from server.robot.backends.naoqi.config import NaoqiRobotConfig
    from tests.robot.fakenaoqi import running_fake

    with running_fake() as fake:
        robot = NaoqiRobotConfig(url=fake.url).build(RobotWiring(lambda *_: None))

        def actions() -> list[str]:
            names = (f"{c['service']}.{c['method']}" for c in fake.calls())
            return [name for name in names if name in NAOQI_MOVING]

        try:
            yield Rig(robot, actions, fake.kill, {"fake": fake})
        finally:
            robot.disconnect()


RIGS: dict[str, Callable[[], AbstractContextManager[Rig]]] = {
    "sim": sim_rig,
    "naoqi": naoqi_rig,
}
"""Each backend's rig, by the backend's ``type``."""
