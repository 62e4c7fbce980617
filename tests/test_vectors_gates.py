"""`vectors check`, `record` and `diff` as CI gates: each target in its own process (a segfault or a
hang is an error naming the test it happened on, and the run goes on), and exit 2 whenever the gate
checked nothing."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cgconform.crosscheck import vectors as V

from .targets.unloadable import fake_site

ROOT = Path(__file__).resolve().parents[1]
VEC = ROOT / "vectors"


def cli(*args, timeout=900, env=None):
    return subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=ROOT, timeout=timeout, env=env)


def groups(fid):
    return json.loads((VEC / f"{fid}.json").read_text())["testGroups"]


def tcids(group, where):
    """The group's tcIds whose input P satisfies ``where`` (in file order)."""
    return [t["tcId"] for t in group["tests"] if where(np.array([V.unnum(x) for x in t["inputs"]["P"]]))]


def results(path):
    (t,) = json.loads(Path(path).read_text())["targets"]
    return t, {(x["law"], x["dtype"]): x for x in t["results"]}


def origin(P):
    return bool(np.all(P == 0) and not np.any(np.signbit(P)))


# --- each target in its own process ----------------------------------------------------------------

def test_a_crash_names_its_test_and_the_group_and_the_run_go_on(tmp_path):
    """CrashOnOrigin dies on the zero vector, one test per accuracy group: that group is an error naming
    the tcId, its other tests are judged in a new process, the later groups too; the replay command
    reproduces the crash on that one test."""
    out = tmp_path / "r.json"
    r = cli("vectors", "check", "--target", "tests.targets:CrashOnOrigin", "--id", "euclid.norm", "--json", out)
    assert r.returncode == 1, r.stdout + r.stderr
    _, res = results(out)
    crashed = 0
    for g in groups("euclid.norm"):
        x = res[(g["law"], g["dtype"])]
        dead = tcids(g, origin)
        if not dead:
            assert x["status"] in ("pass", "fail") and x["examples"] > 0, x  # judged, after the crashes
            continue
        crashed += 1
        (tc,) = dead
        assert x["status"] == "error" and f"tcId {tc}: the target process died" in x["message"], x
        assert x["message"].startswith(f"euclid.norm:accuracy [{g['dtype']}]: "), x["message"]
        assert x["counterexample"]["tcId"] == tc and tc in x["failing"]
        assert x["examples"] == len(g["tests"]) - 1  # every other test of the group was judged
        replay = x["replay"].split()
        assert replay[:3] == ["cgconform", "vectors", "check"] and replay[-2:] == ["--tc", str(tc)]
        again = cli(*replay[1:], "--quiet")
        assert again.returncode == 1 and f"tcId {tc}: the target process died" in again.stdout, again.stdout
    assert crashed == 2  # one in each dtype's accuracy group


def test_a_target_crashing_on_many_tests_gives_the_group_up_after_three(tmp_path):
    out = tmp_path / "r.json"
    r = cli("vectors", "check", "--target", "tests.targets:CrashOnZero", "--id", "euclid.norm", "--dtype", "float32",
            "--json", out)
    assert r.returncode == 1, r.stdout + r.stderr
    _, res = results(out)
    g = next(g for g in groups("euclid.norm") if g["law"] == "euclid.norm:accuracy" and g["dtype"] == "float32")
    zeros = tcids(g, lambda P: bool(np.any(P == 0)))
    assert len(zeros) > 3
    x = res[("euclid.norm:accuracy", "float32")]
    assert x["status"] == "error" and x["failing"] == zeros[:3], x  # the first three crashes, in order
    assert f"; {len(g['tests']) - 3} other tests not run" in x["message"], x["message"]


def test_a_hang_times_out_naming_its_test_and_the_run_goes_on(tmp_path):
    out = tmp_path / "r.json"
    r = cli("vectors", "check", "--target", "tests.targets:HangOnNegative", "--id", "euclid.norm", "--dtype", "float64",
            "--timeout", "3", "--json", out)
    assert r.returncode == 1, r.stdout + r.stderr
    _, res = results(out)
    for g in groups("euclid.norm"):
        if g["dtype"] != "float64":
            continue
        x = res[(g["law"], g["dtype"])]
        hung = tcids(g, lambda P: P.reshape(-1)[0] < 0)
        if not hung:
            assert x["status"] == "pass" and x["examples"] > 0, x
            continue
        assert x["status"] == "error" and x["failing"] == hung[:3], x
        assert f"tcId {hung[0]}: timed out after 3 s" in x["message"], x["message"]


