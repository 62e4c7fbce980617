"""Laws of chapter 5, the display pipeline (view.*): view.look_at, the projection matrices
(view.frustum, view.frustum_zo, view.ortho, view.ortho_zo, view.perspective) and the viewport and
pixels (view.viewport, view.pixel).

As in chapter 3 (properties/planes.py), every bound is composed from the spec bounds of what the
law composes (``bound_of`` in properties/projections.py: c (u scale + eta) per component at the
exact inputs actually used), propagated exactly through what the law itself computes: products of a
target's matrix with a point are formed exactly (Fractions), their errors bounded by interval
propagation (``mv_err``: sum_j (|M_ij| + B_ij) E_j + B_ij |p_j|), and perspective divisions by the
exact quotient rule (``quot_err``). Where the law rounds (a sum of points, a point passed on to
the next stage) the rounding is known exactly and added as it is. No hand-set tolerances."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec.exact import MP, to_mp, unit_roundoff, vcross, vdot, vnorm, vsub
from cgconform.spec.projections import LOOK_AT_SURE, pi_below

from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import accuracy_law, as_mp, flat, nan_law, rejects_law, skip_if_flushed
from .law import OutOfDomain, Violation, dtype_of, law
from .projections import (V, abs_err, answer, as_fractions, bound4, bound_of, call, check_bound, exact_answer, as_float,
                          homogeneous, mv, mv_err, positives, quot_err, scalar)
from .strategies import case, cast, floats, magnitudes, scalars


# --- view.look_at -------------------------------------------------------------------------------

def _sin_fu(eye, target, up):
    """sin^2 of the angle between target - eye and up, exactly (a Fraction)."""
    D = vsub(target, eye)
    c = vcross(D, up)
    den = vdot(D, D) * vdot(up, up)
    return vdot(c, c) / den if den != 0 else Fraction(0)


def _look_cases(dtype):
    p = 24 if np.dtype(dtype) == np.float32 else 53
    mod = st.lists(floats(dtype, -8.0, 8.0), min_size=3, max_size=3).map(lambda x: cast(dtype, x))
    generic = case(eye=V(dtype), target=V(dtype), up=V(dtype))

    def near_parallel(eye, target, m, k, j, sign):
        e, t = eye.astype(np.float64), target.astype(np.float64)
        D = t - e
        n = cr.norm(D)
        w = np.cross(D, m.astype(np.float64))
        if n == 0 or not np.isfinite(n) or cr.norm(w) == 0:
            return None
        up = sign * 2.0 ** j * (D / n + 2.0 ** -k * w / cr.norm(w))
        return {"eye": eye, "target": target, "up": cast(dtype, up)}

    nearly = st.builds(near_parallel, mod, mod, mod, st.integers(0, p - 4), st.integers(-20, 20),
                       st.sampled_from([1.0, -1.0])).filter(lambda c: c is not None)

    def close(eye, m, k, up):
        return {"eye": eye, "target": cast(dtype, eye.astype(np.float64) + 2.0 ** -k * m.astype(np.float64)),
                "up": up}

    close_ = st.builds(close, mod, mod, st.integers(0, 40), mod)

    def scaled(c, s):
        return {k: cast(dtype, v.astype(np.float64) * s) for k, v in c.items()}

    scaled_ = st.builds(scaled, case(eye=mod, target=mod, up=mod), magnitudes(dtype))
    axis = st.builds(lambda e, i, s: {"eye": e, "target": cast(dtype, e.astype(np.float64) + s * np.eye(3)[i]),
                                      "up": cast(dtype, np.eye(3)[(i + 1) % 3])},
                     mod, st.integers(0, 2), st.sampled_from([1.0, -1.0, 3.0]))
    return st.one_of(generic, nearly, close_, scaled_, axis).filter(
        lambda c: all(np.all(np.isfinite(v)) for v in c.values()) and np.any(c["eye"] != c["target"])
        and np.any(c["up"] != 0))


accuracy_law("view.look_at", _look_cases)
nan_law("view.look_at", _look_cases)
rejects_law("view.look_at", lambda dtype: st.builds(lambda e, u: {"eye": e, "target": e.copy(), "up": u},
                                                    V(dtype), V(dtype)),
            "target", "must differ from eye")


def _up_parallel_cases(dtype):
    u = Fraction(unit_roundoff(dtype))
    mod = st.lists(floats(dtype, -8.0, 8.0), min_size=3, max_size=3).map(lambda x: cast(dtype, x))

    def exact(t, j, sign):  # eye = 0: target - eye = target exactly, up a power-of-two multiple
        return {"eye": np.zeros(3, dtype=dtype), "target": t, "up": cast(dtype, sign * 2.0 ** j * t.astype(np.float64))}

    def nearly(e, t, j, k, m):
        D = t.astype(np.float64) - e.astype(np.float64)
        return {"eye": e, "target": t, "up": cast(dtype, 2.0 ** j * (D + 2.0 ** -k * np.abs(D).max() * m))}

    def zero(e, t):
        return {"eye": e, "target": t, "up": np.zeros(3, dtype=dtype)}

    p = 24 if np.dtype(dtype) == np.float32 else 53
    cases = st.one_of(st.builds(exact, mod, st.integers(-10, 10), st.sampled_from([1.0, -1.0])),
                      st.builds(nearly, mod, mod, st.integers(-10, 10), st.integers(p + 2, p + 12),
                                mod.map(lambda x: x.astype(np.float64))),
                      st.builds(zero, mod, mod))

    def sure(c):  # certainly rejected: exact sin(angle) <= 4u (or up = 0), target != eye
        if not (all(np.isfinite(v).all() for v in c.values()) and np.any(c["eye"] != c["target"])):
            return False
        f = [as_fractions(c[k]) for k in ("eye", "target", "up")]
        return _sin_fu(*f) <= (LOOK_AT_SURE * u) ** 2

    return cases.filter(sure)


rejects_law("view.look_at", _up_parallel_cases, "up", "must be nonzero and not parallel to target - eye",
            name="rejects_up")


def _look(target, c):
    dt = dtype_of(c)
    ex = {k: as_fractions(c[k]) for k in ("eye", "target", "up")}
    B = bound4("view.look_at", target, dt, **ex)
    M = exact_answer("view.look_at", **ex)
    Mh = call(target, "view.look_at", eye=c["eye"], target=c["target"], up=c["up"])
    _finite(Mh)
    return ex, M, B, as_fractions(Mh)


@law("eye_to_origin", "view.look_at", _look_cases,
     "the eye maps to the origin: V^ [eye, 1] (formed exactly) is 0 within sum_j B_ij |eye_j| + B_i3")
def _eye_to_origin(target, c):
    ex, M, B, Mh = _look(target, c)
    p = homogeneous(ex["eye"])
    return check_bound(abs_err(mv(Mh, p)[:3], [0, 0, 0]), mv_err(M, B, p, [0] * 4)[:3], "V [eye, 1]")


@law("target_on_axis", "view.look_at", _look_cases,
     "the target maps onto the -z axis at its distance: V^ [target, 1] = (0, 0, -|target - eye|) within "
     "the entries' bounds carried through the product")
def _target_on_axis(target, c):
    ex, M, B, Mh = _look(target, c)
    p = homogeneous(ex["target"])
    L = vnorm(vsub(ex["target"], ex["eye"]))
    return check_bound(abs_err(mv(Mh, p)[:3], [0, 0, -L]), mv_err(M, B, p, [0] * 4)[:3], "V [target, 1]")


@law("rotation", "view.look_at", _look_cases,
     "the rotation block R^ is orthonormal with det +1 (right-handed): |(R^ R^T)_ij - delta_ij| <= "
     "sum_k |R_ik| B_jk + B_ik |R_jk| + B_ik B_jk, and |det R^ - 1| <= prod_i (1 + |B_i|) - 1 "
     "(multilinearity and Hadamard; R the exact rows, |B_i| the rows' bound 2-norms)")
def _rotation(target, c):
    ex, M, B, Mh = _look(target, c)
    R = [[as_mp(x) for x in row[:3]] for row in M[:3]]
    Rh = [row[:3] for row in Mh[:3]]
    Bb = [row[:3] for row in B[:3]]
    err, bound = [], []
    for i in range(3):
        for j in range(3):
            g = sum((Rh[i][k] * Rh[j][k] for k in range(3)), Fraction(0))
            err.append(abs(as_mp(g - (1 if i == j else 0))))
            bound.append(sum((abs(R[i][k]) * Bb[j][k] + Bb[i][k] * abs(R[j][k]) + Bb[i][k] * Bb[j][k]
                              for k in range(3)), MP.mpf(0)))
    (a, b, cc), (d, e, f), (g, h, i) = Rh
    det = a * (e * i - f * h) - b * (d * i - f * g) + cc * (d * h - e * g)
    pad = MP.mpf(1)
    for row in Bb:
        pad *= 1 + MP.sqrt(sum((x ** 2 for x in row), MP.mpf(0)))
    err.append(abs(as_mp(det - 1)))
    bound.append(pad - 1)
    return check_bound(err, bound, f"R R^T - I and det R - 1 (det = {as_float(det)!r})")


@law("up_in_yz", "view.look_at", _look_cases,
     "up maps into the half-plane x = 0, y >= 0 of eye space: R^ up = (0, |up| sin(phi), -|up| cos(phi)) "
     "exactly (phi = angle(target - eye, up)), within sum_k B_ik |up_k|")
def _up_in_yz(target, c):
    ex, M, B, Mh = _look(target, c)
    up = ex["up"]
    D = vsub(ex["target"], ex["eye"])
    want = [0, vnorm(vcross(D, up)) / vnorm(D), -to_mp(vdot(D, up)) / vnorm(D)]
    got = mv([row[:3] for row in Mh[:3]], up)
    bound = mv_err([row[:3] for row in M[:3]], [row[:3] for row in B[:3]], up, [0] * 3)
    return check_bound(abs_err(got, want), bound, "R up")


# --- projection matrices --------------------------------------------------------------------------

def _near_far(dtype):
    p = 24 if np.dtype(dtype) == np.float32 else 53

    def build(n, ratio):
        f = float(cast(dtype, n * ratio))
        return (n, f)

    ratio = st.one_of(floats(np.float64, 1.5, 1000.0),
                      st.integers(1, p - 2).map(lambda k: 1 + 2.0 ** -k),
                      st.integers(1, 100).map(lambda k: 2.0 ** k))
    return st.builds(build, positives(dtype), ratio).filter(lambda nf: np.isfinite(nf[1]) and nf[1] > nf[0] > 0)


def _lr(dtype):
    """(left, right), right != left: symmetric, random, narrow, one-sided, at any scale."""
    pos = positives(dtype, -20, 20)
    sym = pos.map(lambda r: (-r, r))
    rnd = st.tuples(scalars(dtype).map(float), scalars(dtype).map(float))
    narrow = st.builds(lambda r, k: (float(cast(dtype, r * (1 - 2.0 ** -k))), r), pos, st.integers(1, 20))
    shifted = st.builds(lambda a, b: (a, float(cast(dtype, a + b))), pos, pos)
    return st.one_of(sym, rnd, narrow, shifted).filter(lambda lr: lr[0] != lr[1] and all(np.isfinite(lr)))


def _box_case(dtype, nf):
    return st.builds(lambda lr, bt, nf_: {"left": scalar(lr[0], dtype), "right": scalar(lr[1], dtype),
                                          "bottom": scalar(bt[0], dtype), "top": scalar(bt[1], dtype),
                                          "near": scalar(nf_[0], dtype), "far": scalar(nf_[1], dtype)},
                     _lr(dtype), _lr(dtype), nf)


def _frustum_cases(dtype):
    return _box_case(dtype, _near_far(dtype))


def _ortho_near_far(dtype):
    anyf = scalars(dtype).map(float)
    return st.one_of(_near_far(dtype), st.tuples(anyf, anyf), _near_far(dtype).map(lambda nf: (-nf[1], -nf[0]))).filter(
        lambda nf: nf[0] != nf[1])


def _ortho_cases(dtype):
    return _box_case(dtype, _ortho_near_far(dtype))


def _bad(bases, name, values):
    """Bad input for the rejects laws: each of a few base cases (generic, tiny, huge, asymmetric)
    with one input replaced by each bad value (a function of the case): a small finite set, run
    whole (the rules are comparisons; what matters is reaching each edge, e.g. -0.0)."""
    cases = []
    for c in bases:
        for v in values(c):
            cases.append(dict(c, **{name: scalar(v, c[name].dtype)}))
    return st.sampled_from(cases)


def _named(dtype, keys, rows):
    return [{k: scalar(float(cast(dtype, v)), dtype) for k, v in zip(keys, row)} for row in rows]


_BOX = ("left", "right", "bottom", "top", "near", "far")


def _frustum_bases(dtype):
    return _named(dtype, _BOX, [(-1, 1, -1, 1, 1, 10), (-0.5, 2, -3, 0.25, 0.1, 1000),
                                (-2.0 ** -60, 2.0 ** -60, -2.0 ** -61, 2.0 ** -61, 2.0 ** -70, 2.0 ** -50),
                                (-2.0 ** 60, 2.0 ** 61, -2.0 ** 60, 2.0 ** 59, 2.0 ** 50, 2.0 ** 70)])


def _ortho_bases(dtype):
    return _frustum_bases(dtype) + _named(dtype, _BOX, [(-3, -1, 2, 5, -4, -1), (1, -1, 1, -1, 3, -3)])


_BOX_RULES = [
    ("right", lambda c: [float(c["left"])], "must differ from left", "rejects_right"),
    ("top", lambda c: [float(c["bottom"])], "must differ from bottom", "rejects_top"),
]
_NF_RULES = [
    ("near", lambda c: [0.0, -0.0, -float(c["near"]), -1.0], "must be positive", "rejects_near"),
    ("far", lambda c: [float(c["near"]), float(c["near"]) / 2], "must be greater than near", "rejects_far"),
]

for _fid in ("view.frustum", "view.frustum_zo"):
    accuracy_law(_fid, _frustum_cases)
    nan_law(_fid, _frustum_cases)
    for _name, _vals, _rule, _lname in _BOX_RULES + _NF_RULES:
        rejects_law(_fid, (lambda n, v: lambda dtype: _bad(_frustum_bases(dtype), n, v))(_name, _vals), _name, _rule,
                    name=_lname)

for _fid in ("view.ortho", "view.ortho_zo"):
    accuracy_law(_fid, _ortho_cases)
    nan_law(_fid, _ortho_cases)
    for _name, _vals, _rule, _lname in _BOX_RULES + [("far", lambda c: [float(c["near"])], "must differ from near",
                                                      "rejects_far")]:
        rejects_law(_fid, (lambda n, v: lambda dtype: _bad(_ortho_bases(dtype), n, v))(_name, _vals), _name, _rule,
                    name=_lname)


def _box_inputs(c):
    return {k: as_fractions(c[k]) for k in ("left", "right", "bottom", "top", "near", "far")}


def _ndc_check(target, fid, c, points, want, what):
    """Each exact eye-space point p (Fractions) must reach NDC ``want`` through the target's matrix
    (product and division exact): within the matrix's bounds carried through both."""
    dt = dtype_of(c)
    ex = _box_inputs(c)
    B = bound4(fid, target, dt, **ex)
    M = exact_answer(fid, **ex)
    Mh = answer(target, fid, **{k: c[k] for k in ex})
    worst = 0.0
    for p, w in zip(points, want):
        ph = homogeneous(p)
        clip = mv(M, ph)
        E = mv_err(M, B, ph, [0] * 4)
        got = mv(Mh, ph)
        if got[3] == 0:
            raise Violation(f"{what}: W = 0 at {[as_float(x) for x in p]}")
        ndc = [x / got[3] for x in got[:3]]
        bound = [quot_err(clip[i], E[i], clip[3], E[3]) for i in range(3)]
        worst = max(worst, check_bound(abs_err(ndc, w), bound, f"{what}: the point {[as_float(x) for x in p]}"))
    return worst


