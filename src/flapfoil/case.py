"""The case: validated input (pydantic), read from TOML; defaults are the paper's table.

Every key is optional. Within [motion] give at most one of each pair:
(strouhal | frequency_hz), (heave_over_chord | heave_amplitude),
(pitch_amplitude_deg | alpha_max_deg); the other member is derived (`derive`).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from . import kinematics
from .case_table import CaseTable
from .errors import InputError


class _Table(CaseTable):
    model_config = ConfigDict(validate_assignment=True)


class Flow(_Table):
    speed: float = Field(0.1, gt=0, le=100, description="forward speed U, m/s")
    density: float = Field(1000.0, gt=0, le=2.0e4, description="fluid density rho, kg/m^3")
    viscosity: float = Field(1.0e-6, gt=0, le=1.0, description="kinematic viscosity nu, m^2/s")


class Foil(_Table):
    chord: float = Field(0.1, gt=0, le=100, description="chord c, m")
    span: float = Field(0.1, gt=0, le=1000, description="span s, m")
    pivot: float = Field(1 / 3, ge=0, le=1, description="pitch axis, fraction of chord from the leading edge")
    section: str = Field("NACA0012", description="symmetric section (delta = 0)")
    morph_section: str = Field("NACA6412", description="morphed section (delta = +1; mirrored for -1)")
    root: Literal["free", "wall"] = Field(
        "free", description="free: both tips free; wall: root on a hull or end plate (effective aspect ratio 2 s / c)")


PAIRS = (("strouhal", "frequency_hz"), ("heave_over_chord", "heave_amplitude"),
         ("pitch_amplitude_deg", "alpha_max_deg"))   # [motion]: give at most one of each


class Motion(_Table):
    strouhal: float | None = Field(None, gt=0, le=5, description="St = 2 f h0 / U (default 0.3; not with h0 = 0)")
    frequency_hz: float | None = Field(None, gt=0, le=1000, description="flapping frequency f, Hz")
    heave_over_chord: float | None = Field(None, ge=0, le=100, description="h0 / c (default 0.75; 0: pure pitch)")
    heave_amplitude: float | None = Field(None, ge=0, le=100, description="h0, m (0: pure pitch)")
    pitch_amplitude_deg: float | None = Field(None, ge=0, le=90, description="theta0, deg (default 10; 0: pure heave)")
    alpha_max_deg: float | None = Field(None, gt=0, lt=90, description="peak angle of attack, deg; theta0 follows")
    phase_deg: float = Field(90.0, ge=-360, le=360, description="Psi: heave lags pitch by this angle, deg")
    pitch_bias_deg: float = Field(0.0, ge=-45, le=45, description="constant pitch offset, deg")
    camber_schedule: Literal["sign-pitch", "sign-alpha", "finite-rate"] = Field(
        "sign-pitch", description="camber command of the morphing foil")
    camber_transition_time: float | None = Field(
        None, ge=0, le=1e3, description="finite-rate: time for delta -1 -> +1, s (default: a tenth of the period)")
    camber_switch_phase_deg: float | None = Field(
        None, ge=-360, le=360, description="finite-rate: phase where the -1 -> +1 ramp starts, deg (default: centred on theta = 0)")
    camber_ramp: Literal["smooth", "linear"] = Field(
        "smooth", description="finite-rate: ramp shape, smooth (cycloidal: rate and acceleration start and end at zero) or linear (constant rate)")
    camber_scale: float = Field(1.0, ge=0, le=1, description="|delta| the schedule reaches")
    camber_bias: float = Field(0.0, ge=-1, le=1, description="constant added to delta")

    @model_validator(mode="after")
    def _one_of_each_pair(self):
        for a, b in PAIRS:
            if getattr(self, a) is not None and getattr(self, b) is not None:
                raise ValueError(f"give either {a} or {b}, not both")
        return self


class Simulation(_Table):
    model: str = Field("quasi-steady", description="hydrodynamic model")
    polars: str = Field("neuralfoil", description="polar source: neuralfoil, xfoil or a CSV file")
    projection: Literal["inflow", "pitch"] = Field(
        "inflow", description="'inflow' (lift normal to the relative flow) or 'pitch' (paper eq. 3 as printed)")
    reynolds: Literal["constant", "instantaneous"] = Field(
        "constant", description="Re = U c / nu, or from |V_rel| at each instant")
    n_crit: float = Field(9.0, gt=0, le=20, description="transition amplification factor of the polars")
    cycles: int = Field(3, ge=1, le=10000, description="cycles averaged")
    settle_cycles: int = Field(1, ge=0, le=10000, description="cycles simulated first and discarded")
    steps_per_cycle: int = Field(256, ge=8, le=1_000_000, description="time samples per cycle")
    span_effects: Literal["none", "lifting-line"] = Field(
        "none", description="none: 2D loads times the span; lifting-line: unsteady finite-span correction (docs/finite_span.md)")


class Case(_Table):
    """A complete case; model tables (e.g. [panel]) are kept as given for their model."""

    model_config = ConfigDict(extra="allow", allow_inf_nan=False, validate_assignment=False)
    flow: Flow = Field(default_factory=Flow)
    foil: Foil = Field(default_factory=Foil)
    motion: Motion = Field(default_factory=Motion)
    simulation: Simulation = Field(default_factory=Simulation)

    @model_validator(mode="after")
    def _extra_tables_are_tables(self):
        if not self.model_extra:
            return self
        from .extensions import TABLES   # every model's and tool's table: imported when one is given

        for name, value in (self.model_extra or {}).items():
            if name not in TABLES:
                raise ValueError(f"unknown table [{name}]; allowed tables: "
                                 f"flow, foil, motion, simulation, {', '.join(sorted(TABLES))}")
            try:
                setattr(self, name, TABLES[name].model_validate(value))
            except ValidationError as err:  # keep the table's name in the field path
                raise ValueError(f"{name}.{_format_error(err)}") from None
        return self

    def table(self, name: str):
        """A model's own table, validated, with its defaults when absent."""
        from .extensions import TABLES

        value = (self.model_extra or {}).get(name)
        return value if value is not None else TABLES[name]()

    @classmethod
    def paper(cls) -> "Case":
        """The paper's case (every key at its default)."""
        return cls()

    @classmethod
    def from_toml(cls, path: str | Path) -> "Case":
        """Read a TOML case file; bad input raises InputError (the CLI's message)."""
        return load_case(path)

    @classmethod
    def from_dict(cls, data: dict, source: str = "case") -> "Case":
        """A case from nested tables, e.g. {"motion": {"strouhal": 0.4}}."""
        return case_from_dict(data, source)

    def given(self) -> dict:
        """The keys set in this case (nested tables), without the defaults."""
        return self.model_dump(mode="json", exclude_unset=True, exclude_none=True)

    def replace(self, **changes) -> "Case":
        """A new, validated case with dotted keys changed: replace(**{"motion.strouhal": 0.4}).

        Setting one member of a [motion] pair (strouhal | frequency_hz, ...) drops the
        other one this case gave, unless both are among the changes."""
        data = self.given()
        for dotted, value in changes.items():
            *tables, key = dotted.split(".")
            if not tables or not all(tables) or not key:
                raise InputError(f"case: {dotted!r}: expected a dotted case key TABLE.KEY, e.g. motion.strouhal")
            node = data
            for name in tables:
                node = node.setdefault(name, {})
                if not isinstance(node, dict):
                    raise InputError(f"case: {dotted}: {name} is not a table")
            node[key] = value.item() if isinstance(value, np.generic) else value
        motion = data.get("motion", {})
        for a, b in PAIRS:
            for mine, other in ((a, b), (b, a)):
                if f"motion.{mine}" in changes and f"motion.{other}" not in changes:
                    motion.pop(other, None)
        return case_from_dict(data)


