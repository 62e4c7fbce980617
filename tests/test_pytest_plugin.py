"""The pytest plugin (crosscheck/pytest_plugin.py, entry point pytest11): a library's own pytest run
collects the suite's laws on its adapter; failures show the worst case and the replay command; a
known deviation is a strict xfail. Each run is a separate pytest process in an empty folder (so it
collects nothing of this repository's tests), with the repository on the path for the planted
adapter."""
import importlib.metadata
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PLANTED = "tests.targets.planted_adapters:XyzwSwap"  # scipy's adapter with [w, x, y, z] not converted


def _pytest(tmp_path, *args):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), str(tmp_path)]))
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-rA", "-p", "no:cacheprovider", *args],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)


def _outcomes(stdout: str) -> dict:
    """nodeid -> PASSED / FAILED / XFAIL, from the short summary (-rA)."""
    out = {}
    for line in stdout.splitlines():
        word, _, rest = line.partition(" ")
        if word in ("PASSED", "FAILED", "XFAIL", "XPASS"):
            out[rest.split(" - ")[0].strip()] = word
    return out


def test_the_plugin_is_registered_for_pytest():
    eps = importlib.metadata.entry_points(group="pytest11")
    assert any(ep.name == "cgconform" and ep.value == "cgconform.crosscheck.pytest_plugin" for ep in eps)


def test_a_planted_adapter_fails_at_its_worst_case_and_a_known_deviation_is_a_strict_xfail(tmp_path):
    known = tmp_path / "known.json"
    known.write_text(json.dumps({"target": "planted-xyzw-swap", "deviations": [
        {"law": "quat.to_matrix:accuracy", "dtype": "float64", "reason": "the swap, accepted"},
        {"law": "quat.to_matrix:sign_invariant", "reason": "a law the swap passes"}]}))
    r = _pytest(tmp_path, "--cgconform-target", PLANTED, "--cgconform-id", "quat.to_matrix",
                "--cgconform-known", str(known))
    assert r.returncode == 1, r.stdout + r.stderr
    got = _outcomes(r.stdout)
    item = "cgconform[planted-xyzw-swap]::quat.to_matrix:{}[float64]".format
    assert got[item("accuracy")] == "XFAIL"  # known, and still failing
    assert got[item("sign_invariant")] == "FAILED" and "[XPASS(strict)] a law the swap passes" in r.stdout
    assert got[item("composition")] == "FAILED" and got[item("batches")] == "PASSED"
    # the failure's report: severity and ratio, the worst case, the replay command
    assert "quat.to_matrix:composition [float64] on planted-xyzw-swap: wrong answer" in r.stdout
    assert "worst case: R(pq) vs R(p) R(q)" in r.stdout
    assert "replay: cgconform replay quat.to_matrix:composition --target planted-xyzw-swap --case" in r.stdout


STRINGS = """
import numpy as np
from cgconform.properties import Target


class Strings(Target):  # answers strings: the nan law's own arithmetic then raises (an error, no verdict)
    name = "strings"

    def ops(self):
        return {"quat.conjugate": lambda q: np.array(["a", "b", "c", "d"])}
"""


def test_a_law_the_suite_could_not_judge_is_never_the_known_deviation(tmp_path):
    (tmp_path / "strtarget.py").write_text(STRINGS)
    known = tmp_path / "known.json"
    known.write_text(json.dumps({"deviations": [{"law": "quat.conjugate:nan", "reason": "a failure, accepted"}]}))
    r = _pytest(tmp_path, "--cgconform-target", "strtarget:Strings", "--cgconform-id", "quat.conjugate",
                "--cgconform-known", str(known))
    got = _outcomes(r.stdout)
    assert got["cgconform[strings]::quat.conjugate:nan[float64]"] == "FAILED", r.stdout
    assert "could not be judged" in r.stdout


def test_impl_passes_as_items_named_as_check_names_its_results(tmp_path):
    r = _pytest(tmp_path, "--cgconform-target", "impl-numpy", "--cgconform-id", "quat.conjugate")
    assert r.returncode == 0, r.stdout + r.stderr
    got = _outcomes(r.stdout)
    assert got["cgconform[impl-numpy]::quat.conjugate:accuracy[float32]"] == "PASSED"
    assert got["cgconform[impl-numpy]::quat.conjugate:accuracy[float64]"] == "PASSED"


def test_without_a_target_the_plugin_adds_nothing_and_a_bad_target_is_a_usage_error(tmp_path):
    r = _pytest(tmp_path)
    assert r.returncode == 5, r.stdout + r.stderr  # no tests collected
    r = _pytest(tmp_path, "--cgconform-target", "no-such-library")
    assert r.returncode == 4 and "--cgconform-target no-such-library: unknown target" in r.stderr, r.stderr
    r = _pytest(tmp_path, "--cgconform-target", "impl-numpy", "--cgconform-id", "quat.nonsense")
    assert r.returncode == 4 and "--cgconform-id" in r.stderr, r.stderr
