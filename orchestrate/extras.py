"""Optional parts of orchestrate and the extras of ``fmu-course`` that install them.

The master itself (``orchestrate.System``, ``simulate``, ``Execution``) needs fmpy,
numpy and scipy only.  Each heavier part checks on import that the packages of
its extra are installed, and otherwise says which extra to install.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys

from .errors import OrchestrateError

#: The modules each extra of ``pyproject.toml`` brings, by extra name.
EXTRA_MODULES: dict[str, tuple[str, ...]] = {
    "sweep": ("dask", "distributed", "pyarrow", "pandas", "matplotlib"),
    "explore": ("matplotlib", "PIL", "imageio_ffmpeg"),
    "analysis": ("control", "matplotlib"),
    "ssp": ("xmlschema", "defusedxml"),
    "plot": ("matplotlib", "pandas"),
    "notebook": ("ipykernel", "ipywidgets", "ipympl", "nbclient", "nbformat", "voila"),
}


def _installed(module: str) -> bool:
    """Whether ``module`` can be imported, found without importing it (imports stay lazy)."""
    if module in sys.modules:
        return sys.modules[module] is not None
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


class MissingExtraError(OrchestrateError, ImportError):
    """A part of orchestrate was used without the extra that installs what it needs."""


def require_extra(extra: str, part: str) -> None:
    """Raise :class:`MissingExtraError` unless every module of ``extra`` is installed.

    Parameters
    ----------
    extra : str
        A key of :data:`EXTRA_MODULES` (``sweep``, ``explore``, ``analysis``, ``ssp``, ``plot``).
    part : str
        What needs them, for the message (``orchestrate.sweep``).

    Raises
    ------
    MissingExtraError
        Naming the missing modules and the command that installs them.
    """
    missing = [module for module in EXTRA_MODULES[extra] if not _installed(module)]
    if missing:
        raise MissingExtraError(
            f"{part} needs {', '.join(missing)}, which {'is' if len(missing) == 1 else 'are'} not "
            f"installed: install the {extra!r} extra with `pip install 'fmu-course[{extra}]'` "
            "(or everything with `pip install 'fmu-course[all]'`)")
