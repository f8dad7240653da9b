"""The long OpenFOAM runs behind docs/cfd.md: the verdict on the paper's case (mesh and time-step
study), the reference set, and the validation cases. Each run is cached by flapfoil (an
interrupted run resumes, a finished one is instant), so every target can be stopped and
started again; results go to small files in src/flapfoil/data/ (committed), figures to
docs/figures/.

    python docs/cfd_runs.py run [NAME ...]   # run the plan (or the named runs), most important first
    python docs/cfd_runs.py run sample [N]   # the reference sweep's points via `flapfoil sweep` (N = 2 workers)
    python docs/cfd_runs.py write            # data files from every finished run (instant)
    python docs/cfd_runs.py status           # which runs are finished, which are still to run

The plan: the paper's case at the medium mesh (the verdict), at the coarse one, the reference
grid (St 0.2/0.3/0.4 x alpha_max 15/25 deg + the paper's point, coarse), the validation cases
(steady NACA 0012, small-amplitude heave against Garrick, Kinsey & Dumas' power extraction),
the smooth-ramp paper's case (coarse at 256, 512 and 1024 steps a cycle, medium), the reference set's design-space
sample (31 Latin-hypercube points, rigid foils first, three of them again on the medium mesh),
the fine mesh, and the coarse mesh at half the time step (Co 1). The verdict's and the grid's
runs use linear camber ramps, as when they were made; their results are stored in data/, and
`status` counts them as such.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import flapfoil
from flapfoil import models
from flapfoil.case import case_from_dict, derive
from flapfoil.cfd import reference
from flapfoil.runner import FOILS, RunResult, case_for_model, foil_metrics, run_case

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "src" / "flapfoil" / "data"
FIGURES = ROOT / "docs" / "figures"
LEVELS = ("coarse", "medium", "fine")


def _case(data: dict):
    return case_from_dict(data, "cfd run")


def paper(mesh="medium", courant=2.0, transition=0.5, cycles=2, settle=1, ramp="linear", steps=256):
    """The paper's case as the CFD runs it: finite-rate camber over `transition` s (the verdict's
    runs: linear ramps; the smooth-ramp reruns say so)."""
    return _case({"motion": {"camber_schedule": "finite-rate", "camber_transition_time": transition,
                             "camber_ramp": ramp},
                  "simulation": {"model": "cfd", "cycles": cycles, "settle_cycles": settle, "steps_per_cycle": steps},
                  "cfd": {"mesh": mesh, "max_courant": courant, "keep_case": True}})


#: the validation cases need the symmetric foil only (the morphing one would double their cost)
SYMMETRIC = ("symmetric",)


def summary(result) -> dict:
    """Metrics of the foils, the gain (where both ran) and the solver's cost, of a finished
    paper's-case run."""
    out = {"thrust_gain": result.thrust_gain} if set(result.metrics) == set(FOILS) else {}
    for foil, m in result.metrics.items():
        out[foil] = {k: m[k] for k in ("mean_thrust_n", "thrust_coefficient", "efficiency", "mean_power_w",
                                       "mean_power_camber_w", "peak_vertical_n")}
        runs = result.histories[foil].extra.get("cfd", [{}])
        out[foil].update({"solver_steps": runs[0].get("steps"), "mean_step_s": runs[0].get("mean_step_s")})
    return out


def richardson(values: dict, cells: dict) -> dict:
    """Observed order and extrapolated value from three levels (Roache 1998; r from the cell
    counts, 2D: h ~ N^-1/2), with the fine level's grid convergence index (safety factor 1.25).
    In the asymptotic range the change shrinks from level to level with the same sign; outside
    it (`converging` false) no order is observed, and the extrapolation under an assumed order
    of 1 and of 2 (GCI safety factor 3) says how far the medium level might be from the limit."""
    fc, fm, ff = (values[k] for k in LEVELS)
    r = math.sqrt(cells["fine"] / cells["medium"])
    coarse_step, fine_step = fm - fc, ff - fm

    def extrapolate(p, safety):
        limit = ff + fine_step / (r**p - 1)
        return {"extrapolated": limit, "medium_error": fm / limit - 1,
                "gci_fine": safety * abs(fine_step / ff) / (r**p - 1)}

    out = {"ratio": r, "coarse_to_medium": coarse_step / fm, "medium_to_fine": fine_step / ff,
           "converging": coarse_step != 0 and 0 < fine_step / coarse_step < 1}
    if out["converging"]:
        p = math.log(coarse_step / fine_step) / math.log(r)
        out.update({"order": p, **extrapolate(p, 1.25)})
    else:
        out["assumed_order"] = {f"{p}": extrapolate(p, 3.0) for p in (1, 2)}
    return out


