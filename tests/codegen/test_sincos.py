"""The C and C++ headers' NAME_sincos_: the sines and cosines of the joint angles a function reads,
computed together at its start (a polynomial loop the compiler vectorises, for double).

It must be as good as libm's: at most 1 ulp from glibc's sin and cos everywhere (glibc is within
an ulp of the exact values), exact where libm is (±0, tiny angles), libm's own values for
|x| >= 1e5, infinities and NaN; the float build's polynomial the same against sinf and cosf; and
``NAME_USE_LIBM_TRIG`` (or the older ``NAME_LIBM_TRIG``) gives libm's values bit for bit."""

from __future__ import annotations

import ctypes
import math
import subprocess

import numpy as np
import pytest
from support.shared import ROOT

from symdyn.verify import check as CHK


def _library(tmp_path, defines=()):
    cc = CHK.find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    src = tmp_path / "trig.c"
    src.write_text(
        f'#include "{ROOT / "generated" / "puma560" / "puma560_dynamics.h"}"\n'
        "void trig(const double *x, double *s, double *c, int n) { puma560_sincos_(x, s, c, n); }\n"
    )
    lib = tmp_path / f"libtrig{len(defines)}.so"
    subprocess.run(
        [
            cc,
            "-std=c99",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-shared",
            "-fPIC",
            *[f"-D{d}" for d in defines],
            str(src),
            "-o",
            str(lib),
            "-lm",
        ],
        check=True,
    )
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
    x = np.concatenate(
        [
            rng.uniform(-4, 4, 200_000),
            rng.uniform(-100, 100, 100_000),
            rng.uniform(-1e5, 1e5, 100_000),
            rng.uniform(-1e-3, 1e-3, 50_000),
            np.arange(-64, 65) * (np.pi / 4),
            np.arange(-64, 65) * (np.pi / 2),
        ]
    )
    s, c = call(x)
    ls, lc = _libm(x)
    assert _ulps(s, ls).max() <= 1 and _ulps(c, lc).max() <= 1
    special = np.array([0.0, -0.0, 5e-324, -1e-300, 1e-9, 7.450580596923828e-09, 99999.99])
    s, c = call(special)
    assert (
        np.array_equal(np.signbit(s[:2]), [False, True]) and np.array_equal(s[:5], special[:5]) and np.all(c[:5] == 1)
    )
    ls, lc = _libm(special)
    assert _ulps(s, ls).max() <= 1 and _ulps(c, lc).max() <= 1


def test_large_and_non_finite_angles_are_libms(tmp_path):
    call = _library(tmp_path)
    x = np.array([1e5, -2e5, 1e300, 0.3, np.inf, -np.inf, np.nan, 1.0])
    s, c = call(x)  # one block: any angle out of range sends the whole block to libm
    ls, lc = _libm(x[:4])
    assert np.array_equal(s[:4], ls) and np.array_equal(c[:4], lc)
    assert np.all(np.isnan(s[4:7])) and np.all(np.isnan(c[4:7]))


@pytest.mark.parametrize("define", ["PUMA560_USE_LIBM_TRIG", "PUMA560_LIBM_TRIG"])
def test_libm_trig_gives_libms_values_bit_for_bit(tmp_path, define):
    call = _library(tmp_path, defines=(define,))
    x = np.random.default_rng(2).uniform(-10, 10, 10_000)
    s, c = call(x)
    ls, lc = _libm(x)
    assert np.array_equal(s, ls) and np.array_equal(c, lc)


