"""CFD sweeps for real: OpenFOAM cases as Dask tasks, one per point and foil, on a LocalCluster of
two worker processes on loopback, one worker killed with SIGKILL while its solver runs; the same
sweep serially in process; `flapfoil cfd write` of the sweep (cases and SLURM array script) and
`flapfoil cfd read` gathering the finished cases into the sweep's Dataset."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from cli_helpers import run_subprocess
from flapfoil.cfd import solve
from flapfoil.sweep import run_sweep, spec_from_dict
from flapfoil.sweep.dataset import open_result
from test_cfd import SOLVER_REPRODUCIBILITY, TINY, _content, _differing

distributed = pytest.importorskip("distributed")
psutil = pytest.importorskip("psutil")

from flapfoil.sweep.executors import Dask  # noqa: E402

#: Two Re = 1000 points (TINY's one-cycle case) that differ in the morphing foil's camber ramp only:
#: three distinct OpenFOAM cases, the symmetric one shared through the cache and its lock.
SWEEP = {"base": TINY, "axes": {"motion.camber_transition_time": [0.02, 0.03]}}
METRICS = ("mean_thrust_n", "mean_vertical_n", "peak_vertical_n", "thrust_coefficient", "mean_power_w",
           "efficiency", "peak_thrust_n")


def _toml(data: dict) -> str:
    import json

    lines = []
    for name, table in data["base"].items():
        lines += [f"[base.{name}]"] + [f"{k} = {json.dumps(v)}" for k, v in table.items()]
    lines += ["[axes]"] + [f'"{k}" = {json.dumps(v)}' for k, v in data["axes"].items()]
    return "\n".join(lines) + "\n"


def _written(case: Path) -> list[Path]:
    """The time folders a serial case has written (0 excepted), earliest first."""
    out = []
    for p in case.iterdir():
        try:
            t = float(p.name)
        except ValueError:
            continue
        if t > 0 and (p / "U").exists():
            out.append((t, p))
    return [p for _, p in sorted(out)]


def _times(case: Path) -> list[float]:
    return [float(p.name) for p in _written(case)]


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The sweep in process on the session's CFD cache, started in a thread (the Dask test runs
    beside it); `.result()` is (its output folder, the cache's cfd folder). The first point is
    TINY itself: where test_cfd's `flapfoil run` of TINY ran first on this worker, its two cases
    come from the cache (they are the same cases, serially run)."""
    out = tmp_path_factory.mktemp("serial-sweep")
    spec = spec_from_dict(SWEEP)
    with ThreadPoolExecutor(1) as pool:
        future = pool.submit(lambda: (run_sweep(spec, out, fmt="netcdf")[1].parent, solve.cache_root()))
        yield future
        future.result()


class Killer(threading.Thread):
    """Waits until a worker's solver has written its first time folder, then SIGKILLs that worker
    process and times how long its orphaned solver lives on."""

    def __init__(self, workers: set[int], cache: Path):
        super().__init__(daemon=True)
        self.workers, self.cache, self.seen = workers, cache, {}
        self.done = threading.Event()

    def run(self):
        deadline = time.monotonic() + 3000
        while not self.done.is_set() and time.monotonic() < deadline:
            for proc in psutil.process_iter(["pid", "ppid", "cmdline"]):
                cmd = proc.info["cmdline"] or []
                if proc.info["ppid"] in self.workers and cmd[:1] == ["pimpleFoam"] and "-case" in cmd:
                    case = Path(cmd[cmd.index("-case") + 1])
                    if case.parent == self.cache and _times(case):
                        return self.kill(proc, case)
            time.sleep(0.1)

    def kill(self, solver, case: Path):
        self.seen.update(case=case, written=_times(case), victim=solver.info["ppid"], solver=solver.pid)
        os.kill(solver.info["ppid"], signal.SIGKILL)
        start = time.monotonic()
        while time.monotonic() - start < 60:
            try:
                if solver.status() == psutil.STATUS_ZOMBIE:
                    break
            except psutil.NoSuchProcess:
                break
            time.sleep(0.05)
        self.seen["solver_lived_s"] = time.monotonic() - start


