"""API variants (Target.variants): a library's second API for some ops (a batched function beside
the scalar one) is a target of its own, ``name[variant]``, judged on its own by `check` (named, or
with --variants) and `run` (always, unless --no-variants), listed by `targets`, replayed by the
replay command its failures print."""
import json
import subprocess
import sys

import numpy as np
import pytest

from cgconform.crosscheck.targets import UnknownTarget, make_target
from cgconform.properties import ImplTarget, get_law, run_law
from cgconform.properties.target import Target, VariantTarget

REPO = __file__.rsplit("/tests/", 1)[0]
PLANTED = "tests.targets.variants:BatchedAPI"


def cg(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", *args], capture_output=True, text=True,
                          cwd=REPO, timeout=timeout)


def test_make_target_builds_a_variant_with_the_base_s_declarations():
    t = make_target(PLANTED + "[batched]")
    assert isinstance(t, VariantTarget) and t.name == "planted-variants[batched]" and t.variant == "batched"
    assert sorted(t._ops()) == ["quat.to_matrix"]  # exactly the variant's ops, none of the base's others
    assert (t.version, t.dtypes, t.strict_errors, t.conventions, t.flushes_subnormals) == (
        "0.1", ("float64",), True, "cgconform canonical", False)
    assert t.bad_input_policy == {"rotation matrix": "other"} and t.vjp is None and t._variants() == {}
    assert t.replay_name == "'planted-variants[batched]'"  # brackets are a shell glob


def test_a_variant_has_no_gradients_of_its_base():
    class WithVariant(ImplTarget):
        def variants(self):
            return {"v": {"euclid.norm": self._ops()["euclid.norm"]}}

    pytest.importorskip("torch")
    base = WithVariant("torch")
    assert base.can("vjp", "euclid.norm")
    v = VariantTarget(base, "v")
    assert v.name == "impl-torch[v]" and not v.can("vjp", "euclid.norm")


def test_an_unknown_variant_names_the_variants_there_are():
    with pytest.raises(UnknownTarget, match=r"has no variant 'nope'; its variants: batched, right"):
        make_target(PLANTED + "[nope]")
    with pytest.raises(UnknownTarget, match=r"its variants: none"):
        make_target("impl-numpy[batch]")
    assert Target().variants() == {}


def test_the_batch_law_fails_the_variant_and_passes_the_base():
    """In process: the scalar API passes the accuracy and the batch law; the batched variant, right
    for one item, passes the accuracy law (one item per case) and fails the batch law."""
    base, variant = make_target(PLANTED), make_target(PLANTED + "[batched]")
    for law in ("quat.to_matrix:accuracy", "quat.to_matrix:batches"):
        assert run_law(get_law(law), base, "float64", "quick").status == "pass"
    assert run_law(get_law("quat.to_matrix:accuracy"), variant, "float64", "quick").status == "pass"
    r = run_law(get_law("quat.to_matrix:batches"), variant, "float64", "quick")
    assert r.status == "fail" and "batch of" in r.message
    assert "--target 'planted-variants[batched]'" in r.replay


def test_check_judges_each_variant_as_its_own_target_and_its_replay_reproduces(tmp_path):
    r = cg("check", "--target", PLANTED, "--variants", "--id", "quat.to_matrix", "--profile", "quick",
           "--json", str(tmp_path / "r.json"))
    assert r.returncode == 1, r.stdout + r.stderr
    targets = json.loads((tmp_path / "r.json").read_text())["targets"]
    assert [t["name"] for t in targets] == ["planted-variants", "planted-variants[batched]", "planted-variants[right]"]
    base, batched, right = targets
    assert base["variants"] == {"batched": ["quat.to_matrix"], "right": ["quat.to_matrix"]}
    assert batched["variant_of"] == right["variant_of"] == "planted-variants" and batched["version"] == "0.1"
    by_law = {x["law"]: x for x in base["results"]}
    assert (by_law["quat.to_matrix:batches"]["status"] == "pass"
            and by_law["quat.to_matrix:accuracy"]["status"] == "pass")
    assert all(x["status"] in ("pass", "skip") for x in base["results"] + right["results"])
    failed = [x for x in batched["results"] if x["status"] == "fail"]
    assert [x["law"] for x in failed] == ["quat.to_matrix:batches"]
    assert all(x["target"] == "planted-variants[batched]" for x in batched["results"])
    assert "planted-variants[batched]" in r.stdout  # the table's column
    assert f"--target '{PLANTED}[batched]'" in failed[0]["replay"]
    replay = subprocess.run(failed[0]["replay"].replace("cgconform", f"{sys.executable} -m cgconform.crosscheck.cli",
                                                        1),
                            shell=True, capture_output=True, text=True, cwd=REPO, executable="/bin/bash")
    assert replay.returncode == 1 and replay.stdout.startswith(
        "FAIL quat.to_matrix:batches on planted-variants[batched]"), \
        replay.stdout + replay.stderr
    # the same case on the base passes: the failure is the variant's
    base_replay = failed[0]["replay"].replace(f"'{PLANTED}[batched]'", PLANTED)
    replay = subprocess.run(base_replay.replace("cgconform", f"{sys.executable} -m cgconform.crosscheck.cli", 1),
                            shell=True, capture_output=True, text=True, cwd=REPO, executable="/bin/bash")
    assert replay.returncode == 0 and replay.stdout.startswith("pass"), replay.stdout + replay.stderr


