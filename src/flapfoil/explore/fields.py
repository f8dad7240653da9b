"""The explorer's inputs and the URL: dotted case keys <-> a Case.

The URL query holds the dotted case keys whose values differ from the case the explorer
was started with (`?motion.strouhal=0.4&simulation.model=panel`); any case key may be
given, also one without an input. Setting one member of a [motion] pair drops the other
(Case.replace), so `?motion.frequency_hz=0.3` replaces the default St.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import get_args

from pydantic import TypeAdapter, ValidationError

from ..case import PAIRS, Case, Motion, field_type

# The paper's values of the [motion] pairs' first members (case.py: used when neither is given).
PAIR_DEFAULTS = {"strouhal": 0.3, "heave_over_chord": 0.75, "pitch_amplitude_deg": 10.0}


@dataclass(frozen=True)
class Field:
    key: str                      # dotted case key
    label: str
    options: tuple = ()           # a choice


def fields() -> list[Field]:
    from .. import models

    return [
        Field("motion.strouhal", "St = 2 f h0 / U"),
        Field("motion.frequency_hz", "or f, Hz"),
        Field("motion.heave_over_chord", "h0 / c"),
        Field("motion.pitch_amplitude_deg", "theta0, deg"),
        Field("motion.alpha_max_deg", "or alpha_max, deg"),
        Field("motion.phase_deg", "Psi (heave lags pitch), deg"),
        Field("motion.camber_schedule", "camber schedule",
              options=get_args(Motion.model_fields["camber_schedule"].annotation)),
        Field("foil.section", "section (delta = 0)"),
        Field("foil.morph_section", "morphed section (delta = +1)"),
        Field("flow.speed", "U, m/s"),
        Field("simulation.model", "model", options=tuple(models.MODELS)),
        Field("simulation.polars", "polar source", options=("neuralfoil", "xfoil")),
    ]


def _get(case: Case, key: str):
    table, name = key.split(".")
    return getattr(getattr(case, table), name)


def values_of(case: Case, keys: list[str]) -> dict[str, str | None]:
    """Each key's value in the case as the text of its input (None: not given); of a
    [motion] pair that the case leaves to its defaults, the first member shows the
    paper's value and the second is None (derived)."""
    out = {k: _get(case, k) for k in keys}
    m = case.motion
    for a, b in PAIRS:
        if getattr(m, a) is None and getattr(m, b) is None and f"motion.{a}" in out:
            out[f"motion.{a}"] = PAIR_DEFAULTS[a]
    return {k: None if v is None else text(v) for k, v in out.items()}


def case_of(base: Case, values: dict, extra: dict | None = None) -> Case:
    """The base case with the inputs' texts (None or empty: not given) and extra dotted
    keys, each read as its field's type ("0.4" -> 0.4, "2" -> 2), then validated like a
    case file."""
    given = {k: v for k, v in values.items() if v not in (None, "")}
    return base.replace(**{k: typed(k, v) for k, v in {**(extra or {}), **given}.items()})


def typed(key: str, value):
    """A text as a value of its field's type, read as pydantic reads strings ("true" -> True);
    a text that does not read, or a key without a field, stays text, for the case's own
    message (case tables are strict: a text is no number)."""
    kind = field_type(key) if isinstance(value, str) else None
    if kind is None:
        return value
    try:
        return TypeAdapter(kind).validate_strings(value)
    except ValidationError:
        return value


def query_of(base: Case, values: dict, extra: dict | None = None) -> dict[str, str]:
    """The URL query of the inputs: the keys that differ from the base case, plus `extra`."""
    start = values_of(base, list(values))
    q = dict(extra or {})
    q.update({k: v for k, v in values.items() if v not in (None, "") and v != start[k]})
    return q


def text(v) -> str:
    return repr(v) if isinstance(v, float) else str(v)
