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
