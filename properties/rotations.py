"""Laws of chapter 4 for the rotations: rotation.2d, rotation.x, rotation.y, rotation.z and
transform.rotate_x, transform.rotate_y, transform.rotate_z; and the transform about a fixed point
(transform.about_point).

The laws behind the seed's "properties of transform": every rotation produced is orthonormal with
det +1 and turns by the right-hand rule; rotations about one axis add their angles. Bounds are
composed from the spec's bounds of what a law composes: if X^ = X + E with |E| <= B entrywise, then
|X^ Y^ - X Y| <= B |Y^| + (|X^| + B) B_Y (``product_error``); products of the target's float
outputs are formed exactly. No hand-set tolerances."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import exact as EX
from cgconform.spec import get
from cgconform.spec import transforms as S
from cgconform.spec.exact import MP, to_fraction, to_mp

from .accuracy import call as _call  # shared helpers
from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import accuracy_law, as_mp, exact_of, examples_law, flushes, nan_law, rejects_law
from .law import Violation, dtype_of, law
from .strategies import case, cast, scalars, vectors
from .transforms import (AXIS_OF, ROTATIONS3, ROTATIONS4, angles, bounds_grid, compare, composed, det3, embed,
                         exact_rows, mabs, madd, matrices, mmul, positive_angles, product_error, r3, rigid, rotations3)

V = vectors


# --- rotations -------------------------------------------------------------------------------------

def _angle_cases(dtype):
    return case(angle=angles(dtype))


def _orthonormal(fid):
    n = {"rotation.2d": 2}.get(fid, 3)

    @law("orthonormal", fid, _angle_cases,
         "R^T R = I and det R = +1 to working precision, at every angle: each entry within c u of the "
         "rotation by one common angle (cos and sin of the same reduced argument, however large the "
         "angle): |R^ - R'| <= B = (c u |R^| + c eta) / (1 - c u), so |R^T R - I| <= 2 |R^|^T B / (1 - c u) "
         "+ B^T B (R^T R formed exactly from the target's R; c the spec's constant)")
    def check(target, c):
        dt = dtype_of(c)
        size = 4 if fid in ROTATIONS4 else n
        Rh = _call(target, fid, **c)
        _finite(Rh)
        R = [row[:n] for row in exact_rows(Rh)[:n]]
        cu = MP.mpf(get(fid).tolerance.c) * to_mp(EX.unit_roundoff(dt))
        ceta = MP.mpf(get(fid).tolerance.c) * to_mp(EX.eta(dt, flushes(target)))
        aR = mabs(R)
        B = [[(cu * x + ceta) / (1 - cu) for x in row] for row in aR]
        Bt, aRt = list(map(list, zip(*B))), list(map(list, zip(*aR)))
        G = mmul(list(map(list, zip(*R))), R)
        bound = madd([[2 * x / (1 - cu) for x in row] for row in mmul(aRt, B)], mmul(Bt, B))
        worst = compare(G, [[1 if i == j else 0 for j in range(n)] for i in range(n)], bound, "R^T R - I")
        det = det3(R) if n == 3 else R[0][0] * R[1][1] - R[0][1] * R[1][0]
        # det(R' + E) - det(R') for |E| <= B: at most sum_ij B_ij times a bound on the cofactor
        # (the product of the other columns' 1-norms of |R'| + B); twice that for second order
        col = [sum((as_mp(aR[i][j]) + as_mp(B[i][j]) for i in range(n)), MP.mpf(0)) for j in range(n)]
        slack = sum((as_mp(B[i][j]) * math.prod(col[k] for k in range(n) if k != j)
                     for i in range(n) for j in range(n)), MP.mpf(0))
        if abs(as_mp(det) - 1) > 2 * slack:
            raise Violation(f"det R = {float(det)}, not +1 (bound {float(2 * slack):.3g})", math.inf)
        if size == 4:
            Mf = exact_rows(Rh)
            if Mf[3] != [0, 0, 0, 1] or any(Mf[i][3] != 0 for i in range(3)):
                raise Violation("the homogeneous rotation moves the origin or has a projective row")
        return worst

    return check


def _right_hand(fid):
    @law("right_hand_rule", fid, lambda dtype: case(angle=positive_angles(dtype)),
         "for an angle in (0, pi), R_x turns e_y towards +z, R_y turns e_z towards +x, R_z turns e_x "
         "towards +y (and the 2D rotation is counter-clockwise): the signs of the sine entries, which "
         "the passive (transposed) convention flips")
    def check(target, c):
        R = _call(target, fid, **c)
        i, j = (0, 1) if fid == "rotation.2d" else S.plane_of(AXIS_OF[fid])
        if not (R[j, i] > 0 and R[i, j] < 0):
            raise Violation(f"angle {float(c['angle'])}: R e_{i} has component {R[j, i]} along e_{j} and R e_{j} "
                            f"has {R[i, j]} along e_{i}; the right-hand rule wants + and -")

    return check


for _fid in ROTATIONS3 + ROTATIONS4 + ("rotation.2d",):
    accuracy_law(_fid, _angle_cases)
    nan_law(_fid, _angle_cases)
    _orthonormal(_fid)
    _right_hand(_fid)


def _angle_pairs(dtype):
    """(a, b): angles anywhere, and b = -a (R(a) R(-a) = I: the inverse is the opposite angle)."""
    return st.one_of(case(a=angles(dtype), b=angles(dtype)),
                     angles(dtype).map(lambda a: {"a": a, "b": cast(dtype, -a)}))


def _angle_addition(fid):
    @law("angle_addition", (fid, "transform.compose"), _angle_pairs,
         "R(a) R(b) = R(a + b), and R(a) R(-a) = I: the target's product against the exact rotation "
         "by a + b, within compose's bound and the two rotations' bounds")
    def check(target, c):
        dt = dtype_of(c)
        a, b = to_fraction(c["a"]), to_fraction(c["b"])
        Ra, Rb = _call(target, fid, angle=c["a"]), _call(target, fid, angle=c["b"])
        ba = bounds_grid(fid, target, dt, (4, 4), angle=a)
        bb = bounds_grid(fid, target, dt, (4, 4), angle=b)
        C, bC = composed(target, dt, Ra, Rb)
        want = S.pad4(S.rotation3(AXIS_OF[fid], a + b))
        e = product_error(exact_rows(Ra), ba, exact_rows(Rb), bb)
        return compare(exact_rows(C), want, madd(bC, e), "R(a) R(b) vs R(a + b)")

    return check


for _fid in ROTATIONS4:
    _angle_addition(_fid)


# --- about a fixed point ----------------------------------------------------------------------------

def _about_point_cases(dtype):
    R4 = st.builds(lambda R, t: embed(R, t * 0), rotations3(dtype), V(dtype))
    Rz = st.builds(lambda a: embed(r3(dtype, (a, 0.0, 0.0)), np.zeros(3)), st.floats(-math.pi, math.pi))
    seed_line = st.builds(lambda M: {"M": M, "p": cast(dtype, [10.0, 20.0, 0.0])}, Rz)
    return st.one_of(case(M=st.one_of(R4, Rz, matrices(dtype, affine=True), rigid(dtype)), p=V(dtype)), seed_line)


def _not_affine(dtype):
    def spoil(M, i, x):
        M = M.copy()
        M[3, i % 4] = x if i % 4 != 3 or x != 1 else 2.0
        return M

    return case(M=st.builds(spoil, matrices(dtype, affine=True), st.integers(0, 3),
                            scalars(dtype).filter(lambda x: x != 0)), p=V(dtype))


accuracy_law("transform.about_point", _about_point_cases)
nan_law("transform.about_point", _about_point_cases)
examples_law("transform.about_point")
rejects_law("transform.about_point", _not_affine, "M", S.AFFINE_RULE)


@law("fixed_point", "transform.about_point", _about_point_cases,
     "p goes where M sends the origin, shifted by p: M' [p, 1] = [p + a, 1] (a = M's translation), "
     "so for a linear M (a rotation, say) p stays; formed exactly from the target's M', within the "
     "translation column's bound")
def _fixed_point(target, c):
    dt = dtype_of(c)
    Mf, pf = exact_rows(c["M"]), exact_of(c["p"])
    B = bounds_grid("transform.about_point", target, dt, (4, 4), M=Mf, p=pf)
    Mp = _call(target, "transform.about_point", **c)
    _finite(Mp)
    P = pf + [Fraction(1)]
    got = S.matvec(exact_rows(Mp), P)
    want = [p + Mf[i][3] for i, p in enumerate(pf)] + [Fraction(1)]
    bound = [sum((as_mp(B[i][j]) * abs(as_mp(P[j])) for j in range(4)), MP.mpf(0)) for i in range(4)]
    worst = compare(got, want, bound, "M' [p, 1] vs [p + a, 1]")
    if [Mf[i][2] for i in range(4)] == [0, 0, 1, 0] and Mf[2] == [0, 0, 1, 0]:
        # M's linear part fixes e_z: the whole line p + t e_z goes to itself shifted by a (for a
        # rotation about z, a = 0: the seed's line [10, 20, t] stays)
        for t in (Fraction(-7, 2), Fraction(29, 4)):
            Q = [pf[0], pf[1], pf[2] + t, Fraction(1)]
            bq = [sum((as_mp(B[i][j]) * abs(as_mp(Q[j])) for j in range(4)), MP.mpf(0)) for i in range(4)]
            wq = [Q[i] + Mf[i][3] for i in range(3)] + [Fraction(1)]
            worst = max(worst, compare(S.matvec(exact_rows(Mp), Q), wq, bq,
                                       f"M' [p + {t} e_z, 1] vs [p + {t} e_z + a, 1]"))
    return worst
