"""One vocabulary for prompt levels: the numbers and names the ladder plays, the dashboard
shows, the settings describe and the reports print all come from server/game/prompting/prompts.py."""

from __future__ import annotations

import re

from fastapi.testclient import TestClient

from server.game.prompting.prompts import MAX_RUNGS, PROMPT_LEVELS, ladder_step
from server.game.session.settings import SessionSettings
from server.reports.words import prompt_level_name


def test_levels_are_numbered_from_independent_as_trial_records_store_them() -> None:
    assert [level.number for level in PROMPT_LEVELS] == [0, 1, 2, 3]
    assert [level.name("en") for level in PROMPT_LEVELS] == [
        "independent",
        "verbal",
        "gestural",
        "model / physical",
    ]
    assert [level.name("fr") for level in PROMPT_LEVELS] == [
        "autonome",
        "verbale",
        "gestuelle",
        "modèle / physique",
    ]
    # The ladder plays what the level is called; rungs past the last repeat it, by name too.
    for rung in range(MAX_RUNGS + 1):
        level = PROMPT_LEVELS[min(rung, 3)]
        assert ladder_step(rung).kind == level.kind
        assert prompt_level_name(rung, "fr") == level.name("fr")


def test_the_reports_the_settings_and_the_dashboard_use_the_same_names(
    client: TestClient,
) -> None:
    assert [prompt_level_name(n) for n in range(4)] == [lv.name() for lv in PROMPT_LEVELS]
    description = SessionSettings.model_fields["prompt_rungs"].description or ""
    assert "0 independent, 1 verbal, 2 gestural, 3 model / physical" in description
    schema = client.get("/openapi.json").json()["components"]["schemas"]
    assert schema["SessionCreate"]["properties"]["prompt_rungs"]["description"] == description
    html = client.get("/dashboard").text
    ladder = html.split('<ul id="rungs"', 1)[1].split("</ul>", 1)[0]
    shown = re.findall(r'data-level="(\d)" data-name="([^"]+)"', ladder)
    assert shown == [(str(lv.number), lv.name()) for lv in PROMPT_LEVELS]
    assert "repeat invitation" not in html and "slower, picture highlighted" not in html
