"""flapfoil: flapping hydrofoil propulsors with camber morphing.

The public API (docs/api.md), loaded on first use so that `import flapfoil` stays light:
`Case`, `run`, `RunResult`, `polar`, `sweep`, `InputError`."""

__version__ = "0.1.0"

_EXPORTS = {"Case": "case", "run": "api", "polar": "api", "RunResult": "runner", "InputError": "errors"}
__all__ = ["Case", "run", "RunResult", "polar", "sweep", "InputError", "__version__"]


def __getattr__(name: str):
    """Lazy re-exports; `sweep` is the subpackage flapfoil.sweep, which is callable (sweep.call)."""
    import importlib

    if name == "sweep":
        return importlib.import_module(".sweep", __name__)
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
