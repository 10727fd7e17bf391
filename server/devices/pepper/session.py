"""The ``qi`` plumbing the NAOqi backend and the robot camera share.

``qi`` is imported here (and in :mod:`server.robot.backends.naoqi.robot`) only, and only when a NAOqi
backend is chosen. Three traps are handled once (../shared/notes/naoqi.md): qi logs to
stdout (silenced before the first session), a session left open at exit can abort the
interpreter (every session opened here is closed by an ``atexit`` hook), and a blocking call
to a robot that silently left the Wi-Fi would hang (every wait here has a deadline and can be
interrupted).
"""

from __future__ import annotations

import atexit
import logging
import threading
import time
from collections.abc import Callable
from typing import Any

from server.devices.errors import BackendUnavailable, RobotError
from server.devices.pepper.net import NaoqiTarget

logger = logging.getLogger(__name__)

INSTALL_HINT = (
    "The NAOqi backend needs the qi package, which exists for Linux x86_64 with Python 3.11 "
    "or 3.12: install it with pip install 'comptine[naoqi]'."
)
SLICE_S = 0.05  # how often a wait checks its abort flag

_lock = threading.Lock()
_sessions: dict[int, Any] = {}
_ready = False


def import_qi() -> Any:
    """The ``qi`` module, quiet (errors only) and with the exit hook installed.

    Raises:
        server.robot.backends.base.BackendUnavailable: ``qi`` is not installed (how to install it).
    """
    global _ready
    try:
        import qi
    except ImportError as exc:
        raise BackendUnavailable(INSTALL_HINT) from exc
    with _lock:
        if not _ready:
            qi.logging.setLevel(qi.logging.LogLevel.Error)
            # Registered after qi's own hook, so it runs first: sessions close before qi stops.
            atexit.register(close_all_sessions)
            _ready = True
    return qi


class _Authenticator:
    """What libqi asks of a NAOqi 2.9 client: the login sent when the connection opens."""

    def __init__(self, user: str, password: str) -> None:
        self._data = {"user": user, "token": password}

    def initialAuthData(self) -> dict[str, str]:  # noqa: N802  (libqi's name)
        return dict(self._data)


class _AuthenticatorFactory:
    def __init__(self, user: str, password: str) -> None:
        self._user, self._password = user, password

    def newAuthenticator(self) -> _Authenticator:  # noqa: N802  (libqi's name)
        return _Authenticator(self._user, self._password)


def open_session(target: NaoqiTarget, timeout_s: float) -> Any:
    """A ``qi.Session`` connected to the robot.

    Args:
        target: URL (and NAOqi 2.9 login).
        timeout_s: give up after this long (an absent robot would block for minutes).

    Returns:
        The connected session (close it with :func:`close_session`).

    Raises:
        RobotError: the robot cannot be reached or refused the login.
        server.robot.backends.base.BackendUnavailable: ``qi`` is not installed.
    """
    qi = import_qi()
    session = qi.Session()
    if target.password:  # NAOqi 2.9; a 2.5 robot takes no login
        session.setClientAuthenticatorFactory(
            _AuthenticatorFactory(target.user or "nao", target.password)
        )
    with _lock:
        _sessions[id(session)] = session
    try:
        wait_future(session.connect(target.url, _async=True), timeout_s, f"reaching {target.url}")
    except RobotError:
        close_session(session)
        raise
    return session


def close_session(session: Any) -> None:
    """Close a session (never raises)."""
    with _lock:
        _sessions.pop(id(session), None)
    try:
        session.close()
    except Exception as exc:
        logger.debug("closing a qi session: %s", exc)


def close_all_sessions() -> None:
    """Close every session still open (at exit: an open one can abort the interpreter)."""
    with _lock:
        sessions = list(_sessions.values())
    for session in sessions:
        close_session(session)


class CallTimeout(RobotError):
    """The robot did not answer in time (the call was cancelled)."""


def wait_future(
    future: Any, timeout_s: float, what: str, abort: Callable[[], bool] | None = None
) -> Any:
    """The value of a ``qi.Future``, waiting at most ``timeout_s``.

    Args:
        future: from a ``method(..., _async=True)`` call.
        timeout_s: the deadline (the call is cancelled after it).
        what: names the call in the error, e.g. "ALMotion.wakeUp".
        abort: when it returns True meanwhile, stop waiting (the robot was lost or stopped).

    Raises:
        CallTimeout: no answer before the deadline.
        RobotError: the call failed or was interrupted (the message says which).
    """
    deadline = time.monotonic() + timeout_s
    while not future.isFinished():
        left = deadline - time.monotonic()
        if abort is not None and abort():
            future.cancel()
            raise RobotError(f"{what} was interrupted")
        if left <= 0:
            future.cancel()
            raise CallTimeout(f"{what}: the robot did not answer within {timeout_s:.1f} s")
        future.wait(max(1, int(min(left, SLICE_S) * 1000)))
    if future.isCanceled():
        raise RobotError(f"{what} was cancelled")
    if future.hasError():
        raise RobotError(f"{what} failed: {future.error()}")
    return future.value()
