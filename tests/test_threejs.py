"""three.js 0.187.0 (JavaScript) against the conformance vectors: crosscheck/threejs/check.mjs, its
known deviations, its planted bugs (tests/targets/threejs_planted.mjs), its usage errors, and the
euler-set rule of the shared judge (crosscheck/js/vectors.mjs) against vectors_judge.py's.

Needs node and crosscheck/threejs/node_modules (`make setup`); without them the tests fail, never skip.
The vectors: the committed vectors/ folder.
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from .node_consumers import Consumer
from .node_consumers import group as _group
from .node_consumers import vectors as _vectors

ROOT = Path(__file__).resolve().parents[1]
HERE = ROOT / "crosscheck" / "threejs"
CHECK = HERE / "check.mjs"
KNOWN = HERE / "known.json"
PLANTED = ROOT / "tests" / "targets" / "threejs_planted.mjs"

# every spec ID check.mjs maps to three (a mapping dropped or added must be noticed here)
MAPPED = sorted("""
    affine.interpolate affine.point_difference affine.point_plus_vector affine.scalar_multiple affine.vector_sum
    axis_angle.to_matrix bezier.cubic euclid.angle euclid.cross euclid.distance euclid.dot euclid.norm
    euclid.normalize euclid.vector_projection euler.from_matrix euler.from_quat euler.to_matrix euler.to_quat
    line.parametric plane.reflect quat.conjugate quat.from_axis_angle quat.from_matrix quat.mul quat.norm
    quat.rotate quat.slerp quat.to_matrix rotation.align rotation.x rotation.y rotation.z transform.apply
    transform.compose transform.invert transform.rotate_x transform.rotate_y transform.rotate_z transform.scale
    transform.translation view.frustum view.frustum_zo view.look_at view.ortho view.ortho_zo view.perspective