@dataclass(frozen=True)
class Derived:
    """Values that follow from the case (SI, radians); NaN where not applicable
    (St of a pure-pitch case, h0 = 0), null in JSON."""

    frequency_hz: float
    strouhal: float
    heave_amplitude: float
    pitch_amplitude: float
    alpha_max: float
    reynolds: float
    reduced_frequency: float
    camber_transition_time: float    # of a finite-rate schedule: the given time, or a tenth of the period

    def as_json(self) -> dict[str, float | None]:
        return {"frequency_hz": self.frequency_hz, "strouhal": None if math.isnan(self.strouhal) else self.strouhal,
                "heave_amplitude_m": self.heave_amplitude,
                "theta0_deg": math.degrees(self.pitch_amplitude),
                "alpha_max_deg": math.degrees(self.alpha_max), "reynolds": self.reynolds,
                "reduced_frequency": self.reduced_frequency,
                "camber_transition_time_s": None if math.isnan(self.camber_transition_time)
                else self.camber_transition_time}


def derive(case: Case) -> Derived:
    """f, St, h0, theta0, alpha_max, Re = U c / nu, k = pi f c / U and the camber transition time."""
    d, errors = derive_batch(case)
    if errors[0]:
        raise InputError(errors[0])
    return Derived(**{f.name: float(getattr(d, f.name)[0]) for f in fields(Derived)})


