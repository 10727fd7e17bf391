"""Charts a therapist reads at a glance: SVG (or PNG) drawn with matplotlib from a report.

- ``outcomes``: stacked bars per session (independent / prompted / incorrect / no response),
  as shares of the session's scored trials, each bar topped by its count ("n=8"),
- ``poses``: per pose, the share of trials correct, split independent / prompted, with counts,
- ``progress``: mean prompt level and median latency (of successes) over the sessions, dated,
- ``causes``: why trials failed (absent, inattentive, attempted, no movement), per session
  and per pose, each bar with its count of the trials ("2 of 8"),
- ``similarity``: per pose, the mean similarity of the held pose to the target per session
  (finer than the four outcomes); a session's poses side by side, never on top of each other,
- ``targets`` and ``mastered``: the programme's, each target's course with its phase lines
  and the cumulative count of mastered targets (server/reports/target_charts.py).

A bar of fewer than :data:`SMALL_SAMPLE` trials is drawn lighter inside a dashed frame, and
the legend says it is a small sample: a 2-trial session never reads like an 8-trial one.

The palette is Okabe-Ito (safe for colour-blind readers) and the bars are hatched too, so the
categories stay apart in black-and-white print. Output is deterministic: a fixed SVG hash
salt, no date in the metadata, text kept as text (so the words can be searched and tested).
matplotlib is imported only when a chart is drawn (or warmed up, :func:`warm_up`), and never
through pyplot's global state. A chart once drawn is kept, keyed by everything it shows, so a
report seen again (or its charts asked for at once) is not drawn again.
"""

from __future__ import annotations

import hashlib
import io
import textwrap
import threading
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from datetime import UTC, datetime
from typing import TYPE_CHECKING, Any, Literal, cast

from server.game.trials.records import CAUSES
from server.game.trials.score import SCORED_OUTCOMES, Tally
from server.reports.chart_axes import (
    FRAME_COLOUR,
    TITLE_PAD,
    is_small_sample,
    label_size,
    local_numbers,
    no_data,
    session_ticks,
    small_point_legend,
    small_sample_words,
)
from server.reports.stats import ChildReport, PoseStats, SessionStats
from server.reports.target_charts import draw_mastered, draw_targets
from server.reports.words import prompt_level_name, word

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

ChartFormat = Literal["svg", "png"]

# Okabe-Ito: bluish green, sky blue, vermillion, grey; reddish purple and blue for lines.
COLOURS: dict[str, str] = {
    "independent_correct": "#009E73",
    "prompted_correct": "#56B4E9",
    "incorrect": "#D55E00",
    "no_response": "#999999",
}
# Hatches tell a bar's four parts apart in print (and to the colour-blind): in this order.
HATCH_ORDER = ("", "//", "xx", "..")
HATCHES: dict[str, str] = dict(zip(COLOURS, HATCH_ORDER, strict=True))
PROMPT_COLOUR = "#CC79A7"
LATENCY_COLOUR = "#0072B2"
CAUSE_COLOURS: dict[str, str] = {
    "absent": "#E69F00",
    "inattentive": "#CC79A7",
    "attempted": "#D55E00",
    "no_movement": "#0072B2",
}
CAUSE_HATCHES: dict[str, str] = dict(zip(CAUSE_COLOURS, HATCH_ORDER, strict=True))
# One line per pose: Okabe-Ito colours, and a marker each so the lines stay apart in print.
# All eight, so the eight poses of the rhyme never share a colour (yellow is kept last: it is
# the faintest on white).
LINE_COLOURS = (
    "#0072B2",
    "#D55E00",
    "#009E73",
    "#CC79A7",
    "#E69F00",
    "#56B4E9",
    "#000000",
    "#F0E442",
)
LINE_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
BAR_WIDTH = 0.6

# A small sample's bar (server/reports/chart_axes.py) is drawn lighter (SMALL_TINT of white
# mixed in, the hatches still show) in a dashed frame, and the legend says why, so it never
# reads like the bar of a full session (8 lines of a rhyme).
SMALL_TINT = 0.6
# The points of one session spread over this much of the room between two sessions, one
# place per pose in the report's order: equal similarities never hide each other.
DODGE_SPAN = 0.6
COUNT_FONTSIZE = 13
# A legend's labels wrap past this many characters: a narrow legend leaves the plot room
# (and a cause's name, 26 at the most, stays on one line, whole to a search).
LEGEND_WRAP = 26


