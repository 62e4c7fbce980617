"""Laws of chapter 4: homogeneous coordinates, the 4x4 transforms, composition, inverses,
instancing and keyframing.

The laws behind the seed's "properties of transform": composition applies right to left and is
associative but (for rotations) not commutative; every rotation produced is orthonormal with
det +1 and turns by the right-hand rule; symmetries fix what they are named after; inverses
(general and closed-form) agree and give the identity. Bounds are composed from the spec's
bounds of what a law composes: if X^ = X + E with |E| <= B entrywise, then
|X^ Y^ - X Y| <= B |Y^| + (|X^| + B) B_Y (``product_error``); products of the target's float
outputs are formed exactly. No hand-set tolerances."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import exact as EX
from cgconform.spec import get
from cgconform.spec import transforms as S
from cgconform.spec.exact import MP, to_fraction, to_mp

from .accuracy import call as _call  # shared helpers
from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import (accuracy_law, as_mp, check_errors, exact_of, examples_law, flat,
                       flushes, nan_law, rejects_law, spec_bounds)
from .compose import step
from .law import OutOfDomain, Violation, dtype_of, law
from .strategies import case, cast, exp_range, floats, full_mantissas, parameters, scalars, vectors

V = vectors
ROTATIONS3 = ("rotation.x", "rotation.y", "rotation.z")
ROTATIONS4 = ("transform.rotate_x", "transform.rotate_y", "transform.rotate_z")
AXIS_OF = {"rotation.x": "x", "rotation.y": "y", "rotation.z": "z",
           "transform.rotate_x": "x", "transform.rotate_y": "y", "transform.rotate_z": "z"}


# --- exact matrix helpers ------------------------------------------------------------------------

def _m(a):
    """A float matrix (numpy) as rows of Fractions."""
    return exact_of(np.asarray(a, dtype=np.float64))


def _grid(flat_list, n, m):
    return [flat_list[i * m:(i + 1) * m] for i in range(n)]


def _bounds_grid(fid, target, dtype, shape, **ex):
    return _grid(spec_bounds(fid, target, dtype, **ex), *shape)


def _exact_bound(fid, shape):
    """A zero bound for an exact output (its error must be 0)."""
    return [[MP.mpf(0)] * shape[1] for _ in range(shape[0])]


def _bound_or_zero(fid, target, dtype, shape, **ex):
    f = get(fid)
    if f.exact_output:
        return _exact_bound(fid, shape)
    return _bounds_grid(fid, target, dtype, shape, **ex)


def mabs(A):
    return [[abs(as_mp(x)) for x in row] for row in A]


def madd(A, B):
    return [[as_mp(a) + as_mp(b) for a, b in zip(ra, rb)] for ra, rb in zip(A, B)]


def _mmul(A, B):
    return [[sum((as_mp(A[i][k]) * as_mp(B[k][j]) for k in range(len(B))), MP.mpf(0)) for j in range(len(B[0]))]
            for i in range(len(A))]


def product_error(Xh, BX, Yh, BY):
    """Bound on |Xh Yh - X Y| when |Xh - X| <= BX and |Yh - Y| <= BY (entrywise)."""
    return madd(_mmul(BX, mabs(Yh)), _mmul(madd(mabs(Xh), BX), BY))


def _flat_mp(A):
    return [as_mp(x) for x in flat(A)]


def _compare(got, want, bound, what):
    """|got - want| <= bound entrywise (all exact/mpf), else Violation."""
    err = [abs(as_mp(g) - as_mp(w)) for g, w in zip(flat(got), flat(want))]
    return check_errors(err, _flat_mp(bound), what)




def _det3(A):
    return (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
            + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]))


def _block3(A):
    return [row[:3] for row in A[:3]]


# --- strategies ---------------------------------------------------------------------------------

def angles(dtype):
    """Angles near 0, pi/2, pi, 3pi/2 and 2pi (exactly the rounded multiple, and a few ulps or
    2^-j away), signed zero, tiny and huge, and generic ones with full mantissas."""
    w = 32 if np.dtype(dtype) == np.float32 else 64
    special = st.sampled_from([k * math.pi / 2 for k in range(-4, 5)])

    def near(x, k, j, sign):
        x = float(cast(dtype, x))
        if j == 0:
            return float(cast(dtype, np.nextafter(cast(dtype, x), cast(dtype, sign * math.inf)) if k else x))
        return float(cast(dtype, x + sign * 2.0 ** -j))

    near_special = st.builds(near, special, st.integers(0, 1), st.integers(0, 40), st.sampled_from([1.0, -1.0]))
    generic = st.floats(-8.0, 8.0, width=w)
    huge_tiny = floats(dtype)
    return st.one_of(near_special, generic, huge_tiny, full_mantissas(dtype, -3, 2)).map(lambda a: cast(dtype, a))


def positive_angles(dtype):
    """Angles in [2^-10, 3]: where sin is clearly positive (the right-hand rule's sign)."""
    return st.floats(2.0 ** -10, 3.0, width=32 if np.dtype(dtype) == np.float32 else 64).map(lambda a: cast(dtype, a))


def _r3(dtype, angles3):
    """A float rotation: R_z(a) R_y(b) R_x(c) in float64 (cast to dtype), or a signed
    permutation (exactly orthonormal, det +1)."""
    a, b, c = angles3
    ca, sa, cb, sb, cc, sc = cr.cos(a), cr.sin(a), cr.cos(b), cr.sin(b), cr.cos(c), cr.sin(c)
    Rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1.0]])
    Ry = np.array([[cb, 0, sb], [0, 1.0, 0], [-sb, 0, cb]])
    Rx = np.array([[1.0, 0, 0], [0, cc, -sc], [0, sc, cc]])
    return cast(dtype, cr.matmul(cr.matmul(Rz, Ry), Rx))


