"""Case tables of the prototype: [mechanism] and [servos] (with [servos.heave], [servos.pitch],
[servos.camber]). Defaults are *example values* for a small hobby / waterproof servo set and
the paper's 0.1 m chord prototype; replace them with your parts' data sheets."""

from __future__ import annotations

import math

from pydantic import Field, model_validator

from ..case_table import CaseTable


class Servo(CaseTable):
    """One servo: linear DC-motor torque-speed line tau_avail = tau_stall (1 - |omega| / omega_0)."""

    stall_torque_n_m: float = Field(1.0, gt=0, le=1e4, description="stall torque at the rated voltage, N m")
    no_load_speed_rad_s: float | None = Field(None, gt=0, le=1e4, description="no-load speed omega_0, rad/s")
    no_load_rpm: float | None = Field(None, gt=0, le=1e5, description="no-load speed, rev/min (instead of rad/s)")
    rated_voltage_v: float = Field(6.0, gt=0, le=1000, description="voltage the torque and speed are given at, V")
    max_acceleration_rad_s2: float = Field(100.0, gt=0, le=1e7, description="acceleration limit of the output shaft, rad/s^2")
    mass_kg: float = Field(0.05, ge=0, le=1e3, description="servo mass, kg (counts in the heaving mass if it rides on the carriage)")

    @model_validator(mode="after")
    def _one_speed(self):
        if self.no_load_speed_rad_s is not None and self.no_load_rpm is not None:
            raise ValueError("give either no_load_speed_rad_s or no_load_rpm, not both")
        return self

    @property
    def no_load_speed(self) -> float:
        """omega_0 in rad/s (default 6 rad/s)."""
        if self.no_load_rpm is not None:
            return self.no_load_rpm * 2 * math.pi / 60
        return self.no_load_speed_rad_s if self.no_load_speed_rad_s is not None else 6.0


def _heave_servo():  # continuous-rotation waterproof servo, ~15 kg cm, 70 rpm at 6 V
    return Servo(stall_torque_n_m=1.5, no_load_rpm=70.0, max_acceleration_rad_s2=60.0, mass_kg=0.065)


def _pitch_servo():  # waterproof micro digital servo, ~2.5 kg cm, 0.12 s / 60 deg at 6 V
    return Servo(stall_torque_n_m=0.25, no_load_speed_rad_s=8.7, max_acceleration_rad_s2=150.0, mass_kg=0.02)


class Servos(CaseTable):
    """[servos]: the heave servo (drives the rack of the whole flipper), and one pitch and one
    camber servo per foil (they ride on the heaving carriage)."""

    heave: Servo = Field(default_factory=_heave_servo, description="continuous-rotation heave servo")
    pitch: Servo = Field(default_factory=_pitch_servo, description="pitch servo of one foil")
    camber: Servo = Field(default_factory=_pitch_servo, description="camber (tendon) servo of one foil")


class Mechanism(CaseTable):
    """[mechanism]: rack and pinion, carriage, pitch drive and camber tendons (example values)."""

    foils_per_heave: int = Field(2, ge=1, le=16, description="foils driven by the one heave rack")
    carriage_mass_kg: float = Field(0.3, ge=0, le=1e4, description="rack, carriage and shafts, kg")
    foil_mass_kg: float = Field(0.08, ge=0, le=1e3, description="one foil with its fittings, kg")
    moving_weight_n: float | None = Field(None, ge=-1e5, le=1e5, description="net weight the heave drive holds, N (default: moving mass x g; 0 if neutrally buoyant)")
    added_mass_coefficient: float = Field(1.0, ge=0, le=10, description="C_a in m_a = C_a rho pi c^2 s / 4 (flat plate = 1)")
    pinion_radii_m: list[float] | None = Field(None, description="candidate pinion pitch radii, m (instead of module + teeth)")
    gear_module_m: float = Field(0.001, gt=0, le=0.1, description="gear module m, m (pitch radius = m z / 2)")
    pinion_teeth: list[int] = Field([20, 30, 40, 60, 80, 100], description="candidate pinion tooth counts z")
    rack_efficiency: float = Field(0.8, gt=0, le=1, description="rack and pinion efficiency")
    pitch_gear_ratio: float = Field(1.0, gt=0, le=1000, description="servo turns per foil turn")
    pitch_efficiency: float = Field(0.9, gt=0, le=1, description="pitch drive efficiency")
    foil_pitch_inertia_kg_m2: float = Field(1.0e-4, ge=0, le=1e3, description="foil and shaft inertia about the pivot, kg m^2")
    camber_joints: list[float] = Field([0.4, 0.6, 0.8], description="joint (cut-out) positions, fraction of chord")
    joint_stiffness_n_m_rad: float = Field(0.05, ge=0, le=1e4, description="rotational stiffness of one flexible joint, N m/rad")
    camber_drum_radius_m: float = Field(0.005, gt=0, le=1, description="radius of the shaft winding the tendons, m")
    camber_efficiency: float = Field(0.7, gt=0, le=1, description="tendon and drum efficiency")
    camber_switch_fraction: float = Field(0.1, gt=0, lt=0.5, description="fraction of a period allowed for a camber switch when the schedule switches instantly")
    stall_angle_deg: float = Field(12.0, gt=0, le=90, description="|alpha| above which the chordwise load is taken as separated (uniform)")
    control_rate_hz: float = Field(50.0, gt=0, le=1e5, description="servo set-point rate of the firmware, Hz")

    @model_validator(mode="after")
    def _check_lists(self):
        if self.pinion_radii_m is not None and (not self.pinion_radii_m or min(self.pinion_radii_m) <= 0):
            raise ValueError("pinion_radii_m: give positive radii")
        if not self.pinion_teeth or min(self.pinion_teeth) < 6:
            raise ValueError("pinion_teeth: give tooth counts >= 6")
        j = self.camber_joints
        if not j or min(j) <= 0 or max(j) >= 1 or sorted(j) != j:
            raise ValueError("camber_joints: give ascending chord fractions in (0, 1)")
        return self

    @property
    def pinion_radii(self) -> list[float]:
        if self.pinion_radii_m is not None:
            return list(self.pinion_radii_m)
        return [self.gear_module_m * z / 2 for z in self.pinion_teeth]
