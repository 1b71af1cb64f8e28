"""The operation counts of the header comment, report.json and `symdyn count` are the arithmetic that
executes: every emitted function is run once in C++ with NAME_REAL set to a scalar type that counts
its operations (helpers, loops and the singularity tests included), and the tally must equal
FunctionSpec.ops(). Independent of the counting code: it counts what the compiled program does."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest
from support.shared import ALL_ROBOTS, generated, robot

from symdyn.verify import check as CHK

pytestmark = pytest.mark.compiler

COUNTED = r"""
#include <cmath>
#include <cstdio>

namespace tally {
long mul, add, div, sin_, cos_, tan_, sqrt_, fabs_, pow_, sign_;
struct Counted {
    double v;
    Counted(double x = 0) : v(x) {}
};
inline Counted operator+(Counted a, Counted b) { ++add; return a.v + b.v; }
inline Counted operator-(Counted a, Counted b) { ++add; return a.v - b.v; }
inline Counted operator*(Counted a, Counted b) { ++mul; return a.v * b.v; }
inline Counted operator/(Counted a, Counted b) { ++div; return a.v / b.v; }
inline Counted operator-(Counted a) { return -a.v; }
inline Counted &operator+=(Counted &a, Counted b) { return a = a + b; }
inline Counted &operator-=(Counted &a, Counted b) { return a = a - b; }
inline Counted &operator*=(Counted &a, Counted b) { return a = a * b; }
inline Counted &operator/=(Counted &a, Counted b) { return a = a / b; }
inline bool operator<(Counted a, Counted b) { return a.v < b.v; }
inline bool operator>(Counted a, Counted b) { return a.v > b.v; }
inline bool operator<=(Counted a, Counted b) { return a.v <= b.v; }
inline bool operator>=(Counted a, Counted b) { return a.v >= b.v; }
inline bool operator==(Counted a, Counted b) { return a.v == b.v; }
inline bool operator!=(Counted a, Counted b) { return a.v != b.v; }
inline Counted sin(Counted a) { ++sin_; return std::sin(a.v); }
inline Counted cos(Counted a) { ++cos_; return std::cos(a.v); }
inline Counted tan(Counted a) { ++tan_; return std::tan(a.v); }
inline Counted sqrt(Counted a) { ++sqrt_; return std::sqrt(a.v); }
inline Counted fabs(Counted a) { ++fabs_; return std::fabs(a.v); }
inline Counted pow(Counted a, Counted b) { ++pow_; return std::pow(a.v, b.v); }
inline Counted sign(Counted a) { ++sign_; return (a.v > 0) - (a.v < 0); }
inline bool isfinite(Counted a) { return std::isfinite(a.v); }
void reset() { mul = add = div = sin_ = cos_ = tan_ = sqrt_ = fabs_ = pow_ = sign_ = 0; }
void report(const char *name, int status) {
    std::printf("%s %d %ld %ld %ld sin=%ld cos=%ld tan=%ld sqrt=%ld fabs=%ld pow=%ld sign=%ld\n", name, status,
                mul, add, div, sin_, cos_, tan_, sqrt_, fabs_, pow_, sign_);
}
}  // namespace tally
"""


def _driver(name: str, gen, values: dict[str, float], rng) -> str:
    NAME = name.upper()
    r = robot(name)
    params = [p.name for p in r.parameters if p.kind != "constant"]
    lines = [f"#define {NAME}_REAL tally::Counted", COUNTED, f'#include "{name}_dynamics.h"', "int main(void)", "{"]
    if params:
        lines.append(f"    {name}_params p = {name}_params_default();")
        lines += [f"    p.{k} = {values[k]!r};" for k in params]
    for spec in gen.specs:
        lines.append("    {")
        args = []
        for a in spec.inputs:
            data = ", ".join(repr(float(x)) for x in rng.uniform(-1.0, 1.0, a.size))
            lines.append(f"        {name}_real {a.name}[{a.size}] = {{{data}}};")
            args.append(a.name)
        for a in spec.outputs:
            lines.append(f"        {name}_real {a.name}[{max(a.size, 1)}];")
        call_args = args + (["&p"] if params and _takes_params(gen, spec) else []) + [a.name for a in spec.outputs]
        lines.append("        tally::reset();")
        call = f"{name}_{spec.name}({', '.join(call_args)})"
        lines.append(f"        int status = {call if spec.status else '(' + call + ', 0)'};")
        lines.append(f'        tally::report("{spec.name}", status);')
        lines.append("    }")
    lines += ["    return 0;", "}"]
    return "\n".join(lines) + "\n"


def _takes_params(gen, spec) -> bool:
    header = gen.texts[f"{gen.robot.name}_dynamics.h"]
    start = header.index(f"static inline {'int' if spec.status else 'void'} {gen.robot.name}_{spec.name}(")
    return f"const {gen.robot.name}_params *p" in header[start : header.index(")", start)]


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_counts_are_the_arithmetic_that_executes(name, tmp_path):
    cxx = CHK.find_compiler(cxx=True)
    if cxx is None:
        pytest.skip("no C++ compiler")
    gen, header, _ = generated(name)
    r = robot(name)
    rng = np.random.default_rng(7)
    values = {p.name: float(p.value) if p.value is not None else 1.0 for p in r.parameters}
    src = tmp_path / "count.cpp"
    src.write_text(_driver(name, gen, values, rng))
    exe = tmp_path / "count"
    done = subprocess.run(
        [cxx, "-std=c++17", "-O0", "-w", f"-I{header.parent}", str(src), "-o", str(exe)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120, check=True)
    executed = {}
    for line in run.stdout.splitlines():
        fname, status, mul, add, div, *calls = line.split()
        counts = {k: int(v) for k, v in (c.split("=") for c in calls) if int(v)}
        executed[fname] = (int(status), {"mul": int(mul), "add": int(add), "div": int(div), "calls": counts})
    assert set(executed) == {s.name for s in gen.specs}
    for spec in gen.specs:
        status, got = executed[spec.name]
        assert status == 0, f"{spec.name}: status {status} at a random state (the count covers the whole path)"
        c = spec.ops()
        assert got == {"mul": c.mul, "add": c.add, "div": c.div, "calls": dict(sorted(c.calls.items()))}, spec.name
