"""Chapter 5: projections and the display pipeline. The seed's perspective and parallel
projections onto z = d and their matrices; the view matrix (gluLookAt); the projection matrices
(glFrustum, gluPerspective, glOrtho, and the [0, 1]-depth _zo alternatives); the viewport
transform and the pixel that contains a point.

Conventions (spec.projections): OpenGL eye space (looking down -z), NDC depth [-1, 1] (the _zo
IDs: [0, 1]), column vectors, matrices indexed [row, column]. Differences and sums that overflow
although the answer does not are taken from halves; x d / z is formed on exact mantissas and
exponents so that it is right wherever it is representable."""
from __future__ import annotations

import numpy as np

from cgconform.spec.projections import FAR_RULE, LOOK_AT_REJECT, NEAR_RULE, SIZE_RULES, UP_RULE, pi_below

from .core import (asarrays, binade_factors, exponent, implements, lastdot, need_shape, pow2, reject, to_binade,
                   unit_roundoff)
from .euclid import cross_kernel, sqrt_sumsq

__all__ = ["perspective_project", "perspective_matrix", "parallel_project", "parallel_matrix", "look_at",
           "frustum", "frustum_zo", "perspective", "ortho", "ortho_zo", "viewport", "pixel"]

_RIGHT = "must differ from left (a frustum of zero width)"
_TOP = "must differ from bottom (a frustum of zero height)"


# --- helpers -----------------------------------------------------------------------------------

def _stack(xp, comps, axis=-1):
    return xp.stack(list(xp.broadcast_arrays(*comps)), axis=axis)


def _matrix(xp, rows):
    flat = list(xp.broadcast_arrays(*[e for row in rows for e in row]))
    return xp.stack([xp.stack(flat[4 * i:4 * i + 4], axis=-1) for i in range(4)], axis=-2)


def _scalars(*pairs):
    for name, x in pairs:
        need_shape(name, x, ())


def _bits(xp, dtype):
    return 53 if float(xp.finfo(dtype).eps) == 2.0 ** -52 else 24


def _split(xp, x):
    """x = m 2^e exactly, |m| in [1, 2) (m = 0 for x = 0): m by multiplying with two normal powers
    of two (gradients flow; torch's ldexp has none for negative exponents), e an integer array."""
    E = exponent(xp, x)
    f, g = binade_factors(xp, E, x)
    return x * f * g, E


def _times_pow2(xp, like, K):
    """Multiply ``like`` by 2^K as three factors 2^k (each normal): only the last may round."""
    bits = _bits(xp, like.dtype)
    lo, hi = (-1082, 1028) if bits == 53 else (-154, 132)
    K = xp.clip(K, lo, hi) if hasattr(xp, "clip") else xp.where(K < lo, lo, xp.where(K > hi, hi, K))
    k1 = K // 3
    k2 = (K - k1) // 2
    k3 = K - k1 - k2
    return like * pow2(xp, k1, like) * pow2(xp, k2, like) * pow2(xp, k3, like)


def _mul_div(xp, x, d, z):
    """x d / z, right wherever it is representable: (m_x m_d) / m_z in [1/2, 4), then 2^K."""
    mx, ex = _split(xp, x)
    md, ed = _split(xp, d)
    mz, ez = _split(xp, z)
    mz = xp.where(mz == 0, xp.ones_like(mz), mz)
    return _times_pow2(xp, (mx * md) / mz, ex + ed - ez)


def _overflowed(xp, r, a, b):
    return xp.isinf(r) & xp.isfinite(a) & xp.isfinite(b)


def _sum_diff(xp, a, b):
    """(a + b, a - b, halved): both from halves a/2 +- b/2 where either overflowed (exact at
    that size), so that their ratio is unchanged."""
    s, d = a + b, a - b
    h = _overflowed(xp, s, a, b) | _overflowed(xp, d, a, b)
    return xp.where(h, 0.5 * a + 0.5 * b, s), xp.where(h, 0.5 * a - 0.5 * b, d), h


def _k_over_diff(xp, k, d, h):
    """k / (a - b) given d = a - b (halved where h): (k/2) / d there."""
    den = xp.where(d == 0, xp.ones_like(d), d)
    return xp.where(h, (0.5 * k) / den, k / den)


# --- the seed's projections onto z = d -------------------------------------------------------

