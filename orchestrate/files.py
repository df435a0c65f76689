"""Atomic file output: a result file is either complete or absent, never half-written.

A file is written under a temporary name beside its target,
``.NAME.PID.TOKEN.partial.SUFFIX``, and moved onto the target only when complete.
The temporary file is created with the permissions the umask allows (as any
file the user creates), and the process id in its name lets a later writer of
the same target remove what a killed run left behind.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import os
import secrets
from collections.abc import Iterator
from pathlib import Path

#: Age after which a temporary file whose writer cannot be identified is stale [s].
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


def _partial_prefix(path: Path) -> str:
    return f".{path.name}."


def _partial_suffix(path: Path) -> str:
    return ".partial" + path.suffix


def remove_stale_partials(path: str | Path, now: float | None = None) -> list[Path]:
    """Remove temporary files of ``path`` left by writers that no longer run.

    A temporary file names its writer's process id; it is stale when that
    process is gone.  One whose name holds no process id (an older version's)
    is stale after :data:`STALE_AFTER` seconds.  Files of running writers are kept.

    Returns
    -------
    list of Path
        The files removed.
    """
    import time

    path = Path(path)
    prefix, suffix = _partial_prefix(path), _partial_suffix(path)
    now = time.time() if now is None else now
    removed = []
    try:
        candidates = list(path.parent.iterdir())
    except OSError:
        return removed
    for candidate in candidates:
        name = candidate.name
        if not (name.startswith(prefix) and name.endswith(suffix)):
            continue
        middle = name[len(prefix):len(name) - len(suffix)].split(".")
        try:
            if len(middle) == 2 and middle[0].isdigit():
                stale = not _pid_alive(int(middle[0]))
            else:
                stale = now - candidate.lstat().st_mtime > STALE_AFTER
            if stale and candidate.is_file() and not candidate.is_symlink():
                candidate.unlink()
                removed.append(candidate)
        except OSError:
            continue  # removed by someone else meanwhile, or not ours to remove
    return removed


def _create_partial(path: Path) -> Path:
    """Create an empty, new temporary file beside ``path`` (mode 0666 less the umask)."""
    while True:
        tmp = path.parent / (f"{_partial_prefix(path)}{os.getpid()}.{secrets.token_hex(4)}"
                             f"{_partial_suffix(path)}")
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        return tmp


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; move it onto ``path`` only on success.

    Stale temporary files of ``path`` (see :func:`remove_stale_partials`) are
    removed first.  An OSError raised while writing that names no file (a full
    disk, a file-size limit) is raised again naming ``path``.

    Examples
    --------
    >>> with atomic_path("out.csv") as tmp:        # doctest: +SKIP
    ...     tmp.write_text("time\\n0\\n")
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_partials(path)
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
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
