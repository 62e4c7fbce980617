"""Chapter 6 specifics: the seed's errata (exactly, on the oracle), the lock convention, the bad inputs
of the four functions (DomainError naming the argument and the rule; NaN under jit; NaN propagates),
and gradients on jax and torch at and near the identity, near the lock and at it."""
from fractions import Fraction

import numpy as np
import pytest

import cgconform.impl as I
from cgconform.properties import euler as PE
from cgconform.properties import euler_from as PEF
from cgconform.spec import DomainError
from cgconform.spec import euler as S
from cgconform.spec import quaternions as SQ
from cgconform.spec.conventions import FINITE_RULE
from cgconform.spec.exact import MP
from cgconform.spec.transforms import matmul, rotation3, transpose
from .test_bad_input import assert_raises_naming, under_jit

TINY = MP.mpf(10) ** -50


def _maxdiff(A, B):
    return max(abs(a - b) for ra, rb in zip(A, B) for a, b in zip(ra, rb))


# --- errata --------------------------------------------------------------------------------------

def test_seed_matrix_is_consistent_and_transposed():
    """seed-euler-matrix-transposed: the seed's printed product equals the product of its three factors
    (consistent), each factor is the transpose of chapter 4's, and the product is (R_z R_y R_x)^T: the
    inverse of extrinsic 'xyz', not R_x R_y R_z ('XYZ')."""
    t = [Fraction(1, 3), Fraction(-2, 5), Fraction(7, 9)]
    (Fx, Fy, Fz), printed = S.seed_matrix_xyz(t)
    assert _maxdiff(matmul(matmul(Fx, Fy), Fz), printed) < TINY
    for F, ax, a in ((Fx, "x", t[0]), (Fy, "y", t[1]), (Fz, "z", t[2])):
        assert _maxdiff(F, transpose(rotation3(ax, a))) < TINY
    assert _maxdiff(printed, transpose(S.to_matrix(t, "xyz"))) < TINY
    assert _maxdiff(printed, S.to_matrix(t, "XYZ")) > MP.mpf("0.1")


def test_seed_moving_axes_expansion():
    """seed-moving-axes-expansion: the moved axes conjugate the other way; the seed's first middle term
    happens to equal R_x R_y (R_x(a) R_x(-a) = I), its second is another matrix; the right expansion
    telescopes exactly to the fixed-axis product."""
    a, b, g = S.degrees(-60, 30, 45)
    one, two = S.seed_moving_axes(a, b, g)
    assert _maxdiff(one, matmul(rotation3("x", a), rotation3("y", b))) < TINY
    XYZ = S.to_matrix([a, b, g], "XYZ")
    assert _maxdiff(two, XYZ) > MP.mpf("0.5")
    # R_y'(b) = R_x(a) R_y(b) R_x(-a); R_z''(g) = (R_x(a) R_y(b)) R_z(g) (R_x(a) R_y(b))^-1
    Rx, Ry, Rz = rotation3("x", a), rotation3("y", b), rotation3("z", g)
    Ry1 = matmul(matmul(Rx, Ry), rotation3("x", -a))
    XY = matmul(Rx, Ry)
    Rz2 = matmul(matmul(XY, Rz), transpose(XY))
    assert _maxdiff(matmul(matmul(Rz2, Ry1), Rx), XYZ) < TINY
    # the moved y axis is R_x(a) e_y
    axis = [Rx[r][1] for r in range(3)]
    v = [sum(Ry1[r][c] * axis[c] for c in range(3)) for r in range(3)]
    assert max(abs(x - y) for x, y in zip(v, axis)) < TINY


def _slerp_mid(qa, qb):
    if sum(x * y for x, y in zip(qa, qb)) < 0:
        qb = [-x for x in qb]
    m = [x + y for x, y in zip(qa, qb)]
    n = MP.sqrt(sum(x * x for x in m))
    return [x / n for x in m]


