"""The OpenFOAM model: real gmsh meshes, real checkMesh, moveDynamicMesh and pimpleFoam runs
(serial and MPI) over short stretches of simulated time, and the CLI around them."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from cli_helpers import run_subprocess
from conftest import made_once
from flapfoil.case import case_from_dict, derive, setup_of
from flapfoil.cfd import foamcase, mesh, openfoam, results, solve
from flapfoil.cfd import job as jobs
from flapfoil.errors import InputError
from flapfoil.models import cfd
from flapfoil.runner import case_for_model, motion_for, run_case
from flapfoil.sections import section_family

#: A quick case: k = 2 pi (one cycle is half a convective time), coarse mesh, small domain.
QUICK = {"motion": {"frequency_hz": 2.0, "heave_over_chord": 0.1, "pitch_amplitude_deg": 10.0,
                    "camber_transition_time": 0.05},
         "simulation": {"model": "cfd", "cycles": 1, "settle_cycles": 0, "steps_per_cycle": 64},
         "cfd": {"mesh": "coarse", "domain_chords": 8}}
SHORT = 0.08  # s of simulated time in the short runs (0.16 cycle; a state is written at T/8 = 0.0625 s)


def _job(data, foil="morphing", **cfd_options):
    """The CFD job of one foil of a case (its [cfd] table updated by `cfd_options`)."""
    data = {**data, "cfd": {**data.get("cfd", {}), **cfd_options}}
    case = case_for_model(case_from_dict(data), "cfd")
    return cfd.jobs(setup_of(case, case.table("cfd")), motion_for(case, foil, derive(case)))[0]


def _mirrored(job):
    return dataclasses.replace(job, h=-job.h, theta=-job.theta, delta=-job.delta)


def _short_run(job, folder, processes=1, until=SHORT):
    jobs.write(job, folder)
    solve.march(folder, processes, until, progress=False)
    return results.table(folder / "postProcessing" / "forces", "force.dat")


# --------------------------------------------------------------------------- set-up and input


def test_sign_pitch_runs_as_finite_rate_and_sign_alpha_is_refused():
    case = case_for_model(case_from_dict({}), "cfd")
    assert case.motion.camber_schedule == "finite-rate" and case.simulation.model == "cfd"
    assert case.motion.camber_transition_time is None and derive(case).camber_transition_time == 0.5   # T/10
    with pytest.raises(InputError, match="camber_schedule.*sign-alpha"):
        case_for_model(case_from_dict({"motion": {"camber_schedule": "sign-alpha"}}), "cfd")


def test_cfd_needs_no_polar_even_where_no_polar_source_has_one():
    """Re = 1100 (Kinsey & Dumas' regime): no polar source is confident there; the CFD builds none."""
    from flapfoil.runner import model_polars

    case = case_for_model(case_from_dict({"flow": {"speed": 1.0, "viscosity": 9.09e-5},
                                         "motion": {"camber_transition_time": 0.1}}), "cfd")
    assert model_polars(case, "cfd") is None
    with pytest.raises(InputError, match="Re = 1100"):
        model_polars(case, "quasi-steady")


@pytest.mark.parametrize("table,message", [({"mesh": "huge"}, "cfd.mesh"), ({"processes": 0}, "cfd.processes"),
                                           ({"max_courant": -1}, "cfd.max_courant"),
                                           ({"turbulence": "LES"}, "cfd.turbulence")])
def test_bad_cfd_values_exit_2(tmp_path, table, message):
    f = tmp_path / "c.toml"
    f.write_text("[cfd]\n" + "\n".join(f"{k} = {json.dumps(v)}" for k, v in table.items()))
    code, _, err = run_subprocess(["run", f, "--model", "cfd", "--json"])
    assert code == 2 and message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_missing_openfoam_is_exit_2_with_the_install_line(tmp_path):
    env = {**os.environ, "PATH": str(Path(sys.executable).parent)}
    code, _, err = run_subprocess(["run", "--model", "cfd", "--json"], env=env)
    assert code == 2 and openfoam.INSTALL in err


def test_missing_gmsh_is_exit_2_with_the_install_line(tmp_path):
    """A gmsh that cannot load (not installed, or its system libraries missing), slowly: both
    foils' threads import it at once, and neither may see it half-initialised."""
    (tmp_path / "gmsh.py").write_text("import time\ntime.sleep(0.3)\n"
                                      "raise OSError('libGLU.so.1: cannot open shared object file')\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")])}
    code, _, err = run_subprocess(["run", "--model", "cfd", "--json"], env=env)
    assert code == 2 and mesh.GMSH_INSTALL in err and err.strip().count("\n") == 0


