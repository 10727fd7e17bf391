"""A synthetic clip (:class:`Sequence`: timed skeletons and what the person does) and the
viewpoints clips are drawn from by default: what the clip generators share
(sequences.py for the moulinet and its negatives, moves/ for the other movements)."""

from __future__ import annotations

from dataclasses import dataclass

from server.vision.skeleton import Skeleton
from server.vision.synthetic.body import ViewRange

Frame = tuple[float, Skeleton | None]
# The clips' viewpoints by default: the spread the movement recogniser was built on
# (upright people, turned up to 40 degrees); the static poses draw from a wider one.
MOVEMENT_VIEW = ViewRange(
    yaw_sd_deg=15.0, max_yaw_deg=40.0, pitch_deg=(-20.0, 20.0), lean_share=0.0
)


@dataclass(frozen=True)
class Sequence:
    """One synthetic clip.

    Attributes:
        label: the movement's pose id (``rolling_hands``) or ``"none"``.
        kind: what the person does (see the module docstring).
        frames: ``(t, skeleton or None)`` in seconds from 0.
    """

    label: str
    kind: str
    frames: list[Frame]
