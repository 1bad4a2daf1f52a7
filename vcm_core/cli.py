"""The ``vcm`` command line; every sub-command comes from a plugin's ``vcm_cli_commands``."""

from __future__ import annotations

import argparse
import os
import signal
import sys

from vcm_core import __version__
from vcm_core.errors import VcmError


def build_parser(registry=None, only: str | None = None) -> argparse.ArgumentParser:
    """The ``vcm`` parser over ``registry``'s commands (a Registry or the commands alone).

    With ``only`` (the command a command line names), the other commands are listed by
    name and help but not given their arguments: a command's start-up then spends
    nothing on the others' options.
    """
    from vcm_core.registry import Commands

    registry = registry if registry is not None else Commands()
    parser = argparse.ArgumentParser(prog="vcm", description="Virtual City Maker: 3D cities and "
                                     "expressive heads from GIS data, recipes and text.")
    parser.add_argument("--version", action="version", version=f"vcm {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in sorted(registry.commands):
        _, cmd = registry.commands[name]
        p = sub.add_parser(name, help=cmd.help, description=cmd.help)
        if only is None or name == only:
            cmd.configure(p)
        p.set_defaults(_run=cmd.run)
    return parser


def _named_command(argv: list[str], commands) -> str | None:
    """The command the command line names: its first word, where that is a command."""
    first = next((a for a in argv if not a.startswith("-")), None)
    return first if first in commands else None


def main(argv: list[str] | None = None) -> int:
    from vcm_core.registry import Commands

    try:
        # The commands alone: a command that needs the components builds the registry
        # (vcm_core.builtin.commands), so that, say, the Emotion Analyser starts without
        # loading any geometry.
        commands = Commands()
        for broken in commands.broken.values():
            print(f"vcm: warning: {broken}", file=sys.stderr)
        parser = build_parser(commands, only=_named_command(sys.argv[1:] if argv is None else argv, commands.commands))
        parser.set_defaults(_registry=None, _warned=set(commands.broken))
        args = parser.parse_args(argv)
        if not getattr(args, "_run", None):
            parser.print_help()
            return 2
        return int(args._run(args) or 0)
    except VcmError as exc:
        print(f"vcm: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("vcm: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader went away (``vcm ... | head``): stop quietly, as Unix tools do.
        # Point stdout at /dev/null so the interpreter's final flush does not fail again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + signal.SIGPIPE
    except OSError as exc:
        # What the system refused that no check before the work foresaw (a disk that
        # filled, a file taken away): its own words and the file, not a traceback.
        # A recipe's outputs are staged (vcm_core.atomic): none is left half written.
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"vcm: {where}{(exc.strerror or str(exc)).lower()}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    raise SystemExit(main())