def test_motion_table_is_relative_to_the_first_pose():
    t = np.array([0.0, 0.1, 0.2])
    rows = re.findall(r"\(([-\d.e]+) \(\(0 ([-\d.e]+) 0\) \(0 0 ([-\d.e]+)\)\)\)",
                      foamcase.motion_table(t, np.array([-0.05, 0.0, 0.05]), np.radians([0.0, 10.0, 5.0])))
    values = np.array(rows, dtype=float)
    np.testing.assert_allclose(values[:, 1], [0.0, 0.05, 0.1])
    np.testing.assert_allclose(values[:, 2], [0.0, -10.0, -5.0])   # nose up is clockwise


def test_the_wall_shape_table_has_knots_inside_the_camber_ramps_only():
    """Every sample is a knot; inside the camber ramps (and nowhere else) knots come at least
    every RAMP_KNOT_SPACING max_courant crossing_time, on a monotone interpolant that never
    passes the end cambers; the rigid foil has no table."""
    job = _job(QUICK)
    t, delta, theta = jobs.wall_knots(job)
    samples = job.dt * np.arange(len(job.t) + 1)
    assert np.all(np.diff(t) > 0) and np.isin(samples, t).all()
    np.testing.assert_array_equal(delta[np.isin(t, samples)], np.r_[job.delta, job.delta[:1]])
    assert np.max(np.abs(delta)) <= 1.0
    gaps = np.diff(t)
    inside = np.repeat(np.diff(np.r_[job.delta, job.delta[:1]]) != 0, np.diff(np.searchsorted(t, samples)))
    assert inside.any() and not inside.all()
    assert np.max(gaps[inside]) <= jobs.RAMP_KNOT_SPACING * job.options.max_courant * job.crossing_time
    np.testing.assert_allclose(gaps[~inside], job.dt)
    rigid = _job(QUICK, "symmetric")
    assert not rigid.morphing and not any(name.startswith("constant/boundaryData") for name in jobs.files(rigid))


