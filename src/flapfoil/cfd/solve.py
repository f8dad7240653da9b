"""Run a CFD job: cache, mesh, solver (serial or MPI) with a progress bar, resume, results.

Results are cached under the user cache directory by `job.key`: the same job again is
instant. An interrupted run keeps its case there and resumes from the last written time.
Several runs may go at once (threads of one process, e.g. both foils of a case): they share one
progress display, and `stop()` ends them all.

A run holds its case's lock (an exclusive `flock` on CASE.lock) from the cache look-up to the
result. The kernel drops the lock with its holder, so a run whose process died (a killed Dask
worker) leaves no stale lock; its solver outlives it until its next write to the dead process's
pipe, and is ended by the run that takes the case over (CASE/solver.json names it).

A serial run goes on in parallel on the cores that another run of this process has left (both
foils of a case run at once, and the rigid one ends first): the solver is ended just after its
next written state, the case is decomposed at that time, and the run resumes on the free cores
(`_follow`, `_decompose`). It switches only at a written time (a sample time, so that the resumed
run samples on the History's grid and ends on its last sample: job.write_samples) and only while
the wall keeps its shape (`_rigid`): a restart where the mesh deforms starts with old-old cell
volumes it does not have. The loads change by the parallel solve's own reproducibility.
"""

from __future__ import annotations

import fcntl
import json
import math
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

import numpy as np

from . import foamcase, openfoam, results
from . import job as jobs
from .openfoam import SolverError

RESULT = "result.npz"
MESH_REPORT = "mesh.json"
#: {"host", "pid"} of the solver running on the case (removed when it ends).
SOLVER = "solver.json"
#: A time step below this fraction of the period means the solver has diverged.
COLLAPSED_STEP = 1e-7
#: A serial run takes cores that another run of this process has left only when the rest of it
#: would take longer than this (wall s): the restart on more ranks costs seconds.
WIDEN_AFTER_S = 120.0


def cache_root() -> Path:
    from ..polars.cache import cache_dir

    return cache_dir() / "cfd"


