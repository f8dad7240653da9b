"""`flapfoil sweep SWEEP.toml` and `flapfoil plot-sweep RESULT`."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from ..errors import InputError
from . import app


def _progress_bar():
    """points done / all, points/s; for a CFD sweep, cases (point x foil) done / all and running."""
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                               TimeElapsedColumn, TimeRemainingColumn)

    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                    TextColumn("{task.fields[rate]}"), TimeElapsedColumn(),
                    TextColumn("ETA"), TimeRemainingColumn())


@app.command()
def sweep(definition: Path = typer.Argument(..., help="sweep file (TOML): [sweep], [base.*], [axes]"),
          out: Path = typer.Option(Path("sweep_out"), "--out", help="folder for checkpoints and the result"),
          resume: bool = typer.Option(False, "--resume", help="keep finished chunks, compute only the missing ones"),
          processes: Optional[int] = typer.Option(None, "--processes", help="run chunks in N local processes"),
          dask: Optional[str] = typer.Option(None, "--dask", help="'local': start a Dask LocalCluster"),
          workers: Optional[int] = typer.Option(None, "--workers", help="workers of --dask local"),
          scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Dask scheduler tcp://HOST:PORT"),
          fmt: Optional[str] = typer.Option(None, "--format", help="zarr or netcdf (default: zarr when installed)")):
    """Run a base case over a grid or a Latin hypercube of case fields; write an xarray Dataset."""
    from ..sweep import load_spec, run_sweep
    from ..sweep.executors import make_executor

    spec = load_spec(definition)
    executor = make_executor(processes, dask, scheduler, workers)
    try:
        with _progress_bar() as bar:
            task = bar.add_task("sweep", total=spec.size, rate="- points/s")

            def progress(done, total, running=None):
                if running is not None:     # a CFD sweep counts cases
                    bar.update(task, description="sweep, cfd cases", total=total, completed=done,
                               rate=f"{running} running")
                    return
                bar.update(task, completed=done)
                speed = bar.tasks[task].speed
                bar.update(task, rate=f"{speed:.4g} points/s" if speed else "- points/s")

            ds, path = run_sweep(spec, out, executor, resume=resume, fmt=fmt, progress=progress)
    finally:
        executor.close()
    bad = int((ds["error"] != "").sum())
    typer.echo(f"{spec.size} points ({bad} with errors, see the 'error' variable) -> {path}")


def _parse_sel(items: list[str]) -> dict:
    out = {}
    for item in items:
        if "=" not in item:
            raise InputError(f"--sel: {item!r} must be AXIS=VALUE")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


@app.command("plot-sweep")
def plot_sweep(result: Path = typer.Argument(..., help="result.zarr, result.nc or the sweep's --out folder"),
               x: str = typer.Option(..., "--x", help="axis on x (name or dotted case path)"),
               y: str = typer.Option(..., "--y", help="axis on y"),
               metric: str = typer.Option("thrust_gain", "--metric", help="variable to map, e.g. efficiency"),
               foil: str = typer.Option("morphing", "--foil", help="symmetric or morphing (per-foil metrics)"),
               sel: List[str] = typer.Option([], "--sel", help="fix another axis: AXIS=VALUE (nearest)"),
               reduce: str = typer.Option("max", "--reduce", help="max, mean or min over the remaining axes"),
               out: Optional[Path] = typer.Option(None, "--out", help="PNG path (default: beside the result)")):
    """Contour map of a sweep metric over two axes, the paper's point marked."""
    from ..sweep.dataset import open_result
    from ..sweep.maps import map_figure

    ds = open_result(result)
    base = result if result.is_dir() and not result.name.endswith(".zarr") else result.parent
    path = out or base / f"map_{metric}_{x}_{y}.png".replace("/", "_")
    if path.parent and not path.parent.exists():
        raise InputError(f"--out: folder {path.parent} does not exist")
    map_figure(ds, metric, x, y, path, foil=foil, sel=_parse_sel(sel), reduce=reduce)
    typer.echo(str(path))
