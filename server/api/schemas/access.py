"""Bodies of the access routes: the account, its password, API tokens and the tablet's pairing."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

# Where the pairing QR code is served (server/api/routes/access.py), named in the pairing body.
QR_PATH = "/api/auth/pairing/qr.svg"


class Me(BaseModel):
    """The account a request acts for (read from its :class:`~server.auth.accounts.Principal`)."""

    model_config = ConfigDict(from_attributes=True)

    id: int = Field(validation_alias="therapist_id")
    username: str
    name: str
    via: str = Field(description="cookie (dashboard login) or token (API token)")
    must_change_password: bool
    role: str = Field(description="admin (accounts, pairing, erasure, every child) or therapist")


class PasswordChange(BaseModel):
    """A new password for the account; the current one proves who asks."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    current_password: str = Field(min_length=1, max_length=200)
    new_password: str = Field(min_length=1, max_length=200)


class TokenCreate(BaseModel):
    """A new API token, named after what will use it."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    name: str = Field(min_length=1, max_length=80, examples=["weekly export script"])


class TokenCreated(BaseModel):
    """A token just made: copy it now, it is never shown again."""

    id: int
    name: str
    token: str


class ReasonWords(BaseModel):
    """A sentence as written in English, with its {placeholders}, and what fills them in."""

    text: str
    values: dict[str, str]


class Pairing(BaseModel):
    """The address to open on the robot's tablet (it pairs the tablet to this server)."""

    tablet_url: str
    reachable_from_tablet: bool = Field(
        description="false when a tablet cannot reach the address (the server listens on "
        "loopback only, or this computer has no LAN address)"
    )
    source: str = Field(
        description="where the host comes from: setting (COMPTINE_PUBLIC_BASE_URL), lan (a "
        "LAN address of this computer), listen (--host), loopback, none"
    )
    reason: str | None = Field(
        default=None, description="why a tablet cannot reach it, and what to do (English)"
    )
    reason_words: ReasonWords | None = Field(
        default=None, description="the reason as written, for a page to translate"
    )

    qr_url: str = Field(default=QR_PATH, description="the address as a QR code (SVG)")
