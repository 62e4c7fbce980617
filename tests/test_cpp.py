"""Eigen 3.4 and glm 0.9.9 (C++) against the conformance vectors: crosscheck/cpp (build/check, its
known deviations, the planted mapping bugs of build/check-planted from tests/targets/cpp_planted.cpp,
the judge's rules, its usage errors).

Needs g++ and the Debian packages libeigen3-dev, libglm-dev and nlohmann-json3-dev (`make setup`);
without them the tests fail, never skip. The binaries are built here (crosscheck/cpp/Makefile) when
missing or older than their sources. The vectors: the committed vectors/ folder.
"""
from __future__ import annotations

import copy
import fcntl
import json
import math
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HERE = ROOT / "crosscheck" / "cpp"
BUILD = HERE / "build"
CHECK = BUILD / "check"
PLANTED_CHECK = BUILD / "check-planted"
KNOWN = {"eigen": HERE / "known-eigen.json", "glm": HERE / "known-glm.json"}
TARGET = {"eigen": ("Eigen", "3.4.0"), "glm": ("glm", "0.9.9.8")}
HEADERS = {"libeigen3-dev": "/usr/include/eigen3/Eigen/Geometry", "libglm-dev": "/usr/include/glm/glm.hpp",
           "nlohmann-json3-dev": "/usr/include/nlohmann/json.hpp"}
LIBS = sorted(KNOWN)

# every spec ID each mapping covers (a mapping dropped or added must be noticed here)
MAPPED = {
    "eigen": sorted("""
        affine.point_difference affine.point_plus_vector affine.scalar_multiple affine.vector_sum axis_angle.from_matrix
        axis_angle.to_matrix euclid.cross euclid.distance euclid.dot euclid.norm euclid.normalize euler.from_matrix
        euler.from_quat euler.to_matrix euler.to_quat line.point_distance plane.point_distance quat.conjugate
        quat.from_axis_angle quat.from_matrix quat.inverse quat.mul quat.norm quat.rotate quat.slerp
        quat.to_axis_angle quat.to_matrix rotation.2d rotation.align rotation.x rotation.y rotation.z transform.apply
        transform.compose transform.instance transform.invert transform.rigid_inverse transform.rotate_x
        transform.rotate_y transform.rotate_z transform.scale transform.translation
    """.split()),
    "glm": sorted("""
        affine.interpolate affine.point_difference affine.point_plus_vector affine.scalar_multiple affine.vector_sum
        axis_angle.to_matrix euclid.angle euclid.cross euclid.distance euclid.dot euclid.norm euclid.normalize
        euclid.vector_projection euler.from_matrix euler.from_quat euler.to_matrix euler.to_quat plane.reflect
        quat.conjugate quat.from_axis_angle quat.from_matrix quat.inverse quat.mul quat.norm quat.rotate quat.slerp
        quat.to_axis_angle quat.to_matrix rotation.2d rotation.align rotation.x rotation.y rotation.z transform.apply
        transform.compose transform.invert transform.rotate_x transform.rotate_y transform.rotate_z transform.scale
        transform.translation view.frustum view.frustum_zo view.look_at view.ortho view.ortho_zo view.perspective
        view.viewport
    """.split()),
}

BOTH = ("float64", "float32")


def _both(law, why, dtypes=BOTH):
    return [(law, dt, why) for dt in dtypes]


