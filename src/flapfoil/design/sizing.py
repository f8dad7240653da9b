"""Mechanism sizing from the simulated loads of the morphing foil (any registered model).

Heave (rack and pinion of radius r, efficiency eta, N foils on one rack):
    F(t) = N (m_a h'' - F_v(t)) + m_mov h'' + W,   m_a = C_a rho pi c^2 s / 4 per foil,
    tau = |F| r / eta,  omega = h' / r,   rack travel 2 h0,  peak speed 2 pi f h0.
Pitch (gear ratio G): tau = ((I_f + I_a) theta'' - M(t)) / (G eta),  omega = G theta',
    I_a = pi rho s (c/2)^4 (1/8 + a^2), a = 2 x_p - 1 (flat-plate apparent inertia).
Camber: tendon tension of design.camber on a drum of radius r_d, omega = (L / r_d) / t_switch.
Added-mass terms are left out when the model's History already has them (parts
"vertical_added_mass" / "moment_added_mass").

Highest frequency: at fixed St and h0 the motion is self-similar (U ~ f): speeds scale
with f, hydrodynamic and inertial torques with f^2 (Reynolds-number change of the polars
neglected), weight and joint stiffness not; `servo.max_scale` finds the largest f each
servo supports, and U_max = 2 h0 f_max / St."""

from __future__ import annotations

import math

import numpy as np

from .. import runner
from ..case import Case, derive
from . import camber, servo

G = 9.81


def foil_loads(case: Case, model: str | None = None, foil: str = "morphing"):
    """(motion, history, derived) of one foil of the case, measured cycles only."""
    from .. import models

    model = models.resolve(model or case.simulation.model, "--model")
    d = derive(case)
    history = runner.simulate_foil(case, foil, runner.model_polars(case, model, d), model, d)
    return runner.motion_for(case, foil, d), history, d


def _window(x, history):
    return np.asarray(x)[..., history.measured]


def _has_part(history, prefix):
    return any(k.startswith(prefix) for k in history.parts)


def heave_loads(case, mech, servos, motion, history):
    """Dynamic (~f^2) and static parts of the rack force over the measured cycles."""
    rho, c, s = case.flow.density, case.foil.chord, case.foil.span
    n = mech.foils_per_heave
    m_mov = mech.carriage_mass_kg + n * (mech.foil_mass_kg + servos.pitch.mass_kg + servos.camber.mass_kg)
    m_a = 0.0 if _has_part(history, "vertical_added_mass") else mech.added_mass_coefficient * rho * math.pi * c**2 * s / 4
    weight = mech.moving_weight_n if mech.moving_weight_n is not None else m_mov * G
    acc = _window(motion.h_ddot, history)
    hydro = -n * _window(history.vertical, history)
    inertia = (n * m_a + m_mov) * acc
    return {"moving_mass_kg": m_mov, "added_mass_kg": m_a, "weight_n": weight,
            "dynamic": hydro + inertia, "hydro": hydro, "inertia": inertia,
            "speed": _window(motion.h_dot, history)}


def pitch_loads(case, mech, motion, history):
    rho, c, s = case.flow.density, case.foil.chord, case.foil.span
    a = 2 * case.foil.pivot - 1
    i_a = 0.0 if _has_part(history, "moment_added_mass") else math.pi * rho * s * (c / 2) ** 4 * (0.125 + a * a)
    moment = _window(history.moment, history)
    torque = ((mech.foil_pitch_inertia_kg_m2 + i_a) * _window(motion.theta_ddot, history) - moment)
    return {"added_inertia_kg_m2": i_a, "moment": moment,
            "torque": torque / (mech.pitch_gear_ratio * mech.pitch_efficiency),
            "speed": mech.pitch_gear_ratio * _window(motion.theta_dot, history)}


def camber_loads(case, mech, motion, history, derived):
    geo = camber.geometry(case.foil.morph_section, mech.camber_joints, case.foil.chord)
    w = history.measured
    q = 0.5 * case.flow.density * (np.asarray(motion.speed) ** 2 + motion.h_dot[..., w] ** 2)
    moments = camber.hinge_moments(geo, history.alpha[..., w], history.cl[..., w], history.cd[..., w], q,
                                   case.foil.chord, case.foil.span, math.radians(mech.stall_angle_deg))
    dyn, static = camber.tendon_tension(geo, moments, mech.joint_stiffness_n_m_rad)
    m = case.motion
    t_switch = (derived.camber_transition_time if m.camber_schedule == "finite-rate"
                else mech.camber_switch_fraction / derived.frequency_hz)
    rotation = geo.travel / mech.camber_drum_radius_m
    k = mech.camber_drum_radius_m / mech.camber_efficiency
    # peak drum speed: the mean rate rotation / t_switch, twice it at mid-ramp of the smooth (cycloidal) ramp
    peak = 2.0 if m.camber_schedule == "finite-rate" and m.camber_ramp == "smooth" else 1.0
    return {"geometry": geo, "moments": moments, "tension": dyn + static, "switch_time_s": t_switch,
            "rotation": rotation, "torque_dynamic": dyn * k, "torque_static": static * k,
            "speed": np.full(dyn.shape, peak * rotation / t_switch)}


