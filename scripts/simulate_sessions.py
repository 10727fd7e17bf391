"""Play three simulated sessions of Mains en l'air for one child, then save the progress report.

The real app runs in-process (FastAPI's TestClient, lifespan and all) with the simulated robot
speaking instantly and the simulated child ("sim-child" camera) imitating. A child is created
through ``POST /api/children`` and each session is played through the REST API, filed under
the child; each session starts the server again with another simulated child seed
(``--seeds``), on the same data folder. A few therapist overrides are injected, as a therapist would correct the
recogniser, so every outcome shows. Afterwards the sessions are spread over the past weeks
(``--spread-days``) so the charts read like a real course of therapy: the dates are the only
thing rewritten.

Writes to OUT (default ``report-demo/``): ``report.html`` (the progress page, pointing at the
local charts), ``sessions/<id>.html`` (printable summaries), ``charts/*.svg`` and ``*.png``,
``trials.csv`` and ``export.json``.

    .venv/bin/python scripts/simulate_sessions.py [--out DIR] [--lang fr|en] [--seeds 1 2 3]
        [--prompt-rungs N]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient
from sqlalchemy import select

from server.config import Settings
from server.main import create_app
from server.paths import WEB_DIR
from server.reports.charts import CHART_NAMES
from server.robot.backends.sim.config import SimRobotConfig
from server.services import Services
from server.store.models import SessionRow, TrialRow

RHYME = "mains-en-lair"
# Per session: line index -> the outcome the "therapist" sets while that line is being played.
OVERRIDES: list[dict[int, str]] = [
    {3: "no_response", 6: "incorrect"},
    {6: "prompted_correct"},
    {},
]
SESSION_TIMEOUT_S = 300.0


def _services(client: TestClient) -> Services:
    services = client.app.state.services  # type: ignore[attr-defined]
    assert isinstance(services, Services)
    return services


def _authenticate(client: TestClient) -> None:
    """Send an API token of the first account, when the server has accounts."""
    accounts = getattr(_services(client), "accounts", None)
    if accounts is None:
        return
    found = accounts.find("admin")
    if found is not None:
        token = accounts.create_token(found.therapist_id, "simulate_sessions")[1]
        client.headers["Authorization"] = f"Bearer {token}"


def _ok(response: Any, *codes: int) -> Any:
    if response.status_code not in (codes or (200,)):
        raise SystemExit(f"{response.request.method} {response.request.url}: {response.text}")
    return response.json() if response.content else None


def play(
    client: TestClient,
    child_id: int,
    name: str,
    overrides: dict[int, str],
    prompt_rungs: int | None = None,
) -> str:
    """Play one full session (with ``prompt_rungs`` prompts when given); returns its id."""
    body: dict[str, Any] = {"child_name": name, "rhyme_id": RHYME, "child_id": child_id}
    if prompt_rungs is not None:
        body["prompt_rungs"] = prompt_rungs
    sid: str = _ok(client.post("/api/sessions", json=body), 201)["session_id"]
    _ok(client.post(f"/api/sessions/{sid}/start"))
    done: set[int] = set()
    end = time.monotonic() + SESSION_TIMEOUT_S
    while time.monotonic() < end:
        state = _ok(client.get(f"/api/sessions/{sid}"))
        if state["status"] == "ended":
            return sid
        line = state["line_index"]
        if line in overrides and line not in done and state["phase"] == "respond":
            done.add(line)
            client.post(
                f"/api/sessions/{sid}/override",
                json={"outcome": overrides[line], "by": "Dr Martin"},
            )
        time.sleep(0.1)
    raise SystemExit(f"session {sid} did not end within {SESSION_TIMEOUT_S:.0f} s")


def spread(services: Services, session_ids: list[str], days: int) -> None:
    """Move session i to ``days * (n - 1 - i)`` days ago, keeping its times of day."""
    store = services.store
    assert store is not None
    with store.sessions.begin() as db:
        for i, sid in enumerate(session_ids):
            shift = timedelta(days=days * (len(session_ids) - 1 - i))
            row = db.get(SessionRow, sid)
            assert row is not None
            for column in ("created_at", "started_at", "ended_at", "paused_at"):
                value = getattr(row, column)
                if value is not None:
                    setattr(row, column, value - shift)
            for trial in db.scalars(select(TrialRow).where(TrialRow.session_id == sid)):
                trial.started_at -= shift
                trial.ended_at -= shift


def _local(html: str, child_id: int, prefix: str = "") -> str:
    """Point a saved page at the saved charts, stylesheet and summaries."""
    html = html.replace("/static/report.css", f"{prefix}report.css")
    for name in CHART_NAMES:
        for lang in ("fr", "en"):
            html = html.replace(
                f"/api/children/{child_id}/charts/{name}.svg?lang={lang}",
                f"{prefix}charts/{name}.svg",
            )
    return html.replace('href="/reports/sessions/', 'href="sessions/')


def save(client: TestClient, out: Path, child_id: int, session_ids: list[str], lang: str) -> None:
    """Save the report page, the summaries, the charts and the exports under ``out``."""
    (out / "charts").mkdir(parents=True, exist_ok=True)
    (out / "sessions").mkdir(exist_ok=True)
    base = f"/api/children/{child_id}"
    page = client.get(f"/reports/children/{child_id}?lang={lang}")
    if page.status_code != 200:
        raise SystemExit(f"report page: {page.status_code} {page.text[:300]}")
    (out / "report.html").write_text(_local(page.text, child_id), encoding="utf-8")
    (out / "report.css").write_text((WEB_DIR / "static" / "report.css").read_text("utf-8"))
    for name in CHART_NAMES:
        for fmt in ("svg", "png"):
            chart = client.get(f"{base}/charts/{name}.{fmt}?lang={lang}")
            if chart.status_code != 200:
                raise SystemExit(f"chart {name}.{fmt}: {chart.text}")
            (out / "charts" / f"{name}.{fmt}").write_bytes(chart.content)
    for sid in session_ids:
        summary = client.get(f"/reports/sessions/{sid}?lang={lang}")
        html = summary.text.replace(
            f'href="/reports/children/{child_id}?lang={lang}"', 'href="../report.html"'
        )
        (out / "sessions" / f"{sid}.html").write_text(_local(html, child_id, "../"), "utf-8")
    (out / "trials.csv").write_bytes(client.get(f"{base}/trials.csv?lang={lang}").content)
    (out / "export.json").write_bytes(client.get(f"{base}/export.json").content)


def main() -> None:
    """Parse the arguments, play the sessions, save the report."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("report-demo"))
    parser.add_argument("--lang", choices=("fr", "en"), default="fr")
    parser.add_argument("--name", default="Léa", help="the child's display name")
    parser.add_argument(
        "--spread-days", type=int, default=7, help="days between sessions (0: as played)"
    )
    parser.add_argument("--window", type=float, default=4.0, help="response window (s)")
    parser.add_argument(
        "--prompt-rungs",
        type=int,
        choices=range(4),
        help="prompts after the independent try (fewer: more lines end without a correct "
        "response, so the report shows their causes); the child's own setting by default",
    )
    parser.add_argument(
        "--seeds",
        type=int,
        nargs=len(OVERRIDES),
        default=[1, 2, 3],
        help="the simulated child's seed in each session",
    )
    args = parser.parse_args()

    with tempfile.TemporaryDirectory(prefix="comptine-sim-") as data:
        settings = Settings(
            data_dir=Path(data),
            robot=SimRobotConfig(time_scale=0.0),
            demo=False,
            response_window_s=args.window,
            hold_s=0.3,
            between_lines_s=0.0,
            admin_password="simulate sessions only",
        )
        child_id = 0
        session_ids: list[str] = []
        # One server start per session, each with its own simulated child (seed), on the same
        # data folder: like a child coming back week after week.
        for number, (seed, overrides) in enumerate(zip(args.seeds, OVERRIDES, strict=True), 1):
            camera = {"camera": f"sim-child:{seed}"}
            with TestClient(create_app(settings.model_copy(update=camera))) as client:
                _authenticate(client)
                if not child_id:
                    body = {"display_name": args.name, "preferred_language": args.lang}
                    child = _ok(client.post("/api/children", json=body), 201)
                    child_id = int(child["id"])
                    print(f"child {child['code']} ({args.name}), id {child_id}")
                began = time.monotonic()
                sid = play(client, child_id, args.name, overrides, args.prompt_rungs)
                session_ids.append(sid)
                report = _ok(client.get(f"/api/children/{child_id}/report"))
                last = report["sessions"][-1]
                print(
                    f"session {number} {sid} (sim-child seed {seed}): {last['counts']} "
                    f"mean prompt {last['mean_prompt_level']}, "
                    f"median latency {last['median_latency_s']} s "
                    f"({time.monotonic() - began:.0f} s)"
                )
                if number == len(OVERRIDES):
                    if args.spread_days:
                        spread(_services(client), session_ids, args.spread_days)
                    save(client, args.out, child_id, session_ids, args.lang)
    print(f"saved to {args.out}/ (open report.html)")
    print(f"stamp {datetime.now(UTC):%Y-%m-%d %H:%M} UTC")


if __name__ == "__main__":
    main()
