"""The ``symdyn`` command line: thin on top of the public API.

Exit codes: 0 ok, 1 invalid input or failure (one line on stderr, no
traceback), 2 usage.
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

import click
import numpy as np

from ._version import __version__
from .derive import METHODS
from .errors import SymdynError
from .inputs import NUMBER
from .model import PARAMETER_KINDS, Robot
from .pipeline import load_robot
from .progress import Progress, reporting


def _format_value(value) -> str:
    return f"{float(value):.10g}"


def describe(robot: Robot) -> list[str]:
    """Summary lines printed by ``symdyn validate``."""
    kinds = []
    for kind in PARAMETER_KINDS:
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
    if robot.is_floating:
        b = robot.base
        lines.append(
            f"  base:        floating ({b.name}, {_format_value(b.mass)} kg): NQ = {robot.nq} (position, quaternion, "
            "joints), "
            f"NV = {robot.nv}"
        )
    if robot.is_tree:
        on_base = [link.name for link in robot.links if link.parent_index < 0]
        lines.append(f"  tree:        {len(robot.links)} links, {len(on_base)} on the base ({', '.join(on_base)})")
    mimics = [
        f"{link.name} = {link.mimic.multiplier} {robot.links[link.mimic.leader].name} + {link.mimic.offset}"
        for link in robot.links
        if link.mimic is not None
    ]
    if mimics:
        lines.append(f"  mimic:       {'; '.join(mimics)} (not coordinates)")
    if robot.frames:
        lines.append(f"  frames:      {', '.join(robot.frame_names)}")
    if robot.tolerance is not None:
        lines.append(
            f"  tolerance:   {robot.tolerance:g} rad (structure recovery: numbers within it of exact ones are taken as "
            "exact)"
        )
    return lines


class _Finite(click.FloatRange):
    """A float option in a range that is also finite (click's FloatRange lets nan through)."""

    def convert(self, value, param, ctx):
        rv = super().convert(value, param, ctx)
        if not math.isfinite(rv):
            self.fail(f"{value!r} is not a finite number", param, ctx)
        return rv


class _ClosedPipe(Exception):
    """The reader of the output went away (``symdyn validate ... | head -1``)."""


class _Group(click.Group):
    """Commands whose closed output pipe reaches :func:`main` as :class:`_ClosedPipe` (click
    would turn the BrokenPipeError into an exit 1 of its own)."""

    def invoke(self, ctx: click.Context):
        try:
            result = super().invoke(ctx)
            sys.stdout.flush()  # here, where a closed pipe is caught, not at exit
            return result
        except BrokenPipeError:
            raise _ClosedPipe() from None


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="symdyn", message="%(prog)s %(version)s")
def cli() -> None:
    """symdyn: closed-form manipulator dynamics from a YAML description.

    Describe a serial arm in a YAML file (see robots/ and docs/description.md), then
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


def _comma_list(text: str, option: str) -> list[str]:
    """The items of a comma-separated option value; an empty item (``a,,b``, a comma at either
    end, or nothing at all) is a usage error rather than ignored."""
    items = [x.strip() for x in text.split(",")]
    if not all(items):
        raise click.BadParameter(
            f"{text!r} has an empty item: separate the items by single commas, with none at either end",
            param_hint=f"'{option}'",
        )
    return items


def _targets(value: str) -> tuple[str, ...]:
    from .codegen.emit import TARGETS

    items = tuple(_comma_list(value, "--targets"))
    if "all" in items:  # every target, in the registry's order
        items = tuple(dict.fromkeys([*TARGETS, *(t for t in items if t != "all")]))
    bad = [t for t in items if t not in TARGETS]
    if bad or not items:
        raise click.BadParameter(
            f"unknown target(s) {', '.join(bad) or '(none)'}; choose from {', '.join(TARGETS)} or all"
        )
    return items


def _load(path: str, strict: bool, tolerance: float | None = None) -> Robot:
    """The description at ``path``, its warnings printed (errors with ``strict``); those that the
    command's ``--tolerance`` settles (angles it takes as exact) are left out."""
    robot = load_robot(Path(path))
    warnings = [
        w
        for w in robot.warnings
        if not (tolerance is not None and w.kind == "near_right_angle" and w.value is not None and w.value <= tolerance)
    ]
    for warning in warnings:
        click.echo(str(warning) if not strict else str(warning.as_error()), err=True)
    if strict and warnings:
        raise warnings[0].as_error()
    return robot


def _refuse_outputs_over_inputs(robots, files, out_dir: Path, targets) -> None:
    """No file derive is about to write (DIR/NAME/..., through links too) may be one of its inputs."""
    from .codegen.backends import backend
    from .codegen.files import same_file

    for robot in robots:
        folder = out_dir / robot.name
        outputs: list[Path] = []
        for target in targets:
            pattern = backend(target).file_name(robot.name)
            outputs += sorted(folder.glob(pattern)) if "*" in pattern else [folder / pattern]
        for out in outputs:
            for path in files:
                if same_file(out, path):
                    raise SymdynError(
                        path,
                        "-o",
                        f"derive would write {robot.name}'s {out.name} here ({out} is this input "
                        "or a link to it): refusing to overwrite an input; write the outputs elsewhere",
                    )


METHOD = click.Choice(list(METHODS))


def _tolerance_option(f):
    return click.option(
        "--tolerance",
        default=None,
        type=_Finite(0, 0.1, max_open=True),
        metavar="RAD",
        help="Structure recovery: numeric angles within RAD of a multiple of pi/2, axis components within it of 0 or "
        "+-1 "
        "and rotations within it of axis-aligned ones are taken as exact (0: every number as given; default: the "
        "description's 'tolerance', else 1e-10).",
    )(f)


