"""The four FMI slave classes: one :class:`~.fmi_slave.UnitSlave` per unit model."""

from .fishing_input import FishingInputModel
from .fmi_slave import UnitSlave
from .predator_prey import PredatorPreyModel
from .quarter_car import QuarterCarModel
from .road_profile import RoadProfileModel


class QuarterCar(UnitSlave):
    """Quarter-car suspension FMU."""

    MODEL = QuarterCarModel


class PredatorPrey(UnitSlave):
    """Predator-prey FMU."""

    MODEL = PredatorPreyModel


class RoadProfile(UnitSlave):
    """Road-profile generator FMU."""

    MODEL = RoadProfileModel


class FishingInput(UnitSlave):
    """Fishing-effort generator FMU."""

    MODEL = FishingInputModel


#: Slave class of each unit, by unit name.
SLAVES = {cls.MODEL.SPEC.name: cls for cls in (QuarterCar, PredatorPrey, RoadProfile, FishingInput)}
