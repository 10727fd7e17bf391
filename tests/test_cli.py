"""The `comptine` entry point as a shell user runs it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from server.paths import REPO_ROOT
from server.vision.openpose_json import write_openpose
from server.vision.synthetic import SyntheticConfig, generate_pose

# What the `comptine` console script runs, without depending on where the venv is.
ENTRY = "import sys; from server.cli import main; sys.exit(main())"


@pytest.fixture(scope="module")
def crowd(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One OpenPose file holding enough people to overflow a pipe's buffer (64 KiB)."""
    sk = generate_pose("hands_up", 1, SyntheticConfig(seed=3))[0]
    path = tmp_path_factory.mktemp("cli") / "crowd.json"
    write_openpose(path, [sk] * 2000)
    return path


@pytest.mark.parametrize("json_flag", [["--json"], []], ids=["json", "text"])
def test_output_piped_into_a_reader_that_stops_early_ends_quietly(
    crowd: Path, json_flag: list[str]
) -> None:
    # `comptine classify ... | head -1`: head exits after one line, closing the pipe.
    proc = subprocess.Popen(
        [sys.executable, "-c", ENTRY, "classify", "--model", "mains-en-lair", *json_flag, crowd],
        cwd=REPO_ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert proc.stdout is not None and proc.stderr is not None
    first = proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read().decode()
    proc.stderr.close()
    rc = proc.wait(timeout=60)
    assert str(crowd).encode() in first
    assert "Traceback" not in err and "BrokenPipeError" not in err, err
    assert rc == 1
