"""Personalising the recogniser for one child: samples, training, activation, the page.

The therapist captures what the camera sees (a preview), keeps or discards it, trains a
classifier from the child's kept samples starting from the shipped one, and activates it:
the child's sessions then recognise with it. Routes touching the database are plain ``def``
(FastAPI runs them on its thread pool, which also keeps training off the event loop); the
robot's demonstration is ``async`` (robot calls are awaited on the loop).
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Callable
from typing import Annotated, Any, TypeVar

from fastapi import APIRouter, Body, Depends, HTTPException, Query, Request, Response
from fastapi.responses import HTMLResponse

from server.api.guards.access import check_camera
from server.api.guards.credentials import TherapistDep
from server.api.params import Id
from server.api.refusal import Refusal
from server.api.schemas.personalise import (
    Asked,
    Capture,
    ModelList,
    ModelView,
    PoseRequest,
    SampleCreate,
    SampleList,
    SampleView,
    TrainRequest,
)
from server.api.templating import render
from server.deps import (
    ClassifiersDep,
    LibraryDep,
    ManagerDep,
    MaybePipelineDep,
    PageLanguageDep,
    SettingsDep,
    StoreDep,
)
from server.game.prompting.prompts import phrase
from server.game.session.settings import InvalidAction
from server.i18n.catalogue import N_
from server.library.loading import RhymeLibrary
from server.library.poses import Pose
from server.personal import activation, models, samples
from server.personal.models import ModelInfo
from server.personal.samples import TARGET_PER_POSE, Sample
from server.personal.training import (
    DEFAULT_MIN_SAMPLES,
    TrainingError,
    train_personal,
)
from server.robot.worker import RobotCallError
from server.store import Store
from server.store.children import child_exists, child_name, get_child
from server.vision.recognition.classifier import PoseClassifier, load_classifier
from server.vision.recognition.evaluation import evaluate_labelled

logger = logging.getLogger(__name__)

router = APIRouter(tags=["personalise"])
BASE = "/api/children/{child_id}"
NOT_FOUND: dict[int | str, dict[str, Any]] = {404: {"description": "Unknown child or item"}}
Route = TypeVar("Route", bound=Callable[..., Any])


# ----- helpers ---------------------------------------------------------------------------
def _child(store: Store, child_id: int) -> Store:
    """The database, for a child that exists (blocking: a read).

    Called in the route, not as a dependency: its parameters are checked first (a 422 for
    an id out of range comes before a 404 for the child).

    Raises:
        HTTPException: 404 when there is no such child.
    """
    if not child_exists(store.sessions, child_id):
        raise Refusal(404, N_("no child {child_id}"), child_id=child_id)
    return store


def _pose(library: RhymeLibrary, pose_id: str) -> Pose:
    pose = library.poses.get(pose_id)
    if pose is None:
        known = ", ".join(sorted(_static_poses(library))) or "none"
        raise Refusal(
            422, N_("unknown pose {pose_id}; poses: {poses}"), pose_id=repr(pose_id), poses=known
        )
    if pose.kind != "static":
        raise Refusal(
            422,
            N_("{pose_id} is a movement: the pose classifier learns static poses only"),
            pose_id=repr(pose_id),
        )
    return pose


def _static_poses(library: RhymeLibrary) -> dict[str, Pose]:
    """The static poses, in the order the rhymes use them, then the others."""
    order = [line.pose for rhyme in library.rhymes.values() for line in rhyme.lines]
    order += list(library.poses)
    return {
        pid: library.poses[pid]
        for pid in dict.fromkeys(order)
        if pid in library.poses and library.poses[pid].kind == "static"
    }


def _sample_view(s: Sample) -> SampleView:
    return SampleView(
        id=s.id,
        pose_id=s.pose_id,
        confirmed_by=s.confirmed_by,
        captured_at=s.captured_at,
        joints=s.to_skeleton().to_dict(),
    )


class ChildModels:
    """A child's stored classifiers, with what the answers about them need: the database,
    the switch the camera recognises with, and the shipped model they start from."""

    def __init__(self, store: StoreDep, switch: ClassifiersDep, settings: SettingsDep) -> None:
        self.store, self.switch, self.settings = store, switch, settings

    def of(self, child_id: int) -> ChildModels:
        """These, for a child that exists (blocking; 404 otherwise)."""
        _child(self.store, child_id)
        return self

    def shipped(self) -> tuple[PoseClassifier, str]:
        """The shipped classifier and its name."""
        if self.switch is not None:
            return self.switch.shipped, self.switch.shipped_name
        return load_classifier(self.settings.classifier), self.settings.classifier

    def view(self, info: ModelInfo) -> ModelView:
        """A stored model's own fields, and whether the camera uses it now."""
        in_use = self.switch is not None and self.switch.in_use.model_id == info.id
        return ModelView.model_validate({**vars(info), "in_use": in_use})


ModelsDep = Annotated[ChildModels, Depends()]