def test_written_states_are_whole_samples_that_divide_the_cycle():
    """The solver writes every write_samples(n) History samples: a divisor of the n samples a
    cycle (so the end of every run is a written time), an eighth of the cycle where n allows
    (100 -> 10; a prime count: once a cycle)."""
    assert jobs.write_samples(100) == 10 and jobs.write_samples(257) == 257
    for n in range(8, 400):
        q = jobs.write_samples(n)
        assert n % q == 0 and (n % 8 or q == n // 8)


def test_cache_key_follows_the_inputs_not_the_rank_count():
    base = _job(QUICK)
    assert jobs.key(base) == jobs.key(_job(QUICK, processes=4))
    assert jobs.key(base) != jobs.key(_job(QUICK, mesh="medium"))
    assert jobs.key(base) != jobs.key(_mirrored(base))
    assert jobs.key(base) != jobs.key(_job(QUICK, "symmetric"))


# --------------------------------------------------------------------------- meshes

#: Cells of the paper's section pair at each level (docs/cfd.md), +-5 %.
CELLS = {"coarse": 13_000, "medium": 25_900, "fine": 53_000}


@pytest.mark.parametrize("level", list(mesh.LEVELS))
def test_checkmesh_passes_at_every_level_and_both_extreme_cambers(tmp_path, level):
    family = section_family("NACA0012", "NACA6412")
    for delta in (-1.0, 1.0):
        case = tmp_path / f"{delta:+g}"
        (case / "system").mkdir(parents=True)
        for name, text in (("controlDict", foamcase.control_dict(1, 1, 1, 1, 1, 1000, None)),
                           ("fvSchemes", foamcase.fv_schemes()), ("fvSolution", foamcase.fv_solution(False))):
            (case / "system" / name).write_text(text)
        surf = mesh.polymesh(case, family, delta, 0.1, 1 / 3, mesh.LEVELS[level], 20.0, (0.0, 0.0))
        report = mesh.check(case)
        assert report["ok"], report
        assert report["cells"] == pytest.approx(CELLS[level], rel=0.05)
        assert report["max_non_orthogonality_deg"] < 60, report   # checkMesh itself warns at 70
        assert np.all(np.diff(surf.x[: np.argmin(surf.x) + 1]) < 0)   # upper surface TE -> LE


def test_the_mesh_is_deterministic(tmp_path):
    """The same inputs give the same mesh file, node for node (the solver's iterations follow
    the numbering, so a reordered mesh would move the results at the solver's tolerance). gmsh
    lists some cells' nodes in either direction from one process to the next (on TINY's morphing
    foil in one process of about fourteen), so each face is kept counter-clockwise from its
    lowest node, and the faces sorted: nothing of gmsh's direction or numbering reaches the file."""
    family = section_family("NACA0012", "NACA6412")
    files = [tmp_path / f"{i}.msh" for i in range(2)]
    for f in files:
        mesh.write_msh(f, family, 0.5, 0.1, 1 / 3, mesh.LEVELS["coarse"], 20.0, (0.01, 0.2))
    assert files[0].read_bytes() == files[1].read_bytes()
    job = _job(TINY)
    surf = mesh.foil_surface(job.family, job.level)
    xy = mesh.to_body(surf.points(job.family, float(job.delta[0])), job.chord, job.pivot)
    with mesh._GMSH:
        nodes, faces, _ = mesh._mesh_plane(mesh.gmsh_module(), xy, surf, job.chord, job.level,
                                           job.options.domain_chords)
    assert faces == sorted(faces) and all(f[0] == min(f) for f in faces)
    for size in (3, 4):
        p = nodes[np.array([f for f in faces if len(f) == size])]
        fan = p[:, 1:] - p[:, :1]                          # the cell as a fan of triangles from its first node
        area = 0.5 * np.sum(fan[:, :-1, 0] * fan[:, 1:, 1] - fan[:, :-1, 1] * fan[:, 1:, 0], axis=1)
        assert np.all(area > 0), size


def _points(case: Path, time: str) -> np.ndarray:
    text = (case / time / "polyMesh" / "points").read_text()
    body = text[text.index("(", text.index("}")) + 1:]
    return np.array(re.findall(r"\(([-\d.eE+]+) ([-\d.eE+]+) [-\d.eE+]+\)", body), dtype=float)


def test_morphing_cycle_keeps_the_mesh_valid_and_the_camber_arrives(tmp_path):
    """moveDynamicMesh over a whole cycle of the paper's morphing motion: checkMesh passes at
    every eighth of it, and the foil nodes sit where the section family puts them at delta(t)."""
    job = _job({"simulation": {"cycles": 1, "settle_cycles": 0, "steps_per_cycle": 64}, "cfd": {"mesh": "coarse"}})
    case = tmp_path / "morph"
    jobs.write(job, case)
    control = case / "system" / "controlDict"
    text = control.read_text().replace("adjustTimeStep yes", "adjustTimeStep no").replace("writeFormat binary",
                                                                                        "writeFormat ascii")
    text = re.sub(r"deltaT [^;]+;", f"deltaT {job.period / 64:.10g};", text, count=1)
    text = re.sub(r"writeInterval [^;]+;", f"writeInterval {job.period / 8:.10g};", text, count=1)
    control.write_text(text.replace("purgeWrite 2;", "purgeWrite 0;"))
    openfoam.run(["moveDynamicMesh", "-noFunctionObjects"], case, "moveDynamicMesh")
    times = sorted((p.name for p in case.iterdir() if p.name[0].isdigit() and (p / "polyMesh" / "points").exists()),
                   key=float)
    assert len(times) == 8
    surf = job.surface()
    for time in times:
        assert mesh.check(case, time)["ok"], time
        k = int(round(float(time) / job.dt)) % len(job.t)
        body = mesh.place(job.wall_points(surf, float(job.delta[k])), (0.0, 0.0))
        # the rigid motion on top: from the mesh's pose to the pose at t
        c, s = math.cos(job.theta[k] - job.theta[0]), math.sin(job.theta[k] - job.theta[0])
        x, y = body[:, 0], body[:, 1] - job.h[0]
        expected = np.stack([c * x + s * y, -s * x + c * y + job.h[k]], axis=-1)
        pts = _points(case, time)
        gap = np.min(np.linalg.norm(pts[None, :, :2] - expected[:, None, :], axis=-1), axis=1)
        assert np.max(gap) < 1e-6 * job.chord, (time, np.max(gap))
    assert np.ptp(job.delta) == 2.0   # the cycle went through both extreme cambers


# --------------------------------------------------------------------------- short solver runs


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory):
    """QUICK's morphing foil run to SHORT: one run a session, each module's own copy of it."""
    folder = tmp_path_factory.mktemp("cfd") / "serial"
    shutil.copytree(made_once("cfd-serial-run", lambda f: _short_run(_job(QUICK), f)), folder)
    return _job(QUICK), folder, results.table(folder / "postProcessing" / "forces", "force.dat")


def test_short_run_forces_are_finite_and_the_foil_pushes_water(serial_run):
    job, _, force = serial_run
    assert force[-1, 0] == pytest.approx(SHORT, abs=0.01 * SHORT)   # the step lands within 1 %
    assert np.all(np.isfinite(force)) and len(force) > 20
    # heaving up (h_dot > 0 after the start) the foil pushes water up: the water pushes it down
    late = force[:, 0] > 0.5 * SHORT
    assert np.mean(force[late, 2]) < 0


