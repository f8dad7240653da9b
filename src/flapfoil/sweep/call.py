"""The API call `flapfoil.sweep(base=case, axes={...})`: what `flapfoil sweep` runs, from Python."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Callable


def sweep(base=None, axes: dict | None = None, sampling: str = "grid", samples: int = 0, seed: int = 0,
          out: str | Path | None = None, resume: bool = False, processes: int | None = None,
          scheduler: str | None = None, progress: Callable[[int, int], None] | None = None):
    """Run `base` (a Case, dict, TOML path or None) over `axes` ({"motion.strouhal": [0.2, 0.3],
    "motion.alpha_max_deg": {"start": 5, "stop": 30, "num": 6}}): a grid, or a Latin
    hypercube of `samples` points. With `out`, checkpoints and the result stay in that
    folder (and `resume=True` continues there); `processes` runs chunks in local processes,
    `scheduler` ("tcp://HOST:PORT") on a Dask cluster; `progress(done, total)` is called
    after each chunk (a CFD sweep: after each case, a point's foil, with `running=` where the
    callback takes it; sweep.driver.run_sweep).

    Returns the xarray.Dataset that `flapfoil sweep` writes (both foils' metrics over the
    axes, thrust_gain, derived values, error; units in attrs)."""
    import numpy as np

    from ..case import as_case
    from .driver import run_sweep
    from .executors import make_executor
    from .spec import spec_from_dict

    axes_lists = {k: (np.asarray(v).tolist() if not isinstance(v, dict) else v) for k, v in (axes or {}).items()}
    spec = spec_from_dict({"base": as_case(base).given(), "axes": axes_lists,
                           "sweep": {"sampling": sampling, "samples": samples, "seed": seed}})
    executor = make_executor(processes, None, scheduler, None)
    try:
        if out is not None:
            return run_sweep(spec, Path(out), executor, resume=resume, progress=progress)[0]
        with tempfile.TemporaryDirectory(prefix="flapfoil-sweep-") as folder:
            return run_sweep(spec, Path(folder), executor, progress=progress)[0]
    finally:
        executor.close()
