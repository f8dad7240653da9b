"""The tasks of a sweep whose points run a reference model (Model.reference: the CFD, minutes per run):
each such point is one task per foil, so that the workers share the runs and a lost worker
loses one run; the other points of a chunk stay one vectorised task. A chunk's result is
assembled from its tasks' results, in the layout of one `evaluate` call over the chunk.

A sweep without a reference model never comes here: its chunks are single tasks, as before.
"""

from __future__ import annotations

from contextlib import ExitStack
from dataclasses import dataclass

import numpy as np

from .. import models
from ..case import case_from_dict
from ..runner import FOILS
from .evaluate import Points, empty_result, evaluate, thrust_gain
from .spec import SweepSpec

MODEL = "simulation.model"


def model_names(spec: SweepSpec) -> set[str]:
    """Every model a point of the sweep may run."""
    axis = [a for a in spec.axes if a.path == MODEL]
    return set(axis[0].values) if axis else {case_from_dict(spec.base, "sweep: base").simulation.model}


def reference(name) -> bool:
    return name in models.MODELS and models.resolve(name).reference


def has_reference(spec: SweepSpec) -> bool:
    return any(reference(m) for m in model_names(spec))


@dataclass(frozen=True)
class Task:
    chunk: int
    rows: np.ndarray        # the task's points, as indices into its chunk
    points: Points

    @property
    def cases(self) -> int:
        """Point x foil runs in the task."""
        return len(self.rows) * len(self.points.foils)


def _models(points: Points) -> list[str]:
    """The model of each point."""
    named = points.values.get(MODEL)
    if named is not None:
        return [str(m) for m in named]
    return [case_from_dict(points.base, "sweep: base").simulation.model] * len(points)


def split(chunk: int, points: Points) -> list[Task]:
    """One task per foil of each reference-model point, one task for the chunk's other points."""
    slow = np.array([reference(m) for m in _models(points)], dtype=bool)
    subset = lambda rows: {p: v[rows] for p, v in points.values.items()}  # noqa: E731
    tasks = []
    if not slow.all():
        rows = np.flatnonzero(~slow)
        tasks.append(Task(chunk, rows, Points(points.base, subset(rows))))
    for i in np.flatnonzero(slow):
        tasks += [Task(chunk, np.array([i]), Points(points.base, subset([i]), (foil,))) for foil in FOILS]
    return tasks


def run(points: Points) -> dict[str, np.ndarray]:
    """`evaluate`, with the models' own progress displays off (a model's `quiet()`, where it has
    one): the sweep shows its own. The unit of work sent to the executors."""
    with ExitStack() as stack:
        for name in set(_models(points)) & set(models.MODELS):
            quiet = getattr(models.resolve(name).module, "quiet", None)
            if quiet is not None:
                stack.enter_context(quiet())
        return evaluate(points)


def assemble(n: int, parts: list[tuple[Task, dict]]) -> dict[str, np.ndarray]:
    """A chunk of `n` points from its tasks' results: each foil's metrics from the task that ran
    it, the derived values and the first error of a point from any; a point with an error gets
    no metrics (as evaluate gives it)."""
    res = empty_result(n)
    for task, part in parts:
        rows = task.rows
        for key, values in part.items():
            foil = key.split(".")[0] if "." in key else None
            if key == "error":
                first = res["error"][rows] == ""
                res["error"][rows[first]] = values[first]
            elif key != "thrust_gain" and (foil is None or foil in task.points.foils):
                res[key][rows] = values
    failed = res["error"] != ""
    for key in res:
        if "." in key:
            res[key][failed] = np.nan
    res["thrust_gain"] = np.where(failed, np.nan, thrust_gain(res, slice(None)))
    return res
