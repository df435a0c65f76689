"""An interactive explorer and animations of the units, like the report's Unity tool.

* :class:`~.model.ExplorerModel`: the state (parameter values, input kind, last
  result) and ``update(name, value)``, which re-simulates through the FMUs; no
  matplotlib, so it is testable headless and shared by both front ends.
* :class:`~.view.ExplorerView`: the matplotlib window (sliders, input radio
  buttons, animated drawing, live plots).
* :func:`~.animation.render`: the same drawing written to a GIF or MP4.
* :mod:`.command`: ``orchestrate explore`` and ``orchestrate animate``.

>>> from orchestrate.course.explore import ExplorerModel, render
>>> model = ExplorerModel("quarter_car")                 # doctest: +SKIP
>>> model.update("d", 1500.0)                            # doctest: +SKIP
>>> render(model, "quarter_car.gif")                     # doctest: +SKIP
"""

import importlib

from ...extras import require_extra

require_extra("explore", "orchestrate.course.explore")

from .model import Control, ExploreError, ExplorerModel, ExplorerParameters
from .setups import SETUPS, Setup, get_setup

#: Names whose module loads matplotlib: imported on first use, so that the
#: command line starts fast.
_LAZY = {"AnimationError": "animation", "Rendered": "animation", "render": "animation"}

__all__ = ["Control", "ExploreError", "ExplorerModel", "ExplorerParameters", "SETUPS", "Setup",
           "get_setup", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