# --------------------------------------------------------------------------- validation

#: Kinsey & Dumas (2008), AIAA J. 46(6), Table 2 (second-hand, as quoted in later reproductions):
#: NACA 0015, Re 1100, h0 = c, pivot c/3, heave leading pitch by 90 deg, 72 000 cells.
KINSEY_DUMAS = {"I": {"f_star": 0.14, "theta0_deg": 76.33, "efficiency": 0.337, "mean_cx": 2.014,
                      "peak_cy": 1.910, "peak_cm": 0.646}}


def kinsey_dumas_case(name="I", mesh="coarse", domain=40.0, cycles=2, settle=2):
    k = KINSEY_DUMAS[name]
    # their theta (nose down positive) is -theta here, so heave leading their pitch by 90 deg is Psi = +90 deg
    return _case({"flow": {"speed": 1.0, "viscosity": 0.1 / 1100},
                  "foil": {"chord": 0.1, "section": "NACA0015", "morph_section": "NACA0015", "pivot": 1 / 3},
                  "motion": {"frequency_hz": k["f_star"] * 1.0 / 0.1, "heave_over_chord": 1.0,
                             "pitch_amplitude_deg": k["theta0_deg"], "phase_deg": 90.0},
                  "simulation": {"model": "cfd", "cycles": cycles, "settle_cycles": settle},
                  "cfd": {"mesh": mesh, "domain_chords": domain, "keep_case": True}})


def steady_case(alpha_deg, mesh="medium"):
    """A NACA 0012 held at alpha (alpha = -theta), 2 x 5 convective times (settle + measure)."""
    return _case({"motion": {"frequency_hz": 0.2, "heave_over_chord": 0.0, "pitch_amplitude_deg": 0.0,
                             "pitch_bias_deg": -alpha_deg},
                  "simulation": {"model": "cfd", "cycles": 1, "settle_cycles": 1, "steps_per_cycle": 64},
                  "cfd": {"mesh": mesh, "keep_case": True}})


def heave_case(k, h_over_c=0.05, mesh="medium"):
    """Small-amplitude pure heave at reduced frequency k = pi f c / U."""
    return _case({"motion": {"frequency_hz": k * 0.1 / (math.pi * 0.1), "heave_over_chord": h_over_c,
                             "pitch_amplitude_deg": 0.0},
                  "simulation": {"model": "cfd", "cycles": 2, "settle_cycles": 1},
                  "cfd": {"mesh": mesh, "keep_case": True}})


#: the sample points rerun on the medium mesh: low, middle and high alpha_max across St
MEDIUM_SAMPLE = ("lhs08", "lhs26", "lhs05")


#: the LESP_crit rule's second Reynolds number (docs/ldvm.md): the grid's alpha_max 25 deg points,
#: where shedding decides the thrust, at Re 1e3 (the symmetric foil: the fit), and the paper's point
#: and St 0.3 at alpha_max 15 deg there (both foils: the check on runs the rule was not fitted to)
LOW_RE = 1e3
LOW_RE_FIT = ("St0.2_a25", "St0.3_a25", "St0.4_a25")
LOW_RE_CHECK = ("paper", "St0.3_a15")


