"""The services one server runs, built once by the app's lifespan and handed over typed.

Build order: rhyme library, WebSocket hub, robot worker, store (the database, migrated at
start), session manager, camera pipeline. The exit stack tears them down in reverse: the camera
stops first, then the sessions end (the robot rests, their rows say so), then the database
closes, the robot disconnects, and the pages are dropped.
"""

from __future__ import annotations

import asyncio
import logging
import secrets
import socket
from collections.abc import Callable, Coroutine
from contextlib import AsyncExitStack
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from server.auth.accounts import AccountStore
from server.auth.bootstrap import open_accounts
from server.auth.login_gate import LoginGate
from server.auth.stop_pass import KEY_FILE, StopPasses, load_key
from server.auth.throttle import LoginThrottle, Throttle
from server.config import Settings
from server.events import alert_payload
from server.game.demo import Demo
from server.game.head.gaze import GazeDirector
from server.game.head.head_follow import HeadFollower, camera_view
from server.game.manager import SessionManager
from server.game.session.settings import SessionSettings
from server.game.trials.records import TrialStore
from server.library.loading import RhymeLibrary, load_library
from server.library.rhymes import Recognisable
from server.pages.hub import Hub
from server.paths import MODELS_DIR
from server.personal.activation import load_active_models
from server.personal.switch import ClassifierSwitch
from server.reports.prerender import ChartPrerender
from server.robot.backends.base import ReachedOverNaoqi, SensesTouch
from server.robot.backends.registry import make_robot
from server.robot.guard_link import StopGuard
from server.robot.worker import RobotWorker
from server.safety.heading import HEADING_FILE, Heading
from server.safety.stop import LATCH_FILE, LoopWatchdog, StopLatch
from server.snapshot import Snapshot
from server.store import Store, open_store
from server.store.history import any_resumable
from server.vision.cameras.browser.source import BrowserCamera
from server.vision.estimation.estimators import load_estimator
from server.vision.observation import PoseObservation
from server.vision.pipeline import PosePipeline, open_pipeline
from server.vision.recognition.classifier import PoseClassifier, load_classifier
from server.vision.recognition.recogniser import Recogniser

logger = logging.getLogger(__name__)

# How long start-up waits for the camera's first frame, so a session started at once does
# not begin paused "camera lost"; a camera still missing then is reported as lost.
CAMERA_WAIT_S = 3.0
# How often the idle robot worker checks the connection: a lost robot must pause the
# session within 1 s.
ROBOT_POLL_S = 0.25


@dataclass
class Services:
    """Everything the routes use. Built by :func:`open_services`, never at import time.

    Attributes:
        settings: the server's settings.
        library: rhymes and poses that loaded, and the errors of those refused.
        hub: the pages' WebSockets.
        robot: the worker making every robot call.
        trials: trial records.
        manager: the sessions.
        pipeline: camera and recogniser thread.
        store: the database (sessions, trials), when the server opened one.
        accounts: therapist accounts and credentials (in the store).
        throttle: failed logins per username and address.
        pairing_token: what the robot's tablet presents (in its page's address, then a cookie).
        browser_camera_push: hands a page's JPEG frame to the camera, in ``browser`` mode.
        classifiers: switches the pipeline to the playing child's own classifier.
        gaze: points the robot's head at the child, the tablet or ahead.
        stop_passes: who may press the emergency stop, decided without the database.
    """

    settings: Settings
    library: RhymeLibrary
    hub: Hub
    robot: RobotWorker
    trials: TrialStore
    manager: SessionManager
    pipeline: PosePipeline | None = None
    store: Store | None = None
    browser_camera_push: Callable[[bytes], None] | None = None
    classifiers: ClassifierSwitch | None = None
    gaze: GazeDirector | None = None
    accounts: AccountStore | None = None
    throttle: Throttle = field(default_factory=LoginThrottle)
    login_gate: LoginGate = field(default_factory=LoginGate)
    pairing_token: str = ""
    stop_passes: StopPasses = field(default_factory=lambda: StopPasses(secrets.token_bytes(32)))
    _tasks: set[asyncio.Task[Any]] = field(default_factory=set, repr=False)

    def robot_connected(self) -> bool:
        """The robot answers."""
        return self.robot.is_connected

    def camera_connected(self) -> bool:
        """The camera gives frames."""
        return self.pipeline is not None and self.pipeline.connected

    def observe(self, obs: PoseObservation) -> None:
        """One camera observation: to the sessions, and to the head's gaze."""
        self.manager.observe(obs)
        if self.gaze is not None:
            self.gaze.observe(obs)

    def state(self) -> dict[str, Any]:
        """The "state" a page gets on connect: the current session's, or the idle server's."""
        return self.manager.snapshot().payload()

    async def quiesce(self) -> None:
        """Shutdown's first step, while the server still answers (the emergency stop's route
        above all): every session ends and the robot's motion is cut, then the robot is put
        at rest and let go. A stop pressed meanwhile latches and halts it where it is."""
        logger.info("shutting down: ending the sessions and putting the robot at rest")
        if self.store is not None:
            # First, as the shutdown's teardown does: a session the server stops mid-play is
            # interrupted (resumable), not ended.
            await self.manager.writer.call(self.store.session_log.stop_following)
        await self.manager.end_sessions()
        await asyncio.to_thread(self.robot.stop)

    def spawn(self, work: Coroutine[Any, Any, Any]) -> None:
        """Run ``work`` as a task the services keep until it is done (call on the loop)."""
        task = asyncio.get_running_loop().create_task(work)
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)


