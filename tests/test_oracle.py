"""The oracles themselves: correct rounding, and the seed's worked examples reproduced."""
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, strategies as st

from cgconform.spec import all_formulas
from cgconform.spec import exact as X


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_round_to_ties_to_even_and_range(dtype):
    p, emin, fmax = X.fmt(dtype)
    one = Fraction(1)
    half_ulp = Fraction(2) ** -p
    assert X.round_to(one + half_ulp, dtype) == 1.0  # tie: to even (1)
    assert X.round_to(one + 3 * half_ulp, dtype) == float(one + 4 * half_ulp)  # tie: to even, up
    assert X.round_to(one + half_ulp + Fraction(1, 10 ** 60), dtype) == float(one + 2 * half_ulp)
    tiny_sub = Fraction(2) ** (emin - p + 1)
    assert X.round_to(tiny_sub / 2, dtype) == 0.0  # tie to even: 0
    assert X.round_to(tiny_sub * 3 / 4, dtype) == float(tiny_sub)
    assert X.round_to(fmax, dtype) == float(fmax)
    ulp_max = X.ulp(fmax, dtype)
    assert X.round_to(fmax + ulp_max / 2, dtype) == float("inf")  # the overflow threshold rounds up
    assert X.round_to(fmax + ulp_max / 2 - Fraction(1, 10 ** 400), dtype) == float(fmax)
    assert X.round_to(-fmax - ulp_max, dtype) == float("-inf")


@given(st.floats(allow_nan=False, allow_infinity=False), st.floats(allow_nan=False, allow_infinity=False))
def test_round_to_agrees_with_ieee_addition(a, b):
    """IEEE addition is correctly rounded, so round_to(exact a + b) must equal a + b."""
    with np.errstate(all="ignore"):
        want = np.float64(a) + np.float64(b)
    assert X.round_to(Fraction(a) + Fraction(b), np.float64) == want


@given(st.floats(width=32, allow_nan=False, allow_infinity=False),
       st.floats(width=32, allow_nan=False, allow_infinity=False))
def test_round_to_float32_agrees_with_ieee_multiplication(a, b):
    with np.errstate(all="ignore"):
        want = np.float32(a) * np.float32(b)
    assert X.round_to(Fraction(a) * Fraction(b), np.float32) == float(want)


def test_to_fraction_is_exact():
    assert X.to_fraction(0.1) == Fraction(3602879701896397, 36028797018963968)
    assert X.to_fraction(X.MP.mpf(0.1)) == Fraction(0.1)
    assert X.to_fraction(X.MP.mpf(-0.375)) == Fraction(-3, 8)  # the sign of an mpf is kept
    assert X.to_fraction(X.MP.mpf(2) ** 3000) == Fraction(2) ** 3000  # beyond float range
    assert X.round_to(-X.MP.pi, np.float64) == -np.pi
    with pytest.raises(ValueError):
        X.to_fraction(float("nan"))


EXAMPLES = [(f, e) for f in all_formulas() for e in f.examples]


@pytest.mark.parametrize("formula,example", EXAMPLES, ids=[f"{f.id}-{i}" for i, (f, _) in enumerate(EXAMPLES)])
def test_oracle_reproduces_the_seeds_examples(formula, example):
    """The expected values are the seed's numbers (corrected where an erratum says so)."""
    ex = {k: (X.fractions_of(np.asarray(v, dtype=np.float64)) if not isinstance(v, str) else v)
          for k, v in example.inputs.items()}
    got = formula.oracle(**ex)
    want = example.expected

    def same(g, w):
        if isinstance(w, (list, tuple)):
            return all(same(a, b) for a, b in zip(g, w)) and len(g) == len(w)
        if isinstance(w, bool) or w is None:
            return g == w
        return abs(X.to_mp(X.to_fraction(g)) - X.to_mp(X.to_fraction(w))) <= X.MP.mpf(10) ** -50

    assert same(got, want), (got, want)


def test_oracles_use_at_least_40_digits():
    assert X.MP.dps >= 40
