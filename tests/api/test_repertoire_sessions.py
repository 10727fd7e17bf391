"""A whole session of each rhyme of the repertoire, on the real app: the simulated robot,
the simulated child (who makes every gesture a line asks for, movements included, or
sometimes does not respond), the SQL store, REST. Each session ends by itself with one
trial for every line, on that line's gesture."""

from __future__ import annotations

from pathlib import Path

import pytest

from server.library.loading import load_library
from server.paths import RHYMES_DIR
from tests.api.helpers import create_session, wait_state
from tests.conftest import fast_settings, open_client

LIBRARY = load_library(RHYMES_DIR)
NEW = sorted(set(LIBRARY.rhymes) - {"mains-en-lair", "hands-up"})


@pytest.mark.parametrize("rhyme_id", NEW)
def test_a_whole_session_of_the_rhyme_ends_by_itself_with_a_trial_for_every_line(
    tmp_path: Path, rhyme_id: str
) -> None:
    rhyme = LIBRARY.rhymes[rhyme_id]
    with open_client(fast_settings(tmp_path, camera="sim-child:3")) as client:
        sid = create_session(
            client, rhyme_id=rhyme_id, response_window_s=6.0, hold_s=0.5, prompt_rungs=0
        )["session_id"]
        assert client.post(f"/api/sessions/{sid}/start").status_code == 200
        wait_state(client, sid, lambda s: s["status"] == "ended", timeout=15.0 * len(rhyme.lines))
        trials = client.get(f"/api/history/{sid}").json()["trials"]
    assert [t["line_index"] for t in trials] == list(range(len(rhyme.lines)))
    assert [t["pose_id"] for t in trials] == [line.pose for line in rhyme.lines]
    assert all(t["outcome"] != "pending" for t in trials)
