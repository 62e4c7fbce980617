"""Every erratum shows the seed's literal version failing a law."""
from fractions import Fraction

import pytest

from cgconform.spec import all_formulas
from cgconform.spec.exact import vcross, vdot

from cgconform.properties.planted import all_planted

ERRATA = [(f, e) for f in all_formulas() for e in f.errata]


@pytest.mark.parametrize("formula,erratum", ERRATA, ids=[e.key for _, e in ERRATA])
def test_erratum_is_documented(formula, erratum):
    assert erratum.seed_says and erratum.correct and erratum.why


@pytest.mark.parametrize("formula,erratum", [x for x in ERRATA if x[1].literal], ids=lambda x: getattr(x, "key", ""))
def test_erratum_literal_is_a_planted_bug(formula, erratum):
    """The seed's literal version is a planted bug (test_planted shows its laws catch it). It
    usually breaks the erratum's own ID; the seed's mirror formula, taken as the reflection in
    a plane it is presented as, breaks plane.reflect."""
    planted = {p.name: p for p in all_planted()}
    assert erratum.literal in planted, erratum.literal
    p = planted[erratum.literal]
    assert p.erratum == erratum.key and p.catches
    assert p.id == formula.id or erratum.key in {e.key for e in formula.errata}


def test_seed_cross_example_is_not_perpendicular():
    """seed-cross-example: the seed's (-4, -4, 8) is not perpendicular to x1 = (2, -3, 1), which
    euclid.cross:orthogonal demands; the corrected (-4, -4, -4) is."""
    x1, x2 = [2, -3, 1], [-2, 1, 1]
    assert vdot([-4, -4, 8], x1) != 0
    assert vcross([Fraction(v) for v in x1], [Fraction(v) for v in x2]) == [-4, -4, -4]


def test_seed_cross_basis_fails_for_parallel_vectors():
    """seed-cross-basis: for parallel P, Q, (P, Q, P x Q) is no basis: its determinant is 0."""
    P = [Fraction(1), Fraction(2), Fraction(3)]
    Q = [2 * x for x in P]
    R = vcross(P, Q)
    assert R == [0, 0, 0]
    assert vdot(R, vcross(P, Q)) == 0  # det[P, Q, R] = R . (P x Q)


def test_seed_ac_difference():
    """seed-ac-difference: C - A for A = [1,0,0], C = [-1,1,-1] is (-2,1,-1), not the seed's
    (-1,1,-1) (affine.point_difference:seed_examples holds impl to the corrected value)."""
    from cgconform.impl import point_difference

    assert point_difference([-1, 1, -1], [1, 0, 0]).tolist() == [-2, 1, -1]
    assert vdot([0, 1, 1], [-2, 1, -1]) == 0  # the seed's conclusion still holds


def test_every_erratum_without_a_literal_has_its_own_test():
    own = {"seed-cross-example", "seed-cross-basis", "seed-ac-difference", "seed-vanishing-point-lines",
           "seed-translation-linear",  # tests/test_transforms.py
           "seed-colinear-c1"}  # tests/test_interpolation.py
    own |= {"seed-interpolation-midpoint", "seed-repeated-axis-wording"}  # tests/test_euler.py
    for f, e in ERRATA:
        assert e.literal or e.key in own, f"{e.key}: no planted literal and no test here"
