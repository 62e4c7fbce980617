"""Exact arithmetic for the oracles: floats read exactly, results rounded once to a dtype.

Polynomial formulas are evaluated on ``Fraction``s (no rounding at all); transcendental ones on
``mpmath`` numbers at ``PREC_BITS`` bits (about 60 digits, above the spec's 40-digit floor).
"""
from __future__ import annotations

from fractions import Fraction
from typing import Union

import math

import mpmath
import numpy as np
from mpmath.libmp import from_int as _from_int, from_rational as _from_rational, mpf_add as _mpf_add
from mpmath.libmp import mpf_div as _mpf_div, mpf_mul as _mpf_mul, mpf_pos as _mpf_pos
from mpmath.libmp import normalize as _normalize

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
    if isinstance(x, Fraction):  # MP.mpf(numerator) / denominator, on raw values (the same bits)
        prec, rnd = MP._prec_rounding
        num = _mpf_pos(_from_int(x.numerator), prec, rnd)
        return MP.make_mpf(_mpf_div(num, _from_int(x.denominator), prec, rnd))
    return MP.mpf(x)


def round_to(x: Exact, dtype) -> float:
    """Round an exact value once, to nearest with ties to even, into ``dtype``; returns a Python
    float holding that dtype's value (inf on overflow, signed zero kept only for exact zero)."""
    p, emin, fmax = fmt(dtype)
    if hasattr(x, "_mpf_"):
        f = _round_mpf(x._mpf_, p, emin)
        if f is not None:
            return f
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


def _round_mpf(v, p: int, emin: int):
    """round_to for a finite nonzero mpf (sign, mantissa, exponent, bit count) in the normal range,
    by mpmath's own rounding to p bits (to nearest, ties to even: what round_to does through
    Fractions, without them); None where the result is subnormal, zero, infinite or not finite."""
    sign, man, exp, bc = v
    if not man or bc <= 0:
        return None
    if exp + bc - 1 < emin:  # subnormal: the Fraction path rounds at the fixed position
        return None
    _, m, e, _ = _normalize(sign, man, exp, bc, p, "n")
    try:
        f = math.ldexp(m, e)  # exact: m has at most p bits
    except OverflowError:
        return None
    if math.isinf(f) or abs(f) > _MAX[p]:
        return None  # beyond the dtype's largest: the Fraction path decides the overflow
    return -f if sign else f


_MAX = {53: float(np.finfo(np.float64).max), 24: float(np.finfo(np.float32).max)}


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


def inverse(A):
    """The exact inverse of a square matrix (nested lists of exact values) by Gauss-Jordan on
    Fractions; None if A is singular."""
    n = len(A)
    M = [[to_fraction(x) for x in row] + [Fraction(int(i == j)) for j in range(n)] for i, row in enumerate(A)]
    for c in range(n):
        p = next((r for r in range(c, n) if M[r][c] != 0), None)
        if p is None:
            return None
        M[c], M[p] = M[p], M[c]
        piv = M[c][c]
        M[c] = [x / piv for x in M[c]]
        for r in range(n):
            if r != c and M[r][c] != 0:
                f = M[r][c]
                M[r] = [x - f * y for x, y in zip(M[r], M[c])]
    return [row[n:] for row in M]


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
    return sum_of_products(a, b)


def sum_of_products(a, b, conv=None):
    """``sum((x * y for x, y in zip(a, b)), Fraction(0))``: the same value and type, bit for bit,
    in about half the time where the terms are Fractions and MP's mpf (the oracles' matrix
    products): the mpf work is done on raw values, each Fraction converted to mpf once (``conv``, a
    dict the caller may share over a whole product) as mpmath converts it when it meets an mpf
    (rounded at MP's precision, mpmath's default rounding). Anything else: the plain sum."""
    mpf_t, frac = MP.mpf, Fraction
    pairs = list(zip(a, b))
    for x, y in pairs:
        if (type(x) is not frac and type(x) is not mpf_t) or (type(y) is not frac and type(y) is not mpf_t):
            return sum((x * y for x, y in pairs), Fraction(0))
    prec, rnd = MP._prec_rounding
    conv = {} if conv is None else conv

    def raw(v):
        if type(v) is mpf_t:
            return v._mpf_
        m = conv.get(v)
        if m is None:
            m = conv[v] = _from_rational(v.numerator, v.denominator, prec)
        return m

    total, exact = Fraction(0), True  # a Fraction until the first mpf term joins it
    for x, y in pairs:
        if type(x) is frac and type(y) is frac:
            t = x * y
            if exact:
                total = total + t
            else:
                total = _mpf_add(total, raw(t), prec, rnd)
        else:
            t = _mpf_mul(raw(x), raw(y), prec, rnd)
            total = _mpf_add(raw(total) if exact else total, t, prec, rnd)
            exact = False
    return total if exact else MP.make_mpf(total)


