"""`flapfoil cfd write | read`: hand a case's OpenFOAM runs to a cluster and read them back."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer
from rich.console import Console

from . import app
from ..errors import InputError
from .output import dumps, out_dir, write_atomic

cfd_app = typer.Typer(no_args_is_help=True, help="Viscous CFD (OpenFOAM): write a case for a cluster, read it back.")
app.add_typer(cfd_app, name="cfd")

CASE_FILE = "case.json"


@cfd_app.command("write")
def write(case: Optional[Path] = typer.Argument(None, help="case file (TOML); default: the paper's case"),
          out: Path = typer.Option(..., "--out", help="folder for the two OpenFOAM cases (symmetric/, morphing/)")):
    """Write self-contained OpenFOAM cases (mesh, dictionaries, motion tables, Allrun) for both foils."""
    from ..cfd import job as jobs
    from ..case import as_json, derive, setup_of
    from ..models import cfd
    from ..runner import FOILS, case_for_model, motion_for
    from .run import load_with_overrides

    c = case_for_model(load_with_overrides(case), "cfd")
    d = derive(c)
    folder = out_dir(out)
    setup = setup_of(c, c.table("cfd"))
    for foil in FOILS:
        report = jobs.write(cfd.jobs(setup, motion_for(c, foil, d))[0], folder / foil)
        typer.echo(f"{folder / foil}: {report['cells']} cells, checkMesh {'OK' if report['ok'] else 'FAILED'}; "
                   f"run {folder / foil / 'Allrun'}")
    write_atomic(folder / CASE_FILE, dumps(as_json(c)))


@cfd_app.command("read")
def read(folder: Path = typer.Argument(..., help="folder written by `flapfoil cfd write`, after Allrun"),
         json_out: bool = typer.Option(False, "--json", help="print one JSON object (the `flapfoil run` contract)"),
         out: Optional[Path] = typer.Option(None, "--out", help="write histories (CSV), result.json and figures here")):
    """Turn finished OpenFOAM cases into the usual results (JSON, histories, figures)."""
    from ..case import case_from_dict, derive, setup_of
    from ..cfd import results
    from ..models import cfd
    from ..runner import FOILS, RunResult, foil_metrics, motion_for
    from .run import print_table, write_outputs

    source = folder / CASE_FILE
    if not source.exists():
        raise InputError(f"{folder}: not a folder written by `flapfoil cfd write` (no {CASE_FILE})")
    c = case_from_dict(json.loads(source.read_text()), str(source))
    d = derive(c)
    setup = setup_of(c, c.table("cfd"))
    histories = {}
    for foil in FOILS:
        case_dir = folder / foil
        try:
            forces = results.read(case_dir, json.loads((case_dir / "flapfoil.json").read_text()))
        except FileNotFoundError as err:
            raise InputError(f"{case_dir}: no results yet ({err}); run its Allrun first") from None
        histories[foil] = cfd.history(setup, motion_for(c, foil, d), [forces])
    result = RunResult(c, d, "cfd", histories, {f: foil_metrics(c, f, h, d) for f, h in histories.items()})
    if out is not None:
        write_outputs(result, out)
    if json_out:
        typer.echo(dumps(result.as_json()))
    else:
        print_table(result, Console())
