"""Chapter 9 specifics: slerp's gradients (jax, torch) against float64 central differences of the
oracle, at generic, nearly equal, exactly equal, negated and nearly antipodal endpoints (where a
naive formula gives NaN) and at the sign-flip edge; the bad inputs of every chapter-9 function
(each a DomainError naming the argument and the rule; NaN under jit); the tie rule, exact endpoints,
and the seed's matrix read literally."""
from fractions import Fraction

import numpy as np
import pytest

import cgconform.impl as I
from cgconform.spec import DomainError, get
from cgconform.spec import interpolation as S
from cgconform.spec.exact import fractions_of, to_mp

from .test_backends import _exact_gradient
from .test_bad_input import assert_raises_naming, under_jit


def _unit(q):
    q = np.asarray(q, dtype=np.float64)
    return q / np.linalg.norm(q)


Q = _unit([0.3, -0.5, 0.7, 0.4])
R = _unit([0.1, 0.2, -0.9, 0.3])


def _near(q, eps):
    return _unit(q + eps * _unit([1.0, -2.0, 0.5, 3.0]))


# (q1, q2, u): generic, nearly equal (1e-8 and 1e-12), exactly equal, negated, nearly antipodal,
# q1 . q2 < 0, and u at 0 and 1
GRAD_CASES = [
    (Q, R, 0.3), (Q, _near(Q, 1e-8), 0.4), (Q, _near(Q, 1e-12), 0.7), (Q, Q.copy(), 0.25), (Q, -Q, 0.6),
    (Q, -_near(Q, 1e-8), 0.5), (Q, -R, 0.8), (Q, R, 0.0), (Q, R, 1.0),
]


def _grad(backend, q1, q2, u, w):
    from cgconform.properties.target import backend_module

    mod = backend_module(backend)
    if backend == "jax":
        import jax

        f = lambda a, b, t: (mod.asarray(w) * I.slerp(a, b, t)).sum()  # noqa: E731
        g = jax.grad(f, argnums=(0, 1, 2))(mod.asarray(q1), mod.asarray(q2), mod.asarray(u))
        return [np.asarray(x) for x in g]
    torch = mod
    args = [torch.tensor(np.asarray(x, dtype=np.float64), requires_grad=True) for x in (q1, q2, u)]
    (torch.tensor(w) * I.slerp(*args)).sum().backward()
    return [a.grad.numpy() for a in args]


@pytest.mark.parametrize("backend", ["jax", "torch"])
@pytest.mark.parametrize("i", range(len(GRAD_CASES)))
def test_slerp_gradient_matches_central_differences(backend, i):
    """d/d(q1, q2, u) of sum(w * slerp) is finite and within 64 u (relative to max(1, |grad|)) of the
    oracle's float64 central differences (rational step 1e-25 at 200 bits), also where theta = 0."""
    pytest.importorskip(backend)
    q1, q2, u = GRAD_CASES[i]
    case = {"q1": q1, "q2": q2, "u": np.asarray(u)}
    w = np.array([0.7, -1.3, 0.4, 1.1])
    exact = _exact_gradient(get("quat.slerp"), case, w.tolist())
    got = _grad(backend, q1, q2, np.asarray(u, dtype=np.float64), w)
    for name, g in zip(("q1", "q2", "u"), got):
        assert np.all(np.isfinite(g)), (name, g)
        scale = max(1.0, float(np.max(np.abs(exact[name]))))
        np.testing.assert_allclose(g, exact[name], rtol=0, atol=64 * 2.0 ** -53 * scale, err_msg=name)


