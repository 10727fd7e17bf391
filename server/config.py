"""Server settings: pydantic-settings read from ``COMPTINE_*`` environment variables.

Nested fields use ``__``: ``COMPTINE_ROBOT__TYPE=naoqi COMPTINE_ROBOT__URL=tcp://...``. The robot
backend is a discriminated union on ``type`` (one config class per backend, beside its code:
server/robot/backends/registry.py), the camera one on ``kind`` (server/vision/cameras/
registry.py) whose shorthand, a spec string, is parsed as the settings are read.
Nothing here is built at import time: :func:`get_settings` reads the environment on first use.
"""

from __future__ import annotations

import logging
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BeforeValidator, Field, SecretStr, model_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

from server.devices.pepper.head_camera import HeadCameraFormat
from server.paths import MODELS_DIR, REPO_ROOT, RHYMES_DIR
from server.robot.backends.registry import RobotConfig
from server.robot.backends.sim.config import SimRobotConfig
from server.vision.cameras.registry import SPEC_HELP, CameraConfig, camera_from_setting
from server.vision.cameras.sim_child.config import SimChildCameraConfig
from server.vision.estimation.estimator import (
    BlazePoseConfig,
    EstimatorConfig,
    estimator_from_setting,
)

logger = logging.getLogger(__name__)


