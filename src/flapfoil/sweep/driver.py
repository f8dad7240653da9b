"""Run a sweep: checkpointed chunks through an executor, then one Dataset on disk."""

from __future__ import annotations

import inspect
from pathlib import Path
from typing import Callable

from . import dataset, tasks
from .checkpoint import Checkpoint
from .evaluate import Points, evaluate
from .executors import InProcess
from .spec import SweepSpec


def chunk_points(spec: SweepSpec, chunks: list[int]):
    """(chunk, Points of the chunk) for each chunk, built lazily."""
    values = spec.point_values()
    parts = spec.chunks()
    for c in chunks:
        yield c, Points(spec.base, {p: v[parts[c]] for p, v in values.items()})


def run_sweep(spec: SweepSpec, folder: Path, executor=None, resume: bool = False, fmt: str | None = None,
              progress: Callable[..., None] | None = None) -> tuple["xarray.Dataset", Path]:
    """Compute the missing chunks (all, unless resuming), then write the Dataset.

    `progress(points_done, points_total)` is called at the start and after each chunk; for a sweep
    of a reference model (the CFD, sweep.tasks) `progress(cases_done, cases_total)` after each case
    (a case: one point's one foil), with `running=R` (cases on the workers now) where the callback
    takes that keyword."""
    fmt = dataset.pick_format(fmt)
    executor = executor or InProcess()
    ck = Checkpoint(Path(folder), spec, resume)
    parts = spec.chunks()
    done = ck.done()
    todo = [c for c in range(len(parts)) if c not in done]
    run = _by_case if tasks.has_reference(spec) else _by_chunk
    results = run(spec, ck, executor, todo, progress)
    flat = dataset.merge(spec, {c: results[c] if c in results else ck.load(c) for c in range(len(parts))})
    ds = dataset.to_dataset(spec, flat)
    return ds, dataset.write(ds, ck.folder, fmt)


def _by_chunk(spec, ck, executor, todo, progress) -> dict:
    """One task per chunk (every point's foils in one vectorised call)."""
    parts = spec.chunks()
    count = sum(len(parts[c]) for c in ck.done())
    if progress:
        progress(count, spec.size)
    results = {}
    for c, result in executor.imap(evaluate, chunk_points(spec, todo)):
        ck.save(c, result)
        results[c] = result            # exactly what the file holds: no need to read it back
        count += len(parts[c])
        if progress:
            progress(count, spec.size)
    return results


def _by_case(spec, ck, executor, todo, progress) -> dict:
    """One task per reference-model point and foil (sweep.tasks); a chunk is saved when its last
    task is in. A resumed sweep reruns the tasks of unsaved chunks: the CFD cache answers the
    finished cases at once and resumes the others from their last written time."""
    parts = spec.chunks()
    work = [t for c, points in chunk_points(spec, todo) for t in tasks.split(c, points)]
    total, count = 2 * spec.size, 2 * sum(len(parts[c]) for c in ck.done())
    pending = {c: [t for t in work if t.chunk == c] for c in todo}
    finished: dict[int, list] = {c: [] for c in todo}
    left = len(work)
    report = _reporter(progress)
    report(count, total, executor.running(left))
    results = {}
    for i, result in executor.imap(tasks.run, ((i, t.points) for i, t in enumerate(work))):
        task = work[i]
        finished[task.chunk].append((task, result))
        if len(finished[task.chunk]) == len(pending[task.chunk]):
            results[task.chunk] = tasks.assemble(len(parts[task.chunk]), finished.pop(task.chunk))
            ck.save(task.chunk, results[task.chunk])
        count, left = count + task.cases, left - 1
        report(count, total, executor.running(left))
    return results


def _reporter(progress):
    """report(done, total, running): `progress` called with `running=` where it takes it."""
    if progress is None:
        return lambda done, total, running: None
    try:
        params = inspect.signature(progress).parameters.values()
    except (TypeError, ValueError):
        params = []
    if any(p.name == "running" or p.kind == p.VAR_KEYWORD for p in params):
        return lambda done, total, running: progress(done, total, running=running)
    return lambda done, total, running: progress(done, total)
