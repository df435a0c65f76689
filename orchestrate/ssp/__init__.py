"""SSP 1.0 and 2.0 (System Structure and Parameterization) export and import.

>>> from orchestrate.ssp import export_ssp, load_ssp
>>> export_ssp(system, "system.ssp", 0.0, 8.0, 1e-3)                # doctest: +SKIP
>>> system, info = load_ssp("system.ssp")                            # doctest: +SKIP
>>> result = simulate(system, info.experiment)                       # doctest: +SKIP
>>> result = load_case("system.ssp").run()                           # doctest: +SKIP

See :mod:`orchestrate.ssp.importer` for what an imported SSP may contain and
how unit conversions and linear transformations are applied, and
:mod:`orchestrate.ssp.ecos` to run the same SSP in the Ecos engine.
"""

from ..extras import require_extra

require_extra("ssp", "orchestrate.ssp")

from .errors import SSPError, SSPWarning, UnsupportedSSPError
from .experiment import DefaultExperimentInfo
from .exporter import PARAMETER_SET_NAME, export_ssp
from .importer import load_case, load_ssp
from .outline import SSPOutline, read_outline
from .schema import validate_ssp

__all__ = ["DefaultExperimentInfo", "PARAMETER_SET_NAME", "SSPError", "SSPOutline", "SSPWarning",
           "UnsupportedSSPError", "export_ssp", "load_case", "load_ssp", "read_outline", "validate_ssp"]