class Settings(BaseSettings):
    """Everything the server reads at start; each field documents itself."""

    model_config = SettingsConfigDict(
        env_prefix="COMPTINE_", env_nested_delimiter="__", extra="ignore"
    )

    host: str = Field(
        default="127.0.0.1",
        title="Host",
        description="Address to listen on; 0.0.0.0 lets a robot's tablet on the LAN connect.",
    )
    port: int = Field(default=8000, ge=0, le=65535, title="Port", description="Port to listen on.")
    data_dir: Path = Field(
        default=REPO_ROOT / "var",
        title="Data directory",
        description="Where the server keeps what it records (kept out of git).",
    )
    database_url: SecretStr | None = Field(
        default=None,
        title="Database URL",
        description="Where sessions and trials are stored: any SQLAlchemy URL, e.g. "
        "postgresql+psycopg://user:password@host/comptine (never logged); the SQLite file "
        "<data directory>/comptine.db when unset.",
    )
    rhymes_dir: Path = Field(
        default=RHYMES_DIR,
        title="Rhymes directory",
        description="One folder per rhyme (rhyme.yaml, pictures, audio) plus poses.yaml.",
    )
    models_dir: Path = Field(
        default=MODELS_DIR,
        title="Models directory",
        description="Pose estimator ONNX files and trained classifiers.",
    )
    robot: RobotConfig = Field(
        default_factory=SimRobotConfig,
        title="Robot",
        description="Which robot plays: the simulated one (sim) or a Pepper (naoqi).",
    )
    # A spec string is the camera's shorthand (COMPTINE_CAMERA=webcam:0, --camera): parsed
    # here, once, not decoded as JSON first; COMPTINE_CAMERA__KIND=... gives the fields.
    camera: Annotated[CameraConfig, NoDecode, BeforeValidator(camera_from_setting)] = Field(
        default_factory=SimChildCameraConfig,
        title="Camera",
        description=f"Camera spec: {SPEC_HELP}.",
    )
    naoqi_camera: HeadCameraFormat = Field(
        default_factory=HeadCameraFormat,
        title="Robot camera",
        description="Resolution, colour space and rate of the naoqi camera, e.g. "
        "COMPTINE_NAOQI_CAMERA__RESOLUTION=vga.",
    )
    head_follow: bool = Field(
        default=True,
        title="Head follows the child",
        description="The robot's head looks at the child while waiting for a response, at "
        "its tablet while demonstrating, straight ahead otherwise (never while paused or "
        "stopped). false (COMPTINE_HEAD_FOLLOW=false) leaves the head at rest.",
    )
    loop_watchdog_s: float = Field(
        default=0.5,
        ge=0.0,
        le=60.0,
        title="Watchdog (s)",
        description="When the server's event loop has not answered for this long (frozen or "
        "flooded), a thread of the robot's side latches the emergency stop by itself. 0 "
        "turns the watchdog off (for debugging only).",
    )
    camera_hfov_deg: float | None = Field(
        default=None,
        gt=0.0,
        lt=180.0,
        title="Camera field of view (deg)",
        description="The camera's horizontal field of view, for aiming the head at the "
        "child: 57.2 (Pepper's head camera) with the naoqi camera, 60 otherwise when unset.",
    )
    # Like the camera: "blazepose" or an ONNX path is the shorthand (COMPTINE_ESTIMATOR),
    # COMPTINE_ESTIMATOR__TYPE=... and the backend's fields the long form.
    estimator: Annotated[EstimatorConfig, NoDecode, BeforeValidator(estimator_from_setting)] = (
        Field(
            default_factory=BlazePoseConfig,
            title="Pose estimator",
            description="Pose estimator: blazepose (the default) or a top-down ONNX model's "
            "path. Unused by sim-child and replay cameras, which give skeletons directly.",
        )
    )
    classifier: str = Field(
        default="mains-en-lair",
        title="Classifier",
        description="Pose classifier name (in the models directory) or path.",
    )
    confidence_threshold: float = Field(
        default=0.5,
        ge=0.0,
        le=1.0,
        title="Confidence threshold",
        description="A pose counts only at or above this recogniser confidence.",
    )
    hold_s: float = Field(
        default=0.5,
        ge=0.0,
        title="Hold time (s)",
        description="How long the target pose must be held to count.",
    )
    response_window_s: float = Field(
        default=8.0,
        gt=0.0,
        title="Response window (s)",
        description="How long the child has to respond after each demonstration.",
    )
    between_lines_s: float | None = Field(
        default=None,
        ge=0.0,
        title="Pause between lines (s)",
        description="Pause between two lines; the engine's default when unset.",
    )
    praise_s: float | None = Field(
        default=None,
        ge=0.0,
        title="Praise on the tablet (s)",
        description="How long the praise stays on the child's tablet at least; the engine's "
        "default when unset.",
    )
    allow_images: bool = Field(
        default=False,
        title="Allow camera images",
        description="Privacy by default: only skeletons leave the camera thread. Set to show "
        "the camera preview under the skeleton on the dashboard.",
    )
    public_base_url: str | None = Field(
        default=None,
        title="Public base URL",
        description="How pages and the robot's tablet reach this server; guessed from host "
        "and port when unset.",
    )
    demo: bool = Field(
        default=True,
        title="Demo session",
        description="With the sim-child camera, prepare a demo session when the first page "
        "connects and no session exists yet: a newcomer presses Start to see the game play.",
    )
    interface_language: Literal["en", "fr"] = Field(
        default="en",
        title="Interface language",
        description="The language of the therapist's pages (every word of them, the reports' "
        "numbers and dates, the names of the poses and the advice; a page's ?lang= overrides "
        "it). Apart from each rhyme's language (what the robot sings and says to the child, "
        "and the tablet's words), which a child can change.",
    )
    demo_child_name: str = Field(
        default="Alex",
        title="Demo child name",
        description="The name the robot greets in the demo session.",
    )
    admin_password: SecretStr | None = Field(
        default=None,
        title="First account's password",
        description="On a database with no account, create 'admin' with this password; "
        "when unset, a one-time password is printed at start-up instead (changed at the "
        "first login).",
    )
    login_hours: float = Field(
        default=12.0,
        gt=0,
        le=24 * 30,
        title="Login lifetime (h)",
        description="How long a dashboard login lasts before the therapist logs in again.",
    )
    request_head_timeout_s: float = Field(
        default=10.0,
        gt=0,
        le=300,
        title="Request head timeout (s)",
        description="A connection that has not sent a whole request head (line and headers) "
        "this long after opening, or after its last answer, is closed: half-sent requests "
        "cannot hold connections open.",
    )
    request_body_timeout_s: float = Field(
        default=60.0,
        gt=0,
        le=3600,
        title="Request body timeout (s)",
        description="A request body not all received this long after its head gets a 408 "
        "(32 MiB over Wi-Fi takes seconds; a body sent a byte at a time never arrives).",
    )
    max_connections: int = Field(
        default=200,
        ge=10,
        title="Connection cap",
        description="Connections and requests served at once; beyond, new ones get a 503. "
        "Open dashboard and tablet sockets keep theirs (the stop works over them).",
    )
    tls_certfile: Path | None = Field(
        default=None,
        title="TLS certificate",
        description="Serve HTTPS with this certificate (PEM) and tls_keyfile: logins and the "
        "tablet's pairing then never cross the clinic's Wi-Fi in clear.",
    )
    tls_keyfile: Path | None = Field(
        default=None,
        title="TLS key",
        description="The private key (PEM) of tls_certfile.",
    )
    secure_cookies: Literal["auto", "always", "never"] = Field(
        default="auto",
        title="Secure cookies",
        description="Mark the login cookie Secure: 'auto' does when the request came over "
        "HTTPS (serve behind TLS on a clinic network).",
    )
    login_max_failures: int = Field(
        default=5,
        ge=1,
        title="Login failures before a lockout",
        description="Failed logins (per username and per address, within 15 min) before "
        "logging in is refused for a while (60 s, doubling).",
    )
    trusted_proxies: str | None = Field(
        default=None,
        title="Trusted proxies",
        description="Addresses of reverse proxies (comma-separated, or '*') whose "
        "X-Forwarded-For and X-Forwarded-Proto are believed. Unset: nobody's, so a client "
        "cannot pick the address the login lock counts (nor can one on the server itself).",
    )
    ws_queue_size: int = Field(
        default=256,
        ge=1,
        title="WebSocket send queue",
        description="Messages queued per page before a too-slow page is dropped (it "
        "reconnects and resyncs).",
    )
    server_name: str | None = Field(
        default=None,
        max_length=120,
        title="Server name",
        description="This server's name in a database other servers share (one per robot; "
        "<host name>:<port> when unset): a restarted server finds its old sessions "
        "interrupted at once, another server's only once that one stops answering.",
    )

    @model_validator(mode="after")
    def _tls_pair(self) -> Settings:
        """A certificate needs its key, and both files must be there."""
        cert, key = self.tls_certfile, self.tls_keyfile
        if (cert is None) != (key is None):
            raise ValueError(
                "HTTPS needs both tls_certfile and tls_keyfile (--tls-cert, --tls-key)"
            )
        for path in (cert, key):
            if path is not None and not path.is_file():
                raise ValueError(f"TLS file {path} does not exist")
        return self

    def simulated_child(self) -> bool:
        """Whether the camera is the simulated child (``sim-child`` or ``sim-child:SEED``)."""
        return self.camera.kind == "sim-child"

    def store_url(self) -> str:
        """The database to use: ``database_url``, else ``sqlite:///<data_dir>/comptine.db``."""
        if self.database_url is not None and self.database_url.get_secret_value():
            return self.database_url.get_secret_value()
        return f"sqlite:///{self.data_dir.resolve() / 'comptine.db'}"

    def base_url(self) -> str:
        """The server's address as pages and the robot's tablet should use it.

        Returns:
            ``public_base_url`` when set; otherwise ``http://host:port`` with a wildcard
            host replaced by the loopback address.
        """
        if self.public_base_url:
            return self.public_base_url.rstrip("/")
        host = "127.0.0.1" if self.host in ("0.0.0.0", "::", "") else self.host
        if ":" in host:
            host = f"[{host}]"
        scheme = "https" if self.tls_certfile is not None else "http"
        return f"{scheme}://{host}:{self.port}"


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    """The process's settings, read from the environment on first call."""
    return Settings()
