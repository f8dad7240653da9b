"""CFD cases for a cluster without Dask, and their results read back (`flapfoil cfd write | read`).

One case:   DIR/case.json, DIR/symmetric/, DIR/morphing/ (each a self-contained OpenFOAM case
            with its Allrun; flapfoil.json says how to read it back).
A sweep:    DIR/sweep.toml (the sweep file), DIR/pNNNNNN/ (point N, laid out as one case),
            DIR/errors.json (points that cannot run, with the reason), DIR/cases.txt (one case
            folder a line) and DIR/submit.slurm, a SLURM array script whose task K runs the Allrun
            on line K + 1. Reading gathers the finished cases into the Dataset `flapfoil sweep`
            gives (unfinished or unrunnable points: NaN, their reason in `error`).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from .. import metrics
from ..case import as_json, case_from_dict, derive, setup_of
from ..errors import InputError
from ..files import out_dir, write_atomic
from ..runner import FOILS, RunResult, case_for_model, foil_metrics, motion_for
from . import dataset
from .evaluate import derived_columns, empty_result
from .spec import SweepSpec, case_data

CASE_FILE = "case.json"
SWEEP_FILE = "sweep.toml"
ERRORS = "errors.json"
CASES = "cases.txt"
SLURM = "submit.slurm"


def write_case(case, folder: Path) -> list[str]:
    """Both foils' OpenFOAM cases of `case` (as the CFD runs it) in `folder`; a line per case."""
    from ..cfd import job as jobs
    from ..models import cfd

    c = case_for_model(case, "cfd")
    d = derive(c)
    folder = out_dir(folder)
    setup = setup_of(c, c.table("cfd"))
    lines = []
    for foil in FOILS:
        report = jobs.write(cfd.jobs(setup, motion_for(c, foil, d))[0], folder / foil)
        lines.append(f"{folder / foil}: {report['cells']} cells, checkMesh {'OK' if report['ok'] else 'FAILED'}; "
                     f"run {folder / foil / 'Allrun'}")
    write_atomic(folder / CASE_FILE, json.dumps(as_json(c), indent=2))
    return lines


def read_case(folder: Path) -> RunResult:
    """The results of a folder written by `write_case`, after its Allruns (InputError: not yet)."""
    from ..cfd import results
    from ..models import cfd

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
    return RunResult(c, d, "cfd", histories, {f: foil_metrics(c, f, h, d) for f, h in histories.items()})


def point_folder(i: int) -> str:
    return f"p{i:06d}"


def point_case(spec: SweepSpec, values: dict, i: int):
    """The case of point `i` (values: SweepSpec.point_values()) as the CFD runs it; InputError
    when it cannot run."""
    case = case_for_model(case_from_dict(case_data(spec.base, {p: v[i] for p, v in values.items()}),
                                         f"point {i}"), "cfd")
    derive(case)
    return case


def write_sweep(spec: SweepSpec, source: Path, folder: Path) -> list[str]:
    """Every point's cases, the sweep file, the list of cases and the SLURM array script."""
    folder = out_dir(folder)
    values = spec.point_values()
    lines, cases, errors = [], [], {}
    processes = 1
    for i in range(spec.size):
        try:
            case = point_case(spec, values, i)
        except InputError as err:
            errors[i] = str(err)
            continue
        lines += write_case(case, folder / point_folder(i))
        cases += [f"{point_folder(i)}/{foil}" for foil in FOILS]
        processes = max(processes, case.table("cfd").processes)
    write_atomic(folder / SWEEP_FILE, Path(source).read_bytes())
    write_atomic(folder / ERRORS, json.dumps(errors, indent=2))
    write_atomic(folder / CASES, "".join(f"{c}\n" for c in cases))
    write_atomic(folder / SLURM, slurm_script(len(cases), processes))
    os.chmod(folder / SLURM, 0o755)
    return lines + [f"{len(cases)} cases ({len(errors)} points cannot run, see {ERRORS}); on a SLURM cluster: "
                    f"cd {folder} && sbatch {SLURM}"]


def slurm_script(n: int, processes: int) -> str:
    """A SLURM job array of `n` tasks: task K runs the Allrun of case K (line K + 1 of cases.txt)."""
    return f"""#!/usr/bin/env bash
#SBATCH --job-name=flapfoil-cfd
#SBATCH --array=0-{n - 1}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task={processes}
#SBATCH --output=slurm-%A_%a.out
# Written by `flapfoil cfd write SWEEP`: one OpenFOAM case per array task (each case needs
# OpenFOAM v1912+ only). Submit from this folder: sbatch {SLURM}
# (set a --time that fits one run); then gather: flapfoil cfd read .
set -euo pipefail
cd "${{SLURM_SUBMIT_DIR:-$(dirname "$0")}}"
case_dir=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" {CASES})
exec "./$case_dir/Allrun"
"""


def read_sweep(folder: Path, out: Path, fmt: str | None = None):
    """(Dataset, path written in `out`) of a folder written by `write_sweep`: the finished points'
    metrics."""
    from .spec import load_spec

    spec = load_spec(folder / SWEEP_FILE)
    errors = {int(k): v for k, v in json.loads((folder / ERRORS).read_text()).items()}
    flat = empty_result(spec.size)
    for i in range(spec.size):
        if i in errors:
            flat["error"][i] = errors[i]
            continue
        try:
            result = read_case(folder / point_folder(i))
        except InputError as err:
            flat["error"][i] = str(err)
            continue
        for k, v in derived_columns(result.derived).items():
            flat[k][i] = v
        for foil in FOILS:
            for k in metrics.KEYS:
                flat[f"{foil}.{k}"][i] = result.metrics[foil][k]
        flat["thrust_gain"][i] = result.thrust_gain
    ds = dataset.to_dataset(spec, flat)
    return ds, dataset.write(ds, out_dir(out), dataset.pick_format(fmt))


def is_sweep(path: Path | None) -> bool:
    """Whether a TOML file given to `cfd write` is a sweep file (it has [axes])."""
    from ..case import read_toml

    return path is not None and "axes" in read_toml(path)


def is_sweep_folder(folder: Path) -> bool:
    return (folder / SWEEP_FILE).exists()
