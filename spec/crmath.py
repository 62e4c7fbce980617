"""Correctly rounded elementary functions: the same bits on every machine.

Whatever is computed in floating point on its way into a verdict or a vectors file (a strategy's
inputs, a flag, the seed's literal formulas that decide the Erratum flag) must not depend on the
CPU that computed it. The IEEE operations (+, -, *, /, sqrt, comparisons) do not: they are
correctly rounded everywhere. Much else does. numpy's transcendental ufuncs take a different code
path per CPU feature level (AVX-512 SVML, AVX2, baseline); glibc's libm picks FMA variants of sin,
exp, log and pow at load time; OpenBLAS picks its dot, matmul and norm kernels per CPU (and so
does everything numpy routes through it: ``np.dot``, ``@``, ``np.linalg.norm``, ``np.einsum``'s
vectorised loops). Their last bits differ from machine to machine (measured: the vectors written
under ``NPY_DISABLE_CPU_FEATURES`` or ``OPENBLAS_CORETYPE`` differed from the default's).

Here every function is evaluated in mpmath, which is integer arithmetic and gives the same bits
on every machine, at ``PREC_BITS`` (200) bits, and rounded once to the dtype (``exact.round_to``:
to nearest, ties to even, subnormals and overflow as IEEE). That is correctly rounded unless the
exact value lies within 2^-200 (relative) of a rounding boundary, which no double argument is
known to come near for these functions; and it is deterministic either way. Sums of products
(``dot``, ``norm``, ``matmul``) are exact and rounded once.

Arguments are Python numbers or arrays; ``dtype`` defaults to the array's floating dtype (float64
for Python numbers and integer arrays). Scalars come back as Python floats holding the dtype's
value, arrays as numpy arrays of the dtype. Special values follow C99 Annex F (which every libm
meets): NaN in, NaN out; +-0 kept by the odd functions; atan2's signed zeros and infinities.
"""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from numpy.linalg import LinAlgError

from . import exact as X

MP = X.MP


def _dtype(x, dtype):
    if dtype is not None:
        return np.dtype(dtype)
    d = getattr(x, "dtype", None)
    return np.dtype(d) if d is not None and np.dtype(d).kind == "f" else np.dtype(np.float64)


def _round(v, dtype) -> float:
    """An mpf or Fraction rounded once to ``dtype`` (a Python float holding its value)."""
    if hasattr(v, "_mpf_") and not MP.isfinite(v):
        return float(v)  # nan, +-inf
    return X.round_to(v, dtype)


_MEMO: dict = {}


def _memo(key, compute):
    """A function's value at one argument, computed once (the export asks for the same sines and
    cosines many times: each of an ID's literal versions on the same inputs). Bounded. The keys
    carry the arguments' signs: 0.0 == -0.0 as dict keys, sin(0.0) != sin(-0.0) in bits."""
    hit = _MEMO.get(key)
    if hit is None:
        if len(_MEMO) > 200_000:
            _MEMO.clear()
        hit = _MEMO[key] = compute()
    return hit


def _elementwise(fn, dtype, *args):
    """fn on every element (after broadcasting) of float arrays ``args``."""
    arrs = np.broadcast_arrays(*[np.asarray(a, dtype=np.float64) for a in args])
    out = np.empty(arrs[0].shape, dtype=dtype)
    flat = out.reshape(-1)
    for i, vals in enumerate(zip(*[a.reshape(-1).tolist() for a in arrs])):
        flat[i] = fn(*vals)
    return out


def _scalar_or_array(x, result):
    """The result as the argument came: a Python float for a Python number, a numpy scalar of the
    dtype for a numpy scalar, an array for an array (0-d included)."""
    if isinstance(x, np.ndarray):
        return result
    if isinstance(x, np.generic):
        return result[()]
    return float(result[()]) if np.ndim(x) == 0 else result


def _unary(name, mp_fn, odd, domain=None, at_inf=None):
    """A correctly rounded f. ``odd``: f(-0) = -0. ``domain(v)``: False gives NaN (acos(2), log(-1)).
    ``at_inf(sign)``: the value at +-inf (mpf or float; NaN when None)."""

    def one(v, dt):
        if math.isnan(v):
            return math.nan
        if math.isinf(v):
            r = at_inf(1 if v > 0 else -1) if at_inf else math.nan
            return _round(r, dt) if hasattr(r, "_mpf_") else r
        if v == 0 and odd:
            return v  # -0.0 stays -0.0
        if domain is not None and not domain(v):
            return math.nan
        return _round(mp_fn(MP.mpf(v)), dt)

    def f(x, dtype=None):
        dt = _dtype(x, dtype)
        return _scalar_or_array(x, _elementwise(lambda v: _memo((name, v, math.copysign(1.0, v), dt.char),
                                                                lambda: one(v, dt)), dt, x))

    f.__name__ = f.__qualname__ = name
    f.__doc__ = f"{name}(x), correctly rounded to the dtype"
    return f


