"""The policy laws (properties/policies.py): a target that declares it normalises a non-unit quaternion
(q / |q|) or projects a non-orthogonal matrix (its orthogonal polar factor) is judged against the oracle
at that projection. A correct normaliser and a correct projector pass; a wrong projection fails (the
planted bugs of properties/planted/policies.py, run by test_planted too); a target that declares nothing is
skipped, never passed."""
from fractions import Fraction

import numpy as np
import pytest

from cgconform.impl import IMPLS
from cgconform.properties import get_law, run_law
from cgconform.properties import policies as P
from cgconform.properties.target import ImplTarget, OverrideTarget
from cgconform.spec import exact as X

from .conftest import PROFILE
from cgconform.properties.planted import planted_target
from cgconform.properties.planted.policies import PLANTED

IDS = P.QUAT_IDS + P.MATRIX_IDS
DTYPES = ("float64", "float32")


def _normalise(q):
    q = np.asarray(q)
    return (q / np.sqrt(np.sum(q * q, axis=-1, keepdims=True))).astype(q.dtype)


def _project(M):
    """U V^T of M's SVD (det M > 0: the orthogonal polar factor; the sign fix keeps det = +1)."""
    M = np.asarray(M)
    U, _, Vt = np.linalg.svd(M)
    D = np.ones(M.shape[:-2] + (3,), dtype=M.dtype)
    D[..., 2] = np.sign(np.linalg.det(U @ Vt))
    return ((U * D[..., None, :]) @ Vt).astype(M.dtype)


def _correct(fid, policy=(("quaternion", "normalises"), ("rotation matrix", "projects"))):
    kinds = {a.name: a.kind for a in P.policy_args(fid)}
    fn = IMPLS[fid]

    def op(**kw):
        kw = {k: _normalise(v) if kinds.get(k) == "unit_quaternion" else _project(v) if kinds.get(k) == "rotation"
              else v for k, v in kw.items()}
        return np.asarray(fn(**kw))

    t = OverrideTarget(ImplTarget("numpy"), {fid: op}, name=f"correct-projection:{fid}")
    t.bad_input_policy = dict(policy)
    return t


@pytest.mark.parametrize("fid,dtype", [(f, d) for f in IDS for d in DTYPES])
def test_a_correct_normaliser_or_projector_passes(fid, dtype):
    r = run_law(get_law(f"{fid}:policy"), _correct(fid), dtype, PROFILE)
    assert r.status == "pass", f"{r.message}\nreplay: {r.replay}"
    assert r.examples >= 3 and r.worst is not None and float(r.worst) <= 1


@pytest.mark.parametrize("fid", ["quat.to_matrix", "quat.slerp", "quat.from_matrix", "euler.from_matrix"])
def test_no_declaration_is_a_skip_not_a_pass(fid):
    law = get_law(f"{fid}:policy")
    for target in (ImplTarget("numpy"), OverrideTarget(ImplTarget("numpy"), {}, name="undeclared")):
        r = run_law(law, target, "float64", PROFILE)
        assert r.status == "skip" and "declares no bad-input policy" in r.message, (r.status, r.message)
    # a declaration of another kind, or a policy this law does not judge: a skip, saying so
    other = {"quat.to_matrix": {"rotation matrix": "projects"}, "quat.slerp": {"quaternion": "other"},
             "quat.from_matrix": {"quaternion": "normalises"}, "euler.from_matrix": {"rotation matrix": "normalises"}}
    t = OverrideTarget(ImplTarget("numpy"), {}, name="declares-something-else")
    t.bad_input_policy = other[fid]
    r = run_law(law, t, "float64", PROFILE)
    assert r.status == "skip" and r.examples == 0 and "declares no bad-input policy" in r.message, (r.status, r.message)


def test_the_most_specific_declaration_wins():
    from cgconform.spec import get

    t = OverrideTarget(ImplTarget("numpy"), {}, name="t")
    t.bad_input_policy = {"quaternion": "normalises", "quat.slerp": "other", ("quat.slerp", "q2"): "normalises"}
    q1, q2 = [a for a in get("quat.slerp").inputs if a.name in ("q1", "q2")]
    assert P.declared(t, "quat.slerp", q1) is None and P.declared(t, "quat.slerp", q2) == "normalises"
    (q,) = P.policy_args("quat.to_matrix")
    assert P.declared(t, "quat.to_matrix", q) == "normalises"
    assert P.declared(ImplTarget("numpy"), "quat.to_matrix", q) is None


@pytest.mark.parametrize("p", PLANTED, ids=[p.name for p in PLANTED])
def test_a_wrong_projection_fails_as_a_wrong_answer(p):
    """Not merely raised or a few ulps: another rotation than the declared projection's."""
    r = run_law(get_law(p.catches[0]), planted_target(p), "float64", PROFILE, shrink=False)
    assert r.status == "fail" and r.severity == "wrong answer", (r.status, r.severity, r.message)


def test_the_impl_target_with_a_declaration_raises_and_fails():
    """impl rejects bad input: declaring that it normalises is a false declaration, and the law says so."""
    t = OverrideTarget(ImplTarget("numpy"), {}, name="impl-declaring-normalises")
    t.bad_input_policy = {"quaternion": "normalises"}
    r = run_law(get_law("quat.to_matrix:policy"), t, "float64", PROFILE, shrink=False)
    assert r.status == "fail" and r.severity == "raised", r.message


def test_the_exact_projections():
    q = [X.to_fraction(x) for x in (3.0, 0.0, -4.0, 0.0)]
    assert [float(x) for x in P.normalised(q)] == [0.6, 0.0, -0.8, 0.0]
    R = [["0.36", "0.48", "-0.8"], ["-0.8", "0.6", "0"], ["0.48", "0.64", "0.6"]]  # orthonormal in rationals
    exact = [[Fraction(x) for x in row] for row in R]
    scaled = [[3 * x for x in row] for row in exact]
    Q, kappa = P.polar(scaled)
    err = max(abs(Q[i][j] - X.to_mp(exact[i][j])) for i in range(3) for j in range(3))
    assert err < X.MP.mpf(2) ** -190 and abs(kappa - 3) < 1e-50  # |3R|_F |R^T / 3|_F = 3 sqrt 3 * sqrt 3 / 3
    # a general matrix: Q orthogonal, and H = Q^T M symmetric positive definite
    M = [[X.to_fraction(x) for x in row] for row in ([1.0, 0.3, -0.2], [-0.1, 0.8, 0.4], [0.2, -0.3, 1.1])]
    Q, _ = P.polar(M)
    QtQ = [[sum(Q[k][i] * Q[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    H = [[sum(Q[k][i] * X.to_mp(M[k][j]) for k in range(3)) for j in range(3)] for i in range(3)]
    tiny = X.MP.mpf(2) ** -180
    assert all(abs(QtQ[i][j] - (i == j)) < tiny for i in range(3) for j in range(3))
    assert all(abs(H[i][j] - H[j][i]) < tiny for i in range(3) for j in range(3))
    assert H[0][0] > 0 and H[0][0] * H[1][1] - H[0][1] ** 2 > 0 and P._det(H) > 0
