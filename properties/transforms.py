"""Laws of chapter 4: homogeneous coordinates, applying and composing the 4x4 transforms, and the
elementary transforms (translation, scale, symmetry, shear); with the exact matrix helpers and the
strategies that the chapter's other law modules (rotations, inverses, instancing) share.

The laws behind the seed's "properties of transform": composition applies right to left and is
associative but (for rotations) not commutative; symmetries fix what they are named after. Bounds
are composed from the spec's bounds of what a law composes: if X^ = X + E with |E| <= B entrywise,
then |X^ Y^ - X Y| <= B |Y^| + (|X^| + B) B_Y (``product_error``); products of the target's float
outputs are formed exactly. No hand-set tolerances."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import get
from cgconform.spec import transforms as S
from cgconform.spec.exact import MP, to_fraction, to_mp

from .accuracy import call as _call  # shared helpers
from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import (accuracy_law, as_mp, check_errors, exact_of, examples_law, flat,
                       flushes, nan_law, rejects_law, spec_bounds)
from .compose import step
from .law import OutOfDomain, Violation, dtype_of, law
from .strategies import case, cast, exp_range, floats, full_mantissas, scalars, vectors

V = vectors
ROTATIONS3 = ("rotation.x", "rotation.y", "rotation.z")
ROTATIONS4 = ("transform.rotate_x", "transform.rotate_y", "transform.rotate_z")
AXIS_OF = {"rotation.x": "x", "rotation.y": "y", "rotation.z": "z",
           "transform.rotate_x": "x", "transform.rotate_y": "y", "transform.rotate_z": "z"}


# --- exact matrix helpers ------------------------------------------------------------------------

def exact_rows(a):
    """A float matrix (numpy) as rows of Fractions."""
    return exact_of(np.asarray(a, dtype=np.float64))


def _grid(flat_list, n, m):
    return [flat_list[i * m:(i + 1) * m] for i in range(n)]


def bounds_grid(fid, target, dtype, shape, **ex):
    return _grid(spec_bounds(fid, target, dtype, **ex), *shape)


def exact_bound(fid, shape):
    """A zero bound for an exact output (its error must be 0)."""
    return [[MP.mpf(0)] * shape[1] for _ in range(shape[0])]


def bound_or_zero(fid, target, dtype, shape, **ex):
    f = get(fid)
    if f.exact_output:
        return exact_bound(fid, shape)
    return bounds_grid(fid, target, dtype, shape, **ex)


def mabs(A):
    return [[abs(as_mp(x)) for x in row] for row in A]


def madd(A, B):
    return [[as_mp(a) + as_mp(b) for a, b in zip(ra, rb)] for ra, rb in zip(A, B)]


def mmul(A, B):
    return [[sum((as_mp(A[i][k]) * as_mp(B[k][j]) for k in range(len(B))), MP.mpf(0)) for j in range(len(B[0]))]
            for i in range(len(A))]


def product_error(Xh, BX, Yh, BY):
    """Bound on |Xh Yh - X Y| when |Xh - X| <= BX and |Yh - Y| <= BY (entrywise)."""
    return madd(mmul(BX, mabs(Yh)), mmul(madd(mabs(Xh), BX), BY))


def flat_mp(A):
    return [as_mp(x) for x in flat(A)]


def compare(got, want, bound, what):
    """|got - want| <= bound entrywise (all exact/mpf), else Violation."""
    err = [abs(as_mp(g) - as_mp(w)) for g, w in zip(flat(got), flat(want))]
    return check_errors(err, flat_mp(bound), what)




def det3(A):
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


def r3(dtype, angles3):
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
    return st.one_of(st.one_of(ang, near_axis, half_turns).map(lambda t: r3(dtype, t)), perms)


def embed(A3, t):
    M = np.zeros((4, 4), dtype=A3.dtype)
    M[:3, :3] = A3
    M[:3, 3] = t
    M[3, 3] = 1
    return M


def rigid(dtype):
    return st.builds(embed, rotations3(dtype), V(dtype))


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
    return compare(got.exact, pf, bound, "to_cartesian(from_cartesian(p, w)) vs p")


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


def composed(target, dt, A, B):
    """The target's A B, and the bound on its distance from the exact product of A and B."""
    C = _call(target, "transform.compose", A=A, B=B)
    _finite(C)
    return C, bounds_grid("transform.compose", target, dt, (4, 4), A=exact_rows(A), B=exact_rows(B))


@law("associative", "transform.compose", lambda dtype: case(A=matrices(dtype), B=matrices(dtype), C=matrices(dtype)),
     "(A B) C = A (B C): both ways within their composed bounds of the exact A B C")
def _associative(target, c):
    dt = dtype_of(c)
    A, B, Cm = c["A"], c["B"], c["C"]
    AB, bAB = composed(target, dt, A, B)
    BC, bBC = composed(target, dt, B, Cm)
    L, bL = composed(target, dt, AB, Cm)
    R, bR = composed(target, dt, A, BC)
    zero = exact_bound("", (4, 4))
    eL = madd(bL, product_error(exact_rows(AB), bAB, exact_rows(Cm), zero))
    eR = madd(bR, product_error(exact_rows(A), zero, exact_rows(BC), bBC))
    return compare(exact_rows(L), exact_rows(R), madd(eL, eR), "(AB)C vs A(BC)")


@law("applies_in_order", ("transform.compose", "transform.apply"),
     lambda dtype: case(A=matrices(dtype), B=matrices(dtype), P=homogeneous(dtype)),
     "P' = (M1 M2) P = M1 (M2 P): the rightmost matrix acts first")