async def open_services(settings: Settings, stack: AsyncExitStack) -> Services:
    """Build every service; each registers its own teardown on ``stack``.

    Args:
        settings: the server's settings.
        stack: closed by the lifespan at shutdown, in reverse order of registration.

    Returns:
        The services, ready.

    Raises:
        ValueError: a bad camera spec; BackendUnavailable: a robot this version cannot drive.
    """
    loop = asyncio.get_running_loop()
    # A data folder used for the first time: the robot stands where it was set down.
    first_use = not settings.data_dir.is_dir() or not any(settings.data_dir.iterdir())
    # A rhyme asking for a pose this classifier cannot tell is refused (it would score
    # `no_response` for ever), so the classifier is read before the rhymes.
    shipped = load_classifier(_classifier_ref(settings))
    known = Recognisable(Recogniser(shipped).pose_ids, settings.classifier)
    library = load_library(settings.rhymes_dir, known)
    for error in library.errors:
        logger.warning("refused: %s", error)

    hub = Hub(queue_size=settings.ws_queue_size, speech=settings.robot.pages_speak)
    stack.push_async_callback(hub.close)

    # Migrations block: start-up, fine on a thread. The engine outlives the sessions' end.
    name = settings.server_name or f"{socket.gethostname()}:{settings.port}"
    store = await asyncio.to_thread(open_store, settings.store_url(), server_name=name)
    stack.callback(store.close)
    # Other servers on this database must not take this one for dead (its own thread).
    store.start_heartbeat()
    # Before the robot: it shows the tablet page with the pairing token as soon as it connects.
    accounts = await asyncio.to_thread(open_accounts, settings, store.sessions)

    backend = make_robot(
        settings.robot, hub.publish, server_port=settings.port, tablet_token=accounts.pairing
    )
    # The stop's latch is read before the robot is reached: a restart stays stopped.
    latch = StopLatch(settings.data_dir / LATCH_FILE)
    # How far it stands turned, kept too (and shared with other servers on this folder).
    heading = Heading(settings.data_dir / HEADING_FILE, first_use=first_use)
    robot = RobotWorker(backend, latch=latch, heading=heading, poll_s=ROBOT_POLL_S)
    robot.start(loop)
    stack.callback(robot.stop)

    followers: list[Callable[[Snapshot], None]] = []
    manager = SessionManager(
        library,
        robot,
        store.trials,
        hub.publish,
        on_state=lambda state: _tell(followers, state),
        journal=store.session_log,
    )
    stack.push_async_callback(manager.close)
    # Runs first at shutdown: a session the server stops mid-play is interrupted, not ended.
    # On the writer, after the state changes queued before it (it reads the last of them).
    stack.push_async_callback(manager.writer.call, store.session_log.stop_following)

    services = Services(
        settings,
        library,
        hub,
        robot,
        store.trials,
        manager,
        store=store,
        accounts=accounts.store,
        throttle=accounts.throttle,
        pairing_token=accounts.pairing,
        stop_passes=StopPasses(await asyncio.to_thread(load_key, settings.data_dir / KEY_FILE)),
    )
    stack.callback(services.login_gate.close)
    # The credentials that may act now may also stop the robot, database or not.
    digests = await asyncio.to_thread(accounts.store.credential_digests)
    services.stop_passes.remember_digests(digests)
    view = camera_view(settings.camera.kind, settings.camera_hfov_deg)
    services.gaze = GazeDirector(robot, HeadFollower(view), enabled=settings.head_follow)
    followers.append(services.gaze.follow_state)
    followers.append(_chart_prerender(services, store, stack).follow_state)
    # A robot with head sensors (Pepper) pauses the session when its head is touched.
    if isinstance(backend, SensesTouch):
        backend.add_touch_listener(
            lambda sensor: loop.call_soon_threadsafe(manager.pause_on_touch, sensor)
        )
    _open_camera(services, shipped, stack, followers, loop)
    if services.classifiers is not None:  # the children's active models, read once
        await asyncio.to_thread(load_active_models, services.classifiers, store)
    if services.browser_camera_push is None:  # a browser camera waits for a page to open
        await _first_frame(services, CAMERA_WAIT_S)
    demo = Demo(
        manager,
        lambda rhyme_id: SessionSettings(
            child_name=settings.demo_child_name,
            rhyme_id=rhyme_id,
            response_window_s=settings.response_window_s,
            hold_s=settings.hold_s,
            confidence_threshold=settings.confidence_threshold,
        ),
        enabled=settings.demo and settings.simulated_child(),
        resumable=lambda: any_resumable(store.sessions),
    )
    hub.bind(loop, services.state, demo.on_page_connected)
    if settings.loop_watchdog_s > 0:  # last: start-up's own work on the loop is not a freeze
        watchdog = LoopWatchdog(
            loop,
            lambda silence: _watchdog_stop(robot, silence),
            limit_s=settings.loop_watchdog_s,
            on_back=manager.after_watchdog_stop,
            armed=lambda: robot.may_be_moving,
        )
        watchdog.start()
        stack.callback(watchdog.stop)
    if settings.loop_watchdog_s > 0 and settings.robot.guarded:
        # The same watch from a process of its own, with its own line to the robot: a
        # server frozen, suspended or killed still gets the robot stopped.
        guard = StopGuard(
            robot,
            settings.data_dir / LATCH_FILE,
            limit_s=settings.loop_watchdog_s,
            on_stopped=lambda: manager.after_watchdog_stop(settings.loop_watchdog_s),
        )
        guard.start(loop)
        stack.callback(guard.close)
    return services


