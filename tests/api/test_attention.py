"""Attention-getters end to end: the real app, a replayed child, the SQL store, REST.

The replayed child stays in view and looks away for 3 s out of every 4: the robot calls
them to look, and the trial the REST API returns from the database lists the attempt.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from tests.api.helpers import create_session
from tests.conftest import fast_settings, open_client
from tests.looking_away import write_frames


def test_a_child_looking_away_is_called_and_the_stored_trial_says_so(tmp_path: Path) -> None:
    frames = write_frames(tmp_path / "frames")
    with open_client(fast_settings(tmp_path, camera=f"replay:{frames}")) as client:
        sid = create_session(client, response_window_s=3.0, prompt_rungs=0)["session_id"]
        assert client.post(f"/api/sessions/{sid}/start").status_code == 200
        end = time.monotonic() + 60.0  # generous: a busy machine plays slower
        trials: list[dict[str, Any]] = []
        while not trials and time.monotonic() < end:
            time.sleep(0.2)
            trials = client.get(f"/api/sessions/{sid}/trials").json()
        assert trials, "no trial recorded within 60 s"
        first = trials[0]
        assert first["outcome"] == "no_response"
        assert first["attention"][:1] == ["name"], first
        client.post(f"/api/sessions/{sid}/stop")
