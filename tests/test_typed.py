"""The typed layer: points and vectors of the affine space, on every backend."""
import numpy as np
import pytest

from cgconform.impl import Point, Vector, combination_kind, combine
from cgconform.properties.target import BACKENDS, backend_module, to_backend


@pytest.mark.parametrize("backend", BACKENDS)
def test_seed_examples_through_the_typed_layer(backend):
    try:
        backend_module(backend)
    except ImportError:
        pytest.skip(backend)
    def arr(v):
        return to_backend(backend, np.asarray(v, dtype=np.float64))

    A, B = Point(arr([1, 2, 0])), Point(arr([2, 1, 0]))
    P = B - A
    assert isinstance(P, Vector)
    np.testing.assert_array_equal(np.asarray(P.coords), [1, -1, 0])  # seed: P = B - A = (1, -1, 0)
    C = A + P
    assert isinstance(C, Point)
    np.testing.assert_array_equal(np.asarray(C.coords), [2, 1, 0])  # seed: A + P = [2, 1, 0]
    assert isinstance(2.0 * P, Vector) and isinstance(P * 2.0, Vector) and isinstance(-P, Vector)
    assert isinstance(P + P, Vector) and isinstance(A - P, Point) and isinstance(P + A, Point)
    assert isinstance(P / 2.0, Vector)


def test_combine_gives_points_and_vectors():
    pts = [Point([0.0, 0, 0]), Point([3.0, 0, 0]), Point([0.0, 3, 0])]
    third = 1 / 3
    g = combine([third, third, third], pts)  # 1/3 is not a float: the sum test is float-aware
    assert isinstance(g, Point)
    np.testing.assert_allclose(np.asarray(g.coords), [1, 1, 0], rtol=1e-15)
    v = combine([1.0, -1.0, 0.0], pts)
    assert isinstance(v, Vector)
    np.testing.assert_array_equal(np.asarray(v.coords), [-3, 0, 0])
    assert combination_kind([0.5, 0.5]) == "point" and combination_kind([2.0, -2.0]) == "vector"
    with pytest.raises(ValueError):
        combination_kind(np.array([[0.5, 0.5], [1.0, -1.0]]))  # mixed kinds in one batch


def test_combine_rejects_vectors():
    with pytest.raises(TypeError):
        combine([0.5, 0.5], [Point([0.0, 0, 0]), Vector([1.0, 0, 0])])
