"""How fast pause, skip and the emergency stop act while the robot speaks (issue 10).

Runs the real app in this process (its lifespan, REST API and dashboard socket; the simulated
robot speaking at speech pace, the simulated child) and, for each command, N times while the
robot is in the middle of a sentence: sends the REST request and measures

- request -> robot silent: until the robot backend's interrupt (pause, skip) or emergency
  stop call has returned (the speech is cut);
- request -> dashboard: until the dashboard socket receives the ``state`` that shows it
  (paused, or the next line for a skip).

Prints p50 / p95 / max in milliseconds per command, and the machine's load, since other
processes slow it down. Needs the dev extras (FastAPI's TestClient).

    .venv/bin/python scripts/bench_commands.py [--tries 30]
"""

from __future__ import annotations

import argparse
import os
import queue
import statistics
import tempfile
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient

from server.config import Settings
from server.main import create_app
from server.robot.backends.sim.config import SimRobotConfig
from server.services import Services

PASSWORD = "bench bench bench"
Check = Callable[[dict[str, Any]], bool]


class Probe:
    """Watches the robot backend: when it speaks, when an interrupt or stop returned."""

    def __init__(self, backend: Any) -> None:
        self.speaking = threading.Event()
        self.silenced: queue.Queue[float] = queue.Queue()
        for name in ("speak", "play_audio"):
            setattr(backend, name, self._talks(getattr(backend, name)))
        for name in ("interrupt", "emergency_stop"):
            setattr(backend, name, self._silences(getattr(backend, name)))

    def _talks(self, call: Callable[..., Any]) -> Callable[..., Any]:
        def wrapped(*args: Any) -> Any:
            self.speaking.set()
            try:
                return call(*args)
            finally:
                self.speaking.clear()

        return wrapped

    def _silences(self, call: Callable[..., Any]) -> Callable[..., Any]:
        def wrapped(*args: Any) -> Any:
            result = call(*args)
            self.silenced.put(time.perf_counter())
            return result

        return wrapped


class Dashboard:
    """The dashboard socket, read on its own thread: every ``state`` with its arrival time."""

    def __init__(self, client: TestClient) -> None:
        self.states: queue.Queue[tuple[float, dict[str, Any]]] = queue.Queue()
        self._client = client
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._thread.start()

    def _read(self) -> None:
        with self._client.websocket_connect("/ws/dashboard") as ws:
            self._ws = ws
            while not self._stop.is_set():
                message = ws.receive_json()
                if message["topic"] == "state":
                    self.states.put((time.perf_counter(), message["payload"]))

    def close(self) -> None:
        """Leave the socket (a hello wakes the reader, which then closes it)."""
        self._stop.set()
        ws = getattr(self, "_ws", None)
        if ws is not None:
            ws.send_json({"topic": "hello", "payload": {}})
        self._thread.join(5)

    def drain(self) -> None:
        while not self.states.empty():
            self.states.get_nowait()

    def first(self, check: Check, since: float, timeout: float = 10.0) -> float:
        end = time.perf_counter() + timeout
        while True:
            at, state = self.states.get(timeout=max(0.01, end - time.perf_counter()))
            if at >= since and check(state):
                return at


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