def _corners_law(fid, perspective, zo):
    z0 = 0 if zo else -1

    def doc():
        return (f"the {'frustum' if perspective else 'box'}'s 8 corners map to the NDC cube's corners: the "
                f"near ones to depth {z0}, the far ones to +1 (points exact, the target's matrix applied and "
                "divided exactly)")

    @law("corners", fid, _frustum_cases if perspective else _ortho_cases, doc())
    def check(target, c):
        ex = _box_inputs(c)
        l, r, b, t, n, f = (ex[k] for k in ("left", "right", "bottom", "top", "near", "far"))
        pts, want = [], []
        for (x, X) in ((l, -1), (r, 1)):
            for (y, Y) in ((b, -1), (t, 1)):
                for (depth, Z) in ((n, z0), (f, 1)):
                    k = depth / n if perspective else 1
                    pts.append([x * k, y * k, -depth])
                    want.append([X, Y, Z])
        return _ndc_check(target, fid, c, pts, want, "corner")

    return check


_corners_law("view.frustum", True, False)
_corners_law("view.frustum_zo", True, True)
_corners_law("view.ortho", False, False)
_corners_law("view.ortho_zo", False, True)


def _depth_cases(dtype):
    def build(c, s, t):
        n, f = float(c["near"]), float(c["far"])
        a, b = sorted((float(cast(dtype, n + s * (f - n))), float(cast(dtype, n + t * (f - n)))))
        return dict(c, d1=scalar(a, dtype), d2=scalar(b, dtype))

    unit = st.one_of(floats(np.float64, 0.0, 1.0), st.integers(1, 60).map(lambda k: 2.0 ** -k))
    return st.builds(build, _frustum_cases(dtype), unit, unit).filter(lambda c: c["d1"] < c["d2"])


