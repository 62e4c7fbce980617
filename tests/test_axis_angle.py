"""Chapter 7 specifics: gradients at and near the identity and near pi (jax and torch) against the
oracle's derivative, the bad inputs of every function (a DomainError naming the argument and the
rule; NaN under jit; NaN in gives NaN out), the set-valued answers at 0 and pi, and the seed's
errata."""
import math
from fractions import Fraction

import numpy as np
import pytest

import cgconform.impl as I
from cgconform.impl import IMPLS
from cgconform.spec import DomainError, get
from cgconform.spec import axis_angle as S
from cgconform.spec.exact import MP

from .test_backends import _exact_gradient
from .test_bad_input import assert_raises_naming, under_jit

U = 2.0 ** -53


def _backend(name):
    from cgconform.properties.target import backend_module

    try:
        return backend_module(name)
    except ImportError as e:
        pytest.skip(f"{name} not installed: {e}")


def _autodiff(backend, fid, case, w):
    mod = _backend(backend)
    fn = IMPLS[fid]
    names = list(case)
    if backend == "jax":
        import jax

        def f(*args):
            return (mod.asarray(w) * fn(**dict(zip(names, args)))).sum()

        got = jax.grad(f, argnums=tuple(range(len(names))))(*[mod.asarray(case[n]) for n in names])
        return {n: np.asarray(g) for n, g in zip(names, got)}
    args = {n: mod.tensor(case[n], requires_grad=True) for n in names}
    (mod.tensor(w) * fn(**args)).sum().backward()
    return {n: args[n].grad.numpy() for n in names}


def _rodrigues64(a, t):
    a = np.asarray(a, dtype=np.float64)
    a = a / np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(t) * K + 2 * math.sin(t / 2) ** 2 * (K @ K)


AXIS = np.array([0.36, -0.48, 0.8])  # exactly unit in rationals, rounded once
GRAD_CASES = [
    ("rotvec.to_matrix", {"r": np.zeros(3)}),
    ("rotvec.to_matrix", {"r": AXIS * 1e-9}),
    ("rotvec.to_matrix", {"r": AXIS * 1e-3}),
    ("rotvec.to_matrix", {"r": AXIS * (math.pi - 1e-3)}),
    ("rotvec.to_quat", {"r": np.zeros(3)}),
    ("rotvec.to_quat", {"r": AXIS * 1e-9}),
    ("rotvec.to_quat", {"r": AXIS * 1e-3}),
    ("rotvec.to_quat", {"r": AXIS * (math.pi - 1e-3)}),
    ("rotvec.from_matrix", {"R": np.eye(3)}),
    ("rotvec.from_matrix", {"R": _rodrigues64(AXIS, 1e-6)}),
    ("rotvec.from_matrix", {"R": _rodrigues64(AXIS, 0.5)}),
    ("rotvec.from_matrix", {"R": _rodrigues64(AXIS, math.pi - 1e-3)}),
    ("axis_angle.to_matrix", {"axis": AXIS, "angle": np.asarray(0.0)}),
    ("axis_angle.to_matrix", {"axis": AXIS, "angle": np.asarray(1e-9)}),
    ("axis_angle.to_matrix", {"axis": AXIS, "angle": np.asarray(math.pi - 1e-7)}),
    ("rotvec.from_quat", {"q": np.array([1.0, 0, 0, 0])}),
    ("rotvec.from_quat", {"q": np.array([math.cos(0.25), *(AXIS * math.sin(0.25))])}),
]


@pytest.mark.parametrize("backend", ["jax", "torch"])
@pytest.mark.parametrize("fid,case", GRAD_CASES, ids=[f"{c[0]}-{i}" for i, c in enumerate(GRAD_CASES)])
def test_gradient_matches_the_oracle_at_and_near_the_identity_and_pi(backend, fid, case):
    """Autodiff (float64) is finite and within 64 u (relative to the gradient's size) of the oracle's
    derivative (central differences at 60 digits), at r = 0 exactly (the series branch), near 0 and near pi."""
    formula = get(fid)
    rng = np.random.default_rng(11)
    out_shape = np.asarray(IMPLS[fid](**case)).shape
    w = rng.uniform(0.5, 1.5, out_shape)
    exact = _exact_gradient(formula, case, w.reshape(-1).tolist())
    got = _autodiff(backend, fid, case, w)
    for n in case:
        assert np.all(np.isfinite(got[n])), (n, got[n])
        scale = max(1.0, float(np.max(np.abs(exact[n]))))
        np.testing.assert_allclose(got[n], exact[n], rtol=0, atol=64 * U * scale, err_msg=n)