def _applies_in_order(target, c):
    dt = dtype_of(c)
    A, B, P = c["A"], c["B"], c["P"]
    AB, bAB = composed(target, dt, A, B)
    left = _call(target, "transform.apply", M=AB, P=P)
    BP = _call(target, "transform.apply", M=B, P=P)
    _finite(left, BP)
    right = _call(target, "transform.apply", M=A, P=BP)
    _finite(right)
    col = lambda v: [[x] for x in v]  # noqa: E731
    b1 = [[b] for b in spec_bounds("transform.apply", target, dt, M=exact_rows(AB), P=exact_of(P))]
    b2 = [[b] for b in spec_bounds("transform.apply", target, dt, M=exact_rows(B), P=exact_of(P))]
    b3 = [[b] for b in spec_bounds("transform.apply", target, dt, M=exact_rows(A), P=exact_of(BP))]
    zero = exact_bound("", (4, 1))
    eL = madd(b1, product_error(exact_rows(AB), bAB, col(exact_of(P)), zero))
    eR = madd(b3, product_error(exact_rows(A), exact_bound("", (4, 4)), col(exact_of(BP)), b2))
    return compare(exact_of(left), exact_of(right), [x[0] for x in madd(eL, eR)], "(M1 M2) P vs M1 (M2 P)")


def _rotation_pairs(dtype):
    return case(a=positive_angles(dtype), b=positive_angles(dtype))


@law("rotations_do_not_commute", ("transform.compose", "transform.rotate_x", "transform.rotate_y"), _rotation_pairs,
     "R_x(a) R_y(b) - R_y(b) R_x(a) is the exact commutator (nonzero for a, b in (0, pi)), within the "
     "composed bounds: a compose that swapped its arguments, or rotations that commute, fail")
def _do_not_commute(target, c):
    dt = dtype_of(c)
    a, b = c["a"], c["b"]
    Rx, Ry = _call(target, "transform.rotate_x", angle=a), _call(target, "transform.rotate_y", angle=b)
    bx = bounds_grid("transform.rotate_x", target, dt, (4, 4), angle=to_fraction(a))
    by = bounds_grid("transform.rotate_y", target, dt, (4, 4), angle=to_fraction(b))
    XY, bXY = composed(target, dt, Rx, Ry)
    YX, bYX = composed(target, dt, Ry, Rx)
    ex = S.pad4(S.rotation3("x", to_fraction(a)))
    ey = S.pad4(S.rotation3("y", to_fraction(b)))
    want = [[p - q for p, q in zip(r1, r2)] for r1, r2 in zip(mmul(ex, ey), mmul(ey, ex))]
    got = [[to_mp(p) - to_mp(q) for p, q in zip(r1, r2)] for r1, r2 in zip(exact_rows(XY), exact_rows(YX))]
    e1 = madd(bXY, product_error(exact_rows(Rx), bx, exact_rows(Ry), by))
    e2 = madd(bYX, product_error(exact_rows(Ry), by, exact_rows(Rx), bx))
    return compare(got, want, madd(e1, e2), "R_x R_y - R_y R_x vs the exact commutator")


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
        C, bC = composed(target, dt, Fa, Fb)
        want = make([combine(x, y) for x, y in zip(exact_of(c["a"]), exact_of(c["b"]))])
        return compare(exact_rows(C), want, bC, f"compose({fid}(a), {fid}(b)) vs {fid} of the combination")

    return check


_group_law("transform.translation", "t", lambda x, y: x + y, S.translation_matrix,
           "T(a) T(b) = T(a + b) (translations compose by adding), within compose's bound")
_group_law("transform.scale", "s", lambda x, y: x * y, S.scale_matrix,
           "S(a) S(b) = S(a b) componentwise, within compose's bound")


@law("determinant", "transform.scale", lambda dtype: case(s=V(dtype)),
     "det S(s) = s_x s_y s_z exactly (formed exactly from the target's matrix): negative for an odd "
     "number of negative factors, a reflection ('reflection corresponds to negative scale factors')")
def _scale_det(target, c):
    M = exact_rows(_call(target, "transform.scale", **c))
    want = math.prod(exact_of(c["s"]))
    det = det3(_block3(M)) * M[3][3]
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
    M = exact_rows(_call(target, "transform.symmetry", about=about))
    # the coordinates named are the fixed axis or the fixed plane's; the others are negated
    want = [-1, -1, -1] if about == "origin" else [1 if "xyz"[i] in about else -1 for i in range(3)]
    for j in range(3):
        col = [M[i][j] for i in range(3)]
        if col != [want[j] if i == j else 0 for i in range(3)]:
            kind = "fixed" if want[j] == 1 else "negated"
            raise Violation(f"symmetry {about!r}: e_{'xyz'[j]} should be {kind}, goes to {[float(x) for x in col]}")
    det = det3(_block3(M))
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
    H = exact_rows(_call(target, "transform.shear", **c))
    for j in range(4):
        if j == k:
            continue
        col = [H[i][j] for i in range(4)]
        if col != [1 if i == j else 0 for i in range(4)]:
            raise Violation(f"shear {plane!r} moves e_{j} (a point with coordinate {k} = 0) "
                            f"to {[float(x) for x in col]}")
    if H[k] != [1 if j == k else 0 for j in range(4)]:
        raise Violation(f"shear {plane!r} changes coordinate {k}: row {[float(x) for x in H[k]]}")
    if det3(_block3(H)) != 1:
        raise Violation(f"shear {plane!r} does not keep volumes: det {det3(_block3(H))}")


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
