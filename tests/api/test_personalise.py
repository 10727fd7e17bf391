"""Personalising a child's recogniser over REST, with the real app and the sim-child camera."""

from __future__ import annotations

import io
import json
import time
import zipfile
from pathlib import Path
from typing import Any, cast

from fastapi.testclient import TestClient

from server.cli import main
from server.game.session.settings import SessionSettings
from server.personal import samples
from server.services import Services
from server.store.models import Child
from server.vision.recognition.classifier import PoseClassifier
from server.vision.recognition.recogniser import Recogniser
from server.vision.skeleton import Skeleton
from tests.conftest import fast_settings, open_client
from tests.personal.bodies import child_samples

POSES = ("hands_up", "hands_on_head")


def services_of(client: TestClient) -> Services:
    services: Services = client.app.state.services  # type: ignore[attr-defined]
    return services


def new_child(client: TestClient, name: str = "Léo") -> int:
    """A child row, made through the store (the children API is another feature's)."""
    store = services_of(client).store
    assert store is not None
    with store.sessions.begin() as db:
        child = Child(code=f"C-{name}-{time.monotonic_ns()}", display_name=name)
        db.add(child)
        db.flush()
        return child.id


def store_samples(client: TestClient, child_id: int, data: dict[str, list[Skeleton]]) -> None:
    store = services_of(client).store
    assert store is not None
    for pose_id, sks in data.items():
        for sk in sks:
            samples.record_sample(store.sessions, child_id, pose_id, sk, confirmed_by="test")


def capture(client: TestClient, child_id: int, pose_id: str = "hands_up") -> dict[str, Any]:
    end = time.monotonic() + 5.0
    while True:  # the sim child appears with the camera's first frames
        response = client.post(
            f"/api/children/{child_id}/samples/capture", json={"pose_id": pose_id}
        )
        if response.status_code != 409 or time.monotonic() > end:
            assert response.status_code == 200, response.text
            body: dict[str, Any] = response.json()
            return body
        time.sleep(0.05)


def test_capture_keep_count_delete(client: TestClient) -> None:
    cid = new_child(client)
    shot = capture(client, cid)
    assert len(shot["skeleton"]["people"][0]["pose_keypoints_2d"]) == 18 * 3
    assert len(shot["joints"]) == 18
    assert client.get(f"/api/children/{cid}/samples").json()["counts"] == {}  # a preview only
    kept = client.post(
        f"/api/children/{cid}/samples", json={"pose_id": "hands_up", "skeleton": shot["skeleton"]}
    )
    assert kept.status_code == 201, kept.text
    assert kept.json()["confirmed_by"] == "Administrator"  # who kept it, from the login
    capture_two = capture(client, cid, "hands_on_head")
    client.post(
        f"/api/children/{cid}/samples",
        json={"pose_id": "hands_on_head", "skeleton": capture_two["skeleton"]},
    )
    listed = client.get(f"/api/children/{cid}/samples").json()
    assert listed["counts"] == {"hands_up": 1, "hands_on_head": 1}
    assert listed["target"] == 20
    assert len(listed["samples"][0]["joints"]) == 18
    sample_id = kept.json()["id"]
    assert client.delete(f"/api/children/{cid}/samples/{sample_id}").status_code == 204
    assert client.get(f"/api/children/{cid}/samples").json()["counts"] == {"hands_on_head": 1}
    assert client.delete(f"/api/children/{cid}/samples/{sample_id}").status_code == 404


def test_capture_errors(client: TestClient) -> None:
    cid = new_child(client)
    unknown = client.post(f"/api/children/{cid}/samples/capture", json={"pose_id": "cartwheel"})
    assert unknown.status_code == 422
    assert "cartwheel" in unknown.json()["detail"]
    movement = client.post(
        f"/api/children/{cid}/samples", json={"pose_id": "rolling_hands", "skeleton": {}}
    )
    assert movement.status_code == 422
    bad = client.post(
        f"/api/children/{cid}/samples", json={"pose_id": "hands_up", "skeleton": {"people": 3}}
    )
    assert bad.status_code == 422
    assert "skeleton" in bad.json()["detail"]
    assert (
        client.post("/api/children/999/samples/capture", json={"pose_id": "hands_up"}).status_code
        == 404
    )


