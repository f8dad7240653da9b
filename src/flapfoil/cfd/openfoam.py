"""Running Debian's OpenFOAM (v1912): environment, utilities, MPI, errors.

Every utility needs WM_PROJECT_DIR (else "Could not find mandatory etc entry
'controlDict'"); flapfoil sets it for its subprocesses when unset. mpirun needs
--allow-run-as-root as root."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

from ..errors import InputError

INSTALL = "sudo apt-get install -y openfoam"
DEFAULT_PROJECT_DIR = "/usr/share/openfoam"
LOG_TAIL = 15


class SolverError(RuntimeError):
    """OpenFOAM failed; the message carries the last log lines and the kept case."""


def environment() -> dict[str, str]:
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", DEFAULT_PROJECT_DIR)
    env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")   # containers without CMA
    env.setdefault("OMPI_MCA_mpi_yield_when_idle", "1")                  # ranks yield, do not spin
    return env


def require(*tools: str):
    """InputError (exit 2) with the install line when an OpenFOAM tool is missing."""
    missing = [t for t in tools if shutil.which(t) is None]
    if missing:
        raise InputError(f"simulation.model: 'cfd' needs OpenFOAM ({', '.join(missing)} not found); "
                         f"install it with: {INSTALL}")


def version() -> str:
    """The OpenFOAM version string (part of the cache key)."""
    require("foamDictionary")
    etc = Path(environment()["WM_PROJECT_DIR"]) / "etc" / "bashrc"
    for line in etc.read_text(errors="replace").splitlines() if etc.exists() else []:
        if line.strip().startswith("export WM_PROJECT_VERSION="):
            return line.split("=", 1)[1].strip()
    return "unknown"


def mpi_prefix(processes: int) -> list[str]:
    if processes <= 1:
        return []
    require("mpirun")
    root = ["--allow-run-as-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []
    return ["mpirun", *root, "--oversubscribe", "-np", str(processes)]


def tail(log: Path, n: int = LOG_TAIL) -> str:
    try:
        lines = log.read_text(errors="replace").splitlines()
    except OSError:
        return "(no log)"
    return "\n".join(lines[-n:])


def run(args: list[str], case: Path, log_name: str, cwd: Path | None = None) -> Path:
    """Run an OpenFOAM utility on `case`, its output in case/log.<name>; SolverError on failure."""
    require(args[0])
    log = case / f"log.{log_name}"
    with open(log, "w") as fh:
        code = subprocess.call(args + ["-case", str(case)], cwd=cwd or case, env=environment(),
                               stdout=fh, stderr=subprocess.STDOUT)
    if code != 0:
        raise SolverError(f"{args[0]} failed (exit {code}) in {case}:\n{tail(log)}")
    return log