sin = _unary("sin", MP.sin, odd=True)
cos = _unary("cos", MP.cos, odd=False)
tan = _unary("tan", MP.tan, odd=True)
asin = _unary("asin", MP.asin, odd=True, domain=lambda v: -1 <= v <= 1)
acos = _unary("acos", MP.acos, odd=False, domain=lambda v: -1 <= v <= 1)
atan = _unary("atan", MP.atan, odd=True, at_inf=lambda s: s * MP.pi / 2)
exp = _unary("exp", MP.exp, odd=False, at_inf=lambda s: math.inf if s > 0 else 0.0)
log = _unary("log", lambda v: MP.log(v) if v != 0 else MP.ninf, odd=False, domain=lambda v: v >= 0,
             at_inf=lambda s: math.inf if s > 0 else math.nan)
sqrt = _unary("sqrt", MP.sqrt, odd=True, domain=lambda v: v >= 0, at_inf=lambda s: math.inf if s > 0 else math.nan)


def _atan2_one(y, x, dt):
    if math.isnan(y) or math.isnan(x):
        return math.nan
    pi = MP.pi
    if math.isinf(y) or math.isinf(x):
        if math.isinf(y) and math.isinf(x):
            r = pi / 4 if x > 0 else 3 * pi / 4
        elif math.isinf(y):
            r = pi / 2
        else:  # x infinite, y finite
            return math.copysign(0.0, y) if x > 0 else math.copysign(_round(pi, dt), y)
        return math.copysign(_round(r, dt), y)
    if y == 0:
        if x > 0 or (x == 0 and math.copysign(1.0, x) > 0):
            return y  # +-0
        return math.copysign(_round(pi, dt), y)
    return _round(MP.atan2(MP.mpf(y), MP.mpf(x)), dt)


def atan2(y, x, dtype=None):
    """atan2(y, x), correctly rounded, with C99's signed zeros (atan2(-0, -1) = -pi)."""
    dt = _dtype(y, dtype)
    return _scalar_or_array(y if np.ndim(y) >= np.ndim(x) else x,
                            _elementwise(lambda a, b: _memo(("atan2", a, b, math.copysign(1.0, a),
                                                             math.copysign(1.0, b), dt.char),
                                                               lambda: _atan2_one(a, b, dt)), dt, y, x))


# --- exact sums of products, rounded once --------------------------------------------------------

def _fr(v) -> Fraction:
    return Fraction(v)


def _sqrt_fraction(s: Fraction, dt) -> float:
    return _round(MP.sqrt(X.to_mp(s)), dt) if s else 0.0


def _rows(a) -> tuple[np.ndarray, tuple]:
    a = np.asarray(a, dtype=np.float64)
    return a.reshape(-1, a.shape[-1]), a.shape[:-1]


def _finite(vals) -> bool:
    return all(math.isfinite(v) for v in vals)


def norm(v, dtype=None):
    """|v| over the last axis: the exact sum of squares, its square root rounded once (no over- or
    underflow on the way). inf if a component is infinite, else NaN if one is NaN."""
    dt = _dtype(v, dtype)
    rows, batch = _rows(v)
    out = []
    for r in rows.tolist():
        if any(math.isinf(x) for x in r):
            out.append(math.inf)
        elif not _finite(r):
            out.append(math.nan)
        else:
            out.append(_sqrt_fraction(sum((_fr(x) ** 2 for x in r), Fraction(0)), dt))
    res = np.asarray(out, dtype=dt).reshape(batch)
    return float(res) if not batch else res


def hypot(*xs, dtype=None):
    """sqrt(x_1^2 + ... + x_n^2) of scalars, correctly rounded."""
    return norm(np.asarray([float(x) for x in xs], dtype=np.float64), dtype)