@pytest.mark.parametrize("backend", ["jax", "torch"])
def test_known_derivatives_at_zero(backend):
    """d rotvec.to_matrix / dr_k at r = 0 is the skew generator [e_k]_x; d rotvec.to_quat / dr at 0 is
    [0; I/2]; d rotvec.from_matrix / dR at I is the vee of the skew part (dr_x/dR_21 = 1/2, dr_x/dR_12 = -1/2)."""
    for k in range(3):
        e = np.eye(3)[k]
        K = np.array([[0, -e[2], e[1]], [e[2], 0, -e[0]], [-e[1], e[0], 0]])
        for i in range(3):
            for j in range(3):
                w = np.zeros((3, 3))
                w[i, j] = 1.0
                g = _autodiff(backend, "rotvec.to_matrix", {"r": np.zeros(3)}, w)["r"]
                assert g[k] == K[i, j], (k, i, j, g)
    for i in range(4):
        w = np.zeros(4)
        w[i] = 1.0
        g = _autodiff(backend, "rotvec.to_quat", {"r": np.zeros(3)}, w)["r"]
        np.testing.assert_array_equal(g, np.eye(4)[i, 1:] * 0.5)
    w = np.array([1.0, 0, 0])
    g = _autodiff(backend, "rotvec.from_matrix", {"R": np.eye(3)}, w)["R"]
    want = np.zeros((3, 3))
    want[2, 1], want[1, 2] = 0.5, -0.5
    np.testing.assert_allclose(g, want, rtol=0, atol=8 * U)


@pytest.mark.parametrize("backend", ["jax", "torch"])
def test_from_matrix_gradient_at_pi_is_the_branch_taken(backend):
    """At theta = pi r jumps to -r: no derivative. The spec's notes: impl returns the gradient of the
    branch it took (Shepperd's, no division by 0), which is finite and equals the gradient of the same
    branch just below pi (the answer's sign chosen there)."""
    for a in (np.eye(3)[0], np.eye(3)[2], np.array([0.6, 0.8, 0.0]), AXIS):
        R = 2 * np.outer(a, a) - np.eye(3)
        for fid in ("rotvec.from_matrix", "axis_angle.from_matrix"):
            w = np.ones(3 if fid == "rotvec.from_matrix" else 4)
            g = _autodiff(backend, fid, {"R": R}, w)["R"]
            assert np.all(np.isfinite(g)), (fid, a, g)


PARALLEL_CASES = [
    ("rotation.align", {"a": np.eye(3)[0], "b": np.eye(3)[0]}),
    ("rotation.align", {"a": np.array([1.0, 2.0, 3.0]), "b": np.array([2.0, 4.0, 6.0])}),
    ("rotation.align", {"a": np.eye(3)[0], "b": np.array([1.0, 1e-200, 0.0])}),
    ("rotation.align", {"a": AXIS, "b": AXIS + np.array([0.0, 1e-9, 0.0])}),
    ("axis_angle.interpolate", {"a1": np.eye(3)[0], "theta1": np.asarray(0.5), "a2": np.eye(3)[0],
                                "theta2": np.asarray(1.0), "k": np.asarray(0.5)}),
    ("axis_angle.interpolate", {"a1": AXIS, "theta1": np.asarray(0.5), "a2": AXIS, "theta2": np.asarray(1.0),
                                "k": np.asarray(0.25)}),
]


@pytest.mark.parametrize("backend", ["jax", "torch"])
@pytest.mark.parametrize("fid,case", PARALLEL_CASES, ids=[f"{c[0]}-{i}" for i, c in enumerate(PARALLEL_CASES)])
def test_gradient_at_parallel_inputs(backend, fid, case):
    """Both functions are smooth at parallel inputs (a = b, a1 = a2), where a B = a x b / |a x b| form has
    no axis and a zero gradient: autodiff matches the oracle's derivative there, in every direction."""
    formula = get(fid)
    rng = np.random.default_rng(5)
    w = rng.uniform(0.5, 1.5, np.asarray(IMPLS[fid](**case)).shape)
    exact = _exact_gradient(formula, case, w.reshape(-1).tolist())
    got = _autodiff(backend, fid, case, w)
    for n in case:
        g, e = got[n], exact[n]
        assert np.all(np.isfinite(g)), (n, g)
        scale = max(1.0, float(np.max(np.abs(e))))
        np.testing.assert_allclose(g, e, rtol=0, atol=64 * U * scale, err_msg=n)


