"""An asyncio loop on virtual time: sleeps and timeouts take no real time.

When every task waits on a timer, the loop jumps its clock to the next one instead of
sleeping. While ``busy()`` says real work is under way on another thread (the robot worker),
it waits for real, and only the real time waited passes on the virtual clock.
"""

from __future__ import annotations

import asyncio
import selectors
import time
from collections.abc import Callable, Coroutine
from typing import Any, TypeVar

T = TypeVar("T")


class _JumpSelector(selectors.DefaultSelector):
    def __init__(self, loop: VirtualTimeLoop) -> None:
        super().__init__()
        self._vloop = loop

    def select(self, timeout: float | None = None) -> list[tuple[selectors.SelectorKey, int]]:
        if self._vloop.busy():
            # Real work elsewhere: wait for real, and let exactly that much virtual time pass.
            started = time.monotonic()
            ready = super().select(0.05 if timeout is None else min(timeout, 0.05))
            self._vloop.advance(time.monotonic() - started)
            return ready
        if timeout is not None and timeout > 0:
            self._vloop.advance(max(timeout, 1e-6))
            return super().select(0)
        return super().select(timeout)


class VirtualTimeLoop(asyncio.SelectorEventLoop):
    """A selector loop whose ``time()`` only moves when everything waits on a timer."""

    def __init__(self) -> None:
        self._virtual_now = 1000.0
        self.busy: Callable[[], bool] = lambda: False
        super().__init__(_JumpSelector(self))

    def time(self) -> float:
        return self._virtual_now

    def advance(self, seconds: float) -> None:
        self._virtual_now += seconds


def run_virtual(main: Callable[[VirtualTimeLoop], Coroutine[Any, Any, T]]) -> T:
    """Run ``main(loop)`` to completion on a fresh virtual-time loop."""
    loop = VirtualTimeLoop()
    with asyncio.Runner(loop_factory=lambda: loop) as runner:
        return runner.run(main(loop))
