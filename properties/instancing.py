"""Laws of chapter 4 for instancing and keyframing: transform.instance, keyframe.translation and
keyframe.matrix_lerp.

Bounds are composed from the spec's bounds of what a law composes: if X^ = X + E with |E| <= B
entrywise, then |X^ Y^ - X Y| <= B |Y^| + (|X^| + B) B_Y (``product_error``); products of the
target's float outputs are formed exactly. No hand-set tolerances."""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import transforms as S
from cgconform.spec.exact import to_fraction

from .accuracy import call as _call  # shared helpers
from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import accuracy_law, as_mp, exact_of, examples_law, nan_law, rejects_law
from .law import OutOfDomain, Violation, dtype_of, law
from .strategies import case, parameters, vectors
from .transforms import (bounds_grid, compare, composed, embed, exact_bound, flat_mp, exact_rows, mabs, madd, mmul,
                         product_error, rotations3)

V = vectors


# --- instancing and keyframing -------------------------------------------------------------------

def _instance_cases(dtype):
    return case(s=V(dtype), R=rotations3(dtype), t=V(dtype))


accuracy_law("transform.instance", _instance_cases)
nan_law("transform.instance", _instance_cases)


@law("scale_orient_locate", ("transform.instance", "transform.compose", "transform.translation", "transform.scale"),
     _instance_cases,
     "the instance transform is T(t) R S(s), composed in that order (scale first, then orient, then "
     "locate), within the bounds of both computations")
def _instance_order(target, c):
    dt = dtype_of(c)
    s, R, t = c["s"], c["R"], c["t"]
    M = _call(target, "transform.instance", **c)
    Bm = bounds_grid("transform.instance", target, dt, (4, 4), s=exact_of(s), R=exact_rows(R), t=exact_of(t))
    T = _call(target, "transform.translation", t=t)
    Sm = _call(target, "transform.scale", s=s)
    R4 = embed(R, np.zeros(3, dtype=R.dtype))
    RS, bRS = composed(target, dt, R4, Sm)
    TRS, bTRS = composed(target, dt, T, RS)
    zero = exact_bound("", (4, 4))
    e = madd(bTRS, product_error(exact_rows(T), zero, exact_rows(RS), bRS))
    return compare(exact_rows(M), exact_rows(TRS), madd(Bm, e), "instance vs T R S")


def _key_cases(dtype):
    return case(t0=V(dtype), t1=V(dtype), u=parameters(dtype, 0.0, 1.0))


accuracy_law("keyframe.translation", _key_cases)
nan_law("keyframe.translation", _key_cases)
rejects_law("keyframe.translation", lambda dtype: case(t0=V(dtype), t1=V(dtype), u=st.one_of(
    parameters(dtype, 1.0, 8.0).filter(lambda x: x > 1), parameters(dtype, -8.0, 0.0).filter(lambda x: x < 0))),
    "u", S.KEY_RULE)


@law("endpoints_and_translations", "keyframe.translation", lambda dtype: case(t0=V(dtype), t1=V(dtype)),
     "exactly T(t0) at u = 0 and T(t1) at u = 1, and every in-between matrix is a translation")
def _key_endpoints(target, c):
    dt = dtype_of(c)
    for u, want in ((0.0, c["t0"]), (1.0, c["t1"]), (0.5, None)):
        T = _call(target, "keyframe.translation", t0=c["t0"], t1=c["t1"], u=np.asarray(u, dtype=dt))
        if want is not None and not np.array_equal(T, embed(np.eye(3, dtype=dt), want)):
            raise Violation(f"u = {u}: {T.tolist()} is not T({want.tolist()})")
        if not np.array_equal(T[:3, :3], np.eye(3)) or not np.array_equal(T[3], [0, 0, 0, 1]):
            raise Violation(f"u = {u}: {T.tolist()} is not a translation")


def _lerp_cases(dtype):
    return case(R0=rotations3(dtype), R1=rotations3(dtype), u=parameters(dtype, 0.0, 1.0))


accuracy_law("keyframe.matrix_lerp", _lerp_cases)
nan_law("keyframe.matrix_lerp", _lerp_cases)
examples_law("keyframe.matrix_lerp")
rejects_law("keyframe.matrix_lerp", lambda dtype: case(R0=rotations3(dtype), R1=rotations3(dtype), u=st.one_of(
    parameters(dtype, 1.0, 8.0).filter(lambda x: x > 1), parameters(dtype, -8.0, 0.0).filter(lambda x: x < 0))),
    "u", S.KEY_RULE)


def _seed_lerp_case(dtype):
    Ry = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], dtype=dtype)
    return [{"R0": Ry, "R1": Ry.T.copy(), "u": np.asarray(0.5, dtype=dtype)}]


@law("not_a_rotation", "keyframe.matrix_lerp",
     lambda dtype: case(R0=rotations3(dtype), R1=rotations3(dtype), u=parameters(dtype, 0.0625, 0.9375)).filter(
         lambda c: not np.array_equal(c["R0"], c["R1"])),
     "between two different rotations the entry-by-entry lerp is NOT a rotation: R^T R - I is as far "
     "from 0 as the exact lerp's (less the propagated bound), which a lerp that re-orthonormalises "
     "behind the caller's back cannot be. The seed's +90/-90 degrees about y case is the first",
     fixed=_seed_lerp_case)
def _not_a_rotation(target, c):
    dt = dtype_of(c)
    R0, R1, u = exact_rows(c["R0"]), exact_rows(c["R1"]), to_fraction(c["u"])
    exact = S.matrix_lerp(R0, R1, u)
    Gx = S.matmul(S.transpose(exact), exact)
    dev = max(abs(Gx[i][j] - (1 if i == j else 0)) for i in range(3) for j in range(3))
    B = bounds_grid("keyframe.matrix_lerp", target, dt, (3, 3), R0=R0, R1=R1, u=u)
    Rh = _call(target, "keyframe.matrix_lerp", **c)
    _finite(Rh)
    Rf = exact_rows(Rh)
    aR = mabs(Rf)
    slack = madd(madd(mmul(S.transpose(aR), B), mmul(S.transpose(B), aR)), mmul(S.transpose(B), B))
    worst_slack = max(flat_mp(slack))
    if as_mp(dev) <= 4 * worst_slack:
        raise OutOfDomain("the two rotations are too close for the lerp to be visibly non-orthonormal")
    G = S.matmul(S.transpose(Rf), Rf)
    got = max(abs(G[i][j] - (1 if i == j else 0)) for i in range(3) for j in range(3))
    if as_mp(got) < as_mp(dev) - worst_slack:
        raise Violation(f"the lerp at u = {float(u)} is orthonormal to {float(got):.3g}, the exact lerp is off "
                        f"by {float(dev):.3g}: the target re-orthonormalised (it is not the formula)")
