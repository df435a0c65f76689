"""The one way the master makes an instance of an FMU, whatever its FMI version.

>>> from orchestrate.instances import new_instance
>>> slave = new_instance(FMUFile.open("fmus/quarter_car.fmu"), "car")     # doctest: +SKIP
"""

from __future__ import annotations

from .fmi1 import Slave1
from .fmi3 import Slave3
from .fmu import FMUFile, Slave
from .interfaces import MODEL_EXCHANGE

#: The instance class of each FMI version the master runs.
SLAVE_CLASSES: dict[int, type[Slave]] = {cls.FMI_VERSION: cls for cls in (Slave1, Slave, Slave3)}


def new_instance(fmu: FMUFile, name: str, **options: bool) -> Slave:
    """Instantiate ``fmu`` as ``name``: a :class:`~orchestrate.fmu.Slave` of an FMI 2.0 FMU, a
    :class:`~orchestrate.fmi3.Slave3` of an FMI 3.0 one, a :class:`~orchestrate.fmi1.Slave1`
    of an FMI 1.0 one; of an FMU opened for Model Exchange (``fmu.interface``), a
    :class:`~orchestrate.model_exchange.ModelExchangeSlave` or
    :class:`~orchestrate.model_exchange.ModelExchangeSlave3`.

    Parameters
    ----------
    fmu : FMUFile
        The FMU.
    name : str
        Instance name (in messages and results).
    **options : bool
        Of an FMI 3 Co-Simulation instance: ``event_mode``, ``early_return`` (see
        :mod:`orchestrate.events`); an FMI 1 or 2 instance takes none, and a Model Exchange
        instance ignores them (it handles its events within its steps).

    Raises
    ------
    FMULoadError
        The FMU's FMI version is one the master does not run.
    FMUError
        fmiInstantiateSlave / fmi2Instantiate / fmi3InstantiateCoSimulation failed (the FMU's messages).
    """
    try:
        cls = SLAVE_CLASSES[fmu.fmi_version]
    except KeyError:
        from .errors import FMULoadError

        raise FMULoadError(f"{fmu.path.name} is an FMI {fmu.fmi_version} FMU: orchestrate runs "
                           "FMI 1.0, 2.0 and 3.0 FMUs") from None
    if fmu.interface == MODEL_EXCHANGE:
        from .model_exchange import MODEL_EXCHANGE_CLASSES

        return MODEL_EXCHANGE_CLASSES[fmu.fmi_version](fmu, name)
    return cls(fmu, name, **options)
