"""The [rig] case table: how a measured file maps onto the model's channels, and the
processing settings of `flapfoil rig compare`."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ..case_table import CaseTable


class RigTable(CaseTable):
    """Measured rig data: column names, units, filtering, cycle detection, limits."""

    columns: dict[str, str] = Field(default_factory=dict, description="channel -> CSV column, e.g. thrust = 'Fx_N'")
    units: dict[str, str] = Field(default_factory=dict, description="channel -> unit, e.g. thrust = 'mN'")
    foil: Literal["morphing", "symmetric"] = Field("morphing", description="which foil the run measured")
    cutoff_hz: float | None = Field(None, gt=0, le=1.0e6, description="low-pass cutoff, Hz (default 10 f)")
    filter_order: int = Field(4, ge=1, le=10, description="Butterworth order (applied forward and backward)")
    cycles_from: Literal["pitch", "heave", "frequency"] = Field("pitch", description="cycle detection source")
    bins: int = Field(64, ge=8, le=4096, description="phase bins per cycle")
    spread: Literal["std", "percentile"] = Field("std", description="band: mean +- std, or 5-95 percentiles")
    tare_s: float = Field(0.0, ge=0, le=1.0e5, description="initial rest segment whose mean is the sensor offset")
    max_nan_run: int = Field(3, ge=0, le=1000, description="longest run of missing samples filled by interpolation")
    gap_factor: float = Field(3.0, gt=1, le=1000, description="a time step above this x the median step is a gap")
    saturation_run: int = Field(5, ge=2, le=1.0e6, description="equal samples at a channel's extreme that mean clipping")
    max_rows: int = Field(2_000_000, ge=16, le=100_000_000, description="largest accepted number of data rows")
    max_mb: float = Field(64.0, gt=0, le=10_000, description="largest accepted file size, MB")
