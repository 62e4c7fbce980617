"""The built-in adapters (crosscheck/adapters) under `cgconform check`: each loads on the pinned
versions, reports its version, and gives JSON of the documented shape with exit codes that agree
with it; the planted-bug adapters (tests/targets/planted_adapters.py: a correct adapter with one
deliberate bug each) are each caught, while the correct adapter passes the same law."""
import json
import subprocess
import sys

import pytest

from cgconform.crosscheck.targets import ADAPTERS

from .targets.planted_adapters import PLANTED

REPO = __file__.rsplit("/tests/", 1)[0]
FIELDS = {"id", "law", "status", "worst", "bound", "counterexample", "replay"}
# one cheap ID per adapter, so that all of them run in make test; `cgconform run` checks them all
PROBE = ("rotvec.to_matrix", "quat.to_matrix", "euler.to_matrix")


def cli(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", *args], capture_output=True,
                          text=True, cwd=REPO, timeout=timeout)


def check_json(tmp_path, target, fid, *extra):
    out = tmp_path / "r.json"
    r = cli("check", "--target", target, "--id", fid, "--profile", "quick", "--dtype", "float64",
            "--json", str(out), "--quiet", *extra)
    assert r.returncode in (0, 1), r.stdout + r.stderr
    (t,) = json.loads(out.read_text())["targets"]
    return r.returncode, t


@pytest.fixture(scope="module")
def described():
    r = cli("targets", "--json", "-")
    assert r.returncode == 0, r.stderr
    return {row["name"]: row for row in json.loads(r.stdout)}


def test_targets_lists_every_adapter_with_version_and_conventions(described):
    for name in list(ADAPTERS) + ["impl-numpy", "impl-jax", "impl-torch"]:
        row = described[name]
        assert row["status"] == "available", row  # every adapter's library is pinned and installed
        assert row["version"] and row["conventions"] and row["ids"], row


def test_targets_lists_the_variants(described):
    # (the same `targets --json` run as above: it starts every target's worker, which takes a while)
    pytest.importorskip("pytransform3d.batch_rotations")
    assert "batch" in described["pytransform3d"]["variants"]
    v = described["pytransform3d[batch]"]
    assert v["status"] == "available" and v["variant_of"] == "pytransform3d" and "quat.to_matrix" in v["ids"]
    names = list(described)
    assert names.index("pytransform3d[batch]") == names.index("pytransform3d") + 1


@pytest.mark.parametrize("name", sorted(ADAPTERS))
def test_adapter_check_json_and_exit_code(tmp_path, described, name):
    fid = next(i for i in PROBE if i in described[name]["ids"])
    code, t = check_json(tmp_path, name, fid)
    assert t["status"] == "checked" and t["name"] == name and t["version"] == described[name]["version"]
    assert t["results"], t
    for x in t["results"]:
        assert FIELDS <= set(x) and x["status"] in ("pass", "fail", "error", "skip"), x
        if x["status"] in ("fail", "error") and x["counterexample"]:
            assert x["replay"].startswith(f"cgconform replay {x['law']} --target {name} --case "), x
        if x["status"] == "pass" and x["ratio"] is not None:
            assert x["ratio"] <= 1 and x["worst"] <= x["bound"], x
    bad = any(x["status"] in ("fail", "error") for x in t["results"])
    assert code == (1 if bad else 0)
    if described[name]["autodiff"] and fid == "rotvec.to_matrix":
        assert any(x["law"] == "rotvec.to_matrix:gradient" and x["status"] != "skip" for x in t["results"])


@pytest.mark.parametrize("planted", PLANTED, ids=lambda c: c.__name__)
def test_planted_adapter_is_caught(tmp_path, planted):
    # the law that catches it, on the planted adapter and on the same adapter without the bug, in one run
    out = tmp_path / "r.json"
    r = cli("check", "--target", f"tests.targets.planted_adapters:{planted.__name__}", "--target", "scipy",
            "--law", planted.catches, "--profile", "quick", "--dtype", "float64", "--json", str(out), "--quiet")
    assert r.returncode == 1, r.stdout + r.stderr
    bad, right = json.loads(out.read_text())["targets"]
    (x,) = bad["results"]
    assert x["law"] == planted.catches and x["status"] == "fail", x
    assert x["replay"] and x["counterexample"]
    replay = cli(*x["replay"].split(" ", 1)[1].split(" ", 4)[:4], "--case", json.dumps(x["counterexample"]))
    assert replay.returncode == 1, replay.stdout + replay.stderr  # the failure reproduces alone
    (ok,) = right["results"]
    assert ok["law"] == planted.catches and ok["status"] == "pass", ok  # the adapter without the bug passes it


def test_gradient_law_skips_a_target_whose_values_are_wrong():
    """The gradient law judges derivatives where the target's value is the oracle's; a target whose
    every value is wrong is the accuracy law's failure, and the gradient law says it judged nothing
    (a skip with the reason), neither a pass nor an error of its strategy."""
    from cgconform import impl as I
    from cgconform.properties import get_law, run_law

    from cgconform.properties.planted import Planted, planted_target

    def off_by_one(r):
        return I.IMPLS["rotvec.to_matrix"](r=r) + 1

    p = Planted("off-by-one", "rotvec.to_matrix", off_by_one, ("rotvec.to_matrix:accuracy",), "", backend="torch")
    t = planted_target(p)
    assert run_law(get_law("rotvec.to_matrix:accuracy"), t, "float64", "quick", shrink=False).status == "fail"
    r = run_law(get_law("rotvec.to_matrix:gradient"), t, "float64", "quick", shrink=False)
    assert r.status == "skip" and "no case judged" in r.message, (r.status, r.message)
