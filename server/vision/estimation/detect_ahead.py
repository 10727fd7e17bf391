"""The person detector run beside the next frames, its result taken a fixed number of
frames later.

While people are followed, the detector only looks for newcomers (and for someone lost),
so its answer need not come on the frame it looked at. Run in line it adds a whole detector
inference (about 10 ms here, as much as one person's landmark crop) to one frame in 25: with
two people followed those frames were the slowest of all. On a thread of its own it fills
the gaps the landmark model leaves on the cores (decoding the frame, the classifier, the
tracker's own work) and spreads the rest over the frames it overlaps.

The worker thread runs at a low priority (a higher nice value, Linux) and a model that can
gives it a one-thread detector of its own (:meth:`MultiPersonTracker._detect_ahead`): the
look then yields the cores to the landmark model and runs in what it leaves, the gaps within
a frame and, with a live camera, the wait for the next one. Interleaved in one process on
the real two-person clip (800 frames each, twice), p95 / p99 of the frame time: detector in
line 24.7 / 34.3 and 24.5 / 30.9 ms; beside, two threads 23.4 / 27.0 and 22.2 / 25.5 ms;
beside, one thread, low priority 22.2 / 24.5 and 20.3 / 24.4 ms.

The answer is taken exactly ``lag`` frames after the look, waiting for it if it is not
ready, so what the tracker does never depends on how busy the machine is: the same frames
give the same people and ids on any machine, only sooner or later.
"""

from __future__ import annotations

import logging
import os
import sys
import threading
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

Region = TypeVar("Region")

# Frames between a look and the use of its answer: one is often too soon for a detector run
# competing with the landmark model for two cores; two leaves it time on the one after.
DETECT_LAG = 2
# The worker's nice value: the landmark model's threads (nice 0) come first.
LOW_PRIORITY = 15

logger = logging.getLogger(__name__)


def lower_this_thread() -> None:
    """Give the calling thread a low priority (Linux, where the nice value is per thread;
    elsewhere it would be the whole process's, so nothing is done)."""
    if sys.platform != "linux":
        return
    try:
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), LOW_PRIORITY)
    except OSError as exc:  # a sandbox may refuse it: the look then only runs beside
        logger.debug("detector thread keeps its priority: %s", exc)


class DetectAhead(Generic[Region]):
    """At most one detector look in flight on a worker thread.

    Args:
        detect: the detector, ``detect(frame, look)`` -> regions, best first. It must be
            safe to call from another thread than the tracker's (an onnxruntime session is).
        lag: frames between :meth:`start` and the frame whose :meth:`due` hands over the
            answer.
    """

    def __init__(
        self,
        detect: Callable[[NDArray[np.uint8], int | None], list[Region]],
        lag: int = DETECT_LAG,
    ) -> None:
        self._detect = detect
        self.lag = lag
        self._pool: ThreadPoolExecutor | None = None
        self._pending: Future[list[Region]] | None = None
        self._frames = 0

    @property
    def busy(self) -> bool:
        """Whether a look is in flight (its answer not handed over yet)."""
        return self._pending is not None

    def start(self, frame_bgr: NDArray[np.uint8], look: int | None) -> None:
        """Look at (a copy of) this frame on the worker thread.

        Raises:
            RuntimeError: a look is already in flight.
        """
        if self._pending is not None:
            raise RuntimeError("a detector look is already in flight")
        if self._pool is None:
            self._pool = ThreadPoolExecutor(
                max_workers=1, thread_name_prefix="detect-ahead", initializer=lower_this_thread
            )
        # A copy: a camera may fill the same buffer with its next frame.
        self._pending = self._pool.submit(self._detect, frame_bgr.copy(), look)
        self._frames = 0

    def due(self) -> list[Region] | None:
        """Count one frame; on the ``lag``-th since :meth:`start`, the look's regions (waited
        for if not ready), else None. An error of the detector is raised here."""
        if self._pending is None:
            return None
        self._frames += 1
        if self._frames < self.lag:
            return None
        pending, self._pending = self._pending, None
        return pending.result()

    def drop(self) -> None:
        """Forget the look in flight, waiting for it to end: the detector is free again for
        a look in line (nobody followed any more) and its answer is not used."""
        pending, self._pending = self._pending, None
        if pending is not None:
            pending.exception()  # waits; an error of a look nobody uses is not raised
