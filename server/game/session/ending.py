"""How a session ends, and what the robot and the tablet say then.

Praise what was done, never more: a session the child went through with most lines right
ends with the rhyme's own goodbye (which may say "you played so well"); one with few or no
lines right ends with thanks and, when there were some, the count of gestures done together;
a session the therapist stopped before its last line ends quietly (the robot says nothing:
the therapist ended it for a reason, and the tablet only says goodbye).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Literal

from server.game.trials.records import TrialRecord
from server.i18n.catalogue import N_, translate, translate_plural

Ending = Literal["complete", "tried", "stopped"]
ENDINGS: tuple[Ending, ...] = ("complete", "tried", "stopped")
CORRECT = frozenset({"independent_correct", "prompted_correct"})

# A session ends "complete" (the rhyme's own praise) when at least this share of its lines
# was done right; below it the goodbye thanks the child for what was done instead.
PRAISED_SHARE = 0.5

# The robot's goodbyes when the rhyme's own does not fit, in English (the catalogue translates).
_TRIED_NONE = N_("That's all for today, {name}. Thank you for coming to play. Goodbye!")


def correct_lines(records: Iterable[TrialRecord]) -> set[int]:
    """The lines whose last trial was a correct response (a repeated line counts once)."""
    last: dict[int, str] = {}
    for record in records:
        if record.outcome != "skipped":
            last[record.line_index] = record.outcome
    return {line for line, outcome in last.items() if outcome in CORRECT}


def ending_of(*, played_all: bool, correct: int, line_count: int) -> Ending:
    """How a session ends: ``stopped`` before its last line, else ``complete`` with at least
    :data:`PRAISED_SHARE` of its ``line_count`` lines ``correct``, else ``tried``."""
    if not played_all:
        return "stopped"
    return "complete" if correct >= PRAISED_SHARE * line_count else "tried"


def farewell(ending: Ending, *, outro: str, language: str, name: str, correct: int) -> str:
    """What the robot says at the end (``outro``: the rhyme's own goodbye, for ``complete``;
    ``stopped`` sessions get no goodbye from the robot and are not asked for one)."""
    if ending == "complete":
        return outro
    if correct == 0:
        return translate(language, _TRIED_NONE, name=name)
    return translate_plural(
        language,
        "All done, {name}. You did {n} gesture with me. Thank you, goodbye!",
        "All done, {name}. You did {n} gestures with me. Thank you, goodbye!",
        correct,
        name=name,
    )
