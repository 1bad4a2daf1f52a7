"""Write files so that a reader sees the old files or all the new ones, never a part.

:func:`destination_problem` says, before any work, why a path cannot be written;
:func:`staged_outputs` writes every output to a temporary name beside it and
renames them only when all were written, putting back the files they replaced if a
rename fails half way.

A path that is a symbolic link is written through: the file it points to is
replaced, the link stays. A path that is a stream (a character device such as
``/dev/null`` or ``/dev/stdout``'s terminal, or a named pipe) is not renamed over,
which would put a plain file in the device's place: its content is staged in the
temporary folder and copied into the stream once every renamed output is in place.
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

from vcm_core.filenames import name_problem, special_kind

#: Bytes that temp_path_for adds to a name: "." before it, then "." with mkstemp's eight
#: random characters and ".part" after it.
TEMP_NAME_EXTRA = len(".") + len(".") + 8 + len(".part")


def destination_problem(path: Path, suffix: str = ".glb") -> str | None:
    """Why ``path`` cannot be written as an output file, or None when it can; a folder's
    problem suggests a file in it with ``suffix`` (unless the folder's name has one).

    Nothing is created: the nearest folder that exists is probed with a temporary
    file that is removed at once, which also catches read-only file systems and
    permissions that ``os.access`` reports wrongly (for root, say).
    """
    path = Path(path)
    unnamable = name_problem(path, reserve=TEMP_NAME_EXTRA)
    if unnamable:
        return unnamable
    if path.is_dir():
        return f"{path} is a folder; name a file in it, e.g. {path / ('out' + (path.suffix or suffix))}"
    kind = special_kind(path)
    if kind is not None:
        if kind not in STREAMS:
            return f"{path} is a {kind}, not a file"
        return None if os.access(path, os.W_OK) else f"cannot write to {path} (permission denied)"
    path = _written_through(path)
    parent = _nearest_existing(path.parent)
    if not parent.is_dir():
        return f"{parent} is a file, so the folder {path.parent} cannot be made"
    return _unwritable(parent)


#: The kinds of file an output may be that are written into rather than replaced.
STREAMS = ("character device", "named pipe")


def is_stream(path: Path) -> bool:
    """Whether ``path`` is written into (a character device, a named pipe), not replaced."""
    return special_kind(path) in STREAMS


def _written_through(path: Path) -> Path:
    """The file a symbolic link at ``path`` leads to (``path`` itself if it is none), so
    that a rename replaces the file and keeps the link."""
    return Path(os.path.realpath(path)) if path.is_symlink() else path


def _nearest_existing(path: Path) -> Path:
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def _unwritable(folder: Path) -> str | None:
    """Why no file can be made in ``folder`` (probed with a temporary file), or None."""
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        reason = os.strerror(exc.errno) if exc.errno else str(exc)
        if exc.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
            return f"cannot write in {folder} ({reason.lower()}); choose another folder (vcm run -o DIR)"
        return f"cannot write in {folder} ({reason.lower()})"
    return None


def folder_problem(path: Path) -> str | None:
    """Why ``path`` cannot be (or be made) a folder to write in, or None when it can.
    Nothing is created."""
    path = Path(path)
    unnamable = name_problem(path)
    if unnamable:
        return unnamable
    if path.exists() and not path.is_dir():
        return f"{path} is a file, not a folder"
    above = _nearest_existing(path)
    if not above.is_dir():
        return f"{above} is a file, so the folder {path} cannot be made"
    return _unwritable(above)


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
    error none does and the temporary files are removed: all outputs or none, also when
    a rename fails after others succeeded (those are undone).
    """
    staged: list[tuple[Path, Path]] = []
    streamed: list[tuple[Path, Path]] = []

    def stage(path: Path) -> Path:
        path = Path(path)
        if is_stream(path):
            fd, name = tempfile.mkstemp(prefix=f"vcm-{path.name}.", suffix=".part")
            os.close(fd)
            streamed.append((Path(name), path))
            return Path(name)
        path = _written_through(path)
        tmp = temp_path_for(path)
        staged.append((tmp, path))
        return tmp

    try:
        yield stage
        _commit(staged)
        for tmp, path in streamed:
            with tmp.open("rb") as src, path.open("wb") as out:
                shutil.copyfileobj(src, out)
    finally:
        for tmp, _ in staged + streamed:
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()


def _commit(staged: list[tuple[Path, Path]]) -> None:
    """Rename every temporary file onto its path, or leave every path as it was."""
    for _, path in staged:
        problem = destination_problem(path)
        if problem is not None:
            raise OSError(errno.EISDIR if path.is_dir() else errno.EACCES, problem, str(path))
    # Keep each file about to be replaced under a second name (a hard link, so no
    # copy), to put it back if a later rename fails.
    kept: list[tuple[Path, Path | None]] = []
    try:
        for tmp, path in staged:
            backup = None
            if path.exists():
                backup = temp_path_for(path)
                backup.unlink()
                try:
                    os.link(path, backup)
                except OSError:  # a file system without hard links
                    shutil.copy2(path, backup)
            kept.append((path, backup))
            os.replace(tmp, path)
    except BaseException:
        for path, backup in reversed(kept):
            if backup is not None:
                os.replace(backup, path)
            else:
                with contextlib.suppress(FileNotFoundError):
                    path.unlink()
        raise
    for _, backup in kept:
        if backup is not None:
            with contextlib.suppress(FileNotFoundError):
                backup.unlink()
