"""Motion optimisation: maximise a metric of one foil over case fields with bounds and
constraints, by scipy's differential evolution (vectorised: a whole population is one
batch through a sweep executor) followed by a bounded Nelder-Mead polish.

    maximise J(x) = sum_k w_k m_k(x)          (one metric: w = 1)
    subject to alpha_max <= A, max|F_v| <= V, 2 pi f h0 <= W   (each optional)

Constraints enter as a penalty |J_ref| * P * sum(max(0, g_i / limit_i)) with P = 100 and
J_ref the objective of the base case; an invalid point (e.g. unreachable alpha_max)
scores |J_ref| * 1e4 below it. File format: docs/sweeps.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import optimize as so

from .case import read_toml
from .errors import InputError, reject_unknown
from .sweep.evaluate import Points, evaluate
from .sweep.executors import InProcess
from .sweep.spec import case_data

ALIASES = {"thrust": "mean_thrust_n", "efficiency": "efficiency", "thrust_gain": "thrust_gain"}
CONSTRAINTS = ("alpha_max_deg", "peak_vertical_n", "heave_speed")
SETTINGS = {"objective", "foil", "seed", "maxiter", "popsize", "tol", "polish", "chunk_size"}
PENALTY, INVALID = 100.0, 1e4


@dataclass
class Problem:
    base: dict
    variables: dict[str, tuple[float, float]]
    weights: dict[str, float]
    foil: str = "morphing"
    constraints: dict[str, float] = field(default_factory=dict)
    seed: int = 0
    maxiter: int = 30
    popsize: int = 12
    tol: float = 1e-6
    polish: bool = True
    chunk_size: int = 64


def _metric_names() -> set[str]:
    from .metrics import KEYS

    return set(KEYS) | {"thrust_gain"}


def problem_from_dict(data: dict, source: str = "optimize") -> Problem:
    reject_unknown(data, {"optimize", "base", "variables", "constraints"}, source)
    opt = data.get("optimize", {})
    reject_unknown(opt, SETTINGS, source, "optimize")
    objective = opt.get("objective", "thrust")
    names = _metric_names()
    if isinstance(objective, str):
        if ALIASES.get(objective, objective) not in names:
            raise InputError(f"{source}: optimize.objective: {objective!r}; allowed: thrust, efficiency, "
                             "thrust_gain, a metric name, or a table of weights {metric = weight}")
        weights = {ALIASES.get(objective, objective): 1.0}
    elif isinstance(objective, dict) and objective:
        weights = {ALIASES.get(k, k): v for k, v in objective.items()}
        for k, w in weights.items():
            if k not in names or not isinstance(w, (int, float)) or not math.isfinite(w):
                raise InputError(f"{source}: optimize.objective.{k}: needs a known metric and a finite weight")
    else:
        raise InputError(f"{source}: optimize.objective: must be a metric name or a table of weights")
    foil = opt.get("foil", "morphing")
    if foil not in ("symmetric", "morphing"):
        raise InputError(f"{source}: optimize.foil: {foil!r}; allowed: symmetric, morphing")
    variables = {}
    for path, b in data.get("variables", {}).items():
        ok = isinstance(b, list) and len(b) == 2 and all(isinstance(v, (int, float)) for v in b) and b[0] < b[1]
        if not ok or len(path.split(".")) != 2:
            raise InputError(f"{source}: variables.{path}: must be TABLE.KEY = [low, high] with low < high")
        variables[path] = (float(b[0]), float(b[1]))
    if not variables:
        raise InputError(f"{source}: variables: give at least one, e.g. \"motion.strouhal\" = [0.1, 0.6]")
    constraints = {}
    for k, v in data.get("constraints", {}).items():
        if k not in CONSTRAINTS or not isinstance(v, (int, float)) or not v > 0:
            raise InputError(f"{source}: constraints.{k}: allowed keys {', '.join(CONSTRAINTS)}, each a positive upper bound")
        constraints[k] = float(v)
    ints = {"seed": (0, 2**31), "maxiter": (1, 10000), "popsize": (2, 1000), "chunk_size": (1, 100000)}
    for k, (lo, hi) in ints.items():
        v = opt.get(k, getattr(Problem, k))
        if not isinstance(v, int) or isinstance(v, bool) or not lo <= v <= hi:
            raise InputError(f"{source}: optimize.{k}: must be an integer in [{lo}, {hi}] (got {v!r})")
    tol = opt.get("tol", 1e-6)
    if not isinstance(tol, (int, float)) or not tol > 0:
        raise InputError(f"{source}: optimize.tol: must be a positive number")
    from .case import case_from_dict

    base = data.get("base", {})
    case_from_dict(base, f"{source}: base")
    return Problem(base=base, variables=variables, weights=weights, foil=foil, constraints=constraints,
                   seed=opt.get("seed", 0), maxiter=opt.get("maxiter", 30), popsize=opt.get("popsize", 12),
                   tol=float(tol), polish=bool(opt.get("polish", True)), chunk_size=opt.get("chunk_size", 64))


def load_problem(path: str | Path) -> Problem:
    return problem_from_dict(read_toml(path, "optimisation file"), str(path))


def _value(res: dict, name: str, foil: str) -> np.ndarray:
    return res["thrust_gain"] if name == "thrust_gain" else res[f"{foil}.{name}"]


def constraint_values(res: dict, foil: str) -> dict[str, np.ndarray]:
    """alpha_max (deg), peak |vertical| of the foil (N), max heave speed 2 pi f h0 (m/s)."""
    return {"alpha_max_deg": res["alpha_max_deg"], "peak_vertical_n": res[f"{foil}.peak_vertical_n"],
            "heave_speed": 2 * np.pi * res["frequency_hz"] * res["heave_amplitude_m"]}


def objective(problem: Problem, res: dict) -> np.ndarray:
    """J = sum_k w_k m_k at each point of an `evaluate` result."""
    return sum(w * _value(res, k, problem.foil) for k, w in problem.weights.items())


def feasible(problem: Problem, res: dict) -> bool:
    """Whether the first point of `res` ran and meets every constraint (to round-off)."""
    cons = {k: float(v[0]) for k, v in constraint_values(res, problem.foil).items()}
    return bool(res["error"][0] == "" and all(cons[k] <= lim * (1 + 1e-9) for k, lim in problem.constraints.items()))


class Evaluator:
    """Vectorised objective: (n_var, S) candidates -> (S,) values to minimise."""

    def __init__(self, problem: Problem, executor=None):
        self.p, self.executor = problem, executor or InProcess()
        self.paths = list(problem.variables)
        self.evaluations = 0
        base = evaluate(Points(problem.base, {}))
        j = self.objective(base)[0]
        self.scale = abs(j) if np.isfinite(j) and j != 0 else 1.0

    def objective(self, res: dict) -> np.ndarray:
        return objective(self.p, res)

    def results(self, x: np.ndarray) -> dict:
        x = np.asarray(x, float)   # (n_var, S)
        size, n = self.p.chunk_size, x.shape[1]
        parts = self.executor.map(evaluate, [Points(self.p.base, {p: row[i:i + size] for p, row in zip(self.paths, x)})
                                             for i in range(0, n, size)])
        self.evaluations += n
        return {k: np.concatenate([r[k] for r in parts]) for k in parts[0]}

    def penalised(self, res: dict) -> np.ndarray:
        j = self.objective(res)
        g = sum(np.maximum(0.0, (constraint_values(res, self.p.foil)[k] - lim) / lim)
                for k, lim in self.p.constraints.items())
        bad = (res["error"] != "") | ~np.isfinite(j)
        value = -np.where(bad, 0.0, j) + self.scale * PENALTY * g
        return np.where(bad, self.scale * INVALID, np.nan_to_num(value, nan=self.scale * INVALID))

    def __call__(self, x):
        return self.penalised(self.results(x))


def run(problem: Problem, executor=None, progress=None) -> dict:
    """Differential evolution then a local polish; returns the optimum and its history."""
    ev = Evaluator(problem, executor)
    bounds = [problem.variables[p] for p in ev.paths]
    history = []

    def callback(intermediate_result):
        history.append({"generation": len(history) + 1, "objective": float(-intermediate_result.fun),
                        "x": dict(zip(ev.paths, map(float, intermediate_result.x))), "evaluations": ev.evaluations})
        if progress:
            progress(len(history), problem.maxiter)

    de = so.differential_evolution(ev, bounds, seed=problem.seed, maxiter=problem.maxiter,
                                   popsize=problem.popsize, tol=problem.tol, polish=False,
                                   vectorized=True, updating="deferred", callback=callback)
    x, fun = de.x, de.fun
    if problem.polish:
        local = so.minimize(lambda v: float(ev(v[:, None])[0]), x, method="Nelder-Mead", bounds=bounds,
                            options={"maxfev": 200 * len(bounds), "xatol": 1e-6, "fatol": 1e-12 * ev.scale})
        history.append({"generation": "polish", "objective": float(-min(local.fun, fun)),
                        "x": dict(zip(ev.paths, map(float, local.x if local.fun < fun else x))),
                        "evaluations": ev.evaluations})
        if local.fun < fun:
            x, fun = local.x, local.fun
    res = ev.results(x[:, None])
    cons = {k: float(v[0]) for k, v in constraint_values(res, problem.foil).items()}
    return {"variables": dict(zip(ev.paths, map(float, x))), "objective": float(-fun),
            "weights": problem.weights, "foil": problem.foil,
            "feasible": feasible(problem, res),
            "constraints": {k: {"value": cons[k], "limit": problem.constraints.get(k)} for k in CONSTRAINTS},
            "derived": {k: float(res[k][0]) for k in ("frequency_hz", "strouhal", "theta0_deg",
                                                       "alpha_max_deg", "reynolds", "heave_amplitude_m")},
            "foils": {f: {k.split(".", 1)[1]: float(v[0]) for k, v in res.items() if k.startswith(f + ".")}
                      for f in ("symmetric", "morphing")},
            "thrust_gain": float(res["thrust_gain"][0]), "error": str(res["error"][0]),
            "evaluations": ev.evaluations, "history": history,
            "case": case_data(problem.base, dict(zip(ev.paths, map(float, x))))}


def convergence_figure(result: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    gens = [h for h in result["history"] if h["generation"] != "polish"]
    fig, ax = plt.subplots(figsize=(5, 3.4), constrained_layout=True)
    ax.plot([h["evaluations"] for h in gens], [h["objective"] for h in gens], "o-", ms=3, label="differential evolution")
    polish = [h for h in result["history"] if h["generation"] == "polish"]
    if polish:
        ax.plot(polish[0]["evaluations"], polish[0]["objective"], "r*", ms=12, label="after polish")
    ax.set_xlabel("evaluations")
    ax.set_ylabel("best objective")
    ax.set_title(f"{result['foil']} foil: " + " + ".join(f"{w:g} {k}" for k, w in result["weights"].items()))
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
