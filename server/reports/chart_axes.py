"""What every chart of the reports shares about its axes: the sessions along the bottom
(numbered, dated, shrinking past a few), numbers as the language writes them, the sentence
shown instead of an empty chart, and what makes a small sample and how its legend says so.

Takes matplotlib axes and the reports' figures; gives nothing back but what it draws. Used by
server/reports/charts.py and the programme's charts (server/reports/target_charts.py).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from server.i18n.catalogue import translate_plural
from server.i18n.formats import date_text, number_text, time_text
from server.reports.stats import SessionStats
from server.reports.words import word

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

NO_DATA_HEIGHT = 2.5  # inches
# Room between a title and its plot (points), so no title touches what it names.
TITLE_PAD = 14
# Fewer scored trials than this make a small sample: one trial then moves a share by more than
# 20 points, and a "100 %" of 2 trials is an anecdote, not a rate; the charts mark it.
SMALL_SAMPLE = 5
FRAME_COLOUR = "#333333"
# Sessions whose labels fit with the full date at the tick font (the plot is 6.5 to 7.5 of
# the figure's 11 inches, the legend takes the rest); past them a label is "05/01" wide, 3.2
# em of digits, and with some room between its font shrinks to fit (8 pt at the least).
FULL_DATE_SESSIONS = 6
PLOT_WIDTH_PT = 6.5 * 72
SHORT_LABEL_EM = 3.6


def small_sample_words(language: str) -> str:
    """The legend of a bar drawn from too few trials to trust (the one word only the charts
    use; the pages' words are in server/reports/words.py)."""
    return translate_plural(
        language,
        "Small sample:\nfewer than {n} trial",
        "Small sample:\nfewer than {n} trials",
        SMALL_SAMPLE,
    )


def is_small_sample(scored: int) -> bool:
    """Whether a bar of ``scored`` trials is a small sample (see :data:`SMALL_SAMPLE`)."""
    return scored < SMALL_SAMPLE


def session_label(
    stats: SessionStats,
    number: int,
    *,
    counted: bool = False,
    year: bool = True,
    language: str = "en",
) -> str:
    """A session's tick label: its number (↻ when it was resumed after an interruption) and
    its day and time as the report's tables write them, with ``counted`` its scored trials
    ("n=8", for the charts whose marks carry no count), and without ``year`` the day without
    its year (the axis then says the year)."""
    mark = " ↻" if stats.interruptions else ""
    label = f"{number}{mark}\n{date_text(stats.date, language, year=year)}\n{time_text(stats.date, language)}"
    return f"{label}\nn={stats.tally.scored}" if counted else label


def session_ticks(
    ax: Axes, sessions: Sequence[SessionStats], language: str, *, counted: bool = False
) -> None:
    """Label each session under its place; past FULL_DATE_SESSIONS the dates lose their
    year (said once, under the axis) and shrink to fit, so two labels never overlap."""
    year = len(sessions) <= FULL_DATE_SESSIONS
    labels = [
        session_label(s, i + 1, counted=counted, year=year, language=language)
        for i, s in enumerate(sessions)
    ]
    ax.set_xticks(list(range(len(sessions))), labels)
    if not year:
        ax.tick_params(axis="x", labelsize=label_size(len(sessions)))
        years = sorted({f"{s.date:%Y}" for s in sessions})
        ax.set_xlabel(years[0] if len(years) == 1 else f"{years[0]}–{years[-1]}")


def label_size(sessions: int, largest: float = 14.0) -> float:
    """The font size (pt) of a label under or over each of ``sessions`` bars, at most
    ``largest``: as large as fits side by side (see FULL_DATE_SESSIONS)."""
    if sessions <= FULL_DATE_SESSIONS:
        return largest
    return min(largest, max(8.0, PLOT_WIDTH_PT / sessions / SHORT_LABEL_EM))


def no_data(fig: Figure, ax: Axes, language: str, key: str = "no_data") -> None:
    """``key``'s sentence instead of a chart (nothing to draw yet)."""
    ax.text(0.5, 0.5, word(key, language), ha="center", va="center", fontsize=20)
    ax.set_axis_off()
    # A sentence, not a chart: a short figure, so the page shows no large blank block.
    fig.set_size_inches(fig.get_size_inches()[0], NO_DATA_HEIGHT)


def local_numbers(ax: Axes, language: str) -> None:
    """The y axis's numbers as ``language`` writes them (1,5 s in French, not 1.5)."""
    from matplotlib.ticker import FuncFormatter

    ax.yaxis.set_major_formatter(
        FuncFormatter(lambda value, _: number_text(value, language, 0 if value % 1 == 0 else 1))
    )


def small_point_legend(ax: Axes, language: str) -> None:
    """What a hollow point means, outside the plot on the right."""
    from matplotlib.lines import Line2D

    handle = Line2D(
        [],
        [],
        linestyle="none",
        marker="o",
        markersize=10,
        markeredgewidth=2.5,
        markerfacecolor="white",
        markeredgecolor=FRAME_COLOUR,
        label=small_sample_words(language),
    )
    ax.legend(handles=[handle], loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
