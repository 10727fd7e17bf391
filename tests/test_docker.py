"""What can be checked of the Docker image without a Docker engine."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import yaml

from server.cli import build_parser
from server.commands.serve import settings_from_args
from server.config import Settings
from server.paths import REPO_ROOT
from server.robot.backends.naoqi.config import NaoqiRobotConfig

DOCKER = REPO_ROOT / "docker"


def dockerfile() -> str:
    return (DOCKER / "Dockerfile").read_text(encoding="utf-8")


def test_the_image_command_is_a_valid_serve_command() -> None:
    match = re.search(r"^CMD (\[.*\])$", dockerfile(), re.MULTILINE)
    assert match, "the Dockerfile has no exec-form CMD"
    argv = json.loads(match.group(1))
    assert argv[0] == "comptine"
    args = build_parser().parse_args(argv[1:])
    assert args.handler == "serve:run"
    assert settings_from_args(args).host == "0.0.0.0"  # the tablet must reach it


def test_the_image_copies_what_exists_and_installs_the_robot_extra() -> None:
    text = dockerfile()
    assert text.startswith("#") and "FROM python:3.11-slim" in text
    sources = [n for m in re.findall(r"^COPY (.+)$", text, re.MULTILINE) for n in m.split()[:-1]]
    assert "server" in sources and "rhymes" in sources
    for name in sources:
        assert (REPO_ROOT / name).exists(), f"COPY {name}: not in the repository"
    assert "'.[naoqi]'" in text
    assert "naoqi" in (REPO_ROOT / "pyproject.toml").read_text(encoding="utf-8")


def test_the_image_installs_the_locked_versions_with_the_robot_extra() -> None:
    text = dockerfile()
    assert "pip install --require-hashes --no-deps -r requirements/runtime.txt" in text
    assert "--no-deps --no-build-isolation -e '.[naoqi]'" in text
    lock = (REPO_ROOT / "requirements" / "runtime.txt").read_text(encoding="utf-8")
    pins = dict(re.findall(r"^([a-z0-9_.-]+)==([^\s;]+)", lock, re.MULTILINE))
    # The robot's bindings, the server and the build backend the editable install needs.
    assert {"qi", "uvicorn", "setuptools"} <= pins.keys()
    assert "pytest" not in pins  # the image carries no test tools
    dev = (REPO_ROOT / "requirements" / "dev.txt").read_text(encoding="utf-8")
    dev_pins = dict(re.findall(r"^([a-z0-9_.-]+)==([^\s;]+)", dev, re.MULTILINE))
    # Compiled against the dev lock (`make lock`): the image runs what the tests ran.
    for name, version in pins.items():
        assert dev_pins.get(name) == version, (name, version, dev_pins.get(name))


def test_compose_serves_port_8000_keeps_data_and_points_at_the_robot(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    compose = yaml.safe_load((DOCKER / "compose.yaml").read_text(encoding="utf-8"))
    service = compose["services"]["comptine"]
    assert (DOCKER / service["build"]["context"] / service["build"]["dockerfile"]).is_file()
    assert "8000:8000" in service["ports"]
    host_dir, container_dir = service["volumes"][0].split(":")
    assert container_dir == service["environment"]["COMPTINE_DATA_DIR"] == "/data"
    assert (DOCKER / host_dir).resolve() == REPO_ROOT / "data"  # git-ignored
    for key, value in service["environment"].items():
        default = re.sub(r"\$\{\w+:-([^}]*)\}", r"\1", str(value))
        monkeypatch.setenv(key, default)
    settings = Settings()
    assert isinstance(settings.robot, NaoqiRobotConfig)
    assert settings.robot.url == "tcp://192.168.1.10:9559"
    assert settings.robot.tablet_base_url == "http://192.168.1.20:8000"
    assert settings.data_dir == Path("/data") and settings.camera.spec == "naoqi"