def test_seed_interpolation_midpoint():
    """seed-interpolation-midpoint: fixed x-y-z (0, 90, 0) -> (90, 45, 90) degrees is a 45-degree turn; the
    geodesic midpoint is (90, 67.5, 90) (the seed's figure), the seed's text's (90, 22.5, 90) is 45 degrees
    from it, and the direct interpolation (45, 67.5, 45) 17.1 degrees (the seed's point stands)."""
    q = {k: S._to_quat(S.degrees(*v), "xyz") for k, v in
         (("start", S.INTERP_START), ("end", S.INTERP_END), ("mid", S.INTERP_MIDPOINT), ("lerp", S.INTERP_LERP),
          ("text", S.INTERP_SEED_TEXT))}
    mid = SQ.to_matrix(_slerp_mid(q["start"], q["end"]))
    R = {k: S.to_matrix(S.degrees(*v), "xyz") for k, v in
         (("start", S.INTERP_START), ("end", S.INTERP_END), ("mid", S.INTERP_MIDPOINT), ("lerp", S.INTERP_LERP),
          ("text", S.INTERP_SEED_TEXT))}
    deg = lambda A, B: MP.degrees(PE._geodesic(A, B))  # noqa: E731
    assert abs(deg(R["start"], R["end"]) - 45) < TINY
    assert _maxdiff(R["mid"], mid) < TINY
    assert abs(deg(R["text"], mid) - 45) < TINY
    assert abs(deg(R["text"], R["start"]) - MP.mpf("67.5")) < TINY
    assert 17.1 < float(deg(R["lerp"], mid)) < 17.2


@pytest.mark.parametrize("seq", ["xxy", "XXY", "yzz", "ZZX"])
def test_repeated_axis_is_rejected(seq):
    """seed-repeated-axis-wording: no axis may follow itself (x-x-y is no sequence)."""
    with pytest.raises(DomainError) as e:
        I.euler_to_matrix([0.1, 0.2, 0.3], seq)
    assert e.value.argument == "seq" and "no axis right after itself" in e.value.rule


def test_seed_general_rotation_naming():
    """seed-general-rotation-naming: the seed's 'R(theta) = R_z(theta_z) R_y(theta_y) R_x(theta_x)', called
    Euler angles, is fixed 'xyz' (tx, ty, tz) = Euler 'ZYX' (tz, ty, tx), exactly in the oracle, and not
    the moving-axes 'XYZ' (tx, ty, tz) = R_x R_y R_z; impl agrees bit for bit on the two names."""
    tx, ty, tz = MP.mpf("0.5"), MP.mpf("0.25"), MP.mpf("-0.75")
    seed = matmul(matmul(rotation3("z", tz), rotation3("y", ty)), rotation3("x", tx))
    assert _maxdiff(S.to_matrix([tx, ty, tz], "xyz"), seed) < TINY
    assert _maxdiff(S.to_matrix([tz, ty, tx], "ZYX"), seed) < TINY
    assert _maxdiff(S.to_matrix([tx, ty, tz], "XYZ"), seed) > MP.mpf("0.1")
    for e in S.GENERAL_ROTATION_EXAMPLES:
        assert _maxdiff(S.to_matrix(e.inputs["angles"], e.inputs["seq"]), e.expected) < TINY
    a = np.array([0.5, 0.25, -0.75])
    assert np.array_equal(I.euler_to_matrix(a, "xyz"), I.euler_to_matrix(a[::-1].copy(), "ZYX"))


def test_seed_reversal_example():
    """The seed's z-x-z Euler (-60, 30, 45) = z-x-z fixed (45, 30, -60), exactly in the oracle and bit for bit
    in impl."""
    a = S.degrees(-60, 30, 45)
    assert _maxdiff(S.to_matrix(a, "ZXZ"), S.to_matrix(a[::-1], "zxz")) < TINY
    d = np.radians([-60.0, 30.0, 45.0])
    assert np.array_equal(I.euler_to_matrix(d, "ZXZ"), I.euler_to_matrix(d[::-1].copy(), "zxz"))


# --- the lock ------------------------------------------------------------------------------------

@pytest.mark.parametrize("seq", S.SEQUENCES)
def test_lock_is_rank_two_in_the_oracle(seq):
    """At the exact lock angles (a + t, b, c - sigma t) gives the same matrix (lock_sign finds sigma to 2^-150);
    away from it neither sign does."""
    for b in S.lock_angles(seq):
        assert S.lock_sign(seq, b) in (1, -1)
    with pytest.raises(AssertionError):
        S.lock_sign(seq, S.lock_angles(seq)[0] + MP.mpf("0.5"))


