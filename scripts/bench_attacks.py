"""The emergency stop while the server is attacked from loopback (issue 19).

Starts ``comptine serve`` on a temporary data folder (simulated robot and child, loopback
only), then for each attack presses the stop ``--tries`` times with an API token
(``POST /api/robot/emergency-stop``, released after each) while the attack runs, and prints
the stop's answer time p50 / p95 / max in milliseconds, and the server's memory (resident
set) before and at its highest during the attack. Attacks:

- ``frames``: four paired tablet sockets sending, in turn, 32 KB frames of escaped quotes
  (once a 7 s freeze of the loop) and camera frames at the size limit;
- ``bodies``: two clients sending 50 MB bodies to a JSON route without a credential, one
  announced by its length, one chunked;
- ``slowloris``: ``--slow`` connections each trickling a header line a second (more than the
  connection cap: the server sheds them at the head's deadline);
- ``logins``: eight clients sending wrong passwords as fast as they can, from 40 addresses
  (X-Forwarded-For, the server told to trust loopback as its proxy).

    .venv/bin/python scripts/bench_attacks.py [--tries 30] [--slow 600]
        [--only frames,bodies,slowloris,logins]
"""

from __future__ import annotations

import argparse
import contextlib
import multiprocessing
import os
import random
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

import httpx
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

ATTACKS = ("frames", "bodies", "slowloris", "logins")
PASSWORD = "a long password for the attack bench"
MB = 1024 * 1024
FRAMES_SENT: tuple[str, ...] = ()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@contextlib.contextmanager
def server(folder: Path, camera: str) -> Iterator[tuple[subprocess.Popen[bytes], str]]:
    """`comptine serve --camera CAMERA` on loopback; its process and URL."""
    port = free_port()
    env = {
        **os.environ,
        "COMPTINE_DATA_DIR": str(folder / "var"),
        "COMPTINE_ADMIN_PASSWORD": PASSWORD,
        "COMPTINE_DEMO": "false",
        "COMPTINE_TRUSTED_PROXIES": "127.0.0.1",
    }
    comptine = Path(sys.executable).parent / "comptine"
    log = (folder / "server.log").open("wb")
    proc = subprocess.Popen(
        [str(comptine), "serve", "--port", str(port), "--camera", camera],
        env=env,
        stdout=log,
        stderr=log,
    )
    url = f"http://127.0.0.1:{port}"
    try:
        for _ in range(180):
            with contextlib.suppress(httpx.HTTPError):
                if httpx.get(f"{url}/api/health", timeout=1).status_code == 200:
                    break
            time.sleep(0.25)
        else:
            raise RuntimeError(f"the server did not start: see {folder / 'server.log'}")
        yield proc, url
    finally:
        proc.terminate()
        proc.wait(30)
        log.close()


