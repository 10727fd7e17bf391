"""The server's address as the child's tablet can reach it, for the pairing link and its QR code.

The settings' :meth:`~server.config.Settings.base_url` turns a wildcard host (``0.0.0.0``)
into ``127.0.0.1``: right for the laptop's own browser, wrong for a tablet, where 127.0.0.1
is the tablet itself. Here a wildcard host becomes one of this machine's LAN addresses, and a
loopback-only server is said to be unreachable, with what to do about it.

Nothing is sent on the network: a UDP socket "connected" to an address only asks the kernel
which interface would lead there (no packet leaves), and the host name is resolved from the
machine's own tables.
"""

from __future__ import annotations

import ipaddress
import logging
import socket
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Literal
from urllib.parse import urlsplit

from server.config import Settings
from server.i18n.catalogue import N_

logger = logging.getLogger(__name__)

WILDCARD_HOSTS = ("0.0.0.0", "::", "")
# Private addresses to "connect" a UDP probe to: the kernel picks the interface of the
# route to each (the default route when nothing more specific exists). None is contacted.
PROBE_TARGETS = ("10.254.254.254", "192.168.254.254", "172.31.254.254")
PROBE_PORT = 9  # discard: never used, a UDP connect sends nothing

Source = Literal["setting", "lan", "listen", "loopback", "none"]


@dataclass(frozen=True)
class TabletAddress:
    """Where a tablet should open the server, and whether it can.

    Attributes:
        base_url: scheme, host and port, no trailing slash.
        reachable: whether a device on the network can reach ``base_url``.
        source: ``setting`` (COMPTINE_PUBLIC_BASE_URL or the robot's tablet URL), ``lan``
            (a LAN address of this machine, the server listening on every interface),
            ``listen`` (the address the server listens on), ``loopback`` (it listens on
            loopback only) or ``none`` (every interface, but no LAN address found).
        reason: why a tablet cannot reach it, and what to do (None when it can), filled in.
        words: the same sentence as written (English, marked for the catalogue) and its
            values, for a page to translate.
    """

    base_url: str
    reachable: bool
    source: Source
    words: tuple[str, dict[str, str]] | None = None

    @property
    def reason(self) -> str | None:
        """Why a tablet cannot reach the address, in English (None when it can)."""
        if self.words is None:
            return None
        text, values = self.words
        return text.format(**values) if values else text


def tablet_address(
    settings: Settings, *, find_lan: Callable[[str | None], str | None] | None = None
) -> TabletAddress:
    """The address to give the tablet for these settings.

    Args:
        settings: the server's settings (host, port, TLS, the address settings).
        find_lan: finds a LAN IPv4 of this machine, given the robot's address to prefer the
            network that leads to it (None); :func:`lan_ipv4` when not given.
    """
    configured = getattr(settings.robot, "tablet_base_url", None) or settings.public_base_url
    if configured:
        return _configured(configured.rstrip("/"))
    scheme = "https" if settings.tls_certfile is not None else "http"
    host = settings.host.strip()
    if host in WILDCARD_HOSTS:
        address = (find_lan or lan_ipv4)(_robot_host(settings))
        if address is None:
            return TabletAddress(
                settings.base_url(),
                reachable=False,
                source="none",
                words=(
                    N_(
                        "The server listens on every network, but this computer has no network "
                        "address a tablet could reach: connect it to the robot's Wi-Fi, then "
                        "reload this page."
                    ),
                    {},
                ),
            )
        return TabletAddress(_url(scheme, address, settings.port), reachable=True, source="lan")
    if is_loopback(host):
        return TabletAddress(
            settings.base_url(),
            reachable=False,
            source="loopback",
            words=(
                N_(
                    "The server listens on {host} only, which a tablet cannot reach (on the "
                    "tablet that address is the tablet itself): restart it with "
                    "‘comptine serve --host 0.0.0.0’, or set COMPTINE_PUBLIC_BASE_URL to the "
                    "address a proxy serves it at."
                ),
                {"host": host},
            ),
        )
    return TabletAddress(_url(scheme, host, settings.port), reachable=True, source="listen")


def _configured(url: str) -> TabletAddress:
    """A configured address is used as given; one naming loopback is flagged, not fixed."""
    if is_loopback(urlsplit(url).hostname or ""):
        return TabletAddress(
            url,
            reachable=False,
            source="setting",
            words=(
                N_(
                    "The configured address (COMPTINE_PUBLIC_BASE_URL or "
                    "COMPTINE_ROBOT__TABLET_BASE_URL) is a loopback address, which a tablet "
                    "cannot reach: set it to this computer's address on the robot's network."
                ),
                {},
            ),
        )
    return TabletAddress(url, reachable=True, source="setting")


def _url(scheme: str, host: str, port: int) -> str:
    return f"{scheme}://[{host}]:{port}" if ":" in host else f"{scheme}://{host}:{port}"


def _robot_host(settings: Settings) -> str | None:
    """A real robot's address: the tablet is on its network, so prefer the route to it."""
    url = getattr(settings.robot, "url", None)
    if settings.robot.type != "naoqi" or not url:
        return None
    host = urlsplit(url).hostname
    return None if host is None or is_loopback(host) else host


def is_loopback(host: str) -> bool:
    """Whether ``host`` (a name or an address) means this machine only."""
    if host.lower() in ("localhost", "localhost.localdomain") or host.endswith(".localhost"):
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def usable(address: str) -> bool:
    """Whether another device on the LAN could reach this IPv4: not loopback, link-local
    (169.254.x.x, what an interface gives itself without a network), unspecified or
    multicast."""
    try:
        ip = ipaddress.IPv4Address(address)
    except ValueError:
        return False
    return not (ip.is_loopback or ip.is_link_local or ip.is_unspecified or ip.is_multicast)


def lan_ipv4(toward: str | None = None) -> str | None:
    """A LAN IPv4 of this machine, or None when it has none.

    Args:
        toward: an address to prefer the route to (the robot's), tried first.
    """
    targets = ([toward] if toward and ":" not in toward else []) + list(PROBE_TARGETS)
    for found in (*_probed(targets), *_resolved()):
        if usable(found):
            return found
    logger.info("no LAN address found for the tablet's pairing link")
    return None


def _probed(targets: Iterable[str]) -> list[str]:
    """This machine's source address toward each target (no packet is sent)."""
    found: list[str] = []
    for target in targets:
        try:
            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
                probe.connect((target, PROBE_PORT))
                found.append(str(probe.getsockname()[0]))
        except OSError:  # no route there (an offline machine): try the next
            continue
    return found


def _resolved() -> list[str]:
    """The IPv4 addresses this machine's name resolves to (often 127.0.1.1 only, on Debian)."""
    try:
        infos = socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET)
    except OSError:
        return []
    return [str(info[4][0]) for info in infos]