def test_record_and_diff_run_in_the_worker_and_a_crash_is_a_regression(tmp_path):
    """record of UserNorm, then diff against CrashOnOrigin: the crashing tests were passing, so they are
    regressions (newly failing), never tests silently gone; the target's own record diffs clean."""
    rec, out = tmp_path / "user.json", tmp_path / "d.json"
    assert cli("record", "--target", "tests.targets:UserNorm", "--id", "euclid.norm", "--out", rec).returncode == 0
    r = cli("diff", rec, "--target", "tests.targets:CrashOnOrigin", "--json", out)
    assert r.returncode == 1, r.stdout + r.stderr
    d = json.loads(out.read_text())
    dead = {f"euclid.norm#{tc}" for g in groups("euclid.norm") for tc in tcids(g, origin)}
    assert {row["case"] for row in d["newlyFailing"]} == dead and not d["removed"], d
    assert all(row["after"]["ratio"] == "Infinity" and "the target process died" in row["after"]["answer"]
               for row in d["newlyFailing"]), d["newlyFailing"]
    rec2 = tmp_path / "crash.json"
    assert cli("record", "--target", "tests.targets:CrashOnOrigin", "--id", "euclid.norm", "--out", rec2).returncode == 0
    cases = json.loads(rec2.read_text())["cases"]
    assert {k for k, c in cases.items() if c["status"] == "fail" and c["ratio"] == "Infinity"} >= dead
    assert sum(c["status"] == "pass" for c in cases.values()) > 0
    r = cli("diff", rec2, "--target", "tests.targets:CrashOnOrigin")
    assert r.returncode == 0 and "0 regressions" in r.stdout, r.stdout + r.stderr


@pytest.mark.filterwarnings("ignore::UserWarning")  # scipy warns at the gimbal lock, as documented
def test_in_process_and_worker_results_agree(tmp_path):
    """The command's results (worker process) are vectors.check's (in process), group by group."""
    from cgconform.crosscheck.targets import make_target

    out = tmp_path / "r.json"
    ids = ["quat.to_matrix", "euler.from_matrix"]
    r = cli("vectors", "check", "--target", "scipy", *[a for i in ids for a in ("--id", i)], "--json", out, "--quiet")
    assert r.returncode in (0, 1), r.stderr
    _, res = results(out)
    here = V.check(make_target("scipy"), V.load(VEC, ids))
    assert len(here) == len(res)
    for x in here:
        y = res[(x.law, x.dtype)]
        assert (x.status, x.examples, x.failing) == (y["status"], y["examples"], y["failing"]), (x, y)
        assert (x.worst is None) == (y["ratio"] is None)
        if x.worst is not None:
            assert math.isclose(float(x.worst), float(y["ratio"])) or float(x.worst) == math.inf


# --- exit 2: the gate checked nothing -------------------------------------------------------------

@pytest.mark.parametrize("cmd", ["vectors check", "record", "diff"])
def test_a_target_that_does_not_load_exits_2_with_why(tmp_path, cmd):
    rec = tmp_path / "rec.json"
    assert cli("record", "--target", "tests.targets:UserNorm", "--id", "euclid.norm", "--out", rec).returncode == 0
    args = {"vectors check": ["vectors", "check", "--id", "euclid.norm"], "record": ["record", "--out", tmp_path / "o.json"],
            "diff": ["diff", rec]}[cmd]
    env = fake_site(tmp_path)
    r = cli(*args, "--target", "tests.targets.unloadable:FakeLib", env=env)
    assert r.returncode == 2, r.stdout + r.stderr
    assert f"cgconform {cmd}: tests.targets.unloadable:FakeLib: not checked: installed, but its import raised: " \
           "ImportError: No module named 'numpy.lib.arraysetops' (fakelib 1.0)" in r.stderr, r.stderr
    r = cli(*args, "--target", "tests.targets.unloadable:Absent", env=env)
    assert r.returncode == 2 and "not checked: not installed: 'no-such-library-cgconform'" in r.stderr, r.stderr
    assert not (tmp_path / "o.json").exists()


def test_a_vectors_check_that_judges_nothing_exits_2(tmp_path):
    """An ID the target lacks, a dtype it does not compute in, a tcId no group has: nothing judged, exit 2
    (and with another target that fails, still 2: the broken gate comes first)."""
    r = cli("vectors", "check", "--target", "tests.targets:UserNorm", "--id", "euclid.dot", "--quiet")
    n = len(groups("euclid.dot"))
    assert r.returncode == 2 and f"user-norm: nothing judged: all {n} groups skipped (target lacks euclid.dot" in r.stderr, \
        r.stderr
    r = cli("vectors", "check", "--target", "scipy", "--id", "rotation.x", "--dtype", "float32", "--quiet")
    assert r.returncode == 2 and "scipy: nothing judged" in r.stderr and "float64 only" in r.stderr, r.stderr
    r = cli("vectors", "check", "--target", "tests.targets:UserNorm", "--target", "tests.targets:CrashOnOrigin",
            "--id", "euclid.norm", "--tc", "99999", "--quiet")
    assert r.returncode == 2 and r.stderr.count("nothing judged") == 2 and "no test selected" in r.stderr, r.stderr
    r = cli("vectors", "check", "--target", "tests.targets:UserNorm", "--target", "tests.targets:CrashOnOrigin",
            "--id", "euclid.dot", "--id", "euclid.norm", "--quiet")
    assert r.returncode == 1 and "nothing judged" not in r.stderr, r.stderr  # each judged its euclid.norm groups
    r = cli("record", "--target", "tests.targets:UserNorm", "--id", "euclid.dot", "--out", tmp_path / "o.json")
    assert r.returncode == 2 and "nothing judged" in r.stderr and not (tmp_path / "o.json").exists(), r.stderr