def _bundles(values: tuple[str, ...], robots) -> list:
    """The --bundle values, each checked against every robot before any derivation."""
    from .codegen.bundle import bundles_problem, parse_bundle
    from .codegen.functions import emitted_names

    bundles = []
    for value in values:
        try:
            bundles.append(parse_bundle(value))
        except ValueError as exc:
            raise click.BadParameter(str(exc), param_hint="'--bundle'") from None
    for robot in robots:
        why = bundles_problem(bundles, emitted_names(robot))
        if why is not None:
            raise click.BadParameter(f"{robot.name}: {why}", param_hint="'--bundle'")
    return bundles


def _structure_note(dyn) -> None:
    line = dyn.structure.summary()
    if line:
        click.echo(f"{dyn.robot.name}: {line}", err=True)


def _refuse_floating_latex(robots, files, chosen) -> None:
    """No LaTeX target for a floating base (checked before any derivation)."""
    for robot, path in zip(robots, files):
        if robot.is_floating and "latex" in chosen:  # before any derivation
            raise SymdynError(
                path,
                "base",
                "LaTeX of a floating base is not written yet (the C, C++, numpy, CasADi and MATLAB targets are)",
            )


def _wanted_functions(function_list: str | None, robots) -> list[str] | None:
    """The --functions names (None: every function), each checked against every robot's functions
    and the default bundle before any derivation."""
    wanted = _comma_list(function_list, "--functions") if function_list is not None else None
    if wanted is not None:
        from .codegen.bundle import DEFAULT_BUNDLE
        from .codegen.functions import emitted_names

        for robot in robots:
            known = [*emitted_names(robot), DEFAULT_BUNDLE]
            unknown = [f for f in wanted if f not in known]
            if unknown:
                import difflib

                hint = difflib.get_close_matches(unknown[0], known, n=1, cutoff=0.6)
                raise click.BadParameter(
                    f"{robot.name} has no function {unknown[0]!r}"
                    + (f" (did you mean {hint[0]!r}?)" if hint else "")
                    + f"; its functions: {', '.join(known[:12])}{', ...' if len(known) > 12 else ''}",
                    param_hint="'--functions'",
                )
    return wanted


def _echo_written(robot: Robot, gen, written, out_dir: Path) -> None:
    """The files derive wrote for ``robot`` (those of a target's own folder, matlab/, on one line),
    then each emitted function's operation count."""
    from .codegen.render import format_count

    folders: dict[Path, int] = {}
    for f in written:  # the files of a target's folder (matlab/) on one line
        if Path(f).parent != out_dir / robot.name:
            folders[Path(f).parent] = folders.get(Path(f).parent, 0) + 1
        else:
            click.echo(f"wrote {f}")
    for folder, count in folders.items():
        click.echo(f"wrote {folder}/ ({count} files)")
    for spec in gen.specs:
        click.echo(f"  {robot.name}_{spec.name}: {format_count(spec.ops())}")


@cli.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=True, path_type=str))
@click.option(
    "-o",
    "--output",
    "out_dir",
    default="generated",
    show_default=True,
    type=click.Path(path_type=str),
    help="Output directory; files go to DIR/NAME/.",
)
@click.option(
    "--targets",
    default="c,python,report",
    show_default=True,
    help="Comma-separated: c, python, cpp, casadi, matlab, latex, report, or all.",
)
@click.option(
    "--method", default="newton_euler", show_default=True, type=METHOD, help="Derivation for the emitted code."
)
@click.option("--strict", is_flag=True, help="Treat description warnings as errors.")
@click.option("--quiet", is_flag=True, help="No progress on stderr.")
@click.option(
    "-j",
    "--jobs",
    type=click.IntRange(1, 256),
    default=None,
    help="Processes building the functions in parallel (default: the machine's cores above 4 dof, else 1).",
)
@click.option(
    "--functions",
    "function_list",
    default=None,
    metavar="NAME,...",
    help="Emit only these functions (and those they call), e.g. mass_matrix,dynamics_terms,frame_jacobian_FL_FOOT "
    "(default: every one and the bundle all_terms, which this list keeps only if it names it; `symdyn count "
    "FILE` lists them).",
)
@click.option(
    "--bundle",
    "bundle_list",
    multiple=True,
    metavar="NAME=FN,...",
    help="Also emit NAME: these functions at one state as one program sharing their subexpressions, their "
    "outputs in order (e.g. feet=frame_jacobian_FL_FOOT,frame_jacobian_FR_FOOT); repeatable.",
)
@_tolerance_option
@click.pass_context
def derive(
    ctx: click.Context,
    files: tuple[str, ...],
    out_dir: str,
    targets: str,
    method: str,
    strict: bool,
    quiet: bool,
    jobs: int | None,
    function_list: str | None,
    bundle_list: tuple[str, ...],
    tolerance: float,
) -> None:
    """Derive the dynamics of robot FILES and emit a C header, a numpy module and a report.

    Writes DIR/NAME/NAME_dynamics.h, DIR/NAME/NAME_dynamics.py, DIR/NAME/report.json and,
    with the latex target, DIR/NAME/NAME_dynamics.tex. Each target is written as it finishes,
    atomically: its files are staged as temporary files and renamed into place together, so a
    failure or Ctrl-C keeps the targets already written and never leaves part of one. A DIR given
    with -o is created if its parent exists; the default generated/ is always created. The output
    is byte-identical for every --jobs.
    Progress goes to stderr: a status line on a terminal, plain lines otherwise.
    """
    from .codegen.files import check_output_directory
    from .pipeline import generate

    chosen = _targets(targets)
    robots = [_load(path, strict, tolerance) for path in files]  # every description is checked before any work
    _refuse_floating_latex(robots, files, chosen)
    wanted = _wanted_functions(function_list, robots)
    bundles = _bundles(bundle_list, robots)
    create = ctx.get_parameter_source("out_dir") == click.core.ParameterSource.DEFAULT
    if not create:
        check_output_directory(Path(out_dir))
    _refuse_outputs_over_inputs(robots, files, Path(out_dir), chosen)
    for robot in robots:
        with reporting(None if quiet else Progress(robot.name)):
            gen, written = generate(
                robot,
                Path(out_dir),
                create=create,
                method=method,
                targets=chosen,
                jobs=jobs,
                tolerance=tolerance,
                functions=wanted,
                bundles=bundles,
            )
        _structure_note(gen.dynamics)
        _echo_written(robot, gen, written, Path(out_dir))


