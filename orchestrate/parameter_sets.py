"""Named parameter sets of the project's units, looked up by an FMU's model name."""

from __future__ import annotations

from .fmu import FMUFile


def unit_specs() -> dict:
    """The specs of the project's units (``fmus.runtime``), by model name.

    Imported on first use: a process that runs FMUs by explicit values (a sweep's
    Dask worker) needs only orchestrate, not the ``fmus`` package.
    """
    from fmus.runtime import fishing_input, predator_prey, quarter_car, road_profile

    return {m.SPEC.name: m.SPEC for m in (quarter_car, predator_prey, road_profile, fishing_input)}


def lookup(model_name: str, set_name: str) -> dict[str, object]:
    """The parameter set ``set_name`` of the unit ``model_name``.

    Raises
    ------
    KeyError
        With a message naming the known sets (or saying the FMU has none).
    """
    specs = unit_specs()
    spec = specs.get(model_name)
    if spec is None:
        raise KeyError(f"parameter set {set_name!r}: FMU model {model_name!r} has no named "
                       f"parameter sets (only {', '.join(specs)} do); give the values instead")
    return spec.parameter_set(set_name)


def resolve_parameters(fmu: FMUFile, set_name: str | None,
                       overrides: dict[str, object]) -> dict[str, object]:
    """Start values for an instance: its named set (if any), then the explicit values."""
    values = lookup(fmu.model_name, set_name) if set_name else {}
    values.update(overrides)
    return values
