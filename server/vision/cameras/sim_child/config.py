"""The simulated child as a camera (``sim-child``, ``sim-child:SEED`` for another child):
skeletons drawn by the synthetic body generator, for demos and tests without a person."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Literal

from pydantic import BaseModel, Field

if TYPE_CHECKING:
    from server.vision.cameras.base import CameraWiring
    from server.vision.cameras.sim_child.source import SimChildSource


class SimChildCameraConfig(BaseModel):
    """The simulated child, seeded (another seed, another child)."""

    kind: Literal["sim-child"] = "sim-child"
    seed: int | None = Field(
        default=None, ge=0, description="The child's random seed; the wiring's when unset."
    )

    gives_skeletons: ClassVar[bool] = True
    usage: ClassVar[str] = "sim-child[:SEED]"

    @classmethod
    def from_arg(cls, arg: str) -> SimChildCameraConfig:
        """``sim-child`` or ``sim-child:SEED``."""
        if not arg:
            return cls()
        if not arg.isdigit():
            raise ValueError("sim-child takes a seed number, e.g. sim-child:3")
        return cls(seed=int(arg))

    @property
    def spec(self) -> str:
        """``sim-child`` or ``sim-child:SEED``."""
        return "sim-child" if self.seed is None else f"sim-child:{self.seed}"

    def open(self, wiring: CameraWiring) -> SimChildSource:
        """The child, at the wiring's rate."""
        from server.vision.cameras.sim_child.source import SimChild, SimChildConfig, SimChildSource

        seed = wiring.seed if self.seed is None else self.seed
        return SimChildSource(SimChild(SimChildConfig(seed=seed)), fps=wiring.fps)
