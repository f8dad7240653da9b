"""The option tables of the models ([theodorsen], [dynamic_stall], [panel], [ldvm], [uvlm],
[calibrated]): schemas only, so that the case-table registry (flapfoil.extensions) validates
them without importing a model. Each model module takes its table from here; what needs the
model registry (a [calibrated] base naming a fast model) is checked by the model when it runs."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator

from ..case_table import CaseTable


class TheodorsenTable(CaseTable):
    """Theodorsen / Garrick linear unsteady model options."""

    viscous_drag: bool = Field(True, description="add the polar's Cd at zero lift (along U); false: inviscid theory")
    start: Literal["periodic", "rest"] = Field(
        "periodic", description="periodic: exact C(k) per harmonic (periodic steady state); rest: a foil started "
                                "from rest (Wagner, Jones' fit)")


class DynamicStallTable(CaseTable):
    """Leishman-Beddoes dynamic stall: time constants (half chords) and overrides."""

    a1: float = Field(0.165, gt=0, lt=1, description="Wagner coefficient A1 (Jones 1940)")
    a2: float = Field(0.335, gt=0, lt=1, description="Wagner coefficient A2 (Jones 1940)")
    b1: float = Field(0.0455, gt=0, le=10, description="Wagner exponent b1, per half chord (Jones 1940)")
    b2: float = Field(0.3, gt=0, le=10, description="Wagner exponent b2, per half chord (Jones 1940)")
    t_p: float = Field(1.7, gt=0, le=100, description="pressure lag T_p, half chords (L&B 1989)")
    t_f: float = Field(3.0, gt=0, le=100, description="separation-point lag T_f, half chords (L&B 1989)")
    t_v: float = Field(6.0, gt=0, le=100, description="vortex-lift decay T_v, half chords (L&B 1989)")
    t_vl: float = Field(7.0, gt=0, le=100, description="vortex convection time to the TE T_vl, half chords (L&B 1989)")
    eta: float = Field(0.95, ge=0, le=1, description="leading-edge suction recovery (L&B 1989)")
    d_f: float = Field(8.0, ge=0, le=100, description="suction collapse exponent D_f while the leading edge is "
                       "separated (L&B 1989)")
    strouhal: float = Field(0.19, gt=0, le=2, description="vortex shedding Strouhal number of the secondary "
                            "vortices (L&B 1989)")
    x_cp_vortex: float = Field(0.2, ge=0, le=0.75, description="vortex centre-of-pressure travel aft of c/4, chords")
    vortex: bool = Field(True, description="leading-edge vortex module on")
    cn1_override: float | None = Field(None, gt=0, le=5, description="critical C_N, positive stall of delta >= 0 "
                                       "(mirrored for delta <= 0; both sides of delta = 0)")
    cn2_override: float | None = Field(None, lt=0, ge=-5, description="critical C_N, negative stall of delta > 0 "
                                       "(mirrored for delta < 0)")
    onset: Literal["pressure", "lagged-angle"] = Field(
        "pressure", description="leading-edge separation criterion: the lagged normal force C_N' > Cn1 (L&B 1989) "
        "or the lagged angle past a rate-dependent critical angle (Sheng, Galbraith & Coton 2008, low Mach)")
    t_alpha: float = Field(6.3, gt=0, le=100, description="angle lag T_alpha of the lagged-angle onset, half chords "
                           "(Sheng et al. 2008, as in turbinesFoam)")
    r0: float = Field(0.01, gt=0, le=1, description="reduced pitch rate above which the lagged-angle onset's critical "
                      "angle is a_ss + onset_delay_deg (Sheng et al. 2008, as in turbinesFoam)")
    onset_delay_deg: float = Field(3.6, ge=0, le=20, description="alpha_ds0 - a_ss of the lagged-angle onset, deg "
                                   "(Sheng et al. 2008, as in turbinesFoam)")


class PanelTable(CaseTable):
    """Panel method options (docs/panel.md)."""

    panels: int = Field(100, ge=20, le=2000, description="panels on the surface (even)")
    wake: Literal["free", "prescribed"] = Field("free", description="free: vortex blobs move with the local flow; prescribed: with U")
    viscous_correction: bool = Field(True, description="add skin-friction drag (friction)")
    friction: Literal["polar", "flat-plate"] = Field(
        "polar", description="skin friction: the polar's Cd at alpha = 0, or laminar flat plate 2 * 1.328 / sqrt(Re)")
    depth_over_chord: float | None = Field(None, gt=0, le=1e4, description="mean depth below the free surface / c (absent: deep water)")
    core_over_chord: float = Field(0.05, gt=0, le=1, description="vortex-blob core radius / c")
    merge_far_wake: bool = Field(True, description="amalgamate far-wake vortices (error bound in docs/panel.md); "
                                 "false keeps every shed node (cost ~ steps^2)")
    max_step_chords: float = Field(0.05, gt=0, le=1, description="largest time step U dt / c of the march; "
                                   "coarser case samples are subdivided")

    @field_validator("panels")
    @classmethod
    def _even(cls, v):
        if v % 2:
            raise ValueError("must be even; allowed 20..2000")
        return v


#: suction realised at Re 1e4: the CFD's small-amplitude heave at k = 1 and 2 (docs/cfd.md) gives
#: 0.75 and 0.73 of this model's suction once the friction drag is taken off
SUCTION_EFFICIENCY = 0.74


class LdvmTable(CaseTable):
    """LDVM options (docs/ldvm.md)."""

    lesp_crit: float | None = Field(None, gt=0, le=1e3, description="critical leading-edge suction parameter "
                                    "(absent: the fitted rule, docs/ldvm.md; large: no LEV shedding)")
    viscous_drag: bool = Field(True, description="add skin-friction drag (friction) and realise only "
                               "suction_efficiency of the leading-edge suction; false: inviscid")
    suction_efficiency: float = Field(SUCTION_EFFICIENCY, ge=0, le=1, description="share of the leading-edge "
                                      "suction a viscous flow realises (with viscous_drag)")
    friction: Literal["polar", "flat-plate"] = Field(
        "polar", description="skin friction: the polar's Cd at alpha = 0, or laminar flat plate 2 * 1.328 / sqrt(Re)")
    core_over_chord: float = Field(0.02, gt=0, le=0.5, description="Vatistas vortex core radius / c")
    far_wake_chords: float = Field(2.0, ge=1, le=1e3, description="free vortices this far downstream of the "
                                   "pivot (chords) are lumped")
    lump_over_chord: float = Field(0.4, gt=0, le=10, description="largest r.m.s. size of a far-wake lump / c")
    drop_chords: float = Field(20.0, ge=2, le=1e5, description="lumps this far downstream join one far lump per sign")
    warm_cycles: int = Field(1, ge=0, le=100, description="cycles of the (periodic) motion marched before its "
                             "first sample, so that the start-up's leading-edge shedding has settled")
    step_chords: float = Field(0.02, gt=0, le=0.2, description="the march's own time step U dt / c, whatever "
                               "the samples (a constant of the model, docs/ldvm.md: Ramesh et al.'s dt* = 0.015)")
    max_edge_step_chords: float = Field(0.05, gt=0, le=0.5, description="largest travel of either edge through "
                                        "the water per step / c (fast heave and pitch): a smaller step where needed")


class UvlmTable(CaseTable):
    """PteraSoftware unsteady vortex-lattice options (docs/finite_span.md)."""

    steps_per_cycle: int = Field(40, ge=8, le=400, description="UVLM time steps per cycle")
    chordwise_panels: int = Field(8, ge=2, le=40, description="panels along the chord")
    spanwise_panels: int | None = Field(
        None, ge=2, le=200, description="panels along the span (default: max(8, 4 AR), over 2 s with a wall root)")
    wake: Literal["prescribed", "free"] = Field("prescribed", description="prescribed: convected with U; free: self-induced")


class CalibratedTable(CaseTable):
    """Options of the CFD-calibrated model (docs/calibrated.md)."""

    base: str | None = Field(None, description="fast 2D model corrected (absent: the fit's default, the one "
                             "with the lowest C_T rms error against the CFD set)")
    fit: str | None = Field(None, description="fitted calibration file (`flapfoil calibrate --out`); absent: "
                            "the one shipped with flapfoil")
