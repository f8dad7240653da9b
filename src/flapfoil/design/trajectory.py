"""Servo set-points at the control rate: the ideal servo trajectories passed through a
second-order rate and acceleration limiter, and the thrust the limits cost.

Servo coordinates: heave servo angle psi_h = h / r (pinion radius r of the sizing), pitch
servo angle G theta, camber drum angle delta psi_c / 2 (psi_c: drum rotation for -1 -> +1).
Limiter (step dt = 1 / rate; e_k = x_ref[k] - x[k]):
    v_want = (x_ref[k+1] - x_ref[k]) / dt + sign(e_k) min(|e_k| / dt, sqrt(2 a_max |e_k|))
    v[k+1] = clip(v_want, v[k] - a_max dt, v[k] + a_max dt, -v_max, v_max),  x[k+1] = x[k] + v[k+1] dt
(feed-forward plus a braking-distance correction). With loose limits x = x_ref exactly at
every set-point; otherwise |v| <= v_max and |dv/dt| <= a_max hold at every step. The
limiter runs over several periods and the last one is kept (periodic steady state).
Speed limit: the servo's speed at the cycle's peak torque, omega_0 (1 - tau_peak / tau_stall);
acceleration limit: max_acceleration_rad_s2 of the servo."""

from __future__ import annotations

import numpy as np

from .. import kinematics, metrics
from ..case import setup_of
from ..errors import InputError
from .sizing import foil_loads, size

SERVOS = ("heave", "pitch", "camber")
PERIODS = 4


def limit(x_ref, dt, v_max, a_max):
    """(x, v) of the limited trajectory of the samples x_ref (one step dt apart)."""
    x = np.empty_like(x_ref)
    v = np.empty_like(x_ref)
    x[0] = x_ref[0]
    v[0] = np.clip((x_ref[1] - x_ref[0]) / dt, -v_max, v_max)
    dv = a_max * dt
    for k in range(len(x_ref) - 1):
        e = x_ref[k] - x[k]
        want = (x_ref[k + 1] - x_ref[k]) / dt + np.sign(e) * min(abs(e) / dt, np.sqrt(2 * a_max * abs(e)))
        v[k + 1] = min(max(want, v[k] - dv, -v_max), v[k] + dv, v_max)
        x[k + 1] = x[k] + v[k + 1] * dt
    return x, v


def _periodic(t_fine, period, values, t):
    return np.interp(np.mod(t, period), t_fine, values, period=period)


def _speed_limit(servo, peak_torque, name):
    w = servo.no_load_speed * (1 - peak_torque / servo.stall_torque_n_m)
    if w <= 0:
        raise InputError(f"servos.{name}.stall_torque_n_m: {servo.stall_torque_n_m:g} N m is below the peak load "
                         f"{peak_torque:.3g} N m; the servo cannot follow this motion (see flapfoil design)")
    return w


def trajectory(case, rate: float | None = None, model: str | None = None) -> dict:
    """Set-points over one period, ideal vs limited, and the thrust of both motions."""
    mech, servos = case.table("mechanism"), case.table("servos")
    rate = rate or mech.control_rate_hz
    report = size(case, model)
    motion, history, d = foil_loads(case, model)
    f = d.frequency_hz
    period = 1.0 / f
    n = motion.steps_per_cycle
    t_fine = motion.t[-n:] - motion.t[-n]
    r = report["heave"]["pinion_radius_m"]
    half_drum = np.radians(report["camber"]["drum_rotation_deg"]) / 2
    gain = {"heave": 1 / r, "pitch": mech.pitch_gear_ratio, "camber": half_drum}
    ideal_fine = {"heave": motion.h[-n:] * gain["heave"], "pitch": motion.theta[-n:] * gain["pitch"],
                  "camber": motion.delta[-n:] * gain["camber"]}
    dt = 1.0 / rate
    if rate < 4 * f:
        raise InputError(f"--rate: {rate:g} Hz is too slow for {f:.3g} Hz flapping; use at least {4 * f:.3g} Hz")
    steps = int(np.ceil(PERIODS * period / dt)) + 2
    t_all = np.arange(steps) * dt
    start = (PERIODS - 1) * period
    last = (t_all >= start - 1e-12) & (t_all < start + period - 1e-12)
    out = {"rate_hz": rate, "period_s": period, "frequency_hz": f, "t_s": np.maximum(t_all[last] - start, 0.0), "servos": {}}
    limited_fine = {}
    for name in SERVOS:
        srv = getattr(servos, name)
        v_max = _speed_limit(srv, report["servos"][name]["peak_torque_n_m"], name)
        ref = _periodic(t_fine, period, ideal_fine[name], t_all)
        x, v = limit(ref, dt, v_max, srv.max_acceleration_rad_s2)
        v = np.concatenate([v[1:], v[-1:]])  # speed to hold from each set-point to the next
        out["servos"][name] = {"ideal": ref[last], "command": x[last], "speed": v[last],
                               "speed_limit_rad_s": v_max, "acceleration_limit_rad_s2": srv.max_acceleration_rad_s2,
                               "max_error_rad": float(np.max(np.abs(x[last] - ref[last])))}
        limited_fine[name] = _periodic(t_all[last], period, x[last], t_fine)
    out["gain"] = gain
    out["thrust"] = _thrust_loss(case, model, motion, limited_fine, gain)
    out["sizing_ok"] = report["ok"]
    return out


def limited_motion(motion, limited, gain) -> kinematics.Motion:
    """Motion from one period of limited servo angles (tiled over the motion's cycles);
    rates by periodic central differences."""
    n = motion.steps_per_cycle
    cycles = motion.t.shape[-1] // n
    dt = motion.t[1] - motion.t[0]

    def tile(x):
        return np.tile(x, cycles)

    def rate(x):
        return (np.roll(x, -1) - np.roll(x, 1)) / (2 * dt)

    h = limited["heave"] / gain["heave"]
    theta = limited["pitch"] / gain["pitch"]
    delta = np.clip(limited["camber"] / gain["camber"], -1.0, 1.0)
    return kinematics.Motion(t=motion.t, phase=motion.phase, speed=motion.speed, frequency=motion.frequency,
                             h=tile(h), h_dot=tile(rate(h)), h_ddot=tile(rate(rate(h))),
                             theta=tile(theta), theta_dot=tile(rate(theta)), theta_ddot=tile(rate(rate(theta))),
                             delta=tile(delta), delta_dot=tile(rate(delta)),
                             steps_per_cycle=n, settle_cycles=motion.settle_cycles)


def _thrust_loss(case, model, motion, limited, gain) -> dict:
    from .. import models
    from ..runner import model_options, model_polars

    model = models.resolve(model or case.simulation.model)
    setup = setup_of(case, model_options(case, model))
    simulate, polars = model.simulate, model_polars(case, model)
    m = {}
    for label, mo in (("ideal", motion), ("limited", limited_motion(motion, limited, gain))):
        h = simulate(setup, mo, polars)
        m[label] = float(metrics.cycle_metrics(h, case.flow.density, case.foil.chord, case.foil.span)["mean_thrust_n"])
    lost = m["ideal"] - m["limited"]
    return {"ideal_mean_thrust_n": m["ideal"], "limited_mean_thrust_n": m["limited"], "lost_n": lost,
            "lost_fraction": lost / m["ideal"] if m["ideal"] != 0 else float("nan")}