def _monotone_law(fid):
    @law("depth_monotone", fid, _depth_cases,
         "depth is monotone: points on the axis at distances d1 < d2 get NDC depths in the same order, "
         "wherever the exact depths differ by more than their two bounds (matrix bounds carried through "
         "the product and the division)")
    def check(target, c):
        dt = dtype_of(c)
        ex = _box_inputs(c)
        B = bound4(fid, target, dt, **ex)
        M = exact_answer(fid, **ex)
        Mh = answer(target, fid, **{k: c[k] for k in ex})
        z, zh, e = [], [], []
        for key in ("d1", "d2"):
            p = [0, 0, -as_fractions(c[key]), 1]
            clip, got = mv(M, p), mv(Mh, p)
            E = mv_err(M, B, p, [0] * 4)
            if got[3] == 0:
                raise Violation("W = 0 on the axis")
            z.append(as_mp(clip[2]) / as_mp(clip[3]))
            zh.append(got[2] / got[3])
            e.append(quot_err(clip[2], E[2], clip[3], E[3]))
        if not z[1] - z[0] > e[0] + e[1]:
            raise OutOfDomain("the two depths are within rounding of each other")
        if not zh[0] < zh[1]:
            raise Violation(f"depth not monotone: distances {float(c['d1'])!r} < {float(c['d2'])!r} give NDC "
                            f"depths {as_float(zh[0])!r}, {as_float(zh[1])!r}")
        return None

    return check


