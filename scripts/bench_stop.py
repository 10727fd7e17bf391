"""How fast the emergency stop latches when the rest of the server is in trouble (issue 18).

Runs the real app in this process (its lifespan, REST API, auth and store; the simulated
robot speaking at speech pace) and, for each condition, N times while the robot speaks,
sends ``POST /api/robot/emergency-stop`` with a login cookie and with an API token, and
measures

- request -> latch: until the robot worker's latch is set (nothing reaches the robot after);
- request -> robot silent: until the backend's own stop call has returned.

Conditions: ``idle``; ``pool`` (the event loop's default thread pool, which the store shares,
held by 64 blocked jobs); ``load`` (other threads sending 20 requests a second to the
heaviest routes: a child's report page, its CSV data sheet, the history, a training
request); ``locked`` (another connection holds the SQLite file's exclusive lock);
``restart`` (the server restarted on the same data, then the database locked: the cookie of a
login made before, and a token, as a dashboard and a script left open would send them).

Prints p50 / p95 / max in milliseconds per condition and credential, and the load average.

    .venv/bin/python scripts/bench_stop.py [--tries 30] [--restarts 10]
        [--only idle,pool,load,locked,restart]
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import os
import sqlite3
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from bench_commands import (  # scripts/: the command bench's server and table
    PASSWORD,
    admin_token,
    bench_settings,
    summary_ms,
)
from fastapi.testclient import TestClient

from server.main import create_app
from server.services import Services

CONDITIONS = ("idle", "pool", "load", "locked", "restart")
SENTENCE = "Une longue phrase que le robot dit lentement, mot après mot, pour les enfants. " * 3


class Probe:
    """When the latch was set and when the backend's stop returned, by perf_counter."""

    def __init__(self, services: Services) -> None:
        self.latched_at: float | None = None
        self.silent_at: float | None = None
        self.speaking = threading.Event()
        latch = services.robot._latch  # noqa: SLF001 -- a bench watches the internals
        backend = services.robot.robot
        latch_set, stop, speak = latch.set, backend.emergency_stop, backend.speak

        def set_latch(reason: str) -> bool:
            if self.latched_at is None:
                self.latched_at = time.perf_counter()
            return latch_set(reason)

        def stop_backend() -> Any:
            result = stop()
            if self.silent_at is None:
                self.silent_at = time.perf_counter()
            return result

        def speaking(*args: Any) -> Any:
            self.speaking.set()
            try:
                return speak(*args)
            finally:
                self.speaking.clear()

        latch.set = set_latch  # type: ignore[method-assign]
        backend.emergency_stop = stop_backend  # type: ignore[method-assign]
        backend.speak = speaking  # type: ignore[method-assign,assignment]

    def reset(self) -> None:
        self.latched_at = self.silent_at = None