def _signed_permutation(perm, signs):
    P = np.zeros((3, 3))
    for i, (j, s) in enumerate(zip(perm, signs)):
        P[i, j] = s
    if cr.det_sign(P) < 0:
        P[0] = -P[0]
    return P


def rotations3(dtype):
    ang = st.tuples(*[st.floats(-math.pi, math.pi)] * 3)
    near_axis = st.tuples(st.floats(-1e-6, 1e-6), st.floats(-math.pi, math.pi), st.floats(-1e-6, 1e-6))
    perms = st.builds(lambda p, s: cast(dtype, _signed_permutation(p, s)), st.permutations([0, 1, 2]),
                      st.tuples(*[st.sampled_from([1.0, -1.0])] * 3))
    half_turns = st.tuples(st.just(math.pi), st.floats(-math.pi, math.pi), st.just(0.0))
    return st.one_of(st.one_of(ang, near_axis, half_turns).map(lambda t: _r3(dtype, t)), perms)


def _embed(A3, t):
    M = np.zeros((4, 4), dtype=A3.dtype)
    M[:3, :3] = A3
    M[:3, 3] = t
    M[3, 3] = 1
    return M


def rigid(dtype):
    return st.builds(_embed, rotations3(dtype), V(dtype))


def matrices(dtype, affine=False):
    """4x4 matrices: entries anywhere in the range (edge-biased floats), moderate ones with full
    mantissas, integer ones, diagonal scalings of moderate ones by huge and tiny powers of two,
    and (unless affine) ones with a projective last row."""
    lo, hi = exp_range(dtype)
    moderate = st.floats(-4.0, 4.0, width=32 if np.dtype(dtype) == np.float32 else 64)
    wide = st.lists(floats(dtype), min_size=16, max_size=16).map(lambda v: cast(dtype, v).reshape(4, 4))
    mod = st.lists(moderate, min_size=16, max_size=16).map(lambda v: cast(dtype, v).reshape(4, 4))
    ints = st.lists(st.integers(-5, 5), min_size=16, max_size=16).map(lambda v: cast(dtype, v).reshape(4, 4))
    pow2 = st.lists(st.integers(lo + 60, hi - 60), min_size=4, max_size=4)
    # rows or columns scaled entry by entry: exact, the same bits on every CPU (a BLAS product is not)
    scaled = st.builds(lambda A, e, side: cast(dtype, A * (np.asarray([2.0 ** k for k in e])[:, None] if side else
                                                          np.asarray([2.0 ** k for k in e]))), mod, pow2, st.booleans())
    out = st.one_of(wide, mod, ints, scaled).filter(lambda A: np.all(np.isfinite(A)))
    if affine:
        def fix(A):
            A = A.copy()
            A[3] = [0, 0, 0, 1]
            return A

        out = out.map(fix)
    return out


def invertible(dtype):
    """Invertible 4x4 matrices: well-conditioned perturbations of the identity, rigid and scaled
    rigid transforms, integer matrices, row- and column-scaled ones, Wilkinson's matrix (the
    largest pivot growth of partial pivoting), and nearly singular ones."""
    wilkinson = np.tril(-np.ones((4, 4)), -1) + np.eye(4)
    wilkinson[:, 3] = 1
    near_singular = st.builds(
        lambda A, k: cast(dtype, A + np.outer([1, 2, 3, 4.0], [1, -1, 2, 1.0]) * 2.0 ** -k), matrices(dtype),
        st.integers(1, 40))
    eye_plus = st.lists(st.floats(-0.5, 0.5), min_size=16, max_size=16).map(
        lambda v: cast(dtype, np.eye(4) + np.reshape(v, (4, 4))))
    # columns scaled entry by entry (exact but for under- and overflow; a BLAS product would add the
    # zero products too, and turn -0.0 into 0.0 on some CPUs and not on others)
    rigid_scaled = st.builds(lambda M, s: cast(dtype, M * np.asarray([s[0], s[1], s[2], 1.0])), rigid(dtype),
                             st.tuples(*[st.sampled_from([2.0 ** k for k in range(-30, 31, 6)] + [-1.0, 3.0])] * 3))
    return st.one_of(st.just(cast(dtype, wilkinson)), eye_plus, rigid_scaled, near_singular, matrices(dtype))


