"""The database tables, as SQLAlchemy 2 typed models.

Only skeletons are ever stored, never camera images. A child is known by a pseudonymous code
and a display name; erasing a child deletes its sessions, trials, samples and models (the
foreign keys cascade). Therapists log in with a username and a password (only its argon2
hash is kept); API tokens, login sessions and the tablet's pairing token are stored as hashes
too, except the pairing token, which the server must hand to the robot's tablet.
"""

from __future__ import annotations

import logging
from datetime import UTC, datetime
from typing import Any

from sqlalchemy import (
    JSON,
    Boolean,
    DateTime,
    Double,
    ForeignKey,
    Integer,
    MetaData,
    String,
    Text,
    TypeDecorator,
    UniqueConstraint,
    text,
)
from sqlalchemy.engine import Dialect
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column, relationship

from server.roles import ROLES

logger = logging.getLogger(__name__)

# Named constraints: Alembic's batch mode (how SQLite alters a table) needs names to drop or
# change one, and the names then match on every database.
NAMING_CONVENTION = {
    "ix": "ix_%(column_0_label)s",
    "uq": "uq_%(table_name)s_%(column_0_name)s",
    "ck": "ck_%(table_name)s_%(constraint_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
}

# Session statuses: the game's, plus "interrupted" for one a crash left running or paused.
SESSION_STATUSES = ("ready", "running", "paused", "ended", "interrupted")


def utcnow() -> datetime:
    """The current time, timezone-aware UTC."""
    return datetime.now(UTC)


class UtcDateTime(TypeDecorator[datetime]):
    """An aware UTC datetime on every database (SQLite keeps no time zone: naive means UTC)."""

    impl = DateTime(timezone=True)
    cache_ok = True

    def process_bind_param(self, value: datetime | None, dialect: Dialect) -> datetime | None:
        """Store UTC; a naive value is taken as UTC already."""
        if value is None:
            return None
        value = value.replace(tzinfo=UTC) if value.tzinfo is None else value.astimezone(UTC)
        # PostgreSQL needs the offset (a naive value would be read in the server's zone).
        return value.replace(tzinfo=None) if dialect.name == "sqlite" else value

    def process_result_value(self, value: datetime | None, dialect: Dialect) -> datetime | None:
        """Read back as aware UTC."""
        del dialect
        if value is None:
            return None
        if value.tzinfo is None:
            return value.replace(tzinfo=UTC)
        return value.astimezone(UTC)


class Base(DeclarativeBase):
    """The models' base: one metadata with named constraints."""

    metadata = MetaData(naming_convention=NAMING_CONVENTION)
    # Spelled out: SQLAlchemy 2.0 and 2.1 map a bare float differently.
    type_annotation_map = {datetime: UtcDateTime(), float: Double(), dict[str, Any]: JSON()}


class Therapist(Base):
    """A therapist's account: who runs sessions and reads the children's data."""

    __tablename__ = "therapists"

    id: Mapped[int] = mapped_column(primary_key=True)
    name: Mapped[str] = mapped_column(String(120), doc="shown on records and overrides")
    username: Mapped[str] = mapped_column(String(60), unique=True)
    password_hash: Mapped[str] = mapped_column(String(255), doc="argon2id; '' = cannot log in")
    must_change_password: Mapped[bool] = mapped_column(
        Boolean, default=False, doc="set for a one-time password printed at first run"
    )
    active: Mapped[bool] = mapped_column(Boolean, default=True)
    role: Mapped[str] = mapped_column(String(16), default="therapist", doc=f"one of {ROLES}")
    created_at: Mapped[datetime] = mapped_column(default=utcnow)
    last_login_at: Mapped[datetime | None]


class _HashedCredential:
    """What a secret an account authenticates with keeps: the account and the secret's
    SHA-256, never the secret itself."""

    id: Mapped[int] = mapped_column(primary_key=True)
    therapist_id: Mapped[int] = mapped_column(
        ForeignKey("therapists.id", ondelete="CASCADE"), index=True
    )
    token_hash: Mapped[str] = mapped_column(String(64), unique=True)
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class ApiToken(_HashedCredential, Base):
    """A bearer token for REST scripts, stored as its SHA-256 (the token is shown once)."""

    __tablename__ = "api_tokens"

    name: Mapped[str] = mapped_column(String(80), doc="what the token is for")
    prefix: Mapped[str] = mapped_column(String(12), doc="its first characters, to tell it apart")
    last_used_at: Mapped[datetime | None]
    revoked_at: Mapped[datetime | None]