class Bench:
    def __init__(self, client: TestClient, services: Services) -> None:
        self.client = client
        self.services = services
        self.probe = Probe(services.robot.robot)
        self.dashboard = Dashboard(client)
        self.sid = ""

    def post(self, path: str) -> dict[str, Any]:
        response = self.client.post(path)
        response.raise_for_status()
        body: dict[str, Any] = response.json()
        return body

    def new_session(self) -> None:
        if self.sid:
            self.client.post(f"/api/sessions/{self.sid}/stop")
        body = {"child_name": "Léo", "rhyme_id": "mains-en-lair", "response_window_s": 3.0}
        response = self.client.post("/api/sessions", json=body)
        response.raise_for_status()
        self.sid = response.json()["session_id"]
        self.post(f"/api/sessions/{self.sid}/start")

    def state(self) -> dict[str, Any]:
        body: dict[str, Any] = self.client.get(f"/api/sessions/{self.sid}").json()
        return body

    def wait_speaking(self) -> None:
        if not self.probe.speaking.wait(60):
            raise RuntimeError(f"the robot never spoke: {self.state()}")

    def one(self, command: str) -> tuple[float, float]:
        if command == "skip" and self.state()["line_index"] >= 6:
            self.new_session()
        self.wait_speaking()
        before = self.state()
        self.dashboard.drain()
        while not self.probe.silenced.empty():
            self.probe.silenced.get_nowait()
        path = {
            "pause": f"/api/sessions/{self.sid}/pause",
            "skip": f"/api/sessions/{self.sid}/skip",
            "e-stop": "/api/robot/emergency-stop",
        }[command]
        t0 = time.perf_counter()
        self.post(path)
        silent = self.probe.silenced.get(timeout=10) - t0
        if command == "skip":
            shown = self.dashboard.first(lambda s: s["line_index"] > before["line_index"], t0)
        else:
            shown = self.dashboard.first(lambda s: s["status"] == "paused", t0)
        # Back to playing for the next try.
        if command == "e-stop":
            stop_id = self.client.get("/api/health").json()["stop_id"]  # the one it releases
            self.client.post("/api/robot/release", json={"stop_id": stop_id}).raise_for_status()
        if command != "skip":
            self.post(f"/api/sessions/{self.sid}/resume")
        return silent, shown - t0


def bench_settings(data_dir: Path, **overrides: Any) -> Settings:
    """The benches' server: the simulated robot speaking at its pace, the simulated child."""
    values: dict[str, Any] = {
        "data_dir": data_dir,
        "robot": SimRobotConfig(time_scale=1.0),
        "camera": "sim-child",
        "demo": False,
        "admin_password": PASSWORD,
    }
    return Settings(**(values | overrides))


def admin_token(services: Services) -> str:
    """A new API token of the first account (made in the store directly)."""
    accounts = services.accounts
    assert accounts is not None
    admin = accounts.find("admin")
    assert admin is not None
    return accounts.create_token(admin.therapist_id, "bench")[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tries", type=int, default=30, help="tries per command (30)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        settings = bench_settings(Path(tmp))
        with TestClient(create_app(settings)) as client:
            services: Services = client.app.state.services  # type: ignore[attr-defined]
            token = admin_token(services)
            client.headers["Authorization"] = f"Bearer {token}"
            bench = Bench(client, services)
            bench.new_session()
            results: dict[str, list[tuple[float, float]]] = {}
            for command in ("pause", "skip", "e-stop"):
                results[command] = [bench.one(command) for _ in range(args.tries)]
            report(results, args.tries)
            bench.client.post(f"/api/sessions/{bench.sid}/stop")
            bench.dashboard.close()


def report(results: dict[str, list[tuple[float, float]]], tries: int) -> None:
    """Print the table."""
    load = os.getloadavg()
    print(f"{tries} tries each, robot speaking; load average {load[0]:.2f} {load[1]:.2f}")
    print(f"{'command':8} {'to robot silent (ms)':>28} {'to dashboard state (ms)':>28}")
    print(f"{'':8} {'p50':>8} {'p95':>9} {'max':>9} {'p50':>9} {'p95':>9} {'max':>9}")
    for command, pairs in results.items():
        print(f"{command:8} " + " ".join(f"{v:9.1f}" for v in summary_ms(pairs)))


def summary_ms(pairs: list[tuple[float, float]]) -> list[float]:
    """p50, p95 and max in milliseconds of the first, then the second, of each pair (s)."""
    row: list[float] = []
    for values in ([p[0] for p in pairs], [p[1] for p in pairs]):
        ms = [v * 1000 for v in values]
        row += [statistics.median(ms), percentile(ms, 0.95), max(ms)]
    return row


if __name__ == "__main__":
    main()