def dot(a, b, dtype=None):
    """sum a_i b_i over the last axis, exactly, rounded once (NaN where an input is not finite)."""
    dt = _dtype(a, dtype)
    a, b = np.broadcast_arrays(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64))
    ra, batch = _rows(a)
    rb, _ = _rows(b)
    out = []
    for x, y in zip(ra.tolist(), rb.tolist()):
        if not (_finite(x) and _finite(y)):
            out.append(float(np.sum(np.asarray(x) * np.asarray(y))))  # inf or NaN: IEEE decides which
        else:
            out.append(_round(sum((_fr(p) * _fr(q) for p, q in zip(x, y)), Fraction(0)), dt))
    res = np.asarray(out, dtype=dt).reshape(batch)
    return float(res) if not batch else res


def unit(v, dtype=None):
    """v / |v| over the last axis, each component the exact quotient rounded once; NaN for a zero
    or non-finite v."""
    dt = _dtype(v, dtype)
    rows, batch = _rows(v)
    out = []
    for r in rows.tolist():
        s = sum((_fr(x) ** 2 for x in r), Fraction(0)) if _finite(r) else Fraction(0)
        if s == 0:
            out.append([math.nan] * len(r))
            continue
        n = MP.sqrt(X.to_mp(s))
        out.append([_round(MP.mpf(x) / n, dt) if x != 0 else x for x in r])
    return np.asarray(out, dtype=dt).reshape(np.asarray(v).shape)


def matmul(A, B, dtype=None):
    """A @ B (2-D, or batches of 2-D / a vector on the right), each entry the exact sum of products
    rounded once."""
    dt = _dtype(A, dtype)
    A, B = np.asarray(A, dtype=np.float64), np.asarray(B, dtype=np.float64)
    vec = B.ndim == 1
    Bm = B[:, None] if vec else B
    batch = np.broadcast_shapes(A.shape[:-2], Bm.shape[:-2])
    A, Bm = np.broadcast_to(A, batch + A.shape[-2:]), np.broadcast_to(Bm, batch + Bm.shape[-2:])
    out = np.empty(batch + (A.shape[-2], Bm.shape[-1]), dtype=dt)
    for idx in np.ndindex(*batch):
        a, b = A[idx], Bm[idx]
        for i in range(a.shape[0]):
            for j in range(b.shape[1]):
                out[idx + (i, j)] = dot(a[i], b[:, j], dt)
    return out[..., 0] if vec else out


def det_sign(M) -> int:
    """The sign of det M (square, 2-D), exactly: -1, 0 or 1."""
    F = [[_fr(x) for x in row] for row in np.asarray(M, dtype=np.float64).tolist()]
    n, sign = len(F), 1
    for c in range(n):  # Gaussian elimination on exact rationals
        p = next((r for r in range(c, n) if F[r][c] != 0), None)
        if p is None:
            return 0
        if p != c:
            F[c], F[p], sign = F[p], F[c], -sign
        for r in range(c + 1, n):
            f = F[r][c] / F[c][c]
            F[r] = [x - f * y for x, y in zip(F[r], F[c])]
        sign *= 1 if F[c][c] > 0 else -1
    return sign


def inv(M, dtype=None):
    """M^-1 of a square 2-D matrix (or a batch), each entry the exact inverse's rounded once;
    numpy's LinAlgError where M is singular (as ``np.linalg.inv`` raises)."""
    dt = _dtype(M, dtype)
    M = np.asarray(M, dtype=np.float64)
    out = np.empty(M.shape, dtype=dt)
    for idx in np.ndindex(*M.shape[:-2]):
        m = M[idx]
        if not np.all(np.isfinite(m)):
            out[idx] = np.nan
            continue
        exact = X.inverse(m.tolist())
        if exact is None:
            raise LinAlgError("Singular matrix")
        out[idx] = [[_round(v, dt) for v in row] for row in exact]
    return out


def ieee_matmul(A, B):
    """A @ B over the last two axes (leading axes broadcast) in the arrays' own dtype by IEEE
    operations in a fixed order (each product rounded, then summed left to right): a computed
    product with its rounding noise, the same on every machine (a BLAS kernel's order and its use
    of FMA depend on the CPU)."""
    A, B = np.asarray(A), np.asarray(B)
    dt = np.result_type(A, B)
    A, B = A.astype(dt), B.astype(dt)
    out = A[..., :, :1] * B[..., :1, :]
    for k in range(1, A.shape[-1]):
        out = out + A[..., :, k:k + 1] * B[..., k:k + 1, :]
    return out
