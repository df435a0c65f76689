"""The experiment an SSP carries (ssd:DefaultExperiment and its annotations)."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..experiment import Experiment


@dataclass(frozen=True)
class DefaultExperimentInfo:
    """Start, stop and step of an SSP's DefaultExperiment.

    SSP 1.0's ``ssd:DefaultExperiment`` has only ``startTime`` and ``stopTime``;
    the step size comes from an annotation: orchestrate's own
    (``orc:Experiment stepSize``) or the Open Simulation Platform's
    (``osp:FixedStepAlgorithm baseStepSize``).  Absent values are None and
    :func:`orchestrate.simulate` then falls back to the FMUs' DefaultExperiment.

    Attributes
    ----------
    name : str
        Name of the SSD.
    start_time, stop_time, step_size : float or None
        Experiment [in the models' time unit].
    algorithm : str or None
        Master algorithm named by orchestrate's annotation (others tools' SSPs: None).
    output_interval : float or None
        Recording interval named by orchestrate's annotation.
    tolerance : float or None
        Relative tolerance [1] of the FMUs' solvers, named by orchestrate's annotation
        (``orc:Experiment tolerance``).
    parameter_set : str or None
        Name of the ssv:ParameterSet of the bindings (tools such as Ecos select by it).
    ignored : list of str
        What the import ignored (unknown annotations, unmatched parameters).
    versions : tuple of str
        The SSP version of each SSD read (the package's first, then nested ones).
    metadata : tuple of Element
        The SSD's ``ssc:MetaData`` and ``ssc:Signature`` elements, as read
        (:func:`orchestrate.ssp.export_ssp` writes them back with ``metadata=``).
    """

    name: str = ""
    start_time: float | None = None
    stop_time: float | None = None
    step_size: float | None = None
    algorithm: str | None = None
    output_interval: float | None = None
    parameter_set: str | None = None
    ignored: tuple[str, ...] = field(default_factory=tuple)
    versions: tuple[str, ...] = ("1.0",)
    metadata: tuple = field(default_factory=tuple)
    tolerance: float | None = None

    @property
    def experiment(self) -> Experiment:
        """The experiment the SSP states (unstated values None, the algorithm jacobi if unnamed)."""
        return Experiment(self.start_time, self.stop_time, self.step_size, self.algorithm,
                          output_interval=self.output_interval, tolerance=self.tolerance)
