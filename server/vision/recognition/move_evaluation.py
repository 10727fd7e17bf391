"""How the game would judge recorded takes: per movement, recall and false acceptance.

A take is played, from its first frame, through the recogniser the game uses (the static
classifier and every movement recogniser), for one response window. The game accepts a
line's gesture when that gesture is held over the confidence threshold for the hold time
before any other gesture is (server/game/prompting/judge.py): the first gesture held is the
take's *answer*. For a movement L, recall is the share of L's takes answered L, and
false_accept the share of every other take (other movements, static poses and ``none``)
answered L. The answers make a confusion matrix over takes.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any

from server.vision.recognition.classifier import NONE_LABEL
from server.vision.recognition.hysteresis import HoldTimer
from server.vision.recognition.recogniser import Recogniser
from server.vision.takes import Take


@dataclass(frozen=True)
class Answer:
    """What the game made of one take."""

    take: Take
    label: str
    at_s: float | None


def answer(
    recogniser: Recogniser,
    take: Take,
    *,
    window_s: float = 8.0,
    hold_s: float = 0.5,
    threshold: float = 0.5,
) -> Answer:
    """The first gesture held in the take's first ``window_s`` seconds (``none``: none)."""
    recogniser.reset()
    hold = HoldTimer(hold_s, threshold)
    for t, sk in take.timed():
        if t > window_s:
            break
        scores = recogniser.update(t, sk)
        held = hold.update(t, scores.label, scores.confidence)
        if held is not None and held != NONE_LABEL:
            return Answer(take, held, t)
    return Answer(take, NONE_LABEL, None)


@dataclass
class MoveFigures:
    """Recall and false acceptance of one movement over a set of takes."""

    takes: int
    accepted: int
    others: int
    falsely_accepted: int

    @property
    def recall(self) -> float:
        """Share of its own takes the game accepts for it."""
        return self.accepted / self.takes if self.takes else 0.0

    @property
    def false_accept(self) -> float:
        """Share of every other take the game accepts for it."""
        return self.falsely_accepted / self.others if self.others else 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready figures (``recall`` null without a take of the movement,
        ``false_accept`` null without any other take)."""
        return {
            "takes": self.takes,
            "recall": round(self.recall, 4) if self.takes else None,
            "false_accept": round(self.false_accept, 4) if self.others else None,
        }


def figures(answers: Iterable[Answer], labels: Iterable[str]) -> dict[str, MoveFigures]:
    """Each of ``labels``' figures from the answers."""
    answers = list(answers)
    out = {}
    for label in labels:
        own = [a for a in answers if a.take.label == label]
        rest = [a for a in answers if a.take.label != label]
        out[label] = MoveFigures(
            len(own),
            sum(a.label == label for a in own),
            len(rest),
            sum(a.label == label for a in rest),
        )
    return out


@dataclass
class MoveEvaluation:
    """Every take's answer, with the figures in all and per subject."""

    answers: list[Answer]
    movements: list[str]

    def confusion(self) -> tuple[list[str], list[list[int]]]:
        """Rows: the takes' labels; columns: the answers (takes counted)."""
        truth = sorted({a.take.label for a in self.answers})
        given = {a.label for a in self.answers}
        labels = [*self.movements, *sorted((set(truth) | given) - set(self.movements))]
        index = {lab: i for i, lab in enumerate(labels)}
        m = [[0] * len(labels) for _ in labels]
        for a in self.answers:
            m[index[a.take.label]][index[a.label]] += 1
        return labels, m

    def per_subject(self) -> dict[str, dict[str, MoveFigures]]:
        """Per subject, each movement's figures on that subject's takes."""
        by: dict[str, list[Answer]] = defaultdict(list)
        for a in self.answers:
            by[a.take.subject].append(a)
        return {who: figures(ans, self.movements) for who, ans in sorted(by.items())}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``moves`` (in all), ``per_subject``, ``labels`` and ``confusion``."""
        labels, m = self.confusion()
        own = {a.take.label for a in self.answers}
        return {
            "takes": len(self.answers),
            "moves": {
                k: v.to_dict() for k, v in figures(self.answers, self.movements).items() if k in own
            },
            # Every movement, for every subject: a subject without a take of a movement
            # still has takes it may wrongly accept for it.
            "per_subject": {
                who: {k: v.to_dict() for k, v in figs.items() if k in own}
                for who, figs in self.per_subject().items()
            },
            "labels": labels,
            "confusion": m,
        }


def _answers(
    make_recogniser: Callable[[], Recogniser],
    takes: list[Take],
    window_s: float,
    hold_s: float,
    threshold: float,
) -> tuple[list[Answer], list[str]]:
    recogniser = make_recogniser()
    answers = [
        answer(recogniser, take, window_s=window_s, hold_s=hold_s, threshold=threshold)
        for take in takes
    ]
    return answers, [m.pose_id for m in recogniser.movements]


def evaluate_takes(
    make_recogniser: Callable[[], Recogniser],
    takes: Iterable[Take],
    *,
    window_s: float = 8.0,
    hold_s: float = 0.5,
    threshold: float = 0.5,
    workers: int = 1,
) -> MoveEvaluation:
    """Play every take through a recogniser (reset between takes) and gather answers.

    Args:
        make_recogniser: makes the recogniser (with ``workers`` > 1, a picklable callable:
            each process makes its own).
        workers: processes to share the takes among (each take is judged alone, so the
            answers do not depend on how they are shared).
    """
    takes = list(takes)
    if workers <= 1 or len(takes) < 2:
        answers, movements = _answers(make_recogniser, takes, window_s, hold_s, threshold)
        return MoveEvaluation(answers, movements)
    shares = [takes[i::workers] for i in range(workers)]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        done = list(
            pool.map(
                _answers,
                [make_recogniser] * workers,
                shares,
                [window_s] * workers,
                [hold_s] * workers,
                [threshold] * workers,
            )
        )
    # Back in the takes' order: share i holds takes i, i + workers, ...
    answers = [done[i % workers][0][i // workers] for i in range(len(takes))]
    return MoveEvaluation(answers, done[0][1])
