"""`comptine users`: therapist accounts and API tokens, on the server's machine."""

from __future__ import annotations

import argparse
import getpass
import logging
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import timedelta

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
    print("id\tname\tprefix\tcreated\tlast used\tstate")
    for t in listed:
        used = f"{t.last_used_at:%Y-%m-%d %H:%M}" if t.last_used_at else "never"
        state = "revoked" if t.revoked else "active"
        print(f"{t.id}\t{t.name}\t{t.prefix}…\t{t.created_at:%Y-%m-%d %H:%M}\t{used}\t{state}")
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
    with _accounts(args) as accounts:
        try:
            accounts.set_active(args.username, active)
        except KeyError:
            return _fail(command, f"no account {args.username!r}")
        except AccountError as exc:
            return _fail(command, str(exc))
    print(f"account {args.username!r} {command}d")
    return 0


def set_role(args: argparse.Namespace) -> int:
    """`comptine users role USERNAME admin|therapist`.

    Returns:
        0; 1 for an unknown account or the last admin made a therapist.
    """
    with _accounts(args) as accounts:
        try:
            accounts.set_role(args.username, args.role)
        except KeyError:
            return _fail("role", f"no account {args.username!r}")
        except AccountError as exc:
            return _fail("role", str(exc))
    print(f"account {args.username!r} is now {args.role} (open pages follow within 30 s)")
    return 0


def list_accounts(args: argparse.Namespace) -> int:
    """`comptine users list`: every account, its role and whether it may log in.

    Returns:
        0.
    """
    with _accounts(args) as accounts:
        listed = accounts.list_accounts()
    print("username\tname\trole\tstate\tlast login")
    for a in listed:
        login = f"{a.last_login_at:%Y-%m-%d %H:%M}" if a.last_login_at else "never"
        state = "active" if a.active else "disabled"
        print(f"{a.username}\t{a.name}\t{a.role}\t{state}\t{login}")
    return 0
