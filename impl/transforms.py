"""Chapter 4: homogeneous coordinates and the 4x4 transforms, their composition and inverses,
instancing and keyframing.

Matrices act on column vectors, p' = M p, batched over leading dimensions (..., 4, 4). The
closed-form inverses check that their input has the structure they assume (translation, scale,
rotation, rigid) and raise otherwise: nothing is re-orthonormalised or projected silently."""
from __future__ import annotations

import numpy as np

from cgconform.spec import transforms as S
from cgconform.spec.errors import DomainError

from .core import asarrays, exponent, frexp, implements, need_shape, reject, times_pow2, unit_roundoff

__all__ = ["to_cartesian", "from_cartesian", "apply", "compose", "translation", "scale", "symmetry", "shear",
           "shear_cot", "rotate_x", "rotate_y", "rotate_z", "rotation_x", "rotation_y", "rotation_z",
           "rotation_2d", "about_point", "invert", "translation_inverse", "scale_inverse", "rotation_inverse",
           "rigid_inverse", "instance", "key_translation", "matrix_lerp"]


# --- building blocks -------------------------------------------------------------------------------

def _finite_in(xp, result, **named):
    """+-inf in any named input, given as (array, number of core dimensions): a DomainError
    naming it (NaN under tracing). core.implements does this after every call for the arguments
    the spec gives FINITE_RULE; call it directly to check before a function's other rules."""
    for name, (x, core) in named.items():
        inf = xp.isinf(x)
        if core:
            inf = xp.any(inf, axis=tuple(range(-core, 0)))
        result = reject(xp, inf, result, name, S.FINITE_RULE)
    return result


def _choice(name, value, choices, rule):
    if not isinstance(value, str) or value not in choices:
        raise DomainError(name, f"{rule}; got {value!r}")
    return value


def _assemble(xp, rows):
    """A (..., n, m) matrix from n rows of m arrays of one batch shape."""
    return xp.stack([xp.stack(row, axis=-1) for row in rows], axis=-2)


def _embed(xp, A3, t):
    """[[A3, t], [0, 0, 0, 1]] for A3 (..., 3, 3) and t (..., 3)."""
    batch = tuple(np.broadcast_shapes(tuple(A3.shape[:-2]), tuple(t.shape[:-1])))
    A3 = xp.broadcast_to(A3, batch + (3, 3))
    t = xp.broadcast_to(t, batch + (3,))
    top = xp.concat([A3, t[..., None]], axis=-1)
    bottom = xp.broadcast_to(xp.asarray([0.0, 0.0, 0.0, 1.0], dtype=A3.dtype), batch + (1, 4))
    return xp.concat([top, bottom], axis=-2)


def _eye3(xp, like, batch):
    return xp.broadcast_to(xp.eye(3, dtype=like.dtype), tuple(batch) + (3, 3))


def _differs(xp, x, want):
    """x != want where x is not NaN (a NaN entry is not evidence of the wrong structure: it
    propagates instead)."""
    return (x != want) & ~xp.isnan(x)


def _nan_where_nan(xp, M, result):
    """NaN anywhere in M makes the whole answer NaN: the closed forms copy constant entries
    that would otherwise hide it."""
    has = xp.any(xp.isnan(M), axis=(-2, -1))
    return xp.where(has[..., None, None], xp.asarray(float("nan"), dtype=result.dtype), result)


def _last_row_bad(xp, M):
    want = xp.asarray([0.0, 0.0, 0.0, 1.0], dtype=M.dtype)
    return xp.any(_differs(xp, M[..., 3, :], want), axis=-1)


def matmul(xp, A, B):
    """A @ B by explicit dot products: bit-for-bit the same whatever the batch."""
    return xp.sum(A[..., :, :, None] * B[..., None, :, :], axis=-2)


def _matvec(xp, M, p):
    return xp.sum(M * p[..., None, :], axis=-1)