def singular(dtype):
    """Exactly singular matrices: a zero row or column, a repeated row, a row that is the exact
    sum of two others (small integers), rank one."""
    ints = st.lists(st.integers(-6, 6), min_size=16, max_size=16).map(lambda v: np.reshape(v, (4, 4)).astype(float))

    def make(A, kind, i, j, s):
        A = A.copy()
        i, j = i % 4, j % 4
        if i == j:
            j = (i + 1) % 4
        if kind == 0:
            A[i] = 0
        elif kind == 1:
            A[:, j] = 0
        elif kind == 2:
            A[i] = A[j] * s
        elif kind == 3:
            A[i] = A[j] + A[(j + 1) % 4 if (j + 1) % 4 != i else (j + 2) % 4]
        else:
            A = np.outer(A[0], A[1])
        return cast(dtype, A * 2.0 ** (s * 10))

    return st.builds(make, ints, st.integers(0, 4), st.integers(0, 3), st.integers(0, 3),
                     st.sampled_from([1.0, -1.0, 2.0, 0.5]))


def homogeneous(dtype, W=None):
    """[X, Y, Z, W]: W edge-biased and nonzero (or as given)."""
    w = scalars(dtype).filter(lambda x: x != 0) if W is None else W
    return st.builds(lambda v, x: cast(dtype, np.append(v.astype(np.float64), float(x))), V(dtype), w)


# --- homogeneous coordinates ----------------------------------------------------------------------

def _to_cartesian_cases(dtype):
    return case(P=homogeneous(dtype))


def _zero_w(dtype):
    return case(P=homogeneous(dtype, st.sampled_from([0.0, -0.0])))


accuracy_law("homog.to_cartesian", _to_cartesian_cases)
nan_law("homog.to_cartesian", _to_cartesian_cases)
examples_law("homog.to_cartesian")
rejects_law("homog.to_cartesian", _zero_w, "P", S.W_POINT_RULE)


@law("scale_invariance", "homog.to_cartesian",
     lambda dtype: case(P=homogeneous(dtype), k=st.integers(-60, 60)),
     "[wX, wY, wZ, wW] is the same point as [X, Y, Z, W]: bit for bit when w is a power of two "
     "(nothing over- or underflowing)")
def _scale_invariance(target, c):
    P, k = c["P"], c["k"]
    dt = P.dtype
    with np.errstate(all="ignore"):
        wP = (P.astype(np.float64) * 2.0 ** k).astype(dt)
    fi = np.finfo(dt)
    if (not np.all(np.isfinite(wP)) or np.any((P != 0) & (np.abs(P) < fi.tiny))
            or np.any((wP != 0) & (np.abs(wP) < fi.tiny))):
        raise OutOfDomain("w P over- or underflows")
    if not np.array_equal(exact_of(wP), [x * Fraction(2) ** k for x in exact_of(P)]):
        raise OutOfDomain("w P not exact")
    a = _call(target, "homog.to_cartesian", P=P)
    b = _call(target, "homog.to_cartesian", P=wP)
    if flushes(target) and np.any((a != 0) & (np.abs(a) < fi.tiny)):
        raise OutOfDomain("subnormal result on a flushing target")
    if not np.array_equal(a, b, equal_nan=True):
        raise Violation(f"P = {P.tolist()} gives {a.tolist()}, 2^{k} P gives {b.tolist()}")


def _from_cartesian_cases(dtype):
    return case(p=V(dtype), w=scalars(dtype).filter(lambda x: x != 0))


accuracy_law("homog.from_cartesian", _from_cartesian_cases)
nan_law("homog.from_cartesian", _from_cartesian_cases)
examples_law("homog.from_cartesian")
rejects_law("homog.from_cartesian", lambda dtype: case(p=V(dtype), w=st.sampled_from([0.0, -0.0]).map(
    lambda x: cast(dtype, x))), "w", "must not be 0: W = 0 is a vector, not a point")


@law("round_trip", ("homog.from_cartesian", "homog.to_cartesian"), _from_cartesian_cases,
     "to_cartesian(from_cartesian(p, w)) = p, within from_cartesian's bound divided by |w| plus "
     "to_cartesian's bound")
def _round_trip(target, c):
    P = step(target, "homog.from_cartesian", **c)
    pf, wf = P.given["p"], P.given["w"]
    if P.exact[3] != wf:
        raise Violation(f"W = {P.got[3]} is not w = {c['w']}")
    got = step(target, "homog.to_cartesian", judged=True, P=P.got)
    bound = [b1 / abs(as_mp(wf)) + b2 for b1, b2 in zip(P.bound[:3], got.bound)]
    return _compare(got.exact, pf, bound, "to_cartesian(from_cartesian(p, w)) vs p")


# --- apply and compose ----------------------------------------------------------------------------

def _apply_cases(dtype):
    return case(M=matrices(dtype), P=st.one_of(homogeneous(dtype), homogeneous(dtype, st.just(0.0)), V(dtype, 4)))


accuracy_law("transform.apply", _apply_cases)
nan_law("transform.apply", _apply_cases)