def test_capture_with_nobody_in_view_is_409(tmp_path: Path) -> None:
    empty = tmp_path / "frames"
    empty.mkdir()
    (empty / "000.json").write_text(json.dumps({"version": 1.3, "people": []}))
    with open_client(fast_settings(tmp_path, camera=f"replay:{empty}")) as client:
        cid = new_child(client)
        response = client.post(f"/api/children/{cid}/samples/capture", json={"pose_id": "hands_up"})
        assert response.status_code == 409
        assert "nobody" in response.json()["detail"]


def test_export_zip_trains_with_comptine_train(client: TestClient, tmp_path: Path) -> None:
    cid = new_child(client)
    store_samples(client, cid, child_samples(POSES, 9))
    response = client.get(f"/api/children/{cid}/samples/export")
    assert response.status_code == 200
    assert response.headers["content-type"] == "application/zip"
    with zipfile.ZipFile(io.BytesIO(response.content)) as archive:
        names = archive.namelist()
        archive.extractall(tmp_path / "data")
    assert "hands_up/001.json" in names and len(names) == 18
    out = tmp_path / "child.json"
    code = main(
        ["train", "--data", str(tmp_path / "data"), "--out", str(out), "--base", "mains-en-lair"]
    )
    assert code == 0
    model = json.loads(out.read_text())
    assert model["metadata"]["personal"]["sources"]["hands_up"] == "child"
    assert model["metadata"]["personal"]["sources"]["arms_crossed"] == "shipped"
    # The offline model uploads to the child; a broken one does not.
    up = client.post(f"/api/children/{cid}/classifiers?name=offline", json=model)
    assert up.status_code == 201, up.text
    assert up.json()["evaluation"]["on_samples"]["n"] == 18


def test_bad_uploads_are_422_with_the_reason(client: TestClient) -> None:
    cid = new_child(client)
    shipped = json.loads((Path("models/classifiers/mains-en-lair.json")).read_text())
    broken = json.loads(json.dumps(shipped))
    broken["classes"]["hands_up"]["covariances"] = [[[-1.0] * 14] * 14]
    for doc, why in [
        ({"hello": 1}, "not a pose classifier"),
        ({**shipped, "version": 99}, "version"),
        ({**shipped, "pose_ids": ["nope"]}, "nope"),
        (broken, "positive definite"),
    ]:
        response = client.post(f"/api/children/{cid}/classifiers", json=doc)
        assert response.status_code == 422, doc.keys()
        assert why in response.json()["detail"], response.json()


def test_unknown_ids_are_404(client: TestClient) -> None:
    cid = new_child(client)
    for method, path in [
        ("GET", "/api/children/999/samples"),
        ("GET", "/api/children/999/samples/export"),
        ("GET", "/api/children/999/classifiers"),
        ("POST", "/api/children/999/classifiers/revert"),
        ("POST", f"/api/children/{cid}/classifiers/12345/activate"),
        ("DELETE", f"/api/children/{cid}/samples/12345"),
        ("GET", "/children/999/personalise"),
    ]:
        assert client.request(method, path).status_code == 404, path


def test_ask_the_robot(client: TestClient) -> None:
    cid = new_child(client, "Zoé")
    response = client.post(f"/api/children/{cid}/samples/ask", json={"pose_id": "hands_up"})
    assert response.status_code == 200, response.text
    assert "Zoé" in response.json()["said"]


def test_the_robot_asks_in_the_childs_own_language(client: TestClient) -> None:
    """Issue 28, point 3: a child whose language is English is asked in English, though the
    clinic's rhymes (and so its default) are French."""
    made = client.post("/api/children", json={"display_name": "Amy", "preferred_language": "en"})
    assert made.status_code == 201, made.text
    cid = made.json()["id"]
    asked = client.post(f"/api/children/{cid}/samples/ask", json={"pose_id": "hands_up"}).json()
    assert (asked["language"], asked["label"]) == ("en", "Hands up"), asked
    assert "Amy" in asked["said"] and "Hands up" in asked["said"], asked


def test_train_too_few_samples_is_422(client: TestClient) -> None:
    cid = new_child(client)
    store_samples(client, cid, child_samples(("hands_up",), 4))
    response = client.post(f"/api/children/{cid}/classifiers/train", json={})
    assert response.status_code == 422
    assert "samples" in response.json()["detail"]


def _wait(predicate: Any, timeout: float = 5.0) -> None:
    end = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < end, "timed out"
        time.sleep(0.05)