def _not_orthonormal(xp, R):
    """|R^T R - I| > ORTHO_TOL u somewhere (spec.transforms.ORTHO_TOL)."""
    G = matmul(xp, xp.matrix_transpose(R), R)
    u = unit_roundoff(xp, R.dtype)
    return xp.any(xp.abs(G - xp.eye(3, dtype=R.dtype)) > S.ORTHO_TOL * u, axis=(-2, -1))


# --- homogeneous coordinates ------------------------------------------------------------------------

@implements("homog.to_cartesian")
def to_cartesian(P):
    """[X, Y, Z, W] -> (X/W, Y/W, Z/W); W = 0 (a vector) is not a point.

    Divided as (X 2^-e) / f with W = f 2^e, f in [0.5, 1): the divisor's reciprocal (which XLA
    forms) can then neither underflow nor overflow."""
    xp, (P,) = asarrays(P=P)
    need_shape("P", P, (4,))
    X, W = P[..., :3], P[..., 3:4]
    f, e = frexp(xp, W)
    # X 2^-e first: it overflows only where the quotient does (f < 1), and where it underflows
    # the division by f in [0.5, 1) at most doubles that rounding (within the bound's 2 eta)
    q = times_pow2(xp, X, -e) / f
    q = xp.where(xp.isfinite(W), q, X / W)  # W = inf or NaN: as the plain division has it
    return reject(xp, W[..., 0] == 0, q, "P", S.W_POINT_RULE)


@implements("homog.from_cartesian")
def from_cartesian(p, w):
    """(x, y, z), w -> [x w, y w, z w, w], w != 0."""
    xp, (p, w) = asarrays(p=p, w=w)
    need_shape("p", p, (3,))
    ww = xp.broadcast_to(w[..., None], tuple(np.broadcast_shapes(tuple(p.shape[:-1]), tuple(w.shape))) + (1,))
    out = xp.concat([p * ww, ww], axis=-1)
    return reject(xp, w == 0, out, "w", "must not be 0: W = 0 is a vector, not a point")


# --- applying and composing ----------------------------------------------------------------------

@implements("transform.apply")
def apply(M, P):
    """P' = M P for a homogeneous point (W != 0) or vector (W = 0)."""
    xp, (M, P) = asarrays(M=M, P=P)
    need_shape("M", M, (4, 4))
    need_shape("P", P, (4,))
    return _matvec(xp, M, P)


@implements("transform.compose")
def compose(A, B):
    """A B: the transform that applies B first, then A."""
    xp, (A, B) = asarrays(A=A, B=B)
    need_shape("A", A, (4, 4))
    need_shape("B", B, (4, 4))
    return matmul(xp, A, B)


# --- the elementary transforms ---------------------------------------------------------------------

@implements("transform.translation")
def translation(t):
    """T(t) = [[I, t], [0, 1]]."""
    xp, (t,) = asarrays(t=t)
    need_shape("t", t, (3,))
    return _embed(xp, _eye3(xp, t, t.shape[:-1]), t)


def _diag4(xp, d):
    """diag(d_x, d_y, d_z, 1) for d (..., 3)."""
    z = xp.zeros_like(d[..., 0])
    o = xp.ones_like(z)
    return _assemble(xp, [[d[..., 0], z, z, z], [z, d[..., 1], z, z], [z, z, d[..., 2], z], [z, z, z, o]])


@implements("transform.scale")
def scale(s):
    """S(s) = diag(s_x, s_y, s_z, 1)."""
    xp, (s,) = asarrays(s=s)
    need_shape("s", s, (3,))
    return _diag4(xp, s)


