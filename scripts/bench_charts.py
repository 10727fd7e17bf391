"""How long a child's report charts take to appear (issue 21 point 6: "more than 2.5 s").

Starts the real server (``comptine serve``, simulated robot, no demo) on a temporary data
folder whose SQLite database holds a child with realistic sessions (12 sessions of the eight
lines of *Mains en l'air*, one of them stopped after 2 trials; similarity and causes as the
camera records them), logs in as a therapist does, and measures over HTTP:

- ``page, fresh server``: the five charts the report page shows, fetched at once (as the
  browser does, one connection each) right after the server answers its health check; until
  the last one arrives. Once per server start (``--starts``).
- ``page, new data``: the same on a server that has run a while, just after a session
  added a trial (what a therapist sees when opening the report after a session).
- per chart, ``first``: one chart's first request after the data changed; ``later``: the
  same request again, data unchanged (``--tries`` of each).

Prints p50 / p95 / max in milliseconds, the machine's cores and load (other processes slow
it down).

    .venv/bin/python scripts/bench_charts.py [--starts 3] [--tries 20]
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

import httpx

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run as a script: find `tests`

from server.reports.charts import CHART_NAMES  # noqa: E402
from server.store import open_store  # noqa: E402
from server.store.models import Child, TrialRow  # noqa: E402
from tests.reports.helpers import add_session  # noqa: E402
from tests.server_process import Server  # noqa: E402

PASSWORD = "bench bench bench"
POSES = (
    "hands_up",
    "hands_on_head",
    "hands_on_shoulders",
    "arms_forward",
    "arms_crossed",
    "hands_on_hips",
    "rolling_hands",
    "finger_on_lips",
)
SESSIONS = 12
SHORT_SESSION = 4  # the one stopped after 2 trials
OUTCOMES = ("independent_correct", "prompted_correct", "incorrect", "no_response", "skipped")
CAUSES = ("absent", "inattentive", "attempted", "no_movement")
FIRST_DAY = datetime(2026, 1, 5, 10, 0, tzinfo=UTC)


def _trial(rng: random.Random, pose: str, week: int) -> tuple[Any, dict[str, Any]]:
    """One trial whose success grows with the weeks, and what the camera made of it."""
    good = min(0.85, 0.3 + 0.05 * week)
    outcome = rng.choices(OUTCOMES, weights=(good, 0.3, 0.15, 0.15, 0.05))[0]
    correct = outcome.endswith("correct")
    level = 0 if outcome == "independent_correct" else rng.randint(1, 3)
    latency = round(rng.uniform(0.6, 4.0), 2) if correct else None
    details: dict[str, Any] = {}
    if outcome != "skipped":
        details["similarity"] = round(rng.uniform(0.75, 1.0) if correct else rng.random(), 3)
    if outcome in ("incorrect", "no_response"):
        details["cause"] = rng.choice(CAUSES)
    return (pose, level, outcome, latency), details


def seed(url: str) -> int:
    """The child and their sessions, written into the (migrated) database at ``url``."""
    rng = random.Random(21)
    store = open_store(url)
    try:
        with store.sessions.begin() as db:
            child = Child(code="C-042", display_name="Léa", preferred_language="fr")
            db.add(child)
            db.flush()
            for week in range(SESSIONS):
                count = 2 if week == SHORT_SESSION else len(POSES)
                made = [_trial(rng, POSES[i], week) for i in range(count)]
                add_session(
                    db,
                    f"bench-{week:02d}",
                    child.id,
                    FIRST_DAY + timedelta(days=7 * week),
                    [trial for trial, _ in made],
                    details=[d for _, d in made],
                )
            return child.id
    finally:
        store.close()


def add_trial(url: str, number: int) -> None:
    """One more trial in the last session: the report's data changed."""
    store = open_store(url)
    try:
        with store.sessions.begin() as db:
            began = FIRST_DAY + timedelta(days=7 * SESSIONS, minutes=number)
            db.add(
                TrialRow(
                    session_id=f"bench-{SESSIONS - 1:02d}",
                    index=100 + number,
                    line_index=number % len(POSES),
                    pose_id=POSES[number % len(POSES)],
                    prompt_level=0,
                    outcome="independent_correct",
                    latency_s=1.0,
                    confidence=0.9,
                    started_at=began,
                    ended_at=began + timedelta(seconds=30),
                    similarity=0.9,
                )
            )
    finally:
        store.close()


def log_in(url: str) -> httpx.Cookies:
    """The therapist's login cookie."""
    answer = httpx.post(
        f"{url}/login",
        data={"username": "admin", "password": PASSWORD, "next": "/dashboard"},
        headers={"Origin": url},
    )
    if answer.status_code != 303:
        raise RuntimeError(f"login refused: {answer.status_code} {answer.text[:200]}")
    return answer.cookies


