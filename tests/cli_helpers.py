"""Run the real `flapfoil` entry point in-process (fast) or as a subprocess."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest


def run_cli(args, capsys, monkeypatch):
    """(exit code, stdout, stderr) of `flapfoil ARGS` through flapfoil.cli.main."""
    from flapfoil.cli import main

    monkeypatch.setattr(sys, "argv", ["flapfoil", *map(str, args)])
    with pytest.raises(SystemExit) as exc:
        main()
    out = capsys.readouterr()
    return exc.value.code, out.out, out.err


def run_main(args):
    """(exit code, stdout, stderr) of `flapfoil ARGS` through flapfoil.cli.main, without pytest's
    function-scoped fixtures (for Hypothesis tests, which run many examples per test call)."""
    import contextlib
    import io
    from unittest import mock

    from flapfoil.cli import main

    out, err = io.StringIO(), io.StringIO()
    with mock.patch.object(sys, "argv", ["flapfoil", *map(str, args)]), \
            contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), pytest.raises(SystemExit) as exc:
        main()
    return exc.value.code, out.getvalue(), err.getvalue()


def run_subprocess(args, **kw):
    p = subprocess.run([sys.executable, "-m", "flapfoil", *map(str, args)], capture_output=True, text=True, **kw)
    return p.returncode, p.stdout, p.stderr


def json_of(text: str):
    return json.loads(text)
