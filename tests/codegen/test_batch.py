"""The C header's batch functions (NAME_<function>_batch, issue 31): n states in one call, a
vectorised kernel over NAME_BATCH_LANES states at a time, the rest and any block with an angle
beyond the fast trigonometry's range state by state.

Each batch must give the single-state function's values to rounding (at most 1e-15 relative; in
practice bit for bit) and its statuses, for any n (0, fewer than a block, blocks and a remainder),
with states that are not finite and angles out of range inside a block, with 4 or 8 lanes, in
float, for a robot with runtime parameters and for a floating base."""

from __future__ import annotations

import subprocess

import pytest
from support.shared import ROOT

import symdyn
from symdyn.codegen.emit import build
from symdyn.codegen.functions import BATCHED
from symdyn.verify import check as CHK

#: A C program comparing every batch function of a header with n calls of its single function:
#: prints "name max-relative-difference statuses-equal" per function.
#: A backslash ending a line (here and in _CHECKS) joins it to the next: no newline in the text.
_PROGRAM = """
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "HEADER"
typedef NAME_real real;
enum { NQ = UNAME_NQ, NV = UNAME_NV, MAXN = 37 };
static real q[MAXN * NQ], qd[MAXN * NV], x3[MAXN * NV];
static real a1[MAXN * NV * NV], a2[MAXN * NV * NV], b1[MAXN * NV * NV], \
b2[MAXN * NV * NV], c1[MAXN * NV * NV], c2[MAXN * NV * NV];
static int s1[MAXN], s2[MAXN];
static double worst;
static void rel(const real *x, const real *y, long m)
{
    long i;
    for (i = 0; i < m; ++i) {
        if (isnan(x[i]) != isnan(y[i])) { worst = INFINITY; return; }
        if (!isnan(x[i])) { double d = fabs((double)x[i] - (double)y[i]) / fmax(1.0, fabs((double)x[i])); \
if (d > worst) worst = d; }
    }
}
static int same(int n) { int k, ok = 1; for (k = 0; k < n; ++k) ok &= s1[k] == s2[k]; return ok; }
static real uniform(double w) { return (real)(w * (2.0 * rand() / RAND_MAX - 1)); }
int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 0, k, i;
    PARAMS
    srand(7);
    for (k = 0; k < MAXN; ++k) {
        for (i = 0; i < NQ; ++i) q[k * NQ + i] = uniform(2);
        for (i = 0; i < NV; ++i) { qd[k * NV + i] = uniform(2); x3[k * NV + i] = uniform(20); }
        QUATERNION
    }
    q[3 * NQ + NQ - 1] = (real)2e5;     /* an angle beyond the fast trigonometry's range: block 0 state by state */
    qd[10 * NV + 1] = (real)NAN;        /* a state that is not finite in block 1 */
    q[17 * NQ + NQ - 2] = (real)1e-30;  /* a tiny angle */
    CHECKS
    if (n < 0)  /* every array and helper used whichever functions are checked */
        printf("%g %d %d\\n", (double)(b1[0] + b2[0] + c1[0] + c2[0]), s1[0] + s2[0], same(0));
    return 0;
}
"""

_CHECKS = {
    "inverse_dynamics": """worst = 0; NAME_inverse_dynamics_batch(n, q, qd, x3, P a2);
    for (k = 0; k < n; ++k) NAME_inverse_dynamics(q + k * NQ, qd + k * NV, x3 + k * NV, P a1 + k * NV);
    rel(a1, a2, (long)n * NV); printf("inverse_dynamics %g 1\\n", worst);""",
    "mass_matrix": """worst = 0; NAME_mass_matrix_batch(n, q, P a2);
    for (k = 0; k < n; ++k) NAME_mass_matrix(q + k * NQ, P a1 + k * NV * NV);
    rel(a1, a2, (long)n * NV * NV); printf("mass_matrix %g 1\\n", worst);""",
    "forward_dynamics": """worst = 0; NAME_forward_dynamics_batch(n, q, qd, x3, P a2, s2);
    for (k = 0; k < n; ++k) s1[k] = NAME_forward_dynamics(q + k * NQ, qd + k * NV, x3 + k * NV, P a1 + k * NV);
    rel(a1, a2, (long)n * NV); printf("forward_dynamics %g %d\\n", worst, same(n));""",
    "inverse_dynamics_derivatives": """worst = 0; NAME_inverse_dynamics_derivatives_batch(n, q, qd, x3, P a2, b2);
    for (k = 0; k < n; ++k) NAME_inverse_dynamics_derivatives(q + k * NQ, qd + k * NV, x3 + k * NV, \
P a1 + k * NV * NV, b1 + k * NV * NV);
    rel(a1, a2, (long)n * NV * NV); rel(b1, b2, (long)n * NV * NV); \
printf("inverse_dynamics_derivatives %g 1\\n", worst);""",
    "forward_dynamics_derivatives": """worst = 0; \
NAME_forward_dynamics_derivatives_batch(n, q, qd, x3, P a2, b2, c2, s2);
    for (k = 0; k < n; ++k) s1[k] = NAME_forward_dynamics_derivatives(q + k * NQ, qd + k * NV, x3 + k * NV, \
P a1 + k * NV * NV, b1 + k * NV * NV, c1 + k * NV * NV);
    rel(a1, a2, (long)n * NV * NV); rel(b1, b2, (long)n * NV * NV); rel(c1, c2, (long)n * NV * NV);
    printf("forward_dynamics_derivatives %g %d\\n", worst, same(n));""",
}


