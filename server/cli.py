"""The `comptine` command line (contract in docs/design.md, "Contracts").

Each subcommand lives in ``server.commands.<module>`` and is imported only when it is
chosen, so `comptine classify` never loads onnxruntime and `--help` stays fast. With
``--json`` a command prints one JSON object per result line and nothing else on stdout;
diagnostics go to stderr.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path

from server.roles import ROLES


class _CameraHelp(argparse.HelpFormatter):
    """Says the camera kinds, read from their registry only when the help is printed (the
    registry brings pydantic and numpy: most commands never need them)."""

    KINDS = "{camera kinds}"

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = super()._get_help_string(action)
        if text is None or self.KINDS not in text:
            return text
        from server.vision.cameras.registry import SPEC_HELP

        return text.replace(self.KINDS, SPEC_HELP)


class _RobotTypes:
    """The robot backends' names, read from their registry only when ``--robot`` is given or
    the help printed (the registry brings pydantic: most commands never need it)."""

    def _names(self) -> tuple[str, ...]:
        from server.robot.backends.registry import ROBOT_TYPES

        return ROBOT_TYPES

    def __contains__(self, name: object) -> bool:
        return name in self._names()

    def __iter__(self) -> Iterator[str]:
        return iter(self._names())


Actions = argparse._SubParsersAction  # what add_subparsers gives: add_parser makes one action


def _add_json(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="one JSON object per result line on stdout")


def _add_url(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--url", help="SQLAlchemy URL (default: COMPTINE_DATABASE_URL, else the data folder's file)"
    )


def _group(
    sub: Actions[argparse.ArgumentParser], name: str, summary: str
) -> Actions[argparse.ArgumentParser]:
    """A command made of actions (`comptine NAME ACTION`); the action lands in ``NAME_command``."""
    return sub.add_parser(name, help=summary).add_subparsers(
        dest=f"{name}_command", required=True, metavar="ACTION"
    )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(prog="comptine", description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging on stderr")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    serve = sub.add_parser(
        "serve",
        help="run the game server (simulated robot and child by default)",
        formatter_class=_CameraHelp,
    )
    serve.add_argument("--robot", choices=_RobotTypes(), help="robot backend (default: sim)")
    serve.add_argument("--robot-url", help="NAOqi URL, e.g. tcp://192.168.1.10:9559")
    serve.add_argument(
        "--camera",
        help="camera SPEC: " + _CameraHelp.KINDS,
    )
    serve.add_argument("--host", help="address to listen on (default 127.0.0.1)")
    serve.add_argument("--port", type=int, help="port to listen on (default 8000)")
    serve.add_argument("--tls-cert", type=Path, help="serve HTTPS with this certificate (PEM)")
    serve.add_argument("--tls-key", type=Path, help="the certificate's private key (PEM)")
    serve.set_defaults(handler="serve:run")

    pose = _group(sub, "pose", "pose estimation tools")
    detect = pose.add_parser("detect", help="keypoints per person in images, COCO-18 names")
    detect.add_argument("images", nargs="+", type=Path, metavar="IMAGE")
    detect.add_argument(
        "--model", help="pose estimator config name or ONNX path (default: blazepose)"
    )
    _add_json(detect)
    detect.set_defaults(handler="pose:detect")
    bench = pose.add_parser("bench", help="per-frame latency p50/p95, fps and memory, per stage")
    bench.add_argument("video", type=Path, metavar="VIDEO")
    bench.add_argument("--frames", type=int, default=300, help="frames to time (default 300)")
    bench.add_argument("--warmup", type=int, default=10, help="untimed frames first (default 10)")
    bench.add_argument(
        "--width",
        type=int,
        default=640,
        help="fit frames within this width, their shape kept (default 640)",
    )
    bench.add_argument(
        "--height",
        type=int,
        default=480,
        help="fit frames within this height, their shape kept (default 480)",
    )
    bench.add_argument(
        "--model", help="pose estimator config name or ONNX path (default: blazepose)"
    )
    bench.add_argument("--classifier", default="mains-en-lair", help="classifier NAME|PATH")
    _add_json(bench)
    bench.set_defaults(handler="pose:bench")

    classify = sub.add_parser("classify", help="label OpenPose JSON skeletons with pose ids")
    classify.add_argument("inputs", nargs="+", type=Path, metavar="INPUT")
    classify.add_argument("--model", default="mains-en-lair", help="classifier NAME|PATH")
    _add_json(classify)
    classify.set_defaults(handler="poses:classify")

    train = sub.add_parser("train", help="train a pose classifier from DIR/<pose_id>/*.json")
    train.add_argument("--data", type=Path, required=True, metavar="DIR")
    train.add_argument("--out", type=Path, required=True, metavar="PATH")
    train.add_argument("--folds", type=int, default=5, help="cross-validation folds (default 5)")
    train.add_argument("--seed", type=int, default=0)
    train.add_argument(
        "--base",
        metavar="NAME|PATH",
        help="start from this classifier: poses with too few samples in DIR keep its components",
    )
    train.add_argument(
        "--min-samples",
        type=int,
        default=8,
        help="with --base: samples a pose needs to be fitted on DIR (default 8)",
    )
    _add_json(train)
    train.set_defaults(handler="poses:train")

    evaluate = sub.add_parser(
        "evaluate", help="accuracy, per-class recall, confusion matrix (poses or movement takes)"
    )
    evaluate.add_argument("--model", default="mains-en-lair", help="classifier NAME|PATH")
    evaluate.add_argument("--data", type=Path, required=True, metavar="DIR")
    _add_json(evaluate)
    evaluate.set_defaults(handler="poses:evaluate")

    simulate = sub.add_parser(
        "simulate",
        help="whole planned sessions of a simulated child who learns, on the real engine",
    )
    simulate.add_argument(
        "--child",
        choices=["learning"],
        default="learning",
        help="the simulated child: learning (practice raises each gesture's chance, one "
        "gesture never learned)",
    )
    simulate.add_argument("--sessions", type=int, default=6, help="sessions to play (default 6)")
    simulate.add_argument("--seed", type=int, default=1, help="fixes the child and the plans")
    simulate.add_argument(
        "--rhyme",
        action="append",
        metavar="ID",
        help="a rhyme to play, the sessions taking them in turn (repeat it; default "
        "mains-en-lair and hands-up, the same gestures in French and in English)",
    )
    simulate.add_argument(
        "--never", metavar="POSE", help="the gesture never learned (default: drawn)"
    )
    simulate.add_argument(
        "--data-dir", type=Path, help="keep the SQLite database here (default: a temporary folder)"
    )
    _add_json(simulate)
    simulate.set_defaults(handler="simulate:simulate")

    rhymes = _group(sub, "rhymes", "rhyme library tools")
    validate = rhymes.add_parser(
        "validate", help="check rhyme files; name the file, line and field of each error"
    )
    validate.add_argument("path", nargs="?", type=Path, metavar="PATH")
    validate.add_argument(
        "--classifier",
        default="mains-en-lair",
        metavar="NAME|PATH",
        help="the classifier whose poses the lines may ask for (default: mains-en-lair)",
    )
    validate.set_defaults(handler="rhymes:validate")
    listed = rhymes.add_parser(
        "list", help="every rhyme: its id, title, language and each line's gesture and kind"
    )
    _add_json(listed)
    listed.set_defaults(handler="rhymes:list_rhymes")

    db = _group(sub, "db", "database tools")
    upgrade = db.add_parser(
        "upgrade", help="apply pending migrations (the server also does at start-up)"
    )
    _add_url(upgrade)
    upgrade.set_defaults(handler="db:upgrade")

    robot = _group(sub, "robot", "the robot's records")
    set_down = robot.add_parser(
        "set-down",
        help="say the robot stands facing its place again (its base's heading is zero)",
    )
    set_down.set_defaults(handler="robot:set_down")

    users = _group(sub, "users", "therapist accounts and API tokens")
    add = users.add_parser(
        "add", help="make an account (the password is asked, or read from stdin)"
    )
    add.add_argument("username")
    add.add_argument("--name", help="the name shown on records (default: the username)")
    add.add_argument(
        "--role",
        choices=ROLES,
        default="therapist",
        help="admin: accounts, pairing, erasure, every child; therapist (default): the "
        "children they add and those shared with them",
    )
    add.add_argument(
        "--password-stdin", action="store_true", help="read the password from stdin, not a prompt"
    )
    add.set_defaults(handler="users:add")

    def on_account(name: str, summary: str, handler: str) -> argparse.ArgumentParser:
        """A `comptine users` action on one account, named first."""
        action = users.add_parser(name, help=summary)
        action.add_argument("username")
        action.set_defaults(handler=f"users:{handler}")
        return action

    reset = on_account(
        "reset-password",
        "print a new one-time password for an account (its logins end)",
        "reset_password",
    )
    token = on_account("token", "make an API token for an account and print it once", "token")
    token.add_argument("--name", default="cli", help="what will use the token")
    listing = on_account("tokens", "list an account's API tokens (never the tokens)", "tokens")
    revoke = on_account("revoke", "revoke one of an account's API tokens", "revoke")
    revoke.add_argument("token_id", type=int, help="the token's id (see `comptine users tokens`)")
    disable = on_account(
        "disable", "disable an account: its logins end, its tokens are revoked", "disable"
    )
    enable = on_account("enable", "let a disabled account log in again", "enable")
    role = on_account("role", "make an account an admin or a therapist", "set_role")
    role.add_argument("role", choices=ROLES)
    accounts = users.add_parser("list", help="list the accounts, their roles and states")
    accounts.set_defaults(handler="users:list_accounts")
    for p in (add, reset, token, listing, revoke, disable, enable, role, accounts):
        _add_url(p)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the `comptine` console script.

    Args:
        argv: the arguments after the program name (default: ``sys.argv[1:]``).

    Returns:
        the process exit code: the subcommand's, or 1, without a traceback, when the reader
        of stdout went away early (``comptine classify ... | head``).
    """
    args = build_parser().parse_args(argv)
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.INFO,
        stream=sys.stderr,
        format="%(levelname)s %(name)s: %(message)s",
    )
    module_name, func_name = str(args.handler).split(":")
    module = importlib.import_module(f"server.commands.{module_name}")
    try:
        result: int = getattr(module, func_name)(args)
        # Flush here, not at exit, so a closed pipe is caught below too.
        sys.stdout.flush()
    except BrokenPipeError:
        # Python ignores SIGPIPE, so the closed pipe surfaces as an exception. Point stdout
        # at devnull: the flush at interpreter exit would raise (and print) it again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
        return 1
    return result