# The libraries' failures on the vectors: findings (each reason read off the library's source in
# /usr/include and checked against the failing tests' answers; not documented behaviour, so not in
# known-*.json). Listed here so that the full run is green while they stand; a finding that goes
# away shows up as a stale deviation, a new failing group as a failure. docs/cpp.md has the tcIds.
_AA_DIAG = "AngleAxis::toRotationMatrix's diagonal (1 - c) a_i^2 + c: on the axis (1 - c) + c, which rounds off 1"
_NO_CHECK_Q = "never checks |q| = 1 and documents no such precondition: a non-unit q gives a finite answer"
FINDINGS = {
    "eigen": [
        *_both("axis_angle.to_matrix:accuracy", "AngleAxis::toRotationMatrix: (1 - cos(angle)) * axis as such, 0 for "
                                                "tiny angles: the K^2 terms are lost"),
        *_both("euclid.distance:accuracy", "(B - A).norm() is sqrt(squaredNorm()): the squares over- or underflow"),
        *_both("euclid.norm:accuracy", "norm() is sqrt(squaredNorm()): the squares over- or underflow"),
        *_both("euclid.normalize:accuracy", "normalized() divides by sqrt(squaredNorm()): the squares over- or "
                                            "underflow (a vector whose squares underflow to 0 comes back unchanged)"),
        *_both("euler.from_matrix:nan", "eulerAngles(i, j, i) reads 7 of R's 9 entries: a NaN in R_ij or R_ik "
                                        "never reaches the angles"),
        *_both("euler.to_matrix:accuracy", "the documented AngleAxis product is a Quaternion, then toRotationMatrix: "
                                           "entries near 0 are differences of O(1) products (~u absolute)"),
        *_both("line.point_distance:accuracy", "ParametrizedLine::distance is sqrt of the squaredNorm of "
                                               "diff - (d . diff) d: the squares over- or underflow"),
        *_both("quat.inverse:accuracy", "inverse() is conjugate() / squaredNorm(): the squares over- or underflow"),
        *_both("quat.inverse:rejects", "inverse() of the zero quaternion is the zero quaternion (its source's "
                                       "'invalid result to flag the error', not documented)"),
        *_both("quat.inverse:nan", "inverse(): a NaN squared norm fails n2 > 0, so NaN input gets the zero "
                                   "quaternion flag, not NaN"),
        *_both("quat.norm:accuracy", "norm() is sqrt(squaredNorm()): the squares over- or underflow"),
        *_both("quat.to_axis_angle:nan", "AngleAxis(q) with v = 0 never reads w: [NaN, 0, 0, 0] is angle 0 about "
                                         "e_x"),
        *_both("rotation.align:accuracy", "FromTwoVectors: sqrt(2 (1 + a.b)) cancels near antiparallel, an SVD axis "
                                          "within dummy_precision of it (another half-turn than the spec's at "
                                          "antiparallel), normalized()'s squares over- or underflow"),
        *_both("rotation.align:rejects", "FromTwoVectors(0, b): normalized() passes the zero vector through and the "
                                         "answer is the identity"),
        *_both("rotation.align:rejects_b", "FromTwoVectors(a, 0): normalized() passes the zero vector through and "
                                           "the answer is the identity"),
        *[f for ax in "xyz" for f in _both(f"rotation.{ax}:accuracy", _AA_DIAG)],
        *[f for ax in "xyz" for f in _both(f"transform.rotate_{ax}:accuracy", _AA_DIAG)],
        *_both("transform.invert:accuracy", "inverse() of a 4x4 by cofactors (LU/arch/InverseSize4.h): products of "
                                            "three or four entries overflow float", ("float32",)),
    ],
    "glm": [
        *_both("axis_angle.to_matrix:accuracy", "rotate(): temp = (1 - cos(angle)) * axis as such, 0 for tiny "
                                                "angles: the K^2 terms are lost"),
        *_both("euclid.angle:accuracy", "angle() is acos(clamp(dot(x, y), -1, 1)) of the normalized inputs: no "
                                        "digits near 0 and pi; normalize's squares over- or underflow"),
        *_both("euclid.distance:accuracy", "distance = length(p1 - p0) = sqrt(dot): the squares over- or underflow"),
        *_both("euclid.norm:accuracy", "length = sqrt(dot(v, v)): the squares over- or underflow"),
        *_both("euclid.normalize:accuracy", "normalize = v * inversesqrt(dot(v, v)): the squares over- or "
                                            "underflow"),
        *_both("euclid.vector_projection:accuracy", "proj = dot(x, N) / dot(N, N) * N: the squares over- or "
                                                    "underflow"),
        *_both("euler.from_quat:accuracy", "eulerAngles at the gimbal lock: roll and pitch are atan2s of two "
                                           "entries that are both rounding noise (only pitch has a fallback): the "
                                           "rebuilt rotation is off by up to pi"),
        *_both("quat.inverse:accuracy", "inverse(q) = conjugate(q) / dot(q, q): the squares over- or underflow"),
        *_both("quat.norm:accuracy", "length(q) = sqrt(dot(q, q)): the squares over- or underflow"),
        *_both("quat.rotate:rejects", f"q * v {_NO_CHECK_Q}"),
        ("quat.slerp:accuracy", "float64", "slerp divides sin((1 - a) t) x + sin(a t) z by sin(t) last: a subnormal "
                                           "component's rounding grows by 1 / sin(t)"),
        *_both("quat.slerp:rejects_q1", f"slerp {_NO_CHECK_Q}"),
        *_both("quat.slerp:rejects_q2", f"slerp {_NO_CHECK_Q}"),
        *_both("quat.to_axis_angle:accuracy", "angle(q): 2 asin|v| for |w| > cos(1/2) whatever w's sign (the inverse "
                                              "rotation for w < 0), 2 acos(w) rounding to fl(pi) < pi for w just below "
                                              "0 (so the axis keeps v's sign); axis(q) = v / sqrt(1 - w w) cancels, "
                                              "and is e_z once 1 - w w rounds to 0"),
        *_both("quat.to_axis_angle:rejects", f"angle(q), axis(q): {_NO_CHECK_Q}"),
        *_both("quat.to_matrix:rejects", f"mat3_cast {_NO_CHECK_Q}"),
        *_both("rotation.align:accuracy", "rotation(orig, dest): the identity for cos >= 1 - epsilon, a half-turn "
                                          "about cross(e_z, orig) for cos < -1 + epsilon (at antiparallel another "
                                          "than the spec's), sqrt(2 (1 + cos)) cancels"),
        ("transform.invert:accuracy", "float32", "inverse(mat4) by cofactors: products of three or four entries "
                                                 "overflow float"),
        *_both("view.frustum:accuracy", "frustum: 2 far near / (far - near) overflows"),
        ("view.frustum_zo:accuracy", "float64", "frustumRH_ZO: far near / (far - near) overflows"),
        *[f for fn in ("frustum", "frustum_zo") for arg in ("far", "near", "right", "top")
          for f in _both(f"view.{fn}:rejects_{arg}", "frustum never checks near > 0, far > near, left != right, "
                                                     "bottom != top: +-Infinity entries or a finite matrix")],
        *_both("view.look_at:accuracy", "lookAt's normalize(center - eye) and normalize(cross(f, up)): the "
                                        "squares over- or underflow"),
        *_both("view.look_at:rejects", "lookAt(eye, eye, up): NaN in the 12 computed entries, and the constant row "
                                       "0 0 0 1 (not NaN throughout)"),
        *_both("view.look_at:rejects_up", "lookAt never checks up against the view direction: a finite matrix from "
                                          "the rounding of f x up, or NaN but in the row 0 0 0 1"),
        *[f for fn in ("ortho", "ortho_zo") for arg in ("far", "right", "top")
          for f in _both(f"view.{fn}:rejects_{arg}", "ortho never checks left != right, bottom != top, "
                                                     "near != far: +-Infinity entries")],
        *_both("view.perspective:accuracy", "perspective: 2 far near / (far - near) over- or underflows"),
        *[f for arg in ("aspect", "far", "fovy")
          for f in _both(f"view.perspective:rejects_{arg}", "perspective never checks aspect > 0, far > near, "
                                                            "0 < fovy < pi (its assert compares aspect with epsilon, "
                                                            "in debug builds)")],
        *[f for arg in ("height", "width")
          for f in _both(f"view.viewport:rejects_{arg}", "project never checks width, height >= 0: mirrored window "
                                                         "coordinates")],
    ],
}