# rcParams are global: one chart at a time (REST routes run in a thread pool).
_LOCK = threading.Lock()
_RC = {
    "svg.hashsalt": "comptine",
    "svg.fonttype": "none",
    "font.size": 15,
    "axes.titlesize": 19,
    "axes.labelsize": 16,
    "xtick.labelsize": 14,
    "ytick.labelsize": 14,
    "legend.fontsize": 14,
    "hatch.color": "white",
    "hatch.linewidth": 1.5,
}


def dodge(index: int, count: int) -> float:
    """The x offset of the ``index``-th of ``count`` points sharing a session (0 alone)."""
    if count < 2:
        return 0.0
    return DODGE_SPAN * (index / (count - 1) - 0.5)


def _wrap(key: str, language: str) -> str:
    """The word for ``key``, on lines of LEGEND_WRAP characters at most."""
    return textwrap.fill(word(key, language), LEGEND_WRAP)


def _tint(colour: str, small: bool) -> str:
    """``colour``, lighter for a small sample (mixed with white rather than transparent, so
    what lies behind never shows through)."""
    if not small:
        return colour
    from matplotlib.colors import to_hex, to_rgb

    red, green, blue = (c + (1.0 - c) * SMALL_TINT for c in to_rgb(colour))
    return to_hex((red, green, blue))


def _frame_small(
    ax: Axes,
    places: Sequence[float],
    lengths: Sequence[float],
    small: Sequence[bool],
    *,
    gid: str,
    horizontal: bool = False,
) -> None:
    """A dashed frame round each small sample's bar (over ``lengths``), its SVG group named
    ``small-<gid>-<index>`` (what tests and readers of the file can find)."""
    draw = ax.barh if horizontal else ax.bar
    for i, (place, length, is_small) in enumerate(zip(places, lengths, small, strict=True)):
        if is_small:
            (frame,) = draw(
                place,
                length,
                BAR_WIDTH,
                fill=False,
                edgecolor=FRAME_COLOUR,
                linestyle="--",
                linewidth=1.5,
            )
            frame.set_gid(f"small-{gid}-{i}")


def _legend(
    ax: Axes,
    styles: Mapping[str, tuple[str, str]],
    language: str,
    *,
    small: bool,
    prefix: str = "",
) -> None:
    """The legend outside the plot, on the right: one swatch per category (``styles``: key
    to colour and hatch), and the small-sample swatch when a bar is one. The swatches are
    made here, not taken from the bars: the first bar may be a lighter, small one."""
    from matplotlib.patches import Patch

    handles: list[Artist] = [
        Patch(facecolor=colour, hatch=hatch, edgecolor="white", label=_wrap(prefix + key, language))
        for key, (colour, hatch) in styles.items()
    ]
    if small:
        handles.append(
            Patch(
                facecolor=_tint(COLOURS["no_response"], True),
                edgecolor=FRAME_COLOUR,
                linestyle="--",
                linewidth=1.5,
                label=small_sample_words(language),
            )
        )
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)


def _places(count: int, *, horizontal: bool = False) -> list[int]:
    """Where bars go: left to right, or (horizontal) the first on top, so long names stay
    readable on the left and read in the report's order."""
    places = list(range(count))
    return places[::-1] if horizontal else places


def _stack(
    ax: Axes,
    parts: Sequence[tuple[str, str, Sequence[float]]],
    small: Sequence[bool],
    *,
    horizontal: bool = False,
) -> list[float]:
    """Stacked bars, one part at a time (colour, hatch, lengths), lighter where ``small``;
    returns each bar's total length."""
    base = [0.0] * len(small)
    places = _places(len(small), horizontal=horizontal)
    for colour, hatch, lengths in parts:
        style: dict[str, Any] = {
            "color": [_tint(colour, s) for s in small],
            "hatch": hatch,
            "edgecolor": "white",
        }
        if horizontal:
            ax.barh(places, lengths, BAR_WIDTH, left=base, **style)
        else:
            ax.bar(places, lengths, BAR_WIDTH, bottom=base, **style)
        base = [b + v for b, v in zip(base, lengths, strict=True)]
    return base


def _scored_sessions(report: ChildReport) -> list[SessionStats]:
    return [s for s in report.sessions if s.tally.scored]