_monotone_law("view.frustum")
_monotone_law("view.frustum_zo")


def _fov(dtype):
    pi = pi_below(dtype)
    return st.one_of(floats(np.float64, 1e-3, 3.0), st.integers(1, 60).map(lambda k: 2.0 ** -k),
                     st.integers(1, 40).map(lambda k: pi * (1 - 2.0 ** -k)), st.just(pi)).map(
        lambda x: float(cast(dtype, x))).filter(lambda x: 0 < x <= pi)


def _persp_view_cases(dtype):
    return st.builds(lambda fov, a, nf: {"fovy": scalar(fov, dtype), "aspect": scalar(a, dtype),
                                         "near": scalar(nf[0], dtype), "far": scalar(nf[1], dtype)},
                     _fov(dtype), positives(dtype, -10, 10, extreme=False), _near_far(dtype))


accuracy_law("view.perspective", _persp_view_cases)
nan_law("view.perspective", _persp_view_cases)
def _persp_bases(dtype):
    return _named(dtype, ("fovy", "aspect", "near", "far"), [(1.0, 1.5, 0.1, 100), (0.5, 0.75, 2.0 ** -20, 2.0 ** 20),
                                                             (3.0, 2.0, 1, 1.5),
                                                             (2.0 ** -20, 2.0 ** 10, 2.0 ** 40, 2.0 ** 41)])


