"""Who is who in the camera's view: the people followed, and the therapist's pick of the child.

A session judges only its child (:mod:`server.vision.child.lock`). The dashboard's live view
shows everyone in view; a click on a skeleton posts its person id here.
"""

from __future__ import annotations

import asyncio
import logging

from fastapi import APIRouter, HTTPException, status

from server.api.guards.access import check_camera
from server.api.guards.credentials import TherapistDep
from server.api.schemas.people import ChildPick, PeopleView
from server.deps import ManagerDep, MaybeStoreDep, PipelineDep
from server.vision.pipeline import PosePipeline

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api/people", tags=["people"])
# How long a pick waits for the frame that applies it (the camera gives several a second).
PICK_WAIT_S = 3.0


def _view(pipeline: PosePipeline) -> PeopleView:
    children = pipeline.children
    return PeopleView(
        in_view=sorted(children.in_view()),
        child_id=children.child_id,
        child_state=children.state,
    )


@router.get("", response_model=PeopleView)
async def people(pipeline: PipelineDep) -> PeopleView:
    """The people in view and the child."""
    return _view(pipeline)


@router.post(
    "/child",
    response_model=PeopleView,
    responses={
        403: {"description": "The session playing is not one of yours"},
        409: {"description": "Nobody with that id is in view, or they left before the next frame"},
        503: {"description": "No camera, or no frame came to apply the pick"},
    },
)
async def pick_child(
    pick: ChildPick,
    pipeline: PipelineDep,
    manager: ManagerDep,
    store: MaybeStoreDep,
    me: TherapistDep,
) -> PeopleView:
    """Make this person the child, answered once the next frame has applied it (409 when
    nobody with that id is in view or they left before that frame: pick again). Only for a
    session you see (403 otherwise)."""
    # Who is the child is the camera's view of the session playing: only for one you see.
    await asyncio.to_thread(check_camera, manager, store, me)
    try:
        applied = pipeline.pick_child(pick.person_id)
    except KeyError:
        raise HTTPException(
            status.HTTP_409_CONFLICT, f"person {pick.person_id} is not in view any more"
        ) from None
    try:
        taken = await asyncio.wait_for(asyncio.wrap_future(applied), PICK_WAIT_S)
    except TimeoutError:
        raise HTTPException(
            status.HTTP_503_SERVICE_UNAVAILABLE,
            f"no camera frame in {PICK_WAIT_S:.0f} s to apply the pick: check the camera",
        ) from None
    if not taken:
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"person {pick.person_id} left the view before the pick took effect: "
            "pick again once they are back",
        )
    logger.info("therapist picked person %d as the child", pick.person_id)
    return _view(pipeline)