def low_re_runs() -> dict:
    """name -> (case, foils) of the reference grid's points at Re = LOW_RE (the viscosity raised)."""
    out = {}
    for p in reference.GRID:
        if p.name in LOW_RE_FIT + LOW_RE_CHECK:
            out[f"re{LOW_RE:g}_{p.name}"] = (_one_rank(p.at_reynolds(LOW_RE).case("coarse")),
                                            SYMMETRIC if p.name in LOW_RE_FIT else FOILS)
    return out


def _one_rank(case):
    """The case on one MPI rank (processes do not enter the result or its cache key): two
    foils, or two runs, side by side on two cores."""
    case.table("cfd").processes = 1
    return case


def plan() -> dict:
    """Every run, most important first: name -> (case, foils). The mesh and time-step study
    compares 1 settling + 1 measured cycle at every level (the issue's coarse cost target; the
    medium level's is the first measured cycle of the verdict's run, `first_cycles`); the coarse
    paper's case is also the paper's point of the reference set (the same run, cached once)."""
    runs = {"paper_medium": (paper("medium"), FOILS), "paper_coarse": (paper("coarse", cycles=1), FOILS)}
    runs.update({f"reference_{p.name}": (p.case("coarse"), FOILS) for p in reference.GRID})
    runs.update({"paper_coarse_transition_1s": (paper("coarse", transition=1.0, cycles=1), FOILS)})
    runs.update({f"steady_{a:g}": (steady_case(a), SYMMETRIC) for a in STEADY_ALPHA_DEG})
    runs.update({f"heave_k{k:g}": (heave_case(k), SYMMETRIC) for k in HEAVE_K})
    runs.update({"kinsey_dumas_I": (kinsey_dumas_case("I"), SYMMETRIC)})
    runs.update(low_re_runs())
    # the smooth ramp on the paper's case: the verdict's coarse and medium runs again, and the coarse
    # peak forces' convergence (sample interval and solver step halved)
    runs.update({"paper_smooth_coarse": (paper("coarse", cycles=1, ramp="smooth"), FOILS),
                 "paper_smooth_coarse_512": (paper("coarse", courant=1.0, cycles=1, ramp="smooth", steps=512), FOILS),
                 # the third level for the morphing foil only: the rigid one's peak moved -0.02 % at the first halving
                 "paper_smooth_coarse_1024": (paper("coarse", courant=0.5, cycles=1, ramp="smooth", steps=1024),
                                              ("morphing",)),
                 "paper_smooth_medium": (paper("medium", ramp="smooth"), FOILS)})
    # the design-space sample, rigid foils first (their case files do not depend on the camber schedule),
    # then three of its points on the medium mesh (the mesh error of the whole set)
    sample = {f"reference_{p.name}": _one_rank(p.case()) for p in reference.sample()[0]}
    runs.update({f"{name}_symmetric": (case, SYMMETRIC) for name, case in sample.items()})
    runs.update({name: (case, FOILS) for name, case in sample.items()})
    runs.update({f"reference_{name}_medium": (_one_rank(p.case("medium")), FOILS) for p in reference.sample()[0]
                 if (name := p.name) in MEDIUM_SAMPLE})
    # a stored row's morphing foil alone, made again (rows made before the wall's knots: the rigid
    # foil's wall has no knots, its stored values stand)
    runs.update({f"{name}_morphing": (case, ("morphing",)) for name, (case, foils) in list(runs.items())
                 if name.startswith("reference_") and foils == FOILS})
    runs.update({"paper_fine": (paper("fine", cycles=1), FOILS),
                 "paper_fine_symmetric": (paper("fine", cycles=1), SYMMETRIC),   # the same run's first foil
                 "paper_coarse_co1": (paper("coarse", courant=1.0, cycles=1), SYMMETRIC),
                 "paper_coarse_co1_morphing": (paper("coarse", courant=1.0, cycles=1), ("morphing",))})
    return runs


