"""The OpenFOAM case of a flapfoil run, as text: dictionaries, the rigid-motion table and the
foil's body-frame displacement tables. Pure functions of their inputs (no files, no OpenFOAM),
so the hash of what they return is the cache key of the result.

Physics: incompressible `pimpleFoam` (laminar or k-omega SST), the whole mesh moving rigidly
with the foil's heave and pitch (`tabulated6DoFMotion`, relative to the pose the mesh was made
at), and the camber morphing as a body-frame displacement of the foil patch diffused into the
mesh (`solidBodyDisplacementLaplacian`, quadratic inverse-distance diffusivity so that the
near-wall cells move with the wall, the distance taken once on the mesh as made: `DIFFUSIVITY`).
Far field: `freestream` conditions at the absolute velocity (U, 0).
"""

from __future__ import annotations

import re

import numpy as np

HEADER = "FoamFile {{ version 2.0; format ascii; class {cls}; object {obj}; }}\n"
#: constant/ field of the mesh-motion diffusivity: OpenFOAM's inverse wall distance (1/y) of the
#: mesh as made, squared by the motion solver (diffusivity.write_frozen makes it).
DIFFUSIVITY = "motionDiffusivity0"


def _dict(cls: str, obj: str, body: str) -> str:
    return HEADER.format(cls=cls, obj=obj) + body.strip() + "\n"


def _vectors(v: np.ndarray) -> str:
    """An OpenFOAM vector list, formatted in one operation (the morphing wall's shape table is
    thousands of them: 4x faster than a row at a time)."""
    return f"{len(v)}\n(\n" + ("(%.10g %.10g %.10g)\n" * len(v)) % tuple(np.asarray(v, float).ravel()) + ")\n"


def control_dict(end_time: float, max_courant: float, max_step: float, first_step: float,
                 write_interval: float, density: float, sample_interval: float | None) -> str:
    """pimpleFoam with an adjustable step; forces on the foil every step (moments about the
    origin, the transfer to the pivot is done when reading); the foil pressure sampled every
    `sample_interval` s for the camber power (morphing foils only)."""
    sample = "" if sample_interval is None else f"""
  foilPressure {{ type surfaces; libs ("libsampling.so"); writeControl adjustableRunTime;
    writeInterval {sample_interval:.10g}; surfaceFormat raw; fields (p); interpolationScheme cell;
    surfaces ( foil {{ type patch; patches (foil); interpolate false; }} ); }}"""
    return _dict("dictionary", "controlDict", f"""
application pimpleFoam; startFrom latestTime; startTime 0; stopAt endTime; endTime {end_time:.10g};
deltaT {first_step:.6g}; writeControl adjustableRunTime; writeInterval {write_interval:.10g}; purgeWrite 2;
writeFormat ascii; writePrecision 10; writeCompression off; timeFormat general; timePrecision 10;
runTimeModifiable false; adjustTimeStep yes; maxCo {max_courant:g}; maxDeltaT {max_step:.6g};
functions
{{
  forces {{ type forces; libs ("libforces.so"); writeControl timeStep; writeInterval 1; log false;
    patches (foil); rho rhoInf; rhoInf {density:.10g}; CofR (0 0 0); }}{sample}
}}""")


def read_list(text: str, width: int) -> np.ndarray:
    """The values of an ASCII OpenFOAM list file (labels, or vectors of `width` components)."""
    body = text[text.index("}") + 1:] if "FoamFile" in text else text
    count = re.search(r"^\s*(\d+)\s*\(", body, re.M)
    values = np.array(body[count.end():body.rindex(")")].replace("(", " ").replace(")", " ").split(), dtype=float)
    return values.reshape(int(count.group(1)), width)


def point_field(points: np.ndarray) -> str:
    """A time folder's polyMesh/points file (the mesh as moved there)."""
    return HEADER.format(cls="vectorField", obj="points") + _vectors(points)