@pytest.mark.parametrize("seq", S.SEQUENCES)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_lock_answer_is_third_angle_zero(seq, dtype):
    """In gimbal lock impl answers with the third angle 0 (as named: for 'xyz' the last angle, the turn about
    the fixed z axis applied last), in the canonical ranges, and the answer rebuilds the rotation."""
    for b in PE.lock_middles(seq):
        R = PE.np_matrix([0.4, b, -0.9], seq).astype(dtype)
        got = np.asarray(I.euler_from_matrix(R, seq))
        assert got[2] == 0, got
        assert got[1] == np.asarray(b, dtype=dtype), got  # the lock angle itself
        assert not S.canonical(got.tolist(), seq, dtype)
        back = PE.np_matrix(got.astype(np.float64), seq)
        assert np.abs(back - R).max() < 64 * np.finfo(dtype).eps


def _geo(A, B):
    return PE._geodesic(A, B)


@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "xzx", "YZX", "yxy"])
def test_lock_snap_costs_a_turn_by_s(seq):
    """GEO_WHY's lock branch: the exact lock reading (third angle 0, middle angle the lock angle, first from
    column j) of a rotation s from the lock is a turn by s from it (ratio <= 1 + s); with the middle angle
    taken by atan2 instead (not snapped) it is ~2 s, the old, unaccounted term."""
    rng = np.random.default_rng(5)
    worst = snapped_b_off = 0
    for lock in S.lock_angles(seq):
        for _ in range(8):
            a, c = (MP.mpf(x) for x in rng.uniform(-3.1, 3.1, 2))
            s = MP.mpf(10) ** -12
            Q = S.to_matrix([a, lock + (1 if rng.uniform() < 0.5 else -1) * s, c], seq)
            ang, m = S.angles_of(Q, seq, lock_below=1)
            worst = max(worst, _geo(S.to_matrix(ang, seq), Q) / m)
            free = list(ang)
            free[1] = S.angles_of(Q, seq)[0][1]  # atan2's b
            snapped_b_off = max(snapped_b_off, _geo(S.to_matrix(free, seq), Q) / m)
    assert worst <= 1 + MP.mpf(10) ** -10, worst
    assert snapped_b_off > 1.9, snapped_b_off


@pytest.mark.parametrize("seq", ["XYZ", "ZXZ", "YZX", "yxy"])
def test_general_branch_residual_rho(seq):
    """GEO_WHY (iii): with the first angle off by delta and the third read exactly from the row m for it,
    the rebuilt rotation is off by rho <= |delta| s (to first order) and rho <= 2 s (1 + s) for any delta."""
    i, j, k3, intrinsic = S.axes_of(seq.upper())
    k = 3 - i - j
    eps = 1 if (j - i) % 3 == 1 else -1
    tait = k3 != i
    rng = np.random.default_rng(6)
    for off in (MP.mpf(10) ** -10, MP.mpf("1e-3"), MP.mpf("0.3")):
        for _ in range(6):
            a, c = (MP.mpf(x) for x in rng.uniform(-3.1, 3.1, 2))
            up = seq.upper()
            Q = S.to_matrix([a, S.lock_angles(up)[0] + off, c], up)
            s = abs(MP.cos(S.lock_angles(up)[0] + off)) if tait else abs(MP.sin(off))
            for delta in (MP.mpf(10) ** -8, MP.mpf(rng.uniform(-3, 3))):
                ah = a + delta
                m = [MP.cos(ah) * Q[j][n] + eps * MP.sin(ah) * Q[k][n] for n in range(3)]
                cs = MP.atan2(eps * m[i], m[j]) if tait else MP.atan2(-eps * m[k], m[j])
                rho = _geo(S.to_matrix([ah, S.lock_angles(up)[0] + off, cs], up), Q)
                assert rho <= 2 * s * (1 + s), (off, delta, rho / s)
                if abs(delta) < 1e-6:
                    assert rho <= abs(delta) * s * (1 + MP.mpf(10) ** -6), (off, rho / (abs(delta) * s))


