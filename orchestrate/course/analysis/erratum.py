"""One error of the report: where it is, what is printed, the computed correct value."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Erratum:
    """One error of the report.

    Attributes
    ----------
    unit : str
        ``quarter_car`` or ``predator_prey``.
    section : str
        Section of the report.
    item : str
        What is wrong.
    printed : str
        What the report prints (quoted).
    correct : str
        The correct value, computed.
    how : str
        How it was computed.
    """

    unit: str
    section: str
    item: str
    printed: str
    correct: str
    how: str
