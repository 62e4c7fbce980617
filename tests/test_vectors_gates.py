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
    assert cli("record", "--target", "tests.targets:CrashOnOrigin", "--id", "euclid.norm",
               "--out", rec2).returncode == 0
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
    args = {"vectors check": ["vectors", "check", "--id", "euclid.norm"],
            "record": ["record", "--out", tmp_path / "o.json"],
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
    assert r.returncode == 2 and (f"user-norm: nothing judged: all {n} groups skipped "
                                  "(target lacks euclid.dot") in r.stderr, \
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


# --- no vectors, malformed input files: exit 2 with the file, the JSON path and the rule -----------

def copy_of(tmp_path, fid="euclid.norm", change=None, text=None):
    """A folder holding the committed vectors file of ``fid``, changed by ``change(doc)`` or replaced by ``text``."""
    folder = tmp_path / "vec"
    folder.mkdir(exist_ok=True)
    doc = json.loads((VEC / f"{fid}.json").read_text())
    if change:
        change(doc)
    (folder / f"{fid}.json").write_text(text if text is not None else json.dumps(doc))
    return folder


def own_cache(tmp_path):
    """An environment whose validation cache is fresh (so that every file is validated here)."""
    import os

    return dict(os.environ, XDG_CACHE_HOME=str(tmp_path / "cache"))


def test_no_vectors_found_exits_2_with_the_path_and_why(tmp_path):
    (tmp_path / "empty").mkdir()
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "package.json").write_text('{"name": "not vectors"}')
    one = copy_of(tmp_path)
    cases = [
        (["--vectors", tmp_path / "none"], f"no conformance vectors in {tmp_path / 'none'}: no such folder"),
        (["--vectors", tmp_path / "empty"], f"no conformance vectors in {tmp_path / 'empty'}: it has no .json files"),
        (["--vectors", tmp_path / "other"], f"no conformance vectors in {tmp_path / 'other'}: no .json file in it is a "
                                            "cgconform-vectors file"),
        (["--vectors", one, "--id", "euclid.dot"],
         f"no conformance vectors for euclid.dot in {one}: none of its files"),
        (["--vectors", one, "--id", "euclid.norm", "--id", "quat.nope"],
         f"no conformance vectors for quat.nope in {one}: none of its files is for it (quat.nope: no such spec ID"),
    ]
    for args, said in cases:
        r = cli("vectors", "check", "--target", "impl-numpy", *args, "--quiet")
        assert r.returncode == 2 and said in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)
    rec = tmp_path / "rec.json"
    assert cli("record", "--target", "tests.targets:UserNorm", "--vectors", one, "--out", rec).returncode == 0
    for cmd in (["record", "--out", tmp_path / "o.json"], ["diff", rec]):
        r = cli(*cmd, "--target", "tests.targets:UserNorm", "--vectors", tmp_path / "other")
        assert r.returncode == 2 and f"cgconform {cmd[0]}: no conformance vectors in {tmp_path / 'other'}: no .json " \
            "file in it is a cgconform-vectors file" in r.stderr, r.stderr
    # diff: an ID asked for must have vectors; of the record's own, those still there are enough
    r = cli("diff", rec, "--target", "tests.targets:UserNorm", "--vectors", one, "--id", "euclid.dot")
    assert r.returncode == 2 and f"no conformance vectors for euclid.dot in {one}" in r.stderr, r.stderr
    r = cli("vectors", "check", "--target", "impl-numpy", "--vectors", one, "--quiet", env=own_cache(tmp_path))
    assert r.returncode == 0, r.stderr  # the copy itself is good: the failures above are the folders'


def _drop_P(doc):
    del doc["testGroups"][0]["tests"][0]["inputs"]["P"]


MALFORMED = [
    ("schema: a rule", lambda d: d["testGroups"][1]["tests"][2].update(tcId=0),
     ["$.testGroups[1].tests[2].tcId: 0 is less than the minimum of 1", "tcId/minimum"]),
    ("schema: a key", lambda d: d["testGroups"][0]["tests"][1].update(tolerence=1),
     ["$.testGroups[0].tests[1]: Additional properties are not allowed ('tolerence' was unexpected)"]),
    ("schema: a type", lambda d: d["testGroups"][0].update(dtype="float16"),
     ["$.testGroups[0].dtype: 'float16' is not one of ['float64', 'float32']"]),
    ("schemaVersion", lambda d: d.update(schemaVersion=1),
     ["$.schemaVersion: 1 is not understood: this cgconform reads 'cgconform-vectors' version 2 only"]),
    ("schema name", lambda d: d.update(schema="cgconform-vectors-ng"),
     ["$.schema: 'cgconform-vectors-ng' is not a schema name cgconform knows", "version 2 only"]),
    ("spec ID", lambda d: d.update(specId="euclid.nonesuch"),
     ["$.specId: 'euclid.nonesuch' is not a spec ID of this cgconform"]),
    ("inputs", _drop_P, ["$.testGroups[0].tests[0].inputs: has none; the inputs of euclid.norm are P"]),
]


