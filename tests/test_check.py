"""`cgconform check`: exit codes, JSON and JUnit, user targets by import path, and isolation: a
target that crashes or hangs is recorded as an error with its input, and the run goes on."""
import json
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from .targets.unloadable import fake_site

REPO = __file__.rsplit("/tests/", 1)[0]


def check(*args, timeout=600, env=None):
    return subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", "check", *args], capture_output=True,
                          text=True, cwd=REPO, timeout=timeout, env=env)


def test_impl_passes_with_json_and_junit(tmp_path):
    r = check("--target", "impl-numpy", "--id", "euclid.norm", "--profile", "quick",
              "--json", str(tmp_path / "r.json"), "--junit", str(tmp_path / "r.xml"))
    assert r.returncode == 0, r.stderr
    data = json.loads((tmp_path / "r.json").read_text())
    (t,) = data["targets"]
    assert t["name"] == "impl-numpy" and t["version"] and t["status"] == "checked"
    assert {x["law"] for x in t["results"]} >= {"euclid.norm:accuracy"}
    for x in t["results"]:
        assert {"id", "law", "status", "worst", "bound", "counterexample", "replay"} <= set(x)
        assert x["status"] == "pass" and "euclid.norm" in x["ids"] and x["id"] == x["ids"][0]
    suite = ET.parse(tmp_path / "r.xml").getroot().find("testsuite")
    assert suite.get("name") == "impl-numpy" and suite.get("failures") == "0"
    assert len(suite.findall("testcase")) == len(t["results"])


def test_user_target_by_import_path_fails_with_replay(tmp_path):
    """The naive sum of squares overflows for huge vectors: a violation, exit 1, with a replay
    command that reproduces it alone."""
    r = check("--target", "tests.targets:UserNorm", "--id", "euclid.norm", "--profile", "quick",
              "--json", str(tmp_path / "r.json"))
    assert r.returncode == 1, r.stdout + r.stderr
    (t,) = json.loads((tmp_path / "r.json").read_text())["targets"]
    assert t["name"] == "user-norm" and t["version"] == "0.1"
    failed = [x for x in t["results"] if x["status"] == "fail"]
    assert failed and all(x["counterexample"] and x["replay"] for x in failed)
    assert "--target tests.targets:UserNorm" in failed[0]["replay"]
    replay = subprocess.run(failed[0]["replay"].replace("cgconform", f"{sys.executable} -m cgconform.crosscheck.cli",
                                                        1),
                            shell=True, capture_output=True, text=True, cwd=REPO, executable="/bin/bash")
    assert replay.returncode == 1 and replay.stdout.startswith("FAIL"), replay.stdout + replay.stderr


def test_a_crash_is_an_error_with_its_input_and_the_run_goes_on(tmp_path):
    r = check("--target", "tests.targets:CrashOnZero", "--id", "euclid.norm", "--id", "euclid.dot",
              "--profile", "quick", "--dtype", "float32", "--json", str(tmp_path / "r.json"))
    assert r.returncode == 1
    (t,) = json.loads((tmp_path / "r.json").read_text())["targets"]
    crashed = [x for x in t["results"] if x["status"] == "error"]
    assert crashed and all("died" in x["message"] for x in crashed)
    assert all(0.0 in [float(v) for v in x["counterexample"]["P"]["value"]] for x in crashed)
    # the laws after a crash still ran, in a new process
    assert any(x["status"] == "pass" and x["law"].startswith("euclid.dot") for x in t["results"])


def test_a_hang_times_out_with_its_input(tmp_path):
    r = check("--target", "tests.targets:HangOnNegative", "--law", "euclid.norm:accuracy", "--profile", "quick",
              "--dtype", "float64", "--timeout", "6", "--json", str(tmp_path / "r.json"))
    assert r.returncode == 1
    (t,) = json.loads((tmp_path / "r.json").read_text())["targets"]
    hung = [x for x in t["results"] if x["status"] == "error"]
    assert hung and all("timed out" in x["message"] for x in hung)
    assert all(float(x["counterexample"]["P"]["value"][0]) < 0 for x in hung)


def test_unknown_target_is_a_usage_error():
    r = check("--target", "no-such-target")
    assert r.returncode == 2 and "unknown target" in r.stderr


def test_unloadable_targets_are_reported(tmp_path):
    """An adapter that raises while it starts is not checked: the gate is broken (exit 2), though the
    other target passes."""
    r = check("--target", "tests.targets:broken_factory", "--target", "impl-numpy", "--id", "euclid.dot",
              "--profile", "quick", "--json", str(tmp_path / "r.json"))
    data = json.loads((tmp_path / "r.json").read_text())["targets"]
    assert data[0]["status"] == "error" and "cannot start" in data[0]["reason"]
    assert data[1]["status"] == "checked" and all(x["status"] == "pass" for x in data[1]["results"])
    assert r.returncode == 2 and "not checked" in r.stderr and "cannot start" in r.stderr, r.stderr