def fv_schemes() -> str:
    """Second order in time (backward) and space (linear-upwind convection)."""
    return _dict("dictionary", "fvSchemes", """
ddtSchemes { default backward; }
gradSchemes { default Gauss linear; grad(U) cellLimited Gauss linear 1; }
divSchemes { default none; div(phi,U) Gauss linearUpwind grad(U); div(phi,k) Gauss upwind;
  div(phi,omega) Gauss upwind; div((nuEff*dev2(T(grad(U))))) Gauss linear; }
laplacianSchemes { default Gauss linear limited corrected 0.5; }
interpolationSchemes { default linear; }
snGradSchemes { default limited corrected 0.5; }
wallDist { method meshWave; }""")


def fv_solution(morphing: bool) -> str:
    # the solver settings the cache key is made of; a case is written with the result-neutral
    # edits below (with_dic_smoother, without_flux_correction: no pcorr solve, so its entry and
    # correctPhi here are the key's, as first cached)
    mesh = ('"cellDisplacement.*" { solver GAMG; smoother GaussSeidel; tolerance 1e-7; relTol 0; }\n'
            '  "pcorr.*" { solver GAMG; smoother GaussSeidel; tolerance 1e-3; relTol 0; }'
            if morphing else "")
    return _dict("dictionary", "fvSolution", f"""
solvers
{{
  p {{ solver GAMG; smoother GaussSeidel; tolerance 1e-6; relTol 0.01; }}
  pFinal {{ $p; relTol 0; }}
  "(U|k|omega)" {{ solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0.1; }}
  "(U|k|omega)Final" {{ $U; relTol 0; }}
  {mesh}
}}
PIMPLE {{ nOuterCorrectors 2; nCorrectors 2; nNonOrthogonalCorrectors 0; momentumPredictor yes;
  correctPhi {"yes" if morphing else "no"}; moveMeshOuterCorrectors no; }}
relaxationFactors {{ equations {{ ".*" 1; }} }}""")


def for_ranks(fv_solution_text: str) -> str:
    """fvSolution for an MPI run: GAMG's coarsest level gathered on the master rank
    (`masterCoarsest`), instead of a parallel iterative solve with a global reduction per
    sweep (half the wall time of a short 2-rank run on a loaded machine). Results do not depend on it beyond the solver
    tolerances, so it is applied where the case is decomposed, outside the cache key."""
    if "processorAgglomerator" in fv_solution_text:
        return fv_solution_text
    return fv_solution_text.replace("solver GAMG;", "solver GAMG; processorAgglomerator masterCoarsest;")


_GAUSS_SEIDEL_PRESSURE = re.compile(r'^(\s*(?:p|"pcorr\.\*") \{ solver GAMG; smoother) GaussSeidel;', re.M)


def with_dic_smoother(fv_solution_text: str) -> str:
    """fvSolution with the pressure's and pcorr's GAMG smoothed by DIC instead of Gauss-Seidel. On
    the stretched wall-layer cells Gauss-Seidel needed 25 V-cycles per pressure solve and 52 per
    pcorr, DIC 7 and 10 to the same tolerances (a morphing step a third cheaper; the loads the same
    to 1e-4 of the peak in a step, 6e-7 in the mean). Results do not depend on the smoother beyond
    the solver tolerances, so, like `for_ranks`, it is applied where the case is written, outside
    the cache key (results cached before it stay valid)."""
    return _GAUSS_SEIDEL_PRESSURE.sub(r"\1 DIC;", fv_solution_text)


_FLUX_CORRECTION = re.compile(r'^\s*"pcorr\.\*" \{[^}]*\}\n', re.M)


def without_flux_correction(fv_solution_text: str) -> str:
    """fvSolution without `correctPhi` (the pcorr solve that makes the flux conservative again
    after the mesh moves, a tenth of a morphing step): the pressure correctors enforce continuity
    on the moved mesh anyway (continuity errors below 4e-9). On the paper's morphing foil (coarse,
    0 - 3.1 s, a whole camber ramp) the mean thrust moved by 2e-4 of itself, inside the time-step
    error (5e-4) as the DIC smoother's 1e-4 is; so, like `with_dic_smoother`, it is applied where
    the case is written, outside the cache key (docs/cfd.md, The morphing step)."""
    return _FLUX_CORRECTION.sub("", fv_solution_text).replace("correctPhi yes;", "correctPhi no;")


