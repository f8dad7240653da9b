"""2D O-type hybrid mesh around the foil with gmsh: quad boundary layer on the wall, quads
(recombined frontal-Delaunay) outside, sizes growing with the distance from the foil, a
circular far field of radius `domain_chords` c; one cell thick (`empty` sides) for OpenFOAM.

The surface nodes are exactly the labelled points of `geometry.Surface` (one mesh edge per
polyline segment), so the camber morphing can be prescribed node by node. Meshing is
single-threaded with fixed options: the same inputs give the same mesh.
"""

from __future__ import annotations

import re
import threading
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .geometry import Surface, surface, to_body

#: gmsh keeps one global model per process: concurrent runs (threads) mesh one at a time.
_GMSH = threading.Lock()
#: Two threads importing a module that fails to load can see it half-initialised: one at a time.
_IMPORT = threading.Lock()
GMSH_INSTALL = ("pip install 'flapfoil[cfd]' (the gmsh wheel needs the system libraries "
                "libglu1-mesa libxcursor1 libxft2 libxinerama1)")


def gmsh_module():
    """The gmsh Python API; InputError (exit 2) with the install line when it cannot load."""
    with _IMPORT:
        try:
            import gmsh
        except (ImportError, OSError) as err:
            raise InputError(f"simulation.model: 'cfd' needs gmsh ({err}); install it with: {GMSH_INSTALL}") from None
    return gmsh


@dataclass(frozen=True)
class Level:
    """Mesh sizes of a level, in chords (the refinement ratio between levels is 1.5); the wall
    layer follows the laminar boundary layer, delta ~ 5 c / sqrt(Re)."""

    name: str
    scale: float
    reynolds: float = 1.0e4

    @property
    def surface_le(self) -> float:       # wall spacing at the leading edge
        return 0.004 * self.scale

    @property
    def surface_te(self) -> float:       # wall spacing at the trailing edge
        return 0.004 * self.scale

    @property
    def surface_max(self) -> float:      # largest wall spacing
        return 0.02 * self.scale

    @property
    def first_cell(self) -> float:       # wall-normal height of the first cell: 0.0008 at Re = 1e4
        return 0.08 / np.sqrt(self.reynolds) * self.scale

    @property
    def boundary_layer(self) -> float:   # thickness of the quad wall layer: 0.05 at Re = 1e4
        return min(5.0 / np.sqrt(self.reynolds), 0.15)

    @property
    def near(self) -> float:             # cell size within `NEAR_DISTANCE` of the foil
        return 0.02 * self.scale

    @property
    def wake(self) -> float:             # cell size at `WAKE_DISTANCE` from the foil
        return 0.06 * self.scale


LEVELS = {name: Level(name, scale) for name, scale in (("coarse", 1.5), ("medium", 1.0), ("fine", 1.0 / 1.5))}
BOUNDARY_LAYER_RATIO = 1.12
NEAR_DISTANCE = 0.5               # chords
WAKE_DISTANCE = 2.5               # chords
FAR_SIZE = 2.0                    # chords, cell size at the far field
THICKNESS = 0.01                  # m, the one-cell span of the 2D mesh


def foil_surface(family, level: Level) -> Surface:
    return surface(family, level.surface_le, level.surface_te, level.surface_max)


def write_msh(path, family, delta: float, chord: float, pivot: float, level: Level,
              domain_chords: float, pose=(0.0, 0.0)) -> Surface:
    """Mesh the foil of `family` at camber command `delta` into a gmsh 2.2 file, the whole mesh
    placed at `pose` = (heave h, pitch theta) about the pivot; returns the labelled surface
    (its nodes are the mesh's wall nodes, in the same order)."""
    gmsh = gmsh_module()

    surf = foil_surface(family, level)
    xy = to_body(surf.points(family, delta), chord, pivot)
    with _GMSH:
        xy2, faces, edges = _mesh_plane(gmsh, xy, surf, chord, level, domain_chords)
    write_extruded_msh(path, place(xy2, pose), faces, edges)
    return surf


