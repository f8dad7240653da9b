"""Design-space sweeps: a base case plus axes -> an xarray Dataset of both foils' metrics,
through an in-process, process-pool or Dask executor, checkpointed chunk by chunk.

The package is also the API call `flapfoil.sweep(base=case, axes={...})` (flapfoil.sweep.call)."""

import sys
import types

from .call import sweep as __wrapped__  # noqa: F401  (inspect.signature(flapfoil.sweep) shows the call)
from .driver import run_sweep
from .evaluate import Points, evaluate
from .spec import SweepSpec, load_spec, spec_from_dict

__all__ = ["run_sweep", "evaluate", "Points", "SweepSpec", "load_spec", "spec_from_dict"]


class _CallableModule(types.ModuleType):
    """`flapfoil.sweep` is both this package and the function `flapfoil.sweep.call.sweep`."""

    def __call__(self, *args, **kwargs):
        return self.__wrapped__(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
