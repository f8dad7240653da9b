"""Measured dynamic-stall loops of aerofoils pitching about c/4, and a model's errors on them.

Data in data/dynamic_stall/ (second-hand, digitised by others; every file keeps its source
header lines):
- McAlister, Pucci, McCroskey & Carr (1982), NASA TM 84245 Vol. 2: NACA 0012, Cl and Cd
  (pressure-integrated) against the phase omega t of alpha = mean + amp sin(omega t), k = omega c / 2U
  in the file name; digitised by L. Pla Olea (github.com/laurapla/dynamic-stall-data). Mach and
  Re are not in the files: assumed Re = 4e6 (M = 0.3 in the 7 x 10 ft tunnel, c = 0.61 m),
  compressibility neglected.
- NACA 0015, Re = 1.48e6, k = 0.077 (U = 40.4 m/s, c = 0.55 m: M = 0.12): Cl, Cdp, Cm against the
  measured alpha over one cycle sampled uniformly in time (kept in an OpenFAST UA test folder);
  mean, amplitude and phase are fitted to the measured alpha.
Each loop is run through a model on the NeuralFoil polar of its section at its Re (pure pitch
about c/4, alpha = mean + amp sin(phase)) and compared at the measured phases; the NACA 0015
loops also on the static table that OpenFAST's UA tests use for them (SUPPLIED_POLARS), which
separates the model's error from the polar's.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from functools import lru_cache
from importlib import resources

import numpy as np

DATA = "data/dynamic_stall"
MCALISTER_RE = 4.0e6
NACA0015_RE = 1.48e6
DEEP_MARGIN_DEG = 5.0     # deep stall: alpha_max at least this far past the polar's static stall
COEFFICIENTS = ("cl", "cd", "cm")
TARGET = {"cl": 0.2, "cd": 0.08, "cm": 0.06}   # rms targets on the deep-stall loops
STEPS = 720
SUPPLIED_POLARS = {"NACA0015": "openfast_UA_NACA0015_static_polar.csv"}   # static tables the tests came with
ON_SUPPLIED_POLAR = " on the supplied polar"
LAGGED_ANGLE = "dynamic-stall, lagged-angle onset"
#: What each loop is run through: name -> (registered model, its case-table options).
RUNS = {"dynamic-stall": ("dynamic-stall", {}), "quasi-steady": ("quasi-steady", {}),
        LAGGED_ANGLE: ("dynamic-stall", {"onset": "lagged-angle"})}
SHORT = {"dynamic-stall": "DS", "quasi-steady": "QS", LAGGED_ANGLE: "DSa"}
SHORT.update({name + ON_SUPPLIED_POLAR: short + "*" for name, short in SHORT.items()})
STYLES = (("dynamic-stall", "r-"), ("quasi-steady", "b--"), ("dynamic-stall" + ON_SUPPLIED_POLAR, "g-"),
          ("quasi-steady" + ON_SUPPLIED_POLAR, "c--"), (LAGGED_ANGLE + ON_SUPPLIED_POLAR, "m-"))


@dataclass(frozen=True)
class Loop:
    """One measured cycle: alpha = mean + amplitude sin(phase); measured[coef] = (phase, value)."""

    key: str
    section: str
    reynolds: float
    mean_deg: float
    amplitude_deg: float
    k: float
    source: str
    measured: dict = field(default_factory=dict)

    @property
    def label(self) -> str:
        """Section, alpha range and k as the source writes it (two McAlister frames share k = 0.099)."""
        k = self.key.rsplit("_", 1)[-1].replace("p", ".") if self.key.startswith("mcalister") else f"{self.k:g}"
        return f"{self.section} {self.mean_deg:.3g} +- {self.amplitude_deg:.3g} deg, k = {k}"

    @property
    def alpha_max_deg(self) -> float:
        return self.mean_deg + self.amplitude_deg


def data_files():
    """The packaged loop files (CSV with their source header lines)."""
    return sorted((f for f in resources.files("flapfoil").joinpath(DATA).iterdir() if f.name.endswith(".csv")),
                  key=lambda f: f.name)


def _table(text: str) -> np.ndarray:
    rows = [line for line in text.splitlines() if line and not line.startswith("#")]
    return np.array([[float(x) for x in r.split(",")] for r in rows[1:]])


def _mcalister() -> list[Loop]:
    groups: dict[str, dict] = {}
    for f in data_files():
        m = re.fullmatch(r"NACA0012_t_(CL|CD)_(\d+)_(\d+)_(\dp\d+)\.csv", f.name)
        if m:
            d = _table(f.read_text())
            groups.setdefault("_".join(m.groups()[1:]), {})[m[1].lower()] = (np.radians(d[:, 0]), d[:, 1])
    loops = []
    for key, measured in groups.items():
        mean, amp, k = key.split("_")
        loops.append(Loop(f"mcalister_{key}", "NACA0012", MCALISTER_RE, float(mean), float(amp),
                          float(k.replace("p", ".")), "McAlister et al. (1982), NASA TM 84245; digitised "
                          "by L. Pla Olea", measured))
    return sorted(loops, key=lambda lp: (lp.mean_deg, lp.amplitude_deg, lp.k, lp.key))


def _naca0015() -> list[Loop]:
    loops = []
    for f in data_files():
        m = re.fullmatch(r"openfast_UA_NACA0015_\d+_mean(\d+)_amp(\d+)_k([\d.]+)\.csv", f.name)
        if not m:
            continue
        d = _table(f.read_text())
        n = d.shape[0]
        phase = 2 * np.pi * np.arange(n) / n        # one cycle, uniform in time
        basis = np.stack([np.ones(n), np.sin(phase), np.cos(phase)], axis=1)
        (mean, s, c), *_ = np.linalg.lstsq(basis, d[:, 0], rcond=None)
        phase = phase + math.atan2(c, s)            # alpha = mean + amp sin(phase)
        measured = {k: (phase, d[:, i]) for i, k in enumerate(COEFFICIENTS, start=1)}
        loops.append(Loop(f"naca0015_{m[1]}_{m[2]}", "NACA0015", NACA0015_RE, float(mean), float(math.hypot(s, c)),
                          float(m[3]), "NACA 0015 experiment kept in OpenFAST's UA test folder "
                          "(Damiani, Hayman & Jonkman 2016)", measured))
    return loops


@lru_cache(maxsize=1)
def load_loops() -> tuple[Loop, ...]:
    """Every packaged loop: McAlister NACA 0012 (Cl, Cd), then NACA 0015 (Cl, Cd, Cm)."""
    return tuple(_mcalister() + _naca0015())


@lru_cache(maxsize=4)
def polars_for(section: str, reynolds: float):
    """NeuralFoil polar table of one symmetric section at one Re (flapfoil's polar pipeline)."""
    from ..polars import Polars, build_table
    from ..sections import MorphingFamily

    return Polars(build_table(MorphingFamily.from_names(section, section), [reynolds]), reynolds)


@lru_cache(maxsize=4)
def supplied_polars_for(section: str, reynolds: float):
    """The static table packaged with a section's loops (SUPPLIED_POLARS), as a polar table."""
    from ..polars import Polars
    from ..polars.csv_source import load_csv_table
    from ..sections import MorphingFamily

    with resources.as_file(resources.files("flapfoil").joinpath(DATA, SUPPLIED_POLARS[section])) as path:
        return Polars(load_csv_table(str(path), MorphingFamily.from_names(section, section)), reynolds)


def static_stall_deg(polars) -> float:
    """The polar's static stall angle (largest Cl in the source's range), deg."""
    from ..stall_constants import family_constants

    levels, consts = family_constants(polars)
    return math.degrees(consts[levels.size // 2].alpha_ss_pos)


def is_deep(loop: Loop) -> bool:
    """Deep stall: alpha_max at least DEEP_MARGIN_DEG past the polar's static stall angle."""
    return loop.alpha_max_deg >= static_stall_deg(polars_for(loop.section, loop.reynolds)) + DEEP_MARGIN_DEG


def phase_grid(steps: int = STEPS) -> np.ndarray:
    """The phases 2 pi n / steps of one sampled cycle."""
    return 2 * np.pi * np.arange(steps) / steps


def pairwise_rms(curves) -> np.ndarray:
    """rms of curve i - curve j over their common samples, for every pair (curves along axis 0)."""
    curves = np.asarray(curves)
    return np.sqrt(np.mean((curves[:, None] - curves[None]) ** 2, axis=-1))


def pitch_motion(loops, steps: int = STEPS):
    """Pure pitch about c/4 at U = 1 m/s, c = 1 m, one cycle per loop (cases along axis 0)."""
    from ..kinematics import MotionParameters, sample_motion

    k = np.array([lp.k for lp in loops])
    zeros = np.zeros_like(k)
    p = MotionParameters(speed=np.ones_like(k), frequency=k / np.pi, heave_amplitude=zeros,
                         pitch_amplitude=-np.radians([lp.amplitude_deg for lp in loops]), heave_phase=zeros,
                         schedule="none", pitch_bias=-np.radians([lp.mean_deg for lp in loops]))
    return sample_motion(p, steps, cycles=1)


def simulate_loops(loops, model: str, steps: int = STEPS, polars=polars_for, options: dict | None = None) -> list:
    """History of each loop (one cycle, phase 2 pi n / steps) through a registered model on
    polars(section, reynolds), with `options` in its case table (a model without one takes none)."""
    from .. import models
    from ..case import Setup
    from ..extensions import TABLES

    out: list = [None] * len(loops)
    model = models.resolve(model)
    table = model.options_table
    options = TABLES[table](**(options or {})) if table else None
    for key in sorted({(lp.section, lp.reynolds) for lp in loops}):
        idx = [i for i, lp in enumerate(loops) if (lp.section, lp.reynolds) == key]
        setup = Setup(density=1.0, viscosity=1.0 / key[1], chord=1.0, span=1.0, pivot=0.25, options=options)
        h = model.simulate(setup, pitch_motion([loops[i] for i in idx], steps), polars(*key))
        for j, i in enumerate(idx):
            out[i] = {"phase": phase_grid(steps), "alpha": h.alpha[j],
                      **{c: getattr(h, c)[j] for c in COEFFICIENTS}}
    return out


def rms_errors(loop: Loop, curve: dict) -> dict[str, float]:
    """rms of model - measurement at the measured phases, per measured coefficient."""
    out = {}
    for coef, (phase, value) in loop.measured.items():
        model = np.interp(np.mod(phase, 2 * np.pi), curve["phase"], curve[coef], period=2 * np.pi)
        out[coef] = float(np.sqrt(np.mean((model - value) ** 2)))
    return out


REPEAT_K_TOLERANCE = 0.06   # frames of one nominal motion whose k differ by at most 6 %


def repeat_groups(loops) -> list[tuple[Loop, ...]]:
    """Frames that repeat one nominal motion: same section, mean and amplitude, k within
    REPEAT_K_TOLERANCE of the group's lowest (two or more frames per group)."""
    groups: list[list[Loop]] = []
    for lp in sorted(loops, key=lambda x: (x.section, x.mean_deg, x.amplitude_deg, x.k)):
        first = groups[-1][0] if groups else None
        if first is not None and (first.section, first.mean_deg, first.amplitude_deg) == (
                lp.section, lp.mean_deg, lp.amplitude_deg) and lp.k <= first.k * (1 + REPEAT_K_TOLERANCE):
            groups[-1].append(lp)
        else:
            groups.append([lp])
    return [tuple(g) for g in groups if len(g) > 1]


def on_phase_grid(loop: Loop, coef: str, steps: int = STEPS) -> np.ndarray:
    """Measured coefficient interpolated (periodic) on the phases 2 pi n / steps."""
    phase, value = loop.measured[coef]
    phase = np.mod(phase, 2 * np.pi)
    order = np.argsort(phase)
    return np.interp(phase_grid(steps), phase[order], value[order], period=2 * np.pi)


@dataclass(frozen=True)
class Repeatability:
    """How far repeated frames of one nominal motion lie from each other (one coefficient).

    pairwise[i, j]: rms of frame i - frame j over the cycle (uniform phase grid). By the triangle
    inequality no single prediction p has rms(p - frame i) and rms(p - frame j) both below
    pairwise[i, j] / 2: `bound` is that floor for the most distant pair. about_mean[i]: rms of the
    frames' mean curve against frame i at its measured phases (the metric of rms_errors)."""

    frames: tuple
    coef: str
    pairwise: np.ndarray
    about_mean: np.ndarray

    @property
    def bound(self) -> float:
        return float(np.max(self.pairwise)) / 2.0


def repeatability(frames, coef: str, steps: int = STEPS) -> Repeatability:
    grid = np.array([on_phase_grid(lp, coef, steps) for lp in frames])
    mean_curve = {"phase": phase_grid(steps), coef: grid.mean(axis=0)}
    about_mean = np.array([rms_errors(replace(lp, measured={coef: lp.measured[coef]}), mean_curve)[coef]
                           for lp in frames])
    return Repeatability(tuple(frames), coef, pairwise_rms(grid), about_mean)


@dataclass
class LoopResult:
    loop: Loop
    deep: bool
    curves: dict      # model name -> curve dict
    rms: dict         # model name -> {coef: rms}


def compare(runs=tuple(RUNS), steps: int = STEPS) -> list[LoopResult]:
    """Every packaged loop through each of `runs` (names of RUNS), with the rms errors; loops with a
    supplied static polar (SUPPLIED_POLARS) also on it, under the run's name + ON_SUPPLIED_POLAR."""
    loops = load_loops()
    results = []
    curves = {m: simulate_loops(loops, RUNS[m][0], steps, options=RUNS[m][1]) for m in runs}
    with_table = [lp for lp in loops if lp.section in SUPPLIED_POLARS]
    on_table = {m: dict(zip((lp.key for lp in with_table),
                            simulate_loops(with_table, RUNS[m][0], steps, supplied_polars_for, RUNS[m][1])))
                for m in runs}
    for i, lp in enumerate(loops):
        c = {m: curves[m][i] for m in runs}
        c.update({m + ON_SUPPLIED_POLAR: on_table[m][lp.key] for m in runs if lp.key in on_table[m]})
        results.append(LoopResult(lp, is_deep(lp), c, {m: rms_errors(lp, cu) for m, cu in c.items()}))
    return results


def mean_per_coefficient(rms: list[dict]) -> dict[str, float]:
    """Mean of rms_errors' dicts, per coefficient measured on any of them."""
    return {c: float(np.mean(v)) for c in COEFFICIENTS if (v := [r[c] for r in rms if c in r])}


def deep_mean_rms(results, run: str) -> dict[str, float]:
    """Mean rms of `run` over the deep-stall loops, per coefficient measured on any of them."""
    return mean_per_coefficient([r.rms[run] for r in results if r.deep and run in r.rms])


#: L&B time constants changed one at a time ([dynamic_stall] keys), for docs/dynamic_stall.md's
#: tuning table; the first entry keeps the literature values.
TIME_CONSTANT_CHANGES = {"none (literature values)": {}, "`t_f` 3 -> 6": {"t_f": 6.0},
                         "`t_f` 3 -> 12": {"t_f": 12.0}, "`t_v` 6 -> 12": {"t_v": 12.0},
                         "`t_vl` 7 -> 11": {"t_vl": 11.0}}


def mean_rms(loops, polars=polars_for, options: dict | None = None, model: str = "dynamic-stall") -> dict[str, float]:
    """Mean rms per coefficient of `model` (case-table `options`) over `loops` on polars(section, re)."""
    curves = simulate_loops(loops, model, polars=polars, options=options)
    return mean_per_coefficient([rms_errors(lp, c) for lp, c in zip(loops, curves)])


def summary(results) -> dict:
    """Per coefficient over the deep-stall loops: worst rms of each model and how many loops meet
    the target."""
    deep = [r for r in results if r.deep]
    out = {}
    for coef in COEFFICIENTS:
        rows = [r for r in deep if coef in r.loop.measured]
        if rows:
            out[coef] = {"loops": len(rows), "target": TARGET[coef],
                         "met": sum(r.rms["dynamic-stall"][coef] <= TARGET[coef] for r in rows),
                         "below_quasi_steady": sum(r.rms["dynamic-stall"][coef] < r.rms["quasi-steady"][coef]
                                                   for r in rows),
                         **{f"worst_{m}": max(r.rms[m][coef] for r in rows) for m in ("dynamic-stall", "quasi-steady")}}
    return out


def report_lines(results, figure_name: str) -> list[str]:
    """Markdown section of the validation report: the rms table per loop and the figure."""
    polars_ss = {(r.loop.section, r.loop.reynolds): static_stall_deg(polars_for(r.loop.section, r.loop.reynolds))
                 for r in results}
    lines = ["## Dynamic stall: measured loops", "",
             "Pure pitch about c/4, alpha = mean + amp sin(omega t), each loop through `dynamic-stall` and",
             "`quasi-steady` on the same NeuralFoil polar of the section at the experiment's Re (compressibility",
             "neglected). Data second-hand (digitised; sources in `src/flapfoil/data/dynamic_stall/`).",
             f"Deep stall: alpha_max at least {DEEP_MARGIN_DEG:g} deg past the polar's static stall angle ("
             + ", ".join(f"{s} Re {re:.3g}: {a:g} deg" for (s, re), a in sorted(polars_ss.items())) + ").",
             "Targets on the deep-stall loops: rms " + ", ".join(f"{c} <= {t:g}" for c, t in TARGET.items()) + ".", "",
             f"![dynamic-stall loops]({figure_name})", "",
             "| loop | Re | alpha_max [deg] | deep | rms Cl DS / QS | rms Cd DS / QS | rms Cm DS / QS |",
             "|---|---|---|---|---|---|---|"]
    for r in results:
        cells = []
        for coef in COEFFICIENTS:
            if coef not in r.loop.measured:
                cells.append("not measured")
                continue
            ds, qs = r.rms["dynamic-stall"][coef], r.rms["quasi-steady"][coef]
            mark = "" if not r.deep else (" (target met)" if ds <= TARGET[coef] else " (target missed)")
            cells.append(f"{ds:.3f} / {qs:.3f}{mark}")
        lines.append(f"| {r.loop.label} | {r.loop.reynolds:.3g} | {r.loop.alpha_max_deg:.1f} | "
                     f"{'yes' if r.deep else 'no'} | " + " | ".join(cells) + " |")
    lines += ["", "| coefficient (deep loops) | target | loops meeting it | DS below QS | worst DS | worst QS |",
              "|---|---|---|---|---|---|"]
    for coef, s in summary(results).items():
        lines.append(f"| {coef} | {s['target']:g} | {s['met']} of {s['loops']} | {s['below_quasi_steady']} of "
                     f"{s['loops']} | {s['worst_dynamic-stall']:.3f} | {s['worst_quasi-steady']:.3f} |")
    return lines + [""] + supplied_polar_lines(results) + repeatability_lines(results)


def supplied_polar_lines(results) -> list[str]:
    """Markdown: the loops that came with a static table (SUPPLIED_POLARS), every run of RUNS on it
    against the same on NeuralFoil's polar, and each run's mean rms over the deep loops."""
    rows = [r for r in results if "dynamic-stall" + ON_SUPPLIED_POLAR in r.rms]
    if not rows:
        return []
    runs = [m for m in RUNS if m in rows[0].rms]
    shorts = lambda suffix: " / ".join(SHORT[m + suffix] for m in runs)  # noqa: E731
    lines = ["### On the static polar supplied with the loops", "",
             "The NACA 0015 loops came with the static table that OpenFAST's UA tests run them on (`"
             + "`, `".join(SUPPLIED_POLARS.values()) + "`; second-hand, origin not stated). The same models on it",
             f"({shorts(ON_SUPPLIED_POLAR)}) against NeuralFoil's polar ({shorts('')}) separate the model's error from "
             f"the polar's; {SHORT[LAGGED_ANGLE]}: dynamic stall with Sheng et al.'s lagged-angle onset "
             "(`[dynamic_stall] onset = \"lagged-angle\"`).", "",
             f"| loop | coefficient | {shorts(ON_SUPPLIED_POLAR)} (supplied polar) | {shorts('')} (NeuralFoil) | target |",
             "|---|---|---|---|---|"]
    for r in rows:
        for coef in (c for c in COEFFICIENTS if c in r.loop.measured):
            cells = [" / ".join(f"{r.rms[m + suffix][coef]:.3f}" for m in runs) for suffix in (ON_SUPPLIED_POLAR, "")]
            lines.append(f"| {r.loop.label} | {coef} | {cells[0]} | {cells[1]} | {TARGET[coef]:g} |")
    lines += ["", "| run | mean rms over the deep loops on NeuralFoil's polars (" + ", ".join(COEFFICIENTS) + ") |",
              "|---|---|"]
    for m in runs:
        lines.append(f"| {m} ({SHORT[m]}) | " + " / ".join(f"{x:.3f}" for x in deep_mean_rms(results, m).values())
                     + " |")
    return lines + [""]


def repeatability_lines(results, model: str = "dynamic-stall") -> list[str]:
    """Markdown: how far repeated frames of one nominal motion lie apart, against the targets and
    the model's errors on them (Repeatability)."""
    by_key = {r.loop.key: r for r in results}
    groups = [g for g in repeat_groups([r.loop for r in results]) if all(lp.key in by_key for lp in g)]
    if not groups:
        return []
    lines = ["### Repeatability of the measurements", "",
             f"Frames that repeat one nominal motion (same section, mean and amplitude, k within "
             f"{100 * REPEAT_K_TOLERANCE:g} %) differ from each other. By the triangle inequality no single prediction",
             "comes closer (rms over the cycle) than half the largest frame-to-frame difference to both frames of that "
             "pair: that floor, against the targets, is the best any model of (mean, amplitude, k) can do on the group.",
             "", f"| frames (k) | deep | coefficient | largest frame-to-frame rms | floor for any prediction (target) | "
             f"frames' mean curve against each frame | {model} against each frame | {model}'s own spread over the k |",
             "|---|---|---|---|---|---|---|---|"]
    for g in groups:
        deep = by_key[g[0].key].deep
        for coef in (c for c in COEFFICIENTS if all(c in lp.measured for lp in g)):
            rep = repeatability(g, coef)
            own = [by_key[lp.key].curves[model][coef] for lp in g]
            spread = float(pairwise_rms(own).max())
            cells = (", ".join(lp.label.rsplit("= ", 1)[-1] for lp in g), "yes" if deep else "no", coef,
                     f"{np.max(rep.pairwise):.3f}", f"{rep.bound:.3f} ({TARGET[coef]:g})",
                     " / ".join(f"{x:.3f}" for x in rep.about_mean),
                     " / ".join(f"{by_key[lp.key].rms[model][coef]:.3f}" for lp in g), f"{spread:.3f}")
            lines.append(f"| {g[0].section} {g[0].mean_deg:g} +- {g[0].amplitude_deg:g} deg, k = " + " | ".join(cells)
                         + " |")
    return lines + [""]


def figure(results, path, columns: int = 1):
    """Loops against alpha: measured points and the runs of STYLES (dynamic stall red, quasi-steady
    blue dashed; on a supplied polar green, cyan dashed, lagged-angle onset magenta), rms of each in
    the titles; one row of (Cl, Cd, Cm) per loop, `columns` loops side by side."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = -(-len(results) // columns)
    fig, axes = plt.subplots(rows, 3 * columns, figsize=(3.4 * 3 * columns, 2.3 * rows), squeeze=False)
    for n, r in enumerate(results):
        for j, coef in enumerate(COEFFICIENTS):
            ax = axes[n // columns, 3 * (n % columns) + j]
            measured = coef in r.loop.measured
            if measured:
                phase, value = r.loop.measured[coef]
                ax.plot(r.loop.mean_deg + r.loop.amplitude_deg * np.sin(phase), value, "k.", ms=2.5,
                        label="measured")
            for model, style in ((m, st) for m, st in STYLES if m in r.curves):
                cu = r.curves[model]
                closed = np.append(np.arange(cu["phase"].size), 0)
                ax.plot(np.degrees(cu["alpha"][closed]), cu[coef][closed], style, lw=1, label=model)
            shown = [f"{SHORT[m]} {r.rms[m][coef]:.3f}" for m, _ in STYLES if m in r.rms] if measured else []
            rms = "\n".join("  ".join(shown[i:i + 3]) for i in range(0, len(shown), 3)) or "not measured"
            ax.set_title((f"{r.loop.label}{' (deep)' if r.deep else ''}\n" if j == 0 else "")
                         + f"{coef} rms: {rms}", fontsize=7, loc="left")
            ax.tick_params(labelsize=6)
            ax.grid(alpha=0.3)
    for ax in axes.ravel()[len(results) * 3:]:
        ax.axis("off")
    first_with_supplied = next((n for n, r in enumerate(results) if any(ON_SUPPLIED_POLAR in m for m in r.curves)), 0)
    for n in {0, first_with_supplied}:
        axes[n // columns, 3 * (n % columns)].legend(fontsize=6)
    for ax in axes[-1]:
        ax.set_xlabel("alpha [deg]", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