@cli.command()
@click.argument("file", type=click.Path(dir_okay=True, path_type=str))
@click.option("--method", default="newton_euler", show_default=True, type=METHOD)
@_tolerance_option
def count(file: str, method: str, tolerance: float) -> None:
    """Operation counts of every emitted function of robot FILE, beside Craig's (6.13) general figures."""
    from .codegen.emit import build
    from .cost import craig_counts
    from .derive import derive

    robot = _load(file, False, tolerance)
    gen = build(derive(robot, method=method, tolerance=tolerance), targets=())
    _structure_note(gen.dynamics)
    calls_width = 34
    click.echo(f"{robot.name} ({robot.dof} dof, {robot.joint_letters}), method {method}")
    click.echo(f"{'function':<36} {'mul':>6} {'add':>6} {'div':>5}  {'calls':<{calls_width}}")
    for spec in gen.specs:
        c = spec.ops()
        calls = " ".join(f"{k}:{v}" for k, v in sorted(c.calls.items())) or "-"
        click.echo(f"{spec.name:<36} {c.mul:>6} {c.add:>6} {c.div:>5}  {calls:<{calls_width}}".rstrip())
    mul, add = craig_counts(robot.dof)
    click.echo(
        f"Craig (6.13), general iterative Newton-Euler for n = {robot.dof}: {mul} mul, {add} add (126n - 99, 106n - 92)"
    )


@cli.command()
@click.argument("file", type=click.Path(dir_okay=True, path_type=str))
@click.option("--states", default=20, show_default=True, type=click.IntRange(1, 100000), help="Random states to test.")
@click.option(
    "--seed",
    default=0,
    show_default=True,
    type=click.IntRange(min=0),
    help="Seed of the random states (a non-negative integer).",
)
@click.option(
    "--against",
    default="numeric",
    show_default=True,
    type=click.Choice(["numeric", "pinocchio"]),
    help="Reference: symdyn's numeric Newton-Euler, or Pinocchio (needs the verify extra).",
)
@click.option("--quiet", is_flag=True, help="No progress on stderr.")
@click.option(
    "--targets",
    "extra",
    default="",
    help="Also compare these targets, comma-separated: cpp (needs g++ and Eigen), "
    "casadi (needs casadi), matlab (runs GNU Octave), or all.",
)
@click.option("--cpp", is_flag=True, help="Also compare the C++ (Eigen) header: --targets cpp.")
@click.option(
    "--budget",
    default=30.0,
    show_default=True,
    type=_Finite(0, 1e6),
    metavar="SECONDS",
    help="Time for the symbolic proof of Newton-Euler = Lagrange (up to 3 dof); past it, and with 0, the two are "
    "compared numerically.",
)
@_tolerance_option
def check(
    file: str, states: int, seed: int, against: str, quiet: bool, tolerance: float, cpp: bool, extra: str, budget: float
) -> None:
    """Prove Newton-Euler = Lagrange, emit, compile and run every function of robot FILE.

    Every C and numpy function (and the C++, CasADi and MATLAB/Octave ones with --targets) is compared with the
    independent numeric Newton-Euler at seeded random states; exit 1 when any relative error is above 1e-9.
    """
    from .verify.check import TOLERANCE, check_robot
    from .verify.runners import EXTRA_TARGETS, RUNNERS

    wanted = (set(_comma_list(extra, "--targets")) if extra else set()) | ({"cpp"} if cpp else set())
    if "all" in wanted:
        wanted = (wanted - {"all"}) | set(EXTRA_TARGETS)
    wanted -= {"c", "python"}  # always compared
    bad = sorted(wanted - set(EXTRA_TARGETS))
    if bad:
        raise click.BadParameter(
            f"unknown target(s) {', '.join(bad)}; choose from {', '.join(EXTRA_TARGETS)} or all",
            param_hint="'--targets'",
        )
    chosen = tuple(t for t in EXTRA_TARGETS if t in wanted)
    robot = _load(file, False, tolerance)
    if against == "pinocchio":
        try:
            import pinocchio  # noqa: F401
        except ImportError:
            raise SymdynError(None, "--against", "pinocchio is not installed: pip install 'symdyn[verify]'") from None
    with reporting(None if quiet else Progress(robot.name)) as shown:

        def echo(text: str) -> None:
            shown.note(text, err=False)

        result = check_robot(
            robot,
            states=states,
            seed=seed,
            echo=echo,
            against=against,
            tolerance=tolerance,
            jobs=None,
            targets=("c", "python", *chosen),
            budget=budget,
        )
    keys = ("c", "python", *chosen)
    click.echo(f"{'function':<36}" + "".join(f" {RUNNERS[k].title:>10}" for k in keys))
    for name, row in result.errors.items():
        if name in result.skipped:  # not compared in any target
            click.echo(f"{name:<36} skipped: {result.skipped[name]}")
            continue
        cols = ["skipped" if row[k] is None else f"{row[k]:.2e}" for k in keys]
        click.echo(f"{name:<36}" + "".join(f" {c:>10}" for c in cols))
    worst = max((v for row in result.errors.values() for v in row.values() if v is not None), default=0.0)
    if result.ok:
        click.echo(f"{robot.name}: ok, largest relative error {worst:.2e} (tolerance {TOLERANCE:g}) at {states} states")
    else:
        click.echo(f"{robot.name}: FAILED, largest relative error {worst:.2e} above {TOLERANCE:g}", err=True)
        sys.exit(1)