@implements("transform.symmetry")
def symmetry(about, like=None):
    """The symmetry about an axis ('x', 'y', 'z': a half-turn), a coordinate plane ('yz', 'xz',
    'xy': a reflection) or the origin. ``like``: an array whose library and dtype to use."""
    _choice("about", about, S.SYMMETRY_SIGNS, S.SYMMETRY_RULE)
    d = [float(x) for x in S.SYMMETRY_SIGNS[about]]
    if like is None:
        xp, (d,) = asarrays(d=d)
    else:
        xp, (_, d) = asarrays(like=like, d=d)  # d is read in like's library, with its dtype
    return _diag4(xp, d)


@implements("transform.shear")
def shear(plane, sh):
    """The shear in directions ``plane`` ('yz', 'xz', 'xy') by the factors sh, driven by the
    remaining coordinate (the seed's three shear matrices)."""
    _choice("plane", plane, S.SHEAR_PLANES, S.SHEAR_RULE)
    xp, (sh,) = asarrays(sh=sh)
    need_shape("sh", sh, (2,))
    k, (a, b) = S.SHEAR_PLANES[plane]
    z = xp.zeros_like(sh[..., 0])
    o = xp.ones_like(z)
    rows = [[o if i == j else z for j in range(4)] for i in range(4)]
    rows[a][k], rows[b][k] = sh[..., 0], sh[..., 1]
    return _assemble(xp, rows)


@implements("transform.shear_cot")
def shear_cot(theta):
    """H(theta): x' = x + y cot(theta)."""
    xp, (theta,) = asarrays(theta=theta)
    z = xp.zeros_like(theta)
    o = xp.ones_like(z)
    cot = xp.cos(theta) / xp.sin(theta)
    H = _assemble(xp, [[o, cot, z, z], [z, o, z, z], [z, z, o, z], [z, z, z, o]])
    return reject(xp, theta == 0, H, "theta", S.SHEAR_COT_RULE)


def rotation_rows(xp, axis, angle, size):
    c, s = xp.cos(angle), xp.sin(angle)
    z = xp.zeros_like(angle)
    o = xp.ones_like(z)
    i, j = S.plane_of(axis)
    rows = [[o if r == q else z for q in range(size)] for r in range(size)]
    rows[i][i], rows[i][j], rows[j][i], rows[j][j] = c, -s, s, c
    return _assemble(xp, rows)


def _rotation(axis, size):
    def rot(angle):
        xp, (angle,) = asarrays(angle=angle)
        return rotation_rows(xp, axis, angle, size)

    rot.__name__ = f"rotate_{axis}" if size == 4 else f"rotation_{axis}"
    rot.__doc__ = (f"R_{axis}(angle), {size}x{size}: the active, right-handed rotation about the axis {axis}"
                   + (" (homogeneous)." if size == 4 else "."))
    return rot


rotate_x = implements("transform.rotate_x")(_rotation("x", 4))
rotate_y = implements("transform.rotate_y")(_rotation("y", 4))
rotate_z = implements("transform.rotate_z")(_rotation("z", 4))
rotation_x = implements("rotation.x")(_rotation("x", 3))
rotation_y = implements("rotation.y")(_rotation("y", 3))
rotation_z = implements("rotation.z")(_rotation("z", 3))


@implements("rotation.2d")
def rotation_2d(angle):
    """[[cos, -sin], [sin, cos]]: counter-clockwise by angle."""
    xp, (angle,) = asarrays(angle=angle)
    c, s = xp.cos(angle), xp.sin(angle)
    return _assemble(xp, [[c, -s], [s, c]])


# --- rotation (or any affine transform) about a fixed point ---------------------------------------

@implements("transform.about_point")
def about_point(M, p):
    """T(p) M T(-p) = [[A, a + p - A p], [0, 1]] for affine M = [[A, a], [0, 1]]."""
    xp, (M, p) = asarrays(M=M, p=p)
    need_shape("M", M, (4, 4))
    need_shape("p", p, (3,))
    A = M[..., :3, :3]
    col = M[..., :3, 3] + (p - _matvec(xp, A, p))
    out = _embed(xp, A, col)
    out = _nan_where_nan(xp, M, reject(xp, _last_row_bad(xp, M), out, "M", S.AFFINE_RULE))
    return out