""".split())

_SQUARES = "the sum of squares over- or underflows (no scaling)"
_NO_CHECK = "no check of the input: a division by zero gives +-Infinity (NaN in some entries only)"
# three's failures on the vectors: findings (reported, not its documented behaviour, so not in known.json;
# each read off its source, docs/threejs.md); listed here so that the full run is green while they stand,
# and a finding that goes away (or a new failing group) shows up as a stale deviation or a failure
FINDINGS = [
    ("affine.interpolate:accuracy", "float64", "Vector3.lerpVectors is v1 + (v2 - v1) alpha: not (1 - t) A + t B"),
    ("axis_angle.to_matrix:accuracy", "float64", "Matrix4.makeRotationAxis: t = 1 - cos(angle) is 0 for small angles"),
    ("euclid.angle:accuracy", "float64",
     "Vector3.angleTo: acos of the cosine; lengthSq() * lengthSq() over- or underflows (NaN, or pi/2)"),
    ("euclid.angle:rejects", "float64", "Vector3.angleTo: pi/2 for a zero vector (denominator === 0)"),
    ("euclid.distance:accuracy", "float64", f"Vector3.distanceTo: {_SQUARES}"),
    ("euclid.norm:accuracy", "float64", f"Vector3.length: {_SQUARES}"),
    ("euclid.normalize:accuracy", "float64",
     f"Vector3.normalize: {_SQUARES}; `length || 1` then returns the input unchanged"),
    ("euclid.normalize:rejects", "float64", "Vector3.normalize: the zero vector for the zero vector (length || 1)"),
    ("euclid.vector_projection:accuracy", "float64", f"Vector3.projectOnVector: |B|^2, {_SQUARES}"),
    ("euclid.vector_projection:rejects", "float64", "Vector3.projectOnVector: the zero vector for B = 0"),
    ("euler.from_matrix:accuracy", "float64",
     "Euler.setFromRotationMatrix: asin of one entry, the lock branch from |entry| >= 0.9999999, -pi from atan2"),
    ("euler.from_matrix:rejects_seq", "float64", "Euler.setFromRotationMatrix: an unknown order warns, angles kept"),
    ("euler.from_matrix:nan", "float64", "Euler.setFromRotationMatrix reads 5 of 9 entries: a NaN elsewhere is lost"),
    ("euler.from_quat:accuracy", "float64",
     "Euler.setFromQuaternion: makeRotationFromQuaternion, then setFromRotationMatrix's asin, lock branch, -pi"),
    ("euler.from_quat:rejects_seq", "float64", "Euler.setFromQuaternion: an unknown order warns, angles kept"),
    ("euler.to_matrix:rejects", "float64", "Matrix4.makeRotationFromEuler: an unknown order leaves the identity"),
    ("euler.to_quat:rejects", "float64", "Quaternion.setFromEuler: an unknown order warns, the quaternion kept"),
    ("quat.norm:accuracy", "float64", f"Quaternion.length: {_SQUARES}"),
    ("quat.slerp:accuracy", "float64", "Quaternion.slerp: a normalised lerp for q1 . q2 >= 0.9995"),
    ("rotation.align:accuracy", "float64",
     "setFromUnitVectors: its own half-turn axis when a . b + 1 < 1e-8; Vector3.normalize's squares"),
    ("rotation.align:rejects", "float64", "a zero a: Vector3.normalize keeps it, setFromUnitVectors gives identity"),
    ("rotation.align:rejects_b", "float64", "a zero b: Vector3.normalize keeps it, setFromUnitVectors gives identity"),
    ("view.frustum:accuracy", "float64", "Matrix4.makePerspective: -2 far near over- or underflows"),
    ("view.frustum_zo:accuracy", "float64", "Matrix4.makePerspective (WebGPU): -far near over- or underflows"),
    ("view.look_at:accuracy", "float64",
     f"Matrix4.lookAt: {_SQUARES}, then its lengthSq() === 0 fallbacks (z = e_z, z nudged by 1e-4)"),
    ("view.look_at:rejects", "float64", "Matrix4.lookAt: eye = target gives z = e_z, no error"),
    ("view.look_at:rejects_up", "float64", "Matrix4.lookAt: up parallel: z nudged by 1e-4, no error"),
    ("view.perspective:accuracy", "float64",
     "PerspectiveCamera: -2 far near over- or underflows; fov in degrees, cot's condition near pi"),
    ("view.perspective:rejects_aspect", "float64", f"PerspectiveCamera: {_NO_CHECK}"),
    ("view.perspective:rejects_fovy", "float64", f"PerspectiveCamera: {_NO_CHECK}"),
] + [(f"{fid}:{law}", "float64", f"Matrix4.{fn}: {_NO_CHECK}")
     for fid, fn, laws in (("view.frustum", "makePerspective", ("rejects_far", "rejects_near", "rejects_right",
                                                                "rejects_top")),
                           ("view.frustum_zo", "makePerspective", ("rejects_far", "rejects_near", "rejects_right",
                                                                   "rejects_top")),
                           ("view.ortho", "makeOrthographic", ("rejects_far", "rejects_right", "rejects_top")),
                           ("view.ortho_zo", "makeOrthographic", ("rejects_far", "rejects_right", "rejects_top")))
     for law in laws]

# planted bug -> (spec ID, a group it breaks that three's own mapping passes, or passes in part)
BUGS = {
    "quat_layout": ("quat.rotate", "quat.rotate:accuracy", "float64"),
    "euler_extrinsic_not_reversed": ("euler.from_matrix", "euler.from_matrix:accuracy", "float64"),
    "matrix_row_major": ("quat.from_matrix", "quat.from_matrix:accuracy", "float64"),
}

TAIT_BRYAN = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]


CONSUMER = Consumer("threejs", "three")
_node, _run, _check = CONSUMER.node, CONSUMER.run, CONSUMER.check_vectors


def _script(source, *args):
    """An ES module run by node in crosscheck/threejs (so that './check.mjs' and 'three' resolve)."""
    p = subprocess.run([_node(), "--input-type=module", "-e", source, *map(str, args)], capture_output=True,
                       text=True, timeout=120, cwd=HERE)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


@pytest.fixture(scope="module")
def full(tmp_path_factory):
    """The whole run with known.json plus the findings (as deviations)."""
    tmp = tmp_path_factory.mktemp("threejs")
    known = json.loads(KNOWN.read_text())
    known["deviations"] += [{"law": law, "dtype": dt, "reason": f"finding: {why}"} for law, dt, why in FINDINGS]
    kf = tmp / "known+findings.json"
    kf.write_text(json.dumps(known))
    return _check(tmp, "--known", kf)


def test_lock_file_pins_three_from_the_registry_only():
    pkg = json.loads((HERE / "package.json").read_text())
    lock = json.loads((HERE / "package-lock.json").read_text())
    assert pkg["dependencies"] == {"three": "0.187.0"}
    assert set(lock["packages"]) == {"", "node_modules/three"}
    entry = lock["packages"]["node_modules/three"]
    assert entry["version"] == "0.187.0" and entry["integrity"].startswith("sha512-")
    # npm leaves out "resolved" for the default registry (omit-lockfile-registry-resolved); any other
    # source (a tarball URL, git, a path) would be written there
    assert "resolved" not in entry or entry["resolved"].startswith("https://registry.npmjs.org/three/-/")


def test_full_run_passes_with_known_deviations_and_findings(full):
    p, doc = full
    assert p.returncode == 0, p.stdout[-4000:] + p.stderr
    assert doc["target"] == "three" and doc["version"] == "0.187.0"
    assert "STALE" not in p.stdout, [line for line in p.stdout.splitlines() if line.startswith("STALE")]
    assert not any(r["status"] == "fail" for r in doc["results"])


def test_every_mapped_id_has_passing_groups(full):
    _, doc = full
    assert doc["mapped"] == MAPPED
    # each mapping gets tests right (a failing group still has passing tests: its examples minus failing)
    passing = {r["law"].split(":")[0] for r in doc["results"] if r["examples"] > len(r.get("failing") or [])}
    assert sorted(set(MAPPED) - passing) == []
    # an unmapped ID is reported as skipped, not silently dropped
    assert any(r["status"] == "skip" and r["law"].startswith("quat.bisect:") for r in doc["results"])


def test_float32_groups_are_skipped_as_three_computes_in_doubles(full):
    """three's math classes hold plain numbers and Matrix4.elements is an Array: no float32 storage, so
    every float32 group of a mapped ID is skipped, with the reason, and none is run."""
    _, doc = full
    f32 = [r for r in doc["results"] if r["dtype"] == "float32" and r["law"].split(":")[0] in MAPPED]
    assert f32 and all(r["status"] == "skip" and r["examples"] == 0 for r in f32)
    assert {r["message"] for r in f32} == {"three computes in float64 only"}


def test_findings_fail_without_the_findings_list(tmp_path):
    p, doc = _check(tmp_path, "--known", KNOWN)
    assert p.returncode == 1
    failing = {(r["law"], r["dtype"]) for r in doc["results"] if r["status"] == "fail"}
    assert failing == {(law, dt) for law, dt, _ in FINDINGS}
    assert len(FINDINGS) == len(set((law, dt) for law, dt, _ in FINDINGS))
    known = {r["law"] for r in doc["results"] if r["status"] == "known"}
    assert known and all(":rejects" in law for law in known), known


@pytest.mark.parametrize("bug", sorted(BUGS))
def test_planted_bug_is_caught(tmp_path, bug):
    """The planted mapping fails tests of its group that three's own mapping passes (the group may hold
    a finding of three's: euler.from_matrix near the gimbal lock)."""
    fid, law, dtype = BUGS[bug]
    good, gdoc = _check(tmp_path, "--known", KNOWN, "--id", fid, name="good.json")
    passed_before = set(range(1, 10 ** 6)) - set(_group(gdoc, law, dtype).get("failing") or [])
    p, doc = _check(tmp_path, "--known", KNOWN, "--id", fid, "--ops", PLANTED, env={"CGCONFORM_PLANTED": bug},
                    name="bad.json")
    assert p.returncode == 1, p.stdout + p.stderr
    g = _group(doc, law, dtype)
    assert g["status"] == "fail" and set(g["failing"]) & passed_before, g