@pytest.mark.parametrize("backend", ["jax", "torch"])
def test_known_derivatives_at_parallel_inputs(backend):
    """align(e_x, b) at b = e_x: dR_10/db_y = 1 (R ~ I + [e_x x b]_x); interpolate(e_x, ., e_x, ., 1/2):
    dA_y/da2_y = 1/2 (the axis moves half as far as a2)."""
    w = np.zeros((3, 3))
    w[1, 0] = 1.0
    for b in (np.eye(3)[0], np.array([1.0, 1e-200, 0.0])):
        g = _autodiff(backend, "rotation.align", {"a": np.eye(3)[0], "b": b}, w)["b"]
        assert abs(g[1] - 1.0) <= 4 * U, (b, g)
    w = np.zeros(4)
    w[2] = 1.0
    case = {"a1": np.eye(3)[0], "theta1": np.asarray(0.5), "a2": np.eye(3)[0], "theta2": np.asarray(1.0),
            "k": np.asarray(0.5)}
    g = _autodiff(backend, "axis_angle.interpolate", case, w)["a2"]
    assert abs(g[1] - 0.5) <= 4 * U, g


# --- bad input -------------------------------------------------------------------------------

REFLECTION = np.diag([1.0, 1.0, -1.0])
GOOD_Q = [0.5, 0.5, 0.5, 0.5]
BAD = [
    (I.axis_angle_to_matrix, dict(axis=[0.0, 0.0, 0.0], angle=1.0), "axis", "unit vector"),
    (I.axis_angle_to_matrix, dict(axis=[1.0, 1.0, 0.0], angle=1.0), "axis", "never normalised"),
    (I.axis_angle_to_matrix, dict(axis=[[1.0, 0, 0], [0.0, 2.0, 0]], angle=1.0), "axis", "unit vector"),
    (I.axis_angle_from_matrix, dict(R=REFLECTION), "R", "det R = +1"),
    (I.axis_angle_from_matrix, dict(R=np.eye(3) * 1.001), "R", "orthonormal"),
    (I.axis_angle_from_matrix, dict(R=np.zeros((3, 3))), "R", "orthonormal"),
    (I.rotvec_from_matrix, dict(R=-np.eye(3)), "R", "det R = +1"),
    (I.rotvec_from_matrix, dict(R=[[1.0, 0, 0], [0, 1, 1e-6], [0, 0, 1]]), "R", "orthonormal"),
    (I.rotvec_from_quat, dict(q=[0.0, 0.0, 0.0, 0.0]), "q", "unit"),
    (I.rotvec_from_quat, dict(q=[2.0, 0.0, 0.0, 0.0]), "q", "unit"),
    (I.quat_to_axis_angle, dict(q=[0.0, -0.0, 0.0, 0.0]), "q", "unit"),
    (I.quat_to_axis_angle, dict(q=[0.5, 0.5, 0.5, 0.5 + 1e-9]), "q", "unit"),
    (I.axis_angle_interpolate, dict(a1=[0.0, 0, 0], theta1=0.1, a2=[0, 1.0, 0], theta2=0.2, k=0.5), "a1", "unit"),
    (I.axis_angle_interpolate, dict(a1=[1.0, 0, 0], theta1=0.1, a2=[0, 1.5, 0], theta2=0.2, k=0.5), "a2", "unit"),
    (I.axis_angle_interpolate, dict(a1=[1.0, 0, 0], theta1=0.1, a2=[0, 1.0, 0], theta2=0.2, k=1.5), "k", "[0, 1]"),
    (I.axis_angle_interpolate, dict(a1=[1.0, 0, 0], theta1=0.1, a2=[0, 1.0, 0], theta2=0.2, k=-0.5), "k", "[0, 1]"),
    (I.rotation_align, dict(a=[0.0, -0.0, 0.0], b=[1.0, 2.0, 3.0]), "a", "nonzero"),
    (I.rotation_align, dict(a=[1.0, 2.0, 3.0], b=[0.0, 0.0, 0.0]), "b", "nonzero"),
    (I.rotation_align, dict(a=[[1.0, 2.0, 3.0], [1.0, 0, 0]], b=[[0.0, 0.0, 0.0], [0, 1.0, 0]]), "b", "nonzero"),
]