def rss_mb(proc: subprocess.Popen[bytes]) -> float:
    for line in Path(f"/proc/{proc.pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return 0.0


def credentials(url: str) -> tuple[str, str]:
    """An API token and the tablet's pairing token, made through the login."""
    with httpx.Client(base_url=url, headers={"Origin": url}, timeout=10) as web:
        web.post("/login", data={"username": "admin", "password": PASSWORD, "next": "/"})
        token = web.post("/api/auth/tokens", json={"name": "attack bench"}).json()["token"]
        tablet = web.get("/api/auth/pairing").json()["tablet_url"]
    return token, parse_qs(urlsplit(tablet).query)["pair"][0]


# ----- the attacks: each runs until ``stop`` is set -----


def frames(url: str, pair: str, stop: threading.Event) -> None:
    quotes = '{"topic":"hello","payload":{"x":"' + '\\"' * 16_000
    camera = '{"topic":"camera_frame","payload":{"jpeg":"' + "A" * (2_400_000) + '"}}'
    ws_url = url.replace("http://", "ws://") + f"/ws/tablet?pair={pair}"
    while not stop.is_set():  # dropped by the server (a slow page): in again
        with (
            contextlib.suppress(OSError, EOFError, ConnectionClosed),
            connect(ws_url, max_size=None) as ws,
        ):
            while not stop.is_set():
                for text in FRAMES_SENT or (quotes, camera):
                    ws.send(text)
                    with contextlib.suppress(TimeoutError):
                        while True:
                            ws.recv(timeout=0.01)


def raw(url: str) -> socket.socket:
    host, port = urlsplit(url).hostname or "", urlsplit(url).port or 80
    return socket.create_connection((host, port), timeout=10)


def bodies(url: str, chunked: bool, stop: threading.Event) -> None:
    head = "POST /api/sessions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
    head += (
        "Transfer-Encoding: chunked\r\n\r\n" if chunked else f"Content-Length: {50 * MB}\r\n\r\n"
    )
    block = b"x" * MB
    piece = f"{len(block):x}\r\n".encode() + block + b"\r\n" if chunked else block
    while not stop.is_set():
        with contextlib.suppress(OSError), raw(url) as conn:
            conn.sendall(head.encode())
            for _ in range(50):
                conn.sendall(piece)


def slowloris(url: str, count: int, stop: threading.Event) -> None:
    conns: list[socket.socket] = []
    while not stop.is_set():
        while len(conns) < count and not stop.is_set():
            with contextlib.suppress(OSError):
                conn = raw(url)
                conn.sendall(b"GET /api/health HTTP/1.1\r\nHost: x\r\n")
                conn.setblocking(False)
                conns.append(conn)
        alive = []
        for conn in conns:
            try:
                conn.send(b"X-Slow: 1\r\n")
                alive.append(conn)
            except OSError:
                conn.close()
        conns = alive
        stop.wait(1.0)
    for conn in conns:
        conn.close()


def logins(url: str, stop: threading.Event) -> None:
    with httpx.Client(base_url=url, headers={"Origin": url}, timeout=30) as web:
        while not stop.is_set():
            address = f"198.51.100.{random.randrange(1, 41)}"
            with contextlib.suppress(httpx.HTTPError):
                web.post(
                    "/login",
                    data={"username": "admin", "password": "a wrong guess", "next": "/"},
                    headers={"X-Forwarded-For": address},
                )


def workers(
    attack: str, url: str, pair: str, slow: int, stop: threading.Event
) -> list[Callable[[], None]]:
    if attack == "frames":
        return [lambda: frames(url, pair, stop) for _ in range(4)]
    if attack == "bodies":
        return [lambda: bodies(url, False, stop), lambda: bodies(url, True, stop)]
    if attack == "slowloris":
        return [lambda: slowloris(url, slow, stop)]
    return [lambda: logins(url, stop) for _ in range(8)]


# ----- the stop, pressed during each attack -----


def press(url: str, token: str, tries: int) -> list[float]:
    """The stop's answer times (ms), released between presses."""
    times = []
    with httpx.Client(
        base_url=url, headers={"Authorization": f"Bearer {token}"}, timeout=60
    ) as api:
        for _ in range(tries):
            t0 = time.perf_counter()
            answer = api.post("/api/robot/emergency-stop")
            times.append(1000 * (time.perf_counter() - t0))
            if answer.status_code != 200:
                print(f"  the stop answered {answer.status_code}: {answer.text[:120]}")
            # The release names the stop it releases (its answer says which).
            stop_id = answer.json().get("stop_id") if answer.status_code == 200 else None
            api.post("/api/robot/release", json={"stop_id": stop_id})
            time.sleep(0.3)
    return times


def run(
    attack: str,
    proc: subprocess.Popen[bytes],
    url: str,
    token: str,
    pair: str,
    args: argparse.Namespace,
) -> None:
    # The attackers run in processes of their own: as threads they shared this process's
    # interpreter lock with the stop's timing, and their own work on 2.4 MB frames counted
    # as the server's answer time.
    forks = multiprocessing.get_context("fork")
    stop = forks.Event()
    attackers = [
        forks.Process(target=w, daemon=True)
        for w in workers(attack, url, pair, args.slow, stop)  # type: ignore[arg-type]
    ]
    before = peak = rss_mb(proc)
    for attacker in attackers:
        attacker.start()
    sampling = threading.Event()

    def sample() -> None:
        nonlocal peak
        while not sampling.is_set():
            peak = max(peak, rss_mb(proc))
            sampling.wait(0.2)

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    time.sleep(2.0)  # the attack under way
    times = press(url, token, args.tries)
    stop.set()
    sampling.set()
    for attacker in attackers:
        attacker.join(20)
        if attacker.is_alive():
            attacker.terminate()
    sampler.join(2)
    ordered = sorted(times)
    p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
    print(
        f"{attack:10} {statistics.median(times):8.1f} {p95:8.1f} {max(times):8.1f}"
        f"   {before:6.0f} -> {peak:6.0f} MB (+{peak - before:.0f})"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tries", type=int, default=30, help="stop presses per attack (30)")
    parser.add_argument("--slow", type=int, default=600, help="slowloris connections (600)")
    parser.add_argument("--only", default=",".join(ATTACKS), help="attacks to run, comma-separated")
    parser.add_argument(
        "--camera",
        default="sim-child",
        help="the server's camera (browser: camera-sized socket frames are read, paced)",
    )
    args = parser.parse_args()
    chosen = [a for a in args.only.split(",") if a in ATTACKS]
    with tempfile.TemporaryDirectory() as tmp, server(Path(tmp), args.camera) as (proc, url):
        token, pair = credentials(url)
        print(
            f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}, camera {args.camera}; "
            "stop answer time, ms"
        )
        print(f"{'attack':10} {'p50':>8} {'p95':>8} {'max':>8}   server memory")
        for attack in chosen:
            run(attack, proc, url, token, pair, args)


if __name__ == "__main__":
    main()