@pytest.mark.parametrize("seq", S.SEQUENCES)
def test_canonical_at_identity_and_half_turns(seq):
    """R = I gives (0, 0, 0) exactly; the half-turns give angles in the canonical ranges (+pi, never -pi
    in float32, whose -fl(pi) lies below -pi)."""
    assert I.euler_from_matrix(np.eye(3), seq).tolist() == [0.0, 0.0, 0.0]
    for dtype in (np.float32, np.float64):
        for M in (np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1])):
            got = np.asarray(I.euler_from_matrix(M.astype(dtype), seq))
            assert not S.canonical(got.tolist(), seq, dtype), (M, got)
            assert float(got.min()) > -np.pi


def test_fixed_cases_cover_every_convention():
    for fixed in (PE._fixed_triples, PE.fixed_rotations, PEF._fixed_quats, PE._lock_fixed, PEF._lock_rotations_fixed,
                  PEF._lock_quats_fixed):
        assert {c["seq"] for c in fixed(np.float64)} == set(S.SEQUENCES)


# --- bad input -------------------------------------------------------------------------------------

REFLECTION = np.diag([1.0, 1.0, -1.0])
ROT = PE.np_matrix([0.3, 0.7, -1.1], "XYZ")
BAD = [
    (I.euler_to_matrix, dict(angles=[0.1, 0.2, 0.3], seq="xyzz"), "seq", "24 sequences"),
    (I.euler_to_matrix, dict(angles=[0.1, 0.2, 0.3], seq="XyZ"), "seq", "never mixed"),
    (I.euler_to_quat, dict(angles=[0.1, 0.2, 0.3], seq="abc"), "seq", "24 sequences"),
    (I.euler_from_matrix, dict(R=ROT, seq="ZXZ "), "seq", "24 sequences"),
    (I.euler_from_quat, dict(q=[1.0, 0, 0, 0], seq=""), "seq", "24 sequences"),
    (I.euler_to_matrix, dict(angles=[0.1, 0.2], seq="xyz"), "angles", "shape"),
    (I.euler_to_quat, dict(angles=[[0.1, 0.2, 0.3, 0.4]], seq="xyz"), "angles", "shape"),
    (I.euler_from_matrix, dict(R=np.eye(4), seq="xyz"), "R", "shape"),
    (I.euler_from_quat, dict(q=[1.0, 0, 0], seq="xyz"), "q", "shape"),
    (I.euler_from_matrix, dict(R=REFLECTION, seq="xyz"), "R", "det R = +1"),
    (I.euler_from_matrix, dict(R=-ROT, seq="ZYZ"), "R", "det R = +1"),
    (I.euler_from_matrix, dict(R=ROT * 1.001, seq="XYZ"), "R", "orthonormal"),
    (I.euler_from_matrix, dict(R=np.zeros((3, 3)), seq="zxz"), "R", "orthonormal"),
    (I.euler_from_quat, dict(q=[0.0, 0.0, 0.0, 0.0], seq="xyz"), "q", "unit"),
    (I.euler_from_quat, dict(q=[1.0, 0.0, 0.0, 1e-6], seq="ZXZ"), "q", "unit"),
    (I.euler_from_quat, dict(q=[2.0, 0.0, 0.0, 0.0], seq="zyx"), "q", "unit"),
    (I.euler_to_matrix, dict(angles=[0.1, np.inf, 0.3], seq="xyz"), "angles", "finite"),
    (I.euler_to_quat, dict(angles=[-np.inf, 0.2, 0.3], seq="ZYZ"), "angles", "finite"),
    (I.euler_from_matrix, dict(R=np.where(np.eye(3) > 0, np.inf, 0.0), seq="xyz"), "R", ""),
    (I.euler_from_quat, dict(q=[np.inf, 0.0, 0.0, 0.0], seq="xyz"), "q", ""),
]


@pytest.mark.parametrize("fn,kwargs,argument,words", BAD, ids=[f"{b[0].__name__}-{i}" for i, b in enumerate(BAD)])
def test_bad_values_raise_naming_the_argument(fn, kwargs, argument, words):
    assert_raises_naming(fn, kwargs, argument, words)