@law("translation_moves_points_not_vectors", ("transform.apply", "transform.translation"),
     lambda dtype: case(t=V(dtype), v=V(dtype)),
     "T(t) [v, 0] = [v, 0] exactly (a vector is not moved) and T(t) [p, 1] = [fl(p + t), 1] (a point "
     "is: one rounding per component)")
def _moves_points(target, c):
    t, v = c["t"], c["v"]
    dt = t.dtype
    T = _call(target, "transform.translation", t=t)
    one, zero = np.ones(1, dt), np.zeros(1, dt)
    vec = _call(target, "transform.apply", M=T, P=np.concatenate([v, zero]))
    if not np.array_equal(vec, np.concatenate([v, zero])):
        raise Violation(f"the vector {v.tolist()} became {vec.tolist()} under T({t.tolist()})")
    with np.errstate(all="ignore"):
        want = np.concatenate([(v + t).astype(dt), one])
    if not np.all(np.isfinite(want)):
        raise OutOfDomain("p + t overflows")
    if flushes(target) and np.any((want != 0) & (np.abs(want) < np.finfo(dt).tiny)):
        raise OutOfDomain("subnormal sum on a flushing target")
    pt = _call(target, "transform.apply", M=T, P=np.concatenate([v, one]))
    if not np.array_equal(pt, want):
        raise Violation(f"the point {v.tolist()} went to {pt.tolist()} under T({t.tolist()}), not {want.tolist()}")


def _compose_cases(dtype):
    return case(A=matrices(dtype), B=matrices(dtype))


accuracy_law("transform.compose", _compose_cases)
nan_law("transform.compose", _compose_cases)


def _composed(target, dt, A, B):
    """The target's A B, and the bound on its distance from the exact product of A and B."""
    C = _call(target, "transform.compose", A=A, B=B)
    _finite(C)
    return C, _bounds_grid("transform.compose", target, dt, (4, 4), A=_m(A), B=_m(B))


@law("associative", "transform.compose", lambda dtype: case(A=matrices(dtype), B=matrices(dtype), C=matrices(dtype)),
     "(A B) C = A (B C): both ways within their composed bounds of the exact A B C")
def _associative(target, c):
    dt = dtype_of(c)
    A, B, Cm = c["A"], c["B"], c["C"]
    AB, bAB = _composed(target, dt, A, B)
    BC, bBC = _composed(target, dt, B, Cm)
    L, bL = _composed(target, dt, AB, Cm)
    R, bR = _composed(target, dt, A, BC)
    zero = _exact_bound("", (4, 4))
    eL = madd(bL, product_error(_m(AB), bAB, _m(Cm), zero))
    eR = madd(bR, product_error(_m(A), zero, _m(BC), bBC))
    return _compare(_m(L), _m(R), madd(eL, eR), "(AB)C vs A(BC)")


@law("applies_in_order", ("transform.compose", "transform.apply"),
     lambda dtype: case(A=matrices(dtype), B=matrices(dtype), P=homogeneous(dtype)),
     "P' = (M1 M2) P = M1 (M2 P): the rightmost matrix acts first")
def _applies_in_order(target, c):
    dt = dtype_of(c)
    A, B, P = c["A"], c["B"], c["P"]
    AB, bAB = _composed(target, dt, A, B)
    left = _call(target, "transform.apply", M=AB, P=P)
    BP = _call(target, "transform.apply", M=B, P=P)
    _finite(left, BP)
    right = _call(target, "transform.apply", M=A, P=BP)
    _finite(right)
    col = lambda v: [[x] for x in v]  # noqa: E731
    b1 = [[b] for b in spec_bounds("transform.apply", target, dt, M=_m(AB), P=exact_of(P))]
    b2 = [[b] for b in spec_bounds("transform.apply", target, dt, M=_m(B), P=exact_of(P))]
    b3 = [[b] for b in spec_bounds("transform.apply", target, dt, M=_m(A), P=exact_of(BP))]
    zero = _exact_bound("", (4, 1))
    eL = madd(b1, product_error(_m(AB), bAB, col(exact_of(P)), zero))
    eR = madd(b3, product_error(_m(A), _exact_bound("", (4, 4)), col(exact_of(BP)), b2))
    return _compare(exact_of(left), exact_of(right), [x[0] for x in madd(eL, eR)], "(M1 M2) P vs M1 (M2 P)")


def _rotation_pairs(dtype):
    return case(a=positive_angles(dtype), b=positive_angles(dtype))


@law("rotations_do_not_commute", ("transform.compose", "transform.rotate_x", "transform.rotate_y"), _rotation_pairs,
     "R_x(a) R_y(b) - R_y(b) R_x(a) is the exact commutator (nonzero for a, b in (0, pi)), within the "
     "composed bounds: a compose that swapped its arguments, or rotations that commute, fail")
