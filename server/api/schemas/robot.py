"""Bodies of the robot's routes: the emergency stop, its release, the base set down."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from pydantic import BaseModel, ConfigDict, Field

if TYPE_CHECKING:
    from server.robot.worker import RobotWorker, StopReport


class SetDown(BaseModel):
    """The robot set down facing its place."""

    heading_deg: float = Field(description="where the base faces now: 0, its place")
    was_deg: float | None = Field(description="what the server counted before (null: unknown)")


class Stopped(BaseModel):
    """What became of an emergency stop (or a release): whether the robot confirmed it."""

    stopped: bool = Field(description="the robot acknowledged the stop (same as acknowledged)")
    acknowledged: bool = Field(
        description="the robot confirmed the stop; when false, stop it by hand"
    )
    message: str
    latched: bool = Field(description="the stop holds: nothing moves until the release")
    stop_id: int | None = Field(
        default=None,
        description="the stop that holds, which a release names (POST /api/robot/release); "
        "null when none holds",
    )

    @classmethod
    def after_stop(cls, report: StopReport, robot: RobotWorker) -> Stopped:
        """The answer to an emergency stop: whether the robot confirmed it, and the latch."""
        ack = report.acknowledged
        return cls(stopped=ack, acknowledged=ack, message=report.message, **_latch(robot))

    @classmethod
    def after_release(cls, robot: RobotWorker) -> Stopped:
        """The answer to a release: nothing moves until a session resumes."""
        return cls(stopped=False, acknowledged=True, message=RELEASED, **_latch(robot))


RELEASED = "released: the robot stays still until a session resumes"


def _latch(robot: RobotWorker) -> dict[str, Any]:
    return {"latched": robot.stop_latched, "stop_id": robot.stop_id}


class Release(BaseModel):
    """A therapist's release of one emergency stop, named: the confirmation that they mean
    the stop they saw, not a newer one pressed since."""

    model_config = ConfigDict(extra="forbid")

    stop_id: int = Field(
        description="the stop released: stop_id from /api/health, the session's state or the "
        "stop's answer; a newer stop than the one named is not released (409)"
    )