rejects_law("view.perspective", lambda dtype: _bad(_persp_bases(dtype), "fovy",
                                                   lambda c: [0.0, -0.0, -1.0, 4.0, float(np.pi) * 2, 3.2,
                                                              float(np.float32(np.pi))]),
            "fovy", "must lie in (0, pi)", name="rejects_fovy")
rejects_law("view.perspective", lambda dtype: _bad(_persp_bases(dtype), "aspect",
                                                   lambda c: [0.0, -0.0, -float(c["aspect"])]),
            "aspect", "must be positive", name="rejects_aspect")
for _name, _vals, _rule, _lname in _NF_RULES:
    rejects_law("view.perspective", (lambda n, v: lambda dtype: _bad(_persp_bases(dtype), n, v))(_name, _vals),
                _name, _rule, name=_lname)


@law("equals_frustum", ("view.perspective", "view.frustum"), _persp_view_cases,
     "perspective(fovy, aspect, n, f) = frustum(-r, r, -t, t, n, f), t = fl(n tan(fovy/2)), r = fl(t aspect) "
     "(rounded in the law): within both bounds plus the exact difference that the law's rounding of "
     "t and r makes")
def _equals_frustum(target, c):
    dt = dtype_of(c)
    fovy, aspect, n, f = (c[k] for k in ("fovy", "aspect", "near", "far"))
    with np.errstate(all="ignore"):
        t = np.asarray(n * cr.tan(fovy.astype(np.float64) / 2).astype(dt), dtype=dt)
        r = np.asarray(t * aspect, dtype=dt)
    _finite(t, r)
    if t == 0 or r == 0:
        raise OutOfDomain("the frustum is degenerate after rounding")
    fr = {"left": -r, "right": r, "bottom": -t, "top": t, "near": n, "far": f}
    skip_if_flushed(target, fr)
    exf = {k: as_fractions(v) for k, v in fr.items()}
    exp_ = {k: as_fractions(c[k]) for k in ("fovy", "aspect", "near", "far")}
    BF, BP = bound_of("view.frustum", target, dt, **exf), bound_of("view.perspective", target, dt, **exp_)
    F, P = flat(exact_answer("view.frustum", **exf)), flat(exact_answer("view.perspective", **exp_))
    Fh = flat(as_fractions(call(target, "view.frustum", **{k: np.asarray(v, dtype=dt) for k, v in fr.items()})))
    Ph = flat(as_fractions(call(target, "view.perspective", fovy=fovy, aspect=aspect, near=n, far=f)))
    bound = [bf + bp + abs(as_mp(x) - as_mp(y)) for bf, bp, x, y in zip(BF, BP, F, P)]
    return check_bound(abs_err(Fh, Ph), bound, "frustum against perspective")