@pytest.mark.parametrize("backend", ["jax", "torch"])
def test_slerp_gradient_at_the_sign_flip_edge_is_the_branch_taken(backend):
    """At q1 . q2 = 0 exactly the derivative does not exist (the arc jumps); impl returns the derivative
    of the branch it takes (q2 kept), which is finite."""
    pytest.importorskip(backend)
    q1 = np.array([1.0, 0.0, 0.0, 0.0])
    q2 = np.array([0.0, 0.6, 0.0, 0.8])
    w = np.array([0.7, -1.3, 0.4, 1.1])
    got = _grad(backend, q1, q2, np.asarray(0.3), w)
    case = {"q1": q1, "q2": q2, "u": np.asarray(0.3)}
    # the branch kept: the no-flip formula's derivative, by central differences on its exact form
    h = Fraction(1, 10 ** 25)
    for k, name in enumerate(("q1", "q2")):
        for j in range(4):
            vals = []
            for sg in (1, -1):
                ex = {n: fractions_of(v) for n, v in case.items()}
                ex[name][j] += sg * h
                out = S.slerp_exact(ex["q1"], ex["q2"], ex["u"], shortest=False)
                vals.append(sum(to_mp(float(a)) * b for a, b in zip(w, out)))
            want = float((vals[0] - vals[1]) / (2 * to_mp(h)))
            assert np.isfinite(got[k][j]) and abs(got[k][j] - want) < 1e-12, (name, j, got[k][j], want)


# --- bad input -------------------------------------------------------------------------------------------

G = [0.5, 0.5, 0.5, 0.5]
P4 = [[0.0, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0]]
BAD = [
    (I.slerp, dict(q1=[0.0, 0, 0, 0], q2=G, u=0.5), "q1", "unit"),
    (I.slerp, dict(q1=G, q2=[2.0, 0, 0, 0], u=0.5), "q2", "unit"),
    (I.slerp, dict(q1=G, q2=[[1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.5 + 1e-9]], u=0.5), "q2", "never normalised"),
    (I.slerp, dict(q1=G, q2=G, u=1.5), "u", "[0, 1]"),
    (I.slerp, dict(q1=G, q2=G, u=-1e-300), "u", "[0, 1]"),
    (I.slerp, dict(q1=[1.0, 0, 0, np.inf], q2=G, u=0.5), "q1", "unit"),
    (I.slerp, dict(q1=G, q2=G, u=np.inf), "u", "[0, 1]"),
    (I.bezier_cubic, dict(points=P4, u=2.0), "u", "[0, 1]"),
    (I.bezier_cubic, dict(points=[[0.0, 0, np.inf], [1, 2, 0], [3, 2, 0], [4, 0, 0]], u=0.5), "points", "finite"),
    (I.bezier_de_casteljau, dict(points=P4, u=-0.5), "u", "[0, 1]"),
    (I.bezier_de_casteljau, dict(points=[[0.0, 0, -np.inf], [1, 2, 0], [3, 2, 0], [4, 0, 0]], u=0.5), "points",
     "finite"),
    (I.bezier_derivative, dict(points=P4, u=1.0 + 2.0 ** -52), "u", "[0, 1]"),
    (I.bisect, dict(p=[0.0, 0, 0, 0], q=G), "p", "unit"),
    (I.bisect, dict(p=G, q=[0.0, 0, 0, 1.5]), "q", "unit"),
    (I.bisect, dict(p=G, q=[-0.5, -0.5, -0.5, -0.5]), "q", "must not be -p"),
    (I.double, dict(p=[1.0, 1.0, 0, 0], q=G), "p", "unit"),
    (I.double, dict(p=G, q=[0.0, 0, 0, 0]), "q", "unit"),
    (I.bezier_controls, dict(q_prev=[0.0, 0, 0, 0], q=G, q_next=G), "q_prev", "unit"),
    (I.bezier_controls, dict(q_prev=G, q=[3.0, 0, 0, 0], q_next=G), "q", "unit"),
    (I.bezier_controls, dict(q_prev=G, q=G, q_next=[0.0, 0.5, 0, 0]), "q_next", "unit"),
    (I.bezier_controls, dict(q_prev=G, q=G, q_next=[-0.5, -0.5, -0.5, -0.5]), "q_next", "Double"),
    (I.sph_bezier, dict(q0=G, a=[0.0, 0, 0, 0], b=G, q1=G, u=0.5), "a", "unit"),
    (I.sph_bezier, dict(q0=G, a=G, b=[1.0, 1, 0, 0], q1=G, u=0.5), "b", "unit"),
    (I.sph_bezier, dict(q0=G, a=G, b=G, q1=[0.0, 0, 2, 0], u=0.5), "q1", "unit"),
    (I.sph_bezier, dict(q0=[0.5, 0, 0, 0], a=G, b=G, q1=G, u=0.5), "q0", "unit"),
    (I.sph_bezier, dict(q0=G, a=G, b=G, q1=G, u=7.0), "u", "[0, 1]"),
]


