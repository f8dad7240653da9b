"""One foil's CFD run: its inputs (`Job`), the OpenFOAM case they make, and the cache key.

The time grid is the History's (whole cycles, `steps_per_cycle` samples a cycle); the rigid
motion table is the Motion's own samples, so the CFD moves exactly as every other model's
foil. The mesh is made at the first sample's pose and camber; the tables are relative to it.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from . import diffusivity, foamcase, mesh, results
from .geometry import Surface, to_body
from .table import CfdTable

#: Options that do not change the result (not part of the cache key).
RESULT_NEUTRAL = ("processes", "keep_case")
#: Bump when a change of the case files or their reading changes results (invalidates the cache).
SCHEMA = 2


@dataclass(frozen=True, eq=False)
class Job:
    family: object
    chord: float
    pivot: float
    span: float
    speed: float
    density: float
    viscosity: float
    t: np.ndarray            # History time grid (s), whole cycles
    h: np.ndarray            # heave (m)
    theta: np.ndarray        # pitch (rad, nose up)
    delta: np.ndarray        # camber command
    steps_per_cycle: int
    options: CfdTable

    @property
    def morphing(self) -> bool:
        return bool(np.any(self.delta != self.delta[0]))

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0])

    @property
    def period(self) -> float:
        return self.dt * self.steps_per_cycle

    @property
    def end_time(self) -> float:
        return self.dt * len(self.t)

    @property
    def level(self) -> mesh.Level:
        return replace(mesh.LEVELS[self.options.mesh], reynolds=self.speed * self.chord / self.viscosity)

    @property
    def pose0(self) -> tuple[float, float]:
        return float(self.h[0]), float(self.theta[0])

    def surface(self) -> Surface:
        return mesh.foil_surface(self.family, self.level)

    def wall_points(self, surf: Surface, delta: float) -> np.ndarray:
        """World positions at the mesh's pose of the foil nodes at camber `delta`."""
        return mesh.place(to_body(surf.points(self.family, delta), self.chord, self.pivot), self.pose0)

    @property
    def crossing_time(self) -> float:
        """Time the fastest wall point takes to cross the smallest wall cell (the leading edge's):
        h_min / v_max, v_max the rigid motion's largest wall speed plus the camber's (its largest
        rate times the largest shift of a wall node per unit camber): the scale of the
        Courant-limited step (measured: the mean step is about 0.4 max_courant times this on the
        paper's coarse case, 0.1 inside the tests' fast camber ramp)."""
        v_max = float(np.max(np.hypot(self.speed + np.abs(np.gradient(self.theta, self.t)) * self.chord,
                                      np.gradient(self.h, self.t))))
        if self.morphing:
            surf = self.surface()
            shift = np.max(np.linalg.norm(self.wall_points(surf, 1.0) - self.wall_points(surf, -1.0), axis=1)) / 2
            v_max += float(np.max(np.abs(np.gradient(self.delta, self.t)))) * shift
        return self.level.surface_le * self.chord / v_max

    def as_json(self) -> dict:
        """Everything `flapfoil cfd read` needs to turn the finished case into a History."""
        return {"schema": SCHEMA, "family": self.family.key, "chord": self.chord, "pivot": self.pivot,
                "span": self.span, "speed": self.speed, "density": self.density, "viscosity": self.viscosity,
                "t": self.t.tolist(), "h": self.h.tolist(), "theta": self.theta.tolist(),
                "delta": self.delta.tolist(), "steps_per_cycle": self.steps_per_cycle,
                "options": self.options.model_dump(), "thickness": mesh.THICKNESS}


def _periodic(x: np.ndarray, extra: int) -> np.ndarray:
    """x followed by its first `extra` samples (the motion is periodic in whole cycles)."""
    return np.concatenate([x, x[:extra]])


def write_samples(steps_per_cycle: int) -> int:
    """History samples between two written states: the divisor of a cycle's samples nearest an
    eighth of it (in ratio). OpenFOAM counts its writes and its pressure samples from the time a run
    starts at, so a run resumed from a written state then samples on the History's grid and
    ends on its last sample."""
    divisors = [q for q in range(1, steps_per_cycle + 1) if steps_per_cycle % q == 0]
    return min(divisors, key=lambda q: abs(math.log(8 * q / steps_per_cycle)))