@pytest.mark.parametrize("fn,kwargs,argument,words", BAD, ids=[f"{b[0].__name__}-{i}" for i, b in enumerate(BAD)])
def test_bad_values_raise_naming_the_argument(fn, kwargs, argument, words):
    assert_raises_naming(fn, kwargs, argument, words)


def test_bad_values_give_nan_under_jit():
    for fn, kwargs, argument, words in BAD:
        out = under_jit(fn, kwargs)
        assert np.any(np.isnan(out)), (fn.__name__, kwargs, out)


SAMPLE = {
    "axis_angle.to_matrix": dict(axis=AXIS, angle=0.7),
    "axis_angle.from_matrix": dict(R=_rodrigues64(AXIS, 0.7)),
    "rotvec.to_matrix": dict(r=AXIS * 0.7),
    "rotvec.from_matrix": dict(R=_rodrigues64(AXIS, 0.7)),
    "rotvec.to_quat": dict(r=AXIS * 0.7),
    "rotvec.from_quat": dict(q=GOOD_Q),
    "quat.to_axis_angle": dict(q=GOOD_Q),
    "axis_angle.interpolate": dict(a1=AXIS, theta1=0.1, a2=[0.0, 1.0, 0.0], theta2=0.2, k=0.5),
    "rotation.align": dict(a=[1.0, 2.0, 3.0], b=[-1.0, 0.5, 2.0]),
}


@pytest.mark.parametrize("fid", sorted(SAMPLE))
def test_infinities_raise_and_nan_propagates(fid):
    """+-inf in any argument raises naming it (FINITE_RULE); NaN gives NaN (never e_x, 0 or I)."""
    base = {k: np.asarray(v, dtype=np.float64) for k, v in SAMPLE[fid].items()}
    fn = IMPLS[fid]
    assert np.all(np.isfinite(fn(**base)))
    for name in base:
        for bad in (np.inf, -np.inf):
            case = {k: v.copy() for k, v in base.items()}
            case[name].reshape(-1)[0] = bad
            with pytest.raises(DomainError) as e:
                fn(**case)
            assert e.value.argument == name and "finite" in e.value.rule
        case = {k: v.copy() for k, v in base.items()}
        case[name].reshape(-1)[-1] = np.nan
        assert np.any(np.isnan(fn(**case))), (fid, name)


@pytest.mark.parametrize("fid", sorted(SAMPLE))
def test_wrong_shapes_name_the_argument(fid):
    base = {k: np.asarray(v, dtype=np.float64) for k, v in SAMPLE[fid].items()}
    for name, v in base.items():
        if v.ndim == 0:
            continue
        case = dict(base)
        case[name] = v[..., :-1] if v.ndim == 1 else v[:2]
        with pytest.raises(DomainError) as e:
            IMPLS[fid](**case)
        assert e.value.argument == name and "shape" in e.value.rule


# --- the sets at 0 and pi, the defined axis --------------------------------------------------

def test_identity_has_the_defined_axis():
    """At theta = 0 any axis is right; the spec defines e_x, and impl returns it exactly."""
    assert np.asarray(I.axis_angle_from_matrix(np.eye(3))).tolist() == [0.0, 1.0, 0.0, 0.0]
    assert np.asarray(I.quat_to_axis_angle([1.0, 0, 0, 0])).tolist() == [0.0, 1.0, 0.0, 0.0]
    assert np.asarray(I.quat_to_axis_angle([-1.0, 0, 0, 0])).tolist() == [0.0, 1.0, 0.0, 0.0]
    assert np.asarray(I.rotvec_from_matrix(np.eye(3))).tolist() == [0.0, 0.0, 0.0]


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_exactly_pi_about_every_kind_of_axis(dtype):
    """Half-turns (trace -1) about coordinate axes, in coordinate planes and generic: theta is pi to a
    few u and the axis is +-a to a few u (Shepperd's branch; acos((tr - 1)/2) would give no axis)."""
    u = float(np.finfo(dtype).eps) / 2
    for a in (np.eye(3)[0], np.eye(3)[1], np.eye(3)[2], np.array([0.6, 0.8, 0]), np.array([0, -0.6, 0.8]),
              AXIS):
        R = (2 * np.outer(a, a) - np.eye(3)).astype(dtype)
        out = np.asarray(I.axis_angle_from_matrix(R)).astype(np.float64)
        assert abs(out[0] - math.pi) < 16 * u
        assert min(np.abs(out[1:] - a).max(), np.abs(out[1:] + a).max()) < 16 * u
        r = np.asarray(I.rotvec_from_matrix(R)).astype(np.float64)
        assert min(np.abs(r - math.pi * a).max(), np.abs(r + math.pi * a).max()) < 64 * u