def _watchdog_stop(robot: RobotWorker, silence: float) -> None:
    """The watchdog's stop (on its thread): latch and halt, unless already stopped."""
    if not robot.stop_latched:
        robot.stop_now(
            f"the server did not answer for {silence:.1f} s: its watchdog stopped the robot"
        )


def _chart_prerender(services: Services, store: Store, stack: AsyncExitStack) -> ChartPrerender:
    """Draws a child's report charts when their session ends (server/reports/prerender.py)."""
    language = services.settings.interface_language
    labels = {pose_id: spec.label(language) for pose_id, spec in services.library.poses.items()}
    manager = services.manager

    def child_of(session_id: str) -> int | None:
        try:
            return manager.get(session_id).settings.child_id
        except KeyError:
            return None

    prerender = ChartPrerender(
        store.sessions,
        labels,
        language,
        child_of=child_of,
        after_writes=manager.writer.post,
    )
    stack.callback(prerender.close)
    return prerender


def _tell(followers: list[Callable[[Snapshot], None]], state: Snapshot) -> None:
    for follow in followers:
        follow(state)


def _open_camera(
    services: Services,
    shipped: PoseClassifier,
    stack: AsyncExitStack,
    followers: list[Callable[[Snapshot], None]],
    loop: asyncio.AbstractEventLoop,
) -> None:
    """Start the camera pipeline on its thread and plug it into the sessions."""
    settings, manager = services.settings, services.manager
    backend = services.robot.robot
    recogniser = Recogniser(shipped)
    pipeline = open_pipeline(
        settings.camera,
        recogniser=recogniser,
        on_observation=services.observe,
        loop=loop,
        load_estimator=lambda: load_estimator(settings.estimator),
        on_connection=manager.set_camera_connected,
        # Who the child is (chosen, picked, lost, re-acquired): the dashboard's alerts.
        on_alert=lambda kind, message, values: services.hub.publish(
            "alert", alert_payload(kind, message, values)
        ),
        allow_images=settings.allow_images,
        # The robot's camera (``naoqi``) is the driven robot's: handed over, not looked up.
        robot_target=backend.target if isinstance(backend, ReachedOverNaoqi) else None,
        robot_camera=settings.naoqi_camera,
    )
    # No frame yet: a session waits (paused) until the first one rather than play blind.
    manager.set_camera_connected(False)
    followers.append(pipeline.follow_state)
    # A response window opening clears the movement windows (rolling hands).
    followers.append(recogniser.follow_state)
    services.classifiers = ClassifierSwitch(
        shipped, settings.classifier, pipeline.set_classifier, lambda sid: _child_of(manager, sid)
    )
    followers.append(services.classifiers.follow_state)
    pipeline.start()
    stack.callback(pipeline.stop)
    services.pipeline = pipeline
    if isinstance(pipeline.source, BrowserCamera):
        services.browser_camera_push = pipeline.push_jpeg


def _child_of(manager: SessionManager, session_id: str) -> int | None:
    try:
        return manager.get(session_id).settings.child_id
    except KeyError:
        return None


async def _first_frame(services: Services, timeout_s: float) -> None:
    loop = asyncio.get_running_loop()
    end = loop.time() + timeout_s
    # The pipeline reports "connected" from its own thread: polling is the simple way here.
    while not services.camera_connected() and loop.time() < end:  # noqa: ASYNC110
        await asyncio.sleep(0.02)
    await asyncio.sleep(0)  # let the pipeline's "connected" hand-over run first
    if not services.camera_connected():
        logger.warning(
            "no frame from camera %s yet: sessions wait for it", services.settings.camera.spec
        )


def _classifier_ref(settings: Settings) -> str | Path:
    """A classifier name resolves in the settings' models folder when that is not the default."""
    name = settings.classifier
    if "/" in name or name.endswith(".json") or settings.models_dir == MODELS_DIR:
        return name
    return settings.models_dir / "classifiers" / f"{name}.json"
