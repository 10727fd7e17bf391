"""A child's report charts, drawn when their session ends rather than when the report opens.

Drawing the five charts of a child's report takes over a second on a 2-core laptop (issue
21, point 6: the charts took more than 2.5 s to appear). The report a therapist opens is
nearly always the one of the session that just ended, so its charts are drawn then, on a
thread of their own, after the session's last writes (queued behind them on the store's
writer), and kept (:func:`server.reports.charts.render_chart` hands out a chart drawn for
the same figures). The report then opens on charts drawn already; if it is opened first, the
request draws them itself, as before.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping
from concurrent.futures import ThreadPoolExecutor

from server.reports.charts import CHART_NAMES, render_chart
from server.reports.stats import child_report
from server.snapshot import Snapshot
from server.store.engine import SessionFactory

logger = logging.getLogger(__name__)


class ChartPrerender:
    """Follows the sessions' states (a follower of the manager's ``on_state``); when one of
    a filed child's ends, draws that child's charts in ``language``."""

    def __init__(
        self,
        sessions: SessionFactory,
        labels: Mapping[str, str],
        language: str,
        *,
        child_of: Callable[[str], int | None],
        after_writes: Callable[[Callable[[], None]], None],
    ) -> None:
        """Args:
        sessions: the store's session factory.
        labels: pose id to label, in ``language``.
        language: the interface's language (the report's by default).
        child_of: the child a live session is filed under, if any.
        after_writes: runs a call once the writes queued before it are done (the
            manager's writer's ``post``).
        """
        self._sessions, self._labels, self._language = sessions, labels, language
        self._child_of, self._after_writes = child_of, after_writes
        self._drawer = ThreadPoolExecutor(max_workers=1, thread_name_prefix="chart-prerender")
        self._ended: set[str] = set()

    def follow_state(self, state: Snapshot) -> None:
        """A session's state (on the loop): its end queues its child's charts."""
        session_id = state.session_id
        if state.status != "ended" or not session_id or session_id in self._ended:
            return
        self._ended.add(session_id)
        child_id = self._child_of(str(session_id))
        if child_id is None:
            return  # a named child without a record has no report of their own
        self._after_writes(lambda: self._submit(child_id))

    def _submit(self, child_id: int) -> None:
        try:
            self._drawer.submit(self.draw, child_id)
        except RuntimeError:  # closed: the server is stopping
            logger.debug("charts of child %s not drawn ahead: stopping", child_id)

    def draw(self, child_id: int) -> None:
        """Draw (and so keep) every chart of ``child_id``'s report; a failure is logged."""
        try:
            with self._sessions() as db:
                report = child_report(db, child_id)
            for name in CHART_NAMES:
                render_chart(name, report, self._labels, self._language, "svg")
            logger.debug("charts of child %s drawn ahead", child_id)
        except Exception:  # the report's request will draw (or fail) on its own
            logger.exception("drawing the charts of child %s ahead failed", child_id)

    def close(self) -> None:
        """Stop drawing (the server is stopping): what is queued is dropped."""
        self._drawer.shutdown(wait=False, cancel_futures=True)
