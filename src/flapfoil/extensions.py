"""Case tables owned by models and tools ([panel], [dynamic_stall], [mechanism], ...).

Each entry maps a table name to its pydantic model; the Case validates those tables
with it. A new model or tool registers its table here. Core, below every model and tool:
it imports only schema modules (models/tables.py, cfd/table.py, ...), which import nothing
above case_table; case.py imports it when a table is given."""

from __future__ import annotations

from .cfd.table import CfdTable
from .design.tables import Mechanism, Servos
from .models.tables import (CalibratedTable, DynamicStallTable, LdvmTable, PanelTable, TheodorsenTable,
                            UvlmTable)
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