@cli.command()
@click.argument("file", type=click.Path(dir_okay=True, path_type=str))
@click.option(
    "-o",
    "--output",
    "out",
    default=None,
    type=click.Path(dir_okay=False, path_type=str),
    help="Write to OUT.tex (default: stdout).",
)
@click.option(
    "--what", default=None, help="Comma-separated terms: tau,M,V,G,F,B,C,Cm,Mx,Vx,Gx,Bx,Cx (default: all available)."
)
@click.option("--standalone", is_flag=True, help="A complete article (amsmath only) instead of a snippet.")
@click.option(
    "--form",
    default="auto",
    show_default=True,
    type=click.Choice(["auto", "closed", "recursive"]),
    help="closed: every entry expanded; recursive: tau, M, G and F as the Newton-Euler and composite-body "
    "recursions, numbered equations with named intermediates; auto: recursive above 3 dof or for large entries.",
)
@click.option("--method", default="newton_euler", show_default=True, type=METHOD)
@click.option(
    "--text",
    "as_text",
    is_flag=True,
    help="The plain-text twin: tau1 = ... lines (with --what: M, V, G too), an equation file for symdyn grade --robot.",
)
@click.option("--quiet", is_flag=True, help="No progress on stderr.")
@_tolerance_option
def latex(
    file: str,
    out: str | None,
    what: str | None,
    standalone: bool,
    form: str,
    method: str,
    as_text: bool,
    quiet: bool,
    tolerance: float,
) -> None:
    """Equations of robot FILE in the textbook's notation (s_1, c_12, dotted joint variables).

    Robots above 3 dof get the recursive form (--form auto): the recursion as numbered
    equations with named intermediates, as Craig works Example 6.7. Progress goes to stderr."""
    from .codegen.files import check_output_file, write_atomic
    from .derive import derive as derive_dynamics
    from .grade import KINDS, plain_equations
    from .latex import latex as to_latex
    from .latex.render import WHAT

    allowed = KINDS if as_text else WHAT  # usage errors before any work
    terms = _comma_list(what, "--what") if what is not None else None
    unknown = [w for w in terms or () if w not in allowed]
    if unknown:
        raise click.BadParameter(
            f"unknown term {unknown[0]!r} (choose from {', '.join(allowed)}"
            f"{'; --text writes these' if as_text else ''})",
            param_hint="'--what'",
        )
    if out is not None:
        check_output_file(out, [file])
    robot = _load(file, False, tolerance)
    if as_text:
        text = plain_equations(
            derive_dynamics(robot, method=method, cartesian="composed", fold_constants=False, tolerance=tolerance),
            tuple(k for k in KINDS if k in (terms or ("tau",))),
        )
        if out is None:
            click.echo(text, nl=False)
        else:
            write_atomic(Path(out), text)
            click.echo(f"wrote {out}")
        return
    wants_cartesian = what is None or any(w.strip() in ("Mx", "Vx", "Gx", "Bx", "Cx") for w in what.split(","))
    with reporting(None if quiet else Progress(robot.name)):
        dyn = derive_dynamics(
            robot,
            method=method,
            cartesian="auto" if wants_cartesian and robot.dof <= 3 else "composed",
            fold_constants=False,
            tolerance=tolerance,
        )
        text = to_latex(dyn, what=what, standalone=standalone, form=form)
    if out is None:
        click.echo(text, nl=False)
    else:
        write_atomic(Path(out), text)
        click.echo(f"wrote {out}")


def _floats(text: str | None, what: str) -> list[float] | None:
    if text is None:
        return None
    items = _comma_list(text, what)
    if not all(NUMBER.fullmatch(x) for x in items):  # float() would also take 1_0 or non-ASCII digits
        raise click.BadParameter(f"must be comma-separated numbers, got {text[:60]!r}", param_hint=f"'{what}'")
    values = [float(x) for x in items]
    if not all(np.isfinite(values)):
        raise click.BadParameter(f"must be finite numbers, got {text[:60]!r}", param_hint=f"'{what}'")
    return values


