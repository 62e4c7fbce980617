"""gl-matrix 3.4.3 (JavaScript) against the conformance vectors: crosscheck/glmatrix/check.mjs, its
known deviations, its planted bugs (tests/targets/glmatrix_planted.mjs) and its usage errors.

Needs node and crosscheck/glmatrix/node_modules (`make setup`); without them the tests fail, never skip.
The vectors: the committed vectors/ folder.
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from .node_consumers import Consumer
from .node_consumers import group as _group
from .node_consumers import vectors as _vectors

ROOT = Path(__file__).resolve().parents[1]
HERE = ROOT / "crosscheck" / "glmatrix"
CHECK = HERE / "check.mjs"
KNOWN = HERE / "known.json"
PLANTED = ROOT / "tests" / "targets" / "glmatrix_planted.mjs"

# every spec ID check.mjs maps to gl-matrix (a mapping dropped or added must be noticed here)
MAPPED = sorted("""
    affine.interpolate affine.point_difference affine.point_plus_vector affine.scalar_multiple affine.vector_sum
    axis_angle.to_matrix bezier.cubic euclid.angle euclid.cross euclid.distance euclid.dot euclid.norm
    euclid.normalize euler.to_quat line.parametric quat.conjugate quat.from_axis_angle quat.from_matrix
    quat.inverse quat.mul quat.norm quat.rotate quat.slerp quat.to_axis_angle quat.to_matrix rotation.2d
    rotation.align rotation.x rotation.y rotation.z transform.apply transform.compose transform.invert
    transform.rotate_x transform.rotate_y transform.rotate_z transform.scale transform.translation
    view.frustum view.look_at view.ortho view.ortho_zo view.perspective