def first_cycles(result: RunResult, cycles: int) -> RunResult:
    """`result` as if the run had stopped after `cycles` measured cycles (the solver's history
    up to there does not depend on where the run ends)."""
    case = result.case.model_copy(deep=True)
    case.simulation.cycles = cycles
    histories = {}
    for foil, h in result.histories.items():
        n = h.steps_per_cycle * (h.settle_cycles + cycles)
        cut = lambda x: x[..., :n] if isinstance(x, np.ndarray) and x.shape[-1:] == h.t.shape[-1:] else x  # noqa: E731
        histories[foil] = dataclasses.replace(
            h, **{f.name: cut(getattr(h, f.name)) for f in dataclasses.fields(h) if f.name not in ("parts", "extra")},
            parts={k: cut(v) for k, v in h.parts.items()})
    return RunResult(case, result.derived, result.model, histories,
                     {f: foil_metrics(case, f, hh, result.derived) for f, hh in histories.items()})


STEADY_ALPHA_DEG = (0.0, 2.0, 4.0)
HEAVE_K = (1.0, 2.0)


def finished(case, foils=FOILS) -> bool:
    from flapfoil.case import setup_of
    from flapfoil.cfd import solve
    from flapfoil.models import cfd
    from flapfoil.runner import motion_for

    c = case_for_model(case, "cfd")
    setup, d = setup_of(c, c.table("cfd")), derive(c)
    return all(solve.cached(job) for foil in foils for job in cfd.jobs(setup, motion_for(c, foil, d)))


def status():
    """Every run of the plan, finished or still to run (the list a later session resumes), and
    the sample points that cannot run."""
    stored = {f"reference_{r['point']}" + ("" if r["mesh"] == "coarse" else f"_{r['mesh']}")
              for r in reference.load(DATA / "cfd_reference.csv")}
    for file, runs in (("cfd_verdict.json", VERDICT_RUNS), ("cfd_validation.json", VALIDATION_RUNS)):
        stored |= set(runs) if (DATA / file).exists() else set()
    for file in ("cfd_smooth_ramp.json", "cfd_low_re.json"):
        if (DATA / file).exists():
            stored |= set(json.loads((DATA / file).read_text())["runs"])
    missing = []
    for name, (case, foils) in plan().items():
        if name.endswith("_morphing") and name.startswith("reference_") and name[:-len("_morphing")] not in stored:
            continue                           # a remake of a stored row only; the point's own run makes it
        done = finished(case, foils)
        kept = name in stored or any(name.endswith(f"_{foil}") and name[:-len(foil) - 1] in stored for foil in FOILS)
        print(f"{name:36s} {'finished' if done else 'stored' if kept else 'to run'}")
        missing += [] if done or kept else [name]
    for name, why in reference.sample()[1].items():
        print(f"reference_{name:26s} skipped: {why}")
    print(f"{len(missing)} still to run: python docs/cfd_runs.py run {' '.join(missing)}" if missing else "all finished")
    if any(name.startswith("reference_lhs") and not name.endswith("_medium") for name in missing):
        print("the sample's coarse points, through the sweep machinery: python docs/cfd_runs.py run sample")
    unknotted = [f"reference_{r['point']}" + ("" if r["mesh"] == "coarse" else f"_{r['mesh']}") + "_morphing"
                 for r in reference.load(DATA / "cfd_reference.csv")
                 if KNOTTED not in r["versions"] and r["point"] != "paper"]   # the paper's rows are the verdict's
    if unknotted:
        print(f"{len(unknotted)} stored rows made before the wall's knots (on smooth ramps their morphing foil's "
              f"power, efficiency and peak up to about 10 % off), their morphing foil to make again (5-12 min of a core each): "
              f"python docs/cfd_runs.py run {' '.join(unknotted)}")




def run_sample(processes: int = 2):
    """The reference set's design-space sample through the sweep machinery: `flapfoil sweep` of
    data/cfd_reference_sweep.toml, one task per point and foil on `processes` local workers,
    resumed (the CFD cache answers finished cases at once and resumes the others)."""
    from flapfoil.polars.cache import cache_dir

    spec = DATA / "cfd_reference_sweep.toml"
    subprocess.run([sys.executable, "-m", "flapfoil", "sweep", str(spec), "--processes", str(processes),
                    "--out", str(cache_dir() / "reference_sweep"), "--resume"], check=True)