def run(job: jobs.Job, progress: bool | None = None) -> results.Forces:
    """The forces of `job` on its time grid (cached; a second process asking for the same job
    waits for the first one's result instead of running the same case beside it)."""
    openfoam.require("gmshToFoam", "checkMesh", "pimpleFoam")
    case = (cache_root() / jobs.key(job)).resolve()
    case.parent.mkdir(parents=True, exist_ok=True)
    _BEGUN.stops = _stops
    try:
        with open(case.with_suffix(".lock"), "a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            _end_orphan(case)
            return _run_locked(job, case, progress)
    finally:
        del _BEGUN.stops


@contextmanager
def quiet():
    """Runs inside show no progress display of their own (a sweep shows its own)."""
    global _quiet
    with _RUNNING_LOCK:
        _quiet += 1
    try:
        yield
    finally:
        with _RUNNING_LOCK:
            _quiet -= 1


def _end_orphan(case: Path, grace: float = 30.0):
    """End the solver that the case's previous owner left running when its process died (the
    caller holds the case's lock, so no live run owns that solver): SIGTERM, SIGKILL after
    `grace` s, and wait until it is gone, before the case resumes from its last written time."""
    try:
        record = json.loads((case / SOLVER).read_text())
    except (OSError, ValueError):
        return
    pid = record.get("pid")
    if record.get("host") != socket.gethostname() or not _solves(pid, case):
        return
    os.kill(pid, signal.SIGTERM)
    deadline = time.monotonic() + grace
    while _solves(pid, case):
        if time.monotonic() > deadline:
            os.kill(pid, signal.SIGKILL)
        time.sleep(0.1)


def _solves(pid, case: Path) -> bool:
    """Whether process `pid` is a solver of `case`: its command line names the case (Linux /proc;
    a reused pid, a zombie or another system reads False)."""
    try:
        return str(case).encode() in Path(f"/proc/{int(pid)}/cmdline").read_bytes().split(b"\0")
    except (OSError, TypeError, ValueError):
        return False


def stop():
    """Terminate every solver this process is running (another run failed, or an interrupt),
    and keep the runs begun before this call that are still meshing from starting theirs: each
    case stays in the cache and resumes from its last written time."""
    global _stops
    with _RUNNING_LOCK:
        _stops += 1
        running = list(_RUNNING)
    for proc in running:
        if proc.poll() is None:
            proc.terminate()


def _run_locked(job: jobs.Job, case: Path, progress: bool | None) -> results.Forces:
    done = case / RESULT
    if done.exists():
        return results.Forces.load(done)
    if not (case / MESH_REPORT).exists():
        if case.exists():
            shutil.rmtree(case)
        report = jobs.write(job, case)
        (case / MESH_REPORT).write_text(json.dumps(report))
    start = time.perf_counter()
    forces = replace(solve(case, job.options.processes, job.end_time, progress,
                                 "cfd morphing" if job.morphing else "cfd rigid"), wall_s=time.perf_counter() - start,
                     cells=json.loads((case / MESH_REPORT).read_text())["cells"])
    forces.save(done)
    if not job.options.keep_case:
        for child in case.iterdir():
            if child.name not in (RESULT, "flapfoil.json", MESH_REPORT):
                shutil.rmtree(child) if child.is_dir() else child.unlink()
    return forces


def cached(job: jobs.Job) -> bool:
    """Whether the job's result is in the cache (a run would be instant)."""
    return (cache_root() / jobs.key(job) / RESULT).exists()


def solve(case: Path, processes: int, end_time: float, progress: bool | None = None,
          label: str = "cfd") -> results.Forces:
    """Run a written case to its end time (resuming from its latest written time) and read its forces."""
    march(case, processes, end_time, progress, label)
    return results.read(case, json.loads((case / "flapfoil.json").read_text()))


def march(case: Path, processes: int, until: float, progress: bool | None = None, label: str = "cfd"):
    """Run pimpleFoam on a written case from its latest written time to `until` (s); `label`
    names it on the progress display. A case decomposed before goes on with its own ranks; a
    serial one may go on in parallel part-way (the module doc)."""
    case = case.resolve()          # the solver runs in the case (or below it) and is told its path
    control = case / "system" / "controlDict"
    text = re.sub(r"endTime [^;]+;", f"endTime {until:.10g};", control.read_text(), count=1)
    control.write_text(text)
    interval = float(re.search(r"writeInterval ([^;]+);", text).group(1))   # the first: the state's
    meta = json.loads((case / "flapfoil.json").read_text())
    period = meta["t"][1] * meta["steps_per_cycle"]
    show = (sys.stderr.isatty() and not _quiet) if progress is None else progress
    ranks = _ranks(case) or processes
    while True:
        _restartable(case)
        _drop_superseded_forces(case)
        if ranks > 1 and not _ranks(case):
            _decompose(case, ranks)
        cmd = openfoam.mpi_prefix(ranks) + ["pimpleFoam"] + (["-parallel"] if ranks > 1 else [])
        # in parallel the mapped foil displacement is looked up relative to the working folder
        # (../constant/boundaryData): start the solver one level below the case
        cwd = case / "system" if ranks > 1 else case
        widen = None
        if ranks == 1:                      # the solver's writes count from the time it starts at
            latest = _latest_time_folder(case, "U")
            widen = (_rigid(meta), _time_of(latest) if latest else 0.0, interval)
        if not _follow(cmd + ["-case", str(case)], cwd, case / "log.pimpleFoam", until, period, show, label, widen):
            return
        ranks = max(2, _free_cores())     # its own core, now free, and the one its sibling left


def _rigid(meta: dict):
    """Whether the wall keeps its shape around time t (s): the camber is the same at the samples
    before and after t's sample interval (the shape table moves between samples)."""
    delta, dt = np.asarray(meta["delta"]), meta["t"][1]
    return lambda t: bool(np.ptp(delta[(int(t / dt) + np.arange(-1, 3)) % len(delta)]) == 0)


def _ranks(case: Path) -> int:
    return len(list(case.glob("processor*")))


def _decompose(case: Path, ranks: int):
    """Split the case's latest written time over `ranks` MPI ranks, the mesh's points as moved
    there included (decomposePar splits the mesh as made: a moving mesh resumed from it would jump
    back to its first pose at the first step)."""
    (case / "system" / "decomposeParDict").write_text(foamcase.decompose_dict(ranks))
    solution = case / "system" / "fvSolution"
    solution.write_text(foamcase.for_ranks(solution.read_text()))
    # -constant: constant/ fields too (the morphing foil's mesh-motion diffusivity)
    openfoam.run(["decomposePar", "-force", "-constant", "-latestTime"], case, "decomposePar")
    latest = _latest_time_folder(case, "U")
    moved = latest / "polyMesh" / "points"
    if latest.name == "0" or not moved.exists():
        return
    points = foamcase.read_list(moved.read_text(), 3)
    for rank in case.glob("processor*"):
        index = foamcase.read_list((rank / "constant" / "polyMesh" / "pointProcAddressing").read_text(), 1)
        folder = rank / latest.name / "polyMesh"
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "points").write_text(foamcase.point_field(points[index.astype(int).ravel()]))