""".split())

# gl-matrix's accuracy failures on the vectors: findings (reported, not its documented behaviour, so
# not in known.json); listed here so that the full run is green while they stand, and a finding that
# goes away (or a new failing group) shows up as a stale deviation or a failure
FINDINGS = [
    ("affine.interpolate:accuracy", "float64", "vec3.lerp is A + t (B - A): not the blending form's accuracy"),
    ("affine.interpolate:accuracy", "float32", "vec3.lerp is A + t (B - A): at t = 1 not B"),
    ("axis_angle.to_matrix:accuracy", "float64", "mat4.fromRotation's t = 1 - cos(rad) is 0 for small angles"),
    ("axis_angle.to_matrix:accuracy", "float32", "mat4.fromRotation's t = 1 - cos(rad) is 0 for small angles"),
    ("euclid.angle:accuracy", "float64", "vec3.angle: acos of the cosine (and overflowing sqrt of squares)"),
    ("euclid.angle:accuracy", "float32",
     "vec3.angle: acos of the cosine, 2.1e-8 for an angle of 8.9e-16 (relative bound)"),
    ("euclid.normalize:accuracy", "float64", "vec3.normalize: the squares over- or underflow"),
    ("quat.inverse:accuracy", "float64", "quat.invert: the squared norm over- or underflows"),
    ("quat.slerp:accuracy", "float64", "quat.slerp: acos of the dot, and unnormalised lerp below 1e-6"),
    ("quat.to_axis_angle:accuracy", "float64", "quat.getAxisAngle: 2 acos(w), the axis v / sin, EPSILON fallback"),
    ("quat.to_axis_angle:accuracy", "float32", "quat.getAxisAngle: 2 acos(w), the axis v / sin, EPSILON fallback"),
    ("rotation.align:accuracy", "float64", "quat.rotationTo: +-0.999999 thresholds, a Float32Array scratch"),
    ("rotation.align:accuracy", "float32", "quat.rotationTo: +-0.999999 thresholds"),
    ("view.frustum:accuracy", "float64", "mat4.frustum: 1 / (top - bottom) and 2 far near overflow"),
    ("view.look_at:accuracy", "float64", "mat4.lookAt: identity when |eye - center| < 1e-6 per component"),
    ("view.look_at:accuracy", "float32", "mat4.lookAt: identity when |eye - center| < 1e-6 per component"),
    ("view.look_at:nan", "float64", "mat4.lookAt: identity when |eye - center| < 1e-6 hides NaN in up"),
    ("view.look_at:nan", "float32", "mat4.lookAt: identity when |eye - center| < 1e-6 hides NaN in up"),
    ("view.perspective:accuracy", "float64", "mat4.perspective: 2 far near over- or underflows"),
]

# planted bug -> (spec ID, a group it breaks that gl-matrix's own mapping passes)
BUGS = {
    "quat_to_matrix_transposed": ("quat.to_matrix", "quat.to_matrix:accuracy", "float64"),
    "quat_mul_layout": ("quat.mul", "quat.mul:accuracy", "float64"),
    "angle_raw_acos": ("euclid.angle", "euclid.angle:accuracy", "float32"),
}


CONSUMER = Consumer("glmatrix", "gl-matrix")
_node, _run, _check = CONSUMER.node, CONSUMER.run, CONSUMER.check_vectors


@pytest.fixture(scope="module")
def full(tmp_path_factory):
    """The whole run with known.json plus the findings (as deviations)."""
    tmp = tmp_path_factory.mktemp("glmatrix")
    known = json.loads(KNOWN.read_text())
    known["deviations"] += [{"law": law, "dtype": dt, "reason": f"finding: {why}"} for law, dt, why in FINDINGS]
    kf = tmp / "known+findings.json"
    kf.write_text(json.dumps(known))
    return _check(tmp, "--known", kf)


def test_full_run_passes_with_known_deviations_and_findings(full):
    p, doc = full
    assert p.returncode == 0, p.stdout[-4000:] + p.stderr
    assert doc["target"] == "gl-matrix" and doc["version"] == "3.4.3"
    assert "STALE" not in p.stdout, [l for l in p.stdout.splitlines() if l.startswith("STALE")]
    assert not any(r["status"] == "fail" for r in doc["results"])


def test_every_mapped_id_has_passing_groups(full):
    _, doc = full
    assert doc["mapped"] == MAPPED
    # each mapping gets tests right (a failing group still has passing tests: its examples minus failing)
    passing = {r["law"].split(":")[0] for r in doc["results"] if r["examples"] > len(r.get("failing") or [])}
    assert sorted(set(MAPPED) - passing) == []
    # an unmapped ID is reported as skipped, not silently dropped
    assert any(r["status"] == "skip" and r["law"].startswith("quat.bisect:") for r in doc["results"])


def test_findings_fail_without_the_findings_list(tmp_path):
    p, doc = _check(tmp_path, "--known", KNOWN)
    assert p.returncode == 1
    failing = {(r["law"], r["dtype"]) for r in doc["results"] if r["status"] == "fail"}
    assert failing == {(law, dt) for law, dt, _ in FINDINGS}
    assert all(r["status"] == "known" for r in doc["results"] if ":rejects" in r["law"] and r["failing"])


@pytest.mark.parametrize("bug", sorted(BUGS))
def test_planted_bug_is_caught(tmp_path, bug):
    """The planted mapping fails tests of its group that gl-matrix's own mapping passes (the group may
    hold a finding of gl-matrix's: euclid.angle's float32 tests near parallel, since the bound is
    relative)."""
    fid, law, dtype = BUGS[bug]
    good, gdoc = _check(tmp_path, "--known", KNOWN, "--id", fid, name="good.json")
    passed_before = set(range(1, 10 ** 6)) - set(_group(gdoc, law, dtype).get("failing") or [])
    p, doc = _check(tmp_path, "--known", KNOWN, "--id", fid, "--ops", PLANTED, env={"CGCONFORM_PLANTED": bug},
                    name="bad.json")
    assert p.returncode == 1, p.stdout + p.stderr
    g = _group(doc, law, dtype)
    assert g["status"] == "fail" and set(g["failing"]) & passed_before, g


_ROTATION_RULE = """
import {judge} from './check.mjs';
import fs from 'fs';
const d = JSON.parse(fs.readFileSync(process.argv[1]));
const out = [];
for (const g of d.testGroups) for (const t of g.tests) {
  if (t.result === 'invalid' || !t.flags.includes('Antiparallel')) continue;
  const E = t.expected;
  for (const [name, W] of [['mirror', [E[1], E[0], E[2]]], ['identity', [[1, 0, 0], [0, 1, 0], [0, 0, 1]]]]) {
    const bare = {...t};
    delete bare.trace; delete bare.traceTolerance;
    try { judge(bare, W); } catch (e) { continue; }
    let msg = null;
    try { judge(t, W); } catch (e) { msg = e.message; }
    out.push([t.tcId, g.dtype, name, msg]);
  }
}
console.log(JSON.stringify(out));
"""


def test_the_rotation_rule_rejects_what_the_componentwise_tolerance_admits():
    """check.mjs judges the rule "traceTolerance" as vectors.py does: near antiparallel, rotation.align's
    componentwise tolerance alone admits the mirrored half-turn and the identity; with det > 0 and the
    trace of the exact angle, neither passes."""
    p = subprocess.run([_node(), "--input-type=module", "-e", _ROTATION_RULE, str(_vectors() / "rotation.align.json")],
                       capture_output=True, text=True, timeout=120, cwd=HERE)
    assert p.returncode == 0, p.stderr
    found = json.loads(p.stdout)
    assert {(dt, name) for _, dt, name, _ in found} >= {("float64", "mirror"), ("float32", "identity")}, found
    for tc, dt, name, msg in found:
        assert msg and ("not a rotation" if name == "mirror" else "trace") in msg, (tc, dt, name, msg)


def test_stale_deviation_is_reported(tmp_path):
    kf = tmp_path / "known.json"
    kf.write_text(json.dumps({"target": "gl-matrix", "deviations": [
        {"law": "quat.mul:accuracy", "dtype": "float64", "reason": "it passes: nothing to excuse"}]}))
    p, _ = _check(tmp_path, "--known", kf, "--id", "quat.mul")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "STALE deviation" in p.stdout and "quat.mul:accuracy" in p.stdout


def test_known_deviation_needs_all_failing_tcids(tmp_path):
    """A deviation with tcIds covers a failing group only when it lists every failing test."""
    law = "euclid.normalize:rejects"
    _, doc = _check(tmp_path, "--id", "euclid.normalize", name="plain.json")
    failing = _group(doc, law, "float64")["failing"]
    assert len(failing) >= 2, failing  # gl-matrix never rejects: every bad-input test fails
    for tcids, status, code in ((failing[1:], "fail", 1), (failing, "known", None)):
        kf = tmp_path / "known.json"
        kf.write_text(json.dumps({"target": "gl-matrix", "deviations": [
            {"law": law, "dtype": "float64", "tcIds": tcids, "reason": "listed"}]}))
        p, doc = _check(tmp_path, "--known", kf, "--id", "euclid.normalize")
        assert _group(doc, law, "float64")["status"] == status
        if code is not None:
            assert p.returncode == code


def test_usage_errors_exit_2(tmp_path):
    assert _run("--vectors", tmp_path / "no-such-folder").returncode == 2
    assert _run().returncode == 2
    assert _run("--vectors", tmp_path, "--bogus").returncode == 2
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "quat.mul.json").write_text("{ not json")
    assert _run("--vectors", bad).returncode == 2
    assert _run("--vectors", _vectors(), "--known", tmp_path / "missing.json").returncode == 2


def test_a_run_that_judged_nothing_exits_2(tmp_path):
    """No vectors files, an --id without a file, or only IDs the library lacks: nothing was checked."""
    assert _run("--vectors", tmp_path).returncode == 2
    assert _run("--vectors", _vectors(), "--id", "no.such_id").returncode == 2
    assert _run("--vectors", _vectors(), "--id", "euler.from_matrix").returncode == 2
    assert _run("--vectors", _vectors(), "--id", "quat.mul").returncode in (0, 1)