def run(names):
    """The named runs in the order given (all of the plan, in its order, when none is named);
    `sample`: the reference sweep (run_sample)."""
    if names[:1] == ["sample"]:                # sample [WORKERS]
        return run_sample(*map(int, names[1:]))
    runs = plan()
    unknown = [n for n in names if n not in runs]
    if unknown:
        sys.exit(f"unknown run(s) {', '.join(unknown)}; the plan has: {', '.join(runs)}")
    for name in names or list(runs):
        case, foils = runs[name]
        start = time.perf_counter()
        result = run_case(case, "cfd", foils)
        gain = f"gain {result.thrust_gain:.3f}, " if len(foils) == 2 else ""
        print(f"{name}: {gain}{time.perf_counter() - start:.0f} s", flush=True)


#: the runs behind each data file but the reference set (which is upserted row by row)
VERDICT_RUNS = ("paper_medium", "paper_coarse", "paper_coarse_transition_1s", "paper_fine", "paper_fine_symmetric",
                "paper_coarse_co1", "paper_coarse_co1_morphing")
VALIDATION_RUNS = (*(f"steady_{a:g}" for a in STEADY_ALPHA_DEG), *(f"heave_k{k:g}" for k in HEAVE_K),
                   *(f"kinsey_dumas_{name}" for name in KINSEY_DUMAS))


def write():
    """The data files from the finished runs: the reference set's rows as they finish; the
    verdict and the validation file only when all of their runs are here (a machine that has
    run only some of them keeps the stored files)."""
    results = {name: run_case(case, "cfd", foils) for name, (case, foils) in plan().items() if finished(case, foils)}
    write_reference(results)
    write_low_re(results)
    for name, runs, writer in (("cfd_smooth_ramp.json", SMOOTH_RUNS[:1], write_smooth),
                               ("cfd_verdict.json", VERDICT_RUNS, write_verdict),
                               ("cfd_validation.json", VALIDATION_RUNS, write_validation)):
        missing = [r for r in runs if r not in results]
        if missing:
            print(f"{name} kept: {len(missing)} of its runs not finished here ({', '.join(missing)})")
        else:
            writer(results)


def write_verdict(results: dict):
    """cfd_verdict.json: the medium run (1 + 2 cycles), the mesh study (1 + 1 cycles at every
    level, Richardson where the levels converge), the time step and camber transition studies (coarse)
    and the fast models on the same schedules."""
    out = {"verdict": None, "mesh_study": {"levels": {}}, "runs": {}, "fast_models": {}}
    if "paper_medium" in results:
        r = results["paper_medium"]
        first = first_cycles(r, 1)
        out["verdict"] = {**summary(r), "cells": _cells(r), "mesh": "medium",
                          "cycles": r.case.simulation.cycles, "settle_cycles": r.case.simulation.settle_cycles,
                          "transition_time_s": r.derived.camber_transition_time,
                          "first_measured_cycle_gain": first.thrust_gain}
    levels = {"coarse": results.get("paper_coarse"),
              "fine": results.get("paper_fine", results.get("paper_fine_symmetric")),
              "medium": first_cycles(results["paper_medium"], 1) if "paper_medium" in results else None}
    study = out["mesh_study"]
    for level in LEVELS:
        if levels[level] is not None:
            study["levels"][level] = {**summary(levels[level]), "cells": _cells(levels[level])}
    if len(study["levels"]) == 3:
        cells = {k: v["cells"] for k, v in study["levels"].items()}
        by_level = study["levels"]                 # the fine level may lack a foil, and so the gain
        for foil in FOILS:
            if all(foil in m for m in by_level.values()):
                study[f"richardson_{foil}_thrust"] = richardson(
                    {k: by_level[k][foil]["mean_thrust_n"] for k in LEVELS}, cells)
        if all("thrust_gain" in m for m in by_level.values()):
            study["richardson_thrust_gain"] = richardson({k: by_level[k]["thrust_gain"] for k in LEVELS}, cells)
    if {"coarse", "medium"} <= set(study["levels"]):
        c, m = study["levels"]["coarse"], study["levels"]["medium"]
        study["coarse_vs_medium"] = {"thrust_gain": c["thrust_gain"] / m["thrust_gain"] - 1,
                                     **{f"{foil}_thrust_coefficient": c[foil]["thrust_coefficient"]
                                        / m[foil]["thrust_coefficient"] - 1 for foil in FOILS}}
    if "paper_coarse_transition_1s" in results:
        out["runs"]["paper_coarse_transition_1s"] = summary(results["paper_coarse_transition_1s"])
    if "paper_coarse_co1" in results:   # the time step halved: the symmetric foil (and the morphing one when run)
        r = results["paper_coarse_co1"]
        co1 = dict(r.histories)
        if "paper_coarse_co1_morphing" in results:
            co1.update(results["paper_coarse_co1_morphing"].histories)
        out["runs"]["paper_coarse_co1"] = {foil: {k: foil_metrics(r.case, foil, h, r.derived)[k]
                                                  for k in ("mean_thrust_n", "thrust_coefficient", "efficiency")}
                                           for foil, h in co1.items()}
    for transition in (0.5, 1.0):
        for model in models.fast_models(two_dimensional=True):
            r = run_case(paper(transition=transition), model)
            out["fast_models"][f"{model}@{transition:g}s"] = {**summary(r), "model": model, "transition_s": transition}
    _save("cfd_verdict.json", out)


