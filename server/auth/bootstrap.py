"""Access at start-up: the account store, the tablet's pairing token, the first account."""

from __future__ import annotations

import logging
import sys
from dataclasses import dataclass
from datetime import timedelta

from server.auth.accounts import AccountError, AccountStore
from server.auth.throttle import StoredLoginThrottle, Throttle
from server.config import Settings
from server.store.engine import SessionFactory

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class Access:
    """What the server checks credentials with.

    Attributes:
        store: accounts, logins, tokens, pairings.
        throttle: failed logins per username and address.
        pairing: the robot's tablet pairing token.
    """

    store: AccountStore
    throttle: Throttle
    pairing: str


def open_accounts(settings: Settings, sessions: SessionFactory) -> Access:
    """Open the accounts; on a database with none, make the first one. Blocking.

    The first account is ``admin``, with ``settings.admin_password`` when set, else with a
    one-time password printed on stderr (never stored in clear, changed at the first login).
    """
    accounts = AccountStore(sessions, login_ttl=timedelta(hours=settings.login_hours))
    throttle = StoredLoginThrottle(sessions, max_failures=settings.login_max_failures)
    access = Access(accounts, throttle, accounts.pairing_token())
    if accounts.count():
        return access
    if settings.admin_password is not None:
        accounts.create(
            "admin", settings.admin_password.get_secret_value(), name="Administrator", role="admin"
        )
        logger.info("first account 'admin' made with the configured password")
        return access
    try:
        first = accounts.create_first()
    except AccountError:  # another server on this database made it first
        return access
    if first is not None:
        print_first_run(settings.base_url(), *first)
    return access


def print_first_run(base_url: str, username: str, password: str) -> None:
    """Tell whoever started the server how to log in the first time."""
    bar = "=" * 72
    message = (
        f"\n{bar}\n  First run: log in at {base_url}/login\n"
        f"    username: {username}\n    one-time password: {password}\n"
        "  You choose your own password at the first login. Lost it? Run\n"
        f"    comptine users reset-password {username}\n{bar}\n"
    )
    print(message, file=sys.stderr, flush=True)
