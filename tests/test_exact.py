"""The arithmetic the verdicts stand on: rounding exact values once (spec.exact.round_to), exact
zeros through mpmath's noise (spec.exact.settled), and the correctly rounded functions that keep
strategies, flags and the seed's literal versions the same on every machine (spec.crmath)."""
from __future__ import annotations

import math
import random

import numpy as np
import pytest

from cgconform.impl.core import correctly_rounded, namespace
from cgconform.spec import crmath as cr
from cgconform.spec import exact as X
from cgconform.spec import get

MP = X.MP


def _slow(v, dtype):
    """round_to by the Fraction path alone (the reference its mpf fast path must equal)."""
    return X.round_to(X.to_fraction(v), dtype)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_round_to_an_mpf_is_the_fraction_paths_rounding(dtype):
    """Every binade (subnormals, near the largest float, beyond it), signs, and values a hair from a
    rounding boundary (ties to even included): the fast path gives the Fraction path's bits."""
    p = 53 if dtype == np.float64 else 24
    rng = random.Random(13)
    cases = []
    for _ in range(3000):
        e = rng.choice([rng.randint(-1100, 1100), rng.randint(-160, 140), rng.randint(-3, 3)])
        cases.append(MP.mpf(rng.random()) * MP.mpf(2) ** e * rng.choice([1, -1]))
        m = rng.randint(2 ** (p - 1), 2 ** p - 1)
        tie = (MP.mpf(m) + MP.mpf(0.5)) * MP.mpf(2) ** rng.randint(-120, 120)
        cases += [tie, tie * (1 + MP.mpf(2) ** -150), tie * (1 - MP.mpf(2) ** -150)]
    for v in cases:
        a, b = X.round_to(v, dtype), _slow(v, dtype)
        assert a == b and math.copysign(1, a) == math.copysign(1, b), (v, a, b)


def test_settled_writes_exact_zeros_and_keeps_values():
    """A component that is 0 in exact arithmetic but mpmath's noise at 200 bits (1 - 2 z^2 for the
    normalised [s, 0, 0, s], s = fl(1/sqrt 2)) comes out an exact 0; a genuinely tiny value
    (1e-300 sqrt 2, far below the noise's 2^-200) and a Fraction are kept."""
    f = get("quat.to_matrix")
    s = 0.7071067811865476
    from cgconform.properties.accuracy import answers

    ex = {"q": [X.to_fraction(s), X.to_fraction(0.0), X.to_fraction(0.0), X.to_fraction(s)]}
    raw = answers(f, ex, np.dtype(np.float64))["members"][1][0][0]
    assert raw != 0 and abs(X.to_mp(raw)) < MP.mpf(2) ** -190  # the noise is there unsettled
    assert answers(f, ex, np.dtype(np.float64), settle=True)["members"][1][0][0] == 0
    tiny = MP.mpf(10) ** -300 * MP.sqrt(2)
    out = X.settled(lambda: [MP.sqrt(2) * MP.sqrt(3) - MP.sqrt(6) + (MP.mpf(2) ** -(MP.prec - 3)) * MP.sqrt(5),
                             MP.mpf(10) ** -300 * MP.sqrt(2), X.Fraction(1, 3), 1.0, None])
    assert out[0] == 0 and float(out[1]) == float(tiny) and out[2] == X.Fraction(1, 3) and out[3:] == [1.0, None]


# --- spec.crmath ----------------------------------------------------------------------------------

UNARY = {"sin": MP.sin, "cos": MP.cos, "tan": MP.tan, "atan": MP.atan, "exp": MP.exp, "sqrt": MP.sqrt}


@pytest.mark.parametrize("name", sorted(UNARY))
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_crmath_is_the_exact_value_rounded_once(name, dtype):
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(-10, 10, 200), rng.uniform(1e-8, 1e-3, 20), [0.5, 1.0, 2.0, 3.0]]).astype(dtype)
    if name == "sqrt":
        x = np.abs(x)
    got = getattr(cr, name)(x)
    assert got.dtype == dtype
    for xi, gi in zip(x.tolist(), got.tolist()):
        with MP.workprec(400):
            want = X.round_to(UNARY[name](MP.mpf(xi)), dtype)
        assert gi == want, (name, xi, gi, want)


def test_crmath_special_values_are_c99s():
    assert math.copysign(1, cr.sin(-0.0)) < 0 and math.copysign(1, cr.tan(-0.0)) < 0 and cr.cos(-0.0) == 1.0
    assert cr.atan2(-0.0, -1.0) == -math.pi and cr.atan2(0.0, -1.0) == math.pi
    assert math.copysign(1, cr.atan2(-0.0, 1.0)) < 0 and cr.atan2(1.0, 0.0) == math.pi / 2
    assert cr.atan2(-np.inf, np.inf) == -math.pi / 4 and cr.atan2(1.0, -np.inf) == math.pi
    assert math.isnan(cr.acos(1.5)) and math.isnan(cr.log(-1.0)) and cr.log(0.0) == -math.inf
    assert cr.exp(-np.inf) == 0.0 and math.isnan(cr.sin(np.inf)) and math.isnan(cr.sin(np.nan))
    # the memo keeps the sign of a zero argument apart (0.0 == -0.0 as dict keys)
    assert math.copysign(1, cr.sin(0.0)) > 0 and math.copysign(1, cr.sin(-0.0)) < 0