#: the smooth-ramp study (cfd_smooth_ramp.json): the coarse paper's case at 256 samples a cycle and
#: Courant 2, at 512 and Courant 1, at 1024 and Courant 0.5 (sample interval and solver step halved
#: twice; the last the morphing foil only), and the medium verdict run
STEP_STUDY = ("paper_smooth_coarse", "paper_smooth_coarse_512", "paper_smooth_coarse_1024")
SMOOTH_RUNS = (*STEP_STUDY, "paper_smooth_medium")


def _changes(new: dict, old: dict, keys=("mean_thrust_n", "peak_vertical_n")) -> dict:
    """{foil_key: new / old - 1} of per-foil metrics (foil -> key -> value), for the foils in both."""
    return {f"{foil}_{k}": new[foil][k] / old[foil][k] - 1 for foil in FOILS if foil in new and foil in old
            for k in keys}


def write_smooth(results: dict):
    """cfd_smooth_ramp.json: the paper's case on smooth camber ramps. The peak vertical force and
    the means at both resolutions and their change (the issue's < 2 %), the fast models on the
    same two schedules, and how far the means moved from the linear-ramp verdict (coarse: its
    mesh study's coarse level; medium: the verdict), from the stored cfd_verdict.json."""
    verdict = json.loads((DATA / "cfd_verdict.json").read_text())
    linear = {"paper_smooth_coarse": verdict["mesh_study"]["levels"]["coarse"],
              "paper_smooth_medium": verdict["verdict"]}
    out = {"runs": {}, "peak_change": {}, "fast_models": {}}
    for name in SMOOTH_RUNS:
        if name in results:
            run = out["runs"][name] = summary(results[name])
            if name in linear:
                run["change_from_linear"] = {**_changes(run, linear[name]),
                                             "thrust_gain": run["thrust_gain"] / linear[name]["thrust_gain"] - 1}
    for key, (a, b) in (("cfd", STEP_STUDY[:2]), ("cfd_1024", STEP_STUDY[1:])):   # each halving
        if {a, b} <= set(out["runs"]):
            out["peak_change"][key] = _changes(out["runs"][b], out["runs"][a])
    for model in models.fast_models(two_dimensional=True):
        r = {steps: run_case(paper(ramp="smooth", steps=steps), model) for steps in (256, 512)}
        out["fast_models"][model] = {steps: {foil: {k: m[k] for k in ("peak_vertical_n", "mean_thrust_n")}
                                             for foil, m in x.metrics.items()} for steps, x in r.items()}
        out["peak_change"][model] = _changes(r[512].metrics, r[256].metrics)
    _save("cfd_smooth_ramp.json", out)


