"""Write files so that a reader sees the old file or the whole new one, never a part."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path


def temp_path_for(path: Path) -> Path:
    """A fresh temporary name beside ``path`` (same file system, so rename is atomic)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    # mkstemp creates the file private (0600); give the final file the usual mode.
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(name, 0o666 & ~umask)
    return Path(name)


@contextlib.contextmanager
def atomic_write(path: Path) -> Iterator[Path]:
    """Yield a temporary path; on success it replaces ``path``, on error it is removed."""
    with staged_outputs() as stage:
        yield stage(path)


def write_bytes_atomic(path: Path, data: bytes) -> None:
    with atomic_write(path) as tmp:
        tmp.write_bytes(data)


@contextlib.contextmanager
def staged_outputs() -> Iterator[Callable[[Path], Path]]:
    """Yield ``stage(path)``, which returns a temporary path to write ``path``'s content to.

    When the block ends without an error every staged file replaces its path; after an
    error none does and the temporary files are removed: all outputs or none.
    """
    staged: list[tuple[Path, Path]] = []

    def stage(path: Path) -> Path:
        tmp = temp_path_for(path)
        staged.append((tmp, path))
        return tmp

    try:
        yield stage
        for tmp, path in staged:
            os.replace(tmp, path)
    finally:
        for tmp, _ in staged:
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()
