"""Exact arithmetic for the oracles: floats read exactly, results rounded once to a dtype.

Polynomial formulas are evaluated on ``Fraction``s (no rounding at all); transcendental ones on
``mpmath`` numbers at ``PREC_BITS`` bits (about 60 digits, above the spec's 40-digit floor).
"""
from __future__ import annotations

from fractions import Fraction
from typing import Union

import mpmath
import numpy as np

PREC_BITS = 200
Exact = Union[Fraction, mpmath.mpf]

MP = mpmath.MPContext()
MP.prec = PREC_BITS

# (precision in bits incl. the implicit one, minimum normal exponent, largest finite value)
_FORMATS = {
    np.dtype(np.float64): (53, -1022, Fraction(float(np.finfo(np.float64).max))),
    np.dtype(np.float32): (24, -126, Fraction(float(np.finfo(np.float32).max))),
}


def fmt(dtype) -> tuple[int, int, Fraction]:
    return _FORMATS[np.dtype(dtype)]


def unit_roundoff(dtype) -> float:
    """u = 2^-p for round-to-nearest: 2^-53 for float64, 2^-24 for float32."""
    return 2.0 ** -fmt(dtype)[0]


def eta(dtype, flush: bool = False) -> float:
    """The absolute error an underflowing operation may add: the smallest subnormal under IEEE
    gradual underflow, the smallest normal where the arithmetic flushes subnormals to zero
    (XLA on CPU does, for float32 and float64)."""
    p, emin, _ = fmt(dtype)
    return 2.0 ** emin if flush else 2.0 ** (emin - p + 1)


def is_subnormal(x, dtype) -> bool:
    p, emin, _ = fmt(dtype)
    return x != 0 and abs(x) < 2.0 ** emin


def to_fraction(x) -> Fraction:
    """The exact value of a finite float, or of an mpf."""
    if isinstance(x, Fraction):
        return x
    if hasattr(x, "_mpf_"):  # an mpf of any mpmath context (MP's type is not mpmath.mpf)
        if not MP.isfinite(x):
            raise ValueError(f"{x} has no exact value")
        sign, man, exp, _ = x._mpf_  # value = (-1)^sign man 2^exp
        v = Fraction(int(man)) * (Fraction(2) ** int(exp))
        return -v if sign else v
    if isinstance(x, (bool, np.bool_)):
        raise TypeError("booleans are not numbers here")
    if isinstance(x, (int, np.integer)):
        return Fraction(int(x))
    f = float(x)
    if not np.isfinite(f):
        raise ValueError(f"{f} has no exact value")
    return Fraction(f)


def to_mp(x) -> mpmath.mpf:
    if isinstance(x, Fraction):
        return MP.mpf(x.numerator) / x.denominator
    return MP.mpf(x)


def round_to(x: Exact, dtype) -> float:
    """Round an exact value once, to nearest with ties to even, into ``dtype``; returns a Python
    float holding that dtype's value (inf on overflow, signed zero kept only for exact zero)."""
    p, emin, fmax = fmt(dtype)
    r = to_fraction(x)
    if r == 0:
        return 0.0
    a = abs(r)
    e = a.numerator.bit_length() - a.denominator.bit_length()
    if Fraction(2) ** e > a:
        e -= 1
    q = Fraction(2) ** (max(e, emin) - p + 1)
    n = round(r / q)  # Fraction.__round__ rounds half to even
    if n == 0:
        return -0.0 if r < 0 else 0.0  # IEEE keeps the sign of an underflowed result
    v = n * q
    # overflow: beyond max + half an ulp rounds to infinity
    if abs(v) > fmax:
        return float("inf") if r > 0 else float("-inf")
    return float(v)


def ulp(x: Exact, dtype) -> Fraction:
    """The spacing of ``dtype`` at the binade of exact value ``x`` (subnormal spacing below)."""
    p, emin, _ = fmt(dtype)
    a = abs(to_fraction(x))
    if a == 0:
        return Fraction(2) ** (emin - p + 1)
    e = a.numerator.bit_length() - a.denominator.bit_length()
    if Fraction(2) ** e > a:
        e -= 1
    return Fraction(2) ** (max(e, emin) - p + 1)


def fractions_of(arr) -> list:
    """Nested lists of exact Fractions from a float array (shape kept)."""
    a = np.asarray(arr)
    if a.ndim == 0:
        return to_fraction(a.item())
    return [fractions_of(a[i]) for i in range(a.shape[0])]


# --- exact vector algebra on lists of Fractions (the oracles' building blocks) -------------

def vsub(a, b):
    return [x - y for x, y in zip(a, b)]


def vadd(a, b):
    return [x + y for x, y in zip(a, b)]


def vscale(s, a):
    return [s * x for x in a]


def vdot(a, b):
    return sum((x * y for x, y in zip(a, b)), Fraction(0))


def vcross(p, q):
    """P x Q by the determinant expansion along the row (i, j, k) of the seed's mnemonic."""
    return [
        p[1] * q[2] - p[2] * q[1],
        -(p[0] * q[2] - p[2] * q[0]),
        p[0] * q[1] - p[1] * q[0],
    ]


def vabs(a):
    return [abs(x) for x in a]


def mp_sqrt(x) -> mpmath.mpf:
    return MP.sqrt(to_mp(x))


def vnorm(a) -> mpmath.mpf:
    return mp_sqrt(vdot(a, a))