def test_a_variant_named_alone_and_the_base_alone(tmp_path):
    """A variant named is the only target judged; the base named without --variants is judged alone
    (and passes); with --variants, a variant that has none of the --id selected is left out (it was
    not named), but named alone it judged nothing: exit 2."""
    r = cg("check", "--target", PLANTED + "[batched]", "--id", "quat.to_matrix", "--profile", "quick",
           "--json", str(tmp_path / "v.json"))
    assert r.returncode == 1, r.stdout + r.stderr
    assert ([t["name"] for t in json.loads((tmp_path / "v.json").read_text())["targets"]]
            == ["planted-variants[batched]"])
    r = cg("check", "--target", PLANTED, "--id", "quat.to_matrix", "--profile", "quick",
           "--json", str(tmp_path / "b.json"))
    assert r.returncode == 0, r.stdout + r.stderr
    assert [t["name"] for t in json.loads((tmp_path / "b.json").read_text())["targets"]] == ["planted-variants"]
    r = cg("check", "--target", PLANTED, "--variants", "--id", "euclid.norm", "--profile", "quick",
           "--json", str(tmp_path / "n.json"))
    assert r.returncode == 0, r.stdout + r.stderr
    assert [t["name"] for t in json.loads((tmp_path / "n.json").read_text())["targets"]] == ["planted-variants"]
    r = cg("check", "--target", PLANTED + "[batched]", "--id", "euclid.norm", "--profile", "quick")
    assert r.returncode == 2 and "planted-variants[batched]: nothing judged" in r.stderr, r.stderr
    r = cg("check", "--target", PLANTED + "[nope]", "--profile", "quick")
    assert r.returncode == 2 and "its variants: batched, right" in r.stderr, r.stderr


def test_a_right_variant_passes(tmp_path):
    r = cg("check", "--target", "tests.targets.variants:RightVariant", "--variants", "--id", "quat.to_matrix",
           "--profile", "quick", "--json", str(tmp_path / "r.json"))
    assert r.returncode == 0, r.stdout + r.stderr
    targets = json.loads((tmp_path / "r.json").read_text())["targets"]
    assert [t["name"] for t in targets] == ["right-variants", "right-variants[batched]"]


def test_run_surveys_the_variants(tmp_path):
    """`run` judges every target's variants as targets of their own (a column each), unless --no-variants."""
    r = cg("run", "--profile", "quick", "--target", PLANTED, "--id", "quat.to_matrix", "--report", str(tmp_path))
    assert r.returncode == 0, r.stdout + r.stderr  # a survey: other libraries' findings are its output
    data = json.loads((tmp_path / "run.json").read_text())
    names = [t["name"] for t in data["targets"]]
    assert names == ["planted-variants", "planted-variants[batched]", "planted-variants[right]"]
    bad = {t["name"]: sorted(x["law"] for x in t["results"] if x["status"] == "fail") for t in data["targets"]}
    assert bad == {"planted-variants": [], "planted-variants[batched]": ["quat.to_matrix:batches"],
                   "planted-variants[right]": []}
    assert "planted-variants[batched]" in r.stdout
    r = cg("run", "--profile", "quick", "--target", PLANTED, "--id", "quat.to_matrix", "--no-variants",
           "--report", str(tmp_path))
    assert [t["name"] for t in json.loads((tmp_path / "run.json").read_text())["targets"]] == ["planted-variants"]


def test_pytransform3d_registers_its_batched_api():
    pytest.importorskip("pytransform3d.batch_rotations")
    t = make_target("pytransform3d[batch]")
    assert t.name == "pytransform3d[batch]" and t.dtypes == ("float64",)
    assert {"quat.to_matrix", "quat.from_matrix", "quat.mul", "quat.to_axis_angle", "rotvec.to_matrix"} <= set(t._ops())
    base = make_target("pytransform3d")
    q = np.array([[0.5, 0.5, 0.5, 0.5], [0.0, 0.6, 0.0, 0.8]])
    for fid in ("quat.to_matrix", "quat.conjugate"):
        assert (np.allclose(t.call(fid, q=q), base.call(fid, q=q))
                and t.call(fid, q=q[0]).shape == base.call(fid, q=q[0]).shape)
    # the spec's broadcast, given to a batch function that takes batches of one shape only
    assert t.call("quat.mul", p=np.ones((2, 1, 4)), q=np.ones((3, 4))).shape == (2, 3, 4)
    assert t.call("axis_angle.to_matrix", axis=np.array([1.0, 0, 0]), angle=np.array(0.5)).shape == (3, 3)
    with pytest.raises(UnknownTarget, match="its variants: batch"):
        make_target("pytransform3d[nope]")


def test_scipy_registers_its_single_rotation_path():
    pytest.importorskip("scipy.spatial.transform")
    base, single = make_target("scipy"), make_target("scipy[single]")
    assert sorted(single._ops()) == sorted(base._ops()) and single.dtypes == base.dtypes
    assert not getattr(base, "one_at_a_time", False)  # the base keeps the stack
    q = np.array([[0.5, 0.5, 0.5, 0.5], [0.0, 0.6, 0.0, 0.8]])
    assert np.array_equal(single.call("quat.to_matrix", q=q), base.call("quat.to_matrix", q=q))
    assert single.call("rotation.x", angle=np.array(0.25)).shape == (3, 3)
