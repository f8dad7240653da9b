"""`flapfoil cfd write | read`: hand a case's (or a sweep's) OpenFOAM runs to a cluster and read them back."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.console import Console

from . import app
from ..errors import InputError
from .output import dumps

cfd_app = typer.Typer(no_args_is_help=True, help="Viscous CFD (OpenFOAM): write a case for a cluster, read it back.")
app.add_typer(cfd_app, name="cfd")


@cfd_app.command("write")
def write(case: Optional[Path] = typer.Argument(None, help="case file or sweep file (TOML); default: the paper's case"),
          out: Path = typer.Option(..., "--out", help="folder for the OpenFOAM cases (symmetric/, morphing/; "
                                                      "a sweep: one such folder per point and a SLURM script)")):
    """Write self-contained OpenFOAM cases (mesh, dictionaries, motion tables, Allrun) for both foils;
    for a sweep file, for every point, with a SLURM array script (submit.slurm)."""
    from ..sweep import cfd_batch
    from .run import load_with_overrides

    if cfd_batch.is_sweep(case):
        from ..sweep import load_spec

        lines = cfd_batch.write_sweep(load_spec(case), case, out)
    else:
        lines = cfd_batch.write_case(load_with_overrides(case), out)
    for line in lines:
        typer.echo(line)


@cfd_app.command("read")
def read(folder: Path = typer.Argument(..., help="folder written by `flapfoil cfd write`, after Allrun"),
         json_out: bool = typer.Option(False, "--json", help="print one JSON object (the `flapfoil run` contract)"),
         out: Optional[Path] = typer.Option(None, "--out", help="write histories (CSV), result.json and figures here "
                                                               "(a sweep: its Dataset; default FOLDER)"),
         fmt: Optional[str] = typer.Option(None, "--format", help="a sweep's Dataset: zarr or netcdf")):
    """Turn finished OpenFOAM cases into the usual results (JSON, histories, figures); a sweep's
    into its Dataset (FOLDER/result.zarr or result.nc, as `flapfoil sweep` writes)."""
    from ..sweep import cfd_batch
    from .run import print_table, write_outputs

    if cfd_batch.is_sweep_folder(folder):
        if json_out:
            raise InputError(f"--json: {folder} holds a sweep; it reads into a Dataset (--out FOLDER, --format)")
        ds, path = cfd_batch.read_sweep(folder, out or folder, fmt)
        bad = int((ds["error"] != "").sum())
        typer.echo(f"{ds['error'].size} points ({bad} not finished or with errors, see the 'error' variable) -> {path}")
        return
    result = cfd_batch.read_case(folder)
    if out is not None:
        write_outputs(result, out)
    if json_out:
        typer.echo(dumps(result.as_json()))
    else:
        print_table(result, Console())