@implements("project.perspective")
def perspective_project(A, d):
    """A' = [x d/z, y d/z, d]: the seed's perspective projection onto z = d, COP at the origin."""
    xp, (A, d) = asarrays(A=A, d=d)
    need_shape("A", A, (3,))
    _scalars(("d", d))
    x, y, z = A[..., 0], A[..., 1], A[..., 2]
    zs = xp.where(z == 0, xp.ones_like(z), z)
    out = _stack(xp, [_mul_div(xp, x, d, zs), _mul_div(xp, y, d, zs), d])
    out = reject(xp, z == 0, out, "A", "must not lie in the plane z = 0 of the COP (the line through the COP "
                                       "and A is parallel to the plane of projection)")
    return reject(xp, d == 0, out, "d", "must be nonzero (a plane of projection through the COP maps every "
                                        "point to it)")


@implements("project.perspective_matrix")
def perspective_matrix(d):
    """The seed's [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1/d,0]]."""
    xp, (d,) = asarrays(d=d)
    _scalars(("d", d))
    o, l = xp.zeros_like(d), xp.ones_like(d)
    inv = l / xp.where(d == 0, l, d)
    M = _matrix(xp, [[l, o, o, o], [o, l, o, o], [o, o, l, o], [o, o, inv, o]])
    return reject(xp, d == 0, M, "d", "must be nonzero (1/d: a plane of projection through the COP)")


@implements("project.parallel")
def parallel_project(A, d):
    """A' = [x, y, d] (a NaN z propagates into x', y': NaN in, NaN out)."""
    xp, (A, d) = asarrays(A=A, d=d)
    need_shape("A", A, (3,))
    _scalars(("d", d))
    x, y, z = A[..., 0], A[..., 1], A[..., 2]
    bad = xp.isnan(z)
    return _stack(xp, [xp.where(bad, z, x), xp.where(bad, z, y), d])


@implements("project.parallel_matrix")
def parallel_matrix(d):
    """The seed's [[1,0,0,0],[0,1,0,0],[0,0,0,d],[0,0,0,1]]."""
    xp, (d,) = asarrays(d=d)
    _scalars(("d", d))
    o, l = xp.zeros_like(d), xp.ones_like(d)
    return _matrix(xp, [[l, o, o, o], [o, l, o, o], [o, o, o, d], [o, o, o, l]])


# --- the view matrix ---------------------------------------------------------------------------

def _direction(xp, v):
    s, _ = to_binade(xp, v)
    n = sqrt_sumsq(xp, s)
    return s / xp.where(n == 0, xp.ones_like(n), n)[..., None]


def _view_direction(xp, eye, target):
    """A positive multiple of target - eye, computed so that it neither overflows (halves) nor
    underflows: where both points are small (below 2^(emin + 2p)) they are first scaled up by
    2^(2p), exactly, so that a nonzero difference is never subnormal (nor flushed to 0)."""
    bits = _bits(xp, eye.dtype)
    emin = -1022 if bits == 53 else -126
    m = xp.maximum(xp.max(xp.abs(eye), axis=-1, keepdims=True), xp.max(xp.abs(target), axis=-1, keepdims=True))
    small = m < 2.0 ** (emin + 2 * bits)
    up = xp.where(small, xp.asarray(2.0 ** (2 * bits), dtype=eye.dtype), xp.asarray(1.0, dtype=eye.dtype))
    t, e = target * up, eye * up
    D = t - e
    ovf = xp.any(_overflowed(xp, D, t, e), axis=-1, keepdims=True)
    return xp.where(ovf, 0.5 * t - 0.5 * e, D)


@implements("view.look_at")
def look_at(eye, target, up):
    """World -> eye (gluLookAt): f = (target - eye)/|target - eye|, s = normalize(f x up),
    u = s x f; rows [s, -s.eye], [u, -u.eye], [-f, f.eye], [0, 0, 0, 1]."""
    xp, (eye, target, up) = asarrays(eye=eye, target=target, up=up)
    for name, v in (("eye", eye), ("target", target), ("up", up)):
        need_shape(name, v, (3,))
    D = _view_direction(xp, eye, target)
    D, eye_b, up = xp.broadcast_arrays(D, eye, up)
    f = _direction(xp, D)
    ups, _ = to_binade(xp, up)
    c = cross_kernel(xp, f, ups)
    u = unit_roundoff(xp, D.dtype)
    bad_up = lastdot(xp, c, c) <= (LOOK_AT_REJECT * u) ** 2 * lastdot(xp, ups, ups)
    s = _direction(xp, c)
    v = cross_kernel(xp, s, f)
    o, l = xp.zeros_like(D[..., 0]), xp.ones_like(D[..., 0])
    rows = [[s[..., 0], s[..., 1], s[..., 2], -lastdot(xp, s, eye_b)],
            [v[..., 0], v[..., 1], v[..., 2], -lastdot(xp, v, eye_b)],
            [-f[..., 0], -f[..., 1], -f[..., 2], lastdot(xp, f, eye_b)],
            [o, o, o, l]]
    M = _matrix(xp, rows)
    M = reject(xp, xp.all(D == 0, axis=-1), M, "target",
               "must differ from eye (the view direction target - eye is the zero vector)")
    return reject(xp, bad_up, M, "up", UP_RULE)