def vcross(p, q):
    """P x Q by the determinant expansion along the row (i, j, k) of the seed's mnemonic."""
    return [
        p[1] * q[2] - p[2] * q[1],
        -(p[0] * q[2] - p[2] * q[0]),
        p[0] * q[1] - p[1] * q[0],
    ]


def vcross_products(p, q):
    """Per component k of p x q, the magnitudes of the two products it subtracts,
    [|p_i q_j|, |p_j q_i|] ((k, i, j) cyclic): its rounding error is u times their sum."""
    return [[abs(p[(k + 1) % 3] * q[(k + 2) % 3]), abs(p[(k + 2) % 3] * q[(k + 1) % 3])] for k in range(3)]


def vabs(a):
    return [abs(x) for x in a]


def mp_sqrt(x) -> mpmath.mpf:
    return MP.sqrt(to_mp(x))


def vnorm(a) -> mpmath.mpf:
    return mp_sqrt(vdot(a, a))


# --- exact zeros through mpmath's noise --------------------------------------------------------

def _leaves(v):
    if isinstance(v, dict):
        return [x for k in sorted(v) for x in _leaves(v[k])]
    if isinstance(v, (list, tuple)):
        return [x for item in v for x in _leaves(item)]
    return [v]


def _rebuild(v, it):
    if isinstance(v, dict):
        d = {k: _rebuild(v[k], it) for k in sorted(v)}  # in _leaves' order
        return {k: d[k] for k in v}
    if isinstance(v, (list, tuple)):
        return type(v)(_rebuild(x, it) for x in v)
    return next(it)


def _is_number(v) -> bool:
    return isinstance(v, Fraction) or (hasattr(v, "_mpf_") and MP.isfinite(v))


def settled(compute, bits: int = PREC_BITS):
    """compute() (nested lists, tuples and dicts of mpf, Fractions and other leaves) with its zeros
    exact.

    mpmath at p bits returns a result that is exactly 0 (a rotation's entry that cancels, the axis
    component of a rotation about z) as noise of about 2^-p times what cancelled, 1.6e-61 at 200
    bits, which rounds to a nonzero float. Noise is small against the answer's largest leaf (or
    against 1, when all are small); where no leaf is, below 2^-p/2, compute()'s answer stands.
    Otherwise it runs again at 2p bits: a number that agrees between the two to p/2 bits is a value
    (the 2p-bit one is kept); one that does not is noise, or a value below the working precision,
    and is computed once more at 4p bits: noise shrinks by about 2^-2p again (written as an exact
    0), a value stays (kept at 4p bits). Only a value below 2^-2p of what cancelled would be taken
    for noise. Fractions are compared too: an exact oracle's are the same at every precision, but a
    Fraction computed from rounded mpf values (a unit input read normalised) carries their noise.
    The same bits on every machine, as all mpmath arithmetic."""
    with MP.workprec(bits):
        lo = compute()
    a = _leaves(lo)
    half = Fraction(1, 2 ** (bits // 2))
    mags = [abs(to_fraction(x)) for x in a if _is_number(x)]
    top = max(mags, default=Fraction(0))
    # noise sits below 2^-p of what cancelled: only leaves small against the largest one (or all
    # leaves, when even the largest is small) can be noise, and only their answers are computed again
    if not any(0 < m < half * max(top, 1) for m in mags):
        return lo
    with MP.workprec(2 * bits):
        mid = compute()
    b = _leaves(mid)
    if len(a) != len(b):
        raise ValueError("the answer's shape depends on the working precision")
    unsure = [i for i, (x, y) in enumerate(zip(a, b))
              if _is_number(x) and _is_number(y) and abs(to_fraction(x) - to_fraction(y)) > half * abs(to_fraction(y))]
    out = list(b)
    if unsure:
        with MP.workprec(4 * bits):
            c = _leaves(compute())
        for i in unsure:
            zero = c[i] == 0 or abs(to_fraction(c[i])) <= half * abs(to_fraction(b[i]))
            out[i] = Fraction(0) if zero else c[i]
    return _rebuild(mid, iter(out))