# planted bug -> (library, spec ID, a group it breaks that the library's own mapping passes, dtype)
BUGS = {
    "eigen_quat_xyzw": ("eigen", "quat.to_matrix", "quat.to_matrix:accuracy", "float64"),
    "eigen_euler_unreversed": ("eigen", "euler.from_matrix", "euler.from_matrix:accuracy", "float64"),
    "glm_matrix_transposed": ("glm", "quat.to_matrix", "quat.to_matrix:accuracy", "float32"),
    "glm_perspective_degrees": ("glm", "view.perspective", "view.perspective:accuracy", "float64"),
}


def _vectors() -> Path:
    vec = ROOT / "vectors"
    if not vec.is_dir():
        pytest.fail(f"no vectors folder at {vec} (cgconform vectors export writes it)")
    return vec


def _build() -> None:
    """The headers there (else fail: `make setup`), then crosscheck/cpp's Makefile (a no-op when the
    binaries are up to date), one process at a time (pytest -n runs several)."""
    missing = [pkg for pkg, h in HEADERS.items() if not os.path.isfile(h)]
    if missing:
        pytest.fail(f"the headers of {', '.join(missing)} are missing: run `make setup` (it installs "
                    "libeigen3-dev libglm-dev nlohmann-json3-dev and builds crosscheck/cpp)")
    if shutil.which("make") is None or shutil.which("g++") is None:
        pytest.fail("make and g++ are needed to build crosscheck/cpp: run `make setup`")
    BUILD.mkdir(exist_ok=True)
    with open(BUILD / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        p = subprocess.run(["make", "-C", str(HERE), "-j2"], capture_output=True, text=True, timeout=900)
    if p.returncode != 0 or not (CHECK.is_file() and PLANTED_CHECK.is_file()):
        pytest.fail(f"building crosscheck/cpp failed (run `make setup`):\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")


@pytest.fixture(scope="module", autouse=True)
def _built():
    _build()


def _run(*args, binary=CHECK, env=None):
    return subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True, timeout=300,
                          env={**os.environ, **(env or {})})


