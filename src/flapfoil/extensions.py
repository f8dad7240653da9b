"""Case tables owned by models and tools ([panel], [dynamic_stall], [mechanism], ...).

Each entry maps a table name to its pydantic model; the Case validates those tables
with it. A new model or tool registers its table here. (Imported lazily by case.py, so
these modules must not import flapfoil.case at their top.)"""

from __future__ import annotations

from .cfd.table import CfdTable
from .design.tables import Mechanism, Servos
from .models.calibrated import CalibratedTable
from .models.dynamic_stall import DynamicStallTable
from .models.ldvm import LdvmTable
from .models.panel import PanelTable
from .models.theodorsen import TheodorsenTable
from .models.uvlm import UvlmTable
from .rig.table import RigTable
from .vehicle.tables import Flipper, Vehicle
from .waves.table import WavesTable

TABLES: dict = {
    "theodorsen": TheodorsenTable,
    "dynamic_stall": DynamicStallTable,
    "panel": PanelTable,
    "ldvm": LdvmTable,
    "cfd": CfdTable,
    "mechanism": Mechanism,
    "servos": Servos,
    "flipper": Flipper,
    "vehicle": Vehicle,
    "waves": WavesTable,
    "rig": RigTable,
    "uvlm": UvlmTable,
    "calibrated": CalibratedTable,
}
