"""`cgconform bench --suite`: the sampler files each sample under the right share, and a run that
judged nothing is no measurement. (Its figures are measured in docs/speed.md, never asserted.)"""
import json
import subprocess
import sys

import numpy as np

from cgconform.crosscheck import bench_suite as B
from cgconform.properties.law import Law
from cgconform.properties.runner import run_once
from cgconform.properties.target import ImplTarget, OverrideTarget


def _frames():
    """A frame captured inside a target's op, one inside a law's body, one outside both."""
    seen = {}

    def op(q):
        seen["target"] = sys._getframe()
        return ImplTarget("numpy").call("quat.conjugate", q=q)

    target = OverrideTarget(ImplTarget("numpy"), {"quat.conjugate": op}, "spy")

    def check(t, case):
        seen["judge"] = sys._getframe()
        t.call("quat.conjugate", **case)

    law = Law("quat.conjugate:spy", ("quat.conjugate",), None, check, "")
    run_once(law, target, {"q": np.array([1.0, 0, 0, 0])})
    seen["hypothesis"] = sys._getframe()
    return seen


def test_each_sample_goes_to_its_share():
    spec = B._spec_dir()
    for share, frame in _frames().items():
        assert B.classify(frame, spec) == share


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", "bench", "--suite", *args],
                          capture_output=True, text=True, timeout=600)


def test_a_suite_run_reports_cases_and_shares(tmp_path):
    out = tmp_path / "suite.json"
    r = _cli("--target", "impl-numpy", "--id", "quat.to_matrix", "--json", str(out))
    assert r.returncode == 0, r.stderr
    (row,) = json.loads(out.read_text())
    assert row["target"] == "impl-numpy" and row["cases"] > 0 and row["law_runs"] > 0
    shares = row["shares"]
    assert abs(sum(shares.values()) - 1) < 1e-9
    assert shares["oracle"] > 0 and shares["target"] > 0  # quat.to_matrix's oracle is mpmath's; impl is called
    assert "| impl-numpy |" in r.stdout


def test_a_suite_run_that_judged_nothing_exits_2():
    r = _cli("--target", "scipy", "--id", "bezier.cubic")  # scipy has no Bezier curves
    assert r.returncode == 2, (r.stdout, r.stderr)
