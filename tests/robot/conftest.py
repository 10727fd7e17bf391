"""The fake Pepper (tests/robot/fake_naoqi.py, over qi on loopback) as fixtures.

A module that wants Pepper to speak at its real pace (speech long enough to be cut) sets
``FAKE_SPEECH_SCALE = 1.0``; the default is a fiftieth of it.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from tests.robot.fakenaoqi import FakeNaoqi, robot_for, running_fake


@pytest.fixture
def fake(request: pytest.FixtureRequest) -> Iterator[FakeNaoqi]:
    """A started fake Pepper, closed after the test."""
    speech_scale = float(getattr(request.module, "FAKE_SPEECH_SCALE", 0.02))
    with running_fake(speech_scale=speech_scale) as robot:
        yield robot


@pytest.fixture
def pepper(fake: FakeNaoqi) -> Iterator[Any]:
    """A NAOqi backend connected to the fake (a ``NaoqiRobot``), disconnected after the test."""
    robot = robot_for(fake)
    robot.connect()
    try:
        yield robot
    finally:
        robot.disconnect()
