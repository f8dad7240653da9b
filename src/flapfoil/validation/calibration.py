"""The fit of the CFD-calibrated model (models.calibrated, docs/calibrated.md) and its honest accuracy.

A sample is one CFD run of both foils: its case and the CFD's metrics. For each base fast model,
each foil and each target X (mean thrust, mean power, peak |vertical force|), a Gaussian process
(scikit-learn, RBF + white noise, constant mean = the samples' mean, hyperparameters by maximum
marginal likelihood from RESTARTS fixed-seed restarts) is fitted to y = ln(X_cfd / X_base) over the
motion features; a feature the samples do not vary keeps the length scale of its nominal scale.
The default base is the model with the lowest C_T rms relative error against the samples.
Accuracy: leave-one-out over every sample (hyperparameters refitted without it) and a held-out
HOLDOUT of the samples (chosen by name, deterministic) that the fit never sees.
"""

from __future__ import annotations

import hashlib
import json
import math
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..case import case_from_dict, derive, setup_of
from ..models import calibrated as cal
from ..models import fast_models
from ..runner import FOILS, case_for_model, motion_for, run_case

RESTARTS, SEED = 4, 0
HOLDOUT = 0.2
FORMAT = 1
#: bounds in normalised units (inputs: the set's box is [-1, 1]; outputs: unit variance): no
#: length scale below a quarter of the box (7-10 points resolve no finer detail), none above two
#: box widths (a correction is not trusted to carry further: the uncertainty grows outside)
AMPLITUDE_BOUNDS, LENGTH_BOUNDS, NOISE_MAX = (1e-2, 1e2), (0.5, 4.0), 1.0
#: the CFD's own ln-scatter, the noise floor: the coarse mesh's C_T is 1.4-2.8 % off the medium
#: mesh's (the reference set's points on both meshes, 2.0 % rms) and 3 % off the fine one's
#: (data/cfd_verdict.json, mesh study)
CFD_NOISE = 0.02


@dataclass(frozen=True)
class Sample:
    """One CFD run of both foils: its name, case (tables as given) and the CFD's metrics per foil."""

    name: str
    case: dict
    cfd: dict


def reference_samples(rows: list[dict], mesh: str = "coarse") -> list[Sample]:
    """The stored reference rows (cfd.reference.load) of one mesh level as samples, each case
    rebuilt exactly (reference.point_of)."""
    from ..cfd.reference import METRICS, point_of

    out = []
    for r in rows:
        if r["mesh"] != mesh:
            continue
        case = point_of(r).case(r["mesh"], int(r["cycles"]), int(r["settle_cycles"]))
        out.append(Sample(r["point"], case.given(), {f: {m: r[f"{f}_{m}"] for m in METRICS} for f in FOILS}))
    return out


def load_samples(path: Path) -> list[Sample]:
    """Samples stored by `save_samples` (e.g. the CFD runs of `optimize --verify cfd`)."""
    return [Sample(**s) for s in json.loads(Path(path).read_text())] if Path(path).is_file() else []


def save_samples(samples: list[Sample], path: Path):
    from ..files import write_atomic

    write_atomic(Path(path), json.dumps([s.__dict__ for s in samples], indent=1, sort_keys=True) + "\n")


def sample_of(name: str, result) -> Sample:
    """A sample from a CFD `runner.RunResult`-shaped dict ({"case", "foils"})."""
    return Sample(name, result["case"], {f: dict(result["foils"][f]) for f in FOILS})


# --------------------------------------------------------------------------- base runs and features


def _case(sample: Sample):
    return case_for_model(case_from_dict(sample.case, f"sample {sample.name}"), "calibrated")


def features(sample: Sample) -> dict[str, np.ndarray]:
    """Foil -> the calibrated model's features (6,) of the sample's motion (as the model reads them)."""
    case = _case(sample)
    d = derive(case)
    return {f: cal.features(setup_of(case), motion_for(case, f, d))[0][0] for f in FOILS}


def base_metrics(sample: Sample, base: str) -> dict:
    """Foil -> metrics of the base model on the sample's case (its default options)."""
    return run_case(_case(sample), base).metrics


def ct_error(samples: list[Sample], runs: list[dict]) -> float:
    """rms relative C_T error, both foils, of model runs against the samples' CFD."""
    e = [runs[i][f]["thrust_coefficient"] / s.cfd[f]["thrust_coefficient"] - 1 for i, s in enumerate(samples) for f in FOILS]
    return float(np.sqrt(np.mean(np.square(e))))


# --------------------------------------------------------------------------- one Gaussian process