def _do_not_commute(target, c):
    dt = dtype_of(c)
    a, b = c["a"], c["b"]
    Rx, Ry = _call(target, "transform.rotate_x", angle=a), _call(target, "transform.rotate_y", angle=b)
    bx = _bounds_grid("transform.rotate_x", target, dt, (4, 4), angle=to_fraction(a))
    by = _bounds_grid("transform.rotate_y", target, dt, (4, 4), angle=to_fraction(b))
    XY, bXY = _composed(target, dt, Rx, Ry)
    YX, bYX = _composed(target, dt, Ry, Rx)
    ex = S.pad4(S.rotation3("x", to_fraction(a)))
    ey = S.pad4(S.rotation3("y", to_fraction(b)))
    want = [[p - q for p, q in zip(r1, r2)] for r1, r2 in zip(_mmul(ex, ey), _mmul(ey, ex))]
    got = [[to_mp(p) - to_mp(q) for p, q in zip(r1, r2)] for r1, r2 in zip(_m(XY), _m(YX))]
    e1 = madd(bXY, product_error(_m(Rx), bx, _m(Ry), by))
    e2 = madd(bYX, product_error(_m(Ry), by, _m(Rx), bx))
    return _compare(got, want, madd(e1, e2), "R_x R_y - R_y R_x vs the exact commutator")


# --- the elementary transforms ---------------------------------------------------------------------

for _fid, _arg in (("transform.translation", "t"), ("transform.scale", "s")):
    accuracy_law(_fid, lambda dtype, _a=_arg: case(**{_a: V(dtype)}))
    nan_law(_fid, lambda dtype, _a=_arg: case(**{_a: V(dtype)}))


def _group_law(fid, arg, combine, make, doc):
    """The elementary transforms of one kind form a group: compose(F(a), F(b)) = F(a (+) b),
    compared with the exact F(a (+) b); F is exact, so only compose rounds."""
    @law("group", (fid, "transform.compose"), lambda dtype: case(a=V(dtype), b=V(dtype)), doc)
    def check(target, c):
        dt = dtype_of(c)
        Fa, Fb = _call(target, fid, **{arg: c["a"]}), _call(target, fid, **{arg: c["b"]})
        C, bC = _composed(target, dt, Fa, Fb)
        want = make([combine(x, y) for x, y in zip(exact_of(c["a"]), exact_of(c["b"]))])
        return _compare(_m(C), want, bC, f"compose({fid}(a), {fid}(b)) vs {fid} of the combination")

    return check


_group_law("transform.translation", "t", lambda x, y: x + y, S.translation_matrix,
           "T(a) T(b) = T(a + b) (translations compose by adding), within compose's bound")
_group_law("transform.scale", "s", lambda x, y: x * y, S.scale_matrix,
           "S(a) S(b) = S(a b) componentwise, within compose's bound")


@law("determinant", "transform.scale", lambda dtype: case(s=V(dtype)),
     "det S(s) = s_x s_y s_z exactly (formed exactly from the target's matrix): negative for an odd "
     "number of negative factors, a reflection ('reflection corresponds to negative scale factors')")
def _scale_det(target, c):
    M = _m(_call(target, "transform.scale", **c))
    want = math.prod(exact_of(c["s"]))
    det = _det3(_block3(M)) * M[3][3]
    if det != want or M[3] != [0, 0, 0, 1]:
        raise Violation(f"det S({c['s'].tolist()}) = {float(det)}, not {float(want)}")


def _about_cases(dtype):
    return case(about=st.sampled_from(tuple(S.SYMMETRY_SIGNS)))


accuracy_law("transform.symmetry", _about_cases)
rejects_law("transform.symmetry", lambda dtype: case(about=st.sampled_from(["XY", "yx", "zx", "", "w", "axis x"])),
            "about", S.SYMMETRY_RULE)


@law("fixes_what_it_is_named_after", "transform.symmetry", _about_cases,
     "an axis symmetry fixes its axis and negates the plane across it (a half-turn); a plane "
     "symmetry fixes its plane and negates the normal (a reflection); the origin symmetry negates "
     "everything. Checked exactly on the matrix, with the determinant (+1 half-turn, -1 reflection)")
def _fixes(target, c):
    about = c["about"]
    M = _m(_call(target, "transform.symmetry", about=about))
    # the coordinates named are the fixed axis or the fixed plane's; the others are negated
    want = [-1, -1, -1] if about == "origin" else [1 if "xyz"[i] in about else -1 for i in range(3)]
    for j in range(3):
        col = [M[i][j] for i in range(3)]
        if col != [want[j] if i == j else 0 for i in range(3)]:
            kind = "fixed" if want[j] == 1 else "negated"
            raise Violation(f"symmetry {about!r}: e_{'xyz'[j]} should be {kind}, goes to {[float(x) for x in col]}")
    det = _det3(_block3(M))
    if det != (1 if want.count(-1) % 2 == 0 else -1):
        raise Violation(f"symmetry {about!r} has det {det}")
    if M[3] != [0, 0, 0, 1] or any(M[i][3] != 0 for i in range(3)):
        raise Violation(f"symmetry {about!r} is not linear (it moves the origin)")


def _shear_cases(dtype):
    return case(plane=st.sampled_from(tuple(S.SHEAR_PLANES)), sh=V(dtype, 2))