def _mesh_plane(gmsh, xy, surf, chord, level, domain_chords):
    """gmsh's 2D mesh between the foil polygon `xy` and the far-field circle (_mesh_2d)."""
    gmsh.initialize(interruptible=False)
    gmsh.logger.start()
    try:
        for name, value in (("General.Terminal", 0), ("General.NumThreads", 1), ("Mesh.Algorithm", 8),
                            ("Mesh.RecombineAll", 1), ("Mesh.RecombinationAlgorithm", 1),
                            ("Mesh.MeshSizeExtendFromBoundary", 0), ("Mesh.MeshSizeFromPoints", 0),
                            ("Mesh.MeshSizeFromCurvature", 0), ("Mesh.MshFileVersion", 2.2),
                            ("Mesh.Smoothing", 5)):
            gmsh.option.setNumber(name, value)
        gmsh.model.add("foil")
        geo = gmsh.model.geo
        pts = [geo.addPoint(x, y, 0.0) for x, y in xy]
        foil_lines = [geo.addLine(pts[i], pts[(i + 1) % len(pts)]) for i in range(len(pts))]
        radius = domain_chords * chord
        centre = geo.addPoint(0.0, 0.0, 0.0)
        rim = [geo.addPoint(radius * np.cos(a), radius * np.sin(a), 0.0) for a in np.arange(4) * np.pi / 2]
        arcs = [geo.addCircleArc(rim[i], centre, rim[(i + 1) % 4]) for i in range(4)]
        plane = geo.addPlaneSurface([geo.addCurveLoop(arcs), geo.addCurveLoop(foil_lines)])
        for line in foil_lines:
            geo.mesh.setTransfiniteCurve(line, 2)
        geo.synchronize()
        _size_fields(foil_lines, pts, surf, chord, level, radius)
        gmsh.model.mesh.generate(2)
        mesh2d = _mesh_2d(plane, foil_lines, arcs)
        if not mesh2d[1]:
            raise RuntimeError(f"gmsh could not mesh the foil: {gmsh.logger.getLastError() or 'no cells'}")
    finally:
        gmsh.logger.stop()
        gmsh.finalize()
    return mesh2d


def place(xy: np.ndarray, pose) -> np.ndarray:
    """Body-frame points (pivot at the origin) at pose (h, theta): turned nose-up by theta
    (clockwise, the nose pointing to -x), then raised by h."""
    h, theta = pose
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([c * xy[:, 0] + s * xy[:, 1], -s * xy[:, 0] + c * xy[:, 1] + h], axis=-1)


def _mesh_2d(plane, foil_lines, arcs):
    """(node coordinates, faces (node-index tuples, counter-clockwise from their lowest node),
    wall edges by patch) of the meshed plane, numbered canonically (nodes by position, faces and
    edges by their nodes): gmsh's own numbering, and the direction in which it lists a cell's
    nodes, change from run to run (in about one process of fourteen on the tests' tiny case), and
    the solver's iterations follow them."""
    gmsh = gmsh_module()

    tags, coords, _ = gmsh.model.mesh.getNodes()
    xy_all = np.zeros((int(tags.max()) + 1, 2))
    xy_all[tags.astype(np.int64)] = coords.reshape(-1, 3)[:, :2]
    cells = [(int(etype), nodes.astype(np.int64)) for etype, _, nodes in zip(*gmsh.model.mesh.getElements(2, plane))]
    used = np.unique(np.concatenate([nodes for _, nodes in cells])) if cells else np.zeros(0, dtype=np.int64)
    used = used[np.lexsort((xy_all[used, 1], xy_all[used, 0]))]   # only nodes of cells, by (x, y)
    index = np.zeros(len(xy_all), dtype=np.int64)
    index[used] = np.arange(used.size)
    xy, faces = xy_all[used], []
    for etype, nodes in cells:
        cycles = index[nodes].reshape(-1, {2: 3, 3: 4}[etype])
        for f, up in zip(cycles.tolist(), _counter_clockwise(xy, cycles)):
            f = f if up else f[::-1]
            k = f.index(min(f))
            faces.append(tuple(f[k:] + f[:k]))            # the same cycle, from its lowest node
    edges = {}
    for patch, curves in (("foil", foil_lines), ("farfield", arcs)):
        pairs = np.concatenate([index[gmsh.model.mesh.getElements(1, c)[2][0].astype(np.int64)].reshape(-1, 2)
                                for c in curves])
        edges[patch] = pairs[np.lexsort((pairs.max(axis=1), pairs.min(axis=1)))]
    return xy, sorted(faces), edges


def write_extruded_msh(path, xy: np.ndarray, faces, edges: dict):
    """Extrude a 2D mesh (its faces counter-clockwise seen from +z) by THICKNESS in z (one cell)
    into a gmsh 2.2 ASCII file: prisms and hexahedra, wall patches from `edges`, and the front
    and back faces as `frontAndBack`."""
    n = len(xy)
    names = list(edges) + ["frontAndBack", "fluid"]
    lines = ["$MeshFormat", "2.2 0 8", "$EndMeshFormat", "$PhysicalNames", str(len(names))]
    lines += [f"{2 if name != 'fluid' else 3} {i + 1} \"{name}\"" for i, name in enumerate(names)]
    lines += ["$EndPhysicalNames", "$Nodes", str(2 * n)]
    lines += [f"{i + 1} {x:.12g} {y:.12g} 0" for i, (x, y) in enumerate(xy)]
    lines += [f"{n + i + 1} {x:.12g} {y:.12g} {THICKNESS:.12g}" for i, (x, y) in enumerate(xy)]
    lines.append("$EndNodes")
    elements = []
    for k, patch in enumerate(edges):
        elements += [(3, k + 1, (a, b, b + n, a + n)) for a, b in edges[patch]]
    front = names.index("frontAndBack") + 1
    for f in faces:
        elements.append((3 if len(f) == 4 else 2, front, f[::-1]))          # back face, normal -z
        elements.append((3 if len(f) == 4 else 2, front, tuple(i + n for i in f)))
        elements.append((5 if len(f) == 4 else 6, len(names), f + tuple(i + n for i in f)))
    lines += ["$Elements", str(len(elements))]
    lines += [f"{i + 1} {t} 2 {tag} {tag} " + " ".join(str(v + 1) for v in nodes)
              for i, (t, tag, nodes) in enumerate(elements)]
    lines.append("$EndElements")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


