"""What an SSP import says about its package: what it ignored (warnings) and what it refuses."""

from __future__ import annotations

import warnings
from xml.etree.ElementTree import Element

from .errors import SSPWarning, UnsupportedSSPError
from .provenance import PROVENANCE_TYPE
from .xmlutil import child, children, pretty

#: Annotation types that change what a simulation does and that orchestrate cannot honour.
UNHONOURED_ANNOTATIONS = {"com.github.ecos-platform.scenario": "an Ecos scenario (timed actions)"}


class ImportReport:
    """What an import says about its SSP: what it ignored (warnings) and what it refuses.

    Parameters
    ----------
    where : str
        Name of the SSD, the start of every message.
    strict : bool
        Refuse what would be ignored.
    origin : str
        The file the warnings are attributed to (the package the user named).
    """

    def __init__(self, where: str, strict: bool, origin: str) -> None:
        self.where, self.strict, self.origin = where, strict, origin
        #: The messages of everything ignored, in order.
        self.ignored: list[str] = []

    def ignore(self, message: str) -> None:
        """Warn that something was ignored (UnsupportedSSPError instead if strict)."""
        if self.strict:
            raise UnsupportedSSPError(f"{self.where}: {message} (strict import)")
        self.ignored.append(message)
        # attributed to the SSP file, not to this module (no source line is shown)
        warnings.warn_explicit(f"{self.where}: {message}", SSPWarning, self.origin, 0)

    def check_annotations(self, element: Element, owner: str) -> None:
        """Refuse the unhonoured annotations of ``element`` and ignore the others."""
        annotations = child(element, "ssd", "Annotations")
        if annotations is None:
            return
        for annotation in children(annotations, "ssc", "Annotation"):
            if annotation.get("type") != PROVENANCE_TYPE:  # orchestrate's record of an export
                self.unknown_annotation(annotation, owner)

    def unknown_annotation(self, annotation: Element, owner: str) -> None:
        """An annotation nothing reads: refused if it changes the simulation, else ignored."""
        kind = annotation.get("type", "")
        if kind in UNHONOURED_ANNOTATIONS:
            raise UnsupportedSSPError(
                f"{self.where}: {owner}: ssc:Annotation type={kind!r} ({UNHONOURED_ANNOTATIONS[kind]}) "
                "cannot be honoured by orchestrate; remove it or run the SSP in its own tool")
        self.ignore(f"{owner}: ssc:Annotation type={kind!r} is not understood and was ignored")

    def unsupported(self, element: Element, owner: str, what: str) -> None:
        """Refuse ``element``: UnsupportedSSPError naming it, its owner and why."""
        raise UnsupportedSSPError(f"{self.where}: {owner}: {pretty(element.tag)} ({what}) is not "
                                  "supported by orchestrate")
