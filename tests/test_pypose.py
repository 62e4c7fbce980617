"""The pypose adapter (crosscheck/adapters/pypose_.py): it loads on the pinned pypose and reports its
version and conventions, and a planted mapping bug (the quaternion handed to pp.SO3 in the spec's
[w, x, y, z] order instead of pypose's [x, y, z, w]) is caught by quat.to_matrix:accuracy under
`cgconform check`, while the real adapter passes that law."""
import importlib.metadata
import json
import subprocess
import sys

from cgconform.crosscheck.adapters.pypose_ import PyPose
from cgconform.properties import get_law, run_law

REPO = __file__.rsplit("/tests/", 1)[0]


class PlantedOrder(PyPose):
    """The real adapter with one bug: [w, x, y, z] given to pp.SO3 unconverted, as if scalar last.
    Only quat.to_matrix is kept, so that the check runs that ID's own laws and nothing else."""

    name = "planted-pypose-order"
    # the bug is in the values: the gradient and policy laws are not needed to see it (and cost time)
    vjp_ids = ()
    bad_input_policy = None

    def tensor_ops(self):
        SO3 = self.module.SO3
        return {"quat.to_matrix": lambda q: SO3(q).matrix()}


def cli(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", *args], capture_output=True,
                          text=True, cwd=REPO, timeout=timeout)


def test_pypose_loads_and_reports_its_version():
    t = PyPose()
    assert t.version == importlib.metadata.version("pypose")
    assert {"quat.to_matrix", "quat.from_matrix", "rotvec.to_quat", "rotvec.from_quat", "quat.mul",
            "quat.rotate", "quat.conjugate", "euler.to_quat", "euler.from_quat"} <= set(t.ops())
    assert "[x, y, z, w]" in t.conventions["quaternion"] and t.vjp is not None


def test_planted_order_fails_accuracy_where_the_adapter_passes(tmp_path):
    out = tmp_path / "r.json"
    r = cli("check", "--target", "tests.test_pypose:PlantedOrder", "--id", "quat.to_matrix", "--profile", "quick",
            "--dtype", "float64", "--json", str(out), "--quiet")
    assert r.returncode == 1, r.stdout + r.stderr
    (planted,) = json.loads(out.read_text())["targets"]
    assert planted["name"] == "planted-pypose-order" and planted["version"] == importlib.metadata.version("pypose")
    (bad,) = [x for x in planted["results"] if x["law"] == "quat.to_matrix:accuracy"]
    assert bad["status"] == "fail" and bad["counterexample"], bad
    assert bad["replay"].startswith("cgconform replay quat.to_matrix:accuracy --target tests.test_pypose:PlantedOrder")
    # the real adapter on the same law, profile and dtype (the same derandomised cases as check draws;
    # in this process, where a second `check` of the whole quat.to_matrix family would cost ~20 s more)
    ok = run_law(get_law("quat.to_matrix:accuracy"), PyPose(), "float64", "quick")
    assert ok.status == "pass" and ok.worst is not None and ok.worst <= 1, ok