@pytest.mark.parametrize("fn,kwargs,argument,words", BAD, ids=[f"{b[0].__name__}-{i}" for i, b in enumerate(BAD)])
def test_bad_values_raise_naming_the_argument(fn, kwargs, argument, words):
    assert_raises_naming(fn, kwargs, argument, words)


def test_bad_values_give_nan_under_jit():
    for fn, kwargs, argument, words in BAD:
        out = under_jit(fn, kwargs)
        assert np.any(np.isnan(out)), (fn.__name__, kwargs, out)


SHAPES = [
    (I.slerp, dict(q1=[1.0, 0, 0], q2=G, u=0.5), "q1"),
    (I.slerp, dict(q1=G, q2=G, u=[[0.5]]), None),  # u batched: fine
    (I.bezier_cubic, dict(points=[[0.0, 0, 0], [1, 2, 0], [3, 2, 0]], u=0.5), "points"),
    (I.bezier_derivative, dict(points=[[0.0, 0], [1, 2], [3, 2], [4, 0]], u=0.5), "points"),
    (I.bisect, dict(p=G, q=[1.0]), "q"),
    (I.sph_bezier, dict(q0=G, a=G, b=G, q1=[[1.0, 0, 0, 0, 0]], u=0.5), "q1"),
]


@pytest.mark.parametrize("fn,kwargs,argument", SHAPES, ids=[f"{s[0].__name__}-{i}" for i, s in enumerate(SHAPES)])
def test_wrong_shapes_name_the_argument(fn, kwargs, argument):
    args = {k: np.asarray(v, dtype=np.float64) for k, v in kwargs.items()}
    if argument is None:
        assert np.asarray(fn(**args)).shape == (1, 1, 4)
        return
    with pytest.raises(DomainError) as e:
        fn(**args)
    assert e.value.argument == argument and "shape" in e.value.rule


@pytest.mark.parametrize("fn,kwargs", [
    (I.slerp, dict(q1=[np.nan, 0, 0, 0], q2=G, u=0.5)), (I.slerp, dict(q1=G, q2=G, u=np.nan)),
    (I.bezier_cubic, dict(points=[[np.nan, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0]], u=0.5)),
    (I.bezier_de_casteljau, dict(points=P4, u=np.nan)), (I.bezier_derivative, dict(points=P4, u=np.nan)),
    (I.bisect, dict(p=[np.nan, 0.5, 0.5, 0.5], q=G)), (I.double, dict(p=G, q=[0.5, np.nan, 0.5, 0.5])),
    (I.bezier_controls, dict(q_prev=G, q=G, q_next=[np.nan, 0, 0, 0])),
    (I.sph_bezier, dict(q0=G, a=G, b=G, q1=G, u=np.nan)),
])
def test_nan_propagates(fn, kwargs):
    out = np.asarray(fn(**{k: np.asarray(v, dtype=np.float64) for k, v in kwargs.items()}))
    assert np.any(np.isnan(out))


# --- behaviour the spec promises -------------------------------------------------------------------------

def test_tie_at_dot_zero_keeps_q2():
    """q1 . q2 = 0 (either zero): q2 is kept, so the answer depends on q2's sign there."""
    e1, e2 = np.array([1.0, 0, 0, 0]), np.array([0.0, 1.0, 0, 0])
    r = np.sqrt(0.5)
    np.testing.assert_allclose(I.slerp(e1, e2, 0.5), [r, r, 0, 0], rtol=0, atol=2e-16)
    np.testing.assert_allclose(I.slerp(e1, -e2, 0.5), [r, -r, 0, 0], rtol=0, atol=2e-16)