# ----- samples ---------------------------------------------------------------------------
@router.post(
    BASE + "/samples/capture",
    response_model=Capture,
    responses={**NOT_FOUND, 409: {"description": "Nobody in view"}},
)
def capture(
    child_id: Id,
    body: PoseRequest,
    store: StoreDep,
    library: LibraryDep,
    manager: ManagerDep,
    pipeline: MaybePipelineDep,
    me: TherapistDep,
) -> Capture:
    """Get the skeleton the camera sees now (the main person), as a preview: not stored.
    Refused (403) while a session of a child not shared with you plays."""
    _child(store, child_id)
    check_camera(manager, store, me)
    _pose(library, body.pose_id)
    sk = pipeline.latest_person() if pipeline is not None else None
    if sk is None:
        raise Refusal(409, N_("nobody in view of the camera: ask the child to stand in front"))
    return Capture(
        pose_id=body.pose_id, skeleton=samples.skeleton_document(sk), joints=sk.to_dict()
    )


@router.post(BASE + "/samples", status_code=201, response_model=SampleView, responses=NOT_FOUND)
def add_sample(
    child_id: Id, body: SampleCreate, store: StoreDep, library: LibraryDep, me: TherapistDep
) -> SampleView:
    """Store a capture the therapist confirmed (only the skeleton, never an image)."""
    _child(store, child_id)
    _pose(library, body.pose_id)
    try:
        sk = samples.parse_sample_document(body.skeleton)
    except ValueError as exc:
        raise Refusal(422, N_("skeleton: {error}"), error=exc) from None
    sample = samples.record_sample(store.sessions, child_id, body.pose_id, sk, confirmed_by=me.name)
    return _sample_view(sample)


@router.get(BASE + "/samples", response_model=SampleList, responses=NOT_FOUND)
def list_samples(child_id: Id, store: StoreDep) -> SampleList:
    """List the child's samples with the count per pose."""
    _child(store, child_id)
    found = samples.list_samples(store.sessions, child_id)
    return SampleList(
        target=TARGET_PER_POSE,
        min_samples=DEFAULT_MIN_SAMPLES,
        counts=samples.count_by_pose(found),
        samples=[_sample_view(s) for s in found],
    )


@router.delete(BASE + "/samples/{sample_id}", status_code=204, responses=NOT_FOUND)
def delete_sample(child_id: Id, sample_id: Id, store: StoreDep) -> Response:
    """Delete one of the child's samples."""
    _child(store, child_id)
    if not samples.delete_sample(store.sessions, child_id, sample_id):
        raise Refusal(
            404,
            N_("child {child_id} has no sample {sample_id}"),
            child_id=child_id,
            sample_id=sample_id,
        )
    return Response(status_code=204)


@router.get(
    BASE + "/samples/export",
    response_class=Response,
    responses={200: {"content": {"application/zip": {}}}, **NOT_FOUND},
)
def export_samples(child_id: Id, store: StoreDep) -> Response:
    """Download the samples as a zip of <pose_id>/<n>.json (what `comptine train` reads)."""
    _child(store, child_id)
    data = samples.export_zip(samples.list_samples(store.sessions, child_id))
    headers = {"Content-Disposition": f'attachment; filename="child-{child_id}-samples.zip"'}
    return Response(data, media_type="application/zip", headers=headers)


@router.post(
    BASE + "/samples/ask",
    response_model=Asked,
    responses={**NOT_FOUND, 409: {"description": "A session is playing, or no robot"}},
)
async def ask(
    child_id: Id, body: PoseRequest, store: StoreDep, library: LibraryDep, manager: ManagerDep
) -> Asked:
    """The robot shows the pose and asks the child to do it, in the child's language (not
    while a session plays)."""
    try:
        child = await asyncio.to_thread(get_child, store.sessions, child_id)
    except KeyError:
        raise Refusal(404, N_("no child {child_id}"), child_id=child_id) from None
    pose = _pose(library, body.pose_id)
    # The robot speaks to the child in the child's language, as it would in a session.
    language = child.preferred_language or manager.default_language()
    label = pose.label(language)
    said = phrase("verbal", language, name=child.display_name, label=label)
    try:
        await manager.show_pose(pose, said, language)
    except InvalidAction as exc:
        raise Refusal.of(409, exc) from None
    except RobotCallError as exc:
        raise Refusal(409, N_("the robot failed: {error}"), error=exc) from None
    return Asked(pose_id=body.pose_id, label=label, said=said, language=language)


# ----- classifiers -----------------------------------------------------------------------
def _model_route(path: str, *, refused: str) -> Callable[[Route], Route]:
    """A POST route storing a new model of the child: 201 with it, or 422 saying why not."""
    return router.post(
        BASE + path,
        status_code=201,
        response_model=ModelView,
        responses={**NOT_FOUND, 422: {"description": refused}},
    )