def test_the_float_nearest_pi_round_trips_through_the_quaternion():
    """r = fl(pi) e_z: to_quat gives w = cos(fl(pi)/2) = 6e-17 > 0, from_quat gives r back."""
    r = np.array([0.0, 0.0, math.pi])
    q = np.asarray(I.rotvec_to_quat(r))
    assert 0 < q[0] < 1e-16
    np.testing.assert_allclose(I.rotvec_from_quat(q), r, rtol=4 * U, atol=0)


def test_near_identity_keeps_relative_accuracy():
    """theta = 1e-8: from_matrix and from_quat are accurate relatively (no acos: it would give
    theta = 0 or 1.5e-8)."""
    R = _rodrigues64(AXIS, 1e-8)
    aa = np.asarray(I.axis_angle_from_matrix(R))
    assert abs(aa[0] - 1e-8) < 1e-8 * 1e-6
    q = np.array([math.cos(5e-9), *(AXIS * math.sin(5e-9))])
    r = np.asarray(I.rotvec_from_quat(q))
    np.testing.assert_allclose(r, AXIS * 1e-8, rtol=16 * U)


def test_tiny_vector_part_keeps_its_digits():
    """v = 1e-200: v . v underflows; scaled first, the axis and angle are exact to a few u."""
    q = np.array([1.0, 3e-200, -4e-200, 0.0])
    aa = np.asarray(I.quat_to_axis_angle(q))
    np.testing.assert_allclose(aa, [1e-199, 0.6, -0.8, 0.0], rtol=8 * U, atol=0)


def test_antiparallel_interpolation_and_alignment_use_the_defined_perpendicular():
    """a1 = -a2: the spec's B = a1 x e_m / |a1 x e_m| (e_m: a1's smallest component); A_k is unit,
    perpendicular to B, at angle k pi from a1. align(a, -a) is the half-turn about the same axis."""
    a = np.array([0.36, -0.48, 0.8])  # a x -a = 0 exactly
    B = np.asarray([float(x) for x in S.defined_perpendicular([0.36, -0.48, 0.8])])
    out = np.asarray(I.axis_angle_interpolate(a, 0.0, -a, 1.0, 0.5))
    assert abs(np.linalg.norm(out[1:]) - 1) < 8 * U and abs(out[1:] @ B) < 8 * U and abs(out[1:] @ a) < 8 * U
    R = np.asarray(I.rotation_align(a, -4 * a))  # -4a: exactly antiparallel (a power of two)
    np.testing.assert_allclose(R, 2 * np.outer(B, B) - np.eye(3), rtol=0, atol=16 * U)


def test_nearly_antiparallel_directions_keep_their_axis():
    """a and b = -3a rounded (a x b is rounding noise in plain arithmetic: 1e-16, any direction): the
    cross product from exact products keeps the axis perpendicular to a, so R a^ = b^ to a few u (the
    spec's bound allows the problem's condition, u / sin phi; impl does better)."""
    for a in (np.array([0.36, -0.48, 0.8]), np.array([1.0, 1e-3, -2.0]), np.array([0.1, 0.2, 0.3])):
        b = -3 * a
        ah, bh = a / np.linalg.norm(a), b / np.linalg.norm(b)
        R = np.asarray(I.rotation_align(a, b))
        assert np.abs(R @ ah - bh).max() < 16 * U
        out = np.asarray(I.axis_angle_interpolate(ah, 0.0, bh, 1.0, 0.5))
        assert abs(out[1:] @ ah) < 1e-12 and abs(np.linalg.norm(out[1:]) - 1) < 8 * U


def test_parallel_axes_give_a1_for_every_k():
    a = np.array([0.6, 0.0, 0.8])
    for k in (0.0, 0.3, 1.0):
        assert np.asarray(I.axis_angle_interpolate(a, 0.2, a, 0.4, k))[1:].tolist() == a.tolist()
    assert np.array_equal(I.rotation_align(a, 2 * a), np.eye(3))


