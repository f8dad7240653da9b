"""The foil surface the CFD mesh is built on, and its shape at any camber command.

Surface points are labelled by a chord station x (0 at the leading edge, 1 at the trailing
edge) and a side s = +1 (upper) or -1 (lower). At camber command delta the point sits at

    P(x, s; delta) = (x, y_c(x; delta)) + s y_t(x; delta) (-sin phi, cos phi),  phi = atan(dy_c/dx)

(thickness normal to the camber line, as the segmented family builds it; the NACA and
coordinate-file families add it to the camber ordinate, y = y_c + s y_t, as XFOIL does).
A finite trailing edge is closed as the panel method closes it (`close_trailing_edge`: each
side sheared linearly in x by its half gap, at most 0.00126 c for NACA 0012), so the mesh has
one sharp trailing edge: a blunt base 0.25 % of the chord high would need cells that small
facing the stream, and the time step would follow them. Points are in the section frame
(x along the chord, y up), chords as unit; `to_body` turns them into the body frame of the
world (pivot at the origin, y mirrored: docs/conventions.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..panel.geometry import close_trailing_edge
from ..sections import MorphingFamily


@dataclass(frozen=True)
class Surface:
    """Labelled surface points, Selig order (upper TE -> LE -> lower, the TE once)."""

    x: np.ndarray   # chord station of each point
    s: np.ndarray   # side of each point (+1 upper, -1 lower)

    def points(self, family, delta: float) -> np.ndarray:
        """(n, 2) section-frame positions at camber command delta, trailing edge closed."""
        x, s = np.append(self.x, 1.0), np.append(self.s, -1.0)     # both trailing-edge ends
        yc, dyc = family.camber(x, float(delta))
        yt = family.thickness(x, float(delta))
        if isinstance(family, MorphingFamily):
            xy = np.stack([x, yc + s * yt], axis=-1)
        else:
            phi = np.arctan(dyc)
            xy = np.stack([x - s * yt * np.sin(phi), yc + s * yt * np.cos(phi)], axis=-1)
        return close_trailing_edge(xy)[:-1]


def _stations(family, h_le: float, h_te: float, h_max: float, growth: float) -> np.ndarray:
    """Chord stations whose arc-length spacing on the symmetric section grows geometrically
    (ratio 1 + growth) from h_le at the leading edge and h_te at the trailing edge to at most h_max."""
    x = 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, 4001)))
    y = family.thickness(x, 0.0)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    total = arc[-1]
    size = np.minimum.reduce([h_le + growth * arc, h_te + growth * (total - arc), np.full_like(arc, h_max)])
    # cells per unit arc: integrate 1 / size, then place points at whole numbers of cells
    cells = np.concatenate([[0.0], np.cumsum(np.diff(arc) / (0.5 * (size[1:] + size[:-1])))])
    n = max(int(round(cells[-1])), 8)
    return np.interp(np.linspace(0.0, cells[-1], n + 1), cells, x)


def surface(family, h_le: float, h_te: float, h_max: float, growth: float = 0.1) -> Surface:
    """The labelled surface of a family: both sides on the same stations."""
    xs = _stations(family, h_le, h_te, h_max, growth)
    upper_x, lower_x = xs[::-1], xs[1:-1]          # TE once (upper), LE once (end of upper)
    return Surface(x=np.concatenate([upper_x, lower_x]),
                   s=np.concatenate([np.ones_like(upper_x), -np.ones_like(lower_x)]))


def to_body(points: np.ndarray, chord: float, pivot: float) -> np.ndarray:
    """Section-frame points (chords) -> body frame (m): pivot at the origin, y mirrored."""
    return np.stack([(points[:, 0] - pivot) * chord, -points[:, 1] * chord], axis=-1)
