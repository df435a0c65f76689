"""The one exception type of the analysis: bad input, reported without a traceback."""

from __future__ import annotations


class AnalysisError(ValueError):
    """A request the analysis cannot honour (unknown set, parameter out of range, ...).

    The message is meant for the user as is; the command line prints it after
    ``orchestrate analyze: error:`` and exits with status 2.
    """