# --- viewport and pixels ------------------------------------------------------------------------

def _size(dtype):
    return st.one_of(st.integers(0, 4096).map(float), positives(dtype, -10, 30, extreme=False)).map(
        lambda x: scalar(x, dtype))


def _vp_cases(dtype):
    ndc = st.one_of(st.lists(floats(dtype, -1.0, 1.0), min_size=3, max_size=3).map(lambda x: cast(dtype, x)),
                    st.lists(st.sampled_from([-1.0, 0.0, 1.0, -0.0]), min_size=3, max_size=3).map(
                        lambda x: cast(dtype, x)), V(dtype))
    origin = st.one_of(st.integers(-4096, 4096).map(float), scalars(dtype).map(float)).map(lambda x: scalar(x, dtype))
    return case(ndc=ndc, x=origin, y=origin, width=_size(dtype), height=_size(dtype))


def _boundary_cases(dtype):
    """NDC points whose window coordinates are on or within a few ulps of a pixel boundary."""
    def build(c, i, j, ki, kj, si, sj):
        w, h, x, y = (float(c[k]) for k in ("width", "height", "x", "y"))
        if w == 0 or h == 0:
            return None
        ndc = c["ndc"].astype(np.float64).copy()
        for axis, (org, size, pix, k, s) in enumerate(((x, w, i, ki, si), (y, h, j, kj, sj))):
            X = (np.floor(org) + pix - org) / (size / 2) - 1
            ndc[axis] = X + s * 2.0 ** -k * max(abs(X), 1.0)
        return dict(c, ndc=cast(dtype, ndc))

    ints = st.integers(-4096, 4096).map(lambda v: scalar(float(v), dtype))
    base = case(ndc=V(dtype), x=ints, y=ints, width=_size(dtype), height=_size(dtype))
    return st.builds(build, base, st.integers(0, 4096), st.integers(0, 4096), st.integers(20, 60),
                     st.integers(20, 60), st.sampled_from([0.0, 1.0, -1.0]), st.sampled_from([0.0, 1.0, -1.0])).filter(
        lambda c: c is not None and np.all(np.isfinite(c["ndc"])))