def field_value(case: Case, path: str, values: dict | None = None):
    """A case field by dotted path; `values` (path -> (n,) array) overrides the case."""
    if values and path in values:
        return values[path]
    table, key = path.split(".")
    return getattr(getattr(case, table), key)


def field_type(path: str):
    """The type of a dotted case key's field ("simulation.cycles" -> int; nested tables too,
    "servos.heave.mass_kg"), or None where the case has no such field."""
    from .extensions import TABLES

    table, *names = path.split(".")
    info = Case.model_fields.get(table)
    kind = info.annotation if info is not None else TABLES.get(table)
    for name in names:
        info = getattr(kind, "model_fields", {}).get(name)
        if info is None:
            return None
        kind = info.annotation
    return kind if names else None


def derive_batch(case: Case, values: dict | None = None, n: int | None = None) -> tuple[Derived, np.ndarray]:
    """`derive` for n points at once: the case with some float fields replaced by (n,)
    arrays (`values`, dotted paths; which member of each pair is given is the case's).
    Returns Derived of (n,) arrays (NaN where a point fails) and each point's error
    message ('' when none): pure pitch (h0 = 0) without a frequency, an unreachable
    alpha_max, or a finite-rate camber transition given as half a period or more (not given:
    a tenth of the period). St is NaN (not applicable) for pure pitch. `n`: the number of
    points when `values` is empty."""
    n = len(next(iter(values.values()))) if values else (n or 1)
    get = lambda path: field_value(case, path, values)  # noqa: E731
    arr = lambda x: np.broadcast_to(np.asarray(x, dtype=float), (n,))  # noqa: E731
    U, c, nu = arr(get("flow.speed")), arr(get("foil.chord")), arr(get("flow.viscosity"))
    h0 = get("motion.heave_amplitude")
    if h0 is None:
        h_c = get("motion.heave_over_chord")
        h0 = (0.75 if h_c is None else h_c) * c
    h0 = arr(h0)
    errors = np.full(n, "", dtype=object)
    if get("motion.frequency_hz") is not None:
        f = arr(get("motion.frequency_hz"))
        st = kinematics.strouhal_from_frequency(U, f, h0)
    else:
        st = arr(0.3 if get("motion.strouhal") is None else get("motion.strouhal"))
        with np.errstate(divide="ignore"):
            f = kinematics.frequency_from_strouhal(U, st, h0)
        given = "motion.strouhal" if get("motion.strouhal") is not None else "motion.frequency_hz"
        errors[h0 == 0] = (f"{given}: pure pitch (heave amplitude 0) needs motion.frequency_hz "
                           "(St = 2 f h0 / U is 0 for every frequency)")
    psi = np.radians(arr(get("motion.phase_deg")))
    if get("motion.alpha_max_deg") is None:
        pitch = get("motion.pitch_amplitude_deg")
        theta0 = np.radians(arr(10.0 if pitch is None else pitch))
    else:
        target = np.radians(arr(get("motion.alpha_max_deg")))
        theta0 = np.full(n, np.nan)
        for i in np.flatnonzero(errors == ""):
            try:
                theta0[i] = kinematics.pitch_from_alpha_max(target[i], U[i], f[i], h0[i], psi[i])
            except ValueError as err:
                errors[i] = f"motion.alpha_max_deg: {err}"
    if get("motion.camber_transition_time") is None:
        tau, usable = np.full(n, np.nan), np.isfinite(f) & (f > 0)
        tau[usable] = tenth_of_period(f[usable])
    else:
        tau = np.array(arr(get("motion.camber_transition_time")))
    if case.motion.camber_schedule == "finite-rate" and get("motion.camber_transition_time") is not None:
        for i in np.flatnonzero((tau * f >= 0.5) & (errors == "")):
            errors[i] = (f"motion.camber_transition_time: {tau[i]:g} s must be shorter "
                         f"than half a period ({0.5 / f[i]:g} s)")
    ok = errors == ""
    alpha_max = np.full(n, np.nan)
    if ok.any():
        alpha_max[ok] = kinematics.alpha_max_from_pitch(theta0[ok], U[ok], f[ok], h0[ok], psi[ok])
    return Derived(frequency_hz=f, strouhal=st, heave_amplitude=h0, pitch_amplitude=theta0, alpha_max=alpha_max,
                   reynolds=U * c / nu, reduced_frequency=np.pi * f * c / U, camber_transition_time=tau), errors


