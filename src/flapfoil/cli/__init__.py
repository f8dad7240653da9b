"""The `flapfoil` command line (typer). Each command lives in its own module.

Exit codes (DESIGN contract): 0 success, 2 bad input (one line on stderr naming the
field), 1 any other failure. Set FLAPFOIL_DEBUG=1 to see tracebacks."""

from __future__ import annotations

import os
import sys

import typer

from ..errors import InputError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False, rich_markup_mode=None,
                  help="Flapping hydrofoils with camber morphing: simulate, compare, sweep, design.")


def main():
    """Entry point: run the app, turning errors into one line and an exit code."""
    try:
        code = app(standalone_mode=False)  # returns the code of a typer.Exit raised in a command
    except InputError as err:
        typer.echo(f"error: {err}", err=True)
        sys.exit(2)
    except typer.Exit as err:
        sys.exit(err.exit_code)
    except (typer.Abort, KeyboardInterrupt):
        typer.echo("interrupted", err=True)
        sys.exit(130)
    except Exception as err:  # noqa: BLE001
        import click

        if isinstance(err, click.exceptions.ClickException):
            err.show()
            sys.exit(err.exit_code)
        if os.environ.get("FLAPFOIL_DEBUG"):
            raise
        typer.echo(f"error: {type(err).__name__}: {err}", err=True)
        sys.exit(1)
    sys.exit(code if isinstance(code, int) else 0)


from . import case_cmd, polar, run, sweep, optimize, design, vehicle, validate, wake, waves, rig, explore, cfd, calibrate  # noqa: E402,F401  (register the commands)
