"""Two-foil flipper: forces and moments on the vehicle, steering map, inverse steering.

Vehicle frame x forward, y port, z up, origin at the yaw centre; foil i sits at r_i
([flipper] positions_m). Each foil simulates the case's motion with its own pitch
amplitude / bias and camber scale / bias; the heave is shared (one rack); foil 2's pitch
and camber lead foil 1 by `phase_offset_deg` (rounded to the time step). Force on foil i
    F_i = T_i e_x + F_v,i e_n,   e_n = e_z (heave_axis "vertical") or e_y ("lateral"),
moment about the yaw centre M = sum_i r_i x F_i; yaw = M_z (positive turns the nose to
port), roll = M_x, pitch = M_y. With vertical heave: yaw = -sum_i y_i T_i, side force 0.

Steering map: foil 1 pitch amplitude theta0 + d/2, foil 2 theta0 - d/2 (pitch-amplitude
difference d); camber steering c in [-1, 1]: foil 1 gets camber bias max(c, 0), foil 2
max(-c, 0) (a camber bias removes part of one half-stroke's camber, so it lowers that
foil's thrust; T is even in the bias by mirror symmetry).
Inverse: scipy.optimize.least_squares on (f, d) for a requested (thrust, yaw)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy import optimize

from .. import kinematics, models
from ..case import Case, derive, motion_parameters, setup_of
from ..errors import InputError

KEYS = ("thrust_n", "side_force_n", "vertical_force_n", "roll_moment_n_m", "pitch_moment_n_m", "yaw_moment_n_m")


@dataclass(frozen=True)
class Command:
    """Flipper command; per-foil fields have shape (n, 2), frequency shape (n,). SI, radians."""

    frequency: np.ndarray
    pitch_amplitude: np.ndarray
    pitch_bias: np.ndarray
    camber_scale: np.ndarray
    camber_bias: np.ndarray


def base_command(case: Case) -> Command:
    fl, d = case.table("flipper"), derive(case)
    amp = np.radians(fl.pitch_amplitude_deg) if fl.pitch_amplitude_deg is not None else np.full(2, d.pitch_amplitude)
    return Command(np.array([d.frequency_hz]), amp[None, :], np.radians(fl.pitch_bias_deg)[None, :],
                   np.array(fl.camber_scale, dtype=float)[None, :], np.array(fl.camber_bias, dtype=float)[None, :])


def steering_command(base: Command, pitch_difference, camber_steering) -> Command:
    """Commands for arrays of pitch-amplitude difference d [rad] and camber steering c."""
    d, c = np.broadcast_arrays(np.atleast_1d(pitch_difference).astype(float), np.atleast_1d(camber_steering).astype(float))
    n = d.size
    amp = base.pitch_amplitude[0] + np.stack([d.ravel() / 2, -d.ravel() / 2], axis=-1)
    bias = base.camber_bias[0] + np.stack([np.maximum(c.ravel(), 0), np.maximum(-c.ravel(), 0)], axis=-1)
    return Command(np.full(n, base.frequency[0]), amp, np.broadcast_to(base.pitch_bias[0], (n, 2)),
                   np.broadcast_to(base.camber_scale[0], (n, 2)), bias)


class Flipper:
    """Simulates commands for one case (polars and model set up once)."""

    def __init__(self, case: Case, model: str | None = None, polars=None, foil: str = "morphing"):
        from ..runner import model_options, model_polars

        model = models.resolve(model or case.simulation.model, "--model")
        self.case, self.table = case, case.table("flipper")
        self.params = motion_parameters(case, schedule="none" if foil == "symmetric" else None)
        self.simulate = model.simulate
        self.setup = setup_of(case, model_options(case, model))
        self.polars = polars if polars is not None else model_polars(case, model)
        self.positions = np.array(self.table.positions_m, dtype=float)

    def histories(self, cmd: Command):
        """History of all 2 n foils (foil axis last but one after reshape) and the shift."""
        sim, p = self.case.simulation, self.params
        offset = math.radians(self.table.phase_offset_deg)
        psi = np.array([0.0, offset]) + p.heave_phase
        n = cmd.frequency.size
        flat = lambda x: np.ascontiguousarray(np.broadcast_to(x, (n, 2))).ravel()  # noqa: E731
        scale = cmd.camber_scale if p.schedule != "none" else 0.0
        bias = cmd.camber_bias if p.schedule != "none" else 0.0
        params = replace(p, frequency=flat(cmd.frequency[:, None]), pitch_amplitude=flat(cmd.pitch_amplitude),
                         pitch_bias=flat(cmd.pitch_bias), camber_scale=flat(scale), camber_bias=flat(bias),
                         heave_phase=flat(psi), speed=p.speed, heave_amplitude=p.heave_amplitude)
        motion = kinematics.sample_motion(params, sim.steps_per_cycle, sim.cycles, sim.settle_cycles)
        shift = int(round(offset / (2 * np.pi) * sim.steps_per_cycle))
        return self.simulate(self.setup, motion, self.polars), shift

    def series(self, cmd: Command):
        """(time series of KEYS over the measured cycles, shape (n, n_t); per-foil thrust (n, 2, n_t))."""
        h, shift = self.histories(cmd)
        n = cmd.frequency.size
        w = h.measured
        thrust = h.thrust[..., w].reshape(n, 2, -1).copy()
        normal = h.vertical[..., w].reshape(n, 2, -1).copy()
        thrust[:, 1] = np.roll(thrust[:, 1], -shift, axis=-1)   # align foil 2 on foil 1's time (whole cycles)
        normal[:, 1] = np.roll(normal[:, 1], -shift, axis=-1)
        force = np.zeros(thrust.shape + (3,))
        force[..., 0] = thrust
        force[..., 2 if self.table.heave_axis == "vertical" else 1] = normal
        total = force.sum(axis=1)
        moment = np.cross(self.positions[None, :, None, :], force).sum(axis=1)
        series = {"thrust_n": total[..., 0], "side_force_n": total[..., 1], "vertical_force_n": total[..., 2],
                  "roll_moment_n_m": moment[..., 0], "pitch_moment_n_m": moment[..., 1], "yaw_moment_n_m": moment[..., 2]}
        return series, thrust

    def forces(self, cmd: Command) -> dict[str, np.ndarray]:
        """Cycle means (keys KEYS) and peaks ('peak_' + key) over the measured cycles, shape (n,)."""
        series, thrust = self.series(cmd)
        out = {k: np.mean(v, axis=-1) for k, v in series.items()}
        out.update({f"peak_{k}": np.max(np.abs(v), axis=-1) for k, v in series.items()})
        out["foil_thrust_n"] = np.mean(thrust, axis=-1)
        return out


def steering_map(flipper: Flipper, pitch_difference_deg, camber_steering) -> dict:
    """Thrust and yaw moment over the grid (pitch difference [deg] x camber steering)."""
    base = base_command(flipper.case)
    d, c = np.meshgrid(np.radians(pitch_difference_deg), camber_steering, indexing="ij")
    if np.any(base.pitch_amplitude[0].min() - np.abs(d) / 2 < 0):
        raise InputError("--pitch-difference: |difference| / 2 exceeds a foil's pitch amplitude")
    f = flipper.forces(steering_command(base, d.ravel(), c.ravel()))
    return {"pitch_difference_deg": np.asarray(pitch_difference_deg, dtype=float),
            "camber_steering": np.asarray(camber_steering, dtype=float),
            **{k: f[k].reshape(d.shape) for k in ("thrust_n", "yaw_moment_n_m", "roll_moment_n_m", "vertical_force_n")}}


def inverse(flipper: Flipper, thrust_n: float, yaw_n_m: float, camber_steering: float = 0.0, tol: float = 1e-3) -> dict:
    """Frequency f and pitch-amplitude difference d that give the requested (thrust, yaw).

    Bounds: f in [0.1, 3] x the case frequency, |d| <= 2 min(theta0). `reachable` is false
    (with the closest command) when the scaled residual stays above `tol`."""
    base = base_command(flipper.case)
    f0, amp = base.frequency[0], float(base.pitch_amplitude[0].min())
    ref = flipper.forces(base)
    t_scale = max(abs(float(ref["thrust_n"][0])), 1e-9)
    arm = max(float(np.max(np.abs(flipper.positions[:, :2]))), 1e-3)

    def evaluate(x):
        cmd = replace(steering_command(base, x[1], camber_steering), frequency=np.array([x[0] * f0]))
        return flipper.forces(cmd)

    def residual(x):
        f = evaluate(x)
        return np.array([(f["thrust_n"][0] - thrust_n) / t_scale, (f["yaw_moment_n_m"][0] - yaw_n_m) / (t_scale * arm)])

    lo, hi = np.array([0.1, -2 * amp]), np.array([3.0, 2 * amp])
    best = None
    for start in ([1.0, 0.0], [2.0, 0.5 * amp], [2.0, -0.5 * amp], [0.5, 0.0]):
        sol = optimize.least_squares(residual, start, bounds=(lo, hi), xtol=1e-12, ftol=1e-12, gtol=1e-12, diff_step=1e-4)
        if best is None or sol.cost < best.cost:
            best = sol
        if np.max(np.abs(sol.fun)) < tol:
            break
    got = evaluate(best.x)
    return {"requested": {"thrust_n": thrust_n, "yaw_moment_n_m": yaw_n_m},
            "frequency_hz": float(best.x[0] * f0), "pitch_difference_deg": float(np.degrees(best.x[1])),
            "pitch_amplitude_deg": (np.degrees(base.pitch_amplitude[0]) + np.degrees(best.x[1]) * np.array([0.5, -0.5])).tolist(),
            "camber_steering": camber_steering,
            "achieved": {"thrust_n": float(got["thrust_n"][0]), "yaw_moment_n_m": float(got["yaw_moment_n_m"][0])},
            "reachable": bool(np.max(np.abs(best.fun)) < tol)}