@cli.command()
@click.argument("file", type=click.Path(dir_okay=True, path_type=str))
@click.option(
    "--q0", default=None, help="Initial joint positions, comma-separated (rad/m, or deg with --deg; default 0)."
)
@click.option("--qd0", default=None, help="Initial joint rates (default 0).")
@click.option(
    "--tau", "tau_text", default=None, help="Constant joint torques/forces, comma-separated (default 0: free motion)."
)
@click.option(
    "--tau-file",
    type=click.Path(exists=True, dir_okay=False, path_type=str),
    default=None,
    help="CSV with columns t,tau1..taun (a header row allowed), times increasing, interpolated linearly (held before "
    "the first row and after the last).",
)
@click.option("--duration", default=1.0, show_default=True, type=float, help="Simulated time T in seconds.")
@click.option("--dt", default=1e-3, show_default=True, type=float, help="Integration step (largest step for rk45).")
@click.option(
    "--integrator",
    "method",
    default="rk4",
    show_default=True,
    type=click.Choice(["euler", "rk4", "rk45"]),
    help="Time integrator (fixed-step euler or rk4, adaptive rk45).",
)
@click.option(
    "--method",
    "old_method",
    default=None,
    type=click.Choice(["euler", "rk4", "rk45"]),
    hidden=True,
    help="Deprecated alias of --integrator (elsewhere --method is the formulation).",
)
@click.option("--every", default=None, type=float, help="Sample period in seconds (default: every step).")
@click.option("--deg", is_flag=True, help="--q0/--qd0 and plot axes in degrees (the CSV stays SI, radians).")
@click.option("--set", "sets", multiple=True, help="Override a parameter for this run: NAME=VALUE (repeatable).")
@click.option("--gravity", default=None, help="Gravity vector X,Y,Z in frame {0} for this run.")
@click.option(
    "--csv", "csv_path", default=None, type=click.Path(dir_okay=False, path_type=str), help="Write samples to OUT.csv."
)
@click.option(
    "--plot",
    "plot_path",
    default=None,
    type=click.Path(dir_okay=False, path_type=str),
    help="Plot to OUT.png (needs matplotlib).",
)
@click.option("--quiet", is_flag=True, help="No progress on stderr.")
def simulate(
    file,
    q0,
    qd0,
    tau_text,
    tau_file,
    duration,
    dt,
    method,
    old_method,
    every,
    deg,
    sets,
    gravity,
    csv_path,
    plot_path,
    quiet,
) -> None:
    """Simulate robot FILE from rest or a given state under constant or tabulated torques (6.115-6.117).

    By default: from q = 0 at rest, no torque (the arm falls under gravity), for 1 s. Runtime
    parameters take their defaults; symbolic ones need --set NAME=VALUE.
    """
    from .simulation import simulate as run_simulation

    method = _integrator(method, old_method, quiet)
    _check_simulate_options(file, tau_text, tau_file, duration, dt, every, csv_path, plot_path)
    robot = _simulated_robot(file, sets, gravity)
    q, qd, q_scale, v_scale, revolute = _start_state(robot, q0, qd0, deg, method)
    tau = _torques(robot, tau_text, tau_file, duration)
    progress = _progress_echo(robot.name, quiet)
    try:
        result = run_simulation(robot, q * q_scale, qd * v_scale, tau, duration, dt, method, every, progress=progress)
    except SymdynError as exc:  # a run's own errors (it diverged, stiffened) name the description
        if exc.file is not None:
            raise
        raise SymdynError(file, exc.path, exc.message) from None
    click.echo(
        f"{robot.name}: {method}, dt = {dt:g} s, {len(result.t)} samples over {duration:g} s; "
        f"energy {result.energy[0]:.6g} J -> {result.energy[-1]:.6g} J"
    )
    last = result.q[-1] / q_scale
    click.echo(f"final q = [{', '.join(f'{v:.6g}' for v in last)}]{' (deg)' if deg else ''}")
    _write_simulation(result, csv_path, plot_path, deg, revolute, f"{robot.name}: {method}, dt = {dt:g} s")


def _integrator(method: str, old_method: str | None, quiet: bool) -> str:
    """The time integrator: --integrator, or the deprecated --method (said, unless --quiet), which must agree."""
    if old_method is not None:  # the old name of --integrator
        if method != "rk4" and method != old_method:
            raise click.BadParameter(
                f"--method {old_method} and --integrator {method} disagree; give --integrator only",
                param_hint="'--integrator'",
            )
        method = old_method
        if not quiet:
            click.echo("symdyn: simulate --method is deprecated: use --integrator", err=True)
    return method


def _check_simulate_options(file, tau_text, tau_file, duration, dt, every, csv_path, plot_path) -> None:
    """The usage errors, before any work: --tau with --tau-file, the times, the output files
    (two different files, none over an input), matplotlib for --plot."""
    from .codegen.files import check_output_file, same_file
    from .simulation import check_times

    if tau_text is not None and tau_file is not None:
        raise click.UsageError("give at most one of --tau and --tau-file")
    try:  # bad option values are usage errors, before any work
        check_times(duration, dt, every)
    except SymdynError as exc:
        raise click.BadParameter(exc.message, param_hint=f"'--{exc.path}'") from None
    if (
        csv_path
        and plot_path
        and (Path(csv_path).absolute() == Path(plot_path).absolute() or same_file(csv_path, plot_path))
    ):
        raise click.UsageError(f"--csv and --plot name the same file ({csv_path})")
    for path, option in ((csv_path, "--csv"), (plot_path, "--plot")):
        if path:
            check_output_file(path, [file, tau_file], option)
    if plot_path:
        from .simulation.plots import require_matplotlib

        require_matplotlib()  # fail before the run, with the install hint


def _simulated_robot(file: str, sets, gravity: str | None) -> Robot:
    """The robot of FILE with this run's --set NAME=VALUE parameters and --gravity X,Y,Z."""
    from .simulation import with_overrides

    robot = _load(file, False)
    overrides = {}
    for item in sets:
        name, sep, value = item.partition("=")
        if not sep or not name.strip() or not value.strip():
            raise click.BadParameter(f"needs NAME=VALUE, got {item!r}", param_hint="'--set'")
        numbers = _floats(value, "--set")
        if len(numbers) != 1:
            raise click.BadParameter(f"{name.strip()} needs one number, got {value!r}", param_hint="'--set'")
        overrides[name.strip()] = numbers[0]
    g = _floats(gravity, "--gravity")
    if g is not None and len(g) != 3:
        raise click.BadParameter(f"needs 3 components X,Y,Z, got {len(g)}", param_hint="'--gravity'")
    return with_overrides(robot, overrides, g)


