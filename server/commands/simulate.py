"""`comptine simulate --child learning`: whole sessions of a simulated child who learns,
played on the real engine, each planned from the child's programme as a therapist's would be.

Each session: the plan (server/reports/planning.py) and the start points
(server/reports/start_points.py) proposed from the stored trials, a session of the real
engine (the session manager, the simulated robot on its worker, the trials and sessions
written to the database) on virtual time, and the learning child (server/game/learner.py)
answering through label-only observations; then the child's targets as the programme
computes them. One JSON object per session on stdout. The database is SQLite in a
temporary folder unless ``--data-dir`` names one (its ``comptine.db``, which `comptine serve`
opens with the same data folder).
"""

from __future__ import annotations

import argparse
import asyncio
import functools
import json
import random
import tempfile
from pathlib import Path
from typing import Any

from server.game.learner import LearningChild
from server.game.manager import SessionManager
from server.game.session.engine import GameSession, SessionSettings
from server.game.session.plan import SessionPlan
from server.game.virtual_time import VirtualTimeLoop, run_virtual
from server.library.loading import RhymeLibrary, load_library
from server.paths import RHYMES_DIR
from server.reports.overrides import shown_status
from server.reports.planning import propose_plan
from server.reports.programme import programme_of
from server.reports.start_points import proposed_start_points
from server.robot.backends.sim.robot import SimulatedRobot
from server.robot.worker import RobotWorker
from server.store.children import create_child
from server.store.database import Store, open_store
from server.vision.observation import PoseObservation
from server.vision.recognition.classifier import PoseScores

# French and English versions of the same gestures: a gesture is one target in both.
DEFAULT_RHYMES = ("mains-en-lair", "hands-up")
OBSERVE_S = 0.1  # the camera's pace, as the simulated observations come
SESSION_LIMIT_S = 3600.0  # virtual seconds after which a session that never ends is a bug


def simulate(args: argparse.Namespace) -> int:
    """Play ``args.sessions`` sessions of the learning child; print one JSON object each.

    Returns:
        0; 2 for an unknown rhyme.
    """
    library = load_library(RHYMES_DIR)
    rhymes = args.rhyme or list(DEFAULT_RHYMES)
    unknown = [r for r in rhymes if r not in library.rhymes]
    if unknown:
        print(f"comptine simulate: unknown rhyme(s) {', '.join(unknown)}")
        return 2
    with tempfile.TemporaryDirectory(prefix="comptine-simulate-") as scratch:
        folder = Path(args.data_dir or scratch)
        folder.mkdir(parents=True, exist_ok=True)
        # The server's own file name: `COMPTINE_DATA_DIR=DIR comptine serve` opens it after.
        store = open_store(f"sqlite:///{folder / 'comptine.db'}", server_name="simulate")
        try:
            _play_all(args, library, rhymes, store)
        finally:
            store.close()
    return 0


def _play_all(
    args: argparse.Namespace, library: RhymeLibrary, rhymes: list[str], store: Store
) -> None:
    child = create_child(store.sessions, {"display_name": "Sim"})
    gestures = sorted({line.pose for rid in rhymes for line in library.rhyme(rid).lines})
    never = args.never or random.Random(args.seed).choice(gestures)
    learner = LearningChild(never_learned=never, seed=args.seed)
    for k in range(args.sessions):
        rhyme = library.rhyme(rhymes[k % len(rhymes)])
        plan = propose_plan(store.sessions, child.id, rhyme)
        settings = SessionSettings(
            child_name="Sim",
            rhyme_id=rhyme.id,
            child_id=child.id,
            plan=plan,
            seed=args.seed * 1000 + k,
        )
        starts = proposed_start_points(
            store.sessions, child.id, [line.pose for line in rhyme.lines], settings.prompt_rungs
        )
        settings = settings.model_copy(update={"start_points": starts})
        played = run_virtual(
            functools.partial(
                _play, library=library, store=store, settings=settings, learner=learner
            )
        )
        print(json.dumps(_session_object(k, store, child.id, settings, plan, never, played)))