def test_infinite_inputs_are_in_the_records():
    from cgconform.spec import get

    for fid, arg in (("euler.to_matrix", "angles"), ("euler.to_quat", "angles"), ("euler.from_matrix", "R"),
                     ("euler.from_quat", "q")):
        assert (arg, FINITE_RULE) in get(fid).bad_input
        assert ("seq", S.SEQ_RULE) in get(fid).bad_input


def test_bad_values_give_nan_under_jit():
    for fn, kwargs, argument, words in BAD:
        if argument == "seq" or words == "shape":
            continue  # the name and the shapes are known while tracing: they raise under jit too
        out = under_jit(fn, kwargs)
        assert np.all(np.isnan(out)), (fn.__name__, kwargs, out)


@pytest.mark.parametrize("seq", ["xyz", "ZXZ", "YXY", "zyx"])
def test_nan_propagates(seq):
    a = np.array([0.1, np.nan, 0.3])
    assert np.all(np.isnan(I.euler_to_matrix(a, seq)))
    assert np.all(np.isnan(I.euler_to_quat(a, seq)))
    R = ROT.copy()
    R[1, 2] = np.nan
    assert np.all(np.isnan(I.euler_from_matrix(R, seq)))
    assert np.all(np.isnan(I.euler_from_quat(np.array([np.nan, 0.0, 0.0, 1.0]), seq)))


def test_batch_of_mixed_good_and_bad_raises():
    R = np.stack([ROT, REFLECTION])
    with pytest.raises(DomainError):
        I.euler_from_matrix(R, "xyz")
    out = np.asarray(I.euler_from_matrix(np.stack([ROT, np.eye(3)]), "XYZ"))
    assert out.shape == (2, 3) and np.allclose(out[0], [0.3, 0.7, -1.1], atol=1e-14, rtol=0)


# --- gradients ----------------------------------------------------------------------------------------

def _oracle_grad(fn, x, w):
    """d/dx sum(w * fn(x)) by central differences on the exact oracle, rational steps h = 1e-25."""
    h = Fraction(1, 10 ** 25)
    g = np.zeros(x.shape)
    for idx in np.ndindex(x.shape):
        vals = []
        for sgn in (1, -1):
            ex = np.vectorize(Fraction, otypes=[object])(x)
            ex[idx] += sgn * h
            out = np.asarray(fn(ex.tolist()), dtype=object).reshape(-1)
            vals.append(sum(MP.mpf(float(wi)) * MP.mpf(o) for wi, o in zip(w.reshape(-1), out)))
        g[idx] = float((vals[0] - vals[1]) / (2 * h))
    return g


def _autodiff(backend, fn, x, w, seq):
    from cgconform.properties.target import backend_module

    mod = backend_module(backend)
    if backend == "jax":
        import jax

        return np.asarray(jax.grad(lambda v: (mod.asarray(w) * fn(v, seq)).sum())(mod.asarray(x)))
    t = mod.tensor(x, requires_grad=True)
    (mod.tensor(w) * fn(t, seq)).sum().backward()
    return t.grad.numpy()


def _to_matrix_points(seq):
    lk = PE.lock_middles(seq)[0]
    return [np.zeros(3), np.array([1e-3, -2e-3, 5e-4]), np.array([0.4, lk - 1e-3, -0.9]), np.array([0.3, lk, 0.2])]


def _from_matrix_points(seq):
    """(R, s): near the identity (Tait-Bryan: far from the lock; proper Euler: near it) and near the lock."""
    lk = PE.lock_middles(seq)[0]
    step = 1e-3 if lk in (0.0, -np.pi / 2) else -1e-3
    pts = [[0.4, lk + step, -0.9], [0.2, lk + 10 * step, 0.7]]
    if S.is_tait_bryan(seq):
        pts += [[1e-3, -2e-3, 5e-4], [0.0, 0.0, 0.0]]
    return [PE.np_matrix(p, seq) for p in pts]