def _start_state(
    robot: Robot, q0: str | None, qd0: str | None, deg: bool, method: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(q, qd, q_scale, v_scale, revolute): the initial state as given (--q0, --qd0; one value per
    entry of q and qd, a floating base's quaternion unit, its integrator euler or rk4), the factors
    to SI of its entries (--deg: the joints' angles) and which joints are revolute."""
    n = robot.nv  # the rates and torques: one per joint, and the base's six on a floating base
    revolute = np.array([robot.links[i].revolute for i in robot.coordinate_links])  # a mimic joint is no coordinate
    floating = robot.is_floating
    # --deg: the joints' angles (a floating base's position, quaternion and twist stay SI)
    scale = np.where(revolute & deg, np.pi / 180, 1.0)
    q_scale = np.concatenate([np.ones(7), scale]) if floating else scale
    v_scale = np.concatenate([np.ones(6), scale]) if floating else scale
    neutral = np.zeros(robot.nq)
    if floating:
        neutral[6] = 1.0  # the base at the origin, the identity quaternion (x, y, z, w) = (0, 0, 0, 1)
    q = np.array(_floats(q0, "--q0")) if q0 else neutral
    qd = np.array(_floats(qd0, "--qd0")) if qd0 else np.zeros(n)
    what = (
        (
            "NQ = 7 + joints: base x, y, z, quaternion qx, qy, qz, qw, then the joints",
            "NV = 6 + joints: the base's twist vx, vy, vz, wx, wy, wz in its frame, then the joint rates",
        )
        if floating
        else ("one per joint", "one per joint")
    )
    for name, v, size, how in (("--q0", q, robot.nq, what[0]), ("--qd0", qd, n, what[1])):
        if v.shape != (size,):
            raise click.BadParameter(f"needs {size} values ({how}), got {v.size}", param_hint=f"'{name}'")
    if floating and not abs(float(np.linalg.norm(q[3:7])) - 1.0) <= 1e-6:
        raise click.BadParameter(
            f"the base quaternion q0[3:7] = {q[3:7].tolist()} must be unit (norm {np.linalg.norm(q[3:7]):.6g})",
            param_hint="'--q0'",
        )
    if floating and method == "rk45":
        raise click.BadParameter(
            "a floating base is integrated on its manifold by euler or rk4", param_hint="'--integrator'"
        )
    return q, qd, q_scale, v_scale, revolute


def _torques(robot: Robot, tau_text: str | None, tau_file: str | None, duration: float):
    """The torques: a table of --tau-file interpolated (warnings when it does not cover the run),
    or a constant --tau (default 0), one per entry of qd."""
    n = robot.nv
    if tau_file:
        from .simulation.table import interpolator, read_torque_table

        table = read_torque_table(tau_file, n)
        if table[0, 0] > 0:
            click.echo(
                f"{tau_file}: warning: the table starts at t = {table[0, 0]:g} s, after the start of the run: its "
                "first row is held before",
                err=True,
            )
        if table[-1, 0] < duration:
            click.echo(
                f"{tau_file}: warning: the table ends at t = {table[-1, 0]:g} s, before the end of the run "
                f"({duration:g} s): its last row is held",
                err=True,
            )
        return interpolator(table)
    tau = np.array(_floats(tau_text, "--tau")) if tau_text else np.zeros(n)
    if tau.shape != (n,):
        how = (
            "the wrench on the base, force then moment in its frame, then one per joint"
            if robot.is_floating
            else "one per joint"
        )
        raise click.BadParameter(f"needs {n} values ({how}), got {tau.size}", param_hint="'--tau'")
    return tau


def _progress_echo(name: str, quiet: bool):
    """The run's progress on stderr (unless ``quiet``): after 2 s, every tenth of the run and its
    end (once a run has shown any)."""
    import time

    start = time.perf_counter()
    shown = {"any": False, "last": ""}

    def progress(fraction: float) -> None:  # after 2 s, every tenth of the run and its end (once a run has shown any)
        text = f"{fraction * 100:.0f}%"
        if (
            not quiet
            and text != shown["last"]
            and (time.perf_counter() - start > 2.0 or (shown["any"] and fraction >= 1.0))
        ):
            click.echo(f"{name}: simulated {text}", err=True)
            shown.update(any=True, last=text)

    return progress


def _write_simulation(
    result, csv_path: str | None, plot_path: str | None, deg: bool, revolute: np.ndarray, title: str
) -> None:
    """The samples (--csv) and the plot (--plot), both made, then written together."""
    import io

    from .codegen.files import write_all_atomic

    outputs: dict[Path, str | bytes] = {}  # both made, then written together
    if csv_path:
        buf = io.StringIO()
        np.savetxt(buf, result.table(), delimiter=",", header=",".join(result.columns()), comments="", fmt="%.17g")
        outputs[Path(csv_path)] = buf.getvalue()
    if plot_path:
        from .simulation.plots import simulation_png

        outputs[Path(plot_path)] = simulation_png(result, deg=deg, revolute=list(revolute), title=title)
    write_all_atomic(outputs)
    for path in outputs:
        click.echo(f"wrote {path}")


def _lock_option(items: tuple[str, ...]) -> dict[str, float]:
    from .description.expressions import ExpressionError, parse_expression

    locks: dict[str, float] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name or not value.strip():
            raise click.BadParameter(f"needs JOINT=VALUE, got {item!r}", param_hint="--lock")
        try:
            number = parse_expression(value.strip(), {})
        except ExpressionError as exc:
            raise click.BadParameter(f"{name}: {exc}", param_hint="--lock") from None
        if not number.is_number or not number.is_real:
            raise click.BadParameter(f"{name}: the value must be a number, got {value!r}", param_hint="--lock")
        if name in locks:
            raise click.BadParameter(f"joint {name!r} is locked twice", param_hint="--lock")
        locks[name] = float(number)
    return locks


@cli.command("import-urdf")
@click.argument("urdf", type=click.Path(dir_okay=False, path_type=str))
@click.option(
    "--base",
    default=None,
    help="Base link (default: the root link). Joints above it are ignored; its orientation sets gravity.",
)
@click.option("--tip", default=None, help="Tip link (default: the end of the unique chain of moving joints).")
@click.option(
    "--lock",
    "locks",
    multiple=True,
    metavar="JOINT=VALUE",
    help="Lock a joint off the chain at VALUE (rad or m; default 0; repeatable). Joints off the chain are locked and "
    "their bodies merged.",
)
@click.option("--drop", "drops", multiple=True, metavar="LINK", help="Leave the subtree at LINK out (repeatable).")
@click.option(
    "--task",
    default=None,
    metavar="COMPONENTS",
    help="Cartesian task in the tool frame, e.g. vx,vy,vz,wx,wy,wz (one per joint).",
)
@click.option(
    "-o",
    "--output",
    "out",
    default=None,
    type=click.Path(dir_okay=False, path_type=str),
    help="Write robots/NAME.yaml (default: stdout).",
)
@click.option("--symbolic", is_flag=True, help="Masses, centres of mass and inertias as declared symbolic parameters.")
@click.option("--name", default=None, help="Robot name (default: the URDF's, made a C identifier).")
@click.option(
    "--tolerance",
    default=None,
    type=_Finite(0, 0.1, max_open=True),
    metavar="RAD",
    help="Written as the description's 'tolerance': the URDF's angles within RAD of a multiple of pi/2 (1.5708 for "
    "pi/2), axis components and rotations within it of exact ones are taken as exact.",
)
@click.option(
    "--tree",
    is_flag=True,
    help="Import the whole tree: every moving joint below --base is a coordinate, except --lock'ed ones "
    "(hands, dual arms).",
)
@click.option(
    "--frames",
    "frame_links",
    default=None,
    metavar="LINK,...",
    help="With --tree: the links made operational frames (default: the tree's leaves: fingertips, feet, tool links).",
)
@click.option(
    "--floating",
    is_flag=True,
    help="With --tree: the base link (the root, or --base) becomes a floating base joined to the world "
    "by a free-flyer (quadrupeds, humanoids), the links fixed to it merged into it.",
)
@click.option(
    "--list",
    "listing",
    is_flag=True,
    help="Print the tree (links, masses, joints, axes, limits, mimic relations, leaves) and write nothing.",
)
def import_urdf_command(
    urdf: str,
    base: str | None,
    tip: str | None,
    locks: tuple[str, ...],
    drops: tuple[str, ...],
    task: str | None,
    out: str | None,
    symbolic: bool,
    name: str | None,
    tolerance: float | None,
    tree: bool,
    frame_links: str | None,
    floating: bool,
    listing: bool,
) -> None:
    """Import a URDF robot as a symdyn description (convention: urdf).

    The chain from --base to --tip moves; every other joint below the base is locked (at 0,
    its --lock value, or its mimic leader's) and the bodies it carries are merged into the
    chain link they hang from, unless --drop leaves them out. With --tree every moving joint
    below the base moves (in Pinocchio's order), and the tree's leaves (or --frames) become
    operational frames. Prints what it took, locked, merged, dropped and ignored; --list prints
    the tree instead.
    """
    if listing:
        from .importers.urdf import list_urdf

        click.echo(list_urdf(urdf, base=base), nl=False)
        return
    from .codegen.files import check_output_file, write_atomic
    from .importers.urdf import read_urdf, where_in_urdf

    components = _comma_list(task, "--task") if task is not None else None
    if components is not None:
        from .description.schema import TASK_COMPONENTS

        unknown = [c for c in components if c not in TASK_COMPONENTS]
        if unknown:
            raise click.BadParameter(
                f"unknown component {unknown[0]!r} (allowed: {', '.join(TASK_COMPONENTS)})", param_hint="'--task'"
            )
    if name is not None and not name.strip():
        raise click.BadParameter("an empty name (leave --name out for the URDF's robot name)", param_hint="'--name'")
    if out is not None:
        check_output_file(out, [urdf])
    frames = _comma_list(frame_links, "--frames") if frame_links is not None else None
    result = read_urdf(
        urdf,
        base=base,
        tip=tip,
        lock=_lock_option(locks),
        drop=list(drops),
        task=components,
        symbolic=symbolic,
        name=name,
        tolerance=tolerance,
        tree=tree,
        frames=frames,
        floating=floating,
    )
    for w in result.warnings:
        click.echo(f"{urdf}: warning: {w}", err=True)
    try:  # what the description check finds is reported against the URDF's elements
        robot = load_robot(result.text)
    except SymdynError as exc:
        raise SymdynError(urdf, where_in_urdf(result, exc.path), exc.message) from None
    for w in robot.warnings:
        where = where_in_urdf(result, w.path)
        click.echo(f"{urdf}: {where}: warning: {w.message}" if where else f"{urdf}: warning: {w.message}", err=True)
    to_stdout = out is None
    if to_stdout:
        click.echo(result.text, nl=False)
    else:
        write_atomic(Path(out), result.text)
        click.echo(f"wrote {out}")
    for line in result.summary:
        click.echo(line, err=to_stdout)


@cli.command()
@click.argument("file", type=click.Path(dir_okay=True, path_type=str))
@click.option("--latex", "as_latex", is_flag=True, help="Print the base parameters as a LaTeX align environment.")
def regressor(file: str, as_latex: bool) -> None:
    """Print the base parameters of robot FILE: tau = Yb(q, qd, qdd) pb.

    pi holds, per link, m, mx, my, mz (first moments m*com) and Ixx, Ixy, Ixz, Iyy, Iyz, Izz
    (inertia tensor about the link-frame origin), then fv, fc per joint; each base parameter
    is a combination of them (Gautier's QR method, stated exactly where possible).
    """
    from .derive import derive
    from .identification import latex_name

    robot = _load(file, False)
    if robot.is_floating:
        raise SymdynError(
            file,
            "base",
            "the regressor of a floating base is not derived yet (its base body's parameters are not in it)",
        )
    R = derive(robot, cartesian="composed").identification
    n = robot.dof
    how = "exact" if R.exact else "coefficients from double precision (URDF rotations or oblique axes)"
    if as_latex:
        import sympy as sp

        names = {s: latex_name(s) for s in R.parameters}
        click.echo(r"\begin{align*}")
        for k, e in enumerate(R.base_parameters):
            end = r" \\" if k + 1 < R.p else ""
            click.echo(rf"  \pi_{{b,{k + 1}}} &= {sp.latex(e, symbol_names=names)}{end}")
        click.echo(r"\end{align*}")
        return
    extra = len(R.parameters) - 12 * n
    drives = f", {extra} drive-train (armature, negative Coulomb level)" if extra else ""
    click.echo(
        f"{robot.name}: {R.p} base parameters of {len(R.parameters)} (10 inertial per link, 2 friction per "
        f"joint{drives}); {how}"
    )
    values = R.base_values
    width = len(str(R.p))
    for k, (e, v) in enumerate(zip(R.base_parameters, values)):
        shown = f"{float(v):.6g}" if getattr(v, "is_number", False) else str(v)
        click.echo(f"  pb{k + 1:<{width}} = {e}    [{shown}]")


@cli.command()
@click.argument("equations", type=click.Path(dir_okay=False, path_type=str))
@click.option(
    "--robot",
    "robot_file",
    default=None,
    type=click.Path(dir_okay=False, path_type=str),
    help="Also compare each tau_i with the one derived for this description.",
)
@click.option(
    "--rename", default=None, help="NAME=ROBOTNAME,... (e.g. theta1=q1,d2=q2: rates and accelerations follow)."
)
@click.option(
    "--json", "as_json", is_flag=True, help="Findings as a JSON list of {equation, term, kind, found, expected}."
)
@click.option(
    "--what",
    default="tau",
    show_default=True,
    help="The equations the file must give, comma-separated: tau, M (entries MIJ, i <= j), V, G.",
)
def grade(equations: str, robot_file: str | None, rename: str | None, as_json: bool, what: str) -> None:
    """Find the wrong terms of hand-derived equations in EQUATIONS (Exercise 6.14 and homework).

    Every additive term must have the units of its joint's generalised force (kg m^2/s^2 or
    kg m/s^2), angles must be dimensionless and sums must add like units; with --robot, each
    tau_i is also compared term by term with symdyn's derivation. Every equation --what asks
    for must be in the file. Exit 0: nothing wrong (one line says what was checked);
    3: findings; 1: bad input; 2: usage.
    """
    from .grade import grading, report
    from .inputs import read_limited

    raw = read_limited(equations, 1_000_000, "equation file")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise SymdynError(equations, "", "not valid UTF-8 text") from None
    mapping = {}
    if rename:
        for item in _comma_list(rename, "--rename"):
            old, sep, new = item.partition("=")
            if not sep or not old.strip() or not new.strip():
                raise click.UsageError(f"--rename: expected NAME=ROBOTNAME, got {item!r}")
            mapping[old.strip()] = new.strip()
    from .grade import KINDS

    kinds = tuple(dict.fromkeys(_comma_list(what, "--what")))
    unknown = [k for k in kinds if k not in KINDS]
    if unknown:
        raise click.BadParameter(f"unknown kind {unknown[0]!r} (choose from {', '.join(KINDS)})", param_hint="'--what'")
    robot = _load(robot_file, False) if robot_file else None
    if robot is not None and robot.is_floating:
        raise SymdynError(
            robot_file, "base", "grading is for fixed-base arms (the chapter's): a floating base is not graded"
        )
    result = grading(text, equations, robot=robot, rename=mapping, what=kinds)
    if result.findings or as_json:
        click.echo(report(result.findings, as_json), nl=False)
    else:
        click.echo(result.verdict())
    if result.findings:
        sys.exit(3)


def _quiet_stdout() -> None:
    """Point stdout at /dev/null, so that nothing more is written to the closed pipe (Python's own
    flush at exit would report it)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):
        pass


def main() -> None:
    """Console entry point: map errors to one line and exit codes (0 ok, 1 bad input or a failure,
    2 usage, 3 grade's findings, 130 interrupted, 141 the reader of the output went away)."""
    try:
        cli.main(standalone_mode=False, prog_name="symdyn")
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)
    except click.UsageError as exc:
        exc.show()
        sys.exit(2)
    except click.Abort as exc:
        if isinstance(exc.__cause__ or exc.__context__, KeyboardInterrupt):  # click turns Ctrl-C into Abort
            click.echo("symdyn: interrupted", err=True)
            sys.exit(130)
        click.echo("symdyn: aborted", err=True)
        sys.exit(1)
    except SymdynError as exc:
        click.echo(str(exc), err=True)
        sys.exit(1)
    except KeyboardInterrupt:
        click.echo("symdyn: interrupted", err=True)
        sys.exit(130)
    except (
        _ClosedPipe,
        BrokenPipeError,
    ):  # the reader went away (| head): end quietly, as a program killed by SIGPIPE does
        _quiet_stdout()
        sys.exit(141)
    except Exception as exc:  # never a traceback for users; SYMDYN_DEBUG=1 shows it
        if os.environ.get("SYMDYN_DEBUG"):
            raise
        click.echo(
            f"symdyn: internal error: {type(exc).__name__}: {exc} (set SYMDYN_DEBUG=1 for a traceback)", err=True
        )
        sys.exit(1)


if __name__ == "__main__":  # pragma: no cover
    main()
