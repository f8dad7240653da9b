"""Hydrodynamic models. Every model is `simulate(setup, motion, polars) -> History`;
registering one here makes it available to `flapfoil run --model NAME`, sweeps and tools.

A model that can run without the section polar says so in its module: `needs_polars(options)
-> bool` (absent: it always needs one; then `polars` is None when it does not) and
`POLAR_FREE`, the setting that makes it polar-free ("" when it never reads one)."""

from __future__ import annotations

from importlib import import_module

# name -> (module, case table holding its options or None)
MODELS: dict[str, tuple[str, str | None]] = {
    "quasi-steady": ("flapfoil.models.quasi_steady", None),
    "quasi-steady+added-mass": ("flapfoil.models.added_mass", None),
    "theodorsen": ("flapfoil.models.theodorsen", "theodorsen"),
    "dynamic-stall": ("flapfoil.models.dynamic_stall", "dynamic_stall"),
    "panel": ("flapfoil.models.panel", "panel"),
    "uvlm": ("flapfoil.models.uvlm", "uvlm"),
    "cfd": ("flapfoil.models.cfd", "cfd"),
}


def get_model(name: str):
    """The simulate function of a model (imported on first use), with the finite-span
    correction that `setup.span_effects` asks for (flapfoil.span)."""
    if name not in MODELS:
        raise KeyError(name)
    from ..span import with_span_effects

    module = module_of(name)
    return with_span_effects(module.simulate, module)


def get_cycle_metrics(name: str):
    """The model's `cycle_metrics(setup, params, polars, steps_per_cycle, cycles, settle_cycles)`,
    which goes from motion parameters of many cases straight to their cycle metrics, or
    None when the model has none (sweeps then simulate point by point); with the finite-span
    correction when `setup.span_effects` asks for it (through `get_model`)."""
    fast = getattr(module_of(name), "cycle_metrics", None)
    if fast is None:
        return None
    from ..span import with_span_effects_on_metrics

    return with_span_effects_on_metrics(fast, get_model(name))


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
    (all but the REFERENCE solvers, which are checked against them instead); only the 2D
    ones (not THREE_DIMENSIONAL) when `two_dimensional`, to compare with the 2D CFD."""
    return [name for name in MODELS if not trait(name, "REFERENCE", False)
            and not (two_dimensional and trait(name, "THREE_DIMENSIONAL", False))]


def options_table(name: str) -> str | None:
    return MODELS[name][1]


def needs_polars(name: str, options=None) -> bool:
    """Whether the model reads the section polar with these options (its own table's)."""
    check = getattr(import_module(MODELS[name][0]), "needs_polars", None)
    return True if check is None else bool(check(options))


def polar_free() -> list[str]:
    """The models that can run without a polar, each with the setting that makes it so."""
    out = []
    for name, (module, _) in MODELS.items():
        hint = getattr(import_module(module), "POLAR_FREE", None)
        if hint is not None:
            out.append(f"{name} with {hint}" if hint else name)
    return out
