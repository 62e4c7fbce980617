"""Every planted bug is caught by every law it names: the laws can fail."""
import math

import numpy as np
import pytest

from cgconform.properties import get_law, run_law
from cgconform.properties.law import Violation, severity_of
from cgconform.properties.runner import case_from_json
from cgconform.spec import exact as X

from .conftest import PROFILE
from cgconform.properties.planted import all_planted, planted_target

CASES = [(p, law, dtype) for p in all_planted() for law in p.catches for dtype in p.dtypes]


@pytest.mark.parametrize("planted,law_name,dtype", CASES, ids=[f"{p.name}-{l}-{d}" for p, l, d in CASES])
def test_planted_bug_is_caught(planted, law_name, dtype):
    # whether the law fails is the question; shrinking the counterexample would only cost time
    r = run_law(get_law(law_name), planted_target(planted), dtype, PROFILE, shrink=False)
    assert r.status == "fail", f"{law_name} did not catch {planted.name} ({planted.doc}) in {dtype}: {r.status}"
    assert r.counterexample is not None and r.replay.startswith("cgconform replay ")


def test_planted_bugs_name_real_laws_and_ids():
    from cgconform.properties import LAWS, all_laws
    from cgconform.spec import get

    all_laws()
    for p in all_planted():
        get(p.id)
        assert p.catches, p.name
        for law in p.catches:
            assert law in LAWS, f"{p.name} names unknown law {law}"
            assert p.id in LAWS[law].ids, f"{p.name} breaks {p.id}, which {law} does not check"


def _planted(name):
    return next(p for p in all_planted() if p.name == name)


@pytest.mark.parametrize("ratio,error,magnitude,severity", [
    (0.5, 1e-16, 1.0, "within the bound"), (1.0, 1e-16, 1.0, "within the bound"), (3.0, 1e-15, 1.0, "up to 10x"),
    (10.5, 1e-14, 1.0, "up to 1e3x"), (2e3, 1e-12, 1.0, "beyond 1e3x"), (1e13, 2e-3, 0.5, "wrong answer"),
    (1e13, 2e-3, 10.0, "beyond 1e3x"),  # relative above 1: 2e-4 of 10 is not yet wrong
    (None, None, None, "beyond 1e3x"),  # a yes/no law: its bound is 0
    (math.inf, None, None, "wrong answer")])
def test_severity_classes(ratio, error, magnitude, severity):
    assert severity_of(ratio, error, magnitude) == severity


def test_a_law_reports_its_worst_case_not_its_first():
    """Mild (a few times the bound) on ordinary rotations, another rotation at half-turns:
    run to its first failure, the law sees only the mild error; run in full, it reports the
    half-turn as a wrong answer, and its counterexample, shrunk, stays a wrong answer."""
    law = get_law("rotvec.from_matrix:accuracy")
    target = planted_target(_planted("rotvec_from_matrix_mild_then_wrong_at_half_turns"))
    first = run_law(law, target, "float64", PROFILE, shrink=False)
    assert first.status == "fail" and first.severity == "up to 10x", first.message
    r = run_law(law, target, "float64", PROFILE)
    assert r.status == "fail" and r.severity == "wrong answer" and float(r.worst) > 1e3, r.message
    assert r.failures > 1 and r.examples >= r.failures
    R = case_from_json(r.worst_case["inputs"])["R"]
    assert abs(sum(X.fractions_of(np.diagonal(R))) + 1) <= 1e-9, "the worst case is a half-turn (tr R = -1)"
    with pytest.raises(Violation) as again:  # judged again, the shrunk case is in the worst case's class
        law.check(target, case_from_json(r.counterexample))
    assert again.value.severity == "wrong answer"
    assert r.to_json()["severity"] == "wrong answer" and r.replay.startswith("cgconform replay ")


def test_a_pass_reports_its_worst_ratio_and_class():
    from cgconform.properties.target import ImplTarget

    r = run_law(get_law("rotvec.from_matrix:accuracy"), ImplTarget("numpy"), "float64", PROFILE)
    assert r.status == "pass" and r.severity == "within the bound" and 0 < float(r.worst) <= 1


def test_generation_climbs_toward_the_worst_case(monkeypatch):
    """A target whose error is a narrow peak (a Lorentzian of width 100 at 123456.75 in one input
    drawn from [0, 1e6]: twice the bound at its top, below a tenth of it 300 away). The thorough
    profile climbs (Hypothesis's targeted phase, fed each case's ratio) to the top and fails;
    the same draws without the phase see only its foot (0.60 with the pinned Hypothesis)."""
    import cgconform.properties.runner as RN
    from hypothesis import strategies as st

    from cgconform.properties.law import Law
    from cgconform.properties.target import ImplTarget

    def ratio(x):
        return 2 / (1 + ((x - 123456.75) / 100) ** 2)

    def check(target, case):
        r = ratio(float(case["P"][0]))
        if r > 1:
            raise Violation(f"ratio {r}", r)
        return r

    probe = Law("euclid.norm:climb_probe", ("euclid.norm",),
                lambda dt: st.builds(lambda x: {"P": np.array([x, 0.0, 0.0])}, st.floats(0, 1e6)), check, "a peak")
    assert "thorough" in RN.CLIMBING
    climbed = run_law(probe, ImplTarget("numpy"), "float64", "thorough")
    assert climbed.status == "fail" and float(climbed.worst) > 1.9, climbed.message
    monkeypatch.setattr(RN, "CLIMBING", ())
    flat = run_law(probe, ImplTarget("numpy"), "float64", "thorough")
    assert flat.status == "pass" and float(flat.worst) < 1, flat.message