def _outcomes(fig: Figure, report: ChildReport, labels: Mapping[str, str], language: str) -> None:
    del labels
    ax = fig.add_subplot()
    ax.set_title(word("outcomes_title", language), pad=TITLE_PAD)
    sessions = _scored_sessions(report)
    if not sessions:
        no_data(fig, ax, language)
        return
    small = [is_small_sample(s.tally.scored) for s in sessions]
    # Shares, so sessions of different lengths compare; the count on top says how many.
    parts = [
        (COLOURS[o], HATCHES[o], [100 * (s.tally.share(o) or 0.0) for s in sessions])
        for o in SCORED_OUTCOMES
    ]
    _stack(ax, parts, small)
    xs = _places(len(sessions))
    _frame_small(ax, xs, [100.0] * len(xs), small, gid="outcomes")
    size = label_size(len(sessions), COUNT_FONTSIZE)
    for x, stats, is_small in zip(xs, sessions, small, strict=True):
        weight = "bold" if is_small else "normal"
        count = f"n={stats.tally.scored}"
        ax.text(x, 101.5, count, ha="center", va="bottom", fontsize=size, weight=weight)
    session_ticks(ax, sessions, language)
    ax.set_ylim(0, 112)
    ax.set_yticks([0, 25, 50, 75, 100])
    ax.set_ylabel(word("share_of_trials", language))
    styles = {o: (COLOURS[o], HATCHES[o]) for o in SCORED_OUTCOMES}
    _legend(ax, styles, language, small=any(small))
    ax.spines[["top", "right"]].set_visible(False)


def _correct(pose: PoseStats) -> int:
    return pose.tally.counts["independent_correct"] + pose.tally.counts["prompted_correct"]


def _poses(fig: Figure, report: ChildReport, labels: Mapping[str, str], language: str) -> None:
    ax = fig.add_subplot()
    ax.set_title(word("poses_title", language), pad=TITLE_PAD)
    poses = [p for p in report.poses if p.tally.scored]
    if not poses:
        no_data(fig, ax, language)
        return
    outcomes = ("independent_correct", "prompted_correct")
    small = [is_small_sample(p.tally.scored) for p in poses]
    parts = [
        (COLOURS[o], HATCHES[o], [100 * (p.tally.share(o) or 0.0) for p in poses]) for o in outcomes
    ]
    totals = _stack(ax, parts, small, horizontal=True)
    ys = _places(len(poses), horizontal=True)
    _frame_small(ax, ys, [100.0] * len(ys), small, gid="poses", horizontal=True)
    # The share and what it is of: "100 %" may be 2 trials. Past the frame of a small one.
    for y, total, pose, is_small in zip(ys, totals, poses, small, strict=True):
        of = word("n_of_m", language).format(n=_correct(pose), m=pose.tally.scored)
        at = max(total, 100.0) if is_small else total
        ax.text(at + 1.5, y, f"{total:.0f} % ({of})", va="center", fontsize=14)
    ax.set_yticks(ys, [labels.get(p.pose_id, p.pose_id) for p in poses])
    ax.set_xlim(0, 140)
    ax.set_xticks([0, 25, 50, 75, 100])
    ax.set_xlabel(word("share_of_trials", language))
    _legend(ax, {o: (COLOURS[o], HATCHES[o]) for o in outcomes}, language, small=any(small))
    ax.spines[["top", "right"]].set_visible(False)


def _hollow_small(
    ax: Axes,
    ys: Sequence[float | None],
    small: Sequence[bool],
    *,
    marker: str,
    colour: str,
    gid: str,
) -> bool:
    """Redraw the points of small samples hollow (the SVG group named ``gid``); whether
    there was one."""
    xs = _places(len(ys))
    points = [(x, y) for x, y, s in zip(xs, ys, small, strict=True) if s and y is not None]
    if points:
        ax.plot(
            [x for x, _ in points],
            [y for _, y in points],
            linestyle="none",
            marker=marker,
            markersize=10,
            markeredgewidth=2.5,
            markerfacecolor="white",
            markeredgecolor=colour,
            gid=gid,
        )
    return bool(points)


