"""`flapfoil validate`: models vs Theodorsen/Garrick theory and oscillating-foil experiments."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.progress import Progress

from . import app
from ..errors import InputError
from .output import out_dir, write_atomic


@app.command()
def validate(out: Optional[Path] = typer.Option(None, "--out", help="folder for report.md and the figures"),
             against: Optional[str] = typer.Option(None, "--against", help="cfd: the fast models against the "
                                                   "stored OpenFOAM reference set (docs/cfd.md)"),
             models: Optional[str] = typer.Option(None, "--models", help="comma-separated models (default: all registered)"),
             steps: int = typer.Option(64, "--steps", help="time steps per cycle of the sweeps (8..4096)"),
             polars: str = typer.Option("neuralfoil", "--polars", help="neuralfoil, xfoil or a CSV polar file")):
    """Write a validation report (Markdown + figures) comparing every model with theory and experiments;
    with dynamic-stall, also its measured-loop section (rms errors, dynamic_stall_loops.png)."""
    from ..models import fast_models
    from ..validation import experiments as v
    from ..validation import theory

    if against not in (None, "cfd"):
        raise InputError(f"--against: {against!r} unknown; allowed: cfd")
    # against the 2D CFD: the 2D fast models only
    allowed = v.model_names() if against is None else fast_models(two_dimensional=True)
    names = allowed if models is None else [m.strip() for m in models.split(",") if m.strip()]
    unknown = [m for m in names if m not in allowed]
    if unknown or not names:
        raise InputError(f"--models: unknown model(s) {', '.join(unknown) or '(none given)'}; "
                         f"allowed: {', '.join(allowed)}")
    if not 8 <= steps <= 4096:
        raise InputError(f"--steps: {steps} out of range; allowed 8..4096")
    if against is not None:
        return against_cfd(names, out)
    if out is None:
        raise InputError("--out: a folder for the report is needed (or give --against cfd)")
    folder = out_dir(out)
    experiments = v.load_experiments()
    results, gains = {}, {}
    points = len(v.ALPHA_MAX_DEG) * len(v.STROUHAL)
    with Progress(transient=True) as bar:
        task = bar.add_task("validating", total=len(names) * (points + 1))
        for name in names:
            bar.update(task, description=name)
            results[name] = v.sweep_model(name, steps, polars, progress=lambda: bar.advance(task))
            gains[name] = v.default_case_gains(name)
            bar.update(task, completed=(names.index(name) + 1) * (points + 1))
    garrick = theory.sweep_garrick()
    v.figure(results, garrick, experiments, folder / "validation.png")
    stall_lines = None
    if "dynamic-stall" in names:
        from ..validation import stall_loops

        loops = stall_loops.compare()
        stall_loops.figure(loops, folder / "dynamic_stall_loops.png")
        stall_lines = stall_loops.report_lines(loops, "dynamic_stall_loops.png")
    text = v.report(results, garrick, experiments, gains, "validation.png", stall_lines)
    if "panel" in names:
        from ..panel import u2diif

        u2diif.figure(folder / "u2diif.png")
        text += u2diif.report_section("u2diif.png")
    write_atomic(folder / "report.md", text)
    typer.echo(str(folder / "report.md"))


def against_cfd(names: list[str], out: Path | None):
    """Every fast model on the CFD reference set: per-point values and rms errors (table, report)."""
    from rich.console import Console
    from rich.table import Table

    from ..cfd import reference
    from ..validation import cfd

    rows = reference.load()
    with Progress(transient=True) as bar:
        task = bar.add_task("fast models vs cfd", total=len(rows) * len(names))
        entries = cfd.compare(rows, names, progress=lambda: bar.advance(task))
    errors = cfd.errors([e for e in entries if e["mesh"] == cfd.SET_MESH])
    n_set = sum(r["mesh"] == cfd.SET_MESH for r in rows)
    table = Table(title=f"fast models against the CFD reference set ({n_set} points, {cfd.SET_MESH} mesh, both "
                        "foils); rms error (mean model / cfd)")
    for column in ("model", "C_T", "efficiency", "thrust gain", "peak vertical [N]"):
        table.add_column(column, justify="left" if column == "model" else "right", no_wrap=column == "model")
    first = next(iter(errors.values()))
    table.add_row("(CFD rms value)", *(f"{first[k + '_cfd_rms']:.3f}" for k in cfd.KEYS))
    for name, e in errors.items():
        table.add_row(name, *(f"{e[k + '_rms_error']:.3f} ({e[k + '_mean_ratio']:.2f})" for k in cfd.KEYS))
    Console().print(table)
    changes = cfd.mesh_changes(rows)
    if changes:
        typer.echo(cfd.mesh_summary(changes))
    if out is not None:
        folder = out_dir(out)
        write_atomic(folder / "report_cfd.md", cfd.report(rows, entries, errors))
        typer.echo(str(folder / "report_cfd.md"))
