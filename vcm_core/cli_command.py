"""Sub-commands of the ``vcm`` command line, as plugins provide them."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Command:
    """A ``vcm NAME ...`` sub-command.

    ``configure`` adds the command's arguments to its parser; ``run`` gets the parsed
    arguments and returns the exit status.
    """

    name: str
    help: str
    configure: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


def printable(text: str) -> str:
    """``text`` safe to print on a terminal: control characters (escape sequences, bells,
    carriage returns, lone surrogates from undecodable input) shown as ``\\x1b``-style
    escapes instead of acting on the terminal."""
    return "".join(ch if ch.isprintable() or ch == " " else _escape(ch) for ch in text)


def _escape(ch: str) -> str:
    code = ord(ch)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"
