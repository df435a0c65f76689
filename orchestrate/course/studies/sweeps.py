"""The course's parameter studies by name, for ``orchestrate sweep NAME``.

``orchestrate sweep`` looks ``NAME`` up in :data:`STUDIES`: the fishing map
(:mod:`.fishing_map`) and the suspension design (:mod:`.suspension_design`, which
adds the ``rms_wk`` reducer to the sweep metrics, so every sweep of the command can
use it).
"""

from __future__ import annotations

from typing import Callable

from ...sweep.study import Study
from .fishing_map import fishing_map_study
from .suspension_design import suspension_design_study

#: Studies by name.
STUDIES: dict[str, Callable[[], Study]] = {
    "fishing_map": fishing_map_study,
    "suspension_design": suspension_design_study,
}