def _check(tmp_path, lib, *args, binary=CHECK, name="out.json", vectors=None, env=None):
    out = tmp_path / name
    p = _run("--lib", lib, "--vectors", vectors or _vectors(), "--json", out, *args, binary=binary, env=env)
    return p, (json.loads(out.read_text()) if out.exists() else None)


def _group(doc, law, dtype):
    return next(r for r in doc["results"] if r["law"] == law and r["dtype"] == dtype)


def _known_plus_findings(tmp, lib) -> Path:
    known = json.loads(KNOWN[lib].read_text())
    known["deviations"] += [{"law": law, "dtype": dt, "reason": f"finding: {why}"} for law, dt, why in FINDINGS[lib]]
    kf = tmp / f"known+findings-{lib}.json"
    kf.write_text(json.dumps(known))
    return kf


@pytest.fixture(scope="module")
def full(tmp_path_factory):
    """Each library's whole run with its known deviations plus the findings (as deviations)."""
    tmp = tmp_path_factory.mktemp("cpp")
    return {lib: _check(tmp, lib, "--known", _known_plus_findings(tmp, lib), name=f"{lib}.json") for lib in LIBS}


@pytest.mark.parametrize("lib", LIBS)
def test_full_run_passes_with_known_deviations_and_findings(full, lib):
    p, doc = full[lib]
    assert p.returncode == 0, p.stdout[-4000:] + p.stderr
    assert (doc["target"], doc["version"]) == TARGET[lib]
    assert "STALE" not in p.stdout, [line for line in p.stdout.splitlines() if line.startswith("STALE")]
    assert not any(r["status"] == "fail" for r in doc["results"])


@pytest.mark.parametrize("lib", LIBS)
def test_every_mapped_id_has_passing_groups_in_both_dtypes(full, lib):
    _, doc = full[lib]
    assert doc["mapped"] == MAPPED[lib]
    # each mapping gets tests right in both dtypes (a failing group still has passing tests)
    for dtype in BOTH:
        passing = {r["law"].split(":")[0] for r in doc["results"]
                   if r["dtype"] == dtype and r["examples"] > len(r.get("failing") or [])}
        assert sorted(set(MAPPED[lib]) - passing) == [], dtype
    # an unmapped ID is reported as skipped, not silently dropped
    assert any(r["status"] == "skip" and r["law"].startswith("quat.bisect:") for r in doc["results"])


