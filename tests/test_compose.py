"""The law combinators (properties/compose.py): what each step drops, keeps and judges."""
import numpy as np
import pytest

from cgconform.spec.errors import DomainError

from cgconform.properties.compose import chain, commutes, round_trip
from cgconform.properties.law import OutOfDomain, Violation
from cgconform.properties.target import ImplTarget, OverrideTarget

IMPL = ImplTarget("numpy")
Q = np.array([0.5, 0.5, -0.5, 0.5])  # a unit quaternion, exactly


def _with(fid, fn):
    return OverrideTarget(IMPL, {fid: fn}, f"impl-numpy with {fid} replaced")


def test_a_round_trip_keeps_each_answer_with_its_exact_input_and_bound():
    R, back = round_trip(IMPL, {"q": Q}, "quat.to_matrix", "quat.from_matrix")
    assert R.given["q"] == [0.5, 0.5, -0.5, 0.5]
    assert np.array_equal(back.floats["R"], R.got)  # back was given R's own answer
    assert len(R.bound) == 9 and len(R.rows) == 3 and all(b > 0 for b in R.bound)
    assert min(abs(np.asarray(back.exact, dtype=float) - s * Q).max() for s in (1, -1)) < 1e-15


def test_an_earlier_answer_outside_the_next_domain_drops_the_case():
    twice = _with("quat.to_matrix", lambda q: 2 * IMPL.call("quat.to_matrix", q=q))  # not a rotation
    with pytest.raises(OutOfDomain):
        round_trip(twice, {"q": Q}, "quat.to_matrix", "quat.from_matrix")


def test_a_non_finite_answer_on_the_way_drops_the_case_and_at_the_end_is_judged():
    nan = _with("quat.to_matrix", lambda q: np.full((3, 3), np.nan))
    with pytest.raises(OutOfDomain):
        chain(nan, {"q": Q}, "quat.to_matrix", "quat.from_matrix")
    r = np.array([0.1, -0.2, 0.3])
    direct, (q, Rq) = commutes(nan, {"r": r}, "rotvec.to_matrix", "rotvec.to_quat", "quat.to_matrix",
                               judge_last=True)
    assert np.isnan(Rq.got).all() and np.isfinite(direct.got).all()


def test_raising_inside_the_domain_is_a_violation():
    def raises(R):  # the target's own rejection of an input the spec says is valid
        raise DomainError("R", "must be the identity")

    with pytest.raises(Violation) as e:
        round_trip(_with("quat.from_matrix", raises), {"q": Q}, "quat.to_matrix", "quat.from_matrix")
    assert e.value.severity == "raised"


def test_the_next_conversion_takes_the_answer_as_its_one_new_input_and_the_case_for_the_rest():
    angles = np.array([0.3, -0.4, 1.1])
    M, back = round_trip(IMPL, {"angles": angles, "seq": "ZYX"}, "euler.to_matrix", "euler.from_matrix")
    assert set(back.floats) == {"R", "seq"} and back.floats["seq"] == "ZYX"
    assert np.abs(back.got - angles).max() < 1e-14