def decompose_dict(processes: int) -> str:
    """`simple` decomposition (scotch is a stub in Debian's build)."""
    return _dict("dictionary", "decomposeParDict", f"""
numberOfSubdomains {processes}; method simple; coeffs {{ n ({processes} 1 1); }}""")


def dynamic_mesh_dict(morphing: bool, pivot0: tuple[float, float]) -> str:
    """Rigid motion of the whole mesh (`solidBody`); a morphing foil adds the Laplacian of its
    wall's displacement, with a diffusivity read once (`inverseDistance` would recompute the wall
    distance over the whole mesh at every step, 7-10 % of a step's cost, for a distance that the
    rigid motion does not change and the camber changes by a fraction of a wall cell)."""
    motion = (f'solidBodyMotionFunction tabulated6DoFMotion; tabulated6DoFMotionCoeffs '
              f'{{ CofG ({pivot0[0]:.10g} {pivot0[1]:.10g} 0); timeDataFileName "$FOAM_CASE/constant/motion.dat"; }}')
    if morphing:
        solver = ("motionSolver solidBodyDisplacementLaplacian;\nsolidBodyDisplacementLaplacianCoeffs "
                  f"{{ {motion} diffusivity quadratic file {DIFFUSIVITY}; }}")
    else:
        solver = f"motionSolver solidBody;\nsolidBodyCoeffs {{ {motion} }}"
    return _dict("dictionary", "dynamicMeshDict", f"""
dynamicFvMesh dynamicMotionSolverFvMesh; motionSolverLibs ("libfvMotionSolvers.so");
{solver}""")


def transport_properties(viscosity: float) -> str:
    return _dict("dictionary", "transportProperties", f"transportModel Newtonian; nu {viscosity:.10g};")


def turbulence_properties(turbulence: str) -> str:
    body = ("simulationType laminar;" if turbulence == "laminar" else
            "simulationType RAS; RAS { RASModel kOmegaSST; turbulence on; printCoeffs off; }")
    return _dict("dictionary", "turbulenceProperties", body)


def initial_fields(speed: float, chord: float, viscosity: float, turbulence: str, morphing: bool) -> dict[str, str]:
    """0/ fields: free stream (U, 0) everywhere; a wall moving with the mesh."""
    empty = "frontAndBack { type empty; }"
    fields = {
        "U": _dict("volVectorField", "U", f"""
dimensions [0 1 -1 0 0 0 0]; internalField uniform ({speed:.10g} 0 0);
boundaryField {{ farfield {{ type freestreamVelocity; freestreamValue uniform ({speed:.10g} 0 0); }}
  foil {{ type movingWallVelocity; value uniform (0 0 0); }} {empty} }}"""),
        "p": _dict("volScalarField", "p", f"""
dimensions [0 2 -2 0 0 0 0]; internalField uniform 0;
boundaryField {{ farfield {{ type freestreamPressure; freestreamValue uniform 0; }}
  foil {{ type zeroGradient; }} {empty} }}"""),
    }
    if morphing:
        fields["pointDisplacement"] = _dict("pointVectorField", "pointDisplacement", f"""
dimensions [0 1 0 0 0 0 0]; internalField uniform (0 0 0);
boundaryField {{ farfield {{ type fixedValue; value uniform (0 0 0); }}
  foil {{ type timeVaryingMappedFixedValue; mapMethod nearest; offset (0 0 0); setAverage false;
    value uniform (0 0 0); }} {empty} }}""")
    if turbulence != "laminar":
        intensity, ratio = 0.01, 1.0        # free-stream turbulence 1 %, nu_t / nu = 1
        k = 1.5 * (intensity * speed) ** 2
        omega = k / (ratio * viscosity)
        for name, value, wall in (("k", k, "kqRWallFunction"), ("omega", omega, "omegaWallFunction")):
            fields[name] = _dict("volScalarField", name, f"""
dimensions [0 2 {-2 if name == 'k' else -1} 0 0 0 0]; internalField uniform {value:.10g};
boundaryField {{ farfield {{ type inletOutlet; inletValue uniform {value:.10g}; value uniform {value:.10g}; }}
  foil {{ type {wall}; value uniform {value:.10g}; }} {empty} }}""")
        fields["nut"] = _dict("volScalarField", "nut", f"""
dimensions [0 2 -1 0 0 0 0]; internalField uniform 0;
boundaryField {{ farfield {{ type calculated; value uniform 0; }}
  foil {{ type nutLowReWallFunction; value uniform 0; }} {empty} }}""")
    return fields