def _progress(fig: Figure, report: ChildReport, labels: Mapping[str, str], language: str) -> None:
    del labels
    sessions = _scored_sessions(report)
    if not sessions:
        ax = fig.add_subplot()
        ax.set_title(word("progress_title", language), pad=TITLE_PAD)
        no_data(fig, ax, language)
        return
    top, bottom = fig.subplots(2, 1, sharex=True)
    top.set_title(word("progress_title", language), pad=TITLE_PAD)
    xs = list(range(len(sessions)))
    small = [is_small_sample(s.tally.scored) for s in sessions]
    prompts = [s.mean_prompt_level for s in sessions]
    top.plot(xs, prompts, marker="o", markersize=10, linewidth=3, color=PROMPT_COLOUR)
    hollow = _hollow_small(
        top, prompts, small, marker="o", colour=PROMPT_COLOUR, gid="small-progress-prompt"
    )
    top.set_ylim(-0.1, 3.1)
    top.set_yticks(
        [0, 1, 2, 3],
        [f"{level} {prompt_level_name(level, language)}" for level in range(4)],
        fontsize=13,
    )
    top.set_ylabel(word("mean_prompt", language))
    latencies = [s.median_latency_s for s in sessions]
    known = [(x, v) for x, v in zip(xs, latencies, strict=True) if v is not None]
    if known:
        bottom.plot(
            [x for x, _ in known],
            [v for _, v in known],
            marker="s",
            markersize=10,
            linewidth=3,
            color=LATENCY_COLOUR,
        )
        _hollow_small(
            bottom,
            latencies,
            small,
            marker="s",
            colour=LATENCY_COLOUR,
            gid="small-progress-latency",
        )
        bottom.set_ylim(0, max(v for _, v in known) * 1.25 + 0.5)
    bottom.set_ylabel(word("median_latency", language))
    local_numbers(bottom, language)
    session_ticks(bottom, sessions, language, counted=True)
    bottom.set_xlim(-0.5, len(sessions) - 0.5)
    if hollow:
        small_point_legend(top, language)
    for ax in (top, bottom):
        ax.grid(axis="y", alpha=0.3)
        ax.spines[["top", "right"]].set_visible(False)


def _count_labels(
    ax: Axes,
    places: Sequence[int],
    lengths: Sequence[float],
    counts: Sequence[tuple[int, int]],
    language: str,
    *,
    horizontal: bool = False,
) -> None:
    """Each bar's count of its trials ("2 of 8") past its end."""
    pad = max(max(lengths), 1) * 0.02
    size = COUNT_FONTSIZE if horizontal else label_size(len(places), COUNT_FONTSIZE)
    for place, length, (n, m) in zip(places, lengths, counts, strict=True):
        text = word("n_of_m", language).format(n=n, m=m)
        if horizontal:
            ax.text(length + pad, place, text, va="center", fontsize=size)
        else:
            # "3" over "of 8": as narrow as a bar, a dozen sessions side by side.
            text = text.replace(" ", "\n", 1)
            ax.text(place, length + pad, text, ha="center", va="bottom", fontsize=size)


def _cause_bars(
    ax: Axes,
    rows: Sequence[tuple[Mapping[str, int], int]],
    language: str,
    *,
    gid: str,
    horizontal: bool = False,
) -> tuple[float, bool]:
    """Failed trials stacked by cause, a bar per row (causes, scored trials), each with its
    count of the trials past its end; a small sample's frame is as long as its trials (how
    many could have failed). Returns the longest reach, and whether a bar is small."""
    small = [is_small_sample(scored) for _, scored in rows]
    parts = [
        (CAUSE_COLOURS[c], CAUSE_HATCHES[c], [causes.get(c, 0) for causes, _ in rows])
        for c in CAUSES
    ]
    lengths = _stack(ax, parts, small, horizontal=horizontal)
    places = _places(len(rows), horizontal=horizontal)
    scored = [m for _, m in rows]
    _frame_small(ax, places, scored, small, gid=gid, horizontal=horizontal)
    reach = [max(n, m if s else 0) for n, m, s in zip(lengths, scored, small, strict=True)]
    counts = [(int(n), m) for n, m in zip(lengths, scored, strict=True)]
    _count_labels(ax, places, reach, counts, language, horizontal=horizontal)
    return max(reach), any(small)