class LoginSession(_HashedCredential, Base):
    """A dashboard login: the cookie holds a random token, the table its SHA-256."""

    __tablename__ = "login_sessions"

    expires_at: Mapped[datetime]


class LoginFailures(Base):
    """Failed logins of one key (``user:NAME``, ``ip:ADDRESS``), shared by the servers on
    the database and kept across restarts, so neither forgets a lockout."""

    __tablename__ = "login_failures"

    key: Mapped[str] = mapped_column(String(200), primary_key=True)
    window_start: Mapped[datetime] = mapped_column(doc="the first failure still counted")
    failures: Mapped[int] = mapped_column(Integer, default=0, doc="since window_start")
    locked_until: Mapped[datetime | None]
    lockouts: Mapped[int] = mapped_column(Integer, default=0, doc="each one doubles the next")


class DevicePairing(Base):
    """The pairing token of a robot's tablet: the only credential the child's page holds.

    Kept in clear: the server hands it to the robot with the tablet page's address.
    """

    __tablename__ = "device_pairings"

    id: Mapped[int] = mapped_column(primary_key=True)
    name: Mapped[str] = mapped_column(String(80), unique=True, doc="the robot, e.g. 'default'")
    token: Mapped[str] = mapped_column(String(64), unique=True)
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class Child(Base):
    """A child, pseudonymous: a code for records, a display name for the robot's greeting."""

    __tablename__ = "children"

    id: Mapped[int] = mapped_column(primary_key=True)
    code: Mapped[str] = mapped_column(String(32), unique=True)
    display_name: Mapped[str] = mapped_column(String(60))
    birth_year: Mapped[int | None]
    notes: Mapped[str] = mapped_column(Text, default="")
    preferred_language: Mapped[str | None] = mapped_column(String(8))
    response_window_s: Mapped[float | None] = mapped_column(
        doc="this child's response window; the server's default when null"
    )
    hold_s: Mapped[float | None] = mapped_column(
        doc="how long this child must hold a pose; the server's default when null"
    )
    session_minutes: Mapped[int | None] = mapped_column(
        Integer, doc="the time cap of this child's planned sessions; 10 minutes when null"
    )
    owner_id: Mapped[int | None] = mapped_column(
        ForeignKey("therapists.id", ondelete="SET NULL"),
        index=True,
        doc="the therapist who added the child (null: only admins and grants see it)",
    )
    created_at: Mapped[datetime] = mapped_column(default=utcnow)

    sessions: Mapped[list[SessionRow]] = relationship(
        back_populates="child", cascade="all, delete-orphan", passive_deletes=True
    )