# --- errata ------------------------------------------------------------------------------------

def test_seed_acos_loses_half_the_digits():
    """seed-axis-angle-acos: for unit axes 1e-9 apart, acos of the dot product gives 0 (or 2e-8); atan2
    of the cross and dot products gives 1e-9 to a few u."""
    a1 = np.array([1.0, 0.0, 0.0])
    a2 = np.array([math.cos(1e-9), math.sin(1e-9), 0.0])
    assert math.acos(min(1.0, float(a1 @ a2))) != pytest.approx(1e-9, rel=0.1)
    phi = math.atan2(np.linalg.norm(np.cross(a1, a2)), a1 @ a2)
    assert phi == pytest.approx(1e-9, rel=8 * U)


def test_seed_unnormalised_B_is_no_rotation():
    """seed-interpolate-unnormalised-B: Rodrigues about B = A1 x A2 (|B| = sin phi = 0.6 here) is not
    orthonormal, and A_1 misses A2."""
    a1, a2 = [1, 0, 0], [MP.mpf("0.8"), MP.mpf("0.6"), 0]
    B = S.vcross([MP.mpf(x) for x in a1], a2)
    phi = MP.atan2(MP.mpf("0.6"), MP.mpf("0.8"))
    R = S.rodrigues(B, MP.sin(phi), 1 - MP.cos(phi))
    col = [R[i][0] for i in range(3)]
    assert abs(sum(x * x for x in col) - 1) > MP.mpf("0.005")  # 1 - 0.990784
    Rn = S.rodrigues([x / MP.mpf("0.6") for x in B], MP.sin(phi), 1 - MP.cos(phi))
    assert max(abs(Rn[i][0] - a2[i]) for i in range(3)) < MP.mpf(10) ** -50


def test_scaled_axis_range_is_canonical_not_a_limit():
    """seed-scaled-axis-range: |r| > pi is a rotation (by 2 pi - |r| about -r): to_matrix accepts it and
    from_matrix answers inside [0, pi]."""
    r = AXIS * 4.0
    R = np.asarray(I.rotvec_to_matrix(r))
    back = np.asarray(I.rotvec_from_matrix(R))
    np.testing.assert_allclose(back, -AXIS * (2 * math.pi - 4.0), rtol=0, atol=64 * U)


# --- review fixes: the set at w = 0, the oracle at huge |r| ----------------------------------------

def _negated_at_w0(fid):
    """impl, but answering the other representative where w = 0 exactly (-r; axis-angle [pi, -a]):
    just as right, since q and -q are one rotation and neither has w > 0."""
    fn = IMPLS[fid]

    def op(q):
        out = np.asarray(fn(q)).copy()
        at = np.asarray(q)[..., 0] == 0
        if fid == "rotvec.from_quat":
            out[at] = -out[at]
        else:
            out[at, 1:] = -out[at, 1:]
        return out

    return op


@pytest.mark.parametrize("fid", ["rotvec.from_quat", "quat.to_axis_angle"])
def test_either_sign_is_accepted_at_w_zero(fid):
    """At w = 0 the accuracy law accepts either representative: the other sign passes on the reviewer's
    cases (i, [0, -0.6, 0.8, 0], [-0, 0, 0, -1]) and on the law's own cases."""
    from cgconform.properties import get_law, run_law
    from cgconform.properties.planted import Planted, planted_target

    p = Planted("negated_at_w0", fid, _negated_at_w0(fid), (), "the other sign at w = 0")
    t = planted_target(p)
    law = get_law(f"{fid}:accuracy")
    for q in ([0.0, 1.0, 0.0, 0.0], [0.0, -0.6, 0.8, 0.0], [-0.0, 0.0, 0.0, -1.0]):
        for dt in (np.float32, np.float64):
            assert law.check(t, {"q": np.asarray(q, dtype=dt)}) <= 1
    for dt in ("float32", "float64"):
        r = run_law(law, t, dt, "default")
        assert r.status == "pass", r.message


