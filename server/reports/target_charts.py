"""The programme's charts, as a clinic files them (issue 31 point 5), drawn from a report's
target trends (server/reports/trends.py):

- ``targets``: one row per target, over the child's sessions: the share of the gesture's
  scored trials independent correct (a solid line, round points, each with its count
  "independent/scored" over it) and the rung its trials started on (a dashed line, square
  points, on the right-hand axis), with a vertical phase line where its status changed,
  labelled with the new status (baseline, acquisition, mastered, maintenance);
- ``mastered``: the cumulative count of targets mastered after each session, beside the
  targets scored so far (and the ones still holding, when a target went back).

Readable in black and white: every series has its own line style and marker, and colour
only repeats what they say. Small samples are hollow points, as in the other charts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from datetime import datetime
from typing import TYPE_CHECKING

from server.i18n.formats import date_text
from server.reports.chart_axes import (
    FRAME_COLOUR,
    TITLE_PAD,
    is_small_sample,
    label_size,
    no_data,
    session_ticks,
    small_sample_words,
)
from server.reports.overrides import shown_status
from server.reports.stats import ChildReport, SessionStats
from server.reports.trends import MasteredCount, TargetTrend, trends
from server.reports.words import prompt_level_name, target_status, word

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

INDEPENDENT_COLOUR = "#000000"
RUNG_COLOUR = "#CC79A7"  # Okabe-Ito reddish purple: grey in print, the dashes tell it apart
PHASE_COLOUR = "#555555"
PHASE_DASHES = (0, (5, 3))
RUNG_DASHES = (0, (2, 1.5))
# Each target's row (inches) and what the title and legend above the rows take.
ROW_HEIGHT = 2.6
HEAD_HEIGHT = 2.2
# The share's axis leaves room over 100 % for the counts, and above them the phases' names.
SHARE_TOP = 142
PHASE_LABEL_Y = 136
TOP_RUNG = 3


def _day(when: datetime, language: str) -> str:
    return date_text(when, language)


def _row_title(course: TargetTrend, labels: Mapping[str, str], language: str) -> str:
    found = course.target
    values = {
        "label": labels.get(found.gesture, found.gesture),
        "status": target_status(found.status, language),
        "day": _day(found.since, language),
    }
    if course.override is None:
        return word("target_row", language).format(**values)
    shown = target_status(shown_status(found, course.override), language)
    return word("target_row_override", language).format(shown=shown, **values)


def _phase_lines(ax: Axes, course: TargetTrend, language: str) -> None:
    """A dashed vertical line before each session that changed the status, and each phase's
    name at its start (the first, baseline, needs no line: nothing came before it)."""
    from matplotlib.transforms import blended_transform_factory

    along = blended_transform_factory(ax.transData, ax.transData)
    for i, phase in enumerate(course.phases):
        x = phase.place - 0.5
        if i:
            ax.axvline(
                x,
                color=PHASE_COLOUR,
                linestyle=PHASE_DASHES,
                linewidth=2,
                gid=f"phase-{course.target.gesture}-{i}",
            )
        ax.text(
            x + 0.06,
            PHASE_LABEL_Y,
            target_status(phase.status, language),
            transform=along,
            ha="left",
            va="top",
            fontsize=12,
            style="italic",
        )


def _share_line(ax: Axes, course: TargetTrend, sessions: int) -> None:
    points = course.points
    xs = [p.place for p in points]
    ys = [100 * p.share for p in points]
    ax.plot(
        xs,
        ys,
        color=INDEPENDENT_COLOUR,
        linewidth=2.5,
        marker="o",
        markersize=9,
        gid=f"independent-{course.target.gesture}",
    )
    small = [(x, y) for x, y, p in zip(xs, ys, points, strict=True) if is_small_sample(p.scored)]
    if small:
        ax.plot(
            [x for x, _ in small],
            [y for _, y in small],
            linestyle="none",
            marker="o",
            markersize=9,
            markeredgewidth=2.5,
            markerfacecolor="white",
            markeredgecolor=INDEPENDENT_COLOUR,
        )
    size = label_size(sessions, 12)
    for x, y, p in zip(xs, ys, points, strict=True):
        ax.annotate(
            f"{p.independent}/{p.scored}",
            (x, y),
            xytext=(0, 9),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=size,
        )
    ax.set_ylim(-8, SHARE_TOP)
    ax.set_yticks([0, 50, 100])


def _rung_line(ax: Axes, course: TargetTrend, language: str) -> None:
    """The starting rung on the right-hand axis (a twin of ``ax``)."""
    rungs = ax.twinx()
    # The shares over the rungs: a twin is drawn on top, and would hide a share's point
    # (0 % at rung 0) under a rung's square.
    ax.set_zorder(rungs.get_zorder() + 1)
    ax.patch.set_visible(False)
    rungs.plot(
        [p.place for p in course.points],
        [p.start_rung for p in course.points],
        color=RUNG_COLOUR,
        linestyle=RUNG_DASHES,
        linewidth=2.5,
        marker="s",
        markersize=8,
        markerfacecolor="white",
        markeredgewidth=2,
        gid=f"start-rung-{course.target.gesture}",
    )
    # The rungs' band matches the shares' 0-100 %, so 0 sits with 0 % and the top with 100 %.
    scale = TOP_RUNG / 100
    rungs.set_ylim(-8 * scale, SHARE_TOP * scale)
    rungs.set_yticks(
        range(TOP_RUNG + 1),
        [f"{n} {prompt_level_name(n, language)}" for n in range(TOP_RUNG + 1)],
        fontsize=11,
    )
    rungs.spines[["top"]].set_visible(False)


def _legend(fig: Figure, language: str) -> None:
    from matplotlib.lines import Line2D

    handles: list[Artist] = [
        Line2D(
            [],
            [],
            color=INDEPENDENT_COLOUR,
            linewidth=2.5,
            marker="o",
            markersize=9,
            label=word("independent_line", language),
        ),
        Line2D(
            [],
            [],
            color=RUNG_COLOUR,
            linestyle=RUNG_DASHES,
            linewidth=2.5,
            marker="s",
            markersize=8,
            markerfacecolor="white",
            markeredgewidth=2,
            label=word("start_rung_line", language),
        ),
        Line2D(
            [],
            [],
            color=PHASE_COLOUR,
            linestyle=PHASE_DASHES,
            linewidth=2,
            label=word("phase_line", language),
        ),
        Line2D(
            [],
            [],
            linestyle="none",
            marker="o",
            markersize=9,
            markeredgewidth=2.5,
            markerfacecolor="white",
            markeredgecolor=FRAME_COLOUR,
            label=small_sample_words(language).replace("\n", " "),
        ),
    ]
    # Under the rows, across the figure: beside them it would narrow every row's plot.
    fig.legend(handles=handles, loc="outside lower left", ncols=1, frameon=False, fontsize=13)


def draw_targets(
    fig: Figure, report: ChildReport, labels: Mapping[str, str], language: str
) -> None:
    """One row per target: independent share and starting rung per session, phase lines."""
    found = trends(report)
    courses = [c for c in found.targets if c.points]
    if not courses:
        ax = fig.add_subplot()
        ax.set_title(word("targets_title", language), pad=TITLE_PAD)
        no_data(fig, ax, language, "no_targets")
        return
    fig.set_size_inches(fig.get_size_inches()[0], HEAD_HEIGHT + ROW_HEIGHT * len(courses))
    fig.suptitle(word("targets_title", language), fontsize=19)
    _legend(fig, language)
    rows: list[Axes] = list(fig.subplots(len(courses), 1, sharex=True, squeeze=False)[:, 0])
    sessions = len(found.sessions)
    for ax, course in zip(rows, courses, strict=True):
        ax.set_title(_row_title(course, labels, language), loc="left", fontsize=15)
        _share_line(ax, course, sessions)
        _rung_line(ax, course, language)
        _phase_lines(ax, course, language)
        ax.set_ylabel(word("independent_axis", language), fontsize=13)
        ax.grid(axis="y", alpha=0.3)
        ax.spines[["top"]].set_visible(False)
    bottom = rows[-1]
    session_ticks(bottom, found.sessions, language, counted=True)
    bottom.set_xlim(-0.5, sessions - 0.5)


def _count_line(
    ax: Axes,
    counts: Sequence[MasteredCount],
    values: Sequence[int],
    style: dict[str, object],
    label: str,
    gid: str,
) -> None:
    ax.plot([c.place for c in counts], values, label=label, gid=gid, **style)  # type: ignore[arg-type]


def draw_mastered(
    fig: Figure, report: ChildReport, labels: Mapping[str, str], language: str
) -> None:
    """The cumulative count of mastered targets after each session."""
    del labels
    ax = fig.add_subplot()
    ax.set_title(word("mastered_title", language), pad=TITLE_PAD)
    found = trends(report)
    counts = found.mastered
    if not counts:
        no_data(fig, ax, language)
        return
    _count_line(
        ax,
        counts,
        [c.targets for c in counts],
        {"color": "#777777", "linestyle": ":", "linewidth": 2.5, "marker": "^", "markersize": 9},
        word("targets_line", language),
        "targets-scored",
    )
    if any(c.held != c.mastered for c in counts):
        _count_line(
            ax,
            counts,
            [c.held for c in counts],
            {
                "color": RUNG_COLOUR,
                "linestyle": RUNG_DASHES,
                "linewidth": 2.5,
                "marker": "s",
                "markersize": 8,
            },
            word("held_line", language),
            "mastered-held",
        )
    _count_line(
        ax,
        counts,
        [c.mastered for c in counts],
        {"color": INDEPENDENT_COLOUR, "linewidth": 3, "marker": "o", "markersize": 10},
        word("mastered_line", language),
        "mastered-count",
    )
    size = label_size(len(counts), 13)
    for c in counts:
        of = word("n_of_m", language).format(n=c.mastered, m=c.targets)
        ax.annotate(
            of,
            (c.place, c.mastered),
            xytext=(0, -20),
            textcoords="offset points",
            ha="center",
            va="top",
            fontsize=size,
        )
    _axes(ax, found.sessions, max(c.targets for c in counts), language)


def _axes(ax: Axes, sessions: Sequence[SessionStats], top: int, language: str) -> None:
    session_ticks(ax, sessions, language, counted=True)
    ax.set_xlim(-0.5, len(sessions) - 0.5)
    # Room under 0 for the counts written under the points; whole numbers only.
    ax.set_ylim(-0.9, top + 0.6)
    ax.set_yticks(range(top + 1))
    ax.set_ylabel(word("mastered_axis", language))
    ax.figure.legend(loc="outside lower center", ncols=2, frameon=False)
    ax.grid(axis="y", alpha=0.3)
    ax.spines[["top", "right"]].set_visible(False)
