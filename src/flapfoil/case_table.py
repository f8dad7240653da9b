"""The base of every case-file table (pydantic): strict where TOML has the type.

TOML has booleans, integers, floats and strings, so a table takes each only as itself:
`keep_case = "yes"`, `cycles = 3.5`, `cycles = 3.0` or `cycles = "3"` is a typo to report
(exit 2, "Input should be a valid boolean / integer"), not a value to guess. A float field
takes an integer (TOML writes 1 for 1.0). Imports nothing of flapfoil, so model and tool
modules can base their tables on it.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class CaseTable(BaseModel):
    """A case table: unknown keys, NaN, inf and loosely typed values are refused."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, strict=True)