def _counter_clockwise(xy: np.ndarray, cycles: np.ndarray) -> list[bool]:
    """Whether each cell (a row of node indices, all of one shape) runs counter-clockwise seen
    from +z: its shoelace sum, sum x_i y_(i+1) - x_(i+1) y_i, is positive."""
    x, y = xy[cycles, 0], xy[cycles, 1]
    return (np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1) > 0).tolist()


def _size_fields(foil_lines, pts, surf: Surface, chord: float, level: Level, radius: float):
    """Boundary-layer quads on the wall; size = near within NEAR_DISTANCE, growing linearly to
    `wake` at WAKE_DISTANCE and to FAR_SIZE at the far field."""
    field = __import__("gmsh").model.mesh.field
    bl = field.add("BoundaryLayer")
    field.setNumbers(bl, "CurvesList", foil_lines)
    field.setNumber(bl, "Size", level.first_cell * chord)
    field.setNumber(bl, "Ratio", BOUNDARY_LAYER_RATIO)
    field.setNumber(bl, "Thickness", level.boundary_layer * chord)
    field.setNumber(bl, "Quads", 1)
    field.setNumbers(bl, "FanPointsList", [pts[0]])   # a fan of cells round the sharp trailing edge
    field.setAsBoundaryLayer(bl)
    dist = field.add("Distance")
    field.setNumbers(dist, "CurvesList", foil_lines)
    field.setNumber(dist, "Sampling", 20)
    near = field.add("Threshold")
    field.setNumber(near, "InField", dist)
    field.setNumber(near, "SizeMin", level.near * chord)
    field.setNumber(near, "SizeMax", level.wake * chord)
    field.setNumber(near, "DistMin", NEAR_DISTANCE * chord)
    field.setNumber(near, "DistMax", WAKE_DISTANCE * chord)
    field.setNumber(near, "StopAtDistMax", 1)          # beyond: the far-field ramp alone
    far = field.add("Threshold")
    field.setNumber(far, "InField", dist)
    field.setNumber(far, "SizeMin", level.wake * chord)
    field.setNumber(far, "SizeMax", FAR_SIZE * chord)
    field.setNumber(far, "DistMin", WAKE_DISTANCE * chord)
    field.setNumber(far, "DistMax", radius)
    both = field.add("Min")
    field.setNumbers(both, "FieldsList", [near, far])
    field.setAsBackgroundMesh(both)


def polymesh(case, family, delta: float, chord: float, pivot: float, level: Level, domain_chords: float,
             pose) -> Surface:
    """constant/polyMesh of `case` (gmsh -> gmshToFoam; `empty` front and back, the foil a wall)."""
    from . import openfoam

    msh = case / "foil.msh"
    surf = write_msh(msh, family, delta, chord, pivot, level, domain_chords, pose)
    openfoam.run(["gmshToFoam", str(msh)], case, "gmshToFoam")
    msh.unlink()
    boundary = case / "constant" / "polyMesh" / "boundary"
    text = boundary.read_text()
    for patch, kind in (("frontAndBack", "empty"), ("foil", "wall"), ("farfield", "patch")):
        start = text.index(patch, text.index("("))
        block_end = text.index("}", start)
        block = text[start:block_end]
        block = re.sub(r"type\s+\w+;", f"type {kind};", block)
        block = re.sub(r"\s*physicalType\s+\w+;", "", block)
        text = text[:start] + block + text[block_end:]
    boundary.write_text(text)
    return surf


def check(case, time: str | None = None) -> dict:
    """checkMesh of `case` (at a written `time`): cells, worst non-orthogonality and skewness, ok."""
    from . import openfoam

    args = ["checkMesh"] + (["-time", time] if time is not None else [])
    log = openfoam.run(args, case, "checkMesh" + ("" if time is None else f".{time}"))
    text = log.read_text()
    number = lambda pattern: float(re.search(pattern, text).group(1))  # noqa: E731
    return {"cells": int(number(r"cells:\s+(\d+)")),
            "max_non_orthogonality_deg": number(r"non-orthogonality Max:\s+([\d.eE+-]+)"),
            "max_skewness": number(r"Max skewness = ([\d.eE+-]+)"),
            "ok": "Mesh OK." in text}