# --- projection matrices -----------------------------------------------------------------------

def _two_n_over(xp, n, d, h):
    """2n / (a - b) given d = a - b (halved where h), never forming an overflowing 2n."""
    big = xp.abs(n) > float(xp.finfo(n.dtype).max) / 2
    den = xp.where(d == 0, xp.ones_like(d), d)
    return xp.where(h | big, n / xp.where(h, den, 0.5 * den), (2 * n) / den)


def _lrbt(xp, left, right, bottom, top):
    srl, drl, hrl = _sum_diff(xp, right, left)
    stb, dtb, htb = _sum_diff(xp, top, bottom)
    return (srl, drl, hrl), (stb, dtb, htb)


def _check_lrbt(xp, M, left, right, bottom, top):
    M = reject(xp, right == left, M, "right", _RIGHT)
    return reject(xp, top == bottom, M, "top", _TOP)


def _frustum(left, right, bottom, top, near, far, zo):
    xp, (left, right, bottom, top, near, far) = asarrays(left=left, right=right, bottom=bottom, top=top,
                                                         near=near, far=far)
    _scalars(("left", left), ("right", right), ("bottom", bottom), ("top", top), ("near", near), ("far", far))
    (srl, drl, hrl), (stb, dtb, htb) = _lrbt(xp, left, right, bottom, top)
    o = xp.zeros_like(near)
    fn = far - near
    q = far / xp.where(fn == 0, xp.ones_like(fn), fn)  # f / (f - n) >= 1 for 0 < n < f
    if zo:
        m22, m23 = -q, -(near * q)
    else:
        sfn, dfn, hfn = _sum_diff(xp, far, near)
        m22 = -(sfn / xp.where(dfn == 0, xp.ones_like(dfn), dfn))
        m23 = -((2 * near) * q)
    rows = [[_two_n_over(xp, near, drl, hrl), o, srl / xp.where(drl == 0, xp.ones_like(drl), drl), o],
            [o, _two_n_over(xp, near, dtb, htb), stb / xp.where(dtb == 0, xp.ones_like(dtb), dtb), o],
            [o, o, m22, m23],
            [o, o, -xp.ones_like(near), o]]
    M = _check_lrbt(xp, _matrix(xp, rows), left, right, bottom, top)
    M = reject(xp, ~(near > 0) & ~xp.isnan(near), M, "near", NEAR_RULE)
    return reject(xp, far <= near, M, "far", FAR_RULE)


@implements("view.frustum")
def frustum(left, right, bottom, top, near, far):
    """glFrustum: the perspective frustum onto the NDC cube, depth [-1, 1]."""
    return _frustum(left, right, bottom, top, near, far, zo=False)


@implements("view.frustum_zo")
def frustum_zo(left, right, bottom, top, near, far):
    """glm frustumRH_ZO: as glFrustum, NDC depth [0, 1] (Direct3D, Vulkan)."""
    return _frustum(left, right, bottom, top, near, far, zo=True)


