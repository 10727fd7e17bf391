"""Pauses the outside world imposes: the camera or robot lost (and back), the child gone.

A lost device pauses a running session and says so; when it is back the session resumes by
itself unless something else (the therapist, another device) still holds it paused. A child
out of view for longer than ``absence_pause_s`` pauses the session until the therapist
resumes it. These arrive from callbacks that must not block, so the pause itself runs as a
background task under the session's lock.
"""

from __future__ import annotations

import logging

from server.game.context import SessionContext
from server.game.events import alert_payload
from server.game.runner import Runner
from server.game.state import Device

logger = logging.getLogger(__name__)


class AutoPause:
    """Pauses and resumes a session on device and attention news."""

    def __init__(self, ctx: SessionContext, runner: Runner) -> None:
        self._ctx = ctx
        self._runner = runner

    # ----- devices -----

    def device_changed(self, device: Device, connected: bool) -> None:
        """``device`` was lost (pause and alert) or is back (resume); never blocks."""
        ctx, state = self._ctx, self._ctx.state
        if state.connected(device) == connected:
            return
        state.set_connected(device, connected)
        if state.status in ("ready", "ended"):
            ctx.publish_state()
            return
        if not connected:
            ctx.set_alert(
                f"{device}_lost", f"The {device} is lost: the game is paused until it is back."
            )
            if state.status == "running":
                self._runner.spawn(self._device_pause(device))
            elif state.status == "paused":
                state.reasons.add(device)
        else:
            ctx.clear_alert(f"{device}_lost")
            ctx.publish("alert", alert_payload(f"{device}_back", f"The {device} is back."))
            self._runner.spawn(self._device_resume(device))
        ctx.publish_state()

    async def _device_pause(self, device: Device) -> None:
        async with self._runner.lock:
            state = self._ctx.state
            if state.status == "running" and not state.connected(device):
                await self._runner.enter_pause(device)

    async def _device_resume(self, device: Device) -> None:
        async with self._runner.lock:
            state = self._ctx.state
            state.reasons.discard(device)
            if state.status == "paused" and not state.reasons:
                self._runner.leave_pause()
            else:
                self._ctx.publish_state()

    # ----- the child -----

    def child_gone(self) -> None:
        """The child has been out of view too long: pause and alert; never blocks."""
        self._runner.spawn(self._absence_pause())

    async def _absence_pause(self) -> None:
        ctx = self._ctx
        async with self._runner.lock:
            if ctx.state.status != "running":
                return
            await self._runner.enter_pause("absence")
            seconds = round(ctx.settings.absence_pause_s)
            ctx.set_alert(
                "absence",
                f"{ctx.settings.child_name} has been out of view for over {seconds} s: the "
                "session is paused. Resume when they are back.",
            )
