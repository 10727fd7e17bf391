"""The simulated robot's settings (``COMPTINE_ROBOT__TYPE=sim``, the default)."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Literal

from pydantic import BaseModel, Field

if TYPE_CHECKING:
    from server.robot.backends.base import Robot, RobotWiring


class SimRobotConfig(BaseModel):
    """The simulated robot: the pages draw it and speak with the browser's voice."""

    type: Literal["sim"] = Field(
        default="sim", title="Backend", description="The simulated, on-screen robot."
    )
    time_scale: float = Field(
        default=1.0,
        ge=0.0,
        title="Time scale",
        description="Multiplies how long the simulated robot takes to speak (1 real pace, "
        "0 instant: for tests).",
    )

    pages_speak: ClassVar[bool] = True
    guarded: ClassVar[bool] = False

    def build(self, wiring: RobotWiring) -> Robot:
        """The simulated robot, publishing its motions as "robot" events."""
        from server.robot.backends.sim.robot import SimulatedRobot

        return SimulatedRobot(wiring.publish, time_scale=self.time_scale)
