"""Password hashing (argon2id through argon2-cffi) and random secrets."""

from __future__ import annotations

import hashlib
import logging
import secrets

from argon2 import PasswordHasher
from argon2.exceptions import InvalidHashError, VerificationError, VerifyMismatchError

logger = logging.getLogger(__name__)

# OWASP's password storage advice for argon2id: 19 MiB, 2 passes, 1 lane. argon2-cffi's
# default (RFC 9106's 64 MiB, 4 lanes) made the two checks allowed at once (see
# server/auth/login_gate.py) cost the server 130 MB under a flood of wrong logins. A hash
# made with other parameters is remade at its account's next login (needs_rehash).
MEMORY_KIB = 19 * 1024
_HASHER = PasswordHasher(time_cost=2, memory_cost=MEMORY_KIB, parallelism=1)
MIN_PASSWORD_LENGTH = 10


def hash_password(password: str) -> str:
    """The argon2id hash to store for ``password``."""
    return _HASHER.hash(password)


def verify_password(stored_hash: str, password: str) -> bool:
    """Whether ``password`` matches ``stored_hash`` (False for an empty or broken hash)."""
    if not stored_hash:
        return False
    try:
        return _HASHER.verify(stored_hash, password)
    except VerifyMismatchError:
        return False
    except (VerificationError, InvalidHashError):
        logger.warning("a stored password hash could not be read")
        return False


def needs_rehash(stored_hash: str) -> bool:
    """Whether the hash was made with weaker parameters than today's."""
    try:
        return _HASHER.check_needs_rehash(stored_hash)
    except InvalidHashError:
        return True


def password_problem(password: str) -> str | None:
    """Why a new password is refused, or None when it is acceptable."""
    if len(password) < MIN_PASSWORD_LENGTH:
        return f"a password needs at least {MIN_PASSWORD_LENGTH} characters"
    if password.strip() != password:
        return "a password may not start or end with a space"
    return None


def new_secret(prefix: str = "") -> str:
    """A random URL-safe secret (256 bits), e.g. a token or a cookie value."""
    return prefix + secrets.token_urlsafe(32)


def one_time_password() -> str:
    """A password to print once: 4 groups of 4 letters and digits, easy to type."""
    alphabet = "abcdefghjkmnpqrstuvwxyz23456789"  # no look-alikes (l/1, o/0)
    return "-".join("".join(secrets.choice(alphabet) for _ in range(4)) for _ in range(4))


def digest(secret: str) -> str:
    """The SHA-256 hex digest kept in place of a token (tokens are random: no salt needed)."""
    return hashlib.sha256(secret.encode()).hexdigest()
