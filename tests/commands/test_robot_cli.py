"""`comptine robot set-down`: the therapist says the robot faces its place again."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from server.paths import REPO_ROOT
from server.safety.heading import HEADING_FILE, Heading

ENTRY = "import sys; from server.cli import main; sys.exit(main())"


def test_a_heading_lost_with_its_record_is_known_again_once_the_robot_is_set_down(
    tmp_path: Path,
) -> None:
    data = tmp_path / "var"
    data.mkdir()
    (data / "comptine.db").write_bytes(b"")  # a folder in use: a missing record is unknown
    assert Heading(data / HEADING_FILE).rad is None
    env = {**os.environ, "COMPTINE_DATA_DIR": str(data)}
    done = subprocess.run(
        [sys.executable, "-c", ENTRY, "robot", "set-down"],
        cwd=REPO_ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "heading 0°, was unknown" in done.stdout
    assert Heading(data / HEADING_FILE).rad == 0.0