def _causes(fig: Figure, report: ChildReport, labels: Mapping[str, str], language: str) -> None:
    sessions = _scored_sessions(report)
    poses = [p for p in report.poses if sum(p.causes.values())]
    if not poses:
        ax = fig.add_subplot()
        ax.set_title(word("causes_title", language), pad=TITLE_PAD)
        no_data(fig, ax, language, "no_causes" if sessions else "no_data")
        return
    by_session, by_pose = fig.subplots(2, 1)
    by_session.set_title(word("causes_title", language), pad=TITLE_PAD)
    tallest, small_session = _cause_bars(
        by_session, [(s.causes, s.tally.scored) for s in sessions], language, gid="causes-session"
    )
    longest, small_pose = _cause_bars(
        by_pose,
        [(p.causes, p.tally.scored) for p in poses],
        language,
        gid="causes-pose",
        horizontal=True,
    )
    session_ticks(by_session, sessions, language)
    by_session.set_ylim(0, max(tallest, 1) * 1.25)
    by_session.set_ylabel(word("causes_session_axis", language))
    styles: dict[str, tuple[str, str]] = {c: (CAUSE_COLOURS[c], CAUSE_HATCHES[c]) for c in CAUSES}
    _legend(by_session, styles, language, small=small_session or small_pose, prefix="cause_")
    by_pose.set_yticks(
        _places(len(poses), horizontal=True), [labels.get(p.pose_id, p.pose_id) for p in poses]
    )
    by_pose.set_xlim(0, max(longest, 1) * 1.3)
    by_pose.set_xlabel(word("causes_session_axis", language))
    for ax in (by_session, by_pose):
        # Counts of trials: whole numbers only on the count axis.
        (ax.yaxis if ax is by_session else ax.xaxis).get_major_locator().set_params(integer=True)
        ax.spines[["top", "right"]].set_visible(False)


def _similarity(fig: Figure, report: ChildReport, labels: Mapping[str, str], language: str) -> None:
    ax = fig.add_subplot()
    ax.set_title(word("similarity_title", language), pad=TITLE_PAD)
    sessions = _scored_sessions(report)
    poses = [p.pose_id for p in report.poses if any(p.pose_id in s.similarity for s in sessions)]
    if not poses:
        no_data(fig, ax, language, "no_similarity" if sessions else "no_data")
        return
    for i, pose in enumerate(poses):
        # Each pose its own place beside the session's tick: one session's eight poses, or
        # two poses as close as each other, stay eight points, not one.
        shift = dodge(i, len(poses))
        known = [
            (x + shift, 100 * s.similarity[pose])
            for x, s in enumerate(sessions)
            if pose in s.similarity
        ]
        trials = sum(s.similarity_n.get(pose, 0) for s in sessions)
        ax.plot(
            [x for x, _ in known],
            [v for _, v in known],
            marker=LINE_MARKERS[i % len(LINE_MARKERS)],
            markersize=9,
            linewidth=2.5,
            color=LINE_COLOURS[i % len(LINE_COLOURS)],
            label=textwrap.fill(f"{labels.get(pose, pose)} (n={trials})", LEGEND_WRAP),
            gid=f"similarity-{pose}",
        )
    session_ticks(ax, sessions, language, counted=True)
    ax.set_xlim(-0.5, len(sessions) - 0.5)
    ax.set_ylim(0, 105)
    ax.set_ylabel(word("similarity_axis", language))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    ax.grid(axis="y", alpha=0.3)
    ax.spines[["top", "right"]].set_visible(False)


_Drawer = Callable[["Figure", ChildReport, Mapping[str, str], str], None]
_CHARTS: dict[str, tuple[_Drawer, tuple[float, float]]] = {
    "outcomes": (_outcomes, (11.0, 6.0)),
    "poses": (_poses, (11.0, 6.5)),
    "progress": (_progress, (11.0, 8.0)),
    "causes": (_causes, (11.0, 9.0)),
    "similarity": (_similarity, (11.0, 6.5)),
    # The programme's (server/reports/target_charts.py); the targets' grows a row a target.
    "targets": (draw_targets, (11.0, 6.0)),
    "mastered": (draw_mastered, (11.0, 6.0)),
}
CHART_NAMES = tuple(_CHARTS)
# The programme's, which the report page shows with the targets' table.
PROGRAMME_CHARTS = ("targets", "mastered")


class _Drawn:
    """The charts drawn last, by a digest of everything they show (a bounded LRU)."""

    def __init__(self, size: int) -> None:
        self._size = size
        self._bodies: OrderedDict[bytes, bytes] = OrderedDict()
        # Its own lock: a chart kept is handed out while another is being drawn.
        self._lock = threading.Lock()

    def get(self, key: bytes) -> bytes | None:
        with self._lock:
            body = self._bodies.get(key)
            if body is not None:
                self._bodies.move_to_end(key)
            return body

    def put(self, key: bytes, body: bytes) -> None:
        with self._lock:
            self._bodies[key] = body
            self._bodies.move_to_end(key)
            while len(self._bodies) > self._size:
                self._bodies.popitem(last=False)

    def clear(self) -> None:
        with self._lock:
            self._bodies.clear()