def _free_cores() -> int:
    """Cores of this machine that no OpenFOAM solver holds (Linux /proc: every rank is a process;
    a stopped one holds none)."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    busy = 0
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            name, state = stat.read_text().rsplit(")", 1)
        except (OSError, ValueError):
            continue
        busy += name.endswith("(pimpleFoam") and state.split()[0] not in "TtZX"
    return max(0, cores - busy)


_MAPPED_VALUE = re.compile(r"(foil\s*\{[^{}]*?value\s+)nonuniform\s+List<vector>\s*\d+\s*\([^;]*?\)\s*;", re.S)


def _restartable(case: Path):
    """v1912 cannot read back the written state of the foil's timeVaryingMappedFixedValue
    point patch ("compound has already been transferred"): in the latest written time of the
    case (and of each processor folder) its value is reset to zero; the boundary condition
    recomputes it from constant/boundaryData at the first step."""
    for folder in [case, *case.glob("processor*")]:
        latest = _latest_time_folder(folder, "pointDisplacement")
        if latest is not None and latest.name != "0":
            field = latest / "pointDisplacement"
            field.write_text(_MAPPED_VALUE.sub(r"\1uniform (0 0 0);", field.read_text()))


def _latest_time_folder(folder: Path, field: str) -> Path | None:
    """The latest time folder of a (serial or processor) case folder that holds `field`."""
    times = [(t, p) for p in folder.iterdir() if (t := _time_of(p)) is not None and (p / field).exists()]
    return max(times)[1] if times else None


def _time_of(path: Path) -> float | None:
    try:
        return float(path.name)
    except ValueError:
        return None


def _drop_superseded_forces(case: Path):
    """The solver restarts from the latest written time and writes its forces into
    postProcessing/forces/<that time>: the tables of earlier runs that started there or later
    hold only rows it recomputes (and OpenFOAM would write beside them, as force_0.dat)."""
    forces = case / "postProcessing" / "forces"
    if not forces.exists():
        return
    ranks = sorted(case.glob("processor*"))
    start = _time_of(_latest_time_folder(ranks[0] if ranks else case, "U"))
    for run in forces.iterdir():
        began = _time_of(run)
        if began is not None and began >= start:
            shutil.rmtree(run)


_TIME = re.compile(r"^Time = ([0-9.eE+-]+)")
_STEP = re.compile(r"^deltaT = ([0-9.eE+-]+)")


def _follow(cmd: list[str], cwd: Path, log: Path, end_time: float, period: float, progress: bool, label: str,
            widen=None) -> bool:
    """Run the solver, following its log: a progress bar of simulated time; divergence (a
    collapsing time step, a non-zero exit) is a SolverError with the last log lines. With
    `widen` = (rigid, start, interval): once another run of this process has ended, a core is
    free and the rest would take longer than WIDEN_AFTER_S, the solver is ended just after its
    next write (at start + k interval) where rigid(t) holds: True when it ended so."""
    global _ended
    with _DISPLAY.task(label, end_time, progress) as update, open(log, "a") as fh:
        with _RUNNING_LOCK:
            if getattr(_BEGUN, "stops", _stops) != _stops:
                raise SolverError(f"stopped before pimpleFoam started; case kept in {log.parent}")
            proc = subprocess.Popen(cmd, cwd=cwd, env=openfoam.environment(), stdout=subprocess.PIPE,
                                    stderr=subprocess.STDOUT, text=True, bufsize=1)
            _RUNNING.add(proc)
            ended_before = _ended
        record = log.parent / SOLVER
        record.write_text(json.dumps({"host": socket.gethostname(), "pid": proc.pid}))
        start, first, checked, told, now, switch = time.monotonic(), None, 0.0, False, None, None
        try:
            for line in proc.stdout:
                fh.write(line)
                step = _STEP.match(line)
                if step and float(step.group(1)) < COLLAPSED_STEP * period:
                    proc.terminate()
                    proc.wait()
                    raise SolverError(f"pimpleFoam diverged (time step {float(step.group(1)):.3g} s) in "
                                      f"{log.parent}:\n{openfoam.tail(log)}")
                match = _TIME.match(line)
                if match:
                    now = float(match.group(1))
                    first = now if first is None else first
                    update(now)
                    wall = time.monotonic() - start
                    if switch is not None and not told and now > switch * (1 + 1e-9):   # written at switch
                        proc.terminate()
                        told = True
                    elif widen and switch is None and wall - checked > 1.0 and _ended != ended_before and now > first:
                        checked = wall
                        rigid, began, interval = widen
                        written = began + interval * (math.floor((now - began) / interval + 1e-9) + 1)
                        if (wall * (end_time - now) / (now - first) > WIDEN_AFTER_S and written < end_time * (1 - 1e-9)
                                and rigid(written) and _free_cores() > 0):
                            switch = written
        except BaseException:
            if proc.poll() is None:
                proc.terminate()
                proc.wait()
            raise
        finally:
            code = proc.wait()
            record.unlink(missing_ok=True)
            with _RUNNING_LOCK:
                _RUNNING.discard(proc)
                _ended += 1
    if code != 0 and not (told and code == -signal.SIGTERM):
        raise SolverError(f"pimpleFoam failed (exit {code}); case kept in {log.parent}:\n{openfoam.tail(log)}")
    return told


_RUNNING: set[subprocess.Popen] = set()
_RUNNING_LOCK = threading.Lock()
_stops = 0                   # calls of stop() so far
_ended = 0                   # solvers of this process ended so far
_quiet = 0                   # quiet() contexts open
_BEGUN = threading.local()   # .stops: the count when this thread's run began (run())


class _Display:
    """One rich progress display shared by the runs of this process, a bar per run."""

    def __init__(self):
        self.lock, self.progress, self.users = threading.Lock(), None, 0

    @contextmanager
    def task(self, label: str, total: float, show: bool):
        """A bar of simulated time for one run (an update callable; a no-op when not `show`)."""
        if not show:
            yield lambda done: None
            return
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        with self.lock:
            if self.progress is None:
                self.progress = Progress(TextColumn("{task.description}: simulated {task.completed:.3f} / "
                                                    "{task.total:.3f} s"), BarColumn(), TimeRemainingColumn(),
                                         transient=True)
                self.progress.start()
            self.users += 1
            task = self.progress.add_task(label, total=total)
            progress = self.progress
        try:
            yield lambda done: progress.update(task, completed=done)
        finally:
            with self.lock:
                progress.remove_task(task)
                self.users -= 1
                if not self.users:
                    progress.stop()
                    self.progress = None


_DISPLAY = _Display()