# --- inverses ------------------------------------------------------------------------------------

def _inf_norm(xp, M):
    return xp.max(xp.sum(xp.abs(M), axis=-1), axis=-1)


def _equilibrate(xp, M):
    """(R M C, E_r, E_c) with R = diag(2^-E_r), C = diag(2^-E_c): each row, then each column,
    scaled to largest entry in [1, 2) (spec.transforms.equilibrate). The exponents are found
    exactly from frexp (E_r = max_j e_ij, E_c = max_i (e_ij - E_r_i), e = floor(log2 |M|)), and
    each entry is scaled once, by 2^-(E_r + E_c): a row's small entry is never rounded on the way
    to its column's scale."""
    e = exponent(xp, M)
    nonzero = (M != 0) & xp.isfinite(M)
    very_low = xp.full_like(e, -(2 ** 20))
    e_or_low = xp.where(nonzero, e, very_low)
    Er = xp.max(e_or_low, axis=-1)
    Er = xp.where(Er == -(2 ** 20), xp.zeros_like(Er), Er)  # a zero row: left as it is (singular)
    shifted = xp.where(nonzero, e - Er[..., :, None], very_low)
    Ec = xp.max(shifted, axis=-2)
    Ec = xp.where(Ec == -(2 ** 20), xp.zeros_like(Ec), Ec)
    return times_pow2(xp, M, -(Er[..., :, None] + Ec[..., None, :])), Er, Ec


@implements("transform.invert")
def invert(M):
    """M^-1: M equilibrated by powers of two (rows, then columns), inverted by the library's LU with
    partial pivoting, and scaled back. Singular M, and M singular to working
    precision (u kappa(R M C) > 2^-10 after power-of-two equilibration, where no digit of the
    answer would be right), raise;
    matrices with a NaN give NaN (the others in a batch are answered as usual)."""
    xp, (M,) = asarrays(M=M)
    need_shape("M", M, (4, 4))
    finite = xp.all(xp.isfinite(M), axis=(-2, -1))
    eye = xp.eye(4, dtype=M.dtype)
    safe = xp.where(finite[..., None, None], M, eye)  # a NaN matrix must not stop the others
    Meq, Er, Ec = _equilibrate(xp, safe)
    try:
        Xeq = xp.linalg.inv(Meq)
    except Exception as e:  # numpy's LinAlgError; torch's (a RuntimeError) is named the same
        if not (isinstance(e, np.linalg.LinAlgError) or "LinAlgError" in type(e).__name__):
            raise
        raise DomainError("M", S.INVERT_RULE) from None
    kappa = _inf_norm(xp, Meq) * _inf_norm(xp, Xeq)
    bad = ~(unit_roundoff(xp, M.dtype) * kappa <= float(S.INVERT_LIMIT))  # NaN or inf from finite M: singular
    # X = C Xeq R: entry (i, j) scaled by 2^-(Ec_i + Er_j), in one times_pow2
    X = times_pow2(xp, Xeq, -(Ec[..., :, None] + Er[..., None, :]))
    X = reject(xp, bad & finite, X, "M", S.INVERT_RULE)
    X = xp.where(finite[..., None, None], X, xp.asarray(float("nan"), dtype=X.dtype))
    return X


@implements("transform.translation_inverse")
def translation_inverse(M):
    """T(t)^-1 = T(-t)."""
    xp, (M,) = asarrays(M=M)
    need_shape("M", M, (4, 4))
    bad = _last_row_bad(xp, M) | xp.any(_differs(xp, M[..., :3, :3], xp.eye(3, dtype=M.dtype)), axis=(-2, -1))
    out = translation(-M[..., :3, 3])
    return _nan_where_nan(xp, M, reject(xp, bad, out, "M", S.TRANSLATION_RULE))


