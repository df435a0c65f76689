"""Two ``gain`` C FMUs (y = k u + b, direct feedthrough) wired into each other: an algebraic loop."""

from __future__ import annotations

from orchestrate import System


def gain_loop(path, k1: float, b1: float, k2: float, b2: float) -> System:
    """g1.y -> g2.u and g2.y -> g1.u with y = k u + b each, from the gain FMU at ``path``."""
    s = System()
    s.add("g1", path, parameters={"k": k1, "b": b1})
    s.add("g2", path, parameters={"k": k2, "b": b2})
    s.connect("g1.y", "g2.u")
    s.connect("g2.y", "g1.u")
    return s
