"""The therapist's overrides of a target's status, and whether each is in force.

Statuses stay computed from the trials (server/reports/mastery.py); an override is a record
of its own beside them, dated, signed, with its reason, and never deleted (only with the
child). **An override holds from when it was made until the first of:** it is withdrawn; a
newer override of the same target replaces it; the computed status changes after it (a
session played after the override gives the target a new status: the trials have spoken
since, and the computed status holds again). A session that leaves the computed status as
it was leaves the override in force.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from server.reports.mastery import Status, Target
from server.store.target_overrides import StoredOverride

OverrideState = Literal["in_force", "withdrawn", "replaced", "lapsed"]


@dataclass(frozen=True)
class Override:
    """A stored override and where it stands.

    Attributes:
        stored: the override as stored.
        state: ``in_force``; ``withdrawn``; ``replaced`` (a newer override of the same
            target); ``lapsed`` (the computed status changed after it).
    """

    stored: StoredOverride
    state: OverrideState


def _state(override: StoredOverride, newer: bool, target: Target | None) -> OverrideState:
    if override.withdrawn_at is not None:
        return "withdrawn"
    if newer:
        return "replaced"
    if target is None or target.since > override.made_at:
        return "lapsed"
    return "in_force"


def override_states(
    overrides: Sequence[StoredOverride], targets: Sequence[Target]
) -> list[Override]:
    """Each override (oldest first, as stored) with its state against the computed targets."""
    by_gesture = {t.gesture: t for t in targets}
    latest = {o.gesture: o.id for o in sorted(overrides, key=lambda o: (o.made_at, o.id))}
    return [
        Override(o, _state(o, latest[o.gesture] != o.id, by_gesture.get(o.gesture)))
        for o in overrides
    ]


def in_force(overrides: Sequence[Override], gesture: str) -> Override | None:
    """The override of ``gesture`` in force, if any (at most one is)."""
    return next(
        (o for o in overrides if o.stored.gesture == gesture and o.state == "in_force"), None
    )


def shown_status(target: Target, override: Override | None) -> Status:
    """The status the therapist set while their override holds, else the computed one."""
    if override is None:
        return target.status
    status: Status = override.stored.status  # type: ignore[assignment]
    return status
