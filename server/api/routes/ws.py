"""WebSockets /ws/tablet and /ws/dashboard: the hub does the talking, this routes commands."""

from __future__ import annotations

import asyncio
import base64
import binascii
import logging
from typing import Any

from fastapi import APIRouter, WebSocket, status
from fastapi.concurrency import run_in_threadpool

from server.api.actions import ACTIONS, run_action
from server.api.guards.access import release_refusal, sees_settings
from server.api.guards.credentials import principal_of, same_origin, tablet_paired
from server.api.guards.socket_access import PRIVATE_COMMANDS, principal_on
from server.api.stamp import STAMP_KEY
from server.deps import ServicesDep
from server.game.session.engine import GameSession, InvalidAction
from server.pages.hub import HubClient
from server.services import Services
from server.vision.cameras.browser.limits import MAX_JPEG_BYTES
from server.vision.cameras.browser.source import FrameRefused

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
        stamp = payload.pop(STAMP_KEY, None)  # put there on arrival (_urgent)
        action = payload.get("action")
        if action in STOP_ACTIONS:  # taken ahead of the queue (_urgent): never here
            await _stop_sessions(services)
            return
        if action == "release":  # the robot's too, never a session's alone
            reason = await _release(services, client, payload.get("stop_id"))
            if reason:
                hub.send_error(client, reason)
            services.manager.publish_state()
            return
        if not isinstance(action, str) or action.replace("_", "-") not in ACTIONS:
            known = ", ".join([*ACTIONS, "release"])
            hub.send_error(client, f"unknown action {action!r}; one of {known}")
            return
        session_id = payload.get("session_id")
        try:
            session = (
                services.manager.get(session_id)
                if isinstance(session_id, str)
                else services.manager.current()
            )
        except KeyError:
            session = None
        if session is None:
            hub.send_error(client, f"no session {session_id!r}" if session_id else "no session")
            return
        if action not in PRIVATE_COMMANDS and not await _sees(services, client, session):
            hub.send_error(
                client,
                f"{action} refused: this session is not one of yours (Pause and Stop still "
                "work; ask its therapist or an admin to share the child)",
            )
            return
        # The command's own fields (e.g. an override's outcome), in the therapist's name.
        fields = {k: v for k, v in payload.items() if k not in ("action", "session_id")}
        principal = getattr(client.websocket.state, "principal", None)
        if principal is not None:
            fields["by"] = principal.name
        try:
            if action == "start":  # through the manager: it ends a goodbye first, as REST does
                await services.manager.start(session, stamp=stamp)
            else:
                await run_action(session, action, fields, stamp)
        except InvalidAction as exc:
            hub.send_error(client, exc.message, exc.words)

    return handle


STOP_ACTIONS = frozenset({"emergency-stop", "emergency_stop"})


async def _release(services: Services, client: HubClient, stop_id: object) -> str:
    """Release the stop ``stop_id`` for this page's account; "" once done, else why not."""
    if not isinstance(stop_id, int) or isinstance(stop_id, bool):
        return 'release needs "stop_id": the stop it releases (the state\'s stop_id)'
    principal = principal_on(client)
    if principal is None:
        return "release refused: log in again"
    refusal = await asyncio.to_thread(release_refusal, services.manager, services.store, principal)
    if refusal:
        return refusal
    try:
        await services.manager.release_stop(stop_id)
    except InvalidAction as exc:
        return exc.message
    return ""


async def _sees(services: Services, client: HubClient, session: GameSession) -> bool:
    """Whether the page's account sees the session (a database read, off the loop)."""
    principal = principal_on(client)
    if principal is None or principal.is_admin:
        return principal is not None
    return await asyncio.to_thread(sees_settings, services.store, principal, session.settings)


def _urgent(services: Services) -> Any:
    """The emergency stop, taken as soon as it is read: latched on this line, ahead of the
    commands this page sent before it, whatever they are waiting for. Every other command is
    stamped here with the stop's generation, as it arrives (whatever the page put under that
    key is replaced): it waits its turn behind this page's others, and a stop or release
    meanwhile refuses it."""

    def urgent(client: HubClient, topic: str, payload: dict[str, Any]) -> bool:
        del client
        if topic != "command":
            return False
        if payload.get("action") not in STOP_ACTIONS:
            payload[STAMP_KEY] = services.robot.stop_generation
            return False
        services.robot.stop_now()  # latched now; the session is told next
        services.spawn(_stop_sessions(services))
        return True

    return urgent


async def _stop_sessions(services: Services) -> None:
    await services.manager.emergency_stop()
    services.manager.publish_state()


def _camera_frame(services: Services, payload: dict[str, Any]) -> str | None:
    """Hand a page's camera frame (base64 JPEG) to the browser camera; a reason if refused."""
    push = services.browser_camera_push
    if push is None:
        return "this server's camera is not the browser's (start it with --camera browser)"
    data = payload.get("jpeg")
    if not isinstance(data, str):
        return 'camera_frame needs "jpeg": a base64 JPEG'
    encoded = data.split(",", 1)[-1]
    # Checked before decoding: base64 is 4 characters for 3 bytes.
    if len(encoded) > 4 * (MAX_JPEG_BYTES // 3 + 1):
        return f"camera_frame: over {MAX_JPEG_BYTES // 1024} KiB: send smaller JPEGs"
    try:
        raw = base64.b64decode(encoded, validate=True)
    except binascii.Error as exc:
        return f"camera_frame: not a base64 JPEG ({exc})"
    try:
        push(raw)  # checks the header only; the pipeline's thread decodes
    except FrameRefused as exc:
        return f"camera_frame refused: {exc}"
    except ValueError as exc:
        return f"camera_frame: {exc}"
    return None


@router.websocket("/ws/tablet")
async def tablet_socket(websocket: WebSocket, services: ServicesDep) -> None:
    """The child's tablet page: a paired tablet (or a logged-in therapist's preview)."""
    # Pepper's tablet loads its page from this server: its socket is same-origin.
    if not same_origin(websocket, services.settings.public_base_url):
        await _refuse(websocket, "the tablet socket only opens from this server's pages")
        return
    if not tablet_paired(websocket, services.pairing_token) and not await _therapist(
        websocket, services
    ):
        await _refuse(websocket, "this tablet is not paired: open the pairing address")
        return
    await services.hub.serve(websocket, "tablet", _handler(services))


@router.websocket("/ws/dashboard")
async def dashboard_socket(websocket: WebSocket, services: ServicesDep) -> None:
    """The therapist's dashboard: a login cookie (from one of this server's pages) or a token."""
    if not same_origin(websocket, services.settings.public_base_url):
        await _refuse(websocket, "the dashboard socket only opens from this server's pages")
        return
    if not await _therapist(websocket, services):
        await _refuse(websocket, "log in first, or send an API token")
        return
    principal = websocket.state.principal
    await services.hub.serve(
        websocket,
        "dashboard",
        _handler(services),
        _urgent(services),
        trusted=principal.is_admin,
    )


async def _therapist(websocket: WebSocket, services: Services) -> bool:
    """Whether a therapist opens the socket (then kept on it: commands are in their name)."""
    principal = await run_in_threadpool(
        principal_of, websocket, services.accounts, services.stop_passes
    )
    websocket.state.principal = principal
    return principal is not None and not principal.must_change_password


async def _refuse(websocket: WebSocket, reason: str) -> None:
    """Refuse the handshake: the client sees HTTP 403 (policy violation on the socket)."""
    logger.info("socket %s refused: %s", websocket.url.path, reason)
    await websocket.close(code=status.WS_1008_POLICY_VIOLATION, reason=reason)
