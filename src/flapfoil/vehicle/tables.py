"""Case tables [flipper] and [vehicle] (example values for a small robot / seaplane model).

Vehicle frame: x forward, y to port, z up, origin at the yaw centre. The flipper's foils
move with the case's motion (shared heave: one rack); per-foil lists hold
[foil 1, foil 2]."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from ..case_table import CaseTable


def _pair(name, values, lo, hi):
    if values is not None and (len(values) != 2 or not all(lo <= v <= hi for v in values)):
        raise ValueError(f"{name}: give two values (foil 1, foil 2) in [{lo}, {hi}]")


class Flipper(CaseTable):
    """[flipper]: two foils, their positions and per-foil motion parameters."""

    positions_m: list[list[float]] = Field([[-0.3, 0.1, -0.15], [-0.3, -0.1, -0.15]],
                                           description="pivot of each foil (x forward, y port, z up) from the yaw centre, m")
    heave_axis: Literal["vertical", "lateral"] = Field("vertical", description="direction of heave: vertical (+z) or lateral (+y, port)")
    pitch_amplitude_deg: list[float] | None = Field(None, description="theta0 per foil, deg (default: the case's)")
    pitch_bias_deg: list[float] = Field([0.0, 0.0], description="pitch offset per foil, deg")
    camber_scale: list[float] = Field([1.0, 1.0], description="|delta| reached per foil")
    camber_bias: list[float] = Field([0.0, 0.0], description="constant added to delta per foil")
    phase_offset_deg: float = Field(0.0, ge=-180, le=180, description="pitch and camber of foil 2 lead foil 1 by this, deg (heave shared)")

    @model_validator(mode="after")
    def _check(self):
        if len(self.positions_m) != 2 or any(len(p) != 3 for p in self.positions_m):
            raise ValueError("positions_m: give two [x, y, z] triples")
        _pair("pitch_amplitude_deg", self.pitch_amplitude_deg, 0, 90)
        _pair("pitch_bias_deg", self.pitch_bias_deg, -45, 45)
        _pair("camber_scale", self.camber_scale, 0, 1)
        _pair("camber_bias", self.camber_bias, -1, 1)
        return self


class Vehicle(CaseTable):
    """[vehicle]: hull, surge, take-off and platform response."""

    mass_kg: float = Field(3.0, gt=0, le=1e6, description="vehicle mass, kg")
    surge_added_mass_coefficient: float = Field(0.1, ge=0, le=10, description="added mass in surge / mass")
    foils: int = Field(2, ge=1, le=64, description="foils propelling the vehicle (each with the case's motion)")
    drag: Literal["quadratic", "linear+quadratic"] = Field("quadratic", description="hull drag law")
    drag_area_m2: float = Field(0.004, ge=0, le=1e3, description="C_d A of the hull: D = 1/2 rho C_d A U^2 (+ b U), m^2")
    linear_drag_n_s_m: float = Field(0.0, ge=0, le=1e6, description="b of the linear+quadratic law, N s/m")
    max_speed_m_s: float = Field(0.5, gt=0, le=100, description="top of the speed range tabulated for T(U), m/s")
    speed_points: int = Field(17, ge=5, le=400, description="speeds in the T(U) table")
    takeoff_camber_bias: float = Field(0.5, ge=-1, le=1, description="camber bias used for vertical force at take-off")
    platform_mass_kg: float = Field(3.0, gt=0, le=1e6, description="platform mass incl. added mass in heave, kg")
    heave_stiffness_n_m: float = Field(400.0, gt=0, le=1e9, description="hydrostatic heave stiffness rho g A_wp, N/m")
    heave_damping_ratio: float = Field(0.1, ge=0, le=10, description="heave damping ratio")
    pitch_inertia_kg_m2: float = Field(0.1, gt=0, le=1e9, description="platform pitch inertia incl. added, kg m^2")
    pitch_stiffness_n_m_rad: float = Field(20.0, gt=0, le=1e9, description="hydrostatic pitch stiffness, N m/rad")
    pitch_damping_ratio: float = Field(0.1, ge=0, le=10, description="pitch damping ratio")

    @model_validator(mode="after")
    def _check(self):
        if self.drag == "quadratic" and self.linear_drag_n_s_m:
            raise ValueError('linear_drag_n_s_m: only used with drag = "linear+quadratic"')
        return self

    def hull_drag(self, density, speed):
        """D(U) = 1/2 rho C_d A U |U| (+ b U)."""
        return 0.5 * density * self.drag_area_m2 * speed * abs(speed) + self.linear_drag_n_s_m * speed