@pytest.mark.parametrize("backend", ["jax", "torch"])
@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "yzy", "YZX", "xzx"])
def test_to_matrix_gradient(backend, seq):
    """Finite and the oracle's (central differences at 200 bits) at and near the identity and the lock:
    to_matrix is smooth everywhere (its 54 or so rounded operations: within 64u of the gradient's size)."""
    pytest.importorskip(backend)
    rng = np.random.default_rng(0)
    for a in _to_matrix_points(seq):
        w = rng.uniform(0.5, 1.5, (3, 3))
        got = _autodiff(backend, I.euler_to_matrix, a, w, seq)
        want = _oracle_grad(lambda x: S.to_matrix(x, seq), a, w)
        assert np.all(np.isfinite(got))
        np.testing.assert_allclose(got, want, rtol=0, atol=64 * 2.0 ** -53 * max(1.0, np.abs(want).max()))


@pytest.mark.parametrize("backend", ["jax", "torch"])
@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "yzy", "YZX", "xzx"])
def test_from_matrix_gradient_away_from_the_lock(backend, seq):
    """Finite and the oracle's (angles of the polar factor, central differences at 200 bits) near the
    identity and 1e-3 and 1e-2 from the lock: the outer angles' derivatives grow like 1/s, and so do their
    rounding errors: within 64u (1 + 1/s) of the gradient's size."""
    pytest.importorskip(backend)
    rng = np.random.default_rng(1)
    for R in _from_matrix_points(seq):
        s = float(S.lock_measure_matrix(R.tolist(), seq))
        w = rng.uniform(0.5, 1.5, 3)
        got = _autodiff(backend, I.euler_from_matrix, R, w, seq)
        want = _oracle_grad(lambda x: S._from_matrix(x, seq), R, w)
        assert np.all(np.isfinite(got))
        np.testing.assert_allclose(got, want, rtol=0,
                                   atol=64 * 2.0 ** -53 * (1 + 1 / s) * max(1.0, np.abs(want).max()))

def _quat_points(seq):
    """Unit q near the identity and 1e-3 and 1e-2 from the lock (s >> 1/u: the derivative exists)."""
    lk = PE.lock_middles(seq)[0]
    step = 1e-3 if lk in (0.0, -np.pi / 2) else -1e-3
    pts = [[0.4, lk + step, -0.9], [0.2, lk + 10 * step, 0.7]]
    if S.is_tait_bryan(seq):
        pts += [[1e-3, -2e-3, 5e-4]]
    return [PEF._np_quat(p, seq) for p in pts]


@pytest.mark.parametrize("backend", ["jax", "torch"])
@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "xzx"])
def test_to_quat_gradient(backend, seq):
    """Finite and the oracle's (central differences at 200 bits) at and near the identity and the lock:
    to_quat is smooth everywhere (within 64u of the gradient's size)."""
    pytest.importorskip(backend)
    rng = np.random.default_rng(2)
    for a in _to_matrix_points(seq):
        w = rng.uniform(0.5, 1.5, 4)
        got = _autodiff(backend, I.euler_to_quat, a, w, seq)
        want = _oracle_grad(lambda x: S._to_quat(x, seq), a, w)
        assert np.all(np.isfinite(got))
        np.testing.assert_allclose(got, want, rtol=0, atol=64 * 2.0 ** -53 * max(1.0, np.abs(want).max()))


@pytest.mark.parametrize("backend", ["jax", "torch"])
@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "xzx"])
def test_from_quat_gradient_away_from_the_lock(backend, seq):
    """Finite and the oracle's (the angles of the rotation of q / |q|, homogeneous in q: central differences
    at 200 bits in all four components) near the identity and 1e-3, 1e-2 from the lock: within 64u (1 + 1/s)
    of the gradient's size."""
    pytest.importorskip(backend)
    rng = np.random.default_rng(3)
    for q in _quat_points(seq):
        s = float(S.lock_measure_quat(q.tolist(), seq))
        w = rng.uniform(0.5, 1.5, 3)
        got = _autodiff(backend, I.euler_from_quat, q, w, seq)
        want = _oracle_grad(lambda x: S._from_quat(x, seq), q, w)
        assert np.all(np.isfinite(got))
        np.testing.assert_allclose(got, want, rtol=0,
                                   atol=64 * 2.0 ** -53 * (1 + 1 / s) * max(1.0, np.abs(want).max()))


