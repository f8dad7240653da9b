"""The [waves] case table: sea state, platform response, pitch mode, hull drag."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from ..case_table import CaseTable


class RaoTable(CaseTable):
    """Tabulated heave RAO vs encounter frequency (linear interpolation, clamped ends)."""

    frequency_hz: list[float] = Field(min_length=2, description="ascending encounter frequencies, Hz")
    amplitude: list[float] = Field(min_length=2, description="heave amplitude / wave amplitude, >= 0")
    phase_deg: list[float] | None = Field(None, description="heave phase lead over the surface, deg (default 0)")

    @model_validator(mode="after")
    def _consistent(self):
        n = len(self.frequency_hz)
        if len(self.amplitude) != n or (self.phase_deg is not None and len(self.phase_deg) != n):
            raise ValueError("frequency_hz, amplitude and phase_deg must have the same length")
        if any(b <= a for a, b in zip(self.frequency_hz, self.frequency_hz[1:])) or self.frequency_hz[0] < 0:
            raise ValueError("frequency_hz must be >= 0 and strictly ascending")
        if any(a < 0 for a in self.amplitude):
            raise ValueError("amplitude must be >= 0")
        return self


class WavesTable(CaseTable):
    """Wave-driven heave: sea state, platform heave RAO, active or passive pitch, hull drag."""

    kind: Literal["regular", "jonswap", "pierson-moskowitz"] = Field("regular", description="sea state")
    height_m: float = Field(0.15, ge=0, le=30, description="regular: wave height H (crest to trough), m")
    period_s: float = Field(2.0, gt=0, le=60, description="regular: wave period, s")
    significant_height_m: float = Field(0.15, ge=0, le=30, description="irregular: significant height Hs, m")
    peak_period_s: float = Field(2.0, gt=0, le=60, description="irregular: peak period Tp, s")
    gamma: float = Field(3.3, ge=1, le=10, description="JONSWAP peak enhancement factor")
    seed: int = Field(0, ge=0, description="random phases of the irregular sea")
    components: int = Field(200, ge=8, le=5000, description="irregular: number of wave components")
    depth_m: float = Field(0.5, ge=0, le=1000, description="foil depth below the mean surface, m")
    water_depth_m: float | None = Field(None, gt=0, le=1.0e4, description="sea floor depth, m (default: deep water)")
    heading_deg: float = Field(0.0, ge=0, le=180, description="0: head seas, 180: following seas")
    rao: float | RaoTable = Field(1.0, description="platform heave RAO: a gain, or a table; 1: follows the surface")
    duration_s: float | None = Field(None, gt=0, le=1.0e5, description="simulated time after settling, s")
    cycles: int = Field(20, ge=1, le=100000, description="simulated (peak) periods when duration_s is absent")
    pitch: Literal["active", "passive"] = Field("active", description="commanded pitch, or torsion spring")
    spring_stiffness_n_m_per_rad: float = Field(0.05, gt=0, le=1.0e9, description="passive: spring k, N m/rad")
    damping_n_m_s_per_rad: float = Field(1.0e-3, ge=0, le=1.0e9, description="passive: damper c, N m s/rad")
    pitch_inertia_kg_m2: float = Field(1.0e-5, gt=0, le=1.0e6, description="passive: foil inertia about the pivot")
    camber_schedule: Literal["sign-pitch", "sign-alpha", "sign-inflow"] | None = Field(
        None, description="morphing camber rule (default: motion.camber_schedule)")
    hull_drag_quadratic_n_s2_m2: float = Field(0.5, ge=0, le=1.0e6, description="hull drag D = k2 U^2 + k1 U: k2")
    hull_drag_linear_n_s_m: float = Field(0.0, ge=0, le=1.0e6, description="hull drag: k1, N s/m")
    speed_min_m_s: float = Field(0.01, gt=0, le=100, description="lower end of the speed search, m/s")
    speed_max_m_s: float = Field(3.0, gt=0, le=100, description="upper end of the speed search, m/s")
    sweep: list[float] = Field([0.25, 0.5, 1.0, 1.5, 2.0], min_length=1, max_length=50,
                               description="wave heights of the sea-state sweep, as multiples of the case's")

    @field_validator("sweep")
    @classmethod
    def _positive(cls, v):
        if any(x < 0 for x in v):
            raise ValueError("sweep multiples must be >= 0")
        return v

    @model_validator(mode="after")
    def _bounds(self):
        if self.water_depth_m is not None and self.depth_m >= self.water_depth_m:
            raise ValueError("depth_m (foil depth) must be less than water_depth_m (sea floor)")
        if self.speed_min_m_s >= self.speed_max_m_s:
            raise ValueError("speed_min_m_s must be below speed_max_m_s")
        if self.hull_drag_quadratic_n_s2_m2 == 0 and self.hull_drag_linear_n_s_m == 0:
            raise ValueError("give a hull drag (hull_drag_quadratic_n_s2_m2 or hull_drag_linear_n_s_m > 0)")
        return self