@implements("view.perspective")
def perspective(fovy, aspect, near, far):
    """gluPerspective (fovy in radians): f = cot(fovy/2) = 1/tan(fovy/2)."""
    xp, (fovy, aspect, near, far) = asarrays(fovy=fovy, aspect=aspect, near=near, far=far)
    _scalars(("fovy", fovy), ("aspect", aspect), ("near", near), ("far", far))
    t = xp.tan(0.5 * fovy)
    one = xp.ones_like(t)
    # tan(fovy / 2) underflows to 0 only for a subnormal fovy, whose exact cot overflows: inf
    cot = xp.where(t == 0, xp.asarray(float("inf"), dtype=t.dtype), one / xp.where(t == 0, one, t))
    o = xp.zeros_like(near)
    fn = far - near
    q = far / xp.where(fn == 0, xp.ones_like(fn), fn)
    sfn, dfn, _ = _sum_diff(xp, far, near)
    rows = [[cot / xp.where(aspect == 0, one, aspect), o, o, o],
            [o, cot, o, o],
            [o, o, -(sfn / xp.where(dfn == 0, xp.ones_like(dfn), dfn)), -((2 * near) * q)],
            [o, o, -xp.ones_like(near), o]]
    M = _matrix(xp, rows)
    pi = pi_below(np.float32 if _bits(xp, fovy.dtype) == 24 else np.float64)
    M = reject(xp, (fovy <= 0) | (fovy > pi), M, "fovy", "must lie in (0, pi) radians (the vertical field of view)")
    M = reject(xp, aspect <= 0, M, "aspect", "must be positive (width / height)")
    M = reject(xp, near <= 0, M, "near", NEAR_RULE)
    return reject(xp, far <= near, M, "far", FAR_RULE)


def _ortho(left, right, bottom, top, near, far, zo):
    xp, (left, right, bottom, top, near, far) = asarrays(left=left, right=right, bottom=bottom, top=top,
                                                         near=near, far=far)
    _scalars(("left", left), ("right", right), ("bottom", bottom), ("top", top), ("near", near), ("far", far))
    (srl, drl, hrl), (stb, dtb, htb) = _lrbt(xp, left, right, bottom, top)
    sfn, dfn, hfn = _sum_diff(xp, far, near)
    o, l = xp.zeros_like(near), xp.ones_like(near)
    two = 2 * l
    if zo:
        depth = [o, o, -_k_over_diff(xp, l, dfn, hfn), -_k_over_diff(xp, near, dfn, hfn)]
    else:
        depth = [o, o, -_k_over_diff(xp, two, dfn, hfn), -(sfn / xp.where(dfn == 0, l, dfn))]
    rows = [[_k_over_diff(xp, two, drl, hrl), o, o, -(srl / xp.where(drl == 0, l, drl))],
            [o, _k_over_diff(xp, two, dtb, htb), o, -(stb / xp.where(dtb == 0, l, dtb))],
            depth, [o, o, o, l]]
    M = _check_lrbt(xp, _matrix(xp, rows), left, right, bottom, top)
    return reject(xp, far == near, M, "far", "must differ from near (a box of zero depth)")


@implements("view.ortho")
def ortho(left, right, bottom, top, near, far):
    """glOrtho: the box [l, r] x [b, t] x [-far, -near] onto the NDC cube, depth [-1, 1]."""
    return _ortho(left, right, bottom, top, near, far, zo=False)


@implements("view.ortho_zo")
def ortho_zo(left, right, bottom, top, near, far):
    """glm orthoRH_ZO: as glOrtho, NDC depth [0, 1]."""
    return _ortho(left, right, bottom, top, near, far, zo=True)


# --- viewport and pixels -------------------------------------------------------------------------

def _window(ndc, x, y, width, height):
    xp, (ndc, x, y, width, height) = asarrays(ndc=ndc, x=x, y=y, width=width, height=height)
    need_shape("ndc", ndc, (3,))
    _scalars(("x", x), ("y", y), ("width", width), ("height", height))
    X, Y, Z = ndc[..., 0], ndc[..., 1], ndc[..., 2]
    W = _stack(xp, [x + (X + 1) * (0.5 * width), y + (Y + 1) * (0.5 * height), (Z + 1) * 0.5])
    W = reject(xp, width < 0, W, "width", SIZE_RULES[0][1])
    return xp, reject(xp, height < 0, W, "height", SIZE_RULES[1][1])


@implements("view.viewport")
def viewport(ndc, x, y, width, height):
    """NDC -> window: [x + (X+1) w/2, y + (Y+1) h/2, (Z+1)/2] (glViewport, glDepthRange(0, 1))."""
    return _window(ndc, x, y, width, height)[1]


@implements("view.pixel")
def pixel(ndc, x, y, width, height):
    """The pixel (i, j) = floor of the window point: pixel (i, j) covers [i, i+1) x [j, j+1)."""
    xp, W = _window(ndc, x, y, width, height)
    Z = W[..., 2:]  # NaN in, NaN out: the depth is not part of the answer but its NaN is
    return xp.floor(xp.where(xp.isnan(Z), Z, W[..., :2]))