def _lock_branch_grad(fn, x, k, seq):
    """d/dx of angle k of the exact lock reading (spec.euler.angles_of with the lock forced: the branch
    impl takes at the lock), central differences at 200 bits."""
    w = np.eye(3)[k]
    return _oracle_grad(lambda v: S.angles_of(fn(v), seq, lock_below=MP.mpf(10) ** -20)[0], x, w)


@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "xzx"])
def test_from_matrix_gradient_at_the_lock_is_the_lock_branch(seq):
    """At the lock the derivative does not exist; impl's gradient is finite and that of the lock branch: the
    first angle's is the derivative of the exact lock reading (atan2 of column j of the polar factor, whose
    derivative at a rotation is that of impl's Newton-Schulz step), the middle and third angles' are 0
    (constants there), on jax and torch alike (and the two agree to rounding)."""
    pytest.importorskip("jax")
    pytest.importorskip("torch")
    from cgconform.spec.quaternions import polar_factor

    for lock in (0, 1):
        R = PE.np_matrix([0.4, 0.0, -0.9], seq, lock)  # exactly locked
        want = _lock_branch_grad(lambda v: polar_factor(v), R, 0, seq)
        grads = {}
        for backend in ("jax", "torch"):
            g = [_autodiff(backend, I.euler_from_matrix, R, np.eye(3)[k], seq) for k in range(3)]
            assert all(np.all(np.isfinite(x)) for x in g), g
            assert np.all(g[1] == 0) and np.all(g[2] == 0), (g[1], g[2])
            np.testing.assert_allclose(g[0], want, rtol=0, atol=64 * 2.0 ** -53 * max(1.0, np.abs(want).max()))
            grads[backend] = g[0]
        np.testing.assert_allclose(grads["jax"], grads["torch"], rtol=0, atol=16 * 2.0 ** -53)


@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "xzx"])
def test_from_quat_gradient_at_the_lock_is_the_lock_branch(seq):
    """As for from_matrix: at an exact lock (properties.euler_from._lock_quat) the first angle's gradient is the
    lock reading's derivative through R(q) / (q . q), the middle and third angles' are 0, on both
    backends, which agree."""
    pytest.importorskip("jax")
    pytest.importorskip("torch")
    for lock in (0, 1):
        q = PEF._lock_quat(0.4, seq, lock)
        want = _lock_branch_grad(S.quat_rotation, q, 0, seq)
        grads = {}
        for backend in ("jax", "torch"):
            g = [_autodiff(backend, I.euler_from_quat, q, np.eye(3)[k], seq) for k in range(3)]
            assert all(np.all(np.isfinite(x)) for x in g), g
            assert np.all(g[1] == 0) and np.all(g[2] == 0), (g[1], g[2])
            np.testing.assert_allclose(g[0], want, rtol=0, atol=64 * 2.0 ** -53 * max(1.0, np.abs(want).max()))
            grads[backend] = g[0]
        np.testing.assert_allclose(grads["jax"], grads["torch"], rtol=0, atol=16 * 2.0 ** -53)


def test_to_matrix_bound_keeps_entries_a_lost_angle_barely_moves():
    """'XZX' (3, -6.98e16, 3) in float64: the middle angle's rounding (u |b| = 7.7 rad) moves it
    anywhere, but R_22 = cos^2 3 - sin^2 3 cos b only by 2 sin^2 3 = 0.04: the bound there is each
    factor's range, not the entry's (the tolerance lint found the zero matrix passing); impl meets it."""
    from cgconform.properties.accuracy import component_bounds
    from cgconform.spec import get

    angles = [3.0, -6.976723334974914e+16, 3.0]
    ex = {"angles": [Fraction(x) for x in angles], "seq": "XZX"}
    bound = np.array([float(x) for x in component_bounds(get("euler.to_matrix"), ex,
                                                          np.dtype(np.float64))]).reshape(3, 3)
    assert bound[2, 2] < 0.05 and bound[0, 0] > 1, bound
    exact = np.array([[float(x) for x in row] for row in S.to_matrix(**ex)])
    got = I.euler_to_matrix(np.array(angles), "XZX")
    assert np.all(np.abs(got - exact) <= bound), (got - exact, bound)