def _run(tmp_path, header, name: str, *, params: bool = False, floating: bool = False, defines=(), functions=BATCHED):
    cc = CHK.find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    checks = "\n    ".join(_CHECKS[f] for f in functions)
    src = (
        _PROGRAM.replace("CHECKS", checks)
        .replace("PARAMS", f"const {name}_params pp = {name}_params_default(), *pv = &pp;" if params else "")
        .replace(
            "QUATERNION",
            "{ real m = (real)sqrt((double)(q[k * NQ + 3] * q[k * NQ + 3] + q[k * NQ + 4] * q[k * NQ + 4] + "
            "q[k * NQ + 5] * q[k * NQ + 5] + q[k * NQ + 6] * q[k * NQ + 6])); "
            "for (i = 3; i < 7; ++i) q[k * NQ + i] /= m; }"
            if floating
            else "",
        )
        .replace(" P ", " pv, " if params else " ")
        .replace("HEADER", str(header))
        .replace("UNAME", name.upper())
        .replace("NAME", name)
    )
    tag = "_".join(d.split("=")[0].lower() for d in defines) or "plain"
    path = tmp_path / f"batch_{name}_{tag}.c"
    path.write_text(src)
    exe = tmp_path / f"batch_{name}_{tag}"
    flags = [
        *CHK.C_FLAGS,
        "-O2",
        *(f"-D{d}" for d in defines),
        *(CHK.FLOAT_FLAGS if any("FLOAT" in d for d in defines) else []),
    ]
    if "-pedantic" not in flags:
        flags.append("-pedantic")
    subprocess.run([cc, *flags, str(path), "-o", str(exe), "-lm"], check=True)
    results = {}
    for n in (0, 5, 8, 21, 37):
        for line in subprocess.run([str(exe), str(n)], check=True, capture_output=True, text=True).stdout.splitlines():
            fn, worst, same = line.split()
            results[(fn, n)] = (float(worst), same == "1")
    return results


def _assert_equal(results, tol):
    assert {fn for fn, _ in results} == set(BATCHED) or results
    for (fn, n), (worst, same) in results.items():
        assert worst <= tol, (fn, n, worst)
        assert same, (fn, n, "statuses differ")


def test_batches_equal_single_calls_puma560(tmp_path):
    header = ROOT / "generated" / "puma560" / "puma560_dynamics.h"
    results = _run(tmp_path, header, "puma560")
    assert {fn for fn, _ in results} == set(BATCHED)
    _assert_equal(results, 1e-15)


@pytest.mark.parametrize("define", ["PUMA560_BATCH_LANES=4", "PUMA560_USE_FLOAT", "PUMA560_USE_LIBM_TRIG"])
def test_batches_with_four_lanes_in_float_and_with_libm(tmp_path, define):
    header = ROOT / "generated" / "puma560" / "puma560_dynamics.h"
    _assert_equal(_run(tmp_path, header, "puma560", defines=(define,)), 1e-6 if "FLOAT" in define else 1e-15)


def test_batches_with_runtime_parameters(tmp_path):
    header = ROOT / "generated" / "rp_arm" / "rp_arm_dynamics.h"  # a prismatic joint and runtime parameters
    _assert_equal(_run(tmp_path, header, "rp_arm", params=True), 1e-15)


def test_batches_of_a_floating_base(tmp_path):
    robot = symdyn.load_robot(ROOT / "tests" / "robots" / "floating" / "floating_biped.yaml")
    gen = build(symdyn.derive(robot), targets=("c",), functions=("inverse_dynamics", "mass_matrix", "forward_dynamics"))
    name = robot.name
    header = tmp_path / f"{name}_dynamics.h"
    header.write_text(gen.texts[f"{name}_dynamics.h"])
    _assert_equal(
        _run(tmp_path, header, name, floating=True, functions=("inverse_dynamics", "mass_matrix", "forward_dynamics")),
        1e-15,
    )


def test_a_batch_block_out_of_range_is_done_state_by_state_and_statuses_are_reported(tmp_path):
    """The states of the program above: block 0 has an angle of 2e5 (libm's sine, state by state),
    block 1 a NaN rate (status 2, NaN outputs, the others of the block computed)."""
    header = ROOT / "generated" / "puma560" / "puma560_dynamics.h"
    results = _run(tmp_path, header, "puma560", functions=("forward_dynamics",))
    assert results[("forward_dynamics", 21)] == (0.0, True)


def test_a_batch_kernel_carries_each_varying_entry_of_its_outputs_once():
    """The lane rows of M are its distinct entries that vary by state (its upper triangle without
    the numbers); a mirrored entry is written from its source's row, a number directly."""
    import sympy as sp

    from symdyn.codegen.backends.c import c_context
    from symdyn.codegen.spec import function_specs

    dyn = symdyn.derive(symdyn.load_robot(ROOT / "robots" / "puma560.yaml"))
    spec = next(s for s in function_specs(dyn) if s.name == "mass_matrix")
    (plan,) = c_context(dyn, spec)["lane_plan"]
    n = dyn.dof
    M = dict(spec.program.outputs)["M"]
    varying = [i * n + j for i in range(n) for j in range(i, n) if not sp.sympify(M[i * n + j]).is_number]
    assert plan["rows"] == varying and len(varying) < n * (n + 1) // 2  # PUMA's M has constant entries
    entries = [e for g in plan["groups"] for e in g]
    assert [e["index"] for e in entries] == list(range(n * n)) and all(len(g) <= 4 for g in plan["groups"])
    for e in entries:
        i, j = divmod(e["index"], n)
        source = min(i, j) * n + max(i, j)
        if e["row"] is None:
            assert sp.sympify(M[source]).is_number and e["value"]
        else:
            assert plan["rows"][e["row"]] == source
