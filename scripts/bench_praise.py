"""From the child's pose to the robot's praise: how long the real pipeline and game take.

Runs the real services in this process (the camera pipeline with its recogniser and child
lock, the game, the simulated robot on its worker, a temporary SQLite database) with a
camera that gives recorded skeletons of real adults (``../shared/data/kinect-poses-dev``) at
``--fps``: a neutral pose (``none/``) until a line's response window has been open
``--delay`` s, then that line's pose, held (one person's take of it, its frames in a loop),
until the line ends. Lines whose pose has no
recording are played without a response and left out of the figures.

It prints, p50 / p95 / max over the trials, in milliseconds:

- frame -> verdict: from the capture of the last frame before the trial's verdict reached
  the pages (the ``trial`` event, after its row is written) to that event;
- pose -> praise - hold: from the capture of the first frame of the correct pose to the
  praise starting (the ``praise`` event: the tablet shows it, the robot says it), minus the
  hold time the child must keep the pose (the settings' ``hold_s``).

Goals (issue 20): frame -> verdict p95 <= 100 ms; praise within the hold time + 300 ms.

With ``--moves`` the lines are the library's movements instead (a rhyme of one line per
movement, made for the bench in a copy of the library), and the child makes each line's
movement: one real person's take of it (``../shared/data/kinect-moves-dev``), its frames in
order at ``--fps``, looped. Frame -> verdict is then from the frame that completed the
movement (the last before the verdict) to the verdict; pose -> praise - hold from the
take's first frame, so it includes the time the person took to start and to make the
movement as often as its definition asks.

    .venv/bin/python scripts/bench_praise.py [--sessions 3] [--fps 30] [--delay 0.5] [--moves]
"""

from __future__ import annotations

import argparse
import asyncio
import bisect
import itertools
import os
import shutil
import statistics
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from contextlib import AsyncExitStack, suppress
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from unittest.mock import patch

from server import services as services_module
from server.api.actions import run_action
from server.config import Settings
from server.game.session.engine import InvalidAction
from server.game.session.settings import SessionSettings
from server.pages.hub import Hub
from server.paths import RHYMES_DIR, SHARED_DATA_DIR
from server.robot.backends.sim.config import SimRobotConfig
from server.services import open_services
from server.vision.cameras.base import SkeletonSource
from server.vision.openpose_json import iter_json_files, read_openpose
from server.vision.pipeline import PosePipeline
from server.vision.skeleton import Skeleton
from server.vision.takes import read_takes

POSES_DIR = SHARED_DATA_DIR / "kinect-poses-dev"
MOVES_DIR = SHARED_DATA_DIR / "kinect-moves-dev"
RHYME = "mains-en-lair"
MOVES_RHYME = "bench-moves"


def recordings(folder: Path) -> dict[str, list[list[Skeleton]]]:
    """The recorded takes of each pose (the folder's sub-folders), each take its frames in
    order (files ``<take>_f<frame>_keypoints.json``): one person holding the pose."""
    found: dict[str, list[list[Skeleton]]] = {}
    for pose_dir in sorted(p for p in folder.iterdir() if p.is_dir()):
        takes: dict[str, list[Skeleton]] = {}
        for path in iter_json_files([pose_dir]):
            take = path.name.rsplit("_f", 1)[0]
            takes.setdefault(take, []).extend(read_openpose(path)[:1])
        if any(takes.values()):
            found[pose_dir.name] = [frames for frames in takes.values() if frames]
    return found


def take_recordings(folder: Path) -> dict[str, list[list[Skeleton]]]:
    """The takes of each movement (``<label>/<take>.json``), each its frames in order (a
    frame without anybody kept as the frame before it); ``none`` left out."""
    found: dict[str, list[list[Skeleton]]] = {}
    for take in read_takes(folder):
        if take.label == "none":
            continue
        frames: list[Skeleton] = []
        for sk in take.frames:
            if sk is not None:
                frames.append(sk)
            elif frames:
                frames.append(frames[-1])
        found.setdefault(take.label, []).append(frames)
    return found


def moves_library(folder: Path, movements: list[str]) -> Path:
    """A copy of the shipped library with a rhyme of one line per movement."""
    rhymes = folder / "rhymes"
    shutil.copytree(RHYMES_DIR, rhymes)
    lines = "".join(f"  - words: Now {m}\n    pose: {m}\n" for m in movements)
    (rhymes / MOVES_RHYME).mkdir()
    (rhymes / MOVES_RHYME / "rhyme.yaml").write_text(
        f"title: Bench of the movements\nlanguage: en\nsource: the bench's own\nlines:\n{lines}",
        encoding="utf-8",
    )
    return rhymes


