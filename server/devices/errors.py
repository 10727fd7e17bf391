"""The errors every device (a robot backend, a camera) raises, below both: a camera on the
robot's head and the robot itself fail the same way."""

from __future__ import annotations


class BackendUnavailable(RuntimeError):
    """A backend that cannot run here; the message tells the user what to do."""


class RobotError(RuntimeError):
    """A robot call that failed; the message says what, for the therapist."""
