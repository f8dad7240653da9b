"""Hydrodynamic models. Every model is `simulate(setup, motion, polars) -> History`;
registering one here makes it available to `flapfoil run --model NAME`, sweeps and tools.

`resolve(name)` turns a registered name into a `Model`, once: a frozen descriptor of the
model's functions and declared traits, which the runner, sweeps, the span wrapper and the
tools take. A model module declares (all optional but `simulate`): `cycle_metrics` (a batch
path from motion parameters to cycle metrics), FINITE_CAMBER_RATE, THREE_DIMENSIONAL,
ADDED_MASS_IN_LOADS, REFERENCE, CALIBRATED (see `Model`), `concurrent_runs(options)`, `stop()`
and `quiet()` (external solvers; `quiet()`: a context in which they show no progress display of
their own, as inside a sweep), and, if it can run without the section polar,
`needs_polars(options) -> bool` (absent: it always needs one; then `polars` is None when it does
not) and `POLAR_FREE`, the setting that makes it polar-free ("" when it never reads one)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache
from importlib import import_module
from types import ModuleType
from typing import Callable

# name -> (module, case table holding its options or None)
MODELS: dict[str, tuple[str, str | None]] = {
    "quasi-steady": ("flapfoil.models.quasi_steady", None),
    "quasi-steady+added-mass": ("flapfoil.models.added_mass", None),
    "theodorsen": ("flapfoil.models.theodorsen", "theodorsen"),
    "dynamic-stall": ("flapfoil.models.dynamic_stall", "dynamic_stall"),
    "panel": ("flapfoil.models.panel", "panel"),
    "ldvm": ("flapfoil.models.ldvm", "ldvm"),
    "uvlm": ("flapfoil.models.uvlm", "uvlm"),
    "cfd": ("flapfoil.models.cfd", "cfd"),
    "calibrated": ("flapfoil.models.calibrated", "calibrated"),
}


@dataclass(frozen=True)
class Model:
    """A registered model, resolved once (`resolve`). `simulate` and `cycle_metrics` carry the
    finite-span correction that `setup.span_effects` asks for (flapfoil.span); `cycle_metrics`
    is None when the model has no batch path (sweeps then simulate point by point)."""

    name: str
    module: ModuleType
    simulate: Callable
    cycle_metrics: Callable | None
    #: the case table holding its options, or None
    options_table: str | None
    #: it cannot follow an instantaneous camber switch (runs `finite-rate` instead)
    finite_camber_rate: bool = False
    #: a 3D model: the finite-span correction never applies
    three_dimensional: bool = False
    #: its loads hold the added mass unsplit (the span correction removes it from thin-plate theory)
    added_mass_in_loads: bool = False
    #: a slow reference solver (minutes per run), checked against the fast models, not with them
    reference: bool = False
    #: fitted to the CFD reference set (a base model corrected): not one of the fast models compared with it
    calibrated: bool = False

    def needs_polars(self, options=None) -> bool:
        """Whether the model reads the section polar with these options (its own table's)."""
        check = getattr(self.module, "needs_polars", None)
        return True if check is None else bool(check(options))


def resolve(model: str | Model, field: str | None = None) -> Model:
    """The descriptor of a registered model (a Model passes through). An unknown name is a
    KeyError, or with `field` the InputError naming that field and the registered models."""
    if isinstance(model, Model):
        return model
    if model not in MODELS:
        if field is None:
            raise KeyError(model)
        from ..errors import InputError

        raise InputError(f"{field}: unknown model {model!r}; allowed: {', '.join(MODELS)}")
    return _resolve(model)


@lru_cache(maxsize=None)
def _resolve(name: str) -> Model:
    from ..span import with_span_effects, with_span_effects_on_metrics

    module = module_of(name)
    bare = Model(name, module, module.simulate, getattr(module, "cycle_metrics", None), MODELS[name][1],
                 **{key: getattr(module, key.upper(), False) for key in
                    ("finite_camber_rate", "three_dimensional", "added_mass_in_loads", "reference",
                                  "calibrated")})
    simulate = with_span_effects(bare)
    batch = None if bare.cycle_metrics is None else with_span_effects_on_metrics(bare.cycle_metrics, simulate)
    return replace(bare, simulate=simulate, cycle_metrics=batch)


def get_model(name: str):
    """The simulate function of a registered model, with the finite-span correction (`Model.simulate`)."""
    return resolve(name).simulate


def get_cycle_metrics(name: str):
    """The model's batch `cycle_metrics(setup, params, polars, steps_per_cycle, cycles, settle_cycles)`
    or None (`Model.cycle_metrics`)."""
    return resolve(name).cycle_metrics


def module_of(name: str):
    """The module of a registered model (imported on first use)."""
    return import_module(MODELS[name][0])


def trait(name: str, attribute: str, default):
    """A model module's declared trait: FINITE_CAMBER_RATE (default False: it can follow an
    instantaneous camber switch), REFERENCE (default False: a slow reference solver, minutes
    per run), THREE_DIMENSIONAL (default False: a 2D section model)."""
    return getattr(module_of(name), attribute, default)


def fast_models(two_dimensional: bool = False) -> list[str]:
    """The registered models cheap enough for validation grids and the shared model tests
    (all but the REFERENCE solvers, which are checked against them instead, and the CALIBRATED
    model, fitted to those); only the 2D
    ones (not THREE_DIMENSIONAL) when `two_dimensional`, to compare with the 2D CFD."""
    return [name for name in MODELS if not resolve(name).reference and not resolve(name).calibrated
            and not (two_dimensional and resolve(name).three_dimensional)]


def options_table(name: str) -> str | None:
    return MODELS[name][1]


def needs_polars(name: str, options=None) -> bool:
    """Whether the model reads the section polar with these options (its own table's)."""
    return resolve(name).needs_polars(options)


def polar_free() -> list[str]:
    """The models that can run without a polar, each with the setting that makes it so."""
    out = []
    for name, (module, _) in MODELS.items():
        hint = getattr(import_module(module), "POLAR_FREE", None)
        if hint is not None:
            out.append(f"{name} with {hint}" if hint else name)
    return out