@dataclass
class ScriptedChild(SkeletonSource):
    """A camera of recorded skeletons: the line's pose once its window has been open a
    while, else a neutral one. ``frames`` keeps (capture time, pose shown)."""

    poses: dict[str, list[list[Skeleton]]]
    fps: float
    delay_s: float
    continuous: frozenset[str] = frozenset()  # labels whose takes are every frame in order
    target: str | None = None
    window_opened: float | None = None
    frames: list[tuple[float, str]] = field(default_factory=list)
    _stop: threading.Event = field(default_factory=threading.Event)
    _next: float = 0.0
    _takes: dict[str, itertools.cycle[list[Skeleton]]] = field(default_factory=dict)
    _playing: tuple[str, itertools.cycle[Skeleton]] | None = None

    def stop(self) -> None:
        """Wake a waiting reader."""
        self._stop.set()

    def wait_skeletons(self, timeout: float) -> tuple[float, list[Skeleton]] | None:
        """The next frame, paced at ``fps``."""
        now = time.monotonic()
        self._next = max(self._next + 1.0 / self.fps, now)
        if self._stop.wait(max(0.0, min(timeout, self._next - now))):
            return None
        t = time.monotonic()
        shown = "none"
        opened = self.window_opened
        if self.target in self.poses and opened is not None and t - opened >= self.delay_s:
            shown = str(self.target)
        if self._playing is None or self._playing[0] != shown:  # the next take of the pose
            takes = self._takes.setdefault(shown, itertools.cycle(self.poses[shown]))
            take = next(takes)
            if shown not in self.continuous:
                # A held pose's recorded frames are seconds apart (kinect-poses-dev keeps a
                # few frames of each take): each is shown for a second, as someone holding
                # still, not as arms jumping between them 30 times a second.
                take = [sk for sk in take for _ in range(round(self.fps))]
            self._playing = shown, itertools.cycle(take)
        self.frames.append((t, shown))
        return t, [next(self._playing[1])]


@dataclass
class Recorder:
    """The events the pages get, timed as they are published."""

    child: ScriptedChild
    events: list[tuple[float, str, dict[str, Any]]] = field(default_factory=list)

    def timed(self) -> Callable[[Hub, str, dict[str, Any]], None]:
        """:meth:`Hub.publish`, timing each event first (the sessions hold the hub's
        method from their start: the class's is the one to replace)."""
        publish = Hub.publish

        def timed(hub: Hub, topic: str, payload: dict[str, Any]) -> None:
            now = time.monotonic()
            self.events.append((now, topic, payload))
            if topic == "state":
                self._follow(now, payload)
            publish(hub, topic, payload)

        return timed

    def _follow(self, now: float, state: dict[str, Any]) -> None:
        line = state.get("line") or {}
        responding = state.get("phase") == "respond" and state.get("status") == "running"
        if responding and self.child.window_opened is None:
            self.child.target, self.child.window_opened = line.get("pose_id"), now
        elif not responding and state.get("phase") not in ("respond", "prompt"):
            self.child.target, self.child.window_opened = None, None


CORRECT = ("independent_correct", "prompted_correct")


def figures(recorder: Recorder, hold_s: float) -> tuple[list[float], list[float], int]:
    """(frame -> verdict ms, pose -> praise - hold ms, trials not judged correct)."""
    frames = recorder.child.frames
    times = [t for t, _ in frames]
    verdicts, praises, missed = [], [], 0
    for t, topic, payload in recorder.events:
        last = bisect.bisect_right(times, t)  # frames captured before the event
        if topic == "trial" and payload.get("outcome") != "skipped":  # a skip is no verdict
            if last:
                verdicts.append(1000 * (t - times[last - 1]))
            missed += payload.get("outcome") not in CORRECT
        elif topic == "praise":
            # The first frame of the run of the pose that ended in this praise.
            start = None
            for i in range(last - 1, -1, -1):
                if frames[i][1] == "none":
                    break
                start = frames[i][0]
            if start is not None:
                praises.append(1000 * (t - start - hold_s))
    return verdicts, praises, missed


def stats(values: list[float]) -> str:
    if not values:
        return "     —        —        —"
    ordered = sorted(values)
    p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
    return f"{statistics.median(values):8.1f} {p95:8.1f} {max(values):8.1f}"


