"""Surge of the vehicle: m (1 + C_a) dU/dt = T(U) - D_hull(U).

T(U) is the cycle-mean thrust of `vehicle.foils` foils at forward speed U with the motion
held (the case's f, h0, theta0, Psi; St = 2 f h0 / U changes with U), tabulated once on
[0, max_speed_m_s] (polars at Re = U c / nu, held at the case's Re below the case's speed) and
interpolated monotonically (PCHIP) for the dynamics. Cruise: brentq on T(U) - D(U) with T
simulated directly, in the first table interval where T - D changes sign; time to 95 % of
it from solve_ivp started at rest (event U = 0.95 U_eq)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy import integrate, interpolate, optimize

from .. import kinematics, models
from ..case import Case, derive, motion_parameters, setup_of
from ..polars import Polars, build_table
from ..runner import model_options
from ..sections import section_family

RE_LEVELS = 3


def polar_table(case: Case, max_speed: float):
    """One polar table covering Re = U c / nu from the case's speed to max_speed (below the
    case's Re the polar is held at it: low-Re sources are not trusted there)."""
    source, c, nu = case.simulation.polars, case.foil.chord, case.flow.viscosity
    family = section_family(case.foil.section, case.foil.morph_section)
    if source not in ("neuralfoil", "xfoil"):
        from ..polars.csv_source import load_csv_table

        return load_csv_table(source, family, field="simulation.polars")
    lo = min(case.flow.speed, max_speed / 2) * c / nu
    return build_table(family, np.geomspace(lo, max_speed * c / nu, RE_LEVELS), source=source,
                       n_crit=case.simulation.n_crit, field="simulation.polars (Re over the vehicle's speeds)")


class SpeedModel:
    """Cycle means of one foil versus forward speed, for given motion parameters."""

    def __init__(self, case: Case, model: str | None = None, max_speed: float | None = None):
        model = models.resolve(model or case.simulation.model, "--model")
        self.case = case
        self.max_speed = max_speed or case.table("vehicle").max_speed_m_s
        options = model_options(case, model)
        self.table = polar_table(case, self.max_speed) if model.needs_polars(options) else None
        self.simulate = model.simulate
        self.setup = setup_of(case, options)

    def params(self, foil: str):
        return motion_parameters(self.case, derive(self.case), schedule="none" if foil == "symmetric" else None)

    def means(self, params: kinematics.MotionParameters, speed: float) -> tuple[float, float]:
        """(mean thrust, mean vertical force) of one foil at forward speed U."""
        sim, c, nu = self.case.simulation, self.case.foil.chord, self.case.flow.viscosity
        motion = kinematics.sample_motion(replace(params, speed=speed), sim.steps_per_cycle, sim.cycles, sim.settle_cycles)
        polars = None if self.table is None else Polars(self.table, max(speed * c / nu, float(self.table.re[0])))
        h = self.simulate(self.setup, motion, polars)
        w = h.measured
        return float(np.mean(h.thrust[..., w])), float(np.mean(h.vertical[..., w]))


def surge(sm: SpeedModel, foil: str) -> dict:
    """T(U) table, cruising speed and time to 95 % of it for one foil kind."""
    veh, rho = sm.case.table("vehicle"), sm.case.flow.density
    speeds = np.linspace(0.0, sm.max_speed, veh.speed_points)
    params = sm.params(foil)
    thrust = veh.foils * np.array([sm.means(params, u)[0] for u in speeds])
    drag = veh.hull_drag(rho, speeds)
    t_of_u = interpolate.PchipInterpolator(speeds, thrust)
    net = lambda u: float(t_of_u(u)) - veh.hull_drag(rho, u)  # noqa: E731
    out = {"speeds_m_s": speeds, "thrust_n": thrust, "drag_n": drag, "equilibrium_speed_m_s": None,
           "time_to_95_s": None, "static_thrust_n": float(thrust[0])}
    if thrust[0] <= 0:
        out["note"] = "no thrust at rest"
        return out
    change = np.flatnonzero((thrust[:-1] - drag[:-1] > 0) & (thrust[1:] - drag[1:] <= 0))
    if change.size == 0:
        out["note"] = f"thrust exceeds drag up to {sm.max_speed:g} m/s; raise vehicle.max_speed_m_s"
        return out
    direct = lambda u: veh.foils * sm.means(params, u)[0] - veh.hull_drag(rho, u)  # noqa: E731
    u_eq = optimize.brentq(direct, speeds[change[0]], speeds[change[0] + 1], xtol=1e-10)
    m_eff = veh.mass_kg * (1 + veh.surge_added_mass_coefficient)
    reach = lambda t, u: u[0] - 0.95 * u_eq  # noqa: E731
    reach.terminal, reach.direction = True, 1
    t_end = 100 * m_eff * u_eq / thrust[0]
    sol = integrate.solve_ivp(lambda t, u: [net(u[0]) / m_eff], (0.0, t_end), [0.0], events=reach,
                              rtol=1e-8, atol=1e-10, max_step=t_end / 200)
    hit = sol.t_events[0]
    d = derive(sm.case)
    out.update({"equilibrium_speed_m_s": u_eq, "time_to_95_s": float(hit[0]) if hit.size else None,
                "thrust_at_equilibrium_n": veh.foils * sm.means(params, u_eq)[0], "drag_at_equilibrium_n": veh.hull_drag(rho, u_eq),
                "strouhal_at_equilibrium": float(kinematics.strouhal_from_frequency(u_eq, d.frequency_hz,
                                                                                    d.heave_amplitude))})
    return out