class ChildGrant(Base):
    """A child shared with a therapist besides its owner (an explicit grant)."""

    __tablename__ = "child_grants"

    child_id: Mapped[int] = mapped_column(
        ForeignKey("children.id", ondelete="CASCADE"), primary_key=True
    )
    therapist_id: Mapped[int] = mapped_column(
        ForeignKey("therapists.id", ondelete="CASCADE"), primary_key=True, index=True
    )
    granted_by: Mapped[int | None] = mapped_column(ForeignKey("therapists.id", ondelete="SET NULL"))
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class SessionRow(Base):
    """One game session: what was played, with which settings, by whom, and how it ended."""

    __tablename__ = "sessions"

    id: Mapped[str] = mapped_column(String(32), primary_key=True)
    child_id: Mapped[int | None] = mapped_column(
        ForeignKey("children.id", ondelete="CASCADE"), index=True
    )
    therapist_id: Mapped[int | None] = mapped_column(
        ForeignKey("therapists.id", ondelete="SET NULL")
    )
    child_name: Mapped[str] = mapped_column(String(60), doc="the name the robot used")
    rhyme_id: Mapped[str] = mapped_column(String(80))
    language: Mapped[str] = mapped_column(String(8))
    settings: Mapped[dict[str, Any]] = mapped_column(doc="the SessionSettings used, as JSON")
    status: Mapped[str] = mapped_column(String(16), default="ready", index=True)
    line_index: Mapped[int] = mapped_column(Integer, default=0, doc="the line it stands on")
    line_count: Mapped[int] = mapped_column(Integer)
    created_at: Mapped[datetime] = mapped_column(default=utcnow)
    started_at: Mapped[datetime | None]
    ended_at: Mapped[datetime | None]
    paused_s: Mapped[float] = mapped_column(
        default=0.0, doc="seconds spent paused, over the pauses that are over"
    )
    paused_at: Mapped[datetime | None] = mapped_column(
        doc="when the pause in progress began (null when not paused)"
    )
    resumed_from: Mapped[str | None] = mapped_column(
        ForeignKey("sessions.id", ondelete="SET NULL"),
        # Unique: two servers on one database cannot both resume the same session.
        unique=True,
        doc="the interrupted session this one goes on from",
    )
    start_line: Mapped[int] = mapped_column(Integer, default=0, doc="the line it began at")
    ending: Mapped[str | None] = mapped_column(
        String(16), doc="once ended: complete, tried (few lines right) or stopped (before the last)"
    )
    interruptions: Mapped[int] = mapped_column(
        Integer, default=0, doc="how often a stopped server interrupted it and it was resumed"
    )
    interrupted_s: Mapped[float] = mapped_column(
        default=0.0, doc="seconds between those interruptions and their resumes (not paused)"
    )
    server_id: Mapped[str | None] = mapped_column(
        String(32), doc="the server process that runs it (a ServerInstance id; null: older rows)"
    )

    child: Mapped[Child | None] = relationship(back_populates="sessions")
    trials: Mapped[list[TrialRow]] = relationship(
        back_populates="session",
        cascade="all, delete-orphan",
        passive_deletes=True,
        order_by="TrialRow.index",
    )


class ServerInstance(Base):
    """A running server process, so that servers sharing the database (two robots) tell a
    live server's sessions from those a crash left behind.

    No foreign key from sessions: a row whose server is not here counts as a dead server's.
    """

    __tablename__ = "server_instances"

    id: Mapped[str] = mapped_column(String(32), primary_key=True)
    name: Mapped[str] = mapped_column(
        String(120),
        doc="stable across restarts (host:port by default): a new process of it "
        "knows the old one is gone",
    )
    started_at: Mapped[datetime] = mapped_column(default=utcnow)
    heartbeat_at: Mapped[datetime] = mapped_column(default=utcnow, doc="refreshed while alive")


