"""The emergency stop's routes, behind a door of their own (server/auth/stop_pass.py): no
database read, no live login needed, for a therapist's page or script that was logged in.

Both routes latch the stop before anything else awaits (the robot worker's lock, nothing
more), then tell the session and wait for the robot's answer on the stop's own thread.
"""

from __future__ import annotations

import logging
from typing import Any

from fastapi import APIRouter, Depends

from server.api.guards.credentials import require_stopper
from server.api.refusal import Refusal
from server.api.schemas.robot import Stopped
from server.api.schemas.sessions import SessionStopped
from server.deps import ManagerDep, RobotDep
from server.i18n.catalogue import N_

logger = logging.getLogger(__name__)

router = APIRouter(prefix="/api", dependencies=[Depends(require_stopper)])


@router.post("/robot/emergency-stop", response_model=Stopped, tags=["devices"])
async def robot_emergency_stop(manager: ManagerDep, robot: RobotDep) -> Stopped:
    """Latch the emergency stop: the robot halts now and nothing moves until the release.

    Never refused, session or not (the active session pauses until the release), and never
    to a page or script that was logged in, even once its login has ended or while the
    database is locked. The answer says honestly whether the robot confirmed the stop: when
    ``acknowledged`` is false, the robot may still be moving: stop it by hand.
    """
    report = await manager.emergency_stop()
    manager.publish_state()
    return Stopped.after_stop(report, robot)


@router.post(
    "/sessions/{session_id}/emergency-stop",
    response_model=SessionStopped,
    tags=["sessions"],
    responses={404: {"description": "No such session (the robot is stopped all the same)"}},
)
async def session_emergency_stop(session_id: str, manager: ManagerDep, robot: RobotDep) -> Any:
    """Latch the emergency stop: the robot halts, the session pauses until the release.

    Never refused: the robot is stopped even when the session named does not exist (then
    404). The session stays paused until the release (POST /api/robot/release) and then a
    resume; ``robot_stop`` says whether the robot confirmed the stop.
    """
    report = await manager.emergency_stop()  # the robot's, whichever session plays
    manager.publish_state()
    try:
        session = manager.get(session_id)
    except KeyError:
        raise Refusal(
            404, N_("no session {session_id}; the robot is stopped"), session_id=repr(session_id)
        ) from None
    return {**session.snapshot().payload(), "robot_stop": Stopped.after_stop(report, robot)}