def _cells(result) -> int:
    return result.histories["symmetric"].extra["cfd"][0]["cells"]


def write_reference(results: dict):
    """Upsert the finished reference runs into cfd_reference.csv (by point and mesh): rows made
    in earlier sessions stay, with their versions and date, unless a run made again changed them."""
    path = DATA / "cfd_reference.csv"
    rows = {(r["point"], r["mesh"]): r for r in reference.load(path)} if path.exists() else {}
    stored_rows, versions = dict(rows), _versions()
    for p in reference.points():
        for suffix in ("", "_medium"):
            name = f"reference_{p.name}{suffix}"
            result, stored = results.get(name), rows.get((p.name, "medium" if suffix else "coarse"))
            if result is not None or (stored and f"{name}_morphing" in results):
                new = reference.row(p, result) if result is not None else _with_morphing(stored, results[f"{name}_morphing"])
                rows[(new["point"], new["mesh"])] = _made(rows.get((new["point"], new["mesh"]), {}), new, versions)
    # the paper's point: the verdict's mesh study, coarse and medium (its first measured cycle: 1 + 1
    # cycles, as the set's rows), so that its mesh error compares like with like
    levels = json.loads((DATA / "cfd_verdict.json").read_text())["mesh_study"]["levels"]
    for mesh in ("coarse", "medium"):
        if levels.get(mesh) and ("paper", "coarse") in rows:
            new = {**_values(rows[("paper", "coarse")]), "mesh": mesh, "thrust_gain": levels[mesh]["thrust_gain"],
                   **{f"{f}_{m}": levels[mesh][f][m] for f in FOILS for m in reference.METRICS}}
            rows[("paper", mesh)] = _made(stored_rows.get(("paper", mesh), {}), new, versions)
    if not rows:
        return
    order = {p.name: i for i, p in enumerate(reference.points())}
    with open(path, "w", newline="") as fh:
        fh.write("# OpenFOAM reference set (flapfoil model cfd, laminar; mesh level in the `mesh` column,\n"
                 "# camber ramp shape in `camber_ramp`; `versions` and `date`: what made each row).\n"
                 "# Made, extended and resumed by: python docs/cfd_runs.py run && python docs/cfd_runs.py write\n")
        writer = csv.DictWriter(fh, fieldnames=reference.COLUMNS)
        writer.writeheader()
        for key in sorted(rows, key=lambda k: (order.get(k[0], len(order)), LEVELS.index(k[1]))):
            writer.writerow({k: _cell(v) for k, v in rows[key].items()})


def _values(row: dict) -> dict:
    """A row without its provenance (versions, date)."""
    return {k: v for k, v in row.items() if k not in ("versions", "date")}


def _made(old: dict, new: dict, versions: str) -> dict:
    """`new` with its provenance: the stored row's where its values are the same (the cached run
    read again), else today's."""
    same = bool(old) and all(_cell(old.get(k)) == _cell(v) for k, v in new.items())
    return {"versions": old["versions"] if same else versions,
            "date": old["date"] if same else time.strftime("%Y-%m-%d"), **new}


def _with_morphing(stored: dict, result) -> dict:
    """A stored row with its morphing foil's values (and the gain) from `result`, a run of that
    foil alone."""
    new = _values(stored)
    new.update({f"morphing_{m}": result.metrics["morphing"][m] for m in reference.METRICS})
    new["thrust_gain"] = new["morphing_mean_thrust_n"] / new["symmetric_mean_thrust_n"]
    return new


def _cell(value):
    """A CSV cell as written (floats to 6 significant digits)."""
    return f"{value:.6g}" if isinstance(value, float) else value


def _versions() -> str:
    from flapfoil.cfd import mesh, openfoam

    return (f"flapfoil {flapfoil.__version__} ({KNOTTED}); OpenFOAM {openfoam.version()}; "
            f"gmsh {mesh.gmsh_module().__version__}")


