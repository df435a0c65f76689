"""One colour per signal of the course's units, used in every figure of the course.

Keyed by the variable name (``y_S``, ``x1``...), so a road height or a prey
population has the same colour in the scenarios, the analysis and the explorer.
Give it to :func:`orchestrate.plotting.signal_colors` (or ``Result.plot(colors=...)``)
to colour a plot of any result the same way.
"""

from __future__ import annotations

#: Colour of each signal, by variable name.
COLORS = {"y_S": "black", "y_R": "tab:green", "y_A": "tab:blue", "v_R": "tab:green",
          "v_A": "tab:blue", "a_A": "tab:purple", "x1": "tab:green", "x2": "tab:red",
          "u": "tab:gray", "deflection": "tab:orange", "F_tyre": "tab:brown"}