@implements("transform.scale_inverse")
def scale_inverse(M):
    """S(s)^-1 = S(1/s)."""
    xp, (M,) = asarrays(M=M)
    need_shape("M", M, (4, 4))
    d = xp.stack([M[..., 0, 0], M[..., 1, 1], M[..., 2, 2]], axis=-1)
    off = M[..., :3, :3] * (1 - xp.eye(3, dtype=M.dtype))  # the off-diagonal entries, diagonal zeroed
    bad = (_last_row_bad(xp, M) | xp.any(_differs(xp, off, 0.0), axis=(-2, -1))
           | xp.any(_differs(xp, M[..., :3, 3], 0.0), axis=-1) | xp.any(d == 0, axis=-1))
    safe = xp.where(d == 0, xp.ones_like(d), d)
    out = _nan_where_nan(xp, M, reject(xp, bad, _diag4(xp, 1 / safe), "M", S.SCALE_RULE))
    return out


@implements("transform.rotation_inverse")
def rotation_inverse(M):
    """R^-1 = R^T for M = [[R, 0], [0, 1]], R orthonormal (checked)."""
    xp, (M,) = asarrays(M=M)
    need_shape("M", M, (4, 4))
    bad = (_last_row_bad(xp, M) | xp.any(_differs(xp, M[..., :3, 3], 0.0), axis=-1)
           | _not_orthonormal(xp, M[..., :3, :3]))
    return reject(xp, bad, xp.matrix_transpose(M), "M", S.ROTATION_RULE)


@implements("transform.rigid_inverse")
def rigid_inverse(M):
    """[[R, t], [0, 1]]^-1 = [[R^T, -R^T t], [0, 1]], R orthonormal (checked)."""
    xp, (M,) = asarrays(M=M)
    need_shape("M", M, (4, 4))
    Rt = xp.matrix_transpose(M[..., :3, :3])
    out = _embed(xp, Rt, -_matvec(xp, Rt, M[..., :3, 3]))
    bad = _last_row_bad(xp, M) | _not_orthonormal(xp, M[..., :3, :3])
    return _nan_where_nan(xp, M, reject(xp, bad, out, "M", S.RIGID_RULE))


# --- instancing and keyframing ---------------------------------------------------------------------

@implements("transform.instance")
def instance(s, R, t):
    """T(t) R S(s) = [[R diag(s), t], [0, 1]]: scale, then orient, then locate."""
    xp, (s, R, t) = asarrays(s=s, R=R, t=t)
    need_shape("s", s, (3,))
    need_shape("R", R, (3, 3))
    need_shape("t", t, (3,))
    return _embed(xp, R * s[..., None, :], t)


def _lerp(a, b, u):
    return (1 - u) * a + u * b


@implements("keyframe.translation")
def key_translation(t0, t1, u):
    """T((1 - u) t0 + u t1): exactly T(t0) at u = 0 and T(t1) at u = 1."""
    xp, (t0, t1, u) = asarrays(t0=t0, t1=t1, u=u)
    need_shape("t0", t0, (3,))
    need_shape("t1", t1, (3,))
    t = _lerp(t0, t1, u[..., None])
    T = _embed(xp, _eye3(xp, t, t.shape[:-1]), t)
    return reject(xp, (u < 0) | (u > 1), T, "u", S.KEY_RULE)


@implements("keyframe.matrix_lerp")
def matrix_lerp(R0, R1, u):
    """(1 - u) R0 + u R1 entry by entry: the seed's counterexample (not a rotation in between)."""
    xp, (R0, R1, u) = asarrays(R0=R0, R1=R1, u=u)
    need_shape("R0", R0, (3, 3))
    need_shape("R1", R1, (3, 3))
    out = reject(xp, (u < 0) | (u > 1), _lerp(R0, R1, u[..., None, None]), "u", S.KEY_RULE)
    return out