def test_a_session_for_the_child_recognises_with_their_model(client: TestClient) -> None:
    services = services_of(client)
    cid = new_child(client)
    other = new_child(client, "Sam")
    data = child_samples(POSES, 10)
    data["arms_crossed"] = child_samples(("arms_crossed",), 3)["arms_crossed"]
    store_samples(client, cid, data)
    trained = client.post(f"/api/children/{cid}/classifiers/train", json={"name": "léo-1"})
    assert trained.status_code == 201, trained.text
    model = trained.json()
    ev = model["evaluation"]
    assert ev["sources"]["hands_up"] == "child" and ev["sources"]["arms_crossed"] == "shipped"
    assert 0.0 <= ev["accuracy"] <= 1.0 and ev["labels"] and ev["confusion"]
    assert not model["active"]
    activated = client.post(f"/api/children/{cid}/classifiers/{model['id']}/activate")
    assert activated.status_code == 200 and activated.json()["active"]
    assert (
        client.post(f"/api/children/{other}/classifiers/{model['id']}/activate").status_code == 404
    )
    switch = services.classifiers
    assert switch is not None and switch.in_use.model_id is None  # nobody plays yet

    # A session for the child (its creation by child id belongs to the children feature).
    async def create(child_id: int) -> str:
        settings = SessionSettings(child_name="Léo", rhyme_id="mains-en-lair", child_id=child_id)
        return (await services.manager.create(settings)).session_id

    sid = client.portal.call(create, cid)  # type: ignore[union-attr]
    assert client.post(f"/api/sessions/{sid}/start").status_code == 200
    _wait(lambda: switch.in_use.model_id == model["id"])
    assert services.pipeline is not None
    recogniser = cast(Recogniser, services.pipeline._recogniser)
    assert recogniser.classifier.metadata["child_id"] == cid
    listed = client.get(f"/api/children/{cid}/classifiers").json()
    assert listed["active_id"] == model["id"] and listed["models"][0]["in_use"]
    # Revert while playing: back to the shipped model at once.
    client.post(f"/api/children/{cid}/classifiers/revert")
    assert switch.in_use.model_id is None
    client.post(f"/api/children/{cid}/classifiers/{model['id']}/activate")
    assert switch.in_use.model_id == model["id"]
    assert (
        client.post(f"/api/children/{cid}/samples/ask", json={"pose_id": "hands_up"}).status_code
        == 409
    )
    assert client.post(f"/api/sessions/{sid}/stop").status_code == 200
    _wait(lambda: switch.in_use.model_id is None)
    assert recogniser.classifier is switch.shipped
    # Another child's session keeps the shipped model.
    sid2 = client.portal.call(create, other)  # type: ignore[union-attr]
    client.post(f"/api/sessions/{sid2}/start")
    time.sleep(0.3)
    assert switch.in_use.model_id is None
    client.post(f"/api/sessions/{sid2}/stop")


def test_the_page_lists_the_poses(client: TestClient) -> None:
    cid = new_child(client, "Zoé")
    page = client.get(f"/children/{cid}/personalise")
    assert page.status_code == 200
    assert "Zoé" in page.text
    assert "/static/pictograms/hands_up.svg" in page.text
    assert "rolling_hands" not in page.text  # a movement: not a static sample
    assert "/static/personalise.js" in page.text
    assert client.get("/static/personalise.js").status_code == 200
    assert client.get("/static/skeleton-draw.js").status_code == 200


def test_a_session_whose_rhyme_the_childs_classifier_cannot_judge_is_refused(
    client: TestClient,
) -> None:
    """A child's model made before a pose was added to the library cannot see that pose:
    the session is refused with a sentence, instead of scoring `no_response` for ever."""
    services = services_of(client)
    switch = services.classifiers
    assert switch is not None
    cid = new_child(client)
    shipped = switch.shipped
    kept = tuple(p for p in shipped.pose_ids if p != "finger_on_lips")
    old = PoseClassifier(
        pose_ids=kept,
        mixtures={k: m for k, m in shipped.mixtures.items() if k != "finger_on_lips"},
        thresholds={p: shipped.thresholds[p] for p in kept},
        priors=shipped.priors,
    )
    switch.set_model(cid, 4242, "léo-old", old)
    response = client.post("/api/sessions", json={"child_id": cid, "rhyme_id": "mains-en-lair"})
    assert response.status_code == 409
    detail = response.json()["detail"]
    assert "'mains-en-lair' line 8 ('Et on se tait')" in detail, detail
    assert "'finger_on_lips'" in detail and "'léo-old'" in detail
    switch.set_model(cid, None)
    assert (
        client.post(
            "/api/sessions", json={"child_id": cid, "rhyme_id": "mains-en-lair"}
        ).status_code
        == 201
    )