def fit_gp(x: np.ndarray, y: np.ndarray, names: list[str], used: tuple[str, ...]) -> dict:
    """A fitted GP of y over the `used` features of x (n, 6), as plain data (models.calibrated)."""
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.gaussian_process import GaussianProcessRegressor
    from threadpoolctl import threadpool_limits

    cols = [cal.FEATURES.index(n) for n in used]
    xs = np.asarray(x, dtype=float)[:, cols]
    lo, hi = xs.min(axis=0), xs.max(axis=0)
    nominal = np.array([cal.NOMINAL_SCALE[n] for n in used])
    varies = (hi - lo) > 1e-9 * nominal
    centre, scale = np.where(varies, 0.5 * (lo + hi), lo), np.where(varies, 0.5 * (hi - lo), nominal)
    bounds = np.array([LENGTH_BOUNDS if v else (1.0, 1.0) for v in varies])
    y_std = float(np.std(y)) or 1.0                      # as normalize_y scales (0: no scaling)
    floor = min((CFD_NOISE / y_std) ** 2, 0.5 * NOISE_MAX)
    k = cal.kernel(1.0, np.ones(len(used)), 2 * floor, (AMPLITUDE_BOUNDS, bounds, (floor, NOISE_MAX)))
    gp = GaussianProcessRegressor(k, normalize_y=True, n_restarts_optimizer=RESTARTS, random_state=SEED)
    with warnings.catch_warnings(), threadpool_limits(1):   # one BLAS thread: 7-40 points, many small solves
        warnings.simplefilter("ignore", ConvergenceWarning)
        gp.fit((xs - centre) / scale, y)
    p = gp.kernel_.get_params()
    return {"features": list(used), "x_centre": centre.tolist(), "x_scale": scale.tolist(),
            "amplitude": float(p["k1__k1__constant_value"]),
            "length_scale": np.atleast_1d(p["k1__k2__length_scale"]).astype(float).tolist(),
            "noise": float(p["k2__noise_level"]), "y_mean": float(np.mean(y)), "y_std": float(np.std(y)),
            "log_marginal_likelihood": float(gp.log_marginal_likelihood_value_),
            "points": list(names), "x_train": np.asarray(x, dtype=float).tolist(), "y_train": np.asarray(y).tolist()}


def fit_base(samples: list[Sample], feats: list[dict], runs: list[dict]) -> dict:
    """Foil -> target -> fitted GP of ln(CFD / base); a sample whose CFD and base values differ
    in sign (no log ratio) is left out of that target's fit (named in `left_out`)."""
    out = {}
    for foil in FOILS:
        used = cal.FEATURES if foil == "morphing" else cal.FEATURES[:-1]
        out[foil] = {}
        for target in cal.TARGETS:
            ratio = np.array([s.cfd[foil][target] / runs[i][foil][target] for i, s in enumerate(samples)])
            ok = np.isfinite(ratio) & (ratio > 0)
            entry = fit_gp(np.array([feats[i][foil] for i in np.flatnonzero(ok)]), np.log(ratio[ok]),
                           [samples[i].name for i in np.flatnonzero(ok)], used)
            entry["left_out"] = [samples[i].name for i in np.flatnonzero(~ok)]
            out[foil][target] = entry
    return out


# --------------------------------------------------------------------------- the calibration file


def fit(samples: list[Sample], bases: list[str] | None = None, source: str = "", progress=None,
        runs: dict | None = None) -> dict:
    """The calibration data (models.calibrated reads it): a fit for each base model (default: every
    fast 2D model), the default base (lowest C_T rms relative error) and each base's error.
    `runs` (base -> per-sample metrics) reuses base runs already made."""
    bases = bases or fast_models(two_dimensional=True)
    feats = [features(s) for s in samples]
    runs = dict(runs or {})
    for base in bases:
        if base not in runs:
            runs[base] = []
            for s in samples:
                runs[base].append(base_metrics(s, base))
                if progress:
                    progress()
    errors = {b: ct_error(samples, runs[b]) for b in bases}
    return {"format": FORMAT, "source": source, "samples": [s.name for s in samples],
            "features": list(cal.FEATURES), "targets": list(cal.TARGETS),
            "default_base": min(bases, key=lambda b: (errors[b], b)),
            "base_thrust_coefficient_rms_error": errors,
            "bases": {b: fit_base(samples, feats, runs[b]) for b in bases}}


def dumps(data: dict) -> str:
    """The calibration file's text (sorted keys, every float written exactly: a refit of the same
    samples gives the same bytes)."""
    return json.dumps(data, indent=1, sort_keys=True) + "\n"


# --------------------------------------------------------------------------- accuracy


def split(samples: list[Sample]) -> tuple[list[Sample], list[Sample]]:
    """(training, held out): the HOLDOUT of the samples whose names hash lowest (sha256), at least one."""
    ranked = sorted(samples, key=lambda s: hashlib.sha256(s.name.encode()).hexdigest())
    n = max(1, math.ceil(HOLDOUT * len(samples)))
    held = {s.name for s in ranked[:n]}
    return [s for s in samples if s.name not in held], [s for s in samples if s.name in held]