accuracy_law("transform.shear", _shear_cases)
nan_law("transform.shear", _shear_cases)
rejects_law("transform.shear", lambda dtype: case(plane=st.sampled_from(["x", "zy", "XY", "", "yx"]), sh=V(dtype, 2)),
            "plane", S.SHEAR_RULE)


@law("driving_coordinate_fixed", "transform.shear", _shear_cases,
     "a shear in directions yz leaves x unchanged, moves y and z by multiples of x only, fixes every "
     "point with x = 0 and keeps volumes (det 1); likewise for xz (driven by y) and xy (by z)")
def _shear_fixes(target, c):
    plane = c["plane"]
    k, (a, b) = S.SHEAR_PLANES[plane]
    H = _m(_call(target, "transform.shear", **c))
    for j in range(4):
        if j == k:
            continue
        col = [H[i][j] for i in range(4)]
        if col != [1 if i == j else 0 for i in range(4)]:
            raise Violation(f"shear {plane!r} moves e_{j} (a point with coordinate {k} = 0) "
                            f"to {[float(x) for x in col]}")
    if H[k] != [1 if j == k else 0 for j in range(4)]:
        raise Violation(f"shear {plane!r} changes coordinate {k}: row {[float(x) for x in H[k]]}")
    if _det3(_block3(H)) != 1:
        raise Violation(f"shear {plane!r} does not keep volumes: det {_det3(_block3(H))}")


def _shear_cot_cases(dtype):
    return case(theta=angles(dtype).filter(lambda a: a != 0))


accuracy_law("transform.shear_cot", _shear_cot_cases)
nan_law("transform.shear_cot", _shear_cot_cases)
def _with_a_zero(dtype, values):
    """A batch of values with a 0 (or -0) among them: one bad entry rejects the call."""
    return st.builds(lambda xs, i, z: cast(dtype, xs[:i] + [z] + xs[i:]), st.lists(values, max_size=4),
                     st.integers(0, 4), st.sampled_from([0.0, -0.0]))


rejects_law("transform.shear_cot", lambda dtype: case(theta=_with_a_zero(dtype, positive_angles(dtype))),
            "theta", S.SHEAR_COT_RULE)


@law("angle", "transform.shear_cot", lambda dtype: case(theta=positive_angles(dtype)),
     "H(theta) e_y = (cot theta, 1) makes the angle theta with the x axis: atan2(1, H_01) = theta, within "
     "the entry's bound times the slope of acot")
def _shear_angle(target, c):
    dt = dtype_of(c)
    th = to_fraction(c["theta"])
    H = _call(target, "transform.shear_cot", **c)
    _finite(H)
    b = spec_bounds("transform.shear_cot", target, dt, theta=th)[1]
    h = to_mp(to_fraction(H[0, 1]))
    exact = S.cot(th)
    lo = min(abs(h), abs(exact)) if (h > 0) == (exact > 0) else MP.mpf(0)
    bound = b / (1 + lo ** 2)
    if H[1, 1] != 1 or H[1, 0] != 0:
        raise Violation(f"the image of e_y is ({H[0, 1]}, {H[1, 1]}), not (cot theta, 1)")
    return check_errors([abs(MP.atan2(1, h) - to_mp(th))], [bound], "angle of H e_y")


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
        R = [row[:n] for row in _m(Rh)[:n]]
        cu = MP.mpf(get(fid).tolerance.c) * to_mp(EX.unit_roundoff(dt))
        ceta = MP.mpf(get(fid).tolerance.c) * to_mp(EX.eta(dt, flushes(target)))
        aR = mabs(R)
        B = [[(cu * x + ceta) / (1 - cu) for x in row] for row in aR]
        Bt, aRt = list(map(list, zip(*B))), list(map(list, zip(*aR)))
        G = _mmul(list(map(list, zip(*R))), R)
        bound = madd([[2 * x / (1 - cu) for x in row] for row in _mmul(aRt, B)], _mmul(Bt, B))
        worst = _compare(G, [[1 if i == j else 0 for j in range(n)] for i in range(n)], bound, "R^T R - I")
        det = _det3(R) if n == 3 else R[0][0] * R[1][1] - R[0][1] * R[1][0]
        # det(R' + E) - det(R') for |E| <= B: at most sum_ij B_ij times a bound on the cofactor
        # (the product of the other columns' 1-norms of |R'| + B); twice that for second order
        col = [sum((as_mp(aR[i][j]) + as_mp(B[i][j]) for i in range(n)), MP.mpf(0)) for j in range(n)]
        slack = sum((as_mp(B[i][j]) * math.prod(col[k] for k in range(n) if k != j)
                     for i in range(n) for j in range(n)), MP.mpf(0))
        if abs(as_mp(det) - 1) > 2 * slack:
            raise Violation(f"det R = {float(det)}, not +1 (bound {float(2 * slack):.3g})", math.inf)
        if size == 4:
            Mf = _m(Rh)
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
        ba = _bounds_grid(fid, target, dt, (4, 4), angle=a)
        bb = _bounds_grid(fid, target, dt, (4, 4), angle=b)
        C, bC = _composed(target, dt, Ra, Rb)
        want = S.pad4(S.rotation3(AXIS_OF[fid], a + b))
        return _compare(_m(C), want, madd(bC, product_error(_m(Ra), ba, _m(Rb), bb)), "R(a) R(b) vs R(a + b)")

    return check


