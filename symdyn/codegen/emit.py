"""From a derivation to files: build the function specs, render every target, write atomically.

:func:`build` takes a finished :class:`~symdyn.result.Dynamics` (the code generator never
derives); :func:`symdyn.generate` is the whole pipeline, description to files.
"""

from __future__ import annotations

import json
import os
import signal
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from .. import progress
from .._version import __version__
from ..errors import SymdynError
from ..model import Robot
from ..result import Dynamics
from .backends import TARGETS, backend
from .bundle import DEFAULT_BUNDLE, Bundle, bundle_spec, bundles_problem, parse_bundle, with_default
from .files import check_output_directory, ensure_directory, write_directory_atomic
from .printers import ConstantOutOfRange
from .spec import FunctionSpec, function_names, function_specs

__all__ = ["TARGETS", "Generated", "report", "build", "write", "prepare_output", "default_jobs"]

DEFAULT_TARGETS = ("c", "python", "report")


@dataclass
class Generated:
    """What one robot's emission produced."""

    robot: Robot
    dynamics: Dynamics
    specs: list[FunctionSpec]
    texts: dict[str, str]  # file name -> content
    seconds: dict[str, float] = field(default_factory=dict)


def report(dyn: Dynamics, specs: Sequence[FunctionSpec]) -> str:
    """report.json: robot, dof, version, method, structure recovery (tolerance, how many numbers
    were taken as exact, the largest change and where, the joint frames used), op counts per
    function. No timings: the same input gives the same bytes (the stage seconds go to the
    progress on stderr and to ``Generated.seconds``)."""
    functions = {}
    for s in specs:
        c = s.ops().as_dict()
        c["temporaries"] = s.temporaries
        functions[s.name] = c
    data = {
        "robot": dyn.robot.name,
        "dof": dyn.dof,
        "nq": dyn.nq,
        "nv": dyn.nv,
        **({"floating_base": dyn.robot.base.name} if dyn.floating else {}),
        "joints": list(dyn.robot.joint_names),
        "frames": list(dyn.frames),
        "symdyn_version": __version__,
        "method": dyn.method,
        "structure": {**dyn.structure.as_dict(), "joint_frames": dyn.joint_frames},
        "functions": functions,
    }
    return json.dumps(data, indent=2, sort_keys=False) + "\n"


#: (dynamics, targets) of the build the forked workers serve (inherited, never pickled)
_WORK: tuple | None = None
#: functions built in the same task: they share one program
_TOGETHER = (("forward_dynamics", "dynamics_terms", "inverse_dynamics_derivatives", "forward_dynamics_derivatives"),)


def _context_keys(targets: Sequence[str]) -> list[str]:
    """The targets whose function contexts the chosen targets render (cpp renders c's), in registry order."""
    keys = [backend(t).context_key for t in TARGETS if t in targets]
    return [k for k in dict.fromkeys(keys) if k is not None]


def _contexts(dyn: Dynamics, spec: FunctionSpec, keys: Sequence[str]) -> dict[str, dict]:
    return {k: backend(k).context(dyn, spec) for k in keys}


def default_jobs(robot: Robot) -> int:
    """The machine's cores for robots above 4 dof, else 1."""
    return max(1, os.cpu_count() or 1) if robot.dof > 4 else 1


def _worker_init(parent: int | None = None) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    progress.silence()  # the parent reports each finished function
    _die_with_parent(parent)


