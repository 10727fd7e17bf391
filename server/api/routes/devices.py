"""The robot and the camera themselves: the emergency stop's release, the preview (the stop
itself is in server/api/routes/stop.py, behind a door of its own)."""

from __future__ import annotations

import asyncio
import logging
import math

from fastapi import APIRouter, HTTPException, Response

from server.api.guards.access import check_camera, release_refusal
from server.api.guards.credentials import TherapistDep
from server.api.refusal import Refusal
from server.api.schemas.robot import Release, SetDown, Stopped
from server.deps import ManagerDep, MaybePipelineDep, MaybeStoreDep, RobotDep, SettingsDep
from server.game.session.settings import InvalidAction
from server.i18n.catalogue import N_

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api", tags=["devices"])


@router.post(
    "/robot/release",
    response_model=Stopped,
    responses={
        403: {"description": "The session the stop paused is not one you see"},
        422: {"description": 'No stop named (the body is {"stop_id": N})'},
        409: {
            "description": "Not released: no stop holds, a newer stop than the one named "
            "holds, or the stop could not be kept on disk"
        },
    },
)
async def robot_release(
    manager: ManagerDep,
    robot: RobotDep,
    store: MaybeStoreDep,
    me: TherapistDep,
    body: Release | None = None,
) -> Stopped:
    """Release the emergency stop named by ``stop_id``; nothing moves: a paused session
    waits for its resume. Only an account that sees the session it paused may release it."""
    if body is None:  # a bare POST: a script's slip, or a button that did not ask first
        raise HTTPException(
            422,
            'say which stop you release: {"stop_id": N}, N being stop_id in /api/health or '
            "in the stop's answer",
        )
    refusal = await asyncio.to_thread(release_refusal, manager, store, me)
    if refusal:
        raise HTTPException(403, refusal)
    try:
        await manager.release_stop(body.stop_id)
    except InvalidAction as exc:
        raise Refusal.of(409, exc) from None
    manager.publish_state()
    return Stopped.after_release(robot)


@router.post(
    "/robot/set-down",
    response_model=SetDown,
    responses={409: {"description": "A session is playing, or the robot is busy"}},
)
async def robot_set_down(manager: ManagerDep, robot: RobotDep, me: TherapistDep) -> SetDown:
    """Say that the robot stands facing its place (put back there by hand): its heading is
    zero and known again, so base turns (where a session allows them) may resume. Refused
    while a session plays or the robot moves (a turn under way would count from the wrong
    place)."""
    active = manager.active
    if active is not None and active.status == "running":
        raise Refusal(409, N_("a session is playing: pause or end it first"))
    if robot.busy:  # a turn's call lasts as long as the turn
        raise Refusal(409, N_("the robot is moving: wait until it is still"))
    was = await manager.set_robot_down()
    logger.info("%s set the robot down facing its place", me.username)
    return SetDown(heading_deg=0.0, was_deg=None if was is None else round(math.degrees(was), 1))


@router.get(
    "/camera/preview.jpg",
    response_class=Response,
    responses={200: {"content": {"image/jpeg": {}}}, 403: {}, 404: {}},
)
def camera_preview(
    settings: SettingsDep,
    manager: ManagerDep,
    store: MaybeStoreDep,
    pipeline: MaybePipelineDep,
    me: TherapistDep,
) -> Response:
    """The latest camera frame as JPEG, only when the settings allow images (and not while
    a session of a child not shared with you plays)."""
    if not settings.allow_images:
        raise Refusal(403, N_("camera images are off (privacy): set COMPTINE_ALLOW_IMAGES=1"))
    check_camera(manager, store, me)
    jpeg = pipeline.latest_preview_jpeg() if pipeline is not None else None
    if jpeg is None:
        raise Refusal(404, N_("no camera frame yet"))
    return Response(jpeg, media_type="image/jpeg", headers={"Cache-Control": "no-store"})