def _on_mirrored_mesh(job, original: Path, folder: Path) -> Path:
    """The mirrored job's case (its own motion, boundary data and wall files) on the mirror image
    of the original's mesh: the original's cells turned half a turn about the x axis, (x, y, z)
    -> (x, -y, T - z), exact in floating point and orientation-preserving, so each cell is the
    mirror image of the original's one at the same index. (gmsh meshes the mirrored shape into
    other, unmirrored cells; their asymmetry, 3.9-6 % of the peak vertical force here and under
    3 % on another machine's gmsh build, would hide a sign error of the same size.) The frozen
    motion diffusivity, 1 / wall distance, is a mirror-invariant face field: the original's."""
    jobs.write(job, folder)
    shutil.rmtree(folder / "constant" / "polyMesh")
    shutil.copytree(original / "constant" / "polyMesh", folder / "constant" / "polyMesh")
    openfoam.run(["transformPoints", "-scale", "(1 -1 -1)"], folder, "transformPoints.mirror")
    openfoam.run(["transformPoints", "-translate", f"(0 0 {mesh.THICKNESS!r})"], folder, "transformPoints.shift")
    if job.morphing:
        shutil.copy(original / "constant" / foamcase.DIFFUSIVITY, folder / "constant" / foamcase.DIFFUSIVITY)
    return folder