def _die_with_parent(parent: int | None) -> None:
    """A worker must not outlive a parent killed by SIGKILL (which the parent cannot pass on):
    on Linux the kernel sends it SIGKILL when the parent dies (prctl PR_SET_PDEATHSIG)."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the pool's own clean-up has to do
        return
    if parent is not None and os.getppid() != parent:  # the parent died before the call above
        os._exit(1)


def _build_some(names: tuple[str, ...]) -> list[tuple[FunctionSpec, dict | None]]:
    dyn, targets = _WORK
    keys = _context_keys(targets)
    return [(spec, _contexts(dyn, spec, keys)) for spec in function_specs(dyn, names)]


def _tasks(names: list[str]) -> list[tuple[str, ...]]:
    tasks, seen = [], set()
    for name in names:
        if name in seen:
            continue
        group = next((g for g in _TOGETHER if name in g), (name,))
        group = tuple(g for g in group if g in names)
        seen.update(group)
        tasks.append(group)
    return tasks


def _parallel(dyn: Dynamics, targets: Sequence[str], jobs: int, names: list[str]):
    """Specs and rendering contexts of every function, built by ``jobs`` forked processes.

    A ``multiprocessing`` pool rather than ``concurrent.futures``: on Ctrl-C the pool is
    terminated at once (the workers ignore SIGINT; the parent stops them), which
    ProcessPoolExecutor cannot do cleanly (terminating its workers races its manager thread).
    """
    import multiprocessing as mp

    global _WORK
    tasks = _tasks(names)
    _WORK = (dyn, tuple(targets))
    pool = mp.get_context("fork").Pool(
        processes=min(jobs, len(tasks)), initializer=_worker_init, initargs=(os.getpid(),)
    )
    results = []
    try:
        for chunk in pool.imap_unordered(_build_some, tasks, chunksize=1):  # as each finishes
            results.append(chunk)
            progress.step(", ".join(spec.name for spec, _ in chunk))
        pool.close()
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()
        _WORK = None
    by_name = {spec.name: (spec, ctx) for chunk in results for spec, ctx in chunk}
    ordered = [by_name[name] for name in names]
    return [spec for spec, _ in ordered], [ctx for _, ctx in ordered]


def build(
    dyn: Dynamics,
    *,
    targets: Sequence[str] = DEFAULT_TARGETS,
    jobs: int | None = 1,
    functions: Sequence[str] | None = None,
    bundles: Sequence[Bundle] = (),
    on_target: Callable[[str, dict[str, str]], None] | None = None,
) -> Generated:
    """Render a finished derivation (:func:`symdyn.derive`) in memory: nothing is written.

    Stages and functions are reported to the current progress (:mod:`symdyn.progress`) as
    they end, and their seconds (the derivation's too) kept in ``Generated.seconds``.
    jobs: processes building the functions in parallel (None: :func:`default_jobs`); the
    output is byte-identical for every value.
    functions: build only these functions (default: every one; simulation needs four); the name
    ``all_terms`` in it keeps the default bundle.
    bundles: functions made of others at one state (:mod:`symdyn.codegen.bundle`: a Bundle or its
    text ``"NAME=fn1,fn2"``), emitted after them; their members are built for them whether or not
    ``functions`` names them. The default bundle ``all_terms`` (M, h, G, the frames' Jacobians and
    drifts: :func:`~symdyn.codegen.bundle.default_bundle`) comes first, unless ``functions`` leaves
    it out or a bundle of that name is given.
    on_target(target, texts): called with each target's files as soon as they are rendered, in
    the registry's order (:func:`symdyn.generate` writes them then).
    """
    if not isinstance(dyn, Dynamics):
        raise TypeError(f"build takes a Dynamics (symdyn.derive(robot)), got {type(dyn).__name__}")
    unknown = [t for t in targets if t not in TARGETS]
    if unknown:
        raise ValueError(f"unknown target(s) {', '.join(map(repr, unknown))}; choose from {', '.join(TARGETS)}")
    seconds: dict[str, float] = {}
    bundles = tuple(parse_bundle(b) if isinstance(b, str) else b for b in bundles)  # "NAME=fn1,fn2" or Bundle
    known = function_names(dyn)
    why = bundles_problem(bundles, known)
    if why is not None:
        raise ValueError(why)
    bundles = with_default(bundles, known, functions)
    if functions is not None:
        functions = [f for f in functions if f != DEFAULT_BUNDLE]
    try:
        return _build(dyn, targets, jobs, seconds, functions, bundles, on_target)
    except ConstantOutOfRange as exc:
        raise SymdynError(dyn.robot.source or "<robot>", "", str(exc)) from None


def _build(
    dyn: Dynamics, targets, jobs, seconds, functions=None, bundles: tuple[Bundle, ...] = (), on_target=None
) -> Generated:
    robot = dyn.robot
    seconds.update(dyn.stage_seconds)
    jobs = default_jobs(robot) if jobs is None else max(1, int(jobs))
    if jobs > 1 and "fork" not in _start_methods():
        jobs = 1  # the workers inherit the derivation by fork; elsewhere build in this process
    contexts = None
    wanted = None if functions is None else set(functions)
    known = function_names(dyn)
    emitted = [n for n in known if wanted is None or n in wanted]
    members = {m for b in bundles for m in b.members}
    names = [n for n in known if n in emitted or n in members]  # a bundle's members are built for it
    for target in targets:  # a name a target cannot take is refused before any work
        check = backend(target).check
        if check is not None:
            check(dyn, names)
    tasks = _tasks(names)
    with progress.stage("optimize", total=len(tasks), times=seconds):
        if jobs > 1:
            specs, contexts = _parallel(dyn, targets, jobs, names)  # the workers also print the code
        else:
            built = {}
            for task in tasks:
                built.update((spec.name, spec) for spec in function_specs(dyn, task))
                progress.step(", ".join(task))
            specs = [built[name] for name in names]  # header order
    if contexts is None:
        contexts = [{} for _ in specs]
    if bundles:  # after their members; the members no one asked for are not emitted
        made = [bundle_spec(b, specs) for b in bundles]
        keep = [k for k, s in enumerate(specs) if s.name in emitted]
        specs = [specs[k] for k in keep] + made
        contexts = [contexts[k] for k in keep] + [{} for _ in made]
    texts: dict[str, str] = {}
    for target in TARGETS:  # the registry's order
        if target not in targets:
            continue
        out = backend(target)
        key = out.context_key
        with progress.stage(out.stage, times=seconds):
            if key is not None and any(
                key not in c for c in contexts
            ):  # printed once, in the first stage that needs them
                for spec, c in zip(specs, contexts):
                    c[key] = backend(key).context(dyn, spec)
            made = out.texts(dyn, specs, None if key is None else [c[key] for c in contexts])
        texts.update(made)
        if on_target is not None:
            on_target(target, made)
    return Generated(robot, dyn, specs, texts, seconds)


def write(gen: Generated, out_dir: Path, *, create: bool = True) -> list[Path]:
    """Write ``out_dir/NAME/…`` atomically; returns the files written.

    create: make ``out_dir`` (and parents) when missing; False applies the checks of
    :func:`~symdyn.codegen.files.check_output_directory` (the CLI's ``-o DIR``). Every file is
    staged as a temporary file and renamed into place only when all are written, so a failure
    or Ctrl-C leaves the previous outputs intact and no temporary file behind.
    """
    out_dir = Path(out_dir)
    prepare_output(out_dir, gen.robot.name, create=create)
    return write_directory_atomic(out_dir / gen.robot.name, gen.texts)


def prepare_output(out_dir: Path, name: str, *, create: bool = True) -> None:
    """Check (and create) the output directory before any work: one-line errors."""
    out_dir = Path(out_dir)
    if not create:
        check_output_directory(out_dir)
    ensure_directory(out_dir)
    target = out_dir / name
    if target.exists() and not target.is_dir():
        raise SymdynError(str(target), "", "cannot write outputs: a file is in the way of the output directory")


def _start_methods() -> list[str]:
    import multiprocessing as mp

    return mp.get_all_start_methods()