#: in a row's `versions`: its morphing wall was knotted inside the camber ramps (cfd.job.wall_knots);
#: rows made before moved it linearly between the samples: on smooth ramps that biased the morphing
#: foil's power, efficiency and peak force by up to about 10 % and its thrust by up to 0.9 % (docs/cfd.md)
KNOTTED = "wall knotted in the ramps"


def write_validation(results: dict):
    from flapfoil import polar as polar_of
    from flapfoil.models.theodorsen import garrick

    out = {"steady": {}, "heave": {}, "kinsey_dumas": {}}
    alphas = np.array(STEADY_ALPHA_DEG)
    xfoil = polar_of("NACA0012", re=1e4, alpha=alphas, source="xfoil")
    neural = polar_of("NACA0012", re=1e4, alpha=alphas, source="neuralfoil")
    for i, a in enumerate(STEADY_ALPHA_DEG):
        if f"steady_{a:g}" not in results:
            continue
        h = results[f"steady_{a:g}"].histories["symmetric"]
        w = h.measured
        out["steady"][f"{a:g}"] = {"cl": float(np.mean(h.cl[..., w])), "cd": float(np.mean(h.cd[..., w])),
                                   "cl_std": float(np.std(h.cl[..., w])),
                                   "xfoil_cl": float(xfoil.cl[i]), "xfoil_cd": float(xfoil.cd[i]),
                                   "neuralfoil_cl": float(neural.cl[i]), "neuralfoil_cd": float(neural.cd[i])}
    cd0 = out["steady"].get("0", {}).get("cd", float("nan"))
    for k in HEAVE_K:
        if f"heave_k{k:g}" not in results:
            continue
        case = heave_case(k)
        d = derive(case)
        g = garrick(2 * math.pi * d.frequency_hz, case.flow.speed, case.foil.chord, case.foil.pivot,
                    -1j * d.heave_amplitude, 0.0)
        m = results[f"heave_k{k:g}"].metrics["symmetric"]
        out["heave"][f"{k:g}"] = {"thrust_coefficient": m["thrust_coefficient"],
                                  "garrick_thrust_coefficient": float(g["thrust_coefficient"]),
                                  "steady_cd0": cd0, "garrick_minus_cd0": float(g["thrust_coefficient"]) - cd0}
    for name, ref in KINSEY_DUMAS.items():
        if f"kinsey_dumas_{name}" not in results:
            continue
        case = kinsey_dumas_case(name)
        result = results[f"kinsey_dumas_{name}"]
        h, m = result.histories["symmetric"], result.metrics["symmetric"]
        w = h.measured
        q = 0.5 * case.flow.density * case.flow.speed**2 * case.foil.chord * case.foil.span
        out["kinsey_dumas"][name] = {
            "efficiency": m.get("extraction_efficiency"), "swept_height_c": m.get("swept_height_m", 0.0) / case.foil.chord,
            "mean_cx": float(-np.mean(h.thrust[..., w]) / q), "peak_cy": float(np.max(np.abs(h.vertical[..., w])) / q),
            "peak_cm": float(np.max(np.abs(h.moment[..., w])) / (q * case.foil.chord)), "reference": ref}
    _save("cfd_validation.json", out)


def write_low_re(results: dict):
    """cfd_low_re.json: the grid's points at Re = LOW_RE as they finish (the LESP_crit rule's fit
    and check, docs/ldvm_lesp_rule.py); entries made earlier stay."""
    path = DATA / "cfd_low_re.json"
    out = json.loads(path.read_text()) if path.exists() else {"reynolds": LOW_RE, "fit": list(LOW_RE_FIT),
                                                               "check": list(LOW_RE_CHECK), "runs": {}}
    new = {name: {**summary(results[name]), "versions": _versions(), "date": time.strftime("%Y-%m-%d")}
           for name in low_re_runs() if name in results and name not in out["runs"]}
    if new:
        out["runs"].update(new)
        _save("cfd_low_re.json", out)


def _save(name: str, data: dict):
    (DATA / name).write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    command, names = (sys.argv[1:2] or ["status"])[0], sys.argv[2:]
    if command == "run":
        run(names)
    elif command == "write":
        write()
    else:
        status()