for _fid in ROTATIONS4:
    _angle_addition(_fid)


# --- about a fixed point ----------------------------------------------------------------------------

def _about_point_cases(dtype):
    R4 = st.builds(lambda R, t: _embed(R, t * 0), rotations3(dtype), V(dtype))
    Rz = st.builds(lambda a: _embed(_r3(dtype, (a, 0.0, 0.0)), np.zeros(3)), st.floats(-math.pi, math.pi))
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
    Mf, pf = _m(c["M"]), exact_of(c["p"])
    B = _bounds_grid("transform.about_point", target, dt, (4, 4), M=Mf, p=pf)
    Mp = _call(target, "transform.about_point", **c)
    _finite(Mp)
    P = pf + [Fraction(1)]
    got = S.matvec(_m(Mp), P)
    want = [p + Mf[i][3] for i, p in enumerate(pf)] + [Fraction(1)]
    bound = [sum((as_mp(B[i][j]) * abs(as_mp(P[j])) for j in range(4)), MP.mpf(0)) for i in range(4)]
    worst = _compare(got, want, bound, "M' [p, 1] vs [p + a, 1]")
    if [Mf[i][2] for i in range(4)] == [0, 0, 1, 0] and Mf[2] == [0, 0, 1, 0]:
        # M's linear part fixes e_z: the whole line p + t e_z goes to itself shifted by a (for a
        # rotation about z, a = 0: the seed's line [10, 20, t] stays)
        for t in (Fraction(-7, 2), Fraction(29, 4)):
            Q = [pf[0], pf[1], pf[2] + t, Fraction(1)]
            bq = [sum((as_mp(B[i][j]) * abs(as_mp(Q[j])) for j in range(4)), MP.mpf(0)) for i in range(4)]
            wq = [Q[i] + Mf[i][3] for i in range(3)] + [Fraction(1)]
            worst = max(worst, _compare(S.matvec(_m(Mp), Q), wq, bq, f"M' [p + {t} e_z, 1] vs [p + {t} e_z + a, 1]"))
    return worst


# --- inverses -------------------------------------------------------------------------------------

accuracy_law("transform.invert", lambda dtype: case(M=invertible(dtype)))
nan_law("transform.invert", lambda dtype: case(M=invertible(dtype)))
rejects_law("transform.invert", lambda dtype: case(M=singular(dtype)), "M", S.INVERT_RULE)


@law("inverse", "transform.invert", lambda dtype: case(M=invertible(dtype)),
     "M M^-1 = I, formed exactly from the target's M^-1: |M X^ - I| <= |M| B (B the inverse's bound)")
def _inverse_law(target, c):
    dt = dtype_of(c)
    Mf = _m(c["M"])
    if not get("transform.invert").domain_for(dt)(M=Mf):
        raise OutOfDomain("singular to working precision")
    B = _bounds_grid("transform.invert", target, dt, (4, 4), M=Mf)
    X = _call(target, "transform.invert", **c)
    _finite(X)
    return _compare(S.matmul(Mf, _m(X)), S.identity(), _mmul(mabs(Mf), B), "M X - I")


def _matches_general(fid, cases):
    @law("matches_general", (fid, "transform.invert"), cases,
         "the closed form agrees with the general inverse, within both bounds plus the exact "
         "difference of the two formulas at this M (0 unless M's rotation is orthonormal only to "
         "within rounding)")
    def check(target, c):
        dt = dtype_of(c)
        Mf = _m(c["M"])
        f = get(fid)
        if not f.domain_for(dt)(M=Mf) or not get("transform.invert").domain_for(dt)(M=Mf):
            raise OutOfDomain("outside the closed form's or the inverse's domain")
        Bc = _bound_or_zero(fid, target, dt, (4, 4), M=Mf)
        Bg = _bounds_grid("transform.invert", target, dt, (4, 4), M=Mf)
        Xc = _call(target, fid, **c)
        Xg = _call(target, "transform.invert", **c)
        _finite(Xc, Xg)
        gap = [[abs(as_mp(a) - as_mp(b)) for a, b in zip(r1, r2)] for r1, r2 in zip(f.oracle(M=Mf), S.inverse(Mf))]
        return _compare(_m(Xc), _m(Xg), madd(madd(Bc, Bg), gap), f"{fid} vs transform.invert")

    return check


def _translations(dtype):
    return st.builds(lambda t: _embed(np.eye(3, dtype=dtype), t), V(dtype))


def _scales(dtype):
    return st.builds(lambda s: np.diag(np.append(s.astype(np.float64), 1.0)).astype(dtype),
                     V(dtype).filter(lambda s: np.all(s != 0)))


def _rotations4(dtype):
    return st.builds(lambda R: _embed(R, np.zeros(3)), rotations3(dtype))


