"""The C and C++ headers' NAME_sincos_: the sines and cosines of the joint angles a function reads,
computed together at its start (a polynomial loop the compiler vectorises, for double).

It must be as good as libm's: at most 1 ulp from glibc's sin and cos everywhere (glibc is within
an ulp of the exact values), exact where libm is (±0, tiny angles), libm's own values for
|x| >= 1e5, infinities and NaN; and ``NAME_LIBM_TRIG`` gives libm's values bit for bit."""

from __future__ import annotations

import ctypes
import math
import subprocess

import numpy as np
import pytest

from symdyn.verify import check as CHK

from support.shared import ROOT


def _library(tmp_path, defines=()):
    cc = CHK.find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    src = tmp_path / "trig.c"
    src.write_text(f'#include "{ROOT / "generated" / "puma560" / "puma560_dynamics.h"}"\n'
                   "void trig(const double *x, double *s, double *c, int n) { puma560_sincos_(x, s, c, n); }\n")
    lib = tmp_path / f"libtrig{len(defines)}.so"
    subprocess.run([cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-shared", "-fPIC",
                    *[f"-D{d}" for d in defines], str(src), "-o", str(lib), "-lm"], check=True)
    f = ctypes.CDLL(str(lib)).trig
    f.argtypes = [ctypes.POINTER(ctypes.c_double)] * 3 + [ctypes.c_int]

    def call(x):
        x = np.ascontiguousarray(x, dtype=float)
        s, c = np.empty_like(x), np.empty_like(x)
        ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))  # noqa: E731
        for k in range(0, len(x), 64):  # blocks, as a function's angles are (one fallback per block)
            m = min(64, len(x) - k)
            f(ptr(x[k:]), ptr(s[k:]), ptr(c[k:]), m)
        return s, c

    return call


def _libm(x):
    """The C library's sin and cos (Python's math module calls them; numpy may use its own SIMD ones)."""
    return np.array([math.sin(v) for v in x]), np.array([math.cos(v) for v in x])


def _ulps(got, want):
    spacing = np.spacing(np.abs(want))
    return np.where(got == want, 0.0, np.abs(got - want) / spacing)


def test_within_one_ulp_of_libm_and_exact_where_libm_is(tmp_path):
    call = _library(tmp_path)
    rng = np.random.default_rng(1)
    x = np.concatenate([rng.uniform(-4, 4, 200_000), rng.uniform(-100, 100, 100_000), rng.uniform(-1e5, 1e5, 100_000),
                        rng.uniform(-1e-3, 1e-3, 50_000), np.arange(-64, 65) * (np.pi / 4), np.arange(-64, 65) * (np.pi / 2)])
    s, c = call(x)
    ls, lc = _libm(x)
    assert _ulps(s, ls).max() <= 1 and _ulps(c, lc).max() <= 1
    special = np.array([0.0, -0.0, 5e-324, -1e-300, 1e-9, 7.450580596923828e-09, 99999.99])
    s, c = call(special)
    assert np.array_equal(np.signbit(s[:2]), [False, True]) and np.array_equal(s[:5], special[:5]) and np.all(c[:5] == 1)
    ls, lc = _libm(special)
    assert _ulps(s, ls).max() <= 1 and _ulps(c, lc).max() <= 1


def test_large_and_non_finite_angles_are_libms(tmp_path):
    call = _library(tmp_path)
    x = np.array([1e5, -2e5, 1e300, 0.3, np.inf, -np.inf, np.nan, 1.0])
    s, c = call(x)  # one block: any angle out of range sends the whole block to libm
    ls, lc = _libm(x[:4])
    assert np.array_equal(s[:4], ls) and np.array_equal(c[:4], lc)
    assert np.all(np.isnan(s[4:7])) and np.all(np.isnan(c[4:7]))


def test_libm_trig_gives_libms_values_bit_for_bit(tmp_path):
    call = _library(tmp_path, defines=("PUMA560_LIBM_TRIG",))
    x = np.random.default_rng(2).uniform(-10, 10, 10_000)
    s, c = call(x)
    ls, lc = _libm(x)
    assert np.array_equal(s, ls) and np.array_equal(c, lc)
