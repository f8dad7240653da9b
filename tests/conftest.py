"""Shared fixtures. Polar tables are cached in a per-session temporary directory, so
tests never touch the user's cache and always exercise the real sources."""

from __future__ import annotations

import fcntl
import os
import shutil
import tempfile
from pathlib import Path

import pytest

os.environ.setdefault("FLAPFOIL_CACHE_DIR", tempfile.mkdtemp(prefix="flapfoil-test-cache-"))
os.environ.setdefault("MPLBACKEND", "Agg")
# shared by the xdist workers (they inherit the environment of the process that imports this first)
os.environ.setdefault("FLAPFOIL_TEST_LOCKS", tempfile.mkdtemp(prefix="flapfoil-test-locks-"))


def pytest_configure(config):
    config.addinivalue_line("markers", "alone: run with no other test beside it (MPI ranks need every core)")


@pytest.fixture(autouse=True)
def _share_the_machine(request):
    """Tests marked `alone` wait for the running tests of the other xdist workers and keep new
    ones from starting (MPI ranks sharing a core with a third busy process wait a scheduler slice
    at every reduction: seconds per step). A gate lock in front of a shared/exclusive lock gives
    the exclusive request priority."""
    folder = Path(os.environ["FLAPFOIL_TEST_LOCKS"])
    with open(folder / "gate", "a") as gate, open(folder / "run", "a") as run:
        fcntl.flock(gate, fcntl.LOCK_EX)
        if request.node.get_closest_marker("alone"):
            fcntl.flock(run, fcntl.LOCK_EX)
        else:
            fcntl.flock(run, fcntl.LOCK_SH)
            fcntl.flock(gate, fcntl.LOCK_UN)
        try:
            yield
        finally:
            fcntl.flock(run, fcntl.LOCK_UN)
            fcntl.flock(gate, fcntl.LOCK_UN)


def made_once(name: str, make) -> Path:
    """The folder `name` that `make(folder)` fills once a test session, on whichever xdist worker
    asks first; the others wait on its lock and find it made. For costly runs (a CFD case) that
    several workers' module fixtures start from: copy it before changing it."""
    folder = Path(os.environ["FLAPFOIL_TEST_LOCKS"]) / name
    with open(folder.with_suffix(".lock"), "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not folder.with_suffix(".made").exists():
            shutil.rmtree(folder, ignore_errors=True)
            make(folder)
            folder.with_suffix(".made").touch()
    return folder


@pytest.fixture(scope="session")
def paper_case():
    from flapfoil.case import Case

    return Case()


@pytest.fixture(scope="session")
def paper_polars(paper_case):
    """NeuralFoil polar table of the NACA 0012 -> 6412 family at the paper's Re = 1e4."""
    from flapfoil.runner import polars_for

    return polars_for(paper_case)