def files(job: Job, wall: bool = True) -> dict[str, str]:
    """Path (relative to the case) -> text of every file but the mesh (and, without `wall`, but
    the morphing wall's shape table)."""
    o, morphing = job.options, job.morphing
    n = len(job.t)
    t_ext = job.dt * np.arange(n + 2)
    out = {
        "system/controlDict": foamcase.control_dict(
            job.end_time, o.max_courant, max_step=job.period / 400, first_step=0.05 * job.crossing_time,
            write_interval=job.dt * write_samples(job.steps_per_cycle), density=job.density,
            sample_interval=job.dt if morphing else None),
        "system/fvSchemes": foamcase.fv_schemes(),
        "system/fvSolution": foamcase.fv_solution(morphing),
        "system/decomposeParDict": foamcase.decompose_dict(o.processes),
        "constant/dynamicMeshDict": foamcase.dynamic_mesh_dict(morphing, (0.0, job.pose0[0])),
        "constant/transportProperties": foamcase.transport_properties(job.viscosity),
        "constant/turbulenceProperties": foamcase.turbulence_properties(o.turbulence),
        "constant/motion.dat": foamcase.motion_table(t_ext, _periodic(job.h, 2), _periodic(job.theta, 2)),
        "flapfoil.json": json.dumps(job.as_json()),
    }
    out.update({f"0/{k}": v for k, v in foamcase.initial_fields(
        job.speed, job.chord, job.viscosity, o.turbulence, morphing).items()})
    if morphing and wall:
        out.update(_displacement_files(job))
    return out


#: knot spacing of the wall's shape inside the camber ramps / (max_courant x crossing_time): about a
#: ninth of the mean solver step on the paper's case, a third of the step in the tests' fast ramp (docs/cfd.md).
#: timeVaryingMappedFixedValue interpolates linearly in time: with knots at the samples alone the
#: wall's velocity jumps at each sample of a ramp and the force is a train of impulses; knots as
#: far apart as the solver's steps alias with them.
RAMP_KNOT_SPACING = 1 / 24


def wall_knots(job: Job) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times, camber and pitch of the wall's shape table: every sample, plus, in every sample
    interval where the camber changes, knots every RAMP_KNOT_SPACING max_courant crossing_time
    (at most) on the samples' monotone cubic (PCHIP: no overshoot past the end cambers) and, for
    the pitch that turns the displacement, on their cubic spline (the rigid motion's table is
    splined too: tabulated6DoFMotion)."""
    from scipy.interpolate import CubicSpline, PchipInterpolator

    t = job.dt * np.arange(len(job.t) + 1)
    delta, theta = _periodic(job.delta, 1), _periodic(job.theta, 1)
    m = math.ceil(job.dt / (RAMP_KNOT_SPACING * job.options.max_courant * job.crossing_time))
    ramps = np.flatnonzero(np.diff(delta) != 0)
    times = np.sort(np.concatenate([t, (t[ramps, None] + job.dt * np.arange(1, m) / m).ravel()]))
    at_sample = np.isin(times, t)
    return (times, np.where(at_sample, np.interp(times, t, delta), PchipInterpolator(t, delta)(times)),
            np.where(at_sample, np.interp(times, t, theta), CubicSpline(t, theta)(times)))


def _displacement_files(job: Job) -> dict[str, str]:
    """Displacement of the foil nodes from the mesh's camber at every knot of `wall_knots`
    (linear in time between them). v1912's solidBodyDisplacementLaplacian adds it to the rigidly
    moved points, in the world frame: so it is the body-frame change of shape turned by the pitch
    since the mesh's pose (checked against moveDynamicMesh in the tests)."""
    surf = job.surface()
    base = job.wall_points(surf, float(job.delta[0]))
    folder = "constant/boundaryData/foil"
    out = {f"{folder}/points": foamcase.boundary_points(base, mesh.THICKNESS)}
    for time, delta, theta in zip(*wall_knots(job)):
        moved = job.wall_points(surf, float(delta)) - base
        turn = theta - job.theta[0]
        c, s = np.cos(turn), np.sin(turn)          # nose-up turn: clockwise
        moved = np.stack([c * moved[:, 0] + s * moved[:, 1], -s * moved[:, 0] + c * moved[:, 1]], axis=-1)
        out[f"{folder}/{time:.10g}/pointDisplacement"] = foamcase.boundary_displacement(moved)
    return out