def fetch(client: httpx.Client, path: str) -> float:
    """Seconds until ``path`` has arrived whole."""
    t0 = time.perf_counter()
    answer = client.get(path)
    answer.raise_for_status()
    return time.perf_counter() - t0


def page(clients: list[httpx.Client], child_id: int, lang: str = "fr") -> float:
    """Seconds until the page's five charts have all arrived, fetched at once."""
    paths = [f"/api/children/{child_id}/charts/{name}.svg?lang={lang}" for name in CHART_NAMES]
    t0 = time.perf_counter()
    with ThreadPoolExecutor(len(paths)) as pool:
        list(pool.map(fetch, clients, paths))
    return time.perf_counter() - t0


def summary(values: list[float]) -> str:
    """p50, p95 and max of ``values`` (seconds), in ms."""
    ms = sorted(v * 1000 for v in values)
    p95 = ms[min(len(ms) - 1, round(0.95 * (len(ms) - 1)))]
    return f"p50 {statistics.median(ms):7.0f}  p95 {p95:7.0f}  max {ms[-1]:7.0f} ms  (n={len(ms)})"


class Bench:
    """A seeded data folder, and servers started on it."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.url = f"sqlite:///{folder / 'var' / 'comptine.db'}"
        (folder / "var").mkdir()
        self.child_id = seed(self.url)
        self.added = 0

    def server(self) -> Server:
        env = {
            **os.environ,
            "COMPTINE_DATA_DIR": str(self.folder / "var"),
            "COMPTINE_ADMIN_PASSWORD": PASSWORD,
            "COMPTINE_DEMO": "false",
        }
        return Server(env, self.folder / "server.log")

    def clients(self, url: str) -> list[httpx.Client]:
        cookies = log_in(url)
        return [httpx.Client(base_url=url, cookies=cookies, timeout=60) for _ in CHART_NAMES]

    def fresh_page(self) -> float:
        """The page's charts on a server that has just started."""
        server = self.server()
        server.start()
        try:
            clients = self.clients(server.url)
            return page(clients, self.child_id)
        finally:
            server.stop()

    def after_sessions(self, tries: int, settle_s: float) -> list[float]:
        """The page opened ``settle_s`` after a session of the child ended (played over REST:
        started, one line skipped, stopped), in the interface's language, as the dashboard's
        report link opens it."""
        times: list[float] = []
        server = self.server()
        server.start()
        try:
            clients = self.clients(server.url)
            api = clients[0]
            for _ in range(tries):
                body = {"child_id": self.child_id, "rhyme_id": "mains-en-lair"}
                sid = api.post("/api/sessions", json=body).json()["session_id"]
                api.post(f"/api/sessions/{sid}/start").raise_for_status()
                api.post(f"/api/sessions/{sid}/skip").raise_for_status()
                time.sleep(0.5)
                api.post(f"/api/sessions/{sid}/stop").raise_for_status()
                time.sleep(settle_s)
                times.append(page(clients, self.child_id, lang="en"))
        finally:
            server.stop()
        return times

    def running(self, tries: int) -> dict[str, list[float]]:
        """Per chart, first (new data) and later requests, and the page after new data."""
        times: dict[str, list[float]] = {"page": []}
        server = self.server()
        server.start()
        try:
            clients = self.clients(server.url)
            page(clients, self.child_id)  # the server has run a while
            for _ in range(tries):
                self.added += 1
                add_trial(self.url, self.added)
                times["page"].append(page(clients, self.child_id))
            for name in CHART_NAMES:
                path = f"/api/children/{self.child_id}/charts/{name}.svg?lang=fr"
                for _ in range(tries):
                    self.added += 1
                    add_trial(self.url, self.added)
                    times.setdefault(f"{name} first", []).append(fetch(clients[0], path))
                    times.setdefault(f"{name} later", []).append(fetch(clients[0], path))
        finally:
            server.stop()
        return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--starts", type=int, default=3, help="fresh server starts (3)")
    parser.add_argument("--tries", type=int, default=20, help="requests per measure (20)")
    parser.add_argument(
        "--settle", type=float, default=3.0, help="seconds from a session's end to the report (3)"
    )
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        bench = Bench(Path(tmp))
        fresh = [bench.fresh_page() for _ in range(args.starts)]
        ended = bench.after_sessions(args.tries, args.settle)
        times = bench.running(args.tries)
    print(f"cores {os.cpu_count()}, load {os.getloadavg()[0]:.2f} (1 min)")
    print(f"{'page, fresh server':24} {summary(fresh)}")
    print(f"{'page, session just ended':24} {summary(ended)}")
    print(f"{'page, new data':24} {summary(times.pop('page'))}")
    for what, values in times.items():
        print(f"{what:24} {summary(values)}")


if __name__ == "__main__":
    main()
