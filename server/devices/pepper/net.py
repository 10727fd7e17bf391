"""Addresses for a Pepper on the LAN: its NAOqi URL, and the server as its tablet reaches it.

No ``qi`` here: these are plain checks and socket look-ups, usable (and testable) without the
optional extra. The robot backend's :class:`NaoqiTarget` is also what the services hand the
robot's camera (``--camera naoqi``): it reaches the same robot without a second set of flags.
"""

from __future__ import annotations

import logging
import socket
from dataclasses import dataclass
from urllib.parse import urlsplit

logger = logging.getLogger(__name__)

NAOQI_25_PORT = 9559
NAOQI_29_PORT = 9503


@dataclass(frozen=True)
class NaoqiTarget:
    """How to reach one robot's NAOqi.

    Attributes:
        url: ``tcp://IP:9559`` (NAOqi 2.5) or ``tcps://IP:9503`` (NAOqi 2.9).
        user: NAOqi 2.9 login (None on 2.5).
        password: NAOqi 2.9 password (never logged).
    """

    url: str
    user: str | None = None
    password: str | None = None

    @property
    def host(self) -> str:
        """The robot's address."""
        return urlsplit(self.url).hostname or ""

    def __repr__(self) -> str:
        return f"NaoqiTarget(url={self.url!r}, user={self.user!r})"


def check_naoqi_url(url: str) -> str:
    """Validate a NAOqi URL and add the usual port when it has none.

    Args:
        url: e.g. ``tcp://192.168.1.10:9559``, ``tcps://192.168.1.10`` or a bare ``192.168.1.10``.

    Returns:
        The URL with scheme and port.

    Raises:
        ValueError: with a sentence saying what a NAOqi URL looks like.
    """
    text = url.strip()
    if "://" not in text:
        text = f"tcp://{text}"
    parts = urlsplit(text)
    try:
        port = parts.port
    except ValueError:
        port = -1
    if parts.scheme not in ("tcp", "tcps") or not parts.hostname or port == -1:
        raise ValueError(
            f"robot URL {url!r} is not a NAOqi address: use tcp://IP:9559 (NAOqi 2.5) "
            "or tcps://IP:9503 with a user and password (NAOqi 2.9)"
        )
    if port is None:
        port = NAOQI_29_PORT if parts.scheme == "tcps" else NAOQI_25_PORT
    host = f"[{parts.hostname}]" if ":" in parts.hostname else parts.hostname
    return f"{parts.scheme}://{host}:{port}"


def local_address_toward(host: str) -> str:
    """This machine's address on the network that leads to ``host`` (loopback if unknown).

    A UDP socket "connected" to the robot picks the outgoing interface without sending a
    packet; its own address is the one the robot (and its tablet, on the same Wi-Fi) can reach.
    """
    try:
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        with socket.socket(family, socket.SOCK_DGRAM) as probe:
            probe.connect((host, NAOQI_25_PORT))
            address = str(probe.getsockname()[0])
    except OSError as exc:
        logger.warning("cannot tell this machine's address toward %s: %s", host, exc)
        return "127.0.0.1"
    return address


def tablet_base_url(configured: str | None, robot_host: str, server_port: int) -> str:
    """The server's address as the robot's tablet reaches it (no trailing slash).

    Args:
        configured: the setting, when the clinic gave one (always wins).
        robot_host: the robot's address, to guess the laptop's LAN address from.
        server_port: the port the server listens on.
    """
    if configured:
        return configured.rstrip("/")
    address = local_address_toward(robot_host)
    if ":" in address:
        address = f"[{address}]"
    return f"http://{address}:{server_port}"