#: Ten million angles against libm in one C program per scalar: uniform on [-4, 4], [-100, 100],
#: [-1e5, 1e5] and [-1e-3, 1e-3], and every multiple k pi/4 (|k| <= 2000, the reduction's
#: boundaries) with the 16 nearest numbers on each side. Prints the largest distances in ulps
#: (numbers between the two results, by their ordered bit patterns) and the count of mismatched
#: exact cases (sign of zero, sin x = x where libm has it).
_TEN_MILLION = r"""
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <string.h>
#include "HEADER"
#ifdef PUMA560_USE_FLOAT
typedef float real; typedef int32_t bits; typedef uint32_t ubits;
#define SIN sinf
#define COS cosf
#define NEXT(x, d) nextafterf(x, d)
#else
typedef double real; typedef int64_t bits; typedef uint64_t ubits;
#define SIN sin
#define COS cos
#define NEXT(x, d) nextafter(x, d)
#endif
static uint64_t state = 88172645463325252u;
static double uniform(double a, double b)
{
    state ^= state << 13; state ^= state >> 7; state ^= state << 17;
    return a + (b - a) * (double)(state >> 11) / 9007199254740992.0;
}
static bits ordered(real x)
{
    bits b; memcpy(&b, &x, sizeof b);
    return b < 0 ? (bits)((ubits)1 << (8 * sizeof(bits) - 1)) - b : b;
}
static double ulps(real a, real b)
{
    const bits d = ordered(a) - ordered(b);  /* in integers: near results, no overflow */
    return d < 0 ? -(double)d : (double)d;
}
enum { N = 10000000, B = 64 };
static real x[N], s[N], c[N];
int main(void)
{
    long m = 0, k, i, j, sign = 0;
    double worst_s = 0, worst_c = 0;
    for (k = -2000; k <= 2000; ++k) {
        real a = (real)(k * 0.78539816339744830962), lo = a, hi = a;
        x[m++] = a;
        for (j = 0; j < 16; ++j) { lo = NEXT(lo, -1e9); hi = NEXT(hi, 1e9); x[m++] = lo; x[m++] = hi; }
    }
    while (m < N) {
        double r = uniform(0, 1);
        double w = r < 0.4 ? 4 : r < 0.6 ? 100 : r < 0.8 ? 99999 : 1e-3;
        x[m++] = (real)uniform(-w, w);
    }
    for (i = 0; i < N; i += B)
        puma560_sincos_(x + i, s + i, c + i, N - i < B ? (int)(N - i) : B);
    for (i = 0; i < N; ++i) {
        const real ls = SIN(x[i]), lc = COS(x[i]);
        const double us = ulps(s[i], ls), uc = ulps(c[i], lc);
        if (us > worst_s) worst_s = us;
        if (uc > worst_c) worst_c = uc;
        if ((ls == x[i] && s[i] != x[i]) || signbit(s[i]) != signbit(ls)) ++sign;
    }
    printf("%ld %.0f %.0f %ld\n", m, worst_s, worst_c, sign);
    return 0;
}
"""


@pytest.mark.parametrize("scalar", ["double", "float"])
def test_ten_million_angles_within_one_ulp_of_libm(tmp_path, scalar):
    cc = CHK.find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    src = tmp_path / f"ten_{scalar}.c"
    src.write_text(_TEN_MILLION.replace("HEADER", str(ROOT / "generated" / "puma560" / "puma560_dynamics.h")))
    exe = tmp_path / f"ten_{scalar}"
    defines = ["-DPUMA560_USE_FLOAT"] if scalar == "float" else []
    subprocess.run(
        [
            cc,
            "-std=c99",
            "-O2",
            "-march=native",
            "-Wall",
            "-Wextra",
            "-Werror",
            *defines,
            str(src),
            "-o",
            str(exe),
            "-lm",
        ],
        check=True,
    )
    count, worst_sin, worst_cos, mismatched = subprocess.run(
        [str(exe)], check=True, capture_output=True, text=True
    ).stdout.split()
    assert int(count) == 10_000_000
    assert float(worst_sin) <= 1 and float(worst_cos) <= 1, (worst_sin, worst_cos)
    assert int(mismatched) == 0


def _float_library(tmp_path):
    cc = CHK.find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    src = tmp_path / "trigf.c"
    src.write_text(
        f'#define PUMA560_USE_FLOAT\n#include "{ROOT / "generated" / "puma560" / "puma560_dynamics.h"}"\n'
        "void trig(const float *x, float *s, float *c, int n) { puma560_sincos_(x, s, c, n); }\n"
    )
    lib = tmp_path / "libtrigf.so"
    subprocess.run(
        [
            cc,
            "-std=c99",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-Wdouble-promotion",
            "-Wfloat-conversion",
            "-shared",
            "-fPIC",
            str(src),
            "-o",
            str(lib),
            "-lm",
        ],
        check=True,
    )
    f = ctypes.CDLL(str(lib)).trig
    f.argtypes = [ctypes.POINTER(ctypes.c_float)] * 3 + [ctypes.c_int]

    def call(x):
        x = np.ascontiguousarray(x, dtype=np.float32)
        s, c = np.empty_like(x), np.empty_like(x)
        ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_float))  # noqa: E731
        f(ptr(x), ptr(s), ptr(c), len(x))
        return s, c

    return call


def test_float_build_keeps_zeros_tiny_angles_and_falls_back_to_libm(tmp_path):
    call = _float_library(tmp_path)
    s, c = call(np.array([0.0, -0.0, 1e-30, -2e-4, 0.5], dtype=np.float32))
    assert np.array_equal(np.signbit(s[:2]), [False, True]) and np.array_equal(
        s[:4], np.float32([0.0, -0.0, 1e-30, -2e-4])
    )
    assert np.all(c[:3] == 1)
    x = np.float32([1e5, 0.3, np.inf, np.nan])  # one block: out of range, so libm's sinf and cosf (NaN for inf and NaN)
    s, c = call(x)
    assert abs(float(s[1]) - math.sin(float(x[1]))) < 6e-8 and np.isfinite(s[0]) and abs(float(s[0])) <= 1
    assert np.all(np.isnan(s[2:])) and np.all(np.isnan(c[2:]))
