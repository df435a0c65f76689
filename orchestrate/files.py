"""Atomic file output: a result file is either complete or absent, never half-written.

A file is written under a temporary name beside its target,
``.NAME.PID.TOKEN.partial.SUFFIX``, and moved onto the target only when complete.
The temporary file is created with the permissions the umask allows (as any
file the user creates), and the process id in its name lets a later writer in
the same folder remove what a killed run left behind.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import os
import re
import secrets
import stat
import time
from collections.abc import Iterator
from pathlib import Path

#: Age after which a temporary file is stale, even if a process of its writer's id runs [s].
STALE_AFTER = 24 * 3600.0


def output_path(text: str) -> Path:
    """An output path from the command line; an empty one is refused.

    Raises
    ------
    argparse.ArgumentTypeError
        If ``text`` is empty or blank (it would mean the current folder).
    """
    if not text.strip():
        raise argparse.ArgumentTypeError(
            "the output path is empty: give a folder or file name (e.g. -o results)")
    return Path(text)


#: What a file that is not a regular file is, by the test of :mod:`stat` that finds it.
_KINDS = (("a directory", stat.S_ISDIR), ("a character device", stat.S_ISCHR),
          ("a block device", stat.S_ISBLK), ("a FIFO (named pipe)", stat.S_ISFIFO),
          ("a socket", stat.S_ISSOCK))


class NotARegularFileError(OSError):
    """The target of a write exists and is not a regular file (a device, a FIFO, a folder...)."""


def check_target(path: str | Path) -> Path:
    """``path`` if a write may replace it: it is missing or a regular file (through symbolic links).

    Raises
    ------
    NotARegularFileError
        ``path`` is a device, a FIFO, a socket or a folder, naming it and what it is.
    """
    path = Path(path)
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return path
    except OSError:  # cannot be looked at (a dangling link's folder, permissions): the write says why
        return path
    if stat.S_ISREG(mode):
        return path
    kind = next((name for name, test in _KINDS if test(mode)), "not a regular file")
    raise NotARegularFileError(
        errno.EEXIST, f"it is {kind}, not a regular file, and orchestrate replaces only regular "
        "files: remove it or write elsewhere (-o)", str(path))


def _pid_alive(pid: int) -> bool:
    """True if a process ``pid`` exists (possibly another user's)."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


#: A temporary file of this module: .NAME.PID.TOKEN.partial.SUFFIX, or (older versions,
#: no process id) .NAME.XXXXXXXX.partial.SUFFIX.
_PARTIAL = re.compile(r"^\.(?P<name>.+?)\.(?:(?P<pid>\d+)\.[0-9a-f]{8}|[A-Za-z0-9_]{8})"
                      r"\.partial(?P<suffix>.*)$")
_CLEANED: set[str] = set()


def remove_stale_partials(folder: str | Path, now: float | None = None) -> list[Path]:
    """Remove the temporary files in ``folder`` left by writers that no longer run.

    A temporary file names its writer's process id; it is stale when that
    process is gone, or when it was last written more than :data:`STALE_AFTER`
    seconds ago (a process id is reused: a writer killed long ago may name a
    process that runs now).  One whose name holds no process id (an older
    version's) is stale after :data:`STALE_AFTER` seconds.  Recent files of
    running writers, and files not named as this module names them, are kept.

    Returns
    -------
    list of Path
        The files removed.
    """
    now = time.time() if now is None else now
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        match = _PARTIAL.match(entry.name)
        if match is None or Path(match["name"]).suffix != match["suffix"]:
            continue
        try:
            if not entry.is_file(follow_symlinks=False):
                continue
            # a process id is reused: a file older than STALE_AFTER is stale whoever runs now
            stale = now - entry.stat(follow_symlinks=False).st_mtime > STALE_AFTER
            if not stale and match["pid"] is not None:
                stale = not _pid_alive(int(match["pid"]))
            if stale:
                os.unlink(entry.path)
                removed.append(Path(entry.path))
        except OSError:
            continue  # removed by someone else meanwhile, or not ours to remove
    return removed


def _clean_once(folder: Path) -> None:
    """Remove stale temporary files of ``folder`` at the first write there of this process."""
    key = f"{os.getpid()}:{folder.resolve()}"
    if key not in _CLEANED:
        _CLEANED.add(key)
        remove_stale_partials(folder)


def _create_partial(path: Path) -> Path:
    """Create an empty, new temporary file beside ``path`` (mode 0666 less the umask)."""
    while True:
        tmp = path.parent / f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.partial{path.suffix}"
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        return tmp


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; move it onto ``path`` only on success.

    At the first write into a folder, this process removes the stale temporary
    files there (see :func:`remove_stale_partials`).  An OSError raised while writing that names no file (a full
    disk, a file-size limit) is raised again naming ``path``.  Only a regular file is
    replaced: a ``path`` that is a device, a FIFO, a socket or a folder is refused
    before anything is written, and again before the move (:func:`check_target`).

    Examples
    --------
    >>> with atomic_path("out.csv") as tmp:        # doctest: +SKIP
    ...     tmp.write_text("time\\n0\\n")
    """
    path = check_target(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    _clean_once(path.parent)
    tmp = _create_partial(path)
    try:
        try:
            yield tmp
        except OSError as error:
            if error.filename is not None:
                raise
            code = error.errno or errno.EIO
            reason = error.strerror or os.strerror(code)
            hint = (": free space on that disk or write elsewhere with -o"
                    if code in (errno.ENOSPC, errno.EDQUOT, errno.EFBIG) else "")
            raise OSError(code, f"{reason}{hint}", str(path)) from error
        check_target(path)  # it may have become one while the file was written
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
