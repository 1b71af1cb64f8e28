"""The names of the C, C++ and POSIX standard libraries a robot cannot take, read off this
machine's compilers: ``symdyn/codegen/stdlib_names.py`` is written from it.

* C++: the header opens ``namespace NAME`` at global scope. Every lower-case identifier the
  standard headers (C++17, C, POSIX and Eigen, under -std=c++17 and -std=gnu++17) declare or
  define as a macro is tried as ``namespace NAME { }`` after them, in one translation unit;
  those g++ refuses (functions, types, objects: ``namespace exp`` redeclared) and every
  macro (``linux``, ``errno``) are the collisions, and ``main``, which the including program
  defines.
* C: the header's names are NAME_ followed by its own suffixes (``NAME_real``, ``NAME_REAL``,
  ``NAME_sign``, ``NAME_params``, one per function): a robot whose name makes one of them an
  identifier of the C headers (``itimer``: ``ITIMER_REAL`` of <sys/time.h>) is a collision.

Refresh (needs gcc, g++ and Eigen)::

    .venv/bin/python tests/support/stdlib_names.py --write

The tests (``tests/codegen/test_collisions.py``) recompute both sets and require the committed
ones to hold them.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent

CXX_HEADERS = """algorithm array atomic bitset cassert cctype cerrno cfenv cfloat chrono cinttypes climits clocale cmath
complex condition_variable csetjmp csignal cstdarg cstddef cstdint cstdio cstdlib cstring ctime cwchar cwctype deque
exception fstream functional initializer_list iomanip iostream iterator limits list map memory mutex numeric optional
queue random set sstream stdexcept string thread tuple type_traits unordered_map utility variant vector""".split()
C_HEADERS = """assert.h complex.h ctype.h errno.h fenv.h float.h inttypes.h limits.h locale.h math.h setjmp.h signal.h
stdarg.h stdbool.h stddef.h stdint.h stdio.h stdlib.h string.h time.h wchar.h wctype.h""".split()
#: what a real-time controller includes besides
POSIX_HEADERS = "fcntl.h pthread.h sched.h strings.h sys/mman.h sys/time.h unistd.h".split()
EIGEN_HEADERS = ["Eigen/Core", "Eigen/Dense"]
CXX_STANDARDS = ("c++17", "gnu++17")
C_STANDARDS = ("c99", "gnu99", "gnu11")
#: what every program that includes the header declares at global scope itself
PROGRAM_NAMES = frozenset({"main"})
#: a robot name (symdyn.description.schema.ROBOT_NAME_RE, no leading underscore)
ROBOT = re.compile(r"[a-z][a-z0-9_]*")


def _includes(headers) -> str:
    return "".join(f"#include <{h}>\n" for h in headers)


def _run(cmd, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def _keywords() -> frozenset[str]:
    sys.path.insert(0, str(ROOT))
    from symdyn.description.schema import C_KEYWORDS, CPP_KEYWORDS

    return C_KEYWORDS | CPP_KEYWORDS


def cxx_collisions(cxx: str = "g++", eigen: str = "/usr/include/eigen3") -> set[str]:
    """Robot names whose ``namespace NAME`` does not compile after the standard headers (the
    keywords, which no robot may take, are left out: they would derail the parse)."""
    keywords = _keywords()
    text = _includes(CXX_HEADERS + C_HEADERS + POSIX_HEADERS + EIGEN_HEADERS)
    out: set[str] = set()
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "probe.cpp"
        for std in CXX_STANDARDS:
            flags = [f"-std={std}", "-isystem", eigen]
            src.write_text(text)
            pre = _run([cxx, *flags, "-E", "-P", str(src)], check=True).stdout
            defined = _run([cxx, *flags, "-dM", "-E", str(src)], check=True).stdout
            macros = {m for m in re.findall(r"^#define (\w+)", defined, re.M) if ROBOT.fullmatch(m)}
            names = sorted({t for t in re.findall(r"\b[A-Za-z_]\w*\b", pre) if ROBOT.fullmatch(t)} - macros - keywords)
            head = text.count("\n")
            src.write_text(text + "".join(f"namespace {n} {{ inline int f_() {{ return 0; }} }}\n" for n in names))
            proc = _run([cxx, *flags, "-fsyntax-only", "-fmax-errors=0", str(src)])
            lines = {int(k) for k in re.findall(r"probe\.cpp:(\d+):\d+: error", proc.stderr)}
            out |= (macros - keywords) | {names[k - head - 1] for k in lines if head < k <= head + len(names)}
    return out | PROGRAM_NAMES


def c_suffixes() -> list[str]:
    """The suffixes of the global names of the C and C++ headers, read off their templates:
    ``{{ name }}_real``, ``{{ NAME }}_REAL``, the macros of a ``{% set macros = [...] %}`` list
    (``{{ name }}_{{ m }}``), and one per emitted function (``{{ name }}_{{ f.name }}``)."""
    sys.path.insert(0, str(ROOT))
    from symdyn.codegen.functions import FUNCTIONS

    out: set[str] = set(FUNCTIONS)
    for template in sorted((ROOT / "templates").glob("c*/*.j2")):
        text = re.sub(r"/\*.*?\*/", "", template.read_text(), flags=re.S)  # names in comments are no names
        out |= set(re.findall(r"\{\{ ?(?:name|NAME) ?\}\}_(\w+)", text))
        for listed in re.findall(r"\{% set macros = \[([^\]]*)\] %\}", text):
            out |= set(re.findall(r'"(\w+)"', listed))
    return sorted(out)


def c_collisions(cc: str = "gcc") -> set[str]:
    """Robot names for which one of the C header's names NAME_<suffix> is an identifier of the
    C and POSIX headers."""
    text = _includes(C_HEADERS + POSIX_HEADERS)
    ids: set[str] = set()
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "probe.c"
        src.write_text(text)
        for std in C_STANDARDS:
            for mode in ("-P", "-dM"):
                ids |= set(
                    re.findall(r"\b[A-Za-z_]\w*\b", _run([cc, f"-std={std}", "-E", mode, str(src)], check=True).stdout)
                )
    out = set()
    for ident in ids:
        for suffix in c_suffixes():
            if not ident.endswith("_" + suffix):
                continue
            prefix = ident[: -len(suffix) - 1]
            name = prefix.lower() if prefix.isupper() else prefix
            if ROBOT.fullmatch(name) and (prefix == name or prefix == name.upper()):
                out.add(name)
    return out


def _frozenset_text(name: str, doc: str, names: set[str]) -> str:
    lines, line = [], ""
    for n in sorted(names):
        if len(line) + len(n) + 1 > 110:
            lines.append(line)
            line = ""
        line += (" " if line else "") + n
    lines.append(line)
    body = "\n".join(f"    {x}" for x in lines)
    return f'#: {doc}\n{name}: frozenset[str] = frozenset("""\n{body}\n""".split())\n'


def write(path: Path = ROOT / "symdyn" / "codegen" / "stdlib_names.py") -> None:
    cxx, c = cxx_collisions(), c_collisions()
    text = (
        '"""Names of the C, C++ and POSIX standard libraries a robot cannot take in the C and C++\n'
        "targets (read off glibc, libstdc++ and Eigen by tests/support/stdlib_names.py: do not edit; refresh\n"
        'with ``.venv/bin/python tests/support/stdlib_names.py --write``)."""\n\n'
        "from __future__ import annotations\n\n"
        + _frozenset_text(
            "CXX_GLOBALS",
            "robot names whose ``namespace NAME`` collides with a global function, type, object or "
            "macro\n#: of the standard headers (C++17 and GNU C++17)",
            cxx,
        )
        + "\n"
        + _frozenset_text(
            "C_PREFIXES",
            "robot names for which a name of the C header (NAME_REAL, NAME_sign, ...) is one of the C headers'",
            c,
        )
    )
    path.write_text(text)
    print(f"wrote {path}: {len(cxx)} C++ names, {len(c)} C prefixes")


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: stdlib_names.py --write")
    write()
