"""`comptine serve`: flags over settings, and a clear refusal for what cannot start."""

from __future__ import annotations

import argparse

import pytest

from server.cli import build_parser
from server.commands.serve import check, run, settings_from_args
from server.robot.backends.naoqi.config import NaoqiRobotConfig


def _args(*argv: str) -> argparse.Namespace:
    return build_parser().parse_args(["serve", *argv])


def test_flags_override_the_settings() -> None:
    settings = settings_from_args(
        _args("--camera", "webcam:1", "--port", "8123", "--host", "0.0.0.0")
    )
    assert (settings.camera.spec, settings.port, settings.host) == ("webcam:1", 8123, "0.0.0.0")
    assert settings.robot.type == "sim"


def test_a_robot_url_means_a_real_robot() -> None:
    settings = settings_from_args(_args("--robot-url", "tcp://10.0.0.7:9559"))
    assert isinstance(settings.robot, NaoqiRobotConfig)
    assert settings.robot.url == "tcp://10.0.0.7:9559"


def test_the_defaults_can_start() -> None:
    assert check(settings_from_args(_args())) is None


def test_a_bad_camera_or_robot_is_refused_with_a_sentence(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert run(_args("--camera", "telescope")) == 2
    assert "camera: unknown camera 'telescope': use sim-child" in capsys.readouterr().err
    assert run(_args("--robot-url", "http://x")) == 2
    assert "not a NAOqi address" in capsys.readouterr().err
    assert run(_args("--camera", "naoqi")) == 2
    assert "needs --robot naoqi" in capsys.readouterr().err
    assert run(_args("--port", "70000")) == 2
    assert "port" in capsys.readouterr().err