def key(job: Job) -> str:
    """Hash of everything that determines the result: the case files, the mesh inputs, the
    OpenFOAM version and SCHEMA."""
    from . import openfoam

    h = hashlib.sha256()
    mesh_inputs = {"family": job.family.key, "delta0": float(job.delta[0]), "chord": job.chord,
                   "pivot": job.pivot, "level": asdict(job.level), "domain": job.options.domain_chords,
                   "pose": job.pose0, "gmsh": _gmsh_version(), "openfoam": openfoam.version(), "schema": SCHEMA}
    h.update(json.dumps(mesh_inputs, sort_keys=True).encode())
    meta = job.as_json()
    meta["options"] = {k: v for k, v in meta["options"].items() if k not in RESULT_NEUTRAL}
    h.update(json.dumps(meta, sort_keys=True).encode())
    for name, text in sorted(files(job, wall=False).items()):
        if name not in ("system/decomposeParDict", "flapfoil.json"):
            h.update(name.encode())
            h.update(text.encode())
    if job.morphing:        # the wall's shape table is a function of the surface and its knots
        h.update(b"wall knots")
        for a in wall_knots(job):
            h.update(np.ascontiguousarray(a, dtype=float).tobytes())
    return h.hexdigest()[:24]


def _gmsh_version() -> str:
    return mesh.gmsh_module().__version__


def write(job: Job, case: Path) -> dict:
    """Write the complete OpenFOAM case (mesh included) into `case`; returns the mesh check."""
    case = case.resolve()          # the utilities run in the case and are told its path
    case.mkdir(parents=True, exist_ok=True)
    for name, text in files(job).items():
        if name == "system/fvSolution":
            text = foamcase.with_dic_smoother(foamcase.without_flux_correction(text))
            text = foamcase.for_ranks(text) if job.options.processes > 1 else text
        path = case / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    mesh.polymesh(case, job.family, float(job.delta[0]), job.chord, job.pivot, job.level,
                  job.options.domain_chords, job.pose0)
    if job.morphing:
        diffusivity.write_frozen(case)
    _write_wall(job, case / results.WALL)
    report = mesh.check(case)
    (case / "Allrun").write_text(allrun(job.options.processes))
    os.chmod(case / "Allrun", 0o755)
    return report


def _write_wall(job: Job, path: Path):
    """The foil nodes' body-frame positions over a grid of camber commands (for the camber power)."""
    surf = job.surface()
    grid = np.linspace(-1.0, 1.0, 201)
    points = np.stack([to_body(surf.points(job.family, d), job.chord, job.pivot) for d in grid])
    np.savez(path, delta=grid, points=points)


def allrun(processes: int) -> str:
    """A script that runs the case anywhere OpenFOAM v1912+ is installed (e.g. a cluster)."""
    parallel = f"""decomposePar -force -constant > log.decomposePar 2>&1
# run from a subfolder: the mapped foil displacement is looked up relative to it (../constant)
(cd system && mpirun --allow-run-as-root --oversubscribe -np {processes} pimpleFoam -parallel -case .. > ../log.pimpleFoam 2>&1)"""
    return f"""#!/usr/bin/env bash
# OpenFOAM case written by flapfoil (`flapfoil cfd read` turns the finished case into results).
set -euo pipefail
cd "$(dirname "$0")"
export WM_PROJECT_DIR=${{WM_PROJECT_DIR:-/usr/share/openfoam}}
{parallel if processes > 1 else "pimpleFoam > log.pimpleFoam 2>&1"}
"""