# Seven charts of a dozen children, in two languages, with room (SVGs of 50-150 kB each).
_DRAWN = _Drawn(size=128)


def _digest(
    name: str, report: ChildReport, labels: Mapping[str, str], language: str, fmt: str
) -> bytes:
    # The report's repr holds every figure and trial (frozen dataclasses, ordered dicts):
    # the same digest is the same chart, since a chart is a function of these alone.
    text = repr((name, fmt, language, sorted(labels.items()), report))
    return hashlib.blake2b(text.encode(), digest_size=20).digest()


def is_drawn(
    name: str, report: ChildReport, labels: Mapping[str, str], language: str, fmt: str = "svg"
) -> bool:
    """Whether that chart of ``report`` is kept drawn already (its request draws nothing)."""
    return _DRAWN.get(_digest(name, report, labels, language, fmt)) is not None


def forget_charts() -> None:
    """Drop every chart kept (a child erased: nothing drawn from their data stays)."""
    _DRAWN.clear()


def render_chart(
    name: str,
    report: ChildReport,
    labels: Mapping[str, str],
    language: str = "en",
    fmt: ChartFormat = "svg",
) -> bytes:
    """Draw one chart of a child's report, or hand out the one drawn for the same figures.

    Args:
        name: one of :data:`CHART_NAMES`.
        report: the child's report.
        labels: pose id to label, in ``language``.
        language: fr or en (titles, legend, axes).
        fmt: svg, or png (for a quick look or a document).

    Returns:
        The file's bytes; the same report gives the same bytes.

    Raises:
        KeyError: no chart of that name.
    """
    drawer, size = _CHARTS[name]
    key = _digest(name, report, labels, language, fmt)
    body = _DRAWN.get(key)
    if body is None:
        with _LOCK:
            # Another request (the page asks for its charts at once) may have drawn it.
            body = _DRAWN.get(key)
            if body is None:
                body = _draw(drawer, size, report, labels, language, fmt)
                _DRAWN.put(key, body)
    return body


def _draw(
    drawer: _Drawer,
    size: tuple[float, float],
    report: ChildReport,
    labels: Mapping[str, str],
    language: str,
    fmt: ChartFormat,
) -> bytes:
    """The chart's bytes (call with ``_LOCK`` held: rcParams are global)."""
    import matplotlib
    from matplotlib.figure import Figure

    with matplotlib.rc_context(cast(Any, _RC)):
        fig = Figure(figsize=size, layout="constrained")
        drawer(fig, report, labels, language)
        buffer = io.BytesIO()
        metadata = {"Date": None} if fmt == "svg" else {"Software": None}
        fig.savefig(buffer, format=fmt, metadata=metadata, dpi=100)
    return buffer.getvalue()


def _sample_report() -> ChildReport:
    """A made-up report that draws every kind of mark (for :func:`warm_up`)."""
    outcomes = ["independent_correct", "prompted_correct", "incorrect"]
    stats = SessionStats(
        session_id="warm-up",
        child_id=0,
        child_name="",
        rhyme_id="",
        language="en",
        status="ended",
        date=datetime(2026, 1, 1, tzinfo=UTC),
        duration_s=60.0,
        tally=Tally.of(outcomes),
        mean_prompt_level=1.0,
        median_latency_s=1.5,
        causes={"attempted": 1},
        similarity={"hands_up": 0.9, "hands_on_head": 0.5},
        similarity_n={"hands_up": 1, "hands_on_head": 1},
    )
    pose = PoseStats("hands_up", Tally.of(outcomes), {"attempted": 1})
    return ChildReport(0, "", "", [stats], [pose], Tally.of(outcomes))


_WARMED = threading.Event()


def warm_up() -> None:
    """Import matplotlib and draw each chart once, so a therapist's first report does not
    wait for it: the import and the fonts' loading cost about a second on a 2-core machine.
    For a thread of its own at start-up (it blocks); the charts it draws are not kept. Once
    per process: an app started again (as tests do) finds matplotlib warm already."""
    with _LOCK:
        if _WARMED.is_set():
            return
        _WARMED.set()
    report = _sample_report()
    for drawer, size in _CHARTS.values():
        with _LOCK:
            _draw(drawer, size, report, {}, "en", "svg")
