"""Settings: defaults, COMPTINE_* variables, the robot union, and the base URL guess."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from server.config import Settings, get_settings
from server.robot.backends.naoqi.config import NaoqiRobotConfig
from server.robot.backends.sim.config import SimRobotConfig


def test_the_defaults_are_the_embedded_demo_and_private(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ("COMPTINE_ROBOT__TYPE", "COMPTINE_CAMERA", "COMPTINE_ALLOW_IMAGES"):
        monkeypatch.delenv(name, raising=False)
    settings = Settings()
    assert (settings.host, settings.port) == ("127.0.0.1", 8000)
    assert isinstance(settings.robot, SimRobotConfig)
    assert settings.camera.spec == "sim-child"
    assert settings.classifier == "mains-en-lair"
    assert (settings.confidence_threshold, settings.hold_s, settings.response_window_s) == (
        0.5,
        0.5,
        8.0,
    )
    assert settings.allow_images is False
    assert settings.base_url() == "http://127.0.0.1:8000"


def test_environment_variables_choose_a_real_robot(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COMPTINE_ROBOT__TYPE", "naoqi")
    monkeypatch.setenv("COMPTINE_ROBOT__URL", "tcp://10.0.0.7:9559")
    monkeypatch.setenv("COMPTINE_ROBOT__PASSWORD", "s3cret")
    monkeypatch.setenv("COMPTINE_PORT", "9000")
    monkeypatch.setenv("COMPTINE_ALLOW_IMAGES", "true")
    settings = Settings()
    assert isinstance(settings.robot, NaoqiRobotConfig)
    assert settings.robot.url == "tcp://10.0.0.7:9559"
    assert "s3cret" not in repr(settings)
    assert settings.port == 9000 and settings.allow_images is True


@pytest.mark.parametrize(
    ("env", "camera", "estimator"),
    [
        ({"COMPTINE_CAMERA": "webcam:2"}, "webcam:2", "blazepose"),
        (
            {"COMPTINE_CAMERA__KIND": "url", "COMPTINE_CAMERA__URL": "rtsp://cam/s"},
            "url:rtsp://cam/s",
            "blazepose",
        ),
        ({"COMPTINE_ESTIMATOR": "/models/rtmpose.onnx"}, "sim-child", "onnx-topdown"),
        (
            {"COMPTINE_ESTIMATOR__TYPE": "blazepose", "COMPTINE_ESTIMATOR__THREADS": "1"},
            "sim-child",
            "blazepose",
        ),
    ],
)
def test_a_device_is_set_by_its_shorthand_or_by_its_fields(
    monkeypatch: pytest.MonkeyPatch, env: dict[str, str], camera: str, estimator: str
) -> None:
    """The camera and the estimator are discriminated unions, like the robot: a spec string
    is their shorthand, parsed as the settings are read; their fields set them in full."""
    for name in ("COMPTINE_CAMERA", "COMPTINE_ESTIMATOR"):
        monkeypatch.delenv(name, raising=False)
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    settings = Settings()
    assert (settings.camera.spec, settings.estimator.type) == (camera, estimator)


def test_a_bad_device_spec_is_refused_with_the_reason(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COMPTINE_CAMERA", "kinect")
    with pytest.raises(ValidationError, match="unknown camera 'kinect': use sim-child"):
        Settings()
    monkeypatch.setenv("COMPTINE_CAMERA", "sim-child")
    monkeypatch.setenv("COMPTINE_ESTIMATOR", "openpose")
    with pytest.raises(ValidationError, match="unknown pose model 'openpose'"):
        Settings()


def test_a_bad_value_names_the_field(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COMPTINE_ROBOT__TYPE", "r2d2")
    with pytest.raises(ValidationError, match="robot"):
        Settings()
    monkeypatch.delenv("COMPTINE_ROBOT__TYPE")
    with pytest.raises(ValidationError, match="confidence_threshold"):
        Settings(confidence_threshold=1.5)


def test_every_setting_documents_itself() -> None:
    for name, field in Settings.model_fields.items():
        assert field.title and field.description, name


def test_the_base_url_for_a_robot_on_the_lan() -> None:
    assert Settings(host="0.0.0.0", port=8080).base_url() == "http://127.0.0.1:8080"
    assert Settings(public_base_url="http://192.168.1.20:8000/").base_url() == (
        "http://192.168.1.20:8000"
    )


def test_get_settings_reads_once() -> None:
    get_settings.cache_clear()
    try:
        assert get_settings() is get_settings()
    finally:
        get_settings.cache_clear()