def motion_table(t: np.ndarray, h: np.ndarray, theta: np.ndarray) -> str:
    """tabulated6DoFMotion table: translation and rotation (deg, about z) relative to the
    first sample's pose (the pose the mesh is made at). theta > 0 is nose up, a clockwise
    turn for a foil whose nose points to -x: rotation about z is -theta."""
    rows = [f"({ti:.10g} ((0 {hi - h[0]:.10g} 0) (0 0 {-np.degrees(th - theta[0]):.10g})))"
            for ti, hi, th in zip(t, h, theta)]
    return f"{len(rows)}\n(\n" + "\n".join(rows) + "\n)\n"


def boundary_points(points: np.ndarray, thickness: float) -> str:
    """The foil patch's points (both faces of the one-cell mesh) for timeVaryingMappedFixedValue."""
    z = np.repeat([0.0, thickness], len(points))
    return _vectors(np.column_stack([np.tile(points, (2, 1)), z]))


def boundary_displacement(displacement: np.ndarray) -> str:
    return _vectors(np.column_stack([np.tile(displacement, (2, 1)), np.zeros(2 * len(displacement))]))


def diffusivity_case(end_time: float) -> dict[str, str]:
    """A one-step `moveDynamicMesh` case (beside the mesh) that writes the `inverseDistance`
    diffusivity of the foil patch, 1/y at the faces (OpenFOAM's meshWave distance), unmoved."""
    fixed = "{ type fixedValue; value uniform (0 0 0); }"
    return {
        "system/controlDict": _dict("dictionary", "controlDict", f"""
application moveDynamicMesh; startFrom startTime; startTime 0; stopAt endTime; endTime {end_time:g};
deltaT {end_time:g}; writeControl timeStep; writeInterval 1; writeFormat ascii; writePrecision 17;
writeCompression off; timeFormat general; timePrecision 6; runTimeModifiable false;
functions {{ diffusivity {{ type writeObjects; libs ("libutilityFunctionObjects.so"); objects (faceDiffusivity);
  writeOption anyWrite; writeControl timeStep; writeInterval 1; }} }}"""),
        "system/fvSchemes": fv_schemes(),
        "system/fvSolution": _dict("dictionary", "fvSolution",
                                   'solvers { "cellDisplacement.*" { solver PCG; preconditioner DIC; '
                                   "tolerance 1e-7; relTol 0; } }"),
        "constant/dynamicMeshDict": _dict("dictionary", "dynamicMeshDict", """
dynamicFvMesh dynamicMotionSolverFvMesh; motionSolverLibs ("libfvMotionSolvers.so");
motionSolver displacementLaplacian; displacementLaplacianCoeffs { diffusivity inverseDistance 1(foil); }"""),
        "0/pointDisplacement": _dict("pointVectorField", "pointDisplacement", f"""
dimensions [0 1 0 0 0 0 0]; internalField uniform (0 0 0);
boundaryField {{ farfield {fixed} foil {fixed} frontAndBack {{ type empty; }} }}"""),
    }
