"""The command line, as a user runs it."""
import json
import os
import subprocess
import sys

import pytest


def cg(*args, check=True, env=None):
    r = subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", *args], capture_output=True, text=True,
                       env=env)
    if check and r.returncode != 0:
        raise AssertionError(f"exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def test_spec_list_names_every_chapter():
    out = cg("spec", "list").stdout
    for word in ("Chapter 1", "Chapter 2", "Chapter 3", "affine.midpoint", "euclid.cross"):
        assert word in out


def test_spec_show_lists_errata_and_bound():
    out = cg("spec", "show", "euclid.distance").stdout
    assert "seed-dist-parenthesis" in out and "c = " in out and "distance_seed_literal" in out


def test_spec_show_unknown_id_is_a_usage_error():
    r = cg("spec", "show", "no.such", check=False)
    assert r.returncode == 2 and "no spec ID" in r.stderr


def test_run_quick_on_numpy_writes_reports(tmp_path):
    r = cg("run", "--profile", "quick", "--backend", "numpy", "--id", "affine.midpoint", "--report", str(tmp_path))
    assert "affine.midpoint" in r.stdout and "pass" in r.stdout
    data = json.loads((tmp_path / "run.json").read_text())
    results = data["targets"][0]["results"]
    assert {x["law"] for x in results} >= {"affine.midpoint:accuracy", "affine.midpoint:symmetric"}
    assert all(x["status"] in ("pass", "skip") for x in results)
    assert (tmp_path / "run.md").read_text().startswith("# cgconform run")


def test_replay_reproduces_a_case():
    case = json.dumps({"A": {"dtype": "float64", "value": ["1.0", "2.0", "3.0"], "shape": [3]},
                       "B": {"dtype": "float64", "value": ["0.0", "1.0", "6.0"], "shape": [3]},
                       "t": {"dtype": "float64", "value": ["0.5"], "shape": []}})
    r = cg("replay", "line.parametric:accuracy", "--target", "impl-numpy", "--case", case)
    assert r.stdout.startswith("pass")


def test_replay_of_a_failure_exits_1(tmp_path):
    """A failing law's replay line, run again on the failing target, reports the failure (exit 1);
    impl itself passes that case (the counterexample is real input, not a broken case)."""
    from cgconform.properties import get_law, run_law
    from cgconform.properties.planted import all_planted, planted_target

    p = next(p for p in all_planted() if p.name == "midpoint_seed_literal")
    r = run_law(get_law("affine.midpoint:accuracy"), planted_target(p), "float64", "quick")
    assert r.status == "fail"
    case = r.replay.split("--case ", 1)[1].strip("'")
    (tmp_path / "midpoint_bug.py").write_text(
        "from cgconform.properties.planted import all_planted, planted_target\n\n\n"
        "def target():\n"
        "    return planted_target(next(p for p in all_planted() if p.name == 'midpoint_seed_literal'))\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")])}
    bad = cg("replay", "affine.midpoint:accuracy", "--target", "midpoint_bug:target", "--case", case, check=False,
             env=env)
    assert bad.returncode == 1 and bad.stdout.startswith("FAIL"), bad.stdout + bad.stderr
    assert cg("replay", "affine.midpoint:accuracy", "--target", "impl-numpy", "--case", case).returncode == 0


def test_usage_error_exits_2():
    r = cg("run", "--profile", "nonsense", check=False)
    assert r.returncode == 2


def test_missing_library_is_skipped_with_a_reason(tmp_path):
    """A target whose library is not installed, or is installed but raises on import, is skipped
    with the reason, never a crash: the run is a survey, it goes on with the others (exit 0 here)
    and the report says why. (`check` of either exits 2: tests/test_check.py.)"""
    from .targets.unloadable import fake_site

    r = cg("run", "--profile", "quick", "--target", "tests.targets.missing:NotInstalled", "--target",
           "tests.targets.unloadable:FakeLib", "--backend", "numpy", "--id", "euclid.dot", "--report", str(tmp_path),
           env=fake_site(tmp_path))
    assert "skipped: not installed" in r.stderr and "no_such_library_cgconform" in r.stderr
    assert "skipped: installed, but its import raised: ImportError: No module named 'numpy.lib.arraysetops'" in r.stderr
    data = json.loads((tmp_path / "run.json").read_text())
    status = {t["name"]: (t["status"], t["kind"]) for t in data["targets"]}
    assert status["impl-numpy"] == ("checked", "")
    assert sorted(status.values())[1:] == [("skipped", "import-error"), ("skipped", "not-installed")]


def test_bench_reports_ratios_for_every_conversion(tmp_path):
    """The benchmark runs (on tiny batches here: speed is not a test's business) and reports a ratio
    to scipy for each conversion it knows, on numpy."""
    r = cg("bench", "--n", "200", "--repeats", "1", "--no-jax", "--json", str(tmp_path / "b.json"))
    rows = json.loads((tmp_path / "b.json").read_text())
    labels = {x["label"] for x in rows}
    assert {"quat.to_matrix", "quat.from_matrix", "rotvec.to_matrix", "rotvec.from_quat", "euler.to_matrix xyz",
            "euler.from_matrix ZXZ"} <= labels
    assert all(x["ratios"]["numpy"] > 0 and x["seconds"]["scipy"] > 0 for x in rows)
    assert "| operation |" in r.stdout


def _registering_package(tmp_path):
    """An installed package (its dist-info on the path) that registers an adapter under the entry-point
    group cgconform.targets: impl on numpy, as a library's own adapter would wrap the library."""
    (tmp_path / "mylib_cg.py").write_text(
        "from cgconform.properties import ImplTarget\n\n\n"
        "class Adapter(ImplTarget):\n"
        "    def __init__(self):\n"
        "        super().__init__('numpy')\n")
    dist = tmp_path / "mylib_cg-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: mylib-cg\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[cgconform.targets]\nmylib = mylib_cg:Adapter\nscipy = mylib_cg:Adapter\n")
    return tmp_path


def test_a_registered_adapter_is_a_target_by_its_name(tmp_path, monkeypatch):
    """Third-party adapters register through the entry-point group cgconform.targets: listed by
    `cgconform targets` beside the built-in ones (a built-in name stays the built-in's), made by name,
    and checked by `cgconform check --target NAME` under that name."""
    from cgconform.crosscheck import targets as T

    where = _registering_package(tmp_path)
    monkeypatch.syspath_prepend(str(where))
    assert T.registered() == {"mylib": "mylib_cg:Adapter"}
    assert T.target_names() == T.builtin_names() + ["mylib"]
    assert T.make_target("mylib").name == "mylib"
    assert T.make_target("scipy").name == "scipy"
    with pytest.raises(T.UnknownTarget, match="registered .cgconform.targets.: mylib"):
        T.make_target("mylbi")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(where), os.environ.get("PYTHONPATH", "")])}
    out = tmp_path / "c.json"
    p = subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", "check", "--target", "mylib", "--profile",
                        "quick", "--id", "euclid.cross", "--json", str(out)], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stdout + p.stderr
    (t,) = json.loads(out.read_text())["targets"]
    assert t["name"] == "mylib" and t["results"], t
