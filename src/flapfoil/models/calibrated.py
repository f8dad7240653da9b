"""CFD-calibrated model (docs/calibrated.md): a fast base model corrected by Gaussian processes
fitted to the stored OpenFOAM reference set (the fit: validation.calibration, `flapfoil calibrate`;
stored as plain data in data/calibration.json).

For each foil and X in (mean thrust, mean power, peak |vertical force|):
    y = ln(X_cfd / X_base) ~ GP(m, k),   k = s^2 exp(-|x - x'|^2 / 2 l^2) + sigma_n^2 delta
    X = X_base exp(mu(x)),   one-sigma ln-uncertainty s(x) (the GP's predictive std)
over the foil's motion x = (St, h0/c, alpha_max, Psi, log10 Re, camber rate T max|d delta/dt|;
the last for the morphing foil only), read from the sampled motion itself. The base's histories
are scaled: thrust (and its parts) by exp(mu_T), vertical force by exp(mu_V), the powers and the
pitch moment by exp(mu_P); lift and drag follow from the scaled thrust and vertical force.
"""

from __future__ import annotations

import json
import sys
from dataclasses import replace
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from .tables import CalibratedTable

#: A deforming-mesh CFD referee cannot switch camber instantly: the calibration is of finite-rate runs.
FINITE_CAMBER_RATE = True
#: Fitted to the CFD reference set: not one of the fast models compared with it (models.fast_models).
CALIBRATED = True
FILE = "data/calibration.json"
TARGETS = ("mean_thrust_n", "mean_power_w", "peak_vertical_n")
FEATURES = ("strouhal", "heave_over_chord", "alpha_max_deg", "phase_deg", "log10_reynolds", "camber_rate")
#: input scale of a feature the set does not vary (one length scale = this far)
NOMINAL_SCALE = {"strouhal": 0.1, "heave_over_chord": 0.25, "alpha_max_deg": 10.0, "phase_deg": 30.0,
                 "log10_reynolds": 0.5, "camber_rate": 10.0}
#: relative std of each metric from the three corrected ones (ln-sigmas add in quadrature)
STD_OF = {"mean_thrust_n": ("mean_thrust_n",), "thrust_coefficient": ("mean_thrust_n",),
          "peak_thrust_n": ("mean_thrust_n",), "mean_power_w": ("mean_power_w",),
          "mean_power_heave_w": ("mean_power_w",), "mean_power_pitch_w": ("mean_power_w",),
          "mean_power_camber_w": ("mean_power_w",), "peak_vertical_n": ("peak_vertical_n",),
          "mean_vertical_n": ("peak_vertical_n",), "efficiency": ("mean_thrust_n", "mean_power_w")}
_WARNED: set = set()


def needs_polars(options) -> bool:
    from . import resolve

    return resolve(base_name(options)).needs_polars(None)


@lru_cache(maxsize=8)
def _load(path: str | None) -> dict:
    from ..errors import InputError

    try:
        text = Path(path).read_text() if path else resources.files("flapfoil").joinpath(FILE).read_text()
        return json.loads(text)
    except (OSError, ValueError) as err:
        raise InputError(f"calibrated.fit: cannot read the calibration {path!r}: {err}") from None


def fitted(options=None) -> dict:
    """The fitted calibration the options name (the shipped one by default)."""
    return _load((options or CalibratedTable()).fit)


def base_name(options=None) -> str:
    """The base model: the option (a fast 2D model of the registry, checked here since the table is a
    schema only), else the fit's default (lowest C_T rms error against the CFD)."""
    from ..errors import InputError
    from . import fast_models

    given = (options or CalibratedTable()).base
    if given is not None and given not in (allowed := fast_models(two_dimensional=True)):
        raise InputError(f"calibrated.base: unknown base model {given!r}; allowed: {', '.join(allowed)}")
    data = fitted(options)
    name = given or data["default_base"]
    if name not in data["bases"]:
        raise InputError(f"calibrated.base: {name!r} has no fit in the calibration; allowed: {', '.join(data['bases'])}")
    return name


# --------------------------------------------------------------------------- features