def test_installed_library_whose_import_raises_exits_2_and_says_so(tmp_path):
    """fakelib is installed (its distribution is there) but its import raises: exit 2 with the last
    line of the exception and the version, never "not installed", never exit 0. The same adapter
    without fakelib on the path is "not installed"."""
    sel = ["--target", "tests.targets.unloadable:FakeLib", "--id", "euclid.norm", "--profile", "quick"]
    r = check(*sel, "--json", str(tmp_path / "r.json"), "--junit", str(tmp_path / "r.xml"), env=fake_site(tmp_path))
    assert r.returncode == 2, r.stdout + r.stderr
    assert "installed, but its import raised: ImportError: No module named 'numpy.lib.arraysetops' (fakelib 1.0)" \
        in r.stderr and "not installed" not in r.stderr, r.stderr
    (t,) = json.loads((tmp_path / "r.json").read_text())["targets"]
    assert (t["status"], t["kind"]) == ("skipped", "import-error")
    (case,) = ET.parse(tmp_path / "r.xml").getroot().iter("testcase")
    assert case.get("name") == "load" and case.find("error") is not None  # an error in CI's view, not a skip

    r = check(*sel, "--json", str(tmp_path / "r.json"))  # fakelib not on the path
    assert r.returncode == 2 and "not checked: not installed: 'fakelib'" in r.stderr, r.stderr
    (t,) = json.loads((tmp_path / "r.json").read_text())["targets"]
    assert t["kind"] == "not-installed"


@pytest.mark.parametrize("target, kind, said", [
    ("tests.targets.unloadable:Absent", "not-installed", "not installed: 'no-such-library-cgconform'"),
    ("tests.targets.missing:NotInstalled", "not-installed", "not installed: 'no_such_library_cgconform'"),
    # the user's module imports fakedep, which is installed and imports a module that is not
    ("tests.targets.fakedep_user:UsesFakedep", "import-error",
     "installed, but its import raised: ModuleNotFoundError: No module named 'no_such_dependency_cgconform'"),
])
def test_a_target_that_cannot_load_exits_2_with_why(tmp_path, target, kind, said):
    r = check("--target", target, "--target", "tests.targets:UserNorm", "--id", "euclid.norm", "--profile", "quick",
              "--json", str(tmp_path / "r.json"), env=fake_site(tmp_path))
    # UserNorm fails (exit 1 alone); the target that did not load makes the gate broken, which comes first
    assert r.returncode == 2, r.stdout + r.stderr
    assert said in r.stderr, r.stderr
    assert ("not installed" in r.stderr) == (kind == "not-installed"), r.stderr
    first, other = json.loads((tmp_path / "r.json").read_text())["targets"]
    assert (first["status"], first["kind"]) == ("skipped", kind)
    assert any(x["status"] == "fail" for x in other["results"])


def test_a_check_that_judges_nothing_exits_2():
    """An --id the target lacks (no law applies), and a dtype the library does not compute in (every
    law skipped): nothing was judged, exit 2 with why; the same target judging something passes."""
    r = check("--target", "tests.targets:UserNorm", "--id", "euclid.dot", "--profile", "quick")
    assert r.returncode == 2 and "user-norm: nothing judged: no law runs apply" in r.stderr, r.stderr
    sel = ["--target", "scipy", "--id", "rotation.x", "--profile", "quick"]
    r = check(*sel, "--dtype", "float32")
    assert r.returncode == 2 and "scipy: nothing judged: all" in r.stderr and "float64 only" in r.stderr, r.stderr
    r = check(*sel, "--dtype", "float64")
    assert r.returncode in (0, 1) and "nothing judged" not in r.stderr, r.stderr


