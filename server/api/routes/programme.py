"""A child's programme: each gesture scored is a target, and where it stands against the
child's mastery criterion (server/reports/mastery.py), computed from the stored trials; the
therapist's overrides of a status, made with a reason and withdrawn
(server/reports/overrides.py). The criterion itself is a setting of the child, changed
through PATCH /api/children/{id}.

Plain ``def`` routes: they read and write the database, in FastAPI's threadpool.
"""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Query

from server.api.guards.credentials import TherapistDep
from server.api.params import Id
from server.api.refusal import Refusal
from server.api.schemas.programme import (
    CriterionOut,
    CriterionPeriodOut,
    OverrideCreate,
    OverrideOut,
    Programme,
    TargetOut,
    WhyOut,
)
from server.deps import DbDep
from server.i18n.catalogue import N_
from server.reports.mastery import PRESETS, Criterion
from server.reports.overrides import Override, shown_status
from server.reports.programme import ProgrammeView, TargetView, programme_of
from server.store.engine import SessionFactory
from server.store.target_overrides import AlreadyWithdrawn, add_override, withdraw_override

router = APIRouter(tags=["reports"])
NOT_FOUND: dict[int | str, dict[str, Any]] = {404: {"description": "No such child or override"}}
REFUSED: dict[int | str, dict[str, Any]] = {
    422: {"description": "Not one of the child's targets, or its status already (the reason says)"}
}


def _criterion(criterion: Criterion) -> CriterionOut:
    return CriterionOut.model_validate(criterion, from_attributes=True)


def _override(override: Override) -> OverrideOut:
    fields = vars(override.stored) | {"state": override.state}
    return OverrideOut.model_validate(fields)


def _target(view: TargetView) -> TargetOut:
    found = view.target
    why = found.why
    return TargetOut(
        gesture=found.gesture,
        status=found.status,
        since=found.since,
        criterion_version=found.criterion_version,
        streak=found.streak,
        why_not_yet=found.why_not_yet,
        why=None
        if why is None
        else WhyOut.model_validate(
            vars(why) | {"too_few": why.too_few, "too_prompted": why.too_prompted}
        ),
        override=_override(view.override) if view.override is not None else None,
        shown_status=shown_status(found, view.override),
    )


def _view(db: SessionFactory, child_id: int, what_if: Criterion | None = None) -> ProgrammeView:
    with db() as session:
        try:
            return programme_of(session, child_id, what_if)
        except KeyError:
            raise Refusal(404, N_("no child {child_id}"), child_id=child_id) from None


@router.get("/api/children/{child_id}/programme", response_model=Programme, responses=NOT_FOUND)
def programme(
    child_id: Id,
    db: DbDep,
    criterion: str | None = Query(
        None,
        description=f"judge every session by this one instead, one of {', '.join(PRESETS)} "
        "(a what-if: the child's setting is unchanged); left out: the child's own",
    ),
) -> Programme:
    """The child's targets: each gesture scored, its status and since when, what is missing
    before mastery, the criteria that held and the therapist's overrides."""
    what_if: Criterion | None = None
    if criterion is not None:
        what_if = PRESETS.get(criterion)
        if what_if is None:
            raise Refusal(
                422,
                N_("no criterion {name}: choose one of {names}"),
                name=criterion,
                names=", ".join(PRESETS),
            )
    view = _view(db, child_id, what_if)
    return Programme(
        child_id=child_id,
        criterion=_criterion(view.criterion),
        criteria=[
            CriterionPeriodOut.model_validate(vars(p.criterion) | {"since": p.since, "by": p.by})
            for p in view.criteria
        ],
        presets=[_criterion(preset) for preset in PRESETS.values()],
        targets=[_target(t) for t in view.targets],
        overrides=[_override(o) for o in view.overrides],
    )


@router.post(
    "/api/children/{child_id}/programme/overrides",
    status_code=201,
    response_model=OverrideOut,
    responses=NOT_FOUND | REFUSED,
)
def override(child_id: Id, body: OverrideCreate, db: DbDep, me: TherapistDep) -> OverrideOut:
    """Override a target's computed status, with a reason (it holds until withdrawn,
    replaced, or the computed status changes after it)."""
    view = _view(db, child_id)
    found = view.target(body.gesture)
    if found is None:
        raise Refusal(
            422,
            N_("{gesture} is not one of this child's targets (scored: {gestures})"),
            gesture=body.gesture,
            gestures=", ".join(t.target.gesture for t in view.targets) or "-",
        )
    if found.target.status == body.status and found.override is None:
        raise Refusal(
            422,
            N_("{gesture} is {status} from its trials already: nothing to override"),
            gesture=body.gesture,
            status=body.status,
        )
    made = add_override(db, child_id, body.gesture, body.status, body.reason, by=me.name)
    return _override(Override(made, "in_force"))


@router.delete(
    "/api/children/{child_id}/programme/overrides/{override_id}",
    response_model=OverrideOut,
    responses=NOT_FOUND | {409: {"description": "Withdrawn already"}},
)
def withdraw(child_id: Id, override_id: Id, db: DbDep, me: TherapistDep) -> OverrideOut:
    """Withdraw an override: the computed status holds again (the override stays on
    record)."""
    try:
        withdrawn = withdraw_override(db, child_id, override_id, by=me.name)
    except KeyError:
        raise Refusal(
            404, N_("no override {override_id} of this child"), override_id=override_id
        ) from None
    except AlreadyWithdrawn:
        raise Refusal(
            409, N_("override {override_id} was withdrawn already"), override_id=override_id
        ) from None
    return _override(Override(withdrawn, "withdrawn"))