def _servo_entry(srv, torque_dyn, torque_static, speed, f0):
    report = servo.check(srv, np.asarray(torque_dyn) + torque_static, speed)
    report["max_frequency_hz"] = f0 * servo.max_scale(srv, torque_dyn, torque_static, speed)
    return report


def size(case: Case, model: str | None = None) -> dict:
    """The sizing report (plain dict, SI units, angles in degrees where named _deg)."""
    mech, servos = case.table("mechanism"), case.table("servos")
    motion, history, d = foil_loads(case, model)
    f0 = d.frequency_hz
    heave = heave_loads(case, mech, servos, motion, history)
    eta = mech.rack_efficiency
    candidates = []
    for r in mech.pinion_radii:
        entry = _servo_entry(servos.heave, heave["dynamic"] * r / eta, heave["weight_n"] * r / eta,
                             heave["speed"] / r, f0)
        candidates.append({"pinion_radius_m": r, **entry})
    best = max(range(len(candidates)), key=lambda i: (candidates[i]["ok"], candidates[i]["max_frequency_hz"]))
    r = mech.pinion_radii[best]
    pitch = pitch_loads(case, mech, motion, history)
    cam = camber_loads(case, mech, motion, history, d)
    servo_reports = {
        "heave": candidates[best],
        "pitch": _servo_entry(servos.pitch, pitch["torque"], 0.0, pitch["speed"], f0),
        "camber": _servo_entry(servos.camber, cam["torque_dynamic"], cam["torque_static"], cam["speed"], f0),
    }
    limiting = min(servo_reports, key=lambda k: servo_reports[k]["max_frequency_hz"])
    f_max = servo_reports[limiting]["max_frequency_hz"]
    geo = cam["geometry"]
    return {
        "model": model or case.simulation.model,
        "frequency_hz": f0, "speed_m_s": case.flow.speed, "strouhal": d.strouhal,
        "heave_amplitude_m": d.heave_amplitude,
        "rack_travel_m": 2 * d.heave_amplitude,
        "peak_heave_speed_m_s": float(np.max(np.abs(heave["speed"]))),
        "peak_heave_acceleration_m_s2": float(np.max(np.abs(_window(motion.h_ddot, history)))),
        "heave": {"foils": mech.foils_per_heave, "moving_mass_kg": heave["moving_mass_kg"],
                  "added_mass_per_foil_kg": heave["added_mass_kg"], "weight_n": heave["weight_n"],
                  "peak_hydrodynamic_force_n": float(np.max(np.abs(heave["hydro"]))),
                  "peak_inertia_force_n": float(np.max(np.abs(heave["inertia"]))),
                  "peak_force_n": float(np.max(np.abs(heave["dynamic"] + heave["weight_n"]))),
                  "pinion_radius_m": r,
                  "pinion_teeth": None if mech.pinion_radii_m is not None else mech.pinion_teeth[best],
                  "candidates": candidates},
        "pitch": {"peak_hydrodynamic_moment_n_m": float(np.max(np.abs(pitch["moment"]))),
                  "inertia_kg_m2": mech.foil_pitch_inertia_kg_m2, "added_inertia_kg_m2": pitch["added_inertia_kg_m2"],
                  "peak_rate_rad_s": float(np.max(np.abs(_window(motion.theta_dot, history)))),
                  "gear_ratio": mech.pitch_gear_ratio},
        "camber": {"joints": geo.joints.tolist(), "bend_at_full_camber_deg": np.degrees(geo.bend).tolist(),
                   "tendon_arm_m": geo.arm.tolist(), "tendon_travel_m": geo.travel,
                   "drum_rotation_deg": math.degrees(cam["rotation"]), "switch_time_s": cam["switch_time_s"],
                   "peak_hinge_moment_n_m": float(np.max(np.abs(cam["moments"]))),
                   "peak_tension_n": float(np.max(cam["tension"]))},
        "servos": servo_reports,
        "max_frequency_hz": f_max, "max_speed_m_s": case.flow.speed * f_max / f0,   # same St and k
        "limiting_servo": limiting,
        "ok": all(v["ok"] for v in servo_reports.values()),
    }