@pytest.mark.parametrize("what, change, said", MALFORMED, ids=[m[0] for m in MALFORMED])
def test_a_malformed_vectors_file_exits_2_with_the_file_the_path_and_the_rule(tmp_path, what, change, said):
    folder = copy_of(tmp_path, change=change)
    r = cli("vectors", "check", "--target", "impl-numpy", "--vectors", folder, "--quiet", env=own_cache(tmp_path))
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stdout + r.stderr
    assert f"cgconform vectors check: vectors file {folder / 'euclid.norm.json'}: " in r.stderr, r.stderr
    assert all(s in r.stderr for s in said), r.stderr


def test_a_truncated_vectors_file_exits_2_with_line_and_column(tmp_path):
    text = (VEC / "euclid.norm.json").read_text()
    folder = copy_of(tmp_path, text=text[:len(text) // 2])
    r = cli("vectors", "check", "--target", "impl-numpy", "--vectors", folder, "--quiet")
    line = text[:len(text) // 2].count("\n") + 1
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert f"vectors file {folder / 'euclid.norm.json'}: not valid JSON (truncated?): " in r.stderr, r.stderr
    assert f" at line {line}, column " in r.stderr, r.stderr


def test_the_validation_cache_is_used_and_never_hides_a_changed_file(tmp_path, monkeypatch):
    """Once a file's bytes have validated, the schema is not run on them again; a file whose bytes change is
    validated afresh (and a malformed one is never remembered)."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    folder = copy_of(tmp_path)
    assert V.load(folder)[0]["specId"] == "euclid.norm"
    marks = list((tmp_path / "cache" / "cgconform" / "validated").iterdir())
    assert len(marks) == 1

    class Refuses:  # a validator that finds every file invalid
        def iter_errors(self, doc):
            from jsonschema import ValidationError

            yield ValidationError("refused", path=["x"])

    from cgconform.crosscheck import vectors_judge as VJ  # where the files are read and validated

    monkeypatch.setattr(VJ, "_VALIDATOR", Refuses())
    assert V.load(folder)  # the remembered bytes: not validated again
    copy_of(tmp_path, change=lambda d: d.update(generatedBy=d["generatedBy"] + " "))  # valid, other bytes
    with pytest.raises(V.VectorsError, match=r"\$\.x: refused"):
        V.load(folder)
    monkeypatch.setattr(VJ, "_VALIDATOR", None)
    copy_of(tmp_path, change=lambda d: d["testGroups"][0].update(law=7))
    with pytest.raises(V.VectorsError, match=r"\$\.testGroups\[0\]\.law: 7 is not of type 'string'"):
        V.load(folder)
    assert len(list(marks[0].parent.iterdir())) == 1  # the malformed bytes were not remembered


KNOWN = [
    ({"deviations": [], "targt": "scipy"}, "$: Additional properties are not allowed ('targt' was unexpected)"),
    ({"deviations": [{"law": "quat.to_matrix:accuracy", "reason": "r"}, {"law": "quat.to_matrix:rejects",
                                                                        "reason": "r", "tcids": [1]}]},
     "$.deviations[1]: Additional properties are not allowed ('tcids' was unexpected)"),
    ({"deviations": [{"law": 3, "reason": "r"}]}, "$.deviations[0].law: 3 is not of type 'string'"),
    ({"deviations": [{"law": "quat.to_matrix", "reason": "r"}]},
     "$.deviations[0].law: 'quat.to_matrix' is not <spec ID pattern>:<law pattern>"),
    ({"deviations": [{"law": "quat.[to:accuracy", "reason": "r"}]},
     "$.deviations[0].law: 'quat.[to:accuracy' has a '[' that no ']' closes"),
    ({"deviations": [{"law": "quat.to_matrix:acuracy", "reason": "r"}]},
     "$.deviations[0].law: 'quat.to_matrix:acuracy' matches no law of this cgconform"),
    ({"deviations": [{"law": "quat.*:accuracy", "reason": "r", "dtype": "float16"}]},
     "$.deviations[0].dtype: 'float16' is not one of ['float32', 'float64']"),
    ({"deviations": [{"law": "quat.*:accuracy", "reason": "r", "tcIds": [3, -1]}]},
     "$.deviations[0].tcIds[1]: -1 is less than the minimum of 1"),
    ({"deviations": [{"law": "quat.*:accuracy", "reason": "r", "tcIds": "3"}]},
     "$.deviations[0].tcIds: '3' is not of type 'array'"),
    ({"deviations": [{"law": "quat.*:accuracy", "reason": "r", "tcIds": [True]}]},
     "$.deviations[0].tcIds[0]: True is not of type 'integer'"),
    ({"deviations": [{"law": "quat.*:accuracy"}]}, "$.deviations[0]: 'reason' is a required property"),
    ({"deviations": [{"law": "quat.*:accuracy", "reason": ""}]}, "$.deviations[0].reason: '' should be non-empty"),
]


@pytest.mark.parametrize("content, said", KNOWN, ids=[k[1].split(":")[0] + str(i) for i, k in enumerate(KNOWN)])
def test_a_malformed_known_deviations_file_exits_2_with_the_path_and_the_rule(tmp_path, content, said):
    known = tmp_path / "known.json"
    known.write_text(json.dumps(content))
    r = cli("vectors", "check", "--target", "impl-numpy", "--id", "euclid.norm", "--known", known, "--quiet")
    assert r.returncode == 2 and f"cgconform vectors check: known-deviations file {known}: {said}" in r.stderr, r.stderr


def test_known_deviations_files_in_the_documented_form_are_read(tmp_path):
    """The form README shows (target, version, law patterns, dtype, tcIds, url) loads, for `check` too; the
    rules above hold there as well."""
    known = tmp_path / "known.json"
    known.write_text(json.dumps({"target": "impl-numpy", "version": "1", "deviations": [
        {"law": "euclid.norm:acc*", "dtype": "float64", "tcIds": [1, 2], "reason": "r", "url": "https://x.invalid"},
        {"law": "quat.*:rejects*", "reason": "r"}]}))
    r = cli("vectors", "check", "--target", "impl-numpy", "--id", "euclid.norm", "--known", known, "--quiet")
    assert r.returncode == 0 and "stale known deviation" in r.stdout, r.stdout + r.stderr
    known.write_text(json.dumps({"deviations": [{"law": "euclid.norm:[accuracy", "reason": "r"}]}))
    r = cli("check", "--target", "impl-numpy", "--id", "euclid.norm", "--known", known, "--quiet")
    assert r.returncode == 2 and "cgconform check: known-deviations file" in r.stderr and "'['" in r.stderr, r.stderr


def test_a_malformed_record_exits_2_with_the_path_and_the_rule(tmp_path):
    rec = tmp_path / "rec.json"
    assert cli("record", "--target", "tests.targets:UserNorm", "--id", "euclid.norm", "--out", rec).returncode == 0
    good = json.loads(rec.read_text())
    key = next(iter(good["cases"]))

    def changed(f):
        d = json.loads(json.dumps(good))
        f(d)
        return json.dumps(d)

    cases = [
        (changed(lambda d: d["cases"][key].update(status="passed")),
         f"$.cases['{key}'].status: 'passed' is not one of ['pass', 'fail', 'unsupported', 'not-checked']"),
        (changed(lambda d: d["cases"][key].pop("law")), f"$.cases['{key}']: 'law' is a required property"),
        (changed(lambda d: d.update(schemaVersion=2)), "$.schemaVersion: 1 was expected"),
        (rec.read_text()[:100], "not valid JSON (truncated?)"),
        (changed(lambda d: d.update(schema="cgconform-vectors")), "is not a record written by `cgconform record`"),
        (changed(lambda d: d["cases"].clear()), "holds no test that passed or failed: nothing to compare"),
    ]
    bad = tmp_path / "bad.json"
    for text, said in cases:
        bad.write_text(text)
        r = cli("diff", bad, "--target", "tests.targets:UserNorm")
        assert r.returncode == 2 and said in r.stderr and str(bad) in r.stderr and "Traceback" not in r.stderr, \
            (said, r.stderr)
    r = cli("diff", rec, "--target", "tests.targets:UserNorm")
    assert r.returncode == 0 and "0 regressions" in r.stdout, r.stdout + r.stderr  # the good record diffs clean


def test_the_schema_file_names_what_the_code_writes():
    """vectors/schema.json is kept by hand beside the vectors; the names the export writes and the
    judge reads (flags, equivalences, expects, rules, dtypes, the schema's name and version) must be
    the file's, so the two cannot drift apart."""
    from cgconform.crosscheck import vectors_schema as VS

    s = json.loads((VEC / "schema.json").read_text())
    test = s["$defs"]["test"]["properties"]
    assert test["flags"]["items"]["enum"] == sorted(VS.NOTES)
    assert test["equivalence"]["enum"] == sorted(VS.EQUIVALENCES)
    assert test["expect"]["enum"] == sorted(VS.EXPECTS)
    assert set(VS.RULES) <= set(test)  # each rule is a test field the schema allows
    top = s["properties"]
    assert top["schema"]["const"] == VS.SCHEMA_NAME and top["schemaVersion"]["const"] == VS.SCHEMA_VERSION
    assert top["testGroups"]["items"]["properties"]["dtype"]["enum"] == list(VS.DTYPES)
    assert s["title"] == f"{VS.SCHEMA_NAME} {VS.SCHEMA_VERSION}: conformance vectors of one spec ID"
    assert VS.SCHEMA == s