def _vp_bases(dtype):
    rows = [([0.5, -0.25, 0.75], 0, 0, 640, 480), ([-1, 1, 0], -10.5, 3.25, 1, 1),
            ([0.1, 0.2, -1], 2.0 ** 20, -2.0 ** 20, 2.0 ** 20, 3)]
    return [{"ndc": cast(dtype, n), **_named(dtype, ("x", "y", "width", "height"), [r])[0]} for n, *r in rows]


def _pixel_cases(dtype):
    """Generic viewports (whose float window coordinates often cannot name a pixel: the oracle
    accepts either neighbour there), boundary cases, and screen-sized integer viewports, where the
    pixel is decided in every dtype."""
    small = st.integers(-4096, 4096).map(float)
    screen = st.builds(lambda n, x, y, w, h: {"ndc": n, **{k: scalar(v, dtype) for k, v in
                                                           (("x", x), ("y", y), ("width", w), ("height", h))}},
                       st.lists(floats(dtype, -1.0, 1.0), min_size=3, max_size=3).map(lambda v: cast(dtype, v)),
                       small, small, st.integers(1, 4096).map(float), st.integers(1, 4096).map(float))
    return st.one_of(_vp_cases(dtype), _boundary_cases(dtype), screen)


for _fid, _cases in (("view.viewport", _vp_cases), ("view.pixel", _pixel_cases)):
    accuracy_law(_fid, _cases)
    nan_law(_fid, _cases)
    for _name in ("width", "height"):
        rejects_law(_fid, (lambda n: lambda dtype: _bad(_vp_bases(dtype), n, lambda c: [-1.0, -float(c[n]) - 1.0,
                                                                                -2.0 ** -30]))(_name),
                    _name, "must not be negative", name=f"rejects_{_name}")


@law("edges", "view.pixel",
     lambda dtype: st.builds(lambda x, y, w, h, z: {"ndc": None, "x": scalar(x, dtype), "y": scalar(y, dtype),
                                                    "width": scalar(w, dtype), "height": scalar(h, dtype), "z": z},
                             st.integers(-2 ** 20, 2 ** 20).map(float), st.integers(-2 ** 20, 2 ** 20).map(float),
                             st.integers(1, 2 ** 20).map(float), st.integers(1, 2 ** 20).map(float),
                             floats(dtype, -1.0, 1.0)),
     "half-open pixels: NDC (-1, -1) lies in pixel (x, y), the viewport's first; NDC (+1, +1), the "
     "right/top edge x + width, lies in pixel (x + width, y + height), just outside the viewport (not "
     "closed into the last pixel). Integer origins and sizes: both are computed exactly")
def _edges(target, c):
    dt = dtype_of(c)
    c = dict(c)
    z = c.pop("z")
    for s in (-1.0, 1.0):
        ndc = cast(dt, [s, s, z])
        got = np.asarray(call(target, "view.pixel", ndc=ndc, **{k: c[k] for k in ("x", "y", "width", "height")}))
        want = [float(c["x"]) + (s > 0) * float(c["width"]), float(c["y"]) + (s > 0) * float(c["height"])]
        if got.tolist() != want:
            raise Violation(f"NDC {s:+} gave pixel {got.tolist()}, the spec says {want}")
    return None


def _pipeline_cases(dtype):
    return st.builds(lambda lc, pc, vc: {**lc, **pc, **{k: vc[k] for k in ("x", "y", "width", "height")}},
                     _look_cases(dtype), _persp_view_cases(dtype), _vp_cases(dtype))


@law("pipeline", ("view.viewport", "view.look_at", "view.perspective"), _pipeline_cases,
     "look_at -> perspective -> divide -> viewport: the target lands at the viewport's centre "
     "(x + w/2, y + h/2), and points beside it along the camera's side and up directions land right "
     "of and above it (the image is neither mirrored nor upside down). Eye and clip points formed "
     "exactly from the target's matrices, their errors propagated from the spec bounds; the NDC point "
     "rounded in the law (exactly accounted for); then |window - centre| <= the viewport's bound + "
     "(w/2)(the a-priori NDC bound + that rounding); the side and up points' NDC signs are checked "
     "wherever the exact NDC is farther from 0 than its a-priori bound")
