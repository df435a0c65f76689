"""How large a zip archive (an SSP package, an FMU) may grow when it is unpacked.

orchestrate unpacks SSPs and FMUs into the temporary folder.  A genuine archive
unpacks to a few times its size: an FMU's binaries deflate two to four times,
XML ten to thirty times, and FMUs inside an SSP are zips already (about one
time).  An archive may therefore unpack to :data:`MAX_EXPANSION_RATIO` times
its own size, or to :data:`MIN_UNPACKED_BUDGET` whatever its size, and never to
more than :data:`MAX_UNPACKED_BYTES`.  A 1.5 MB archive of zeros that expands to
1 GiB (a "zip bomb", ratio about 700) is refused before anything is written.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

#: Largest total size an archive may unpack to [bytes], whatever its size.
MAX_UNPACKED_BYTES = 4 * 1024**3
#: Largest ratio of unpacked size to archive size (beyond :data:`MIN_UNPACKED_BUDGET`).
MAX_EXPANSION_RATIO = 100
#: Unpacked size [bytes] any archive may reach, whatever its ratio (small packages of XML).
MIN_UNPACKED_BUDGET = 64 * 1024**2


def unpacked_budget(archive_bytes: int) -> int:
    """Largest total size [bytes] an archive of ``archive_bytes`` bytes may unpack to."""
    return min(MAX_UNPACKED_BYTES, max(MIN_UNPACKED_BUDGET, MAX_EXPANSION_RATIO * archive_bytes))


def size_text(count: float) -> str:
    """``count`` bytes for a message: ``1.5 MiB``, ``1.0 GiB``, ``120 bytes``."""
    for unit, scale in (("GiB", 1024**3), ("MiB", 1024**2), ("kB", 1e3)):
        if count >= scale:
            return f"{count / scale:.1f} {unit}"
    return f"{int(count)} bytes"


def oversized(archive: Path, entries: list[zipfile.ZipInfo]) -> str | None:
    """Why ``archive`` (whose members are ``entries``) unpacks to too much, or None.

    Parameters
    ----------
    archive : Path
        The zip file (its size on disk sets the budget).
    entries : list of zipfile.ZipInfo
        Its members, as ``ZipFile.infolist()`` gives them.

    Returns
    -------
    str or None
        The sizes, the budget and the largest member, for an error message.
    """
    archive_bytes = archive.stat().st_size
    total = sum(info.file_size for info in entries)
    budget = unpacked_budget(archive_bytes)
    if total <= budget:
        return None
    largest = max(entries, key=lambda info: info.file_size)
    return (f"its {len(entries)} files would unpack to {size_text(total)} from a "
            f"{size_text(archive_bytes)} archive (ratio {total / max(archive_bytes, 1):.0f}); an "
            f"archive may unpack to {MAX_EXPANSION_RATIO} times its size or "
            f"{size_text(MIN_UNPACKED_BUDGET)}, at most {size_text(MAX_UNPACKED_BYTES)}, here "
            f"{size_text(budget)}.  Its largest file is {largest.filename!r} "
            f"({size_text(largest.file_size)})")
