"""Chapter 5 (projections and the display pipeline): the erratum without a planted literal, and
bad input specific to these IDs (the argument named; NaN under jit)."""
from fractions import Fraction

import numpy as np
import pytest

import cgconform.impl as I
from cgconform.spec import DomainError, get
from cgconform.spec.exact import MP, to_fraction


def _persp(A, d):
    return get("project.perspective").oracle(A=[Fraction(x) for x in A], d=Fraction(d))


def test_seed_vanishing_point_lines():
    """seed-vanishing-point-lines: parallel lines that are parallel to the PP stay parallel under
    perspective (their images have the same direction); parallel lines with v_z != 0 meet at
    (d v_x/v_z, d v_y/v_z); two lines that are not parallel have different vanishing points."""
    d = 2
    v = [1, 2, 0]  # parallel to the PP
    dirs = []
    for a in ([0, 0, 4], [3, -1, 4], [1, 1, 8]):
        p, q = _persp(a, d), _persp([x + y for x, y in zip(a, v)], d)
        dirs.append((q[0] - p[0], q[1] - p[1]))
    for (ax, ay) in dirs:  # all images parallel to (v_x, v_y): cross product 0
        assert ax * v[1] - ay * v[0] == 0
    v = [1, 2, 3]

    def vp(v):
        return (Fraction(d * v[0], v[2]), Fraction(d * v[1], v[2]))

    for a in ([0, 0, 4], [3, -1, 5]):  # each image line passes through the vanishing point of v
        p, q = _persp(a, d), _persp([x + y for x, y in zip(a, v)], d)
        w = vp(v)
        assert (q[0] - p[0]) * (w[1] - p[1]) - (q[1] - p[1]) * (w[0] - p[0]) == 0
    assert vp([1, 2, 3]) != vp([2, 1, 3])  # non-parallel lines: different vanishing points


def test_perspective_is_right_where_naive_order_overflows():
    """x d overflows and d / z underflows, but x d / z = 1e90 is representable."""
    got = I.perspective_project(np.array([1e300, 3.0, 1e200]), np.array(1e-10))
    assert got[0] == float(np.float64(1e300) * np.float64(1e-10) / np.float64(1e200)) or abs(got[0] / 1e90 - 1) < 1e-15
    assert np.isinf(np.float64(1e300) * np.float64(1e-10) * 1e300)  # the naive product would overflow
    assert got[2] == 1e-10


BAD = [
    (I.perspective_project, dict(A=[1.0, 2.0, 0.0], d=1.0), "A", "plane z = 0"),
    (I.perspective_project, dict(A=[1.0, 2.0, 3.0], d=0.0), "d", "nonzero"),
    (I.perspective_matrix, dict(d=0.0), "d", "nonzero"),
    (I.look_at, dict(eye=[1.0, 2.0, 3.0], target=[1.0, 2.0, 3.0], up=[0.0, 1.0, 0.0]), "target", "differ from eye"),
    (I.look_at, dict(eye=[0.0, 0.0, 0.0], target=[0.0, 3.0, 0.0], up=[0.0, 1.0, 0.0]), "up", "parallel"),
    (I.look_at, dict(eye=[0.0, 0.0, 0.0], target=[0.0, 0.0, -1.0], up=[0.0, 0.0, 0.0]), "up", "nonzero"),
    (I.frustum, dict(left=-1.0, right=-1.0, bottom=-1.0, top=1.0, near=1.0, far=2.0), "right", "differ from left"),
    (I.frustum, dict(left=-1.0, right=1.0, bottom=1.0, top=1.0, near=1.0, far=2.0), "top", "differ from bottom"),
    (I.frustum, dict(left=-1.0, right=1.0, bottom=-1.0, top=1.0, near=0.0, far=2.0), "near", "positive"),
    (I.frustum_zo, dict(left=-1.0, right=1.0, bottom=-1.0, top=1.0, near=2.0, far=2.0), "far", "greater than near"),
    (I.perspective, dict(fovy=np.pi * 1.0000001, aspect=1.0, near=1.0, far=2.0), "fovy", "(0, pi)"),
    (I.perspective, dict(fovy=1.0, aspect=-1.0, near=1.0, far=2.0), "aspect", "positive"),
    (I.perspective, dict(fovy=1.0, aspect=1.0, near=-1.0, far=2.0), "near", "positive"),
    (I.perspective, dict(fovy=1.0, aspect=1.0, near=3.0, far=2.0), "far", "greater than near"),
    (I.ortho, dict(left=-1.0, right=1.0, bottom=-1.0, top=1.0, near=2.0, far=2.0), "far", "differ from near"),
    (I.ortho_zo, dict(left=1.0, right=1.0, bottom=-1.0, top=1.0, near=-2.0, far=2.0), "right", "differ from left"),
    (I.viewport, dict(ndc=[0.0, 0.0, 0.0], x=0.0, y=0.0, width=-1.0, height=2.0), "width", "negative"),
    (I.pixel, dict(ndc=[0.0, 0.0, 0.0], x=0.0, y=0.0, width=1.0, height=-2.0), "height", "negative"),
]


@pytest.mark.parametrize("fn,kwargs,argument,words", BAD, ids=[f"{b[0].__name__}-{b[2]}" for b in BAD])
def test_bad_values_raise_naming_the_argument(fn, kwargs, argument, words):
    with pytest.raises(DomainError) as e:
        fn(**kwargs)
    assert e.value.argument == argument and words in e.value.rule


@pytest.mark.parametrize("fn,kwargs,argument,words", BAD, ids=[f"{b[0].__name__}-{b[2]}" for b in BAD])
def test_bad_values_give_nan_under_jit(fn, kwargs, argument, words):
    jax = pytest.importorskip("jax")
    import jax.numpy as jnp

    names = list(kwargs)
    args = [jnp.asarray(np.asarray(kwargs[n], dtype=np.float64)) for n in names]
    out = np.asarray(jax.jit(lambda *a: fn(**dict(zip(names, a))))(*args))
    assert np.all(np.isnan(out))


def test_float32_fovy_at_pi_is_rejected():
    """float32's nearest pi is above pi: fovy = float32(pi) is outside (0, pi); the float below is in."""
    p32 = np.float32(np.pi)
    assert to_fraction(float(p32)) > to_fraction(+MP.pi)
    with pytest.raises(DomainError):
        I.perspective(p32, np.float32(1), np.float32(1), np.float32(2))
    below = np.nextafter(p32, np.float32(0))
    assert np.all(np.isfinite(I.perspective(below, np.float32(1), np.float32(1), np.float32(2))))
    assert np.all(np.isfinite(I.perspective(np.pi, 1.0, 1.0, 2.0)))  # float64's pi is below pi


def test_look_at_canonical_view():
    """gluLookAt(eye = (0, 0, 5), target = origin, up = y) is a translation by -5 along z."""
    M = I.look_at([0.0, 0.0, 5.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    np.testing.assert_array_equal(M, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -5], [0, 0, 0, 1]])


def test_pixel_half_open():
    """The viewport's left edge is in its first pixel, the right edge in the pixel just outside."""
    assert I.pixel([-1.0, -1.0, 0.0], 10.0, 20.0, 640.0, 480.0).tolist() == [10.0, 20.0]
    assert I.pixel([1.0, 1.0, 0.0], 10.0, 20.0, 640.0, 480.0).tolist() == [650.0, 500.0]
    assert I.pixel([0.0, 0.0, 0.0], 0.0, 0.0, 3.0, 3.0).tolist() == [1.0, 1.0]  # centre 1.5 in pixel 1
