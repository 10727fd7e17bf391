"""The tablet's pairing address (issue 21 point 8): one a tablet can reach, as a QR code too,
and said to be unreachable when the server listens on loopback only."""

from __future__ import annotations

from pathlib import Path
from urllib.parse import urlsplit

import pytest
from fastapi.testclient import TestClient

from server.auth.pairing_qr import qr_svg
from server.auth.tablet_address import is_loopback, lan_ipv4, tablet_address, usable
from server.robot.backends.naoqi.config import NaoqiRobotConfig
from tests.conftest import fast_settings, open_client, services_of

LAN = "192.168.1.20"


def _pairing(client: TestClient) -> dict[str, object]:
    answer = client.get("/api/auth/pairing")
    assert answer.status_code == 200
    body: dict[str, object] = answer.json()
    return body


def test_a_loopback_server_says_a_tablet_cannot_reach_it(client: TestClient) -> None:
    pairing = _pairing(client)
    token = services_of(client).pairing_token
    assert pairing["tablet_url"] == f"http://127.0.0.1:8000/tablet?pair={token}"
    assert pairing["reachable_from_tablet"] is False and pairing["source"] == "loopback"
    assert "--host 0.0.0.0" in str(pairing["reason"])
    page = client.get("/account").text
    assert 'id="pairing-warning" role="alert">' in page  # shown, not hidden
    assert "--host 0.0.0.0" in page and "TLS" in page


def test_listening_on_every_interface_gives_this_machines_lan_address(tmp_path: Path) -> None:
    address = lan_ipv4()
    if address is None:
        pytest.skip("this machine has no LAN address")
    with open_client(fast_settings(tmp_path, host="0.0.0.0", port=8123)) as client:
        pairing = _pairing(client)
        page = client.get("/account").text
    assert urlsplit(str(pairing["tablet_url"])).netloc == f"{address}:8123"
    assert pairing["reachable_from_tablet"] is True and pairing["source"] == "lan"
    assert pairing["reason"] is None
    assert 'id="pairing-warning" role="alert" hidden>' in page


def test_the_public_base_url_setting_wins(tmp_path: Path) -> None:
    settings = fast_settings(tmp_path, public_base_url="https://comptine.clinic.example/")
    with open_client(settings) as client:
        pairing = _pairing(client)
    assert str(pairing["tablet_url"]).startswith("https://comptine.clinic.example/tablet?pair=")
    assert pairing["reachable_from_tablet"] is True and pairing["source"] == "setting"


def test_the_qr_code_holds_the_current_address_and_is_never_cached(client: TestClient) -> None:
    url = str(_pairing(client)["tablet_url"])
    answer = client.get("/api/auth/pairing/qr.svg")
    assert answer.status_code == 200
    assert answer.headers["content-type"] == "image/svg+xml"
    assert answer.headers["cache-control"] == "no-store"
    assert answer.content.startswith(b"<svg") and b"<title>" in answer.content
    assert url.encode() not in answer.content  # the secret is drawn, not written
    assert answer.content == qr_svg(url, title="The tablet's pairing address")
    # A new pairing: a new code.
    new = str(client.post("/api/auth/pairing").json()["tablet_url"])
    assert new != url
    assert client.get("/api/auth/pairing/qr.svg").content == qr_svg(
        new, title="The tablet's pairing address"
    )


def test_the_qr_code_needs_a_login(anonymous: TestClient) -> None:
    assert anonymous.get("/api/auth/pairing/qr.svg").status_code == 401


def test_the_qr_code_is_a_full_qr_code_readable_by_a_camera() -> None:
    """Decoded back with OpenCV's reader: a standard QR, not a Micro QR a tablet cannot read."""
    import cv2
    import numpy as np
    import segno

    url = "http://192.168.1.20:8000/tablet?pair=" + "k" * 43
    code = segno.make_qr(url, error="m")
    assert not code.is_micro
    # The same symbol qr_svg draws, as pixels (8 px a module, white quiet zone).
    matrix = np.array([list(row) for row in code.matrix], dtype=np.uint8)
    image = np.pad((1 - matrix) * 255, 4, constant_values=255).repeat(8, 0).repeat(8, 1)
    decoded, _, _ = cv2.QRCodeDetector().detectAndDecode(image)
    assert decoded == url


# ----- the address, for each way the server listens ----------------------------------------


@pytest.mark.parametrize("host", ["0.0.0.0", "::"])
def test_a_wildcard_host_uses_the_lan_address(tmp_path: Path, host: str) -> None:
    settings = fast_settings(tmp_path, host=host)
    found = tablet_address(settings, find_lan=lambda _toward: LAN)
    assert (found.base_url, found.reachable, found.source) == (f"http://{LAN}:8000", True, "lan")


def test_a_wildcard_host_with_no_network_says_so(tmp_path: Path) -> None:
    found = tablet_address(fast_settings(tmp_path, host="0.0.0.0"), find_lan=lambda _toward: None)
    assert not found.reachable and found.source == "none"
    assert found.reason is not None and "Wi-Fi" in found.reason


@pytest.mark.parametrize("host", ["127.0.0.1", "localhost", "::1", "127.0.1.1"])
def test_a_loopback_host_is_unreachable(tmp_path: Path, host: str) -> None:
    found = tablet_address(fast_settings(tmp_path, host=host), find_lan=lambda _toward: LAN)
    assert not found.reachable and found.source == "loopback"
    assert found.reason is not None and f"listens on {host} only" in found.reason


def test_a_lan_host_is_used_as_given_with_https_under_tls(tmp_path: Path) -> None:
    cert, key = tmp_path / "c.pem", tmp_path / "k.pem"
    cert.write_text("x")
    key.write_text("x")
    settings = fast_settings(tmp_path, host="10.0.0.7", tls_certfile=cert, tls_keyfile=key)
    found = tablet_address(settings, find_lan=lambda _toward: LAN)
    assert (found.base_url, found.reachable, found.source) == (
        "https://10.0.0.7:8000",
        True,
        "listen",
    )


def test_a_real_robots_network_is_preferred_and_its_tablet_setting_wins(tmp_path: Path) -> None:
    robot = NaoqiRobotConfig(url="tcp://192.168.1.10:9559")
    seen: list[str | None] = []

    def find(toward: str | None) -> str | None:
        seen.append(toward)
        return LAN

    tablet_address(fast_settings(tmp_path, host="0.0.0.0", robot=robot), find_lan=find)
    assert seen == ["192.168.1.10"]
    robot = NaoqiRobotConfig(url="tcp://192.168.1.10:9559", tablet_base_url="http://10.1.1.1:80/")
    found = tablet_address(fast_settings(tmp_path, host="0.0.0.0", robot=robot), find_lan=find)
    assert (found.base_url, found.source) == ("http://10.1.1.1:80", "setting")


def test_a_configured_loopback_address_is_flagged(tmp_path: Path) -> None:
    settings = fast_settings(tmp_path, public_base_url="http://localhost:8000")
    found = tablet_address(settings)
    assert not found.reachable and found.reason is not None


def test_which_addresses_a_tablet_could_reach() -> None:
    assert usable("192.168.1.20") and usable("10.0.0.3")
    for address in ("127.0.0.1", "127.0.1.1", "169.254.3.4", "0.0.0.0", "224.0.0.1", "fe80::1"):
        assert not usable(address), address
    assert is_loopback("localhost") and is_loopback("[::1]") and not is_loopback("comptine.lan")
    found = lan_ipv4()
    assert found is None or usable(found)
