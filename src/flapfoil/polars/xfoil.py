"""XFOIL (Drela 1989) as a polar source: the real program, driven through its command stream.

How a polar is computed (details and rationale in docs/xfoil.md):

* Each XFOIL run gets a fresh temporary directory holding files whose names are fixed
  here: `airfoil.dat` (Selig format, written by us from the float array, under a fixed
  airfoil name), `commands.txt` (the command stream, fed on stdin), `polar.txt` (XFOIL's
  polar accumulation file, PACC); its output is read through a pipe and only a bounded
  tail is kept. Graphics are off
  (`PLOP`, `G F`), the contour is repanelled (`PPAR`, `N`, then `PANE`), the analysis is
  viscous at the given Reynolds number with the given n_crit, and `ITER` caps the Newton
  iterations per point.
* Sweep strategy. Angles >= 0 and angles < 0 are two separate sweeps, each marching
  outward from alpha = 0 in steps of at most `MAX_STEP_DEG` (extra points are inserted
  and not reported), so each point starts from its neighbour's boundary layer. Angles
  that did not converge are retried in further runs, each retry a block that starts
  with a fresh boundary layer (`INIT`): XFOIL is deterministic, so replaying the angles
  that led to a converged neighbour rebuilds its exact state, from which the failed angle
  is approached in `RETRY_STEP_DEG` sub-steps (from the inner neighbour) or
  `FINE_STEP_DEG` sub-steps (from a converged neighbour beyond it); an angle with no
  converged neighbour within `COLD_START_SPAN_DEG` gets a cold start. Retries repeat
  while they gain points and time is left.
* Only points that XFOIL itself reports as converged are in its polar file; those are the
  only values returned (a converged point with a non-positive or non-finite drag is
  discarded too). Everything else is NaN with confidence 0: no point is interpolated.
* Each run is capped in wall time (the process group is killed), and killed early if
  its output runs away (XFOIL stuck in a NaN state prints without end); `timeout_s` is
  the budget for one whole polar. Points a killed run converged are kept. A binary that
  crashes (SIGFPE: see xfoil_build.py), exits non-zero, writes no polar, or hangs
  without printing anything raises `XfoilError` with a one-line explanation.

Safety: nothing a user writes reaches the command stream. Numbers are validated as finite
and in range, then formatted here from floats; coordinates are written here from floats;
no user text (section names, file names) is ever written to XFOIL's input, and every file
XFOIL reads or writes is a fixed name inside the run directory.

The executable is `$FLAPFOIL_XFOIL` (a path or a command name), else `xfoil` on PATH.
`python -m flapfoil.polars.xfoil` builds the shim and checks that XFOIL completes a viscous polar.
"""

from __future__ import annotations

import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections import deque
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..sections_io import format_selig, validate_coordinates
from . import xfoil_build

try:  # the lead's shared definition
    from .raw import RawPolar
except ImportError:  # pragma: no cover - only before raw.py exists
    @dataclass(frozen=True)
    class RawPolar:  # type: ignore[no-redef]
        alpha_deg: np.ndarray
        cl: np.ndarray
        cd: np.ndarray
        cm: np.ndarray
        confidence: np.ndarray

ENV_XFOIL = "FLAPFOIL_XFOIL"
#: Set to "0" to run XFOIL without the floating-point shim (e.g. a build without traps).
ENV_SHIM = "FLAPFOIL_XFOIL_SHIM"

N_PANELS = 160
MAX_STEP_DEG = 1.0
RETRY_STEP_DEG = 0.5
FINE_STEP_DEG = 0.25
#: How far (deg) a retry walks in from a cold start when no converged angle is close.
COLD_START_SPAN_DEG = 2.0
#: XFOIL's spline buffer overflows (and XFOIL stops) beyond about a thousand points.
MAX_XFOIL_POINTS = 600
#: Output allowed per requested point before a run counts as runaway (XFOIL prints
#: ~10-50 kB for a point; from a NaN state it prints without end).
OUTPUT_CAP_PER_POINT = 1_000_000

_FILES = {"airfoil": "airfoil.dat", "commands": "commands.txt", "polar": "polar.txt"}


class XfoilError(Exception):
    """XFOIL is missing, crashed, hung or produced nothing; the message is one line."""


# --------------------------------------------------------------------------- inputs

