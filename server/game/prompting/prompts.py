"""The least-to-most prompt ladder and what the robot says at each rung.

Rung 0 is the independent opportunity. Each failure (no response, or a wrong pose held)
climbs one rung: 1 repeats the invitation (verbal), 2 demonstrates again more slowly with the
picture highlighted (gestural), 3 asks the therapist on the dashboard for a model or physical
prompt. The ladder is bounded (``prompt_rungs``, default 3): after the last rung the line is
recorded and the game moves on, never an endless retry.

:data:`PROMPT_LEVELS` is the one definition of the levels' numbers and names (as therapists
name them; the catalogue translates them): the dashboard's ladder and trial table, the session
settings' description and the reports all read it, so a level is called the same everywhere.
Its number is the rung, the one :class:`~server.game.trials.records.TrialRecord` stores.

What the camera saw in the failed window shapes the next rung without renumbering it
(:func:`coached`): an attempt hears what to fix and sees the gesture again slowly, a child
who was facing away sees it again, a still child is encouraged.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Literal

from server.i18n.catalogue import N_, translate

if TYPE_CHECKING:
    from server.game.prompting.causes import Finding

logger = logging.getLogger(__name__)

PromptKind = Literal["independent", "verbal", "gestural", "therapist"]
LADDER: tuple[PromptKind, ...] = ("verbal", "gestural", "therapist")
SLOW_SPEED = 0.6
MAX_RUNGS = 5

# The robot's sentences by what they are for, in English; :func:`phrase` says them in the
# child's language (the catalogue, locale/).
PHRASES: dict[str, str] = {
    "invite": N_("Your turn, {name}!"),
    "verbal": N_("Come on {name}, do like me: {label}!"),
    "gestural": N_("Watch carefully, {name}. I'll do it again, slowly."),
    "therapist": N_("Shall we do it together, {name}?"),
    "move_on": N_("That's all right, {name}. Let's go on!"),
    "recall": N_("{name}, where are you? Come and play with me!"),
    "look_here": N_("{name}, look at me!"),
    "wave": N_("Hello {name}!"),
    "look": N_("{name}, look at me! I'll show you."),
    "encourage": N_("You can do it, {name}! Try with me."),
    "rest": N_("Let's have a little rest, {name}. Breathe with me."),
    "intro": N_("Hello {name}! Shall we play together? Watch me."),
    "go_on": N_("Hello again, {name}! Let's go on with the rhyme. Watch me."),
    "outro": N_("All done, {name}. Thank you, goodbye!"),
}


@dataclass(frozen=True)
class PromptLevel:
    """One level of the ladder, as the pages and reports name it.

    Attributes:
        number: the rung (0 independent), as trial records store it.
        kind: the prompt given at this level.
        english_name: its name, in English (:meth:`name` translates it).
        english_meaning: what the robot (or the therapist) does at this level, in English.
    """

    number: int
    kind: PromptKind
    english_name: str
    english_meaning: str

    def name(self, language: str = "en") -> str:
        """The level's name in ``language`` (English when the catalogues lack it)."""
        return translate(language, self.english_name)

    def meaning(self, language: str = "en") -> str:
        """What is done at this level, in ``language``."""
        return translate(language, self.english_meaning)


PROMPT_LEVELS: tuple[PromptLevel, ...] = (
    PromptLevel(0, "independent", N_("independent"), N_("the robot shows the line once and waits")),
    PromptLevel(1, "verbal", N_("verbal"), N_("the robot asks again")),
    PromptLevel(
        2,
        "gestural",
        N_("gestural"),
        N_("the robot shows it again slowly, picture highlighted"),
    ),
    PromptLevel(
        3,
        "therapist",
        N_("model / physical"),
        N_("the therapist models the pose or guides the child"),
    ),
)


def prompt_level(number: int) -> PromptLevel:
    """The level of rung ``number``; rungs past the last repeat it, as :func:`ladder_step`
    does.

    Raises:
        ValueError: a negative number.
    """
    if number < 0:
        raise ValueError(f"prompt level must be >= 0, not {number}")
    return PROMPT_LEVELS[min(number, len(PROMPT_LEVELS) - 1)]


def prompt_level_name(number: int, language: str = "en") -> str:
    """The name of prompt level ``number`` in ``language`` ("2" -> "gestural")."""
    return prompt_level(number).name(language)


def rungs_description() -> str:
    """What the ``prompt_rungs`` setting counts, the levels numbered (for its description)."""
    levels = ", ".join(f"{level.number} {level.name()}" for level in PROMPT_LEVELS)
    return f"prompts after the independent try (levels: {levels})"


# The languages the robot speaks (those of the catalogues), by their own names.
LANGUAGE_NAMES: dict[str, str] = {"fr": "Français", "en": "English"}


def phrase(key: str, language: str, **values: str) -> str:
    """A robot sentence in ``language`` (English when there is none), filled in."""
    return translate(language, PHRASES[key], **values)


@dataclass(frozen=True)
class PromptStep:
    """What the game does at one rung before opening the response window.

    Attributes:
        rung: 0 independent, then 1..prompt_rungs.
        kind: the prompt given.
        demonstrate: the robot shows the gesture (again).
        speed: gesture speed factor.
        highlight: the tablet highlights the picture.
        ask_therapist: the dashboard asks the therapist for a model or physical prompt.
        say_before: phrase key said before a demonstration, if any.
        say_after: phrase key said to open the response window.
        coach: a sentence said first, from the last window's cause (see :func:`coached`).
    """

    rung: int
    kind: PromptKind
    demonstrate: bool
    speed: float
    highlight: bool
    ask_therapist: bool
    say_before: str | None
    say_after: str
    coach: str | None = None


def ladder_step(rung: int) -> PromptStep:
    """The step of ``rung``; rungs past 3 repeat the therapist rung.

    Raises:
        ValueError: a negative rung.
    """
    if rung < 0:
        raise ValueError(f"rung must be >= 0, not {rung}")
    if rung == 0:
        return PromptStep(0, "independent", True, 1.0, False, False, None, "invite")
    kind = LADDER[min(rung, len(LADDER)) - 1]
    if kind == "verbal":
        return PromptStep(rung, kind, False, 1.0, False, False, None, "verbal")
    if kind == "gestural":
        return PromptStep(rung, kind, True, SLOW_SPEED, True, False, "gestural", "invite")
    return PromptStep(rung, kind, False, 1.0, True, True, None, "therapist")


def coached(
    step: PromptStep, finding: Finding | None, *, fix_text: str | None, encourage: str
) -> PromptStep:
    """``step`` adapted to why the last window failed (rung and kind unchanged).

    Args:
        step: the rung's step.
        finding: the last window's analysis (None: the first window, or nothing to adapt).
        fix_text: the sentence naming the fix, when the child's attempt had one.
        encourage: the encouragement sentence.

    Returns:
        For an attempt, the fix said first and the gesture demonstrated slowly (unless the
        therapist models it at this rung); for a child who was facing away (and has just
        been called back), the gesture demonstrated again; for a still child,
        encouragement first; else ``step``.
    """
    cause = finding.cause if finding is not None else None
    if cause == "inattentive":
        return step if step.ask_therapist else replace(step, demonstrate=True)
    if cause == "attempted":
        if step.ask_therapist:
            return replace(step, coach=fix_text)
        return replace(step, demonstrate=True, speed=min(step.speed, SLOW_SPEED), coach=fix_text)
    if cause == "no_movement":
        return replace(step, coach=encourage)
    return step
