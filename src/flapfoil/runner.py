"""Run a case for the symmetric and the morphing foil: the job behind `flapfoil run`."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from . import kinematics, metrics, models
from .case import Case, Derived, as_json, derive, motion_parameters, setup_of
from .errors import InputError
from .history import History
from .polars import Polars, build_table
from .polars.csv_source import load_csv_table
from .sections import section_family

FOILS = ("symmetric", "morphing")


def reynolds_grid(case: Case, derived: Derived) -> np.ndarray:
    """Re values the polar table needs: the design Re, or the span of |V_rel| c / nu."""
    re = derived.reynolds
    if case.simulation.reynolds == "constant":
        return np.array([re])
    v_max = np.hypot(case.flow.speed, 2 * np.pi * derived.frequency_hz * derived.heave_amplitude)
    return np.geomspace(re, re * v_max / case.flow.speed * 1.0001, 4)


def case_for_model(case: Case, model: str | models.Model | None = None) -> Case:
    """The case as `model` (a name or its descriptor; default: the case's) runs it: `simulation.model`
    set, and for a model that cannot follow an instantaneous camber switch (finite_camber_rate) the
    sign-pitch schedule replaced by `finite-rate`: the same switches, centred on theta = 0, ramped
    over `motion.camber_transition_time` (default: a tenth of the period)."""
    m = models.resolve(model or case.simulation.model, "simulation.model")
    schedule = case.motion.camber_schedule
    finite = m.finite_camber_rate and schedule != "finite-rate"
    if m.name == case.simulation.model and not finite:
        return case
    out = case.model_copy(deep=True)
    out.simulation.model = m.name
    if finite:
        if schedule != "sign-pitch":
            raise InputError(f"motion.camber_schedule: {schedule!r} switches camber instantly, which model "
                             f"{m.name!r} cannot follow; use 'finite-rate' (with motion.camber_transition_time)")
        out.motion.camber_schedule = "finite-rate"
        out.motion.camber_switch_phase_deg = None
    return out


def polars_for(case: Case, derived: Derived | None = None) -> Polars:
    """The polar of the case's section family from the case's polar source; a Re outside
    the source's range is an InputError saying what to use instead."""
    d = derived or derive(case)
    source = case.simulation.polars
    family = section_family(case.foil.section, case.foil.morph_section)
    if source in ("neuralfoil", "xfoil"):
        def advice():   # only on error: it imports every model module
            free = models.polar_free()
            return f"or a model that needs no polar ({'; '.join(free)})" if free else ""

        table = build_table(family, reynolds_grid(case, d), source=source, n_crit=case.simulation.n_crit,
                            field="simulation.polars (Re = U c / nu from flow.speed, foil.chord, flow.viscosity)",
                            advice=advice)
    else:
        table = load_csv_table(source, family, field="simulation.polars")
    return Polars(table, d.reynolds)


def model_options(case: Case, model: str | models.Model):
    """The model's own case table (validated, defaults when absent), or None."""
    table = models.resolve(model).options_table
    return case.table(table) if table else None


def model_polars(case: Case, model: str | models.Model, derived: Derived | None = None) -> Polars | None:
    """`polars_for` when the model reads a polar with the case's options, else None
    (Model.needs_polars: the one place that decides)."""
    m = models.resolve(model)
    return polars_for(case, derived) if m.needs_polars(model_options(case, m)) else None


def motion_for(case: Case, foil: str, derived: Derived | None = None) -> kinematics.Motion:
    sim = case.simulation
    params = motion_parameters(case, derived, schedule="none" if foil == "symmetric" else None)
    return kinematics.sample_motion(params, sim.steps_per_cycle, sim.cycles, sim.settle_cycles)


@dataclass
class RunResult:
    case: Case
    derived: Derived
    model: str
    histories: dict[str, History]
    metrics: dict[str, dict[str, float]]

    @property
    def thrust_gain(self) -> float:
        sym = self.metrics["symmetric"]["mean_thrust_n"]
        return self.metrics["morphing"]["mean_thrust_n"] / sym if sym != 0 else float("nan")

    @property
    def span(self) -> dict:
        """Aspect ratio, root and the finite-span treatment of this run (flapfoil.span)."""
        from . import span

        foil, three_d = self.case.foil, models.resolve(self.model).three_dimensional
        return {"aspect_ratio": foil.span / foil.chord, "root": foil.root,
                "effective_aspect_ratio": float(span.aspect_ratio(foil.chord, foil.span, foil.root)),
                "span_effects": "3d-model" if three_d else self.case.simulation.span_effects,
                "note": span.note(self.case, three_d)}

    @property
    def thrust_gain_std(self) -> float | None:
        """One sigma of the gain where the model states its thrusts' (ln-sigmas in quadrature), else None."""
        sym, mor = (self.metrics.get(f, {}) for f in FOILS)
        if "mean_thrust_n_std" not in sym or "mean_thrust_n_std" not in mor:
            return None
        rel = lambda m: m["mean_thrust_n_std"] / abs(m["mean_thrust_n"]) if m["mean_thrust_n"] else 0.0  # noqa: E731
        return abs(self.thrust_gain) * float(np.hypot(rel(sym), rel(mor)))

    def as_json(self) -> dict:
        out = {"case": as_json(self.case), "derived": self.derived.as_json(), "model": self.model,
               "polars": self.case.simulation.polars, "foils": self.metrics,
               "thrust_gain": self.thrust_gain, "span": self.span}
        if self.thrust_gain_std is not None:
            out["thrust_gain_std"] = self.thrust_gain_std
        return out

    def to_xarray(self):
        """xarray.Dataset over (foil, time): the histories, the motion (heave_m, pitch_deg,
        camber) and the cycle metrics per foil; units in each variable's attrs."""
        from .run_dataset import to_dataset

        motions = {foil: motion_for(self.case, foil, self.derived) for foil in self.histories}
        ds = to_dataset(self.histories, motions, self.metrics)
        ds.attrs.update(model=self.model, polars=self.case.simulation.polars, thrust_gain=self.thrust_gain)
        return ds


def simulate_foil(case: Case, foil: str, polars: Polars | None, model: str | models.Model, derived: Derived) -> History:
    m = models.resolve(model)
    return m.simulate(setup_of(case, model_options(case, m)), motion_for(case, foil, derived), polars)


def _simulate_foils(case: Case, foils, polars, model: models.Model, derived: Derived) -> dict[str, History]:
    """The foils one after the other, or at once where the model runs external solvers and the
    machine has the cores (its `concurrent_runs(options)`; `stop()` ends the others when one fails)."""
    module = model.module
    concurrent = getattr(module, "concurrent_runs", None)
    workers = min(len(foils), concurrent(model_options(case, model)) if concurrent else 1)
    if workers <= 1:
        return {foil: simulate_foil(case, foil, polars, model, derived) for foil in foils}
    with ThreadPoolExecutor(workers) as pool:
        futures = [pool.submit(simulate_foil, case, foil, polars, model, derived) for foil in foils]
        try:
            return dict(zip(foils, (f.result() for f in futures)))
        except BaseException:
            module.stop()
            raise


def run_case(case: Case, model: str | models.Model | None = None, foils: tuple[str, ...] = FOILS) -> RunResult:
    """Both foils of the case (or only `foils`, e.g. for a validation case that needs one)
    through one model (a name or its descriptor; default: the case's), resolved once; metrics per foil."""
    m = models.resolve(model or case.simulation.model, "simulation.model")
    case = case_for_model(case, m)
    d = derive(case)
    polars = model_polars(case, m, d)
    histories = _simulate_foils(case, foils, polars, m, d)
    return RunResult(case, d, m.name, histories,
                     {foil: foil_metrics(case, foil, h, d) for foil, h in histories.items()})


def foil_metrics(case: Case, foil: str, history: History, derived: Derived) -> dict[str, float]:
    """Cycle metrics of one foil; an energy-extracting foil (mean power < 0 beyond the round-off
    of a zero-mean power, 1e-9 of its mean magnitude) adds `extraction_efficiency` and
    `swept_height_m` (metrics.extraction); a model that states its uncertainty (History.extra
    "relative_std": metric -> one sigma over |value|) adds NAME_std."""
    out = metrics.as_floats(metrics.cycle_metrics(history, case.flow.density, case.foil.chord, case.foil.span))
    for k, rel in history.extra.get("relative_std", {}).items():   # a model's one-sigma uncertainties
        out[f"{k}_std"] = abs(out[k]) * float(np.asarray(rel).squeeze())
    if out["mean_power_w"] < -1e-9 * float(np.mean(np.abs(history.power[..., history.measured]))):
        motion = motion_for(case, foil, derived)
        extraction = metrics.as_floats(metrics.extraction(history, motion, case.flow.density, case.foil.chord,
                                                          case.foil.span, case.foil.pivot))
        if extraction["swept_height_m"] > 0:   # a foil that sweeps no height (camber alone moves) has no eta_x
            out.update(extraction)
    return out
