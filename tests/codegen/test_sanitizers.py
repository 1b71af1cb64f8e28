"""Every generated C function of every shipped robot under AddressSanitizer and UndefinedBehavior-
Sanitizer (issue 16): a driver calls each function at seeded random states, at the robots' own
singular configurations (q = 0 puts many arms there) and with non-finite inputs, compiled with
``-fsanitize=address,undefined -fno-sanitize-recover=all``; any report fails the run.
Slow (every robot's header is derived and compiled): the CI profile runs it."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest
from support.shared import SHIPPED, generated, robot

from symdyn.verify import check as CHK

pytestmark = [pytest.mark.slow, pytest.mark.compiler]


def _literal(x: float) -> str:
    if np.isnan(x):
        return "NAN"
    if np.isinf(x):
        return "INFINITY" if x > 0 else "-INFINITY"
    return repr(float(x))


def _driver(name: str, specs, with_params: bool, states: np.ndarray) -> str:
    """A C program calling every function on every state (each input array a window of it)."""
    count, width = states.shape
    rows = ",\n".join("        {" + ", ".join(_literal(x) for x in row) + "}" for row in states)
    body = []
    for spec in specs:
        body.append("        {")
        args = []
        for k, a in enumerate(spec.inputs):
            body.append(f"            {name}_real in{k}[{max(a.size, 1)}];")
            body.append(f"            for (j = 0; j < {a.size}; ++j) in{k}[j] = states[s][(j + {3 * k}) % {width}];")
            args.append(f"in{k}")
        outs = []
        for k, a in enumerate(spec.outputs):
            body.append(f"            {name}_real out{k}[{max(a.size, 1)}];")
            outs.append(f"out{k}")
        call = f"{name}_{spec.name}({', '.join(args + (['&p'] if with_params else []) + outs)})"
        body.append(f"            {'status += ' if spec.status else ''}{call};")
        for k, a in enumerate(spec.outputs):  # read every output: uninitialised reads would show
            body.append(f"            for (j = 0; j < {a.size}; ++j) sink += out{k}[j] == out{k}[j] ? 0.0 : 1.0;")
        body.append("        }")
    params = f"    {name}_params p = {name}_params_default();\n" if with_params else ""
    return (
        f'#include <stdio.h>\n#include <math.h>\n#include "{name}_dynamics.h"\n\nint main(void)\n{{\n'
        f"    static const double states[{count}][{width}] = {{\n{rows}\n    }};\n"
        f"    double sink = 0;\n    int s, j, status = 0;\n{params}"
        f"    for (s = 0; s < {count}; ++s) {{\n" + "\n".join(body) + "\n    }\n"
        '    printf("%d %g\\n", status, sink);\n    return 0;\n}\n'
    )


@pytest.mark.parametrize("name", SHIPPED)
def test_generated_c_is_clean_under_sanitizers(name, tmp_path):
    cc = CHK.find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    gen, header, _ = generated(name)
    r = robot(name)
    with_params = any(p.kind != "constant" for p in r.parameters)
    rng = np.random.default_rng(16)
    width = max(6, max(a.size for s in gen.specs for a in s.inputs))
    states = rng.uniform(-3, 3, (12, width))
    states[0] = 0.0  # q = 0: singular for many arms (wrist, stretched elbow)
    states[1, ::2] = np.pi
    states[2, 1] = np.nan  # non-finite inputs: status 2 / NaN outputs, never undefined behaviour
    states[3, 0] = np.inf
    states[4] = 1e200
    src = tmp_path / "drive.c"
    src.write_text(_driver(name, gen.specs, with_params, states))
    exe = tmp_path / "drive"
    done = subprocess.run(
        [
            cc,
            "-std=c99",
            "-O1",
            "-g",
            "-fsanitize=address,undefined",
            "-fno-sanitize-recover=all",
            "-fno-omit-frame-pointer",
            f"-I{header.parent}",
            str(src),
            "-o",
            str(exe),
            "-lm",
        ],
        capture_output=True,
        text=True,
    )
    if done.returncode != 0 and "asan" in done.stderr.lower() and "cannot find" in done.stderr.lower():
        pytest.skip("the compiler's sanitizer runtime is not installed")
    assert done.returncode == 0, done.stderr[-3000:]
    run = subprocess.run(
        [str(exe)],
        capture_output=True,
        text=True,
        timeout=300,
        env={"ASAN_OPTIONS": "detect_leaks=1:abort_on_error=0", "UBSAN_OPTIONS": "print_stacktrace=1"},
    )
    assert run.returncode == 0 and "runtime error" not in run.stderr and "ERROR: AddressSanitizer" not in run.stderr, (
        run.stderr[-3000:]
    )