def predictions(fits: dict, feat: dict, base: dict) -> dict:
    """Foil -> target -> (calibrated value, ln-sigma) at one sample, from one base's fits."""
    out = {}
    for foil in FOILS:
        out[foil] = {}
        for target in cal.TARGETS:
            mu, s = cal.predict(fits[foil][target], feat[foil][None, :])
            out[foil][target] = (base[foil][target] * math.exp(mu[0]), float(s[0]))
    return out


def _scores(samples: list[Sample], preds: list[dict], runs: list[dict]) -> dict:
    """Errors of predictions against the samples' CFD: C_T (= thrust, same q) rms relative error
    (both foils), gain rms absolute error, power and peak vertical force rms relative errors, the
    base's own errors beside them, and the fraction of CFD values within +-1 and +-2 sigma."""
    rms = lambda v: float(np.sqrt(np.mean(np.square(v)))) if v else float("nan")  # noqa: E731
    out, z, z_gain = {}, [], []
    for key, target in (("thrust_coefficient", "mean_thrust_n"), ("mean_power_w", "mean_power_w"),
                        ("peak_vertical_n", "peak_vertical_n")):
        out[f"{key}_rms_error"] = rms([p[f][target][0] / s.cfd[f][target] - 1 for s, p in zip(samples, preds) for f in FOILS])
        out[f"base_{key}_rms_error"] = rms([r[f][target] / s.cfd[f][target] - 1 for s, r in zip(samples, runs) for f in FOILS])
    gains = []
    for s, p, r in zip(samples, preds, runs):
        cfd_gain = s.cfd["morphing"]["mean_thrust_n"] / s.cfd["symmetric"]["mean_thrust_n"]
        gain = p["morphing"]["mean_thrust_n"][0] / p["symmetric"]["mean_thrust_n"][0]
        sigma = math.hypot(p["morphing"]["mean_thrust_n"][1], p["symmetric"]["mean_thrust_n"][1])
        gains.append((gain - cfd_gain, r["morphing"]["mean_thrust_n"] / r["symmetric"]["mean_thrust_n"] - cfd_gain))
        z_gain.append(abs(math.log(cfd_gain / gain)) / sigma if gain * cfd_gain > 0 else math.inf)
        for f in FOILS:
            for t in cal.TARGETS:
                value, sig = p[f][t]
                ratio = s.cfd[f][t] / value
                z.append(abs(math.log(ratio)) / sig if ratio > 0 else math.inf)
    out["thrust_gain_rms_error"] = rms([g[0] for g in gains])
    out["base_thrust_gain_rms_error"] = rms([g[1] for g in gains])
    for k in (1, 2):
        out[f"within_{k}_sigma"] = float(np.mean(np.array(z) <= k)) if z else float("nan")
        out[f"gain_within_{k}_sigma"] = float(np.mean(np.array(z_gain) <= k)) if z_gain else float("nan")
    out["points"] = [s.name for s in samples]
    out["values"] = len(z)
    return out


def leave_one_out(samples: list[Sample], feats: list[dict], runs: list[dict]) -> list[dict]:
    """`predictions` at each sample from a fit (hyperparameters included) to all the others."""
    out = []
    for i in range(len(samples)):
        keep = [j for j in range(len(samples)) if j != i]
        fits = fit_base([samples[j] for j in keep], [feats[j] for j in keep], [runs[j] for j in keep])
        out.append(predictions(fits, feats[i], runs[i]))
    return out


def accuracy(samples: list[Sample], base: str, runs: list[dict] | None = None) -> dict:
    """Leave-one-out (every sample, each left out of its own fit, hyperparameters refitted) and
    held-out (a fit on the training split, scored on the held-out split) errors of the calibrated
    `base`; with each sample's predictions for the parity plot."""
    feats = [features(s) for s in samples]
    runs = runs or [base_metrics(s, base) for s in samples]
    loo = leave_one_out(samples, feats, runs)
    train, held = split(samples)
    ti = [samples.index(s) for s in train]
    hi = [samples.index(s) for s in held]
    fits = fit_base(train, [feats[j] for j in ti], [runs[j] for j in ti])
    held_preds = [predictions(fits, feats[j], runs[j]) for j in hi]
    table = lambda idx, preds: [{"point": samples[j].name, "cfd": samples[j].cfd, "base": runs[j],  # noqa: E731
                                 "calibrated": {f: {t: list(p[f][t]) for t in cal.TARGETS} for f in FOILS}}
                                for j, p in zip(idx, preds)]
    return {"base": base, "samples": len(samples),
            "leave_one_out": _scores(samples, loo, runs),
            "held_out": _scores(held, held_preds, [runs[j] for j in hi]),
            "parity": {"leave_one_out": table(range(len(samples)), loo), "held_out": table(hi, held_preds)}}