def test_junit_holds_any_message_and_counts_each_kind():
    """JUnit through ElementTree: a library's message with control characters and markup still makes
    well-formed XML, and the counts say what happened (a failure, an error, a skip, a target that
    did not load)."""
    from cgconform.crosscheck.check import TargetReport, junit_xml

    msg = "got <nan> & \x00\x1b[31mred\x1b[0m"
    rows = [{"law": "quat.mul:accuracy", "dtype": "float64", "status": "fail", "message": msg, "replay": "cgconform x"},
            {"law": "quat.mul:nan", "dtype": "float64", "status": "error", "message": "crashed"},
            {"law": "quat.mul:rejects", "dtype": "float32", "status": "skip", "message": "float64 only"},
            {"law": "quat.mul:seed_examples", "dtype": "float64", "status": "pass", "message": ""}]
    xml = junit_xml([TargetReport("lib", results=rows), TargetReport("gone", status="error", reason="not <installed>")])
    lib, gone = ET.fromstring(xml.split("\n", 1)[1]).iter("testsuite")
    assert (lib.get("tests"), lib.get("failures"), lib.get("errors"), lib.get("skipped")) == ("4", "1", "1", "1")
    (failure,) = lib.iter("failure")
    assert failure.text.startswith("got <nan> & \ufffd\ufffd[31mred") and failure.text.endswith("replay: cgconform x")
    assert gone.get("errors") == "1" and next(gone.iter("error")).get("message") == "not <installed>"


def test_law_runs_only_the_laws_named_and_an_unknown_name_is_a_usage_error(tmp_path):
    r = check("--target", "impl-numpy", "--law", "euclid.norm:accuracy", "--law", "euclid.dot:accuracy",
              "--profile", "quick", "--json", str(tmp_path / "r.json"))
    assert r.returncode == 0, r.stderr
    (t,) = json.loads((tmp_path / "r.json").read_text())["targets"]
    assert sorted((x["law"], x["dtype"]) for x in t["results"]) == [
        (law, d) for law in ("euclid.dot:accuracy", "euclid.norm:accuracy") for d in ("float32", "float64")]
    r = check("--target", "impl-numpy", "--law", "euclid.norm:no_such_law")
    assert r.returncode == 2 and "--law euclid.norm:no_such_law: no law has that name" in r.stderr, r.stderr
    # with --id, only the laws named among that ID's: none here, so nothing was judged
    r = check("--target", "impl-numpy", "--law", "euclid.norm:accuracy", "--id", "euclid.dot", "--profile", "quick")
    assert r.returncode == 2 and "nothing judged" in r.stderr, r.stderr


def test_workers_share_the_law_runs_and_the_results_do_not_change(monkeypatch):
    """A target's law runs spread over several worker processes (check --workers) give the results
    of one process, in the laws' order; a crash in one worker is recorded with its input there and
    that worker starts anew, as with one."""
    from cgconform.crosscheck import check as C
    from cgconform.properties import all_laws

    laws = [l for l in all_laws() if set(l.ids) <= {"euclid.norm", "euclid.dot"}]
    monkeypatch.setattr(C, "LAW_RUNS_PER_WORKER", 1)  # two processes even for this handful of law runs
    one = C.check_target("tests.targets:CrashOnZero", laws, ["float32"], "quick", workers=1)
    seen = []
    two = C.check_target("tests.targets:CrashOnZero", laws, ["float32"], "quick", workers=2,
                         progress=lambda done, total, law, dtype, result=None: seen.append((done, result is None)))
    import re

    def timeless(results):  # a crash's message says how long the process lived
        return [dict(x, message=re.sub(r"after [0-9.]+ s", "after T s", x.get("message") or "")) for x in results]

    assert timeless(one.results) == timeless(two.results) and len(one.results) >= 4
    assert [x["law"] for x in two.results] == [l.name for l in laws if "float32" in l.dtypes]  # the laws' order
    assert any(x["status"] == "error" and "died" in x["message"] for x in two.results)
    dones = [d for d, _ in seen]
    assert dones == sorted(dones) and dones[-1] == len(two.results)  # the bar counts on, never back
    assert sum(1 for _, before in seen if before) == len(two.results)


def test_an_error_in_another_workers_thread_is_raised_not_dropped(monkeypatch):
    """If the thread serving a second worker fails (a bug of the suite, not of the target), check_target
    raises it: a report with that worker's law runs missing would look complete."""
    import time

    from cgconform.crosscheck import check as C
    from cgconform.properties import all_laws

    laws = [l for l in all_laws() if l.ids == ("euclid.dot",)]
    monkeypatch.setattr(C, "LAW_RUNS_PER_WORKER", 1)
    made, ask = [], C._Session.ask
    init = C._Session.__init__

    def record(self, *a, **k):
        made.append(self)
        init(self, *a, **k)

    def ask_or_fail(self, request):
        if self is not made[0]:
            raise RuntimeError("the second worker's thread failed")
        time.sleep(0.5)  # the first worker is slow, so the second takes law runs
        return ask(self, request)

    monkeypatch.setattr(C._Session, "__init__", record)
    monkeypatch.setattr(C._Session, "ask", ask_or_fail)
    with pytest.raises(RuntimeError, match="second worker"):
        C.check_target("impl-numpy", laws, ["float64"], "quick", workers=2)