def features(setup, motion) -> tuple[np.ndarray, np.ndarray]:
    """(n, 6) FEATURES of each case of `motion` (leading axes flattened) and whether each is the
    morphing foil (any delta != 0). Amplitudes and phases from the first sample (phase 0) of
    h = h0 sin(phi - Psi), theta = theta0 sin(phi) + bias: a sin phi + b cos phi has a = x_dot(0) / omega,
    b = -x_ddot(0) / omega^2; Psi = arg(theta) - arg(h), the same for the mirrored motion."""
    from ..kinematics import alpha_max_from_pitch

    shape = np.shape(motion.t)
    flat = lambda x: np.reshape(np.broadcast_to(np.asarray(x, dtype=float), shape), (-1, shape[-1]))  # noqa: E731
    f, U = flat(motion.frequency)[:, 0], flat(motion.speed)[:, 0]
    omega = 2 * np.pi * f
    h = flat(motion.h_dot)[:, 0] / omega - 1j * flat(motion.h_ddot)[:, 0] / omega**2
    th = flat(motion.theta_dot)[:, 0] / omega - 1j * flat(motion.theta_ddot)[:, 0] / omega**2
    h0, theta0 = np.abs(h), np.abs(th)
    psi = np.where(h0 > 0, np.angle(th * np.conj(h)) % (2 * np.pi), np.pi / 2)
    chord = np.broadcast_to(np.asarray(setup.chord, dtype=float).reshape(-1), f.shape)
    nu = np.broadcast_to(np.asarray(setup.viscosity, dtype=float).reshape(-1), f.shape)
    alpha = np.atleast_1d(alpha_max_from_pitch(theta0, U, f, h0, psi))
    delta_dot = flat(motion.delta_dot)
    x = np.column_stack([2 * f * h0 / U, h0 / chord, np.degrees(alpha), np.degrees(psi),
                         np.log10(U * chord / nu), np.max(np.abs(delta_dot), axis=-1) / f])
    return x, np.any(flat(motion.delta) != 0, axis=-1)


# --------------------------------------------------------------------------- Gaussian processes


def kernel(amplitude: float, length_scale, noise: float, bounds=None):
    """s^2 RBF(l) + White(sigma_n^2) (scikit-learn); `bounds` (amplitude, length scales, noise)
    for a fit, None: fixed (a stored fit)."""
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    b = bounds or ("fixed", "fixed", "fixed")
    return (ConstantKernel(amplitude, b[0]) * RBF(np.asarray(length_scale, dtype=float), b[1])
            + WhiteKernel(noise, b[2]))


def normalised(entry: dict, x: np.ndarray) -> np.ndarray:
    """Features of `x` (n, 6) the entry uses, as (x - centre) / scale."""
    cols = [FEATURES.index(name) for name in entry["features"]]
    return (np.asarray(x, dtype=float)[:, cols] - entry["x_centre"]) / entry["x_scale"]


@lru_cache(maxsize=64)
def _regressor(key: str):
    """A stored fit as a scikit-learn regressor (kernel fixed, conditioned on the stored data)."""
    from sklearn.gaussian_process import GaussianProcessRegressor

    entry = json.loads(key)
    gp = GaussianProcessRegressor(kernel(entry["amplitude"], entry["length_scale"], entry["noise"]),
                                  optimizer=None, normalize_y=True)
    return gp.fit(normalised(entry, np.asarray(entry["x_train"])), np.asarray(entry["y_train"]))


