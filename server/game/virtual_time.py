"""An asyncio loop on virtual time: sleeps and timeouts take no real time (for `comptine
simulate` and the tests, which play whole sessions in a moment).

When every task waits on a timer, the loop jumps its clock to the next one instead of
sleeping. While ``busy()`` says real work is under way on another thread (the robot worker),
or an executor thread runs a call of the loop's, it waits for real, and only the real time
waited passes on the virtual clock.
"""

from __future__ import annotations

import asyncio
import selectors
import time
from collections.abc import Callable, Coroutine
from concurrent.futures import Executor
from typing import Any, TypeVar, TypeVarTuple

T = TypeVar("T")
Ts = TypeVarTuple("Ts")


class _JumpSelector(selectors.DefaultSelector):
    def __init__(self, loop: VirtualTimeLoop) -> None:
        super().__init__()
        self._vloop = loop

    def select(self, timeout: float | None = None) -> list[tuple[selectors.SelectorKey, int]]:
        if self._vloop.busy() or self._vloop.in_executor:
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
        self.in_executor = 0  # calls of this loop running on executor threads
        super().__init__(_JumpSelector(self))

    def run_in_executor(
        self, executor: Executor | None, func: Callable[[*Ts], T], *args: *Ts
    ) -> asyncio.Future[T]:
        """Like the base loop's; virtual time waits for real until the call is over."""
        future = super().run_in_executor(executor, func, *args)
        self.in_executor += 1

        def done(_: object) -> None:
            self.in_executor -= 1

        future.add_done_callback(done)
        return future

    def time(self) -> float:
        return self._virtual_now

    def advance(self, seconds: float) -> None:
        self._virtual_now += seconds


def run_virtual(main: Callable[[VirtualTimeLoop], Coroutine[Any, Any, T]]) -> T:
    """Run ``main(loop)`` to completion on a fresh virtual-time loop."""
    loop = VirtualTimeLoop()
    with asyncio.Runner(loop_factory=lambda: loop) as runner:
        return runner.run(main(loop))