def test_mirrored_motion_on_the_mirrored_mesh_mirrors_the_forces(serial_run, tmp_path):
    """Heave, pitch and camber mirrored (docs/conventions.md) on the mirror image of the mesh:
    thrust unchanged and vertical force reversed, sample for sample, impulsive start and camber
    ramp included, to the solver's round-off (measured: 4e-14 of the peak vertical force; allowed
    1e-9). The camber left unmirrored is off by 1.8x the peak."""
    job, folder, force = serial_run
    mirror = _on_mirrored_mesh(_mirrored(job), folder, tmp_path / "mirror")
    solve.march(mirror, 1, SHORT, progress=False)
    mirrored = results.table(mirror / "postProcessing" / "forces", "force.dat")
    assert mirrored.shape == force.shape
    np.testing.assert_array_equal(mirrored[:, 0], force[:, 0])   # the same adaptive steps
    scale = np.max(np.abs(force[:, 2]))
    np.testing.assert_allclose(mirrored[:, 1], force[:, 1], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(mirrored[:, 2], -force[:, 2], rtol=0, atol=1e-9 * scale)


MPI_STRETCH = 0.01  # s: the first hundred-odd steps, inside the camber ramp


def _binned(force, col, start, stop, width):
    """Means of a force column over bins of `width` s from `start` to `stop` (the History's own
    interval averages, results.averaged): step-to-step jitter of the pressure solve, which
    changes with the partition and the restart, averages out."""
    centres = np.arange(start + width / 2, stop - width / 4, width)
    return results.averaged(centres, force[:, 0], force[:, col])


def test_the_camber_ramp_moves_the_wall_smoothly(serial_run, tmp_path, monkeypatch):
    """timeVaryingMappedFixedValue interpolates the wall's shape linearly in time, so its knots
    inside a camber ramp come at a fraction of the solver's step (jobs.wall_knots) and the
    morphing foil's forces converge with them: four times finer moves the vertical force by
    under 15 % of its peak and the thrust by under 8 % (measured 9.6 % and 4.0 %, the steps
    in between included). With knots at the samples alone the wall's velocity jumps at each and
    the force is a train of impulses: 43 times the peak away."""
    job, _, force = serial_run
    monkeypatch.setattr(jobs, "RAMP_KNOT_SPACING", jobs.RAMP_KNOT_SPACING / 4)
    finer = _short_run(job, tmp_path / "finer")
    t = np.linspace(0.003, SHORT - 0.001, 500)
    for col, tol in ((2, 0.15), (1, 0.08)):
        coarse, fine = (np.interp(t, f[:, 0], f[:, col]) for f in (force, finer))
        assert np.max(np.abs(coarse - fine)) < tol * np.max(np.abs(fine))


@pytest.mark.alone
@pytest.mark.xdist_group("cfd-long")   # on the worker of the longest CFD test, so it never waits for it
def test_mpi_run_matches_the_serial_run(serial_run, tmp_path):
    """2 MPI ranks (decomposePar, mapped foil displacement found from a sub-folder): the serial
    run's loads over the same first steps, the camber ramp and the impulsive start included."""
    job, _, force = serial_run
    parallel = _short_run(job, tmp_path / "mpi", processes=2, until=MPI_STRETCH)
    stop = MPI_STRETCH - 0.001                 # whole bins inside the run (its last step lands near the end)
    for col in (1, 2):
        serial = _binned(force, col, 0.001, stop, 0.001)
        np.testing.assert_allclose(_binned(parallel, col, 0.001, stop, 0.001), serial,
                                   atol=0.01 * np.max(np.abs(serial)))


def test_the_frozen_motion_diffusivity_is_the_inverse_wall_distance_and_gives_the_same_loads(serial_run, tmp_path):
    """The morphing case reads its mesh-motion diffusivity, 1/y, computed once on the mesh as made
    (diffusivity.write_frozen): 2 / (first cell height) at the wall, above 1 / (far-field radius)
    everywhere. OpenFOAM's inverseDistance, which recomputes the wall distance at every step, gives
    the same loads over the first steps (camber ramp and impulsive start included)."""
    job, folder, force = serial_run
    text = (folder / "constant" / foamcase.DIFFUSIVITY).read_text()
    body = text[text.index("(", text.index("internalField")) + 1:]
    inverse_y = np.array(body[: body.index(")")].split(), dtype=float)
    assert np.max(inverse_y) == pytest.approx(2.0 / (job.level.first_cell * job.chord), rel=0.05)
    assert np.min(inverse_y) > 1.0 / (job.options.domain_chords * job.chord)
    per_step = tmp_path / "per-step"
    jobs.write(job, per_step)
    motion = per_step / "constant" / "dynamicMeshDict"
    frozen = f"file {foamcase.DIFFUSIVITY};"
    assert frozen in motion.read_text()
    motion.write_text(motion.read_text().replace(frozen, "inverseDistance 1(foil);"))
    _assert_same_loads_over_the_stretch(force, per_step, mean_to=1e-4)


def _assert_same_loads_over_the_stretch(force, folder, mean_to):
    """March `folder` over MPI_STRETCH: its loads match `force` bin by bin to the solver's step
    jitter (1 % of the peak, as for MPI and the restart), their means to `mean_to` of the peak."""
    solve.march(folder, 1, MPI_STRETCH, progress=False)
    other = results.table(folder / "postProcessing" / "forces", "force.dat")
    stop = MPI_STRETCH - 0.001
    for col in (1, 2):
        ours, theirs = (_binned(f, col, 0.001, stop, 0.001) for f in (force, other))
        scale = np.max(np.abs(ours))
        np.testing.assert_allclose(theirs, ours, atol=0.01 * scale)
        assert abs(np.mean(theirs) - np.mean(ours)) < mean_to * scale


def test_the_morphing_case_needs_no_flux_correction_after_the_mesh_moves(serial_run, tmp_path):
    """A case is written without `correctPhi` (the pcorr solve after each mesh motion, a tenth of
    a morphing step; foamcase.without_flux_correction): the pressure correctors make the flux
    conservative on the moved mesh. With it, as the cache key's settings have it, the loads over
    the first steps (impulsive start, inside the camber ramp) are the same: bins within 0.25 % of
    the peak, means within 4e-4 (measured); on the paper's case the mean thrust moved by 2e-4 of
    itself (docs/cfd.md)."""
    job, folder, force = serial_run
    assert "correctPhi no;" in (folder / "system" / "fvSolution").read_text()
    corrected = tmp_path / "correctPhi"
    jobs.write(job, corrected)
    key_settings = foamcase.with_dic_smoother(jobs.files(job)["system/fvSolution"])
    assert "correctPhi yes;" in key_settings and '"pcorr.*"' in key_settings
    (corrected / "system" / "fvSolution").write_text(key_settings)
    _assert_same_loads_over_the_stretch(force, corrected, mean_to=1e-3)


def test_a_run_continues_from_its_last_written_time(serial_run):
    """The fixture's run stopped at SHORT; marching on restarts from its last written time
    (0.0625 s, every period / 8): the restart recomputes (0.0625, SHORT] as the first run did
    (the morphing wall's mapped displacement included, which v1912 cannot read back as written)."""
    job, folder, force = serial_run
    solve.march(folder, 1, SHORT + 0.01, progress=False)
    starts = sorted((p.name for p in (folder / "postProcessing" / "forces").iterdir()), key=float)
    assert starts == ["0", "0.0625"]
    merged = results.table(folder / "postProcessing" / "forces", "force.dat")   # the restart's rows win
    assert merged[-1, 0] == pytest.approx(SHORT + 0.01, abs=0.01 * SHORT)
    for col in (1, 2):
        first = _binned(force, col, 0.0625, SHORT, 0.002)
        np.testing.assert_allclose(_binned(merged, col, 0.0625, SHORT, 0.002), first,
                                   atol=0.01 * np.max(np.abs(force[force[:, 0] > 0.02, col])))


def _written_times(folder: Path) -> dict[float, Path]:
    return {float(p.name): p for p in folder.iterdir() if re.fullmatch(r"[0-9.eE+-]+", p.name)}


def _stopped_before_its_first_write(case: Path, timeout: float = 600.0) -> int:
    """Once the case's serial solver has logged its first step, SIGSTOP it and return its pid;
    it must not have passed its first write (T/8 = 0.0625 s)."""
    log, record, deadline = case / "log.pimpleFoam", case / solve.SOLVER, time.monotonic() + timeout
    while time.monotonic() < deadline:
        if record.exists() and log.exists() and re.search(r"^Time = ", log.read_text(), re.M):
            pid = json.loads(record.read_text())["pid"]
            os.kill(pid, signal.SIGSTOP)
            reached = float(re.findall(r"^Time = ([0-9.eE+-]+)", log.read_text(), re.M)[-1])
            if reached >= 0.0625:            # let it go on, or the pool would wait for it forever
                os.kill(pid, signal.SIGCONT)
                raise AssertionError(f"the serial run reached {reached} s before it could be stopped")
            return pid
        time.sleep(0.02)
    raise AssertionError(f"no solver step in {log} within {timeout} s")


def test_a_serial_run_goes_on_in_parallel_on_the_cores_another_run_has_left(serial_run, tmp_path, monkeypatch):
    """Once another run of this process has ended and a core is free, a serial run is ended just
    after its next written state where the wall keeps its shape (after the first camber ramp), is
    decomposed there (its mesh as moved: resumed from the mesh as made it would jump back to its
    first pose) and goes on on 2 ranks to the end: the serial run's loads, bin by bin to 1 % of
    the peak as for MPI and the restart, the switch included. The switch is a sample time (else
    the resumed run would sample the foil pressure off the History's grid and end short of its
    last sample). Interrupted there, it resumes on its own ranks whatever the call asks for."""
    job, _, force = serial_run
    monkeypatch.setattr(solve, "WIDEN_AFTER_S", 0.0)
    monkeypatch.setattr(solve, "_free_cores", lambda: 1)     # the suite's other worker may hold a core
    other, widened = tmp_path / "other", tmp_path / "widened"
    for folder in (other, widened):
        jobs.write(job, folder)
    with ThreadPoolExecutor(2) as pool:
        run = pool.submit(solve.march, widened, 1, SHORT, False)
        solver = _stopped_before_its_first_write(widened)   # however slow the machine, the sibling
        try:                                                 # ends before the serial run's first write
            pool.submit(solve.march, other, 1, 0.002, False).result()
        finally:
            os.kill(solver, signal.SIGCONT)
        run.result()
    assert len(list(widened.glob("processor*"))) == 2
    starts = sorted((p.name for p in (widened / "postProcessing" / "forces").iterdir()), key=float)
    assert len(starts) == 2 and float(starts[1]) < SHORT               # the switch came part-way,
    meta = json.loads((widened / "flapfoil.json").read_text())
    assert solve._rigid(meta)(float(starts[1])) and not solve._rigid(meta)(0.01)   # past the ramp
    assert float(starts[1]) / meta["t"][1] == pytest.approx(round(float(starts[1]) / meta["t"][1]), abs=1e-6)
    merged = results.table(widened / "postProcessing" / "forces", "force.dat")
    assert merged[-1, 0] == pytest.approx(SHORT, abs=0.01 * SHORT)
    for col in (1, 2):
        serial = _binned(force, col, 0.002, SHORT - 0.002, 0.002)
        np.testing.assert_allclose(_binned(merged, col, 0.002, SHORT - 0.002, 0.002), serial,
                                   atol=0.01 * np.max(np.abs(force[force[:, 0] > 0.02, col])))
    # its state was last written at the switch (a restart's writes count from its own start), so
    # its copy is the run interrupted on its 2 ranks: it resumes there on them, whatever the call
    # asks for, and gives the 2-rank segment's loads again
    again = tmp_path / "again"
    shutil.copytree(widened, again)
    assert max(_written_times(again / "processor0")) == float(starts[1])
    logged = len((again / "log.pimpleFoam").read_text())
    solve.march(again, 1, SHORT, progress=False)
    assert "nProcs : 2" in (again / "log.pimpleFoam").read_text()[logged:]
    first, second = (results.table(f / "postProcessing" / "forces", "force.dat") for f in (widened, again))
    late = first[:, 0] > float(starts[1])
    assert second[-1, 0] == pytest.approx(SHORT, abs=0.01 * SHORT)
    for col in (1, 2):
        np.testing.assert_allclose(np.interp(first[late, 0], second[:, 0], second[:, col]), first[late, col],
                                   atol=SOLVER_REPRODUCIBILITY * np.max(np.abs(first[late, col])))


def test_camber_power_is_the_pressure_work_of_the_morphing_wall(serial_run):
    """Sampled every History step while the camber moves; zero-motion checks: a rigid wall does no work."""
    job, folder, _ = serial_run
    meta = json.loads((folder / "flapfoil.json").read_text())
    meta = {**meta, "t": meta["t"][:10], "h": meta["h"][:10], "theta": meta["theta"][:10], "delta": meta["delta"][:10]}
    power = results.camber_power(folder, meta)
    moving = np.flatnonzero(np.gradient(np.asarray(meta["delta"]), np.asarray(meta["t"])) != 0)
    assert np.all(power[moving[moving > 0]] != 0) and np.all(np.isfinite(power))
    with np.load(folder / results.WALL) as z:
        grid, shapes = z["delta"], z["points"]
    poly, v = shapes[100], (shapes[101] - shapes[100]) / (grid[101] - grid[100])   # delta rising from 0
    mid = 0.5 * (poly + np.roll(poly, -1, axis=0))
    # the family keeps the enclosed area at every camber: a uniform pressure does no work
    uniform = results._pressure_work(poly, v, mid, np.ones(len(poly)))
    assert abs(uniform) < 1e-9 * np.sum(np.abs(v))
    # rising delta bulges the foil toward -y (docs/conventions.md): pressure below it resists
    below = results._pressure_work(poly, v, mid, (mid[:, 1] < 0).astype(float))
    assert below > 0


# --------------------------------------------------------------------------- the whole path


#: One whole cycle in about 430 solver steps: T = 0.1 s, small heave and pitch, Re = 1000 (the
#: first cell scales with 1/sqrt(Re): at the default Re = 1e4 the same cycle takes 1,020 steps).
TINY = {**QUICK, "motion": {**QUICK["motion"], "frequency_hz": 10.0, "heave_over_chord": 0.02,
                             "pitch_amplitude_deg": 3.0, "camber_transition_time": 0.02},
        "flow": {"viscosity": 1e-5},
        "cfd": {"mesh": "coarse", "domain_chords": 6, "keep_case": True}}


#: Run-to-run spread of pimpleFoam itself on TINY's morphing foil: one `flapfoil run` of twelve,
#: under the full test suite's load, gave a mean thrust 3e-4 off the others (2.4e-5 of the peak
#: vertical force, from the first sample on) with the same cache key (every case file but the
#: mesh) and the same checkMesh figures to 10 digits (its mesh was not kept); eight runs alone,
#: loaded and idle, were bitwise equal, three in test runs within 1e-6. What flapfoil writes,
#: mesh included, is compared byte for byte. (Found later: gmsh lists some cells' nodes in either
#: direction from one process to the next, which reordered the mesh's faces; the cells are now
#: written in one direction, test_the_mesh_is_deterministic.)
SOLVER_REPRODUCIBILITY = 1e-3


def _content(f: Path):
    """A case file's bytes, or for a numpy archive (whose zip entries carry the time of writing)
    its arrays' bytes; None where there is no such file."""
    if not f.is_file():
        return None
    if f.suffix != ".npz":
        return f.read_bytes()
    with np.load(f) as arrays:
        return {name: arrays[name].tobytes() for name in arrays.files}


def _differing(a: Path, b: Path, names) -> list[str]:
    """The files among `names` (relative paths) whose content differs between folders a and b."""
    return [str(n) for n in names if _content(a / n) != _content(b / n)]


@pytest.mark.xdist_group("cfd-long")
def test_flapfoil_run_cfd_json_contract_cache_and_cluster_round_trip(tmp_path):
    """`flapfoil run` runs the two foils at once where the machine has 2 cores (one solver each,
    models.cfd.concurrent_runs); `flapfoil cfd write` writes the very same cases for a cluster
    (every file, mesh included, byte for byte), and their own Allrun gives the same numbers."""
    f = tmp_path / "tiny.toml"
    f.write_text("\n".join(f"[{table}]\n" + "\n".join(f"{k} = {json.dumps(v)}" for k, v in values.items())
                           for table, values in TINY.items()))
    code, out, err = run_subprocess(["run", f, "--model", "cfd", "--json"])
    assert code == 0, err
    doc = json.loads(out)
    assert doc["model"] == "cfd" and doc["case"]["motion"]["camber_schedule"] == "finite-rate"
    for foil in ("symmetric", "morphing"):
        m = doc["foils"][foil]
        assert all(np.isfinite(m[k]) for k in ("mean_thrust_n", "mean_vertical_n", "thrust_coefficient"))
    again = run_subprocess(["run", f, "--model", "cfd", "--json"])
    assert again[0] == 0 and json.loads(again[1]) == doc            # cached: the same numbers
    code, _, err = run_subprocess(["cfd", "write", f, "--out", tmp_path / "cluster"])
    assert code == 0, err
    unread = run_subprocess(["cfd", "read", tmp_path / "cluster", "--json"])
    assert unread[0] == 2 and "Allrun" in unread[2]
    for foil in ("symmetric", "morphing"):
        cluster = tmp_path / "cluster" / foil
        meta = _content(cluster / "flapfoil.json")
        ran = [c for c in solve.cache_root().iterdir() if _content(c / "flapfoil.json") == meta]
        assert len(ran) == 1, foil                                   # the case `flapfoil run` kept
        # every input file (mesh included; not the logs) as `flapfoil run` ran it
        names = [f.relative_to(cluster) for f in cluster.rglob("*") if f.is_file() and not f.name.startswith("log.")]
        assert not _differing(ran[0], cluster, names), foil
    allruns = [subprocess.Popen([str(tmp_path / "cluster" / foil / "Allrun")], env=openfoam.environment())
               for foil in ("symmetric", "morphing")]                # side by side, one core each
    assert [p.wait() for p in allruns] == [0, 0]
    code, out, err = run_subprocess(["cfd", "read", tmp_path / "cluster", "--json"])
    assert code == 0, err
    read = json.loads(out)
    for foil in ("symmetric", "morphing"):
        assert read["foils"][foil]["mean_thrust_n"] == pytest.approx(doc["foils"][foil]["mean_thrust_n"],
                                                                     rel=SOLVER_REPRODUCIBILITY)


def test_stop_ends_a_running_solver_and_its_case_resumes(tmp_path):
    """What the runner calls when one of two concurrent foils fails or the user interrupts:
    the other foil's solver ends within seconds, its case kept for a resume. Stopped before its
    first write, the case restarts at 0: the new run's forces replace the stopped one's (OpenFOAM
    writes them beside the old table, as force_0.dat)."""
    import threading
    import time

    folder = tmp_path / "stopped"
    jobs.write(_job(QUICK), folder)
    outcome = {}

    def march():
        try:
            solve.march(folder, 1, 10.0, progress=False)     # far beyond what the test waits for
        except openfoam.SolverError as err:
            outcome["error"] = str(err)

    worker = threading.Thread(target=march)
    worker.start()
    log = folder / "log.pimpleFoam"
    deadline = time.monotonic() + 120
    while not (log.exists() and "Time = " in log.read_text()) and time.monotonic() < deadline:
        time.sleep(0.2)
    cfd.stop()
    worker.join(timeout=20)
    assert not worker.is_alive() and "failed" in outcome.get("error", ""), outcome
    assert solve._RUNNING == set()
    solve.march(folder, 1, 0.002, progress=False)       # the kept case runs on
    assert results.table(folder / "postProcessing" / "forces", "force.dat")[-1, 0] > 0.0019


def test_a_run_begun_before_a_stop_does_not_start_its_solver(tmp_path, monkeypatch):
    """A foil still waiting or meshing when the other one fails must not start pimpleFoam after
    the stop (the runner would otherwise wait for its whole run): held at its case lock here."""
    import fcntl
    import threading

    monkeypatch.setenv("FLAPFOIL_CACHE_DIR", str(tmp_path))
    job = _job(QUICK)
    lock_path = solve.cache_root() / f"{jobs.key(job)}.lock"
    lock_path.parent.mkdir(parents=True)
    outcome = {}

    def run():
        try:
            solve.run(job, progress=False)
        except openfoam.SolverError as err:
            outcome["error"] = str(err)

    with open(lock_path, "a") as held:
        fcntl.flock(held, fcntl.LOCK_EX)
        worker = threading.Thread(target=run)
        worker.start()
        worker.join(timeout=2.0)        # it waits for the lock, its run begun
        cfd.stop()
    worker.join(timeout=60)
    assert not worker.is_alive() and "stopped before pimpleFoam started" in outcome.get("error", ""), outcome
    solve.march(solve.cache_root() / jobs.key(job), 1, 0.001, progress=False)   # the kept case runs later


def test_solver_failure_is_exit_1_with_the_log_and_the_kept_case(tmp_path):
    job = _job(QUICK)
    folder = tmp_path / "broken"
    jobs.write(job, folder)
    shutil.rmtree(folder / "0")                       # no initial fields: pimpleFoam stops
    with pytest.raises(openfoam.SolverError, match=re.escape(str(folder))) as err:
        solve.march(folder, 1, SHORT, progress=False)
    assert "FOAM" in str(err.value)
