"""The ``vcm`` command line; every sub-command comes from a plugin's ``vcm_cli_commands``."""

from __future__ import annotations

import argparse
import sys

from vcm_core import __version__
from vcm_core.errors import VcmError


def build_parser(registry=None) -> argparse.ArgumentParser:
    from vcm_core.registry import Registry

    registry = registry if registry is not None else Registry()
    parser = argparse.ArgumentParser(prog="vcm", description="Virtual City Maker: 3D cities and "
                                     "expressive heads from GIS data, recipes and text.")
    parser.add_argument("--version", action="version", version=f"vcm {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in sorted(registry.commands):
        _, cmd = registry.commands[name]
        p = sub.add_parser(name, help=cmd.help, description=cmd.help)
        cmd.configure(p)
        p.set_defaults(_run=cmd.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    try:
        parser = build_parser()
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


if __name__ == "__main__":
    raise SystemExit(main())
