"""What /api/health answers: the server, the robot, the camera and the stop."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field


class Health(BaseModel):
    """Whether the server, the robot and the camera are up."""

    status: Literal["ok", "degraded"]
    version: str
    robot: str = Field(description="robot backend: sim or naoqi")
    robot_connected: bool
    camera: str = Field(
        description="the camera's kind (sim-child, webcam, file, url, browser, naoqi, replay), "
        "never its address or credentials"
    )
    camera_connected: bool
    active_session: str | None = Field(
        description="the playing session's id: told to a therapist only (null to a stranger)"
    )
    rhymes: int
    refused_rhymes: int
    stop_latched: bool = Field(
        description="the robot's emergency stop holds (after a restart too) until released"
    )
    stop_id: int | None = Field(
        description="the stop that holds, which a release names; null when none holds"
    )
    stop_kept: bool = Field(
        description="false when the latched stop could not be written to disk: a restart "
        "would lose it, and it is not released until the data folder can be written"
    )
    heading_known: bool = Field(
        description="where the base faces is known; false: no base turn until a therapist "
        "has put the robot back facing its place and said so (POST /api/robot/set-down)"
    )
    heading_deg: float | None = Field(
        description="how far the base stands turned from where it was set down, degrees "
        "(positive: to its left); null when unknown"
    )