async def _play(
    loop: VirtualTimeLoop,
    *,
    library: RhymeLibrary,
    store: Store,
    settings: SessionSettings,
    learner: LearningChild,
) -> dict[str, Any]:
    """One whole session; what the pages saw of it (each trial's purpose, the end)."""
    seen: dict[str, Any] = {"purposes": {}, "respond_since": None, "last": None}

    def publish(topic: str, payload: dict[str, Any]) -> None:
        if topic != "state":
            return
        seen["last"] = payload
        if payload.get("trial_index") is not None and payload.get("purpose") is not None:
            seen["purposes"].setdefault(payload["trial_index"], payload["purpose"])
        if payload["phase"] == "respond" and seen["respond_since"] is None:
            seen["respond_since"] = loop.time()
        elif payload["phase"] != "respond":
            seen["respond_since"] = None

    worker = RobotWorker(SimulatedRobot(publish, time_scale=0.0), poll_s=0.05)
    manager = SessionManager(library, worker, store.trials, publish, journal=store.session_log)
    loop.busy = lambda: worker.busy or manager.writer.busy
    session = await manager.create(settings)
    worker.start(loop)
    try:
        await _connected(loop, session)
        await session.start()
        end = loop.time() + SESSION_LIMIT_S
        while session.snapshot().payload()["phase"] != "ended" and loop.time() < end:
            since = seen["respond_since"]
            state = session.snapshot().payload()
            label = learner(state, None if since is None else loop.time() - since)
            scores = PoseScores(label, 0.9, {label: 0.9})
            manager.observe(PoseObservation(loop.time(), True, None, scores, image_size=(640, 480)))
            await asyncio.sleep(OBSERVE_S)
        seen["last"] = session.snapshot().payload()
    finally:
        await manager.close()
        worker.stop()
    return seen


async def _connected(loop: VirtualTimeLoop, session: GameSession) -> None:
    """Wait, in real time, for the robot worker's thread to connect the simulated robot."""
    busy, loop.busy = loop.busy, lambda: True
    try:
        for _ in range(500):
            if session.robot_connected:
                return
            await asyncio.sleep(0.01)
        raise RuntimeError("the simulated robot did not connect")
    finally:
        loop.busy = busy


def _session_object(
    k: int,
    store: Store,
    child_id: int,
    settings: SessionSettings,
    plan: SessionPlan,
    never: str,
    played: dict[str, Any],
) -> dict[str, Any]:
    """The session as printed: its plan, start points, trials and the targets after it."""
    last = played["last"] or {}
    session_id = str(last.get("session_id"))
    records = store.trials.list(session_id)
    with store.sessions() as db:
        programme = programme_of(db, child_id)
    return {
        "session": k + 1,
        "session_id": session_id,
        "rhyme_id": settings.rhyme_id,
        "never_learned": never,
        "plan": plan.model_dump(mode="json"),
        "start_points": {g: s.model_dump() for g, s in settings.start_points.items()},
        "trials": [
            {
                "trial": r.index,
                "gesture": r.pose_id,
                "rhyme": settings.rhyme_id,
                "purpose": played["purposes"].get(r.index),
                "start_rung": r.start_rung,
                "delay_s": r.delay_s,
                "prompt_level": r.prompt_level,
                "outcome": r.outcome,
                "cause": r.cause,
            }
            for r in records
        ],
        "played_s": (last.get("timer") or {}).get("played_s"),
        "ending": last.get("ending"),
        "targets": [
            {
                "gesture": view.target.gesture,
                "status": view.target.status,
                "shown_status": shown_status(view.target, view.override),
                "criterion_version": view.target.criterion_version,
                "streak": view.target.streak,
                "why_not_yet": view.target.why_not_yet,
            }
            for view in programme.targets
        ],
    }
