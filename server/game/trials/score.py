"""A session's score, and how close a pose came in percent: the one definition the dashboard,
the reports and the data sheet read, so they never disagree about the same trials.

Rates are shares of the *scored* trials: a skipped line gave the child no opportunity to
respond, so it is counted and listed but left out of every rate. Takes trial outcomes (the
records', in memory or stored); gives counts and shares.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass

from server.game.trials.records import OUTCOMES

# The outcomes rates are computed over: a skipped line gave the child no opportunity.
SCORED_OUTCOMES = ("independent_correct", "prompted_correct", "incorrect", "no_response")
CORRECT_OUTCOMES = ("independent_correct", "prompted_correct")


@dataclass(frozen=True)
class Tally:
    """Counts of outcomes over some trials, and the shares of the scored ones.

    Attributes:
        counts: trials per outcome (every outcome, skipped included, zero when absent).
    """

    counts: dict[str, int]

    @classmethod
    def of(cls, outcomes: Iterable[str]) -> Tally:
        """The tally of these outcomes."""
        found = Counter(outcomes)
        return cls({name: found.get(name, 0) for name in OUTCOMES})

    @property
    def total(self) -> int:
        """Every trial, skipped ones included."""
        return sum(self.counts.values())

    @property
    def scored(self) -> int:
        """Trials with an opportunity to respond (skipped ones left out)."""
        return sum(self.counts[name] for name in SCORED_OUTCOMES)

    @property
    def correct(self) -> int:
        """Scored trials correct, independently or prompted."""
        return sum(self.counts[name] for name in CORRECT_OUTCOMES)

    def share(self, outcome: str) -> float | None:
        """``outcome``'s share of the scored trials, in [0, 1]; None without any."""
        return self.counts[outcome] / self.scored if self.scored else None

    @property
    def success(self) -> float | None:
        """Share of scored trials correct, independently or prompted."""
        return self.correct / self.scored if self.scored else None


def close_percent(similarity: float) -> int:
    """How close a pose came, in whole percent, halves rounded up: ``0.985`` is 99.

    The dashboard's script does the same sum (``Math.floor(s * 100 + 0.5)``) on the same
    stored value, so both show the same figure.
    """
    return math.floor(similarity * 100 + 0.5)
