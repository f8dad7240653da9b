"""The [cfd] table: options of the OpenFOAM model (docs/cfd.md)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ..case_table import CaseTable


class CfdTable(CaseTable):
    """Viscous CFD (OpenFOAM pimpleFoam): mesh level, MPI ranks, turbulence, time step."""

    mesh: Literal["coarse", "medium", "fine"] = Field("medium", description="mesh level (docs/cfd.md: cells, first cell)")
    processes: int = Field(1, ge=1, le=1024, description="MPI ranks (decomposePar + mpirun -np N)")
    turbulence: Literal["laminar", "kOmegaSST"] = Field("laminar", description="laminar, or k-omega SST (RANS)")
    max_courant: float = Field(2.0, gt=0, le=20, description="largest Courant number of the adaptive time step")
    domain_chords: float = Field(20.0, ge=5, le=200, description="far-field radius, chords")
    keep_case: bool = Field(False, description="keep the OpenFOAM case folder after a successful run")