@_model_route("/classifiers/train", refused="Not enough samples")
def train(
    child_id: Id, child_models: ModelsDep, body: Annotated[TrainRequest | None, Body()] = None
) -> ModelView:
    """Train a classifier from the child's samples, starting from the shipped one; stored
    inactive, with its cross-validated accuracy, confusion matrix and each pose's source."""
    store = child_models.of(child_id).store
    body = body or TrainRequest()
    found = samples.list_samples(store.sessions, child_id)
    base, base_name = child_models.shipped()
    try:
        result = train_personal(
            samples.training_data(found),
            base,
            base_name=base_name,
            min_samples=body.min_samples,
            folds=body.folds,
            seed=body.seed,
            metadata={"child_id": child_id},
        )
    except TrainingError as exc:
        raise HTTPException(422, str(exc)) from None
    name = body.name or f"child-{child_id}-{len(models.list_models(store.sessions, child_id)) + 1}"
    info = models.store_model(
        store.sessions, child_id, name, result.classifier, result.evaluation()
    )
    return child_models.view(info)


@router.get(BASE + "/classifiers", response_model=ModelList, responses=NOT_FOUND)
def list_classifiers(child_id: Id, child_models: ModelsDep) -> ModelList:
    """List the child's classifiers (which one is active, which one the camera uses)."""
    found = models.list_models(child_models.of(child_id).store.sessions, child_id)
    active = next((m.id for m in found if m.active), None)
    return ModelList(
        shipped=child_models.shipped()[1],
        active_id=active,
        models=[child_models.view(m) for m in found],
    )


@router.post(
    BASE + "/classifiers/{model_id}/activate",
    response_model=ModelView,
    responses=NOT_FOUND,
)
def activate(child_id: Id, model_id: Id, child_models: ModelsDep) -> ModelView:
    """Make this the child's classifier: their sessions recognise with it."""
    store = child_models.of(child_id).store
    try:
        info = activation.activate_model(store, child_models.switch, child_id, model_id)
    except ValueError as exc:
        raise Refusal(
            422, N_("classifier {model_id} does not load: {error}"), model_id=model_id, error=exc
        ) from None
    if info is None:
        raise Refusal(
            404,
            N_("child {child_id} has no classifier {model_id}"),
            child_id=child_id,
            model_id=model_id,
        )
    return child_models.view(info)


@router.post(BASE + "/classifiers/revert", response_model=ModelList, responses=NOT_FOUND)
def revert(child_id: Id, child_models: ModelsDep) -> ModelList:
    """Go back to the shipped classifier for this child (no model active)."""
    activation.revert_to_shipped(child_models.of(child_id).store, child_models.switch, child_id)
    return list_classifiers(child_id, child_models)


@_model_route("/classifiers", refused="Not a classifier that loads")
def upload(
    child_id: Id,
    child_models: ModelsDep,
    document: Annotated[dict[str, Any], Body(description="a model file from `comptine train`")],
    name: Annotated[str, Query(min_length=1, max_length=80)] = "uploaded",
) -> ModelView:
    """Upload a classifier trained offline (`comptine train --base ...`), stored inactive."""
    store = child_models.of(child_id).store
    try:
        clf = models.parse_classifier(document)
    except ValueError as exc:
        raise Refusal(422, N_("not a usable classifier: {error}"), error=exc) from None
    data = samples.training_data(samples.list_samples(store.sessions, child_id))
    known = {p: sks for p, sks in data.items() if p in clf.pose_ids}
    evaluation: dict[str, Any] = {
        "source": "upload",
        "cross_validation": clf.metadata.get("cross_validation"),
        # Figures on the child's stored samples, which it may have been trained on.
        "on_samples": evaluate_labelled(clf, known).to_dict() if known else None,
    }
    info = models.store_model(store.sessions, child_id, name, clf, evaluation)
    return child_models.view(info)


# ----- the page --------------------------------------------------------------------------
@router.get(
    "/children/{child_id}/personalise", response_class=HTMLResponse, include_in_schema=False
)
def personalise_page(
    request: Request,
    child_id: Id,
    store: StoreDep,
    library: LibraryDep,
    language: PageLanguageDep,
) -> HTMLResponse:
    """The therapist's page to record a child's samples and train their classifier."""
    name = child_name(store.sessions, child_id)
    if name is None:
        raise Refusal(404, N_("no child {child_id}"), child_id=child_id)
    poses = [
        {"id": pid, "label": p.label(language), "picture_url": p.pictogram}
        for pid, p in _static_poses(library).items()
    ]
    # Movements are recognised from their motion, not from held samples: named, not listed.
    movements = [p.label(language) for p in library.poses.values() if p.kind != "static"]
    context = {
        "child_id": child_id,
        "child_name": name,
        "poses": poses,
        "movements": movements,
        "target": TARGET_PER_POSE,
        "min_samples": DEFAULT_MIN_SAMPLES,
    }
    return render(request, "personalise.html", context, language=language)