def _pipeline(target, c):
    dt = dtype_of(c)
    exl = {k: as_fractions(c[k]) for k in ("eye", "target", "up")}
    exp_ = {k: as_fractions(c[k]) for k in ("fovy", "aspect", "near", "far")}
    BV, BP = bound4("view.look_at", target, dt, **exl), bound4("view.perspective", target, dt, **exp_)
    Vx, Px = exact_answer("view.look_at", **exl), exact_answer("view.perspective", **exp_)
    Vh = answer(target, "view.look_at", **{k: c[k] for k in exl})
    Ph = answer(target, "view.perspective", **{k: c[k] for k in exp_})
    p = homogeneous(exl["target"])
    e = mv(Vx, p)  # (0, 0, -L, 1), as mpf
    Ee = mv_err(Vx, BV, p, [0] * 4)
    clip = mv(Px, e)
    Ec = mv_err(Px, BP, e, Ee)
    got_clip = mv(Ph, mv(Vh, p))
    if got_clip[3] == 0:
        raise Violation("W = 0 for the target")
    ndc_exact = [x / got_clip[3] for x in got_clip[:3]]
    a_priori = [quot_err(clip[i], Ec[i], clip[3], Ec[3]) for i in range(2)]  # exact NDC x, y are 0
    with np.errstate(all="ignore"):
        ndc = np.array([as_float(x) for x in ndc_exact], dtype=np.float64).astype(dt)
    _finite(ndc)
    nf = as_fractions(ndc)
    vp = {k: as_fractions(c[k]) for k in ("x", "y", "width", "height")}
    B = bound_of("view.viewport", target, dt, ndc=nf, **vp)
    win = call(target, "view.viewport", ndc=ndc, **{k: c[k] for k in vp})
    centre = [vp["x"] + vp["width"] / 2, vp["y"] + vp["height"] / 2]
    half = [vp["width"] / 2, vp["height"] / 2]
    bound = [B[i] + abs(as_mp(half[i])) * (a_priori[i] + abs(as_mp(nf[i] - ndc_exact[i]))) for i in range(2)]
    worst = check_bound(abs_err(np.asarray(win)[:2].tolist(), centre), bound, f"window {np.asarray(win).tolist()} "
                                                                        f"against the centre")
    # the camera's own axes: side s = f x up, up u = s x f (directions only: the points are rounded)
    E, T, U = (np.asarray(c[k], dtype=np.float64) for k in ("eye", "target", "up"))
    with np.errstate(all="ignore"):
        f = (T - E) / cr.norm(T - E)
        side = np.cross(f, U)
        side = side / cr.norm(side)
        upv = np.cross(side, f)
        L = cr.norm(T - E)
    for axis, comp, name in ((side, 0, "right of"), (upv, 1, "above")):
        with np.errstate(all="ignore"):
            q = (T + L / 8 * axis).astype(dt)
        if not np.all(np.isfinite(q)):
            raise OutOfDomain("the side point overflows")
        ph = homogeneous(as_fractions(q))
        e_, Ee_ = mv(Vx, ph), mv_err(Vx, BV, ph, [0] * 4)
        clip_, Ec_ = mv(Px, e_), mv_err(Px, BP, mv(Vx, ph), Ee_)
        got_ = mv(Ph, mv(Vh, ph))
        if got_[3] == 0:
            raise Violation(f"W = 0 for the point {name} the target")
        exact_ndc = as_mp(clip_[comp]) / as_mp(clip_[3])
        try:
            err = quot_err(clip_[comp], Ec_[comp], clip_[3], Ec_[3])
        except OutOfDomain:
            continue
        got_ndc = as_mp(got_[comp]) / as_mp(got_[3])
        if abs(exact_ndc) > err and (got_ndc > 0) != (exact_ndc > 0):
            raise Violation(f"a point {name} the target in the camera's frame has NDC {'xy'[comp]} = "
                            f"{float(got_ndc):.3g}, the exact pipeline {float(exact_ndc):.3g}: the image is "
                            f"{'mirrored' if comp == 0 else 'upside down'}", math.inf)
    return worst