class Bench:
    def __init__(self, client: TestClient, services: Services, token: str) -> None:
        self.client = client
        self.services = services
        self.token = token
        self.probe = Probe(services)
        self.child_id = self._child()
        self._talk: threading.Thread | None = None

    def _child(self) -> int:
        body = {"display_name": "Léo"}
        answer = self.client.post("/api/children", json=body, headers=self.auth())
        answer.raise_for_status()
        child_id: int = answer.json()["id"]
        return child_id

    def auth(self) -> dict[str, str]:
        return {"Authorization": f"Bearer {self.token}"}

    def keep_talking(self) -> None:
        """The robot speaks when the stop comes (a worker call, as the game makes them)."""
        loop = self.services.hub._loop  # noqa: SLF001
        assert loop is not None
        robot = self.services.robot

        async def talk() -> None:
            with contextlib.suppress(Exception):  # cut by the stop: what is measured
                await robot.speak(SENTENCE, "fr")

        asyncio.run_coroutine_threadsafe(talk(), loop)
        if not self.probe.speaking.wait(10):
            raise RuntimeError("the robot never spoke")

    def one(self, credential: str) -> tuple[float, float]:
        self.keep_talking()
        self.probe.reset()
        headers = self.auth() if credential == "token" else {}
        t0 = time.perf_counter()
        answer = self.client.post("/api/robot/emergency-stop", headers=headers)
        answer.raise_for_status()
        end = time.perf_counter() + 10
        while self.probe.silent_at is None and time.perf_counter() < end:
            time.sleep(0.001)
        latched, silent = self.probe.latched_at, self.probe.silent_at
        if latched is None or silent is None:
            raise RuntimeError("the stop was answered but never reached the robot")
        return latched - t0, silent - t0

    def release(self) -> None:
        """The therapist's release, once the trouble is over (it needs the database)."""
        stop_id = self.client.get("/api/health").json()["stop_id"]  # the one it releases
        self.client.post(
            "/api/robot/release", headers=self.auth(), json={"stop_id": stop_id}
        ).raise_for_status()

    @contextmanager
    def condition(self, name: str) -> Iterator[None]:
        if name == "idle":
            yield
        elif name == "pool":
            with self.pool_held():
                yield
        elif name == "load":
            with self.heavy_traffic():
                yield
        elif name == "locked":
            with self.database_locked():
                yield
        else:
            raise ValueError(name)

    @contextmanager
    def pool_held(self) -> Iterator[None]:
        loop = self.services.hub._loop  # noqa: SLF001
        assert loop is not None
        gate = threading.Event()

        def hold() -> None:
            for _ in range(64):
                loop.run_in_executor(None, gate.wait, 120)

        loop.call_soon_threadsafe(hold)
        time.sleep(0.2)
        try:
            yield
        finally:
            gate.set()

    @contextmanager
    def heavy_traffic(self) -> Iterator[None]:
        done = threading.Event()
        routes: list[Callable[[], Any]] = [
            lambda: self.client.get(f"/reports/children/{self.child_id}", headers=self.auth()),
            lambda: self.client.get(
                f"/api/children/{self.child_id}/trials.csv", headers=self.auth()
            ),
            lambda: self.client.get("/api/history", headers=self.auth()),
            lambda: self.client.post(
                f"/api/children/{self.child_id}/classifiers/train", headers=self.auth()
            ),
        ]

        def send(route: Callable[[], Any]) -> None:
            # Four senders at 5 requests a second each: 20 a second in all.
            while not done.is_set():
                started = time.perf_counter()
                route()
                done.wait(max(0.0, 0.2 - (time.perf_counter() - started)))

        senders = [threading.Thread(target=send, args=(r,), daemon=True) for r in routes]
        for sender in senders:
            sender.start()
        time.sleep(0.5)
        try:
            yield
        finally:
            done.set()
            for sender in senders:
                sender.join(30)

    @contextmanager
    def database_locked(self) -> Iterator[None]:
        path = self.services.settings.data_dir / "comptine.db"
        other = sqlite3.connect(path, timeout=1, isolation_level=None)
        other.execute("BEGIN EXCLUSIVE")
        try:
            yield
        finally:
            other.execute("ROLLBACK")
            other.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tries", type=int, default=30, help="tries per row (30)")
    parser.add_argument("--only", default=",".join(CONDITIONS), help="conditions, comma-separated")
    parser.add_argument(
        "--restarts", type=int, default=10, help="server restarts for 'restart' (10)"
    )
    args = parser.parse_args()
    conditions = [c for c in args.only.split(",") if c and c != "restart"]
    restarts = args.restarts if "restart" in args.only.split(",") else 0
    with tempfile.TemporaryDirectory() as tmp:
        # The stop's own path is measured here, not the watchdog's.
        settings = bench_settings(Path(tmp), loop_watchdog_s=0.0)
        with TestClient(create_app(settings)) as client:
            services: Services = client.app.state.services  # type: ignore[attr-defined]
            token = admin_token(services)
            login = client.post(
                "/login",
                data={"username": "admin", "password": PASSWORD, "next": "/dashboard"},
                follow_redirects=False,
            )
            assert login.status_code == 303, login.text
            bench = Bench(client, services, token)
            client.get("/api/history", headers=bench.auth()).raise_for_status()  # token seen
            results: dict[tuple[str, str], list[tuple[float, float]]] = {}
            for condition in conditions:
                for credential in ("cookie", "token"):
                    rows = results.setdefault((condition, credential), [])
                    for _ in range(args.tries):
                        with bench.condition(condition):
                            rows.append(bench.one(credential))
                        bench.release()
            cookies = dict(client.cookies.items())
            stop_pass = client.cookies.get("comptine_stop", path="/api")
        # After a restart, the database locked: the credentials must be known without it
        # (read at start-up, or the login's stop pass).
        for _ in range(restarts):
            with TestClient(create_app(settings)) as client:
                services = client.app.state.services  # type: ignore[attr-defined]
                client.cookies.set("comptine_session", cookies["comptine_session"])
                if stop_pass:
                    client.cookies.set("comptine_stop", stop_pass, path="/api")
                again = Bench(client, services, token)
                for credential in ("cookie", "token"):
                    with again.database_locked():
                        row = again.one(credential)
                    results.setdefault(("restarted", credential), []).append(row)
                    again.release()
        report(results, args.tries)


def report(results: dict[tuple[str, str], list[tuple[float, float]]], tries: int) -> None:
    """Print the table."""
    load = os.getloadavg()
    print(
        f"{tries} tries a row (restarted: one a restart), robot speaking; load average {load[0]:.2f} {load[1]:.2f}"
    )
    print(
        f"{'condition':10} {'via':6} {'request -> latch (ms)':>28} {'request -> silent (ms)':>28}"
    )
    print(f"{'':17} {'p50':>8} {'p95':>9} {'max':>9} {'p50':>9} {'p95':>9} {'max':>9}")
    for (condition, credential), pairs in results.items():
        row = summary_ms(pairs)
        print(f"{condition:10} {credential:6} " + " ".join(f"{v:9.1f}" for v in row))


if __name__ == "__main__":
    main()