def test_endpoints_exact_and_negative_dot_flips():
    rng = np.random.default_rng(2)
    q1 = rng.normal(size=(64, 4))
    q1 /= np.linalg.norm(q1, axis=-1, keepdims=True)
    q2 = rng.normal(size=(64, 4))
    q2 /= np.linalg.norm(q2, axis=-1, keepdims=True)
    assert np.array_equal(I.slerp(q1, q2, 0.0), q1)
    flipped = np.where((np.sum(q1 * q2, axis=-1) < 0)[:, None], -q2, q2)
    assert np.array_equal(I.slerp(q1, q2, 1.0), flipped)


def test_seed_matrix_misses_the_end_point():
    """seed-bezier-matrix-row3: with the seed's third row P(1) = 3 p2 + p3, P'(0) = -3p0 + 3p1 + 3p2."""
    P = [[Fraction(v) for v in row] for row in P4]
    assert S.matrix_form(P, 1) == P[3]
    assert S.matrix_form(P, 1, S.SEED_BEZIER_M) == [3 * a + b for a, b in zip(P[2], P[3])]


def test_seed_de_casteljau_is_the_point_at_one_third():
    """seed-de-casteljau-one-third: slerp at 1/3 everywhere is the curve's point at u = 1/3 only."""
    q0, a, b, q1 = (_unit(v) for v in ([1, 0, 0, 0], [1, 0.3, 0, 0], [1, 0.3, 0.4, 0], [0.6, 0.3, 0.4, 0.2]))
    third = np.asarray(I.sph_bezier(q0, a, b, q1, 1 / 3))
    for u in (0.0, 0.5, 1.0):
        assert np.max(np.abs(np.asarray(I.sph_bezier(q0, a, b, q1, u)) - third)) > 1e-3


def test_seed_colinearity_gives_g1_not_c1():
    """seed-colinear-c1: p2, p3 = q0, q1 collinear with |q1 - q0| = 2 |p3 - p2| gives parallel end
    derivatives of different lengths; with p3 the midpoint they are equal."""
    p = np.array([[0.0, 0, 0], [1, 1, 0], [2, 1, 0], [3, 1, 0]])
    far = np.array([[3.0, 1, 0], [5, 1, 0], [6, 0, 0], [7, 0, 0]])
    mid = np.array([[3.0, 1, 0], [4, 1, 0], [6, 0, 0], [7, 0, 0]])
    left = np.asarray(I.bezier_derivative(p, 1.0))
    assert np.array_equal(np.cross(left, np.asarray(I.bezier_derivative(far, 0.0))), np.zeros(3))
    assert not np.array_equal(left, np.asarray(I.bezier_derivative(far, 0.0)))
    assert np.array_equal(left, np.asarray(I.bezier_derivative(mid, 0.0)))


def _speed(q0, a, b, q1, u):
    """|p'(u)| of the exact spherical curve (central difference, step 2^-60 at mpmath's precision)."""
    from cgconform.spec.exact import MP

    h = MP.mpf(2) ** -60
    pa, pb = S.sph_bezier(q0, a, b, q1, MP.mpf(u) + h), S.sph_bezier(q0, a, b, q1, MP.mpf(u) - h)
    return float(MP.sqrt(sum(((x - y) / (2 * h)) ** 2 for x, y in zip(pa, pb))))


def test_full_length_controls_stop_at_the_midpoint():
    """seed-controls-one-third: keys equally spaced on a great circle (4D angle 0.4); at full length the
    segment's controls are (q_n, q_{n+1}, q_n, q_{n+1}) and the angular speed is 1.2, 0.3, 0 at u = 0,
    1/4, 1/2; with the 1/3 step it is 0.4 throughout (slerp)."""
    from cgconform.spec.exact import MP

    t = MP.mpf("0.4")
    k = [[MP.cos(j * t), MP.sin(j * t) * MP.mpf("0.6"), 0, MP.sin(j * t) * MP.mpf("0.8")] for j in range(4)]
    full_a, full_b = S._controls_full(k[0], k[1], k[2])[0], S._controls_full(k[1], k[2], k[3])[1]
    assert max(abs(x - y) for x, y in zip(full_a, k[2])) < 1e-40
    assert max(abs(x - y) for x, y in zip(full_b, k[1])) < 1e-40
    for u, want in ((0.0, 1.2), (0.25, 0.3), (0.5, 0.0), (0.75, 0.3), (1.0, 1.2)):
        assert abs(_speed(k[1], full_a, full_b, k[2], u) - want) < 1e-12, u
    a, b = S.controls(k[0], k[1], k[2])[0], S.controls(k[1], k[2], k[3])[1]
    for u in (0.0, 0.25, 0.5, 0.75, 1.0):
        assert abs(_speed(k[1], a, b, k[2], u) - 0.4) < 1e-12, u