def predict(entry: dict, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(mu, s): the ln-correction and its one-sigma uncertainty at features `x` (n, 6)."""
    mu, s = _regressor(json.dumps(entry, sort_keys=True)).predict(normalised(entry, x), return_std=True)
    return np.asarray(mu, dtype=float), np.asarray(s, dtype=float)


def outside(entry: dict, x: np.ndarray) -> list[str]:
    """The features of the first case of `x` outside the box the entry's CFD points cover."""
    names, cols = entry["features"], [FEATURES.index(n) for n in entry["features"]]
    train = np.asarray(entry["x_train"], dtype=float)[:, cols]
    lo, hi = train.min(axis=0), train.max(axis=0)
    tol = 1e-6 * np.maximum(np.abs(hi - lo), np.array([NOMINAL_SCALE[n] for n in names]))
    v = np.asarray(x, dtype=float)[0, cols]
    return [f"{n} {v[i]:.4g} (set: {lo[i]:.4g}-{hi[i]:.4g})" for i, n in enumerate(names)
            if not lo[i] - tol[i] <= v[i] <= hi[i] + tol[i]]


def _warn(fit: str | None, entry_of, x, morphing):
    """One stderr line, the first time a process runs a case outside the box of the fit's CFD set."""
    if fit in _WARNED:
        return
    out = sorted({item for i in range(len(x)) for item in outside(entry_of(bool(morphing[i]))["mean_thrust_n"], x[i:i + 1])})
    if out:
        _WARNED.add(fit)
        print(f"warning: calibrated: outside the CFD reference set's box: {'; '.join(out)}; "
              "the correction's uncertainty grows there", file=sys.stderr)


def corrections(options, setup, motion) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """TARGET -> (factor exp(mu), ln-sigma), each of the cases' shape (leading axes of `motion`) + (1,)."""
    data = fitted(options)
    fits = data["bases"][base_name(options)]
    x, morphing = features(setup, motion)
    entry_of = lambda m: fits["morphing" if m else "symmetric"]  # noqa: E731
    _warn((options or CalibratedTable()).fit, entry_of, x, morphing)
    shape = np.shape(motion.t)[:-1] + (1,)
    out = {}
    for target in TARGETS:
        mu, s = np.zeros(len(x)), np.zeros(len(x))
        for m in (False, True):
            rows = morphing == m
            if rows.any():
                mu[rows], s[rows] = predict(entry_of(m)[target], x[rows])
        out[target] = (np.exp(mu).reshape(shape), s.reshape(shape))
    return out


# --------------------------------------------------------------------------- the model


def relative_std(corr: dict) -> dict[str, np.ndarray]:
    """Metric -> its relative one-sigma uncertainty (STD_OF: ln-sigmas in quadrature)."""
    return {k: np.sqrt(sum(corr[t][1] ** 2 for t in ts)) for k, ts in STD_OF.items()}


def scaled(history, corr: dict, setup, motion):
    """The base's History with thrust x c_T, vertical force x c_V, powers and pitch moment x c_P;
    `extra["relative_std"]`: each metric's one-sigma uncertainty over its value (runner.foil_metrics)."""
    from ..forces import lift_drag

    c_t, c_p, c_v = (corr[t][0] for t in TARGETS)
    thrust, vertical = history.thrust * c_t, history.vertical * c_v
    lift, drag = lift_drag(thrust, vertical, history.gamma)
    qcs = 0.5 * setup.density * (motion.speed**2 + motion.h_dot**2) * setup.chord * setup.span
    factor = {"thrust": c_t, "vertical": c_v, "moment": c_p, "power": c_p}
    parts = {k: v * factor.get(k.split("_")[0], 1.0) for k, v in history.parts.items()}
    rel = {k: np.squeeze(v, -1) for k, v in relative_std(corr).items()}
    return replace(history, thrust=thrust, vertical=vertical, lift=lift, drag=drag, cl=lift / qcs, cd=drag / qcs,
                   moment=history.moment * c_p, cm=history.cm * c_p, power_heave=history.power_heave * c_p,
                   power_pitch=history.power_pitch * c_p, power_camber=history.power_camber * c_p, parts=parts,
                   extra={**history.extra, "relative_std": rel,
                          "calibration": {t: np.squeeze(np.log(corr[t][0]), -1) for t in TARGETS}})


def simulate(setup, motion, polars=None):
    """The base model's History (its default options, as fitted), scaled by the CFD correction."""
    from . import resolve

    options = setup.options if setup.options is not None else CalibratedTable()
    base = resolve(base_name(options))
    history = base.simulate(replace(setup, options=None), motion, polars)
    return scaled(history, corrections(options, setup, motion), setup, motion)

