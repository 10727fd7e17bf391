"""WebSockets /ws/tablet and /ws/dashboard: the hub does the talking, this routes commands."""

from __future__ import annotations

import base64
import binascii
import logging
from typing import Any

from fastapi import APIRouter, WebSocket

from server.api.actions import ACTIONS, run_action
from server.deps import ServicesDep
from server.game.engine import InvalidAction
from server.game.hub import HubClient
from server.services import Services

logger = logging.getLogger(__name__)

router = APIRouter()


def _handler(services: Services) -> Any:
    async def handle(client: HubClient, topic: str, payload: dict[str, Any]) -> None:
        hub = services.hub
        if topic == "ready":
            return
        if topic == "camera_frame":
            reason = _camera_frame(services, payload)
            if reason:
                hub.send_error(client, reason)
            return
        # topic == "command" (only dashboards may send it: the hub checked)
        action = payload.get("action")
        if not isinstance(action, str) or action.replace("_", "-") not in ACTIONS:
            hub.send_error(client, f"unknown action {action!r}; one of {', '.join(ACTIONS)}")
            return
        session_id = payload.get("session_id")
        try:
            session = (
                services.manager.get(session_id)
                if isinstance(session_id, str)
                else services.current_session()
            )
        except KeyError:
            session = None
        if session is None:
            if action.replace("_", "-") == "emergency-stop":
                services.robot.emergency_stop()
                return
            hub.send_error(client, f"no session {session_id!r}" if session_id else "no session")
            return
        try:
            await run_action(session, action, payload)
        except InvalidAction as exc:
            hub.send_error(client, str(exc))

    return handle


def _camera_frame(services: Services, payload: dict[str, Any]) -> str | None:
    """Hand a page's camera frame (base64 JPEG) to the browser camera; a reason if refused."""
    push = services.browser_camera_push
    if push is None:
        return "this server's camera is not the browser's (start it with --camera browser)"
    data = payload.get("jpeg")
    if not isinstance(data, str):
        return 'camera_frame needs "jpeg": a base64 JPEG'
    try:
        push(base64.b64decode(data.split(",", 1)[-1], validate=True))
    except (binascii.Error, ValueError) as exc:
        return f"camera_frame: not a base64 JPEG ({exc})"
    return None


@router.websocket("/ws/tablet")
async def tablet_socket(websocket: WebSocket, services: ServicesDep) -> None:
    """The child's tablet page."""
    await services.hub.serve(websocket, "tablet", _handler(services))


@router.websocket("/ws/dashboard")
async def dashboard_socket(websocket: WebSocket, services: ServicesDep) -> None:
    """The therapist's dashboard."""
    await services.hub.serve(websocket, "dashboard", _handler(services))