_EULER_ORDERS = """
import {OPS, judge} from './check.mjs';
import fs from 'fs';
const out = {};
for (const id of ['euler.to_matrix', 'euler.to_quat', 'euler.from_matrix', 'euler.from_quat']) {
  const d = JSON.parse(fs.readFileSync(`${process.argv[1]}/${id}.json`));
  const n = out[id] = {};
  for (const g of d.testGroups) for (const t of g.tests) {
    if (g.dtype !== 'float64' || t.result === 'invalid') continue;
    const c = n[t.inputs.seq] = n[t.inputs.seq] || {pass: 0, fail: 0, unsupported: 0};
    let got;
    try { got = OPS[id](t.inputs, g.dtype); } catch (e) { c.unsupported++; continue; }
    try { judge(t, got, false, g.dtype); c.pass++; } catch (e) { c.fail++; }
  }
}
console.log(JSON.stringify(out));
"""


def test_every_tait_bryan_sequence_maps_to_a_three_order():
    """Each of the 12 Tait-Bryan sequences (6 intrinsic, 6 extrinsic: three's six orders, the extrinsic
    ones reversed) passes tests of all four Euler IDs, and the 12 proper Euler sequences, which three
    lacks, are unsupported (skipped), never answered."""
    found = _script(_EULER_ORDERS, _vectors())
    for fid, per_seq in found.items():
        for seq, c in per_seq.items():
            if seq.upper() in TAIT_BRYAN:
                assert c["pass"] > 0 and c["unsupported"] == 0, (fid, seq, c)
            else:
                assert c["pass"] == c["fail"] == 0 and c["unsupported"] > 0, (fid, seq, c)
        assert {s for s in per_seq if s.upper() in TAIT_BRYAN} == set(TAIT_BRYAN) | {s.lower() for s in TAIT_BRYAN}
    # to_matrix and to_quat have no lock: every Tait-Bryan test passes, so the order map is right everywhere
    for fid in ("euler.to_matrix", "euler.to_quat"):
        assert all(c["fail"] == 0 for c in found[fid].values()), found[fid]


