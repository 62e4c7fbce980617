"""Chapter 8 specifics: the seed's transposed quaternion matrix, the bad inputs of the quaternion
functions (each a DomainError naming the argument and the rule; NaN under jit; infinite inputs are
in tests/test_transforms.py), the special rotations, and from_matrix's branch choice at every 180-degree turn."""
from fractions import Fraction

import numpy as np
import pytest

import cgconform.impl as I
from cgconform.spec import DomainError
from cgconform.spec import quaternions as S
from cgconform.spec import transforms as T
from cgconform.spec.exact import MP


def test_seed_matrix_is_the_transpose():
    """seed-quat-matrix-transposed: for q = [cos(t/2), 0, 0, sin(t/2)] the seed's matrix has sin t at
    (0, 1), the seed's own R_z(t) has -sin t; the spec's matrix is R_z(t), and q [0, e_x] q^-1 is its
    first column."""
    t = Fraction(1, 3)
    q = S.from_axis_angle([0, 0, 1], t)
    R = S.to_matrix(q)
    Rz = T.rotation3("z", t)
    assert all(abs(R[i][j] - Rz[i][j]) < MP.mpf(10) ** -50 for i in range(3) for j in range(3))
    w, x, y, z = q
    seed_01 = 2 * x * y + 2 * w * z  # the seed's entry (1, 2)
    assert abs(seed_01 - MP.sin(MP.mpf(1) / 3)) < MP.mpf(10) ** -50  # = +sin t: R_z(-t)
    v = S.qmul(S.qmul(q, [0, 1, 0, 0]), S._inverse(q))
    assert all(abs(a - b) < MP.mpf(10) ** -50 for a, b in zip(v[1:], [Rz[0][0], Rz[1][0], Rz[2][0]]))


REFLECTION = np.diag([1.0, 1.0, -1.0])
BAD = [
    (I.quat_inverse, dict(q=[0.0, -0.0, 0.0, 0.0]), "q", "nonzero"),
    (I.quat_inverse, dict(q=[[1.0, 2.0, 3.0, 4.0], [0.0, 0.0, 0.0, 0.0]]), "q", "nonzero"),
    (I.quat_from_axis_angle, dict(axis=[0.0, 0.0, 0.0], angle=1.0), "axis", "unit vector"),
    (I.quat_from_axis_angle, dict(axis=[1.0, 1.0, 0.0], angle=1.0), "axis", "never normalised"),
    (I.quat_rotate, dict(q=[2.0, 0.0, 0.0, 0.0], v=[1.0, 2.0, 3.0]), "q", "unit"),
    (I.quat_rotate, dict(q=[0.0, 0.0, 0.0, 0.0], v=[1.0, 2.0, 3.0]), "q", "unit"),
    (I.quat_to_matrix, dict(q=[0.5, 0.5, 0.5, 0.5 + 1e-9]), "q", "unit"),
    (I.quat_from_matrix, dict(R=REFLECTION), "R", "det R = +1"),
    (I.quat_from_matrix, dict(R=-np.eye(3)), "R", "det R = +1"),
    (I.quat_from_matrix, dict(R=np.eye(3) * 1.001), "R", "orthonormal"),
    (I.quat_from_matrix, dict(R=np.zeros((3, 3))), "R", "orthonormal"),
]


@pytest.mark.parametrize("fn,kwargs,argument,words", BAD, ids=[f"{b[0].__name__}-{i}" for i, b in enumerate(BAD)])
def test_bad_values_raise_naming_the_argument(fn, kwargs, argument, words):
    with pytest.raises(DomainError) as e:
        fn(**{k: np.asarray(v, dtype=np.float64) for k, v in kwargs.items()})
    assert e.value.argument == argument and words in e.value.rule, e.value
    assert argument in str(e.value)


def test_bad_values_give_nan_under_jit():
    pytest.importorskip("jax")
    from cgconform.properties.target import backend_module

    jnp = backend_module("jax")  # float64 enabled
    import jax

    for fn, kwargs, argument, words in BAD:
        names = list(kwargs)
        args = [jnp.asarray(np.asarray(kwargs[n], dtype=np.float64)) for n in names]
        out = np.asarray(jax.jit(lambda *a: fn(**dict(zip(names, a))))(*args))
        assert np.any(np.isnan(out)), (fn.__name__, out)
        if np.ndim(kwargs[names[0]]) == 1 or fn is I.quat_from_matrix:
            assert np.all(np.isnan(out)), (fn.__name__, out)


@pytest.mark.parametrize("axis", range(3))
def test_half_turns_from_matrix_at_every_trace_near_minus_one(axis):
    """Every 180-degree turn (w = 0: trace -1), about axes on, near and off the coordinate axes and
    planes, gives the unit axis back (up to sign) to a few ulps: Shepperd's branch has m >= 1."""
    rng = np.random.default_rng(axis)
    for a in [np.eye(3)[axis], np.eye(3)[axis] + 1e-9 * rng.normal(size=3), np.ones(3) - np.eye(3)[axis],
              rng.normal(size=3)]:
        a = a / np.linalg.norm(a)
        R = 2 * np.outer(a, a) - np.eye(3)  # the half-turn about a
        q = np.asarray(I.quat_from_matrix(R))
        assert abs(q[0]) < 1e-15
        assert min(np.abs(q[1:] - a).max(), np.abs(q[1:] + a).max()) < 8 * 2.0 ** -53


@pytest.mark.parametrize("backend", ["jax", "torch"])
def test_from_matrix_gradient_is_finite_at_half_turns_and_identity(backend):
    """The gradient of from_matrix at the identity and at a half-turn (w = 0) is finite: the
    unselected branches never see sqrt of a negative or a division by 0."""
    from cgconform.properties.target import backend_module

    mod = backend_module(backend)
    for R in (np.eye(3), np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, -1.0, 1.0])):
        if backend == "jax":
            import jax

            g = np.asarray(jax.grad(lambda M: I.quat_from_matrix(M).sum())(mod.asarray(R)))
        else:
            x = mod.tensor(R, requires_grad=True)
            I.quat_from_matrix(x).sum().backward()
            g = x.grad.numpy()
        assert np.all(np.isfinite(g)), (R, g)


def test_q_and_minus_q_give_the_same_matrix_bit_for_bit():
    rng = np.random.default_rng(4)
    q = rng.normal(size=(50, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    assert np.array_equal(I.quat_to_matrix(q), I.quat_to_matrix(-q))
