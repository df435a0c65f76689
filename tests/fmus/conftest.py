"""Fixtures of the units' tests: the ecos executable of ecospy, FMI 3 units opened raw."""

from __future__ import annotations

import os
import shutil
import stat
from pathlib import Path

import pytest

from tests.helpers.units3 import Unit3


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


@pytest.fixture
def unit3(fmu3_paths, tmp_path):
    """Factory ``unit3(name, **options) -> Unit3``: the FMI 3 build of unit ``name`` instantiated
    through fmpy (see :class:`tests.helpers.units3.Unit3`), freed after the test."""
    units = []

    def open_unit(name: str, **options: bool) -> Unit3:
        units.append(Unit3(fmu3_paths[name], tmp_path / f"{name}_{len(units)}", **options))
        return units[-1]

    yield open_unit
    for unit in units:
        unit.free()