def _monomial_cubic(points, u):
    """The seed's matrix form as written (the right matrix): coefficients M p, then Horner."""
    p0, p1, p2, p3 = points
    c3 = ((3 * p1 - p0) - 3 * p2) + p3
    c2 = (3 * p0 - 6 * p1) + 3 * p2
    c1 = 3 * (p1 - p0)
    return ((c3 * u + c2) * u + c1) * u + p0


@pytest.mark.parametrize("points, u", [
    ([[1.0, -0.5, 1.0], [-0.0, 0.0, 0.0], [0.5000004768371582, 0.0, 0.0], [0.0, 0.0, 1.1754943508222875e-38]], 1.0),
    ([[8.950008877440248e-154, 9.694107173257009e-154, -4.656981344229755e-153],
      [-1.9615942923083377e+56, -1.2159572659769569e+64, 0.0],
      [0.99999, 9.536638701774791e-07, -1.8925290850030653e-261],
      [1.9449383158313625e+44, 8.92029807941225e+43, -0.0]], 0.9999999999995453),
])
def test_bezier_cubic_bound_is_the_problems_not_the_matrix_forms(points, u):
    """bezier.cubic's bound is the Bernstein condition (the problem's): impl, in the Bernstein form,
    meets it where the points differ in size by orders of magnitude; the matrix form as written (its
    coefficients cancel) does not: it returns 0 for P(1) = p3 = 1.2e-38 e_z (the tolerance lint found
    zero and the seed's wrong row passing the monomial bound there)."""
    from cgconform.properties.accuracy import component_bounds

    f = get("bezier.cubic")
    ex = {"points": [[Fraction(x) for x in row] for row in points], "u": Fraction(u)}
    bound = np.array([float(x) for x in component_bounds(f, ex, np.dtype(np.float64))])
    exact = np.array([float(x) for x in S.cubic(**ex)])
    got = I.bezier_cubic(np.array(points), np.float64(u))
    assert np.all(np.abs(got - exact) <= bound), (got - exact, bound)
    mono = _monomial_cubic(np.array(points), np.float64(u))
    assert np.any(np.abs(mono - exact) > bound), (mono - exact, bound)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_bezier_cubic_answers_where_the_monomial_coefficients_overflow(dtype):
    """bezier.cubic's domain is the curve's own (u in [0, 1]), as bezier.de_casteljau's: points near the
    largest float, whose monomial coefficients M p overflow (|c_3| up to 8 max|p|), are in it, and impl
    (the Bernstein form) answers there within the bound; the matrix form as written gives inf or nan."""
    from cgconform.properties.accuracy import component_bounds, in_domain

    big = float(np.finfo(dtype).max) / 2
    points = [[big, -big, big], [-big, big, 0.0], [big, -big, 1.0], [-big, big, -big]]
    f = get("bezier.cubic")
    for u in (0.25, 0.5, 0.875):
        P, U = np.array(points, dtype=dtype), dtype(u)
        ex = {"points": [[Fraction(float(x)) for x in row] for row in P], "u": Fraction(float(U))}
        assert in_domain(f, ex, np.dtype(dtype))
        bound = np.array([float(x) for x in component_bounds(f, ex, np.dtype(dtype))])
        exact = np.array([float(x) for x in S.cubic(**ex)])
        got = np.asarray(I.bezier_cubic(P, U), dtype=np.float64)
        assert np.all(np.abs(got - exact) <= bound), (u, got - exact, bound)
        with np.errstate(over="ignore", invalid="ignore"):
            assert not np.all(np.isfinite(_monomial_cubic(P, U))), u