async def play(args: argparse.Namespace, folder: Path) -> None:
    poses = recordings(POSES_DIR)
    rhyme, rhymes_dir = RHYME, RHYMES_DIR
    if args.moves:
        # The neutral frames stay the posed ones: someone standing, waiting for the line.
        poses = {"none": poses["none"], **take_recordings(MOVES_DIR)}
        rhyme = MOVES_RHYME
        rhymes_dir = moves_library(folder, sorted(m for m in poses if m != "none"))
    moving = frozenset(m for m in poses if m != "none") if args.moves else frozenset()
    child = ScriptedChild(poses, args.fps, args.delay, moving)
    skipped: list[str] = []
    recorder = Recorder(child)

    def scripted(spec: str, **kwargs: Any) -> PosePipeline:
        del spec
        return PosePipeline(
            child,
            None,
            kwargs["recogniser"],
            kwargs["on_observation"],
            kwargs["loop"],
            on_connection=kwargs.get("on_connection"),
            on_alert=kwargs.get("on_alert"),
        )

    settings = Settings(
        data_dir=folder / "var",
        robot=SimRobotConfig(time_scale=args.robot_time_scale),
        demo=False,
        rhymes_dir=rhymes_dir,
        between_lines_s=0.0,
        praise_s=0.0,
        admin_password="a password for the bench",
    )
    # The services' own camera, swapped for the recorded child (everything else is real).
    with (
        patch.object(services_module, "open_pipeline", scripted),
        patch.object(Hub, "publish", recorder.timed()),
    ):
        async with AsyncExitStack() as stack:
            services = await open_services(settings, stack)
            for n in range(args.sessions):
                made = await services.manager.create(
                    SessionSettings(
                        child_name=f"Bench {n + 1}",
                        rhyme_id=rhyme,
                        response_window_s=settings.response_window_s,
                        hold_s=settings.hold_s,
                    )
                )
                await services.manager.start(made)
                while made.status != "ended":
                    # A line whose pose has no recording is skipped: nobody could do it.
                    unplayable = child.window_opened is not None and child.target not in child.poses
                    if unplayable and made.status == "running":
                        skipped.append(str(child.target))
                        child.window_opened = None
                        with suppress(InvalidAction):
                            await run_action(made, "skip", {})
                    await asyncio.sleep(0.05)
    verdicts, praises, missed = figures(recorder, settings.hold_s)
    outcomes = [
        (p.get("pose_id"), p.get("outcome")) for _, topic, p in recorder.events if topic == "trial"
    ]
    print(
        f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; {args.sessions} sessions of "
        f"{rhyme}, {args.fps:g} fps, {'movement' if args.moves else 'pose'} {args.delay:g} s "
        f"into each window, hold "
        f"{settings.hold_s:g} s, robot time scale {args.robot_time_scale:g}"
    )
    print(f"{'ms':24} {'p50':>8} {'p95':>8} {'max':>8}   trials")
    print(f"{'frame -> verdict':24} {stats(verdicts)}   {len(verdicts)}")
    print(f"{'pose -> praise - hold':24} {stats(praises)}   {len(praises)}")
    missed_poses = [
        f"{pose} {outcome}" for pose, outcome in outcomes if outcome not in (*CORRECT, "skipped")
    ]
    print(f"trials not judged correct: {missed} ({', '.join(missed_poses) or 'none'})")
    print(
        f"lines skipped (no recording of their pose): {', '.join(sorted(set(skipped))) or 'none'}"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sessions", type=int, default=3, help="sessions to play (3)")
    parser.add_argument("--fps", type=float, default=30.0, help="camera frames a second (30)")
    parser.add_argument(
        "--delay", type=float, default=0.5, help="seconds into a window the pose comes (0.5)"
    )
    parser.add_argument(
        "--robot-time-scale",
        type=float,
        default=0.0,
        help="the simulated robot's pace (0: instant, 1: Pepper's own)",
    )
    parser.add_argument(
        "--moves", action="store_true", help="the movements' lines, real takes of them"
    )
    args = parser.parse_args()
    for needed in (POSES_DIR, *((MOVES_DIR,) if args.moves else ())):
        if not needed.is_dir():
            print(f"needs the recordings in {needed}", file=sys.stderr)
            return 2
    with tempfile.TemporaryDirectory() as tmp:
        asyncio.run(play(args, Path(tmp)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
