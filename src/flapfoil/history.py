"""The time history every model returns: one shape for metrics, plots, sweeps and tests."""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np


@dataclass(frozen=True)
class History:
    """Time series of a simulated foil, arrays of shape (..., n_t); SI units, radians.

    Signs follow docs/conventions.md: thrust positive when propulsive, vertical force
    positive up, moment about the pivot positive nose-up (the sense of theta), powers
    positive when the actuators put energy into the water.
    `parts` holds named contributions, e.g. "thrust_added_mass", "vertical_circulatory",
    whose sum over a kind equals the total; `trust` is the polar's trust weight at each
    sample (1: inside the source's confident range)."""

    t: np.ndarray
    alpha: np.ndarray
    gamma: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    lift: np.ndarray
    drag: np.ndarray
    thrust: np.ndarray
    vertical: np.ndarray
    moment: np.ndarray
    power_heave: np.ndarray
    power_pitch: np.ndarray
    power_camber: np.ndarray
    speed: np.ndarray
    steps_per_cycle: int
    settle_cycles: int
    trust: np.ndarray | None = None
    parts: dict[str, np.ndarray] = field(default_factory=dict)
    extra: dict[str, object] = field(default_factory=dict)

    @property
    def power(self) -> np.ndarray:
        """Total input power P = P_heave + P_pitch + P_camber."""
        return self.power_heave + self.power_pitch + self.power_camber

    @property
    def measured(self) -> slice:
        """Samples of the whole cycles after the settling cycles."""
        return slice(self.steps_per_cycle * self.settle_cycles, None)

    def series(self) -> dict[str, np.ndarray]:
        """All time series by name (for CSV output and plots)."""
        names = [f.name for f in fields(self) if f.name not in ("steps_per_cycle", "settle_cycles", "parts", "extra", "trust", "speed")]
        out = {n: getattr(self, n) for n in names}
        out["power"] = self.power
        if self.trust is not None:
            out["trust"] = self.trust
        out.update(self.parts)
        return out
