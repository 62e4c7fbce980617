"""impl at least as accurate as scipy where an independent review found it behind (issue 14, item 6):
`rotvec.to_matrix` near a half-turn, `euclid.norm` of vectors with components near 1e-200, and
`rotvec.from_matrix` at tiny angles. A smaller, seeded version of `cgconform bench --regimes`
(crosscheck/bench.py): both sides judged against the spec's exact oracle on the same inputs, in
the same run, never against each other.

The inputs are drawn with IEEE operations only, so they are the same bits on every CPU; scipy's
answers are not (BLAS nrm2's kernel is chosen per CPU), which is why the comparison must hold with
margin, and why the norm, where scipy is correctly rounded already, is also held to being correctly
rounded itself (a property of impl alone)."""
from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("scipy")

from cgconform.crosscheck import bench  # noqa: E402
from cgconform.spec import exact as X  # noqa: E402

# small enough for ~20 s on the shared 2-core machine; the bounds' scales of the two rotation IDs
# cost ~40 ms a case in mpmath
SIZES = {"rotvec.to_matrix": 200, "euclid.norm": 1000, "rotvec.from_matrix": 200}


@pytest.fixture(scope="module")
def rows():
    return {r["id"]: r for r in bench.regimes(seed=1, backends=("numpy",), sizes=SIZES)}


@pytest.mark.parametrize("formula_id", sorted(SIZES))
def test_impl_no_worse_than_scipy(rows, formula_id):
    r = rows[formula_id]
    w, m = r["worst"], r["median"]
    assert w["impl-numpy"] <= w["scipy"], f"{formula_id}, {r['regime']}: worst {w}"
    # the median too: the worst of a few hundred draws is one case, the median is all of them
    assert m["impl-numpy"] <= m["scipy"], f"{formula_id}, {r['regime']}: median {m}"


def test_norm_correctly_rounded_on_tiny_components():
    """|P| for the regime's vectors within half an ulp (plus 2^-40 of one) of the exact norm: what BLAS
    nrm2's 80-bit sum gives scipy, and the reason impl's worst cannot exceed scipy's on any CPU."""
    from cgconform.impl import norm

    P = bench._tiny_components(np.random.default_rng([1, 1]), 500)["P"]
    got = np.asarray(norm(P))
    for p, g in zip(P, got):
        exact = X.MP.sqrt(sum((X.to_mp(X.to_fraction(x)) ** 2 for x in p), X.MP.mpf(0)))
        ulp = X.MP.mpf(math.ulp(float(exact)))
        assert abs(X.to_mp(X.to_fraction(g)) - exact) <= ulp * (0.5 + 2 ** -40), (p.tolist(), g)