@pytest.mark.parametrize("lib", LIBS)
def test_findings_fail_without_the_findings_list(tmp_path, lib):
    p, doc = _check(tmp_path, lib, "--known", KNOWN[lib])
    assert p.returncode == 1, p.stdout[-2000:] + p.stderr
    failing = {(r["law"], r["dtype"]) for r in doc["results"] if r["status"] == "fail"}
    assert failing == {(law, dt) for law, dt, _ in FINDINGS[lib]}
    assert len(FINDINGS[lib]) == len(failing)  # no finding listed twice
    assert doc["stale"] == []  # every documented deviation is used
    assert not {law for law, _, _ in FINDINGS[lib]} & {d["law"] for d in json.loads(KNOWN[lib].read_text())
                                                        ["deviations"]}


@pytest.mark.parametrize("bug", sorted(BUGS))
def test_planted_bug_is_caught(tmp_path, bug):
    """The planted mapping fails tests of its group that the library's own mapping passes (the same
    binary, the bug switched on by --plant)."""
    lib, fid, law, dtype = BUGS[bug]
    good, gdoc = _check(tmp_path, lib, "--known", KNOWN[lib], "--id", fid, binary=PLANTED_CHECK, name="good.json")
    assert good.returncode in (0, 1), good.stderr
    g0 = _group(gdoc, law, dtype)
    passed_before = set(range(1, 10 ** 6)) - set(g0["failing"])
    p, doc = _check(tmp_path, lib, "--known", KNOWN[lib], "--id", fid, "--plant", bug, binary=PLANTED_CHECK,
                    name="bad.json")
    assert p.returncode == 1, p.stdout + p.stderr
    assert doc["planted"] == bug
    g = _group(doc, law, dtype)
    assert g["status"] == "fail" and set(g["failing"]) & passed_before, g


def test_planted_bugs_are_not_in_the_real_binary(tmp_path):
    p = _run("--lib", "eigen", "--vectors", _vectors(), "--plant", "eigen_quat_xyzw")
    assert p.returncode == 2 and "no planted bugs" in p.stderr
    p = _run("--lib", "glm", "--vectors", _vectors(), "--plant", "eigen_quat_xyzw", binary=PLANTED_CHECK)
    assert p.returncode == 2 and "eigen" in p.stderr
    p = _run("--lib", "glm", "--vectors", _vectors(), "--plant", "no_such_bug", binary=PLANTED_CHECK)
    assert p.returncode == 2