@pytest.mark.xdist_group("cfd-long")
def test_cfd_sweep_on_dask_survives_a_killed_worker(serial, tmp_path):
    """Four cases (two points x two foils) on two workers; one worker is killed once its solver has
    written a time folder. The nanny restarts it, the scheduler reruns the task, and the case resumes
    from its last written time (not from 0): the sweep equals the serial run within pimpleFoam's
    run-to-run spread (test_cfd.SOLVER_REPRODUCIBILITY). Progress counts cases done and running."""
    cache = tmp_path / "cache"
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None, env={"FLAPFOIL_CACHE_DIR": str(cache)})
    ex = Dask(cluster.scheduler_address)
    calls = []
    try:
        killer = Killer(set(ex.client.run(os.getpid).values()), (cache / "cfd").resolve())
        killer.start()
        ds, _ = run_sweep(spec_from_dict(SWEEP), tmp_path / "dask", ex, fmt="netcdf",
                          progress=lambda done, total, running: calls.append((done, total, running)))
        killer.done.set()
        killer.join()
    finally:
        ex.close()
        cluster.close()
    seen = killer.seen
    assert "victim" in seen, "no worker was killed: no solver wrote a time folder in time"
    assert seen["solver_lived_s"] < 30, seen          # the orphan ends at its next write to the dead pipe
    assert not (seen["case"] / "solver.json").exists()
    # the killed case resumed from a written time (the one it had at the kill, or the orphan's next)
    starts = sorted(float(p.name) for p in (seen["case"] / "postProcessing" / "forces").iterdir())
    assert starts[0] == 0 and len(starts) == 2 and starts[1] >= seen["written"][-1], (starts, seen)
    assert (ds["error"] == "").all(), ds["error"].values
    assert calls[0] == (0, 4, 2) and calls[-1][:2] == (4, 4) and calls[-1][2] == 0
    assert [c[0] for c in calls] == sorted(c[0] for c in calls) and all(c[2] <= 2 for c in calls)
    reference = open_result(serial.result()[0])
    for name in METRICS:
        np.testing.assert_allclose(ds[name].values, reference[name].values, rtol=SOLVER_REPRODUCIBILITY,
                                   err_msg=name)
    np.testing.assert_allclose(ds["thrust_gain"], reference["thrust_gain"], rtol=SOLVER_REPRODUCIBILITY)
    with np.errstate(invalid="ignore"):            # a foil's zero mean (0 / 0) is no difference
        worst = max(float(np.nanmax(np.abs(ds[n].values / reference[n].values - 1))) for n in METRICS)
    print(f"killed worker {seen['victim']} on {seen['case'].name} after {seen['written']}; its solver lived "
          f"{seen['solver_lived_s']:.2f} s more; resumed from t = {starts[1]:g} s; largest relative "
          f"difference from the serial run {worst:.2e}")
    for case in sorted((cache / "cfd").glob("*/result.npz")):
        with np.load(case) as a, np.load(serial.result()[1] / case.parent.name / case.name) as b:
            same = all(np.array_equal(a[k], b[k]) for k in ("fx", "fy", "moment_z", "power_camber"))
        print(f"{case.parent.name}: {'bitwise equal to' if same else 'differs from'} the serial run's forces")


