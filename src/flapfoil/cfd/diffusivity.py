"""The mesh-motion diffusivity of a morphing foil's case, computed once on the mesh as made.

`solidBodyDisplacementLaplacian` with `inverseDistance` recomputes the wall distance y over the
whole mesh at every step. The rigid motion leaves y unchanged and the camber moves the wall by a
fraction of a wall cell, so the case reads instead the diffusivity OpenFOAM itself computes on
the unmoved mesh (1/y at the faces, meshWave distance, squared by the motion solver:
`quadratic file`): one step of `moveDynamicMesh` with a zero displacement writes it.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from . import foamcase, openfoam

SCRATCH = "diffusivity.tmp"
STEP = 1.0   # s: the scratch case's one (motionless) step


def write_frozen(case: Path):
    """constant/<foamcase.DIFFUSIVITY> of `case` (its mesh written), via a scratch case beside it."""
    scratch = case / SCRATCH
    if scratch.exists():
        shutil.rmtree(scratch)
    shutil.copytree(case / "constant" / "polyMesh", scratch / "constant" / "polyMesh")
    for name, text in foamcase.diffusivity_case(STEP).items():
        (scratch / name).parent.mkdir(parents=True, exist_ok=True)
        (scratch / name).write_text(text)
    openfoam.run(["moveDynamicMesh"], scratch, "moveDynamicMesh")
    text = (scratch / f"{STEP:g}" / "faceDiffusivity").read_text()
    text = re.sub(r'location\s+"[^"]*";', 'location    "constant";', text, count=1)
    text = re.sub(r"object\s+faceDiffusivity;", f"object      {foamcase.DIFFUSIVITY};", text, count=1)
    (case / "constant" / foamcase.DIFFUSIVITY).write_text(text)
    shutil.rmtree(scratch)