def tenth_of_period(frequency):
    """The default camber transition time T / 10 = 0.1 / f, to 12 significant digits: the
    number a user would write (the paper's 0.5 s exactly, though its f = U St / 2 h0 comes
    out as 0.19999999999999996 Hz and 0.1 / f as 0.5000000000000001), within 5e-12 of T / 10
    (relative)."""
    tau = 0.1 / np.asarray(frequency, dtype=float)
    scale = 10.0 ** (11 - np.floor(np.log10(tau)))
    return np.round(tau * scale) / scale


def motion_parameters(case: Case, derived: Derived | None = None, schedule: str | None = None,
                      values: dict | None = None) -> kinematics.MotionParameters:
    """Kinematic inputs of the case; `schedule="none"` gives the symmetric foil. With
    `values` (and their `derive_batch`), (n,) arrays over the points."""
    d = derived or derive(case)
    get = lambda path: field_value(case, path, values)  # noqa: E731
    switch = get("motion.camber_switch_phase_deg")
    symmetric = schedule == "none"
    return kinematics.MotionParameters(
        speed=get("flow.speed"), frequency=d.frequency_hz, heave_amplitude=d.heave_amplitude,
        pitch_amplitude=d.pitch_amplitude, heave_phase=np.radians(get("motion.phase_deg")),
        schedule=schedule or case.motion.camber_schedule, transition_time=d.camber_transition_time,
        switch_phase=None if switch is None else np.radians(switch), camber_ramp=case.motion.camber_ramp,
        pitch_bias=np.radians(get("motion.pitch_bias_deg")),
        camber_scale=0.0 if symmetric else get("motion.camber_scale"),
        camber_bias=0.0 if symmetric else get("motion.camber_bias"))


@dataclass(frozen=True)
class Setup:
    """What a model needs besides the motion and the polars: plain numbers (or arrays of
    cases, shape (n, 1)), the projection, and the model's own table."""

    density: Any
    viscosity: Any
    chord: Any
    span: Any
    pivot: Any
    projection: str = "inflow"
    instantaneous_reynolds: bool = False
    options: Any = None
    extra: dict = field(default_factory=dict)
    root: str = "free"
    span_effects: str = "none"


def setup_of(case: Case, options: Any = None, values: dict | None = None) -> Setup:
    """The model inputs of a case; `extra["family"]` is its section family (geometry).
    With `values` (dotted path -> (n,) array), (n, 1) arrays over the points."""
    from .sections import section_family

    get = lambda path: (np.asarray(values[path], dtype=float)[:, None] if values and path in values  # noqa: E731
                        else field_value(case, path))
    return Setup(density=get("flow.density"), viscosity=get("flow.viscosity"), chord=get("foil.chord"),
                 span=get("foil.span"), pivot=get("foil.pivot"), projection=case.simulation.projection,
                 instantaneous_reynolds=case.simulation.reynolds == "instantaneous", options=options,
                 extra={"family": section_family(case.foil.section, case.foil.morph_section)},
                 root=case.foil.root, span_effects=case.simulation.span_effects)


def _format_error(err: ValidationError) -> str:
    e = err.errors()[0]
    loc = ".".join(str(p) for p in e["loc"])
    msg = e["msg"].removeprefix("Value error, ")
    if e["type"] == "extra_forbidden":
        return f"{loc}: unknown key"
    got = e.get("input")
    shown = "" if isinstance(got, dict) or got is None else f" (got {got!r})"
    return f"{loc}: {msg}{shown}" if loc else f"{msg}{shown}"