@pytest.mark.xdist_group("cfd-long")
def test_cfd_write_of_a_sweep_runs_on_slurm_and_reads_back(serial, tmp_path):
    """`cfd write SWEEP` writes one case per point and foil, byte for byte the cases the sweep ran
    (mesh included), a list of them and a SLURM array script over them; `cfd read` gathers them into
    the sweep's Dataset (unfinished: the reason in `error`). The finished cases are the serial run's
    kept ones (their solver output copied in); the script's array task runs its own case's Allrun.
    `flapfoil sweep` in process and on --processes 2 answers from the cache."""
    folder, cache = serial.result()
    reference = open_result(folder)
    spec_file = tmp_path / "sweep.toml"
    spec_file.write_text(_toml(SWEEP))
    out = tmp_path / "cluster"
    code, stdout, err = run_subprocess(["cfd", "write", spec_file, "--out", out])
    assert code == 0, err
    cases = (out / "cases.txt").read_text().split()
    assert cases == ["p000000/symmetric", "p000000/morphing", "p000001/symmetric", "p000001/morphing"]
    script = (out / "submit.slurm").read_text()
    assert "#SBATCH --array=0-3\n" in script and os.access(out / "submit.slurm", os.X_OK)
    code, stdout, err = run_subprocess(["cfd", "read", out, "--format", "netcdf"])
    assert code == 0, err
    unread = open_result(out)
    assert unread["error"].str.contains("Allrun").all() and np.isnan(unread["mean_thrust_n"]).all()
    for name in cases:
        written = out / name
        meta = _content(written / "flapfoil.json")
        ran = [c for c in cache.iterdir() if _content(c / "flapfoil.json") == meta]
        assert len(ran) == 1, name
        files = [f.relative_to(written) for f in written.rglob("*") if f.is_file() and not f.name.startswith("log.")]
        assert not _differing(ran[0], written, files), name
        shutil.copytree(ran[0] / "postProcessing", written / "postProcessing")
        if name.endswith("symmetric"):         # its final state: the array task's Allrun starts at the end
            last = _written(ran[0])[-1]
            shutil.copytree(last, written / last.name)
    task = cases.index("p000001/symmetric")
    subprocess.run(["bash", str(out / "submit.slurm")], check=True, cwd=tmp_path,
                   env={**os.environ, "SLURM_ARRAY_TASK_ID": str(task)}, capture_output=True)
    assert (out / cases[task] / "log.pimpleFoam").read_text().rstrip().endswith("End")
    assert not (out / cases[0] / "log.pimpleFoam").exists()
    code, stdout, err = run_subprocess(["cfd", "read", out, "--format", "netcdf"])
    assert code == 0 and "0 not finished" in stdout, err
    xr.testing.assert_identical(open_result(out), reference)
    env = {**os.environ, "FLAPFOIL_CACHE_DIR": str(cache.parent)}
    for extra in ([], ["--processes", "2"]):
        code, stdout, err = run_subprocess(["sweep", spec_file, "--out", tmp_path / "again", "--format", "netcdf",
                                            *extra], env=env)
        assert code == 0, err
        xr.testing.assert_identical(open_result(tmp_path / "again"), reference)


def test_a_dead_owner_leaves_no_lock_and_its_solver_is_ended(tmp_path):
    """The case lock is a flock: it goes with a process killed while holding it. A solver that such
    an owner left running (its command line names the case) is ended by the next owner before it
    resumes the case; a recorded pid that is not a solver of the case is left alone."""
    import fcntl
    import json
    import socket
    import sys

    case = tmp_path / "case"
    case.mkdir()
    lock = case.with_suffix(".lock")
    owner = subprocess.Popen([sys.executable, "-c", "import fcntl, sys, time; f = open(sys.argv[1], 'a'); "
                              "fcntl.flock(f, fcntl.LOCK_EX); print('locked', flush=True); time.sleep(600)",
                              str(lock)], stdout=subprocess.PIPE, text=True)
    assert owner.stdout.readline().strip() == "locked"
    with open(lock, "a") as f:
        with pytest.raises(BlockingIOError):
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        owner.send_signal(signal.SIGKILL)
        owner.wait()
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)          # free at once: no stale lock
    orphan = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)", "-case", str(case)])
    bystander = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)"])
    try:
        (case / solve.SOLVER).write_text(json.dumps({"host": socket.gethostname(), "pid": bystander.pid}))
        solve._end_orphan(case)
        assert bystander.poll() is None                         # not a solver of this case
        (case / solve.SOLVER).write_text(json.dumps({"host": socket.gethostname(), "pid": orphan.pid}))
        solve._end_orphan(case)
        assert orphan.wait(timeout=5) == -signal.SIGTERM
    finally:
        for p in (orphan, bystander):
            p.kill()
            p.wait()