def _finite(value, field: str, lo: float, hi: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{field}: {value!r} is not a number") from None
    if not math.isfinite(v):
        raise InputError(f"{field}: must be finite, got {v}")
    if not lo <= v <= hi:
        raise InputError(f"{field}: {v:g} is outside [{lo:g}, {hi:g}]")
    return v


def _angles_mdeg(alpha_deg) -> tuple[np.ndarray, np.ndarray]:
    """Requested angles sorted, and as integer millidegrees (XFOIL's polar file keeps 3
    decimals, so XFOIL runs each angle rounded to 0.001 deg)."""
    try:
        a = np.asarray(alpha_deg, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InputError("alpha_deg: angles must be numbers") from None
    if a.size == 0:
        raise InputError("alpha_deg: no angles given")
    if a.size > 2000:
        raise InputError(f"alpha_deg: {a.size} angles; at most 2000 per polar")
    if not np.isfinite(a).all():
        raise InputError("alpha_deg: angles must be finite numbers")
    if np.abs(a).max() > 90.0:
        raise InputError(f"alpha_deg: {np.abs(a).max():g} deg is outside [-90, 90]")
    a = np.sort(a)
    return a, np.rint(a * 1000.0).astype(np.int64)


def _fmt(mdeg: int) -> str:
    return f"{int(mdeg) / 1000.0:.3f}"


# --------------------------------------------------------------------------- binary

def find_xfoil() -> str:
    """Path of the XFOIL executable: $FLAPFOIL_XFOIL, else `xfoil` on PATH."""
    env = os.environ.get(ENV_XFOIL, "").strip()
    if env:
        found = shutil.which(env) if os.sep not in env else (env if os.access(env, os.X_OK) else None)
        if not found or not os.path.isfile(found):
            raise XfoilError(f"{ENV_XFOIL}={env!r} is not an executable file")
        return os.path.abspath(found)
    found = shutil.which("xfoil")
    if not found:
        raise XfoilError("XFOIL not found: install it (Debian/Ubuntu: apt-get install xfoil) "
                         f"or set {ENV_XFOIL} to its path")
    return found


def _shim() -> tuple[str | None, str]:
    """(path of the floating-point shim or None, why it is absent)."""
    if os.environ.get(ENV_SHIM, "1").strip().lower() in ("0", "no", "off", "false"):
        return None, f"the shim is disabled by {ENV_SHIM}"
    try:
        return str(xfoil_build.build_shim()), ""
    except (xfoil_build.ShimBuildError, OSError) as exc:
        return None, f"the shim could not be built ({exc})"


@dataclass
class _Run:
    returncode: int | None  # None: killed (time limit or runaway output)
    points: list[tuple[int, float, float, float, bool]]  # polar rows, in XFOIL's order
    polar_written: bool
    log_tail: str
    seconds: float
    output_bytes: int = 0
    runaway: bool = False


def _parse_polar(path: Path) -> tuple[bool, list[tuple[int, float, float, float, bool]]]:
    """Rows of a PACC polar file: (header seen, [(alpha mdeg, cl, cd, cm, usable)]).

    XFOIL writes a row only for a point it converged. A row whose values overflowed the
    format ('******'), are not finite, or have a non-positive drag is kept but marked
    unusable: it is reported as not converged, never repaired."""
    try:
        text = path.read_text(errors="replace")
    except OSError:
        return False, []
    lines = text.splitlines()
    start = next((i + 1 for i, ln in enumerate(lines) if ln.strip().startswith("-----")), None)
    if start is None:
        return False, []
    rows = []
    for ln in lines[start:]:
        parts = ln.split()
        if not parts:
            continue
        try:
            alpha = float(parts[0])
        except ValueError:
            continue
        try:
            cl, cd, _cdp, cm = (float(p) for p in parts[1:5])
            ok = len(parts) >= 5 and all(map(math.isfinite, (cl, cd, cm))) and cd > 0.0
        except ValueError:
            cl = cd = cm = math.nan
            ok = False
        rows.append((int(round(alpha * 1000.0)), cl, cd, cm, ok))
    return True, rows


def _commands(re: float, n_crit: float, max_iter: int, blocks: list[list[int]],
              geometry: str = f"LOAD {_FILES['airfoil']}") -> str:
    """The whole command stream. Every value in it is formatted here from a checked number;
    `geometry` is the command that makes the airfoil (our file, or XFOIL's own `NACA dddd`).

    Blocks (angles in millidegrees) after the first start with `INIT`, a fresh boundary
    layer. `INIT` toggles XFOIL's "BL initialised" flag: after any viscous point the flag
    is set, so `INIT` clears it; the first block needs none (a new process starts
    cleared) and must not get one (it would mark garbage as initialised)."""
    head = [
        "PLOP", "G F", "",                      # graphics off
        geometry,
        "PPAR", f"N {N_PANELS:d}", "", "",      # panel count, leave PPAR
        "PANE",
        "OPER",
        "VPAR", f"N {n_crit:.4f}", "",         # transition criterion, back to OPER
        f"VISC {re:.6e}",
        f"ITER {max_iter:d}",
        "PACC", _FILES["polar"], "",            # polar file, no dump file
    ]
    body = []
    for k, block in enumerate(blocks):
        if k:
            body.append("INIT")
        body += [f"ALFA {_fmt(a)}" for a in block]
    tail = ["", "QUIT", ""]
    return "\n".join(head + body + tail)


def _run_xfoil(exe: str, coords_text: str, commands: str, timeout_s: float) -> _Run:
    """One XFOIL process in a fresh temporary directory, killed (with its process group)
    at `timeout_s` or when its output runs away (a NaN state makes XFOIL print without
    end: more than OUTPUT_CAP_PER_POINT bytes per requested point)."""
    shim, _ = _shim()
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    if shim:
        env["LD_PRELOAD"] = shim + (":" + env["LD_PRELOAD"] if env.get("LD_PRELOAD") else "")
    cap = OUTPUT_CAP_PER_POINT * (1 + commands.count("\nALFA "))
    with tempfile.TemporaryDirectory(prefix="flapfoil-xfoil-") as tmp:
        run_dir = Path(tmp)
        (run_dir / _FILES["airfoil"]).write_text(coords_text)
        (run_dir / _FILES["commands"]).write_text(commands)
        t0 = time.perf_counter()
        with open(run_dir / _FILES["commands"], "rb") as fin:
            try:
                proc = subprocess.Popen([exe], stdin=fin, stdout=subprocess.PIPE,
                                        stderr=subprocess.STDOUT, cwd=run_dir, env=env,
                                        start_new_session=True)
            except OSError as exc:
                raise XfoilError(f"cannot start XFOIL ({exe}): {exc.strerror or exc}") from None

            def kill():
                try:
                    os.killpg(proc.pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    pass

            tail: deque[bytes] = deque(maxlen=64)
            state = {"bytes": 0, "runaway": False}

            def drain():  # keep a bounded tail of the output; stop a runaway
                fd = proc.stdout.fileno()
                while True:
                    chunk = os.read(fd, 65536)
                    if not chunk:
                        break
                    state["bytes"] += len(chunk)
                    tail.append(chunk)
                    if state["bytes"] > cap and not state["runaway"]:
                        state["runaway"] = True
                        kill()

            reader = threading.Thread(target=drain, daemon=True)
            reader.start()
            try:
                rc: int | None = proc.wait(timeout=max(timeout_s, 0.01))
            except subprocess.TimeoutExpired:
                rc = None
                kill()
                proc.wait()
            reader.join(timeout=5.0)
            proc.stdout.close()
        if state["runaway"]:
            rc = None
        seconds = time.perf_counter() - t0
        written, points = _parse_polar(run_dir / _FILES["polar"])
    log = b"".join(tail).decode(errors="replace")
    notes = " | ".join(ln.strip() for ln in log.splitlines()
                       if ln.strip() and ("STOP" in ln or "rror" in ln or "exceeded" in ln
                                          or "overflow" in ln))[-300:]
    return _Run(rc, points, written, notes, seconds, state["bytes"], state["runaway"])


def _check(run: _Run, exe: str, timeout_s: float) -> None:
    """Raise XfoilError for a run that did not work as a program (not for failed points:
    a run killed for its time or its runaway output keeps the points it converged)."""
    if run.returncode is None:
        if run.output_bytes == 0:
            raise XfoilError(f"XFOIL ({exe}) printed nothing and did not finish within "
                             f"{timeout_s:.3g} s; it was killed (is FLAPFOIL_XFOIL an XFOIL?)")
        return
    if run.returncode < 0:
        sig = -run.returncode
        if sig == signal.SIGFPE:
            _, why = _shim()
            raise XfoilError(
                f"XFOIL ({exe}) died with SIGFPE: the binary traps floating-point exceptions "
                f"(Debian's build does) and {why or 'the LD_PRELOAD shim did not take effect (static binary?)'}; "
                "install gcc so flapfoil can build the shim, or point FLAPFOIL_XFOIL at an "
                "XFOIL built without -ffpe-trap")
        name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
        raise XfoilError(f"XFOIL ({exe}) was killed by signal {name}")
    if run.returncode != 0:
        raise XfoilError(f"XFOIL ({exe}) exited with status {run.returncode}"
                         + (f": {run.log_tail}" if run.log_tail else ""))
    if not run.polar_written:
        raise XfoilError(f"XFOIL ({exe}) wrote no polar file"
                         + (f": {run.log_tail}" if run.log_tail else
                            " (not XFOIL, or it stopped before the analysis)"))


# --------------------------------------------------------------------------- sweeps

def _walk(start: int, stop: int, step_mdeg: int) -> list[int]:
    """Angles from start (excluded) to stop (included), steps of at most step_mdeg."""
    n = max(1, math.ceil(abs(stop - start) / step_mdeg))
    return [int(round(start + (stop - start) * k / n)) for k in range(1, n + 1)]


def _sweep_side(targets: list[int], run, deadline: float) -> dict[int, tuple[float, float, float]]:
    """Converged points for angles of one sign; `targets` (millidegrees) outward from 0.

    XFOIL is deterministic, so the boundary-layer state at any converged angle can be
    rebuilt by replaying, after `INIT`, the sequence of angles that led to it (`path`).
    Retries use that to restart from a converged neighbour and approach in sub-steps."""
    found: dict[int, tuple[float, float, float]] = {}
    path: dict[int, list[int]] = {}

    def do(blocks: list[list[int]]) -> bool:
        """Run the blocks; record newly converged angles. True if any target was added."""
        if not blocks or time.perf_counter() >= deadline:
            return False
        before = sum(t in found for t in targets)
        rows = run(blocks)
        ptr = 0
        for block in blocks:  # match polar rows to the commands, in order
            for j, a in enumerate(block):
                if ptr < len(rows) and rows[ptr][0] == a:
                    _, cl, cd, cm, ok = rows[ptr]
                    ptr += 1
                    if ok and a not in found:
                        found[a] = (cl, cd, cm)
                        path[a] = block[:j + 1]
        return sum(t in found for t in targets) > before

    def missing() -> list[int]:
        return [t for t in targets if t not in found]

    span = int(round(COLD_START_SPAN_DEG * 1000))
    # Pass 1: march outward from 0 with continuation, steps of at most MAX_STEP_DEG.
    seq = [0]
    for t in targets:
        if t != seq[-1]:
            seq += _walk(seq[-1], t, int(MAX_STEP_DEG * 1000))
    do([seq])

    def inward_retries() -> bool:
        # Fresh BL, replay to the nearest converged angle inward, then RETRY_STEP_DEG steps.
        blocks = []
        for t in missing():
            inner = [a for a in found if abs(a) < abs(t) and a * t >= 0]
            anchor = max(inner, key=abs) if inner else None
            if anchor is None:
                if abs(t) <= span:
                    blocks.append([0] + _walk(0, t, int(RETRY_STEP_DEG * 1000)))
            elif abs(t - anchor) <= span:
                blocks.append(path[anchor] + _walk(anchor, t, int(RETRY_STEP_DEG * 1000)))
        return do(blocks)

    def outward_retries() -> bool:
        # Fresh BL: from a converged angle beyond, FINE_STEP_DEG steps back; else cold start.
        blocks = []
        for t in missing():
            outer = [a for a in found if abs(a) > abs(t) and a * t > 0 and abs(a - t) <= span]
            if outer:
                o = min(outer, key=lambda a: abs(a - t))
                blocks.append(path[o] + _walk(o, t, int(FINE_STEP_DEG * 1000)))
            else:
                blocks.append([t])
        return do(blocks)

    for _ in range(3):
        while missing() and inward_retries():
            pass
        if not missing() or not outward_retries():
            break
    return found


def xfoil_polar(coordinates: np.ndarray, re: float, alpha_deg: np.ndarray, *,
                n_crit: float = 9.0, max_iter: int = 100, timeout_s: float = 60.0) -> RawPolar:
    """Viscous XFOIL polar of one section at Reynolds number `re`.

    `coordinates`: (N, 2) contour in the standard airfoil frame, Selig order. Returns the
    requested angles sorted ascending; Cl, Cd, Cm (quarter chord, as XFOIL reports it) are
    NaN and confidence 0 where XFOIL did not converge. `timeout_s` caps the wall time of the
    whole polar (all XFOIL runs); `max_iter` caps the iterations per point."""
    xy = validate_coordinates(coordinates, source="coordinates", normalise=False)
    if len(xy) > MAX_XFOIL_POINTS:
        raise InputError(f"coordinates: {len(xy)} points; XFOIL accepts at most "
                         f"{MAX_XFOIL_POINTS} (resample the contour)")
    return _polar(f"LOAD {_FILES['airfoil']}", format_selig(xy, "flapfoil"), re, alpha_deg,
                  n_crit, max_iter, timeout_s)


def xfoil_naca_polar(section: str, re: float, alpha_deg: np.ndarray, *, n_crit: float = 9.0,
                     max_iter: int = 100, timeout_s: float = 60.0) -> RawPolar:
    """`xfoil_polar` of XFOIL's own `NACA dddd` geometry (its naca.f, its default paneling):
    the reference that flapfoil's NACA 4-digit sections reproduce (docs/polars.md)."""
    from ..sections import parse_naca4

    foil = parse_naca4(section, "section")
    if foil.closed_te:
        raise InputError(f"section: XFOIL's NACA command has no closed-trailing-edge variant ({section!r})")
    digits = f"{round(foil.m * 100):d}{round(foil.p * 10):d}{round(foil.t * 100):02d}"
    return _polar(f"NACA {digits}", "", re, alpha_deg, n_crit, max_iter, timeout_s)


def _polar(geometry: str, coords_text: str, re, alpha_deg, n_crit, max_iter, timeout_s) -> RawPolar:
    re = _finite(re, "re", 100.0, 1e9)
    n_crit = _finite(n_crit, "n_crit", 0.01, 30.0)
    it = _finite(max_iter, "max_iter", 1, 10000)
    if it != int(it):
        raise InputError(f"max_iter: must be a whole number, got {it:g}")
    timeout_s = _finite(timeout_s, "timeout_s", 0.01, 86400.0)
    req, keys = _angles_mdeg(alpha_deg)

    exe = find_xfoil()
    deadline = time.perf_counter() + timeout_s

    def run(blocks):
        left = deadline - time.perf_counter()
        r = _run_xfoil(exe, coords_text, _commands(re, n_crit, int(it), blocks, geometry), left)
        _check(r, exe, timeout_s)
        return r.points

    uniq = np.unique(keys)
    pos = [int(k) for k in uniq if k >= 0]
    neg = [int(k) for k in uniq[::-1] if k < 0]
    found: dict[int, tuple[float, float, float]] = {}
    for side in (pos, neg):
        if side:
            got = _sweep_side(side, run, deadline)
            found.update({k: v for k, v in got.items() if k in set(side)})

    vals = np.full((len(keys), 3), np.nan)
    conf = np.zeros(len(keys))
    for i, k in enumerate(keys):
        if int(k) in found:
            vals[i] = found[int(k)]
            conf[i] = 1.0
    return RawPolar(alpha_deg=req, cl=vals[:, 0], cd=vals[:, 1], cm=vals[:, 2], confidence=conf)


def xfoil_polars(jobs: list[tuple[np.ndarray, float]], alpha_deg, *, workers: int | None = None,
                 **kw) -> list[RawPolar]:
    """`xfoil_polar` for each (coordinates, re) job, run in parallel (one XFOIL process per
    job at a time, `workers` at once: default the number of CPU cores). Results keep the
    order of `jobs`; the first error raised by a job is raised here."""
    jobs = list(jobs)
    if not jobs:
        return []
    if workers is None:
        workers = os.cpu_count() or 1
    if not isinstance(workers, int) or workers < 1:
        raise InputError(f"workers: must be a positive whole number, got {workers!r}")
    workers = min(workers, len(jobs))
    if workers == 1:
        return [xfoil_polar(c, r, alpha_deg, **kw) for c, r in jobs]
    with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="xfoil") as pool:
        futures = [pool.submit(xfoil_polar, c, r, alpha_deg, **kw) for c, r in jobs]
        return [f.result() for f in futures]


def main(argv: list[str] | None = None) -> int:
    """Build the shim and check that XFOIL completes a viscous NACA 0012 polar."""
    import numpy as np

    from ..sections import naca4_coordinates

    try:
        path = xfoil_build.build_shim(force="--force" in (argv or sys.argv[1:]))
        print(f"shim: {path}")
        print(f"xfoil: {find_xfoil()}")
        alpha = np.arange(-5.0, 6.0, 1.0)
        pol = xfoil_polar(naca4_coordinates(0.0, 0.0, 0.12), 1e4, alpha, timeout_s=60)
    except (xfoil_build.ShimBuildError, XfoilError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    n_ok = int(pol.confidence.sum())
    print(f"check: NACA0012 Re=1e4 alpha -5..5: {n_ok}/{len(alpha)} points converged")
    return 0 if n_ok >= len(alpha) - 1 else 1


if __name__ == "__main__":
    raise SystemExit(main())
