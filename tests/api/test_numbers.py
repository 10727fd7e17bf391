"""A number a client sends must be finite: NaN, Infinity or an overflow get a 422 naming
the field (they once got a 500 and a reset connection)."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

JSON = {"content-type": "application/json"}


@pytest.mark.parametrize("value", ["NaN", "Infinity", "-Infinity", "1e400"])
@pytest.mark.parametrize("field", ["response_window_s", "hold_s", "confidence_threshold"])
def test_a_non_finite_setting_is_refused_by_name(
    client: TestClient, field: str, value: str
) -> None:
    body = f'{{"child_name": "Léo", "rhyme_id": "mains-en-lair", "{field}": {value}}}'
    answer = client.post("/api/sessions", content=body, headers=JSON)
    assert answer.status_code == 422, answer.text
    (error,) = answer.json()["detail"]
    assert error["loc"][-1] == field


def test_a_childs_settings_are_finite_too(client: TestClient) -> None:
    child = client.post("/api/children", json={"display_name": "Mila"}).json()
    answer = client.patch(f"/api/children/{child['id']}", content='{"hold_s": NaN}', headers=JSON)
    assert answer.status_code == 422, answer.text
    assert answer.json()["detail"][0]["loc"][-1] == "hold_s"
    assert client.get(f"/api/children/{child['id']}").json()["hold_s"] is None, "unchanged"