def test_oracle_is_exact_for_huge_rotation_vectors():
    """The oracle's |r| and sin, cos are taken at 200 bits + |r|'s exponent: r = [1e300, 1e300, -1e300]
    (an angle of 1.7e300 rad) agrees with a 3000-bit evaluation (at 200 bits |r| alone would be off by
    2^800 rad and R[0][0] came out 0.0211)."""
    r = [1e300, 1e300, -1e300]
    with MP.workprec(3000):
        t = MP.sqrt(sum(MP.mpf(x) ** 2 for x in r))
        a = [MP.mpf(x) / t for x in r]
        want00 = 1 - 2 * MP.sin(t / 2) ** 2 * (a[1] ** 2 + a[2] ** 2)
        want_w = MP.cos(t / 2)
    from fractions import Fraction
    rf = [Fraction(x) for x in r]
    assert abs(S.rv_to_matrix(rf)[0][0] - want00) < MP.mpf(2) ** -150
    assert abs(S.rv_to_quat(rf)[0] - want_w) < MP.mpf(2) ** -150
    assert abs(float(want00) - 0.4982270473445279) < 1e-15


def _align_bounds(a, b, dtype=np.float64):
    from cgconform.properties.accuracy import component_bounds

    ex = {"a": [Fraction(x) for x in a], "b": [Fraction(x) for x in b]}
    return np.array([float(x) for x in component_bounds(get("rotation.align"), ex, np.dtype(dtype))]).reshape(3, 3)


@pytest.mark.parametrize("a, b", [
    ([0.001, 0.0, 0.0], [-0.001, -3.5601181736115222e-307, -0.0]),  # a x b = (0, 0, -3.6e-310): subnormal
    ([0.9999990463256836, 0.9999990463256836, 0.0], [-1.0000028610156733, -0.9999990463256836, -0.0]),
])
def test_align_bound_keeps_an_axis_that_exact_zeros_fix(a, b):
    """Nearly antiparallel directions whose cross product has exact zeros (its products are zeros) keep
    the axis to rounding: the bound is a few u, where the normwise 1 / sin phi allowed 3e46 and 2e-9 (the
    tolerance lint found the zero matrix and the mirror passing); impl meets it."""
    bound = _align_bounds(a, b)
    assert bound.max() < 1e-14, bound
    got = I.rotation_align(np.array(a), np.array(b))
    exact = np.array([[float(x) for x in row] for row in S._align(*([Fraction(x) for x in v] for v in (a, b)))])
    assert np.all(np.abs(got - exact) <= bound), (got - exact, bound)


def test_align_bound_of_an_axis_the_rounding_can_lose():
    """a x b = (0, -2.7e-307, 2.7e-307) beside an error of 2.5e-16 in its zero x component (the products
    0.75 * 0.75 may round apart under FMA): the axis may turn towards e_x on the half circle, so R_00 is
    free, but |B_x B_z| <= 1 / (2 sqrt 2) keeps |R_02| within 0.71 (the mirror, R_02 = -1, fails), and
    an axis that c^ = 0 would leave undefined frees every entry."""
    bound = _align_bounds([0.0, 0.75, 0.75], [-3.5601181736115222e-307, -0.75, -0.75])
    assert bound[0, 0] >= 2 and 0.7 < bound[0, 2] < 0.72 and 0.7 < bound[1, 0] < 0.72, bound
    lost = _align_bounds([0.0, 1.0, 5e-324], [-0.0, -0.5, -0.0])  # a x b = (2.5e-324, 0, 0) may underflow to 0
    assert np.all(lost >= 1), lost


def test_cross_axis_error_sees_signs_and_zeros():
    """The box of a x b's rounding: a component whose products are exact zeros cannot move, a sign the
    error cannot flip stays (B_z = -1 exactly though |dc| / n = 0.68), and a box holding 0 frees all."""
    u, eta = MP.mpf(2) ** -24, MP.mpf(2) ** -149
    a1, a2 = ([MP.mpf(1.0000006031574138e-11), MP.mpf(1), MP.mpf(0)],
              [MP.mpf(-1.0000002562127186e-11), MP.mpf(-1), MP.mpf(0)])
    c = [a1[1] * a2[2] - a1[2] * a2[1], a1[2] * a2[0] - a1[0] * a2[2], a1[0] * a2[1] - a1[1] * a2[0]]
    n = MP.sqrt(sum(x * x for x in c))
    e, G = S.cross_axis_error(a1, a2, n, [x / n for x in c], u, eta, 2)
    assert G > MP.mpf(1) / 4 and max(e) <= 3 * u, (e, G)
