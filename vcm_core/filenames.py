"""Files as the system sees them: names it cannot have, kinds that are no plain file,
and input that never ends; asked before any work.

- :func:`name_problem`: ``Path.exists()`` raises, where it does not say False, for
  names no file system takes: a part longer than the file system's limit
  (``ENAMETOOLONG``) or a NUL character (``ValueError``). This names both, so that a
  recipe or a command line says the problem instead of failing with a traceback.
- :func:`special_kind`: a character device, a named pipe, a block device or a socket.
- :func:`read_at_most` and :func:`read_text_at_most`: an input read up to a limit,
  since a device such as ``/dev/zero`` never ends.
"""

from __future__ import annotations

import os
import stat
import sys
from pathlib import Path

#: The longest name of one part of a path, in bytes, where the system does not say.
DEFAULT_NAME_MAX = 255
#: The longest whole path, in bytes (Linux's PATH_MAX, which counts the closing NUL).
PATH_MAX = 4096
#: Characters of a long name shown in a message.
SHOWN = 40


def name_problem(path: str | os.PathLike[str], reserve: int = 0) -> str | None:
    """Why no file can be named ``path``, or None when one can.

    ``reserve`` keeps that many bytes of the last part (the file's own name) free, for
    a name made from it: the temporary name an output is first written under, say.
    """
    text = os.fspath(path)
    if "\0" in text:
        return f"{text!r} holds a NUL character, which no file name can"
    try:
        size = len(os.fsencode(text))
    except UnicodeEncodeError:
        return f"{text!r} cannot be written in this system's file names ({sys.getfilesystemencoding()})"
    if size >= PATH_MAX:
        return f"{_shown(text)} is {size:,} bytes long: paths are under {PATH_MAX:,} here"
    most = _name_max(Path(text))
    parts = Path(text).parts
    for i, part in enumerate(parts):
        held = reserve if i == len(parts) - 1 else 0
        length = len(os.fsencode(part))
        if length > most - held:
            return (f"{_shown(part)} is a name of {length:,} bytes: names are at most {most - held} here"
                    + (f" (the file system allows {most}, less {held} for the name it is first written under)"
                       if held else ""))
    return None


def special_kind(path: str | os.PathLike[str]) -> str | None:
    """What ``path`` is where it exists and is neither a file nor a folder (following
    links): a character device, a named pipe, a block device or a socket."""
    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError):
        return None
    kinds = ((stat.S_ISCHR, "character device"), (stat.S_ISFIFO, "named pipe"), (stat.S_ISBLK, "block device"),
             (stat.S_ISSOCK, "socket"))
    return next((name for test, name in kinds if test(mode)), None)


def _name_max(path: Path) -> int:
    """The file system's longest name, asked of the nearest folder of ``path`` that exists."""
    folder = path.absolute().parent
    while True:
        try:
            if folder.is_dir():
                return int(os.pathconf(folder, "PC_NAME_MAX"))
        except (OSError, ValueError):
            pass
        if folder == folder.parent:
            return DEFAULT_NAME_MAX
        folder = folder.parent


def _shown(text: str) -> str:
    return text if len(text) <= SHOWN else f"{text[:SHOWN]}..."


class TooLarge(ValueError):
    """Raised by :func:`read_at_most` for input that runs past its limit."""


def read_at_most(path: str | os.PathLike[str], limit: int) -> bytes:
    """The bytes of ``path``, reading no more than ``limit`` of them: a device such as
    ``/dev/zero`` never ends, and a reader of all of it would fill the memory.
    Raises :class:`TooLarge` where there is more (and ``OSError`` as ``open`` does)."""
    with open(path, "rb") as fh:
        data = fh.read(limit + 1)
    if len(data) > limit:
        raise TooLarge(f"{os.fspath(path)} holds more than {limit:,} bytes")
    return data


def read_text_at_most(path: str | os.PathLike[str], limit: int) -> str:
    """:func:`read_at_most` as UTF-8 text, its line ends read as text mode reads them
    (universal newlines). Raises :class:`TooLarge`, ``UnicodeDecodeError`` or ``OSError``."""
    text = read_at_most(path, limit).decode("utf-8")
    return text.replace("\r\n", "\n").replace("\r", "\n")