_EULER_SET = """
import {judge} from './check.mjs';
import fs from 'fs';
const out = [];
for (const id of ['euler.from_matrix', 'euler.from_quat']) {
  const d = JSON.parse(fs.readFileSync(`${process.argv[1]}/${id}.json`));
  for (const g of d.testGroups) for (const t of g.tests) {
    if (t.equivalence !== 'euler-set' || t.tcId % 8 !== 0) continue;
    const E = t.expected, T = t.tolerance, r = t.rotationTolerance, fl = g.dtype === 'float32' ? Math.fround : (x) => x;
    const cands = [E];
    for (const n of [0, 1, 2]) for (const k of [0.999, 1.001, 3]) for (const s of [1, -1]) {
      const a = [...E]; a[n] += s * k * T[n]; cands.push(a);
    }
    for (const k of [0.999, 1.001]) for (const s of [1, -1]) { const a = [...E]; a[0] += s * k * r; cands.push(a); }
    for (let a of cands) {
      a = a.map(fl);
      let pass = true;
      try { judge(t, a, false, g.dtype); } catch (e) { pass = false; }
      out.push([id, g.dtype, t.tcId, a, pass]);
    }
  }
}
console.log(JSON.stringify(out));
"""


def test_the_euler_set_rule_judges_as_vectors_judge_does():
    """The shared judge's euler-set rule (double-double rebuild of the rotation, geodesic, middle and
    outer angles) gives vectors_judge.judge's verdict on every candidate: the expected angles and each
    moved by just under, just over and three times its tolerance (and the first angle by the rotation
    tolerance), on an eighth of the euler-set tests of both dtypes."""
    from cgconform.crosscheck import vectors_judge as VJ
    from cgconform.properties.law import Violation
    from cgconform.spec import get

    found = _script(_EULER_SET, _vectors())
    docs = {fid: json.loads((_vectors() / f"{fid}.json").read_text()) for fid in {c[0] for c in found}}
    tests = {(fid, g["dtype"], t["tcId"]): t for fid, d in docs.items() for g in d["testGroups"] for t in g["tests"]}
    differ, verdicts = [], set()
    for fid, dtype, tc, answer, js_pass in found:
        try:
            VJ.judge(get(fid), tests[(fid, dtype, tc)], np.asarray(answer, dtype=dtype), dtype)
            py_pass = True
        except Violation:
            py_pass = False
        verdicts.add(py_pass)
        if py_pass != js_pass:
            differ.append((fid, dtype, tc, answer, js_pass))
    assert len(found) > 500 and verdicts == {True, False}
    assert differ == []


def test_stale_deviation_is_reported(tmp_path):
    kf = tmp_path / "known.json"
    kf.write_text(json.dumps({"target": "three", "deviations": [
        {"law": "quat.mul:accuracy", "dtype": "float64", "reason": "it passes: nothing to excuse"}]}))
    p, _ = _check(tmp_path, "--known", kf, "--id", "quat.mul")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "STALE deviation" in p.stdout and "quat.mul:accuracy" in p.stdout


def test_usage_errors_exit_2(tmp_path):
    assert _run("--vectors", tmp_path / "no-such-folder").returncode == 2
    assert _run().returncode == 2
    assert _run("--vectors", tmp_path, "--bogus").returncode == 2
    assert _run("--vectors", tmp_path, "--json").returncode == 2
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "quat.mul.json").write_text("{ not json")
    assert _run("--vectors", bad).returncode == 2
    assert _run("--vectors", _vectors(), "--known", tmp_path / "missing.json").returncode == 2
    assert _run("--vectors", _vectors(), "--ops", tmp_path / "missing.mjs").returncode == 2


def test_a_run_that_judged_nothing_exits_2(tmp_path):
    """No vectors files, an --id without a file, or only IDs the library lacks: nothing was checked."""
    assert _run("--vectors", tmp_path).returncode == 2
    assert _run("--vectors", _vectors(), "--id", "no.such_id").returncode == 2
    assert _run("--vectors", _vectors(), "--id", "rotvec.to_quat").returncode == 2
    assert _run("--vectors", _vectors(), "--id", "quat.mul").returncode in (0, 1)