def _spoilt(dtype, base, what):
    """Matrices of the wrong structure: one entry of a good one changed."""
    def spoil(M, i, j, x):
        M = M.copy()
        if what == "block":  # somewhere in the upper-left 3x3 block or the last row
            i, j = (i % 3, j % 3) if x > 0 else (3, j % 3)
        elif what == "offdiag":
            i, j = i % 3, (i + 1 + j % 2) % 3
        M[i, j] = M[i, j] + (x if x != 0 else 0.5)
        return M

    return case(M=st.builds(spoil, base(dtype), st.integers(0, 2), st.integers(0, 3),
                            st.sampled_from([0.25, -0.5, 1.0, 1e-3, -3.0])))


def _not_orthonormal(dtype):
    """Rotations scaled by 1 + 2^-k (k well above the rule's tolerance), sheared, or zeroed."""
    p = 24 if np.dtype(dtype) == np.float32 else 53

    def spoil(M, k, kind):
        M = M.astype(np.float64).copy()
        if kind == 0:
            M[:3, :3] *= 1 + 2.0 ** -k
        elif kind == 1:
            M[0, 1] += 2.0 ** -k
        else:
            M[:3, :3] = 0
        return cast(dtype, M)

    return st.builds(spoil, rigid(dtype), st.integers(1, p - 12), st.integers(0, 2))


for _fid, _cases in (("transform.translation_inverse", _translations), ("transform.scale_inverse", _scales),
                     ("transform.rotation_inverse", _rotations4), ("transform.rigid_inverse", rigid)):
    accuracy_law(_fid, lambda dtype, _c=_cases: case(M=_c(dtype)))
    _matches_general(_fid, lambda dtype, _c=_cases: case(M=_c(dtype)))

nan_law("transform.scale_inverse", lambda dtype: case(M=_scales(dtype)))
nan_law("transform.translation_inverse", lambda dtype: case(M=_translations(dtype)))
nan_law("transform.rotation_inverse", lambda dtype: case(M=_rotations4(dtype)))
nan_law("transform.rigid_inverse", lambda dtype: case(M=rigid(dtype)))
rejects_law("transform.translation_inverse", lambda dtype: _spoilt(dtype, _translations, "block"), "M",
            S.TRANSLATION_RULE)
rejects_law("transform.scale_inverse", lambda dtype: st.one_of(
    _spoilt(dtype, _scales, "offdiag"),
    case(M=st.builds(lambda M, i: _zero_diag(M, i), _scales(dtype), st.integers(0, 2)))), "M", S.SCALE_RULE)
rejects_law("transform.rotation_inverse", lambda dtype: case(M=_not_orthonormal(dtype).map(_drop_t)), "M",
            S.ROTATION_RULE)
rejects_law("transform.rigid_inverse", lambda dtype: case(M=_not_orthonormal(dtype)), "M", S.RIGID_RULE)


def _zero_diag(M, i):
    M = M.copy()
    M[i, i] = 0
    return M


def _drop_t(M):
    M = M.copy()
    M[:3, 3] = 0
    return M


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
    Bm = _bounds_grid("transform.instance", target, dt, (4, 4), s=exact_of(s), R=_m(R), t=exact_of(t))
    T = _call(target, "transform.translation", t=t)
    Sm = _call(target, "transform.scale", s=s)
    R4 = _embed(R, np.zeros(3, dtype=R.dtype))
    RS, bRS = _composed(target, dt, R4, Sm)
    TRS, bTRS = _composed(target, dt, T, RS)
    zero = _exact_bound("", (4, 4))
    e = madd(bTRS, product_error(_m(T), zero, _m(RS), bRS))
    return _compare(_m(M), _m(TRS), madd(Bm, e), "instance vs T R S")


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
        if want is not None and not np.array_equal(T, _embed(np.eye(3, dtype=dt), want)):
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
    R0, R1, u = _m(c["R0"]), _m(c["R1"]), to_fraction(c["u"])
    exact = S.matrix_lerp(R0, R1, u)
    Gx = S.matmul(S.transpose(exact), exact)
    dev = max(abs(Gx[i][j] - (1 if i == j else 0)) for i in range(3) for j in range(3))
    B = _bounds_grid("keyframe.matrix_lerp", target, dt, (3, 3), R0=R0, R1=R1, u=u)
    Rh = _call(target, "keyframe.matrix_lerp", **c)
    _finite(Rh)
    Rf = _m(Rh)
    aR = mabs(Rf)
    slack = madd(madd(_mmul(S.transpose(aR), B), _mmul(S.transpose(B), aR)), _mmul(S.transpose(B), B))
    worst_slack = max(_flat_mp(slack))
    if as_mp(dev) <= 4 * worst_slack:
        raise OutOfDomain("the two rotations are too close for the lerp to be visibly non-orthonormal")
    G = S.matmul(S.transpose(Rf), Rf)
    got = max(abs(G[i][j] - (1 if i == j else 0)) for i in range(3) for j in range(3))
    if as_mp(got) < as_mp(dev) - worst_slack:
        raise Violation(f"the lerp at u = {float(u)} is orthonormal to {float(got):.3g}, the exact lerp is off "
                        f"by {float(dev):.3g}: the target re-orthonormalised (it is not the formula)")
