"""Build the shim that stops XFOIL from trapping floating-point exceptions.

Why: Debian's `xfoil` package is compiled with gfortran's `-ffpe-trap=...`. The Fortran
main program calls the runtime function `_gfortran_set_fpe(traps)` at start-up, which
unmasks invalid/zero/overflow exceptions; the viscous solver then routinely produces a
NaN or an overflow in an intermediate (e.g. while a Newton step fails at low Re) and the
process dies with SIGFPE on most viscous runs. XFOIL itself checks convergence and is
written to survive such values (as every other build of it, with traps off, does).

Fix: a tiny shared library, preloaded with `LD_PRELOAD`, that defines
`_gfortran_set_fpe` as a no-op. The dynamic linker resolves the program's call to the
preloaded definition, so the exceptions stay masked (the IEEE default) and XFOIL runs
as intended. Nothing else is changed. The library has no dependencies (`-nostdlib`),
is built once with the system C compiler (`cc`, or `$CC`) in a few tens of milliseconds
into the user cache directory, and is never committed.

Run `python -m flapfoil.polars.xfoil` to build it ahead of time (CI does) and
check that XFOIL then completes a viscous run.
"""

from __future__ import annotations

import hashlib
import os
import platform
import shutil
import subprocess
import tempfile
from pathlib import Path

SHIM_SOURCE = """\
/* flapfoil: keep IEEE floating-point exceptions masked in gfortran programs.
   gfortran's main() calls _gfortran_set_fpe(mask) when compiled with -ffpe-trap;
   this preloaded definition replaces it with a no-op. */
void _gfortran_set_fpe(int mask) { (void)mask; }
"""

ENV_CACHE = "FLAPFOIL_CACHE_DIR"


class ShimBuildError(RuntimeError):
    """The C compiler is missing or failed."""


def cache_dir() -> Path:
    """Where built artefacts live: $FLAPFOIL_CACHE_DIR, else the platform user cache."""
    env = os.environ.get(ENV_CACHE)
    if env:
        return Path(env)
    import platformdirs

    return Path(platformdirs.user_cache_dir("flapfoil"))


def shim_path(directory: Path | None = None) -> Path:
    """Path of the shim for this source text and machine (the name changes with either)."""
    tag = hashlib.sha256((SHIM_SOURCE + platform.machine()).encode()).hexdigest()[:12]
    return (directory or cache_dir()) / "xfoil" / f"fpe_shim-{tag}.so"


def find_compiler() -> str | None:
    for cand in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cand and shutil.which(cand):
            return shutil.which(cand)
    return None


def build_shim(directory: Path | None = None, force: bool = False) -> Path:
    """Compile the shim if it is not built yet; return its path. Safe to call concurrently
    (each build writes a private temporary file, then renames it into place)."""
    target = shim_path(directory)
    if target.exists() and not force:
        return target
    cc = find_compiler()
    if cc is None:
        raise ShimBuildError("no C compiler found (install gcc, or set CC) to build the "
                             "XFOIL floating-point shim")
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=target.parent) as tmp:
        src = Path(tmp) / "fpe_shim.c"
        out = Path(tmp) / "fpe_shim.so"
        src.write_text(SHIM_SOURCE)
        cmd = [cc, "-shared", "-fPIC", "-O2", "-nostdlib", "-o", str(out), str(src)]
        try:
            res = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        except (OSError, subprocess.TimeoutExpired) as exc:
            raise ShimBuildError(f"compiling the XFOIL floating-point shim failed: {exc}") from None
        if res.returncode != 0 or not out.exists():
            msg = (res.stderr or res.stdout).strip().splitlines()
            raise ShimBuildError("compiling the XFOIL floating-point shim failed: "
                                 + (msg[-1] if msg else f"{cc} exited with {res.returncode}"))
        os.replace(out, target)
    return target
