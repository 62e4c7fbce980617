"""The jaxlie adapter (crosscheck/adapters/jaxlie_.py): it loads and reports jaxlie's version, and
`cgconform check` catches a planted mapping bug in it (the quaternion handed to SO3 in scalar-last
order [x, y, z, w], where jaxlie's wxyz is the spec's own [w, x, y, z]), while the real mapping
passes the same law but for jaxlie's own rounding (a few ulps)."""
import importlib.metadata
import json

from cgconform.crosscheck.adapters import wxyz_to_xyzw
from cgconform.crosscheck.adapters.jaxlie_ import Jaxlie
from cgconform.crosscheck.targets import make_target

from .test_adapters import cli

LAW = "quat.to_matrix:accuracy"


class OnlyToMatrix(Jaxlie):
    """The real adapter's quat.to_matrix alone, so that `check --id quat.to_matrix` runs only the
    laws of that op (the ones that combine it with others need those), and fast."""

    name = "jaxlie-to-matrix"
    vjp = None  # no gradient law: what this test compares is the value (and it stays fast)

    def tensor_ops(self):
        return {"quat.to_matrix": super().tensor_ops()["quat.to_matrix"]}


class PlantedOrder(OnlyToMatrix):
    """The planted bug: [w, x, y, z] reordered to scalar last at the edge, as if jaxlie's SO3 took
    [x, y, z, w] (its from_quaternion_xyzw does; SO3(wxyz) does not)."""

    name = "planted-jaxlie-order"

    def tensor_ops(self):
        SO3 = self.module.SO3
        return {"quat.to_matrix": lambda q: SO3(wxyz_to_xyzw(q)).as_matrix()}


def test_jaxlie_loads_and_reports_its_version():
    t = make_target("jaxlie")
    assert t.name == "jaxlie" and t.version == importlib.metadata.version("jaxlie")
    assert t.dtypes == ("float32", "float64") and t.vjp is not None
    for fid in ("quat.to_matrix", "quat.from_matrix", "quat.mul", "quat.rotate", "rotvec.to_quat",
                "rotvec.from_matrix", "euler.to_matrix", "rotation.x"):
        assert t.supports(fid), fid
    assert t.conventions["quaternion"].startswith("Hamilton, scalar first")


def test_planted_order_fails_to_matrix_accuracy_the_real_mapping_passes(tmp_path):
    out = tmp_path / "r.json"
    r = cli("check", "--target", "tests.test_jaxlie:PlantedOrder", "--target", "tests.test_jaxlie:OnlyToMatrix",
            "--id", "quat.to_matrix", "--profile", "quick", "--dtype", "float64", "--json", str(out), "--quiet")
    assert r.returncode == 1, r.stdout + r.stderr
    planted, real = json.loads(out.read_text())["targets"]
    assert planted["name"] == "planted-jaxlie-order" and real["name"] == "jaxlie-to-matrix"
    assert real["version"] == importlib.metadata.version("jaxlie")

    (bad,) = [x for x in planted["results"] if x["law"] == LAW]
    assert bad["status"] == "fail" and bad["severity"] == "wrong answer", bad  # every rotation is off
    assert bad["replay"].startswith(f"cgconform replay {LAW} --target tests.test_jaxlie:PlantedOrder")

    (ok,) = [x for x in real["results"] if x["law"] == LAW]
    # jaxlie's as_matrix scales q by sqrt(2 / |q|^2) first: a rounding or two beyond the spec's
    # c = 3 on some q (measured: 1.01 x the bound, 2.5 ulps), never a wrong rotation
    assert ok["status"] == "pass" or (ok["severity"] == "up to 10x" and ok["ratio"] < 2), ok
