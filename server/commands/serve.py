"""`comptine serve`: the game server (simulated robot and child unless told otherwise)."""

from __future__ import annotations

import argparse
import logging
import sys
from typing import Any

from pydantic import ValidationError

from server.config import Settings

logger = logging.getLogger(__name__)


def settings_from_args(args: argparse.Namespace) -> Settings:
    """Settings from the environment with the command-line flags on top.

    Args:
        args: ``robot``, ``robot_url``, ``camera``, ``host``, ``port``, ``tls_cert``,
            ``tls_key`` (None when not given).

    Raises:
        ValidationError: a flag or a ``COMPTINE_*`` variable has a bad value.
    """
    overrides: dict[str, Any] = {}
    robot: dict[str, Any] = {}
    if getattr(args, "robot", None):
        robot["type"] = args.robot
    if getattr(args, "robot_url", None):
        robot.setdefault("type", "naoqi")  # a URL only means something for a real robot
        robot["url"] = args.robot_url
    if robot:
        overrides["robot"] = robot
    for name in ("camera", "host", "port"):
        value = getattr(args, name, None)
        if value is not None:
            overrides[name] = value
    for flag, name in (("tls_cert", "tls_certfile"), ("tls_key", "tls_keyfile")):
        if getattr(args, flag, None) is not None:
            overrides[name] = getattr(args, flag)
    return Settings(**overrides)


def check(settings: Settings) -> str | None:
    """A sentence saying why these settings cannot start, or None when they can."""
    from server.devices.errors import BackendUnavailable
    from server.events import null_publish
    from server.robot.backends.registry import make_robot

    if settings.camera.kind == "naoqi" and settings.robot.type != "naoqi":
        return "--camera naoqi is the robot's own head camera: it needs --robot naoqi"
    try:
        make_robot(settings.robot, null_publish)  # builds nothing that runs
    except (BackendUnavailable, ValueError) as exc:
        return str(exc)
    return None


def run(args: argparse.Namespace) -> int:
    """Start the server and serve until interrupted.

    Args:
        args: the parsed `serve` flags.

    Returns:
        0 after a clean shutdown, 2 when the settings cannot start a server.
    """
    import uvicorn

    from server import access_log
    from server.api.frames import frame_limit
    from server.main import create_app
    from server.shutdown import QuiescingServer
    from server.slow_clients import guarded_protocol

    try:
        settings = settings_from_args(args)
    except ValidationError as exc:
        for error in exc.errors():
            where = ".".join(str(p) for p in error["loc"])
            reason = str(error["msg"]).removeprefix("Value error, ")  # pydantic's own prefix
            print(f"comptine serve: {where}: {reason}", file=sys.stderr)
        return 2
    problem = check(settings)
    if problem:
        print(f"comptine serve: {problem}", file=sys.stderr)
        return 2
    base = settings.base_url()
    print(f"Comptine: robot {settings.robot.type}, camera {settings.camera.spec}")
    print(f"  therapist dashboard: {base}/dashboard")
    print("  child's tablet:      its pairing address is on the dashboard's account page")
    print(f"  API:                 {base}/docs")
    if settings.demo and settings.simulated_child():
        print("  a demo session with the simulated child is ready when the first page opens")
    sys.stdout.flush()
    tls = settings.tls_certfile is not None
    for handler in logging.getLogger().handlers:  # the app's own lines, beside uvicorn's
        handler.addFilter(access_log.RedactSecrets())
    config = uvicorn.Config(
        create_app(settings),
        host=settings.host,
        port=settings.port,
        log_level="info",
        log_config=access_log.logging_config(),
        # uvicorn believes X-Forwarded-* from 127.0.0.1 by default: only when configured.
        proxy_headers=settings.trusted_proxies is not None,
        forwarded_allow_ips=settings.trusted_proxies,
        ssl_certfile=settings.tls_certfile if tls else None,
        ssl_keyfile=settings.tls_keyfile if tls else None,
        # Slow or endless clients: a deadline on each request head, a cap on connections.
        http=guarded_protocol(settings.request_head_timeout_s),
        limit_concurrency=settings.max_connections,
        # A socket frame larger than the largest message (a camera frame with the browser's
        # camera, else a command) is never read whole, and a page gets few frames ahead of
        # the hub: 4, not 32 (four sockets flooding 2.4 MB frames held 430 MB with
        # uvicorn's defaults).
        ws_max_size=frame_limit(settings.camera.kind) + 1024,
        ws_max_queue=4,
        # No compression on the sockets: a camera frame (a JPEG) does not compress, and a
        # frame that does (2.4 MB of one letter) was a few KB on the wire for 2.4 MB of the
        # server's memory and time each.
        ws_per_message_deflate=False,
    )
    # The first stop signal puts the robot at rest while the stop route still answers.
    server = QuiescingServer(config)
    server.run()
    return 0 if server.started else 3  # 3: it never started (uvicorn's own code for it)
