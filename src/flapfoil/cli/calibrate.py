"""`flapfoil calibrate`: refit the CFD-calibrated model (docs/calibrated.md) to the CFD reference set."""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import List, Optional

import typer

from . import app
from .output import dumps, write_atomic


def _samples(reference: Optional[Path], extra: List[Path], mesh: str):
    from ..cfd.reference import load
    from ..errors import InputError
    from ..validation import calibration

    if reference is not None and not reference.is_file():
        raise InputError(f"--reference: no such file {str(reference)!r}")
    samples = calibration.reference_samples(load(reference), mesh)
    for path in extra:
        if not path.is_file():
            raise InputError(f"--samples: no such file {str(path)!r}")
        samples += calibration.load_samples(path)
    if len(samples) < 3:
        raise InputError(f"--mesh: {len(samples)} CFD samples on mesh {mesh!r}; a fit needs at least 3")
    return samples


@app.command()
def calibrate(reference: Optional[Path] = typer.Option(None, "--reference", help="CFD reference CSV (default: the stored set)"),
              samples: List[Path] = typer.Option([], "--samples", help="more CFD runs (JSON, as optimize --verify writes them)"),
              mesh: str = typer.Option("coarse", "--mesh", help="mesh level of the reference rows fitted"),
              base: List[str] = typer.Option([], "--base", help="base model(s) to fit (default: every fast 2D model)"),
              out: Optional[Path] = typer.Option(None, "--out", help="calibration file to write (default: the shipped one)"),
              accuracy: bool = typer.Option(False, "--accuracy", help="also report leave-one-out and held-out errors"),
              json_out: bool = typer.Option(False, "--json", help="print the result as one JSON object")):
    """Fit the Gaussian-process correction of each base model to the CFD runs; write it as data."""
    from ..cfd.reference import FILE
    from ..errors import InputError
    from ..models import calibrated, fast_models
    from ..validation import calibration

    allowed = fast_models(two_dimensional=True)
    for name in base:
        if name not in allowed:
            raise InputError(f"--base: unknown model {name!r}; allowed: {', '.join(allowed)}")
    found = _samples(reference, samples, mesh)
    data = calibration.fit(found, list(base) or None, source=str(reference or FILE) + f", {mesh} mesh"
                           + "".join(f" + {p.name}" for p in samples))
    target = out or Path(str(resources.files("flapfoil").joinpath(calibrated.FILE)))
    write_atomic(target, calibration.dumps(data))
    summary = {"file": str(target), "samples": data["samples"], "default_base": data["default_base"],
               "base_thrust_coefficient_rms_error": data["base_thrust_coefficient_rms_error"]}
    if accuracy:
        summary["accuracy"] = calibration.accuracy(found, data["default_base"])
    if json_out:
        typer.echo(dumps(summary))
        return
    typer.echo(f"fitted {len(found)} CFD samples; default base {data['default_base']} "
               f"(C_T rms relative error {data['base_thrust_coefficient_rms_error'][data['default_base']]:.3f})")
    for name, err in data["base_thrust_coefficient_rms_error"].items():
        typer.echo(f"  {name}: C_T rms relative error {err:.3f}")
    if accuracy:
        for part in ("leave_one_out", "held_out"):
            a = summary["accuracy"][part]
            typer.echo(f"{part}: C_T rms {a['thrust_coefficient_rms_error']:.3f} (base {a['base_thrust_coefficient_rms_error']:.3f}), "
                       f"gain rms {a['thrust_gain_rms_error']:.3f} (base {a['base_thrust_gain_rms_error']:.3f}), "
                       f"within 1 / 2 sigma {a['within_1_sigma']:.2f} / {a['within_2_sigma']:.2f}")
    typer.echo(f"saved {target}")