def test_crmath_sums_of_products_are_exact_then_rounded():
    """norm, dot, unit, matmul and inv round the exact value once: no over- or underflow on the way,
    no cancellation."""
    big, small = 2.0 ** 600, 2.0 ** -600  # squares beyond the range either way
    assert cr.norm([3 * big, 4 * big, 0.0]) == 5 * big and cr.norm([3 * small, 4 * small]) == 5 * small
    assert cr.dot([1e16, 1.0, -1e16], [1.0, 1.0, 1.0]) == 1.0  # a float sum left to right gives 0
    u = cr.unit(np.array([3.0, 4.0, 0.0]), np.float32)
    assert u.dtype == np.float32 and u.tolist() == [np.float32(0.6), np.float32(0.8), 0.0]
    A = np.array([[1e16, 1.0], [0.0, 1.0]])
    assert cr.matmul(A, np.array([[1.0, 0.0], [-1e16, 1.0]])).tolist() == [[1e16 - 1e16 * 1.0, 1.0], [-1e16, 1.0]]
    assert cr.inv(np.array([[4.0, 0.0], [0.0, 0.5]])).tolist() == [[0.25, 0.0], [0.0, 2.0]]
    assert cr.det_sign(np.diag([1.0, -1.0, 1.0])) == -1 and cr.det_sign(np.zeros((3, 3))) == 0
    with pytest.raises(np.linalg.LinAlgError):
        cr.inv(np.zeros((2, 2)))


def test_impl_on_numpy_correctly_rounded_is_impl_within_its_bound():
    """Under impl.core.correctly_rounded() impl takes its elementary functions from crmath (what the
    export runs the seed's literal versions with): the namespace changes, the dtype is kept, and the
    answer is still impl's, within the spec's bound of the oracle."""
    from cgconform.impl import IMPLS
    from cgconform.properties.accuracy import measure

    r = np.array([0.3, -1.2, 2.0])
    assert type(namespace(r)).__name__ != "_CRNumpy"
    with correctly_rounded():
        assert type(namespace(r)).__name__ == "_CRNumpy"
        got = IMPLS["rotvec.to_matrix"](r)
        got32 = IMPLS["rotvec.to_matrix"](r.astype(np.float32))
    assert type(namespace(r)).__name__ != "_CRNumpy"  # the block ended
    assert got32.dtype == np.float32
    assert measure(get("rotvec.to_matrix"), {"r": r}, got) <= 1


def _mixed_entry(rng):
    """What the oracles' matrices hold: exact 0 and 1, rationals of any size, floats read exactly,
    and mpf of every magnitude (cos, sin, pi; the largest and smallest doubles' ranges)."""
    from fractions import Fraction

    c = rng.random()
    if c < 0.2:
        return Fraction(0)
    if c < 0.3:
        return Fraction(1) if rng.random() < 0.5 else Fraction(-1)
    if c < 0.45:
        return Fraction(rng.randint(-10 ** 40, 10 ** 40), rng.randint(1, 10 ** 25))
    if c < 0.55:
        return Fraction(rng.uniform(-1, 1) * 2.0 ** rng.randint(-1074, 1000))
    return MP.mpf(rng.uniform(-1, 1)) * MP.pi * MP.mpf(2) ** rng.randint(-1100, 1100)


def test_sum_of_products_is_the_plain_sum_bit_for_bit():
    """spec.exact.sum_of_products (the oracles' matrix products and dots) works on mpmath's raw
    values: it must give ``sum(x * y ..., Fraction(0))``'s value and type exactly, Fractions staying
    exact until an mpf joins, each Fraction rounded as mpmath rounds it. (Converting the Fractions
    with round-to-nearest instead of mpmath's own rounding differed on 7152 of these entries.)"""
    from fractions import Fraction

    from cgconform.spec.transforms import matmul, matvec

    rng = random.Random(5)
    for _ in range(1500):
        n = rng.choice([2, 3, 4])
        A = [[_mixed_entry(rng) for _ in range(n)] for _ in range(n)]
        B = [[_mixed_entry(rng) for _ in range(n)] for _ in range(n)]
        plain = [[sum((A[i][k] * B[k][j] for k in range(n)), Fraction(0)) for j in range(n)] for i in range(n)]
        got = matmul(A, B)
        assert [[(type(x), x) for x in r] for r in got] == [[(type(x), x) for x in r] for r in plain], (A, B)
        v = [row[0] for row in B]
        assert [(type(x), x) for x in matvec(A, v)] == [(type(x), x) for x in
                                                        (sum((m * x for m, x in zip(r, v)), Fraction(0)) for r in A)]
    assert X.sum_of_products([], []) == 0 and type(X.sum_of_products([], [])) is Fraction
    with pytest.raises(IndexError):  # a row shorter than B has rows: an error, as the plain sum's, not a truncation
        matmul([[Fraction(1), Fraction(2)]], [[Fraction(1)], [Fraction(2)], [Fraction(3)]])
    assert X.sum_of_products([1.5], [2.0]) == 3.0  # not Fractions or mpf: the plain sum


def test_to_mp_of_a_fraction_is_mpmaths_quotient():
    """to_mp takes a Fraction as MP.mpf(numerator) / denominator, on raw values: the same bits
    (numerators wider than MP's precision, rounded first, included)."""
    from fractions import Fraction

    rng = random.Random(8)
    for _ in range(3000):
        c = rng.random()
        if c < 0.3:
            f = Fraction(rng.uniform(-1, 1) * 2.0 ** rng.randint(-1074, 1023))
        elif c < 0.6:
            f = Fraction(rng.randint(-10 ** 80, 10 ** 80), rng.randint(1, 10 ** 70))
        else:
            f = Fraction(rng.randint(-10 ** 5, 10 ** 5), rng.randint(1, 10 ** 5))
        got, plain = X.to_mp(f), MP.mpf(f.numerator) / f.denominator
        assert type(got) is type(plain) and got._mpf_ == plain._mpf_, f
