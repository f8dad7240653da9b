"""The Python API, re-exported from the package root (`import flapfoil as ff`).

Each call is the code behind its command, so the numbers are those of the CLI:

    case = ff.Case.paper().replace(**{"motion.strouhal": 0.4})
    res = ff.run(case)                       # flapfoil run --json
    pol = ff.polar("NACA6412", re=1e4, alpha=np.arange(-10, 11.0))   # flapfoil polar
    sw = ff.sweep(base=case, axes={"motion.strouhal": [0.2, 0.3]})   # flapfoil sweep

Bad input raises `ff.InputError` with the one-line message the CLI prints.
"""

from __future__ import annotations



def __getattr__(name: str):
    """`sweep`, the call behind `flapfoil sweep`, lives with the sweeps (flapfoil.sweep.call)."""
    if name == "sweep":
        from .sweep.call import sweep

        return sweep
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def run(case=None, model: str | None = None):
    """Simulate the symmetric and the morphing foil of `case` (a Case, dict, TOML path or
    None for the paper's case) with `model` (default: the case's simulation.model).

    Returns a RunResult: `.thrust_gain` (morphing / symmetric mean thrust), `.metrics`
    (per foil, the JSON metrics of `flapfoil run --json`), `.histories` (per foil, the
    time series), `.derived` (f, St, theta0, alpha_max, Re, k), `.as_json()`, `.to_xarray()`."""
    from .case import as_case
    from .runner import run_case

    return run_case(as_case(case), model)


def polar(section: str, re: float = 1e4, alpha=None, source: str = "neuralfoil", n_crit: float = 9.0):
    """Polar of one section (NACA4 name, segmented:N or a .dat file) at Reynolds number `re`
    and angles `alpha` (degrees; default -30..30 step 1) from NeuralFoil or XFOIL, with the
    post-stall extension where the source is not confident.

    Returns an xarray.Dataset over alpha_deg: cl, cd, cm (quarter chord), trust, converged."""
    import numpy as np
    import xarray as xr

    from .polars.request import section_polar

    a = np.arange(-30.0, 31.0) if alpha is None else alpha
    p = section_polar(section, re, a, source=source, n_crit=n_crit)
    data = {k: ("alpha_deg", p[k], {"units": "1"}) for k in ("cl", "cd", "cm", "trust")}
    data["converged"] = ("alpha_deg", p["converged"], {"long_name": "the source itself converged (not the extension)"})
    return xr.Dataset(data, coords={"alpha_deg": ("alpha_deg", p["alpha_deg"], {"units": "deg"})},
                      attrs={"section": section, "re": float(re), "source": source, "n_crit": float(n_crit)})
