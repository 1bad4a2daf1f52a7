"""Sub-commands of the ``vcm`` command line, as plugins provide them."""

from __future__ import annotations

import argparse
import math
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


def number_in(kind: type[int] | type[float], low: float | None = None,
              high: float | None = None) -> Callable[[str], float]:
    """An argparse ``type`` reading a finite number of ``kind`` from ``low`` to ``high``
    (either may be None), so that a value out of range is argparse's usage error naming
    the option: ``vcm tiles serve: error: argument --port: must be 0 to 65535, got 70000``."""
    what = "an integer" if kind is int else "a number"
    if low is not None and high is not None:
        bounds = f"{low:g} to {high:g}"
    elif low is not None:
        bounds = f"{low:g} or more"
    else:
        bounds = f"{high:g} or less"

    def read(text: str) -> float:
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}") from None
        if not math.isfinite(value) or (low is not None and value < low) or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"must be {bounds}, got {text}")
        return value

    return read