def _plain(value):
    """numpy scalars as the Python values of their type (np.int64 -> int, np.float64 -> float,
    np.bool_ -> bool), through nested tables and lists, so the strict tables judge a value by
    its type, not by the library that made it."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value.item() if isinstance(value, np.generic) else value


def case_from_dict(data: dict, source: str = "case") -> Case:
    """A validated case from nested tables; bad input (a value outside its range or not of its
    field's type: strict, case_table.CaseTable) is an InputError naming the field."""
    try:
        case = Case.model_validate(_plain(data))
    except ValidationError as err:
        raise InputError(f"{source}: {_format_error(err)}") from None
    return case


def read_toml(path: str | Path, what: str = "case file") -> dict:
    """The table of a TOML file; a missing, unreadable or malformed file is an InputError."""
    p = Path(path)
    try:
        return tomllib.loads(p.read_text())
    except FileNotFoundError:
        raise InputError(f"{p}: {what} not found") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise InputError(f"{p}: not valid TOML ({err})") from None
    except OSError as err:
        raise InputError(f"{p}: cannot read {what} ({err.strerror})") from None


def load_case(path: str | Path | None) -> Case:
    """Read a TOML case; None gives the paper's case."""
    if path is None:
        return Case()
    return case_from_dict(read_toml(path), str(path))


def as_case(case=None) -> Case:
    """A Case from a Case, a dict of case tables, a TOML path or None (the paper's case): what
    the Python API's calls take."""
    if case is None or isinstance(case, Case):
        return case or Case.paper()
    if isinstance(case, dict):
        return Case.from_dict(case)
    return Case.from_toml(case)


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, float):
        return repr(v)
    return str(v)


def defaults_toml() -> str:
    """A complete, commented case file with the paper's values."""
    d = derive(Case())
    given = {"strouhal": 0.3, "heave_over_chord": 0.75, "pitch_amplitude_deg": 10.0}
    alternatives = {"frequency_hz": d.frequency_hz, "heave_amplitude": d.heave_amplitude,
                    "alpha_max_deg": math.degrees(d.alpha_max)}
    lines = ["# flapfoil case file: every key is optional; missing keys take the paper's values.",
             "# Within [motion] give at most one of each pair:",
             "#   strouhal | frequency_hz,  heave_over_chord | heave_amplitude,  pitch_amplitude_deg | alpha_max_deg", ""]
    for table in (Flow, Foil, Motion, Simulation):
        name = table.__name__.lower()
        lines.append(f"[{name}]")
        instance = table()
        for key, info in table.model_fields.items():
            value = getattr(instance, key)
            comment = f"  # {info.description}" if info.description else ""
            if key in given:
                lines.append(f"{key} = {_toml_value(given[key])}{comment}")
            elif key in alternatives:
                lines.append(f"# {key} = {alternatives[key]:.6g}{comment}")
            elif value is None:
                lines.append(f"# {key} ={comment}")
            else:
                lines.append(f"{key} = {_toml_value(value)}{comment}")
        lines.append("")
    from .extensions import TABLES

    for name, table in sorted(TABLES.items()):
        lines += _commented_table(name, table())
    return "\n".join(lines)


def _commented_table(name: str, instance: BaseModel) -> list[str]:
    """A model's own table as commented TOML (nested tables become [name.sub])."""
    doc = (type(instance).__doc__ or "").strip().splitlines()
    lines, nested = [f"# [{name}]" + (f"  ({doc[0]})" if doc else "")], []
    for key, info in type(instance).model_fields.items():
        value = getattr(instance, key)
        if isinstance(value, BaseModel):
            nested.append((f"{name}.{key}", value))
        else:
            shown = "" if value is None else _toml_value(value)
            lines.append(f"# {key} = {shown}  # {info.description or ''}")
    lines.append("")
    for sub, value in nested:
        lines += _commented_table(sub, value)
    return lines


def as_json(case: Case) -> dict:
    return case.model_dump(mode="json")


__all__ = ["Case", "Flow", "Foil", "Motion", "Simulation", "Derived", "derive", "derive_batch", "field_value",
           "field_type", "load_case", "case_from_dict", "read_toml", "motion_parameters", "Setup", "setup_of",
           "defaults_toml", "as_json"]