def test_results_do_not_depend_on_the_cpus_libm_variants(tmp_path):
    """glibc picks FMA/AVX2 versions of sin, cos, atan2, ... at load time on CPUs that have them;
    with those switched off (the x86-64 baseline's) every answer is the same, bit for bit."""
    ids = ["--id", "euler.from_quat", "euler.to_matrix", "quat.slerp", "rotation.align", "view.perspective",
           "axis_angle.to_matrix", "euclid.angle"]
    for lib in LIBS:
        recs = []
        for env in (None, {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX,-FMA4"}):
            rec = tmp_path / f"{lib}-{len(recs)}.rec"
            p = _run("--lib", lib, "--vectors", _vectors(), "--record", rec, *ids, env=env)
            assert p.returncode in (0, 1), p.stderr
            recs.append(rec.read_text())
        assert recs[0] == recs[1] and recs[0].count("\n") > 1000, lib


def test_stale_deviation_is_reported(tmp_path):
    kf = tmp_path / "known.json"
    kf.write_text(json.dumps({"target": "Eigen", "deviations": [
        {"law": "quat.mul:accuracy", "dtype": "float64", "reason": "it passes: nothing to excuse"}]}))
    p, _ = _check(tmp_path, "eigen", "--known", kf, "--id", "quat.mul")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "STALE deviation" in p.stdout and "quat.mul:accuracy" in p.stdout


def test_known_deviation_needs_all_failing_tcids(tmp_path):
    """A deviation with tcIds covers a failing group only when it lists every failing test."""
    law = "view.ortho:rejects_far"
    _, doc = _check(tmp_path, "glm", "--id", "view.ortho", name="plain.json")
    failing = _group(doc, law, "float64")["failing"]
    assert len(failing) >= 2, failing
    for tcids, status in ((failing[1:], "fail"), (failing, "known")):
        kf = tmp_path / "known.json"
        kf.write_text(json.dumps({"target": "glm", "deviations": [
            {"law": law, "dtype": "float64", "tcIds": tcids, "reason": "listed"}]}))
        _, doc = _check(tmp_path, "glm", "--known", kf, "--id", "view.ortho")
        assert _group(doc, law, "float64")["status"] == status


# --- the judge's rules: each must be able to fail ------------------------------------------------

def _bump(x, by):
    return x + by if isinstance(x, (int, float)) else x


def _flat(v):
    return [y for x in v for y in _flat(x)] if isinstance(v, list) else [v]


def _nudge_first(expected, tol, k=3.0):
    """expected with its first numeric component moved by k times its tolerance."""
    e, t = copy.deepcopy(expected), _flat(tol)
    if isinstance(e, list):
        row = e
        while isinstance(row[0], list):
            row = row[0]
        row[0] = _bump(row[0], k * t[0])
        return e
    return _bump(e, k * t[0])


def _tol0(t):
    return _flat(t["tolerance"])[0] > 0


def _transpose(R):
    return [list(r) for r in zip(*R)]


# (spec ID, which passing test, the change, "pass" or "fail", a word of the failure message)
RULES = [
    ("quat.mul", lambda t: t["result"] == "valid" and _tol0(t), lambda t: t.update(expected=_nudge_first(t["expected"],
                                                                                          t["tolerance"])),
     "fail", "tolerance"),
    ("quat.from_matrix", lambda t: t.get("equivalence") == "sign",
     lambda t: t.update(expected=[-x for x in t["expected"]]), "pass", None),
    ("quat.from_matrix", lambda t: t.get("equivalence") == "sign" and _tol0(t),
     lambda t: t.update(expected=_nudge_first(t["expected"], t["tolerance"])), "fail", "tolerance"),
    ("quat.to_matrix", lambda t: t.get("equivalence") == "any-of",
     lambda t: t.update(expected=t["expected"][::-1], tolerance=t["tolerance"][::-1]), "pass", None),
    ("quat.to_matrix", lambda t: t.get("equivalence") == "any-of" and all(_flat(tl)[0] > 0 for tl in t["tolerance"]),
     lambda t: t.update(expected=[_nudge_first(e, tl) for e, tl in zip(t["expected"], t["tolerance"])]),
     "fail", "tolerance"),
    ("rotation.align", lambda t: "traceTolerance" in t,
     lambda t: t.update(trace=t["trace"] + 3 * t["traceTolerance"]), "fail", "traceTolerance"),
    ("axis_angle.from_matrix", lambda t: t.get("equivalence") == "unit-axis" and _tol0(t),
     lambda t: t.update(expected=_nudge_first(t["expected"], t["tolerance"])), "fail", "tolerance"),
    ("euler.from_matrix", lambda t: t.get("outerJudged") is True,
     lambda t: t["expected"].__setitem__(0, t["expected"][0] + 2 * math.pi), "pass", None),
    ("euler.from_matrix", lambda t: t.get("outerJudged") is True,
     lambda t: t["expected"].__setitem__(1, t["expected"][1] + 3 * t["tolerance"][1]), "fail", "middle angle"),
    ("euler.from_matrix", lambda t: t.get("outerJudged") is True,
     lambda t: t["expected"].__setitem__(2, t["expected"][2] + 3 * t["tolerance"][2]), "fail", "third angle"),
    ("euler.from_matrix", lambda t: t.get("outerJudged") is True,
     lambda t: t.update(outerJudged=False, expected=[t["expected"][0] + 0.5, t["expected"][1],
                                                     t["expected"][2] - 0.5]), "pass", None),
    ("euler.from_matrix", lambda t: t.get("equivalence") == "euler-set" and t["rotation"] != _transpose(t["rotation"])
     and abs(t["rotation"][0][1] - t["rotation"][1][0]) > 0.1,
     lambda t: t.update(rotation=_transpose(t["rotation"])), "fail", "rebuilt rotation"),
    ("transform.translation", lambda t: t["result"] == "valid" and t["expected"][0][3] not in (0, "NaN"),
     lambda t: t["expected"][0].__setitem__(3, math.nextafter(t["expected"][0][3], math.inf)), "fail", "expected"),
    ("transform.translation", lambda t: t["result"] == "valid",
     lambda t: t["expected"][0].__setitem__(3, None), "pass", None),
    ("quat.norm", lambda t: t.get("expect") == "nan", lambda t: t.update(expect="raise"), "fail", "expected raise"),
]


def test_each_rule_can_fail(tmp_path):
    """Tests that Eigen passes, changed (in a copy of their files) so that the file's own rule must
    reject the same answer, or must still accept it: componentwise tolerances, sign, any-of, the trace
    rule, unit-axis, the Euler set (rebuilt rotation, middle angle, outer angles mod 2 pi and only
    where outerJudged), exact outputs and their null components, an invalid test's expect."""
    ids = sorted({r[0] for r in RULES})
    base = tmp_path / "base.rec"
    p = _run("--lib", "eigen", "--vectors", _vectors(), "--record", base, "--id", *ids)
    assert p.returncode in (0, 1), p.stderr
    passed = {(r["specId"], r["tcId"]) for r in map(json.loads, base.read_text().splitlines()) if r["status"] == "pass"}
    docs = {fid: json.loads((_vectors() / f"{fid}.json").read_text()) for fid in ids}
    used, changed = set(), {}
    for n, (fid, which, change, want, word) in enumerate(RULES):
        test = next(t for g in docs[fid]["testGroups"] if g["dtype"] == "float64" for t in g["tests"]
                    if (fid, t["tcId"]) in passed and (fid, t["tcId"]) not in used and which(t))
        used.add((fid, test["tcId"]))
        change(test)
        changed[(fid, test["tcId"])] = (n, want, word)
    mod = tmp_path / "vectors"
    mod.mkdir()
    for fid, d in docs.items():
        (mod / f"{fid}.json").write_text(json.dumps(d))
    rec = tmp_path / "mod.rec"
    p = _run("--lib", "eigen", "--vectors", mod, "--record", rec)
    assert p.returncode in (0, 1), p.stderr
    got = {(r["specId"], r["tcId"]): r for r in map(json.loads, rec.read_text().splitlines())}
    for key, (n, want, word) in changed.items():
        assert got[key]["status"] == want, (n, RULES[n][0], key, got[key])
        if word:
            assert word in got[key]["message"], (n, key, got[key]["message"])
    # the unchanged tests keep their verdicts
    assert {k for k, r in got.items() if r["status"] == "pass"} == (passed - set(changed)) | {
        k for k, (_, want, _) in changed.items() if want == "pass"}


def test_usage_errors_exit_2(tmp_path):
    vec = _vectors()
    assert _run().returncode == 2
    assert _run("--lib", "eigen").returncode == 2
    assert _run("--lib", "numpy", "--vectors", vec).returncode == 2
    assert _run("--lib", "eigen", "--vectors", tmp_path / "no-such-folder").returncode == 2
    assert _run("--lib", "eigen", "--vectors", vec, "--bogus").returncode == 2
    assert _run("--lib", "eigen", "--vectors", vec, "--known", tmp_path / "missing.json").returncode == 2
    assert _run("--lib", "glm", "--vectors", vec, "--known", KNOWN["eigen"]).returncode == 2  # another target's
    assert _run("--lib", "eigen", "--vectors", vec, "--id", "no.such_id").returncode == 2
    # a run that judged nothing has no verdict
    p = _run("--lib", "eigen", "--vectors", vec, "--id", "quat.bisect")
    assert p.returncode == 2 and "nothing judged" in p.stderr
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "quat.mul.json").write_text("{ not json")
    assert _run("--lib", "eigen", "--vectors", bad).returncode == 2
    # a vectors file of another schema version, or one missing a field, is refused before anything is judged
    d = json.loads((vec / "quat.mul.json").read_text())
    for name, broken in (("v1", {**d, "schemaVersion": 1}),
                         ("notol", {**d, "testGroups": [{**d["testGroups"][0], "tests": [
                             {k: v for k, v in d["testGroups"][0]["tests"][0].items() if k != "tolerance"}]}]})):
        folder = tmp_path / name
        folder.mkdir()
        (folder / "quat.mul.json").write_text(json.dumps(broken))
        p = _run("--lib", "eigen", "--vectors", folder)
        assert p.returncode == 2 and p.stdout == "", (name, p.stdout, p.stderr)
