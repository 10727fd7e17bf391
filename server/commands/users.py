"""`comptine users`: therapist accounts and API tokens, on the server's machine."""

from __future__ import annotations

import argparse
import getpass
import logging
import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from datetime import datetime, timedelta

from pydantic import ValidationError

from server.auth.accounts import AccountError, AccountStore
from server.config import Settings

logger = logging.getLogger(__name__)


@contextmanager
def _accounts(args: argparse.Namespace) -> Iterator[AccountStore]:
    """The accounts of the database the server uses (migrated first)."""
    from server.store import open_store

    url = getattr(args, "url", None) or Settings().store_url()
    store = open_store(url)
    try:
        yield AccountStore(store.sessions, login_ttl=timedelta(hours=12))
    finally:
        store.close()


def _fail(command: str, message: str, code: int = 1) -> int:
    print(f"comptine users {command}: {message}", file=sys.stderr)
    return code


def _when(at: datetime | None) -> str:
    """A time as the listings show it, "never" for none."""
    return f"{at:%Y-%m-%d %H:%M}" if at else "never"


def _print_listing(header: tuple[str, ...], rows: Iterable[tuple[str, ...]]) -> None:
    """A listing on stdout: a header line, then a line per row, tab-separated."""
    for row in (header, *rows):
        print("\t".join(row))


def _change(args: argparse.Namespace, command: str, change: Callable[[AccountStore], None]) -> int:
    """Make ``change`` to the accounts: 0 when made, else 1 with the refusal (an unknown
    account, or the store's reason) on stderr."""
    with _accounts(args) as accounts:
        try:
            change(accounts)
        except KeyError:
            return _fail(command, f"no account {args.username!r}")
        except AccountError as exc:
            return _fail(command, str(exc))
    return 0


def add(args: argparse.Namespace) -> int:
    """`comptine users add USERNAME [--name NAME] [--password-stdin]`.

    Returns:
        0 when made; 1 when refused (a taken username, a weak password), 2 on bad settings.
    """
    if args.password_stdin:
        password = sys.stdin.readline().rstrip("\n")
    else:
        password = getpass.getpass("Password: ")
        if getpass.getpass("Again: ") != password:
            return _fail("add", "the two passwords differ")
    try:
        with _accounts(args) as accounts:
            made = accounts.create(args.username, password, name=args.name, role=args.role)
    except ValidationError as exc:
        return _fail("add", f"bad settings: {exc}", 2)
    except AccountError as exc:
        return _fail("add", str(exc))
    print(f"account {made.username!r} made ({made.role})")
    return 0


def reset_password(args: argparse.Namespace) -> int:
    """`comptine users reset-password USERNAME`: print a new one-time password.

    Returns:
        0 when reset; 1 for an unknown account.
    """
    with _accounts(args) as accounts:
        try:
            password = accounts.reset_password(args.username)
        except KeyError:
            return _fail("reset-password", f"no account {args.username!r}")
    print(f"one-time password for {args.username}: {password}")
    print("(it must be changed at the next login; the account's API tokens are revoked)")
    return 0


def token(args: argparse.Namespace) -> int:
    """`comptine users token USERNAME [--name NAME]`: print a new API token once.

    Returns:
        0 when made; 1 for an unknown account.
    """
    with _accounts(args) as accounts:
        found = accounts.find(args.username)
        if found is None:
            return _fail("token", f"no account {args.username!r}")
        _, secret = accounts.create_token(found.therapist_id, args.name)
    print(secret)
    return 0


def tokens(args: argparse.Namespace) -> int:
    """`comptine users tokens USERNAME`: list an account's API tokens (never the tokens).

    Returns:
        0; 1 for an unknown account.
    """
    with _accounts(args) as accounts:
        found = accounts.find(args.username)
        if found is None:
            return _fail("tokens", f"no account {args.username!r}")
        listed = accounts.tokens(found.therapist_id)
    _print_listing(
        ("id", "name", "prefix", "created", "last used", "state"),
        (
            (
                str(t.id),
                t.name,
                f"{t.prefix}…",
                _when(t.created_at),
                _when(t.last_used_at),
                "revoked" if t.revoked else "active",
            )
            for t in listed
        ),
    )
    return 0


def revoke(args: argparse.Namespace) -> int:
    """`comptine users revoke USERNAME TOKEN_ID`: revoke one of an account's tokens.

    Returns:
        0 when revoked (or already); 1 for an unknown account or token.
    """
    with _accounts(args) as accounts:
        found = accounts.find(args.username)
        if found is None:
            return _fail("revoke", f"no account {args.username!r}")
        try:
            accounts.revoke_token(found.therapist_id, args.token_id)
        except KeyError:
            return _fail("revoke", f"{args.username} has no token {args.token_id}")
    print(f"token {args.token_id} of {args.username} revoked (open sockets end within 30 s)")
    return 0


def disable(args: argparse.Namespace) -> int:
    """`comptine users disable USERNAME`: the account can no longer log in; its logins
    end and its tokens are revoked.

    Returns:
        0; 1 for an unknown account.
    """
    return _set_active(args, False)


def enable(args: argparse.Namespace) -> int:
    """`comptine users enable USERNAME`: a disabled account may log in again.

    Returns:
        0; 1 for an unknown account.
    """
    return _set_active(args, True)


def _set_active(args: argparse.Namespace, active: bool) -> int:
    command = "enable" if active else "disable"
    if failed := _change(
        args, command, lambda accounts: accounts.set_active(args.username, active)
    ):
        return failed
    print(f"account {args.username!r} {command}d")
    return 0


def set_role(args: argparse.Namespace) -> int:
    """`comptine users role USERNAME admin|therapist`.

    Returns:
        0; 1 for an unknown account or the last admin made a therapist.
    """
    if failed := _change(
        args, "role", lambda accounts: accounts.set_role(args.username, args.role)
    ):
        return failed
    print(f"account {args.username!r} is now {args.role} (open pages follow within 30 s)")
    return 0


def list_accounts(args: argparse.Namespace) -> int:
    """`comptine users list`: every account, its role and whether it may log in.

    Returns:
        0.
    """
    with _accounts(args) as accounts:
        listed = accounts.list_accounts()
    _print_listing(
        ("username", "name", "role", "state", "last login"),
        (
            (
                a.username,
                a.name,
                a.role,
                "active" if a.active else "disabled",
                _when(a.last_login_at),
            )
            for a in listed
        ),
    )
    return 0