class TrialRow(Base):
    """One trial, every field of :class:`server.game.trials.records.TrialRecord`."""

    __tablename__ = "trials"
    __table_args__ = (UniqueConstraint("session_id", "index"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    session_id: Mapped[str] = mapped_column(ForeignKey("sessions.id", ondelete="CASCADE"))
    index: Mapped[int] = mapped_column(Integer, doc="trial number in the session, from 0")
    line_index: Mapped[int]
    pose_id: Mapped[str] = mapped_column(String(40))
    prompt_level: Mapped[int]
    # Where the trial started on the ladder and the time delay before that first prompt
    # (0 and 0 for trials stored before prompts were faded: they all started independent).
    start_rung: Mapped[int] = mapped_column(Integer, default=0, server_default=text("0"))
    delay_s: Mapped[float] = mapped_column(default=0.0, server_default=text("0"))
    outcome: Mapped[str] = mapped_column(String(24))
    latency_s: Mapped[float | None]
    confidence: Mapped[float | None]
    overridden_by: Mapped[str | None] = mapped_column(String(120))
    override_from: Mapped[str | None] = mapped_column(String(24))
    response_pose: Mapped[str | None] = mapped_column(String(40))
    cause: Mapped[str | None] = mapped_column(String(24))
    similarity: Mapped[float | None]
    fix: Mapped[str | None] = mapped_column(String(60))
    attention: Mapped[list[str]] = mapped_column(JSON, default=list)
    started_at: Mapped[datetime]
    ended_at: Mapped[datetime]
    # Each change of the verdict (VerdictChange as JSON), oldest first.
    changes: Mapped[list[dict[str, Any]]] = mapped_column(JSON, default=list)

    session: Mapped[SessionRow] = relationship(back_populates="trials")


class PoseSample(Base):
    """A recorded skeleton of a child doing a pose, for a child-specific classifier."""

    __tablename__ = "pose_samples"

    id: Mapped[int] = mapped_column(primary_key=True)
    child_id: Mapped[int] = mapped_column(ForeignKey("children.id", ondelete="CASCADE"), index=True)
    session_id: Mapped[str | None] = mapped_column(ForeignKey("sessions.id", ondelete="SET NULL"))
    pose_id: Mapped[str] = mapped_column(String(40))
    skeleton: Mapped[dict[str, Any]] = mapped_column(doc="OpenPose COCO-18 JSON; never an image")
    confirmed_by: Mapped[str | None] = mapped_column(String(120))
    captured_at: Mapped[datetime] = mapped_column(default=utcnow)


class ClassifierModel(Base):
    """A trained pose classifier: one child's (child_id set) or shared (child_id null)."""

    __tablename__ = "classifier_models"

    id: Mapped[int] = mapped_column(primary_key=True)
    child_id: Mapped[int | None] = mapped_column(
        ForeignKey("children.id", ondelete="CASCADE"), index=True
    )
    name: Mapped[str] = mapped_column(String(80))
    params: Mapped[dict[str, Any]] = mapped_column(doc="the classifier file's JSON")
    evaluation: Mapped[dict[str, Any]] = mapped_column(
        doc="cross-validated accuracy, per-class recall, confusion matrix"
    )
    active: Mapped[bool] = mapped_column(default=False)
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class MasteryCriterionRow(Base):
    """A change of a child's mastery criterion: which held from when, chosen by whom.

    A child without a row is on the default (server/reports/mastery.py). The figures are
    kept with the version's name, so a report reads what was chosen even if a preset of
    that name changes later.
    """

    __tablename__ = "mastery_criteria"

    id: Mapped[int] = mapped_column(primary_key=True)
    child_id: Mapped[int] = mapped_column(ForeignKey("children.id", ondelete="CASCADE"), index=True)
    version: Mapped[str] = mapped_column(String(16), doc="the criterion's name, e.g. 90%-4-3")
    share: Mapped[float] = mapped_column(doc="least share of a session's trials independent")
    min_trials: Mapped[int] = mapped_column(Integer, doc="least scored trials in a session")
    sessions: Mapped[int] = mapped_column(Integer, doc="consecutive sessions that must meet both")
    changed_at: Mapped[datetime] = mapped_column(default=utcnow, doc="from when it holds")
    changed_by: Mapped[str] = mapped_column(String(120), doc="the therapist's name")


class TargetOverrideRow(Base):
    """A therapist's override of a target's computed status, with a reason: a record of its
    own beside the trials the status is computed from (server/reports/overrides.py)."""

    __tablename__ = "target_overrides"

    id: Mapped[int] = mapped_column(primary_key=True)
    child_id: Mapped[int] = mapped_column(ForeignKey("children.id", ondelete="CASCADE"), index=True)
    gesture: Mapped[str] = mapped_column(String(40))
    status: Mapped[str] = mapped_column(String(16), doc="the status the therapist set")
    reason: Mapped[str] = mapped_column(Text)
    made_at: Mapped[datetime] = mapped_column(default=utcnow)
    made_by: Mapped[str] = mapped_column(String(120), doc="the therapist's name")
    withdrawn_at: Mapped[datetime | None]
    withdrawn_by: Mapped[str | None] = mapped_column(String(120))


class SessionNoteRow(Base):
    """One version of the therapist's note on a session: each edit is a row of its own, so
    the note's history is kept (who wrote what, when); the latest row is the note. Erased
    with the session's child (server/store/erasure.py)."""

    __tablename__ = "session_notes"

    id: Mapped[int] = mapped_column(primary_key=True)
    session_id: Mapped[str] = mapped_column(
        ForeignKey("sessions.id", ondelete="CASCADE"), index=True
    )
    text: Mapped[str] = mapped_column(Text, doc="the note as written ('' once cleared)")
    written_at: Mapped[datetime] = mapped_column(default=utcnow)
    written_by: Mapped[str] = mapped_column(String(120), doc="the therapist's name")
