"""The ``symdyn`` command line: thin on top of the public API.

Exit codes: 0 ok, 1 invalid input or failure (one line on stderr, no
traceback), 2 usage.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import click

from . import __version__
from .description.load import load_robot
from .errors import SymdynError
from .model import Robot


def _format_value(value) -> str:
    return f"{float(value):.10g}"


def describe(robot: Robot) -> list[str]:
    """Summary lines printed by ``symdyn validate``."""
    kinds = []
    for kind in ("constant", "runtime", "symbolic"):
        params = robot.parameters_of_kind(kind)
        if not params:
            continue
        if kind == "symbolic":
            items = ", ".join(p.name for p in params)
        else:
            items = ", ".join(f"{p.name}={_format_value(p.value)}" for p in params)
        kinds.append(f"{kind}: {items}")
    lines = [
        f"  name:        {robot.name}",
        f"  dof:         {robot.dof} ({robot.joint_letters})",
        f"  joints:      {', '.join(robot.joint_types)}",
        f"  convention:  {robot.convention}",
        f"  parameters:  {'; '.join(kinds) if kinds else 'none'}",
    ]
    mass = robot.numeric(robot.total_mass)
    if mass is not None:
        lines.append(f"  total mass:  {mass:.6g} kg")
    if robot.task is not None:
        lines.append(f"  task:        {', '.join(robot.task.components)} in the {robot.task.frame} frame")
    return lines


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="symdyn", message="%(prog)s %(version)s")
def cli() -> None:
    """symdyn: closed-form manipulator dynamics from a YAML description.

    Describe a serial arm in a YAML file (see robots/ and the README), then
    validate it with `symdyn validate robot.yaml`.
    """


@cli.command()
@click.option("--strict", is_flag=True, help="Treat warnings as errors.")
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=True, path_type=str))
def validate(files: tuple[str, ...], strict: bool) -> None:
    """Check robot description FILES and print a summary of each.

    Exit 0 when every file is valid, 1 when any is not.
    """
    failed = False
    for path in files:
        try:
            robot = load_robot(Path(path))
        except SymdynError as exc:
            click.echo(str(exc), err=True)
            failed = True
            continue
        for warning in robot.warnings:
            click.echo(str(warning) if not strict else str(warning.as_error()), err=True)
        if strict and robot.warnings:
            failed = True
            continue
        click.echo(f"{path}: ok")
        for line in describe(robot):
            click.echo(line)
    if failed:
        sys.exit(1)


def main() -> None:
    """Console entry point: map errors to one line and exit codes."""
    try:
        cli.main(standalone_mode=False, prog_name="symdyn")
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)
    except click.UsageError as exc:
        exc.show()
        sys.exit(2)
    except click.Abort:
        click.echo("symdyn: aborted", err=True)
        sys.exit(1)
    except SymdynError as exc:
        click.echo(str(exc), err=True)
        sys.exit(1)
    except KeyboardInterrupt:
        click.echo("symdyn: interrupted", err=True)
        sys.exit(130)
    except BrokenPipeError:
        sys.exit(1)
    except Exception as exc:  # never a traceback for users; SYMDYN_DEBUG=1 shows it
        if os.environ.get("SYMDYN_DEBUG"):
            raise
        click.echo(f"symdyn: internal error: {type(exc).__name__}: {exc} (set SYMDYN_DEBUG=1 for a traceback)", err=True)
        sys.exit(1)


if __name__ == "__main__":  # pragma: no cover
    main()
