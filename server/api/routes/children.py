"""Children's records: create, list, read and change a child's settings.

Plain ``def`` routes: they read and write the database, so FastAPI runs them in its
threadpool, off the event loop. Erasing a child is the reports' job (it has a confirmation).
"""

from __future__ import annotations

import logging
from typing import Any

from fastapi import APIRouter

from server.api.guards.access import viewer_of
from server.api.guards.credentials import TherapistDep
from server.api.params import Id
from server.api.refusal import Refusal
from server.api.schemas.children import ChildCreate, ChildUpdate
from server.deps import DbDep
from server.i18n.catalogue import N_
from server.reports.mastery import PRESETS, setting_of
from server.store.children import (
    ChildRecord,
    DuplicateCode,
    create_child,
    get_child,
    list_children,
    update_child,
)
from server.store.engine import SessionFactory

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api/children", tags=["children"])
NOT_FOUND: dict[int | str, dict[str, Any]] = {404: {"description": "No such child"}}
CONFLICT: dict[int | str, dict[str, Any]] = {409: {"description": "The code is taken"}}


def _child(db: SessionFactory, child_id: int) -> ChildRecord:
    try:
        return get_child(db, child_id)
    except KeyError:
        raise Refusal(404, N_("no child {child_id}"), child_id=child_id) from None


@router.post("", status_code=201, response_model=ChildRecord, responses=CONFLICT)
def create(body: ChildCreate, db: DbDep, me: TherapistDep) -> Any:
    """Add a child (a code like C-7K2Q is generated when none is given). The child is the
    therapist's own: other therapists see it once it is shared with them."""
    try:
        return create_child(db, body.model_dump(), owner_id=me.therapist_id)
    except DuplicateCode as exc:
        raise Refusal(409, N_("{error}: choose another code, or leave it out"), error=exc) from None


@router.get("", response_model=list[ChildRecord])
def list_all(db: DbDep, me: TherapistDep) -> Any:
    """List the children you see (an admin: every child), by name."""
    return list_children(db, viewer_of(me))


@router.get("/{child_id}", response_model=ChildRecord, responses=NOT_FOUND)
def get_one(child_id: Id, db: DbDep) -> Any:
    """Get one child's record."""
    return _child(db, child_id)


@router.patch("/{child_id}", response_model=ChildRecord, responses=NOT_FOUND | CONFLICT)
def update(child_id: Id, body: ChildUpdate, db: DbDep, me: TherapistDep) -> Any:
    """Change a child's name, code, notes or settings (null clears an optional setting); a
    new mastery criterion is kept with its date and your name."""
    changes = body.changes()
    version = changes.pop("mastery_criterion", None)
    criterion = setting_of(PRESETS[str(version)]) if version is not None else None
    try:
        return update_child(db, child_id, changes, criterion=criterion, by=me.name)
    except KeyError:
        raise Refusal(404, N_("no child {child_id}"), child_id=child_id) from None
    except DuplicateCode as exc:
        raise Refusal(409, N_("{error}: choose another code"), error=exc) from None
