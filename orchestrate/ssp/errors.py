"""Errors and warnings of SSP import and export."""

from __future__ import annotations

from ..errors import OrchestrateError


class SSPError(OrchestrateError):
    """An SSP package or file cannot be used: the message names the file, the element and the fix."""


class UnsupportedSSPError(SSPError):
    """The SSP uses a feature orchestrate cannot honour (named in the message)."""


class SSPWarning(UserWarning):
    """Something in an SSP was ignored (an unknown annotation, an unmatched parameter)."""
