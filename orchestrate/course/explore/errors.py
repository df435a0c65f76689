"""The explorer's error."""


class ExploreError(ValueError):
    """A value the explorer cannot take (out of range, unknown name, refused by a unit)."""
