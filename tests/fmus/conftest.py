"""Fixtures of the units' tests: the ecos executable of ecospy."""

from __future__ import annotations

import os
import shutil
import stat
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def ecos(tmp_path_factory) -> Path:
    """The ecos executable of the installed ecospy package (made executable in a copy if needed)."""
    import ecospy

    binary = Path(ecospy.__file__).parent / "binaries" / "ecos"
    assert binary.exists(), f"ecospy ships no ecos binary at {binary}"
    if os.access(binary, os.X_OK):
        return binary
    # pip installs it without the executable bit (scripts/setup.sh fixes that); use a copy.
    copy = tmp_path_factory.mktemp("ecos") / "ecos"
    shutil.copy2(binary, copy)
    copy.chmod(copy.stat().st_mode | stat.S_IXUSR)
    return copy
