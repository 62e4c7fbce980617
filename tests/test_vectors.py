"""The conformance vectors (vectors/, crosscheck/vectors.py): schema-valid, complete, reproducible,
right (impl passes them on every backend, the planted bugs fail them), and the commands that use
them: `vectors check`, `record`, `diff`, known deviations."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from cgconform.crosscheck import vectors as V
from cgconform.properties.accuracy import flat
from cgconform.properties import ImplTarget, all_laws
from cgconform.properties.law import SEVERITIES
from cgconform.spec import all_formulas, get

from cgconform.properties.planted import all_planted, planted_target

ROOT = Path(__file__).resolve().parents[1]
VEC = ROOT / "vectors"
IDS = [f.id for f in all_formulas()]
CONVERSIONS = [f.id for f in all_formulas() if f.chapter in (6, 7, 8)]


def cli(*args, timeout=900):
    return subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=ROOT, timeout=timeout)


def doc(fid):
    return json.loads((VEC / f"{fid}.json").read_text())


def cases_in(d):
    return [t for g in d["testGroups"] for t in g["tests"]]


# --- the files --------------------------------------------------------------------------------------

def test_every_spec_id_has_a_file_and_nothing_else_is_there():
    files = {p.stem for p in VEC.glob("*.json")} - {"schema"}
    assert files == set(IDS)  # every ID has an exact oracle, so every ID has vectors


def test_schema_file_is_the_exported_schema_and_a_valid_schema():
    assert json.loads((VEC / "schema.json").read_text()) == V.SCHEMA
    jsonschema.Draft202012Validator.check_schema(V.SCHEMA)


@pytest.mark.parametrize("fid", IDS)
def test_file_is_schema_valid_with_unique_tcids_and_right_counts(fid):
    d = doc(fid)
    errors = list(jsonschema.Draft202012Validator(V.SCHEMA).iter_errors(d))
    assert not errors, [f"{list(e.path)}: {e.message[:200]}" for e in errors[:3]]
    assert d["specId"] == fid
    ids = [t["tcId"] for t in cases_in(d)]
    assert ids == list(range(1, len(ids) + 1)) and d["numberOfTests"] == len(ids)
    used = {f for t in cases_in(d) for f in t["flags"]}
    assert used == set(d["notes"])  # every flag explained, no note without a test
    laws = {l.name for l in all_laws()}
    assert all(g["law"] in laws and g["law"].startswith(fid + ":") for g in d["testGroups"])
    # float32 groups hold float32 values exactly (written as the doubles they are)
    for g in d["testGroups"]:
        if g["dtype"] == "float32":
            for t in g["tests"]:
                for v in t["inputs"].values():
                    if not isinstance(v, str) and v is not None:
                        a = np.asarray(V.nest(V.unnum, v), dtype=np.float64)
                        assert np.array_equal(a.astype(np.float32).astype(np.float64), a, equal_nan=True)


def test_cases_cover_the_regimes_the_bad_input_and_the_errata():
    for fid in CONVERSIONS:
        assert doc(fid)["numberOfTests"] >= 250, fid  # several hundred per conversion
    flags = {fid: Counter(f for t in cases_in(doc(fid)) for f in t["flags"]) for fid in IDS}
    for fid in ("euler.from_matrix", "euler.from_quat", "euler.to_matrix", "euler.to_quat"):
        assert flags[fid]["GimbalLock"] >= 20, fid
    assert flags["quat.from_matrix"]["TraceNearMinusOne"] >= 10
    assert flags["rotation.align"]["Antiparallel"] >= 3 and flags["rotation.align"]["Parallel"] >= 3
    for fid in ("rotvec.from_quat", "quat.to_axis_angle", "axis_angle.from_matrix"):
        assert flags[fid]["NearPi"] >= 10 and flags[fid]["NearZero"] >= 10, fid
    for fid in IDS:
        d = doc(fid)
        f = get(fid)
        assert flags[fid]["Random"] or flags[fid]["EdgeCase"], fid
        if any(a.kind in ("point", "vector") for a in f.inputs) and flags[fid]["Random"] >= V.SCALED_CASES:
            assert flags[fid]["Scaled"], fid
        if f.examples and any(l.name == f"{fid}:seed_examples" for l in all_laws()):
            assert flags[fid]["SeedExample"], fid
        groups = {g["law"] for g in d["testGroups"]}
        for l in all_laws():  # every bad-input class of every rejects law, and NaN input
            if l.ids == (fid,) and (l.bad or l.name.endswith(":nan")):
                assert l.name in groups, l.name
    literal = {p.erratum for p in all_planted() if p.erratum and p.backend == "numpy"}
    flagged = " ".join(t["comment"] for fid in IDS for t in cases_in(doc(fid)) if "Erratum" in t["flags"])
    missing = {k for k in literal if k not in flagged}
    # the seed's normalised slerp differs from slerp only in what quat.slerp:endpoints sees (u = 0, 1 exactly,
    # bit for bit), never by more than the accuracy bound; the seed's conjugate for the inverse differs only
    # for non-unit q, outside quat.rotate's domain (its bad input, where literal versions, which check
    # nothing, are not run): no valid case can show either
    assert missing == {"seed-slerp-normalize", "seed-rotate-conjugate-as-inverse"}
    assert not any("Erratum" in t["flags"] for fid in IDS for t in cases_in(doc(fid)) if t["result"] == "invalid")


def test_expected_values_are_the_oracle_correctly_rounded():
    """Spot check by an independent path: Python's float() of the oracle's exact value (a correctly rounded
    division of integers) equals expected in float64; in float32, numpy's rounding of that double may differ
    from one correct rounding at a tie only, by one float32 ulp."""
    from cgconform.properties.accuracy import exact_inputs
    from cgconform.spec.exact import to_fraction

    for fid in ("quat.to_matrix", "rotvec.to_quat", "euclid.cross", "view.perspective"):
        f = get(fid)
        for g in doc(fid)["testGroups"]:
            for t in [t for t in g["tests"] if t["result"] == "valid"][:30]:
                exact = flat(f.oracle(**exact_inputs(f, V.case_of(f, t, g["dtype"]))))
                want = [float(np.float64(float(to_fraction(x))).astype(g["dtype"])) for x in exact]
                got = [V.unnum(x) for x in flat(t["expected"])]
                ulp32 = [float(np.spacing(np.float32(abs(w)))) for w in want]
                assert all(a == b or (g["dtype"] == "float32" and abs(a - b) <= u) for a, b, u in
                           zip(got, want, ulp32)), (fid, t["tcId"], got, want)


# --- reproducible, on every machine -------------------------------------------------------------------

@pytest.fixture(scope="session")
def memo_dir(tmp_path_factory):
    """One crosscheck.memo folder for the whole run, shared by pytest-xdist's workers: the exports
    below write the exact part of every test there, and the exports on lesser CPUs take it from
    there (what a CPU could change, they compute afresh)."""
    if os.environ.get("PYTEST_XDIST_WORKER"):  # a worker's basetemp is popen-gwN in the run's own
        return tmp_path_factory.getbasetemp().parent / "vectors-memo"  # (which pytest keeps or removes)
    return tmp_path_factory.mktemp("vectors-memo")


@pytest.mark.parametrize("fid", IDS)
def test_committed_vectors_equal_a_fresh_export(tmp_path, fid, memo_dir):
    V.export(tmp_path, [fid], memo_dir=memo_dir)
    assert (tmp_path / f"{fid}.json").read_bytes() == (VEC / f"{fid}.json").read_bytes(), (
        f"vectors/{fid}.json is not what the spec and oracle give now: "
        "run `cgconform vectors export` and review the diff")


def lower_cpus() -> dict:
    """Environments that make this machine compute as a lesser CPU would: numpy's SIMD dispatch
    levels above its baseline switched off from the top (NPY_DISABLE_CPU_FEATURES; the levels numpy
    finds here, as `numpy.show_runtime()` lists them), with the OpenBLAS kernel, torch's vector
    width and XLA's instruction set of a CPU at that level. On an x86-64 machine with AVX-512 that
    is AVX2 (X86_V3: a Zen or Haswell) and the x86-64-v2 baseline (SSE4.2); without AVX-512, the
    baseline alone."""
    import platform

    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    found = [d for d in __cpu_dispatch__ if __cpu_features__.get(d)]
    # the settings of OpenBLAS, torch and XLA that match a level: (OPENBLAS_CORETYPE, ATEN_CPU_CAPABILITY, ISA)
    if platform.machine() in ("x86_64", "AMD64"):
        found = [d for d in found if d.startswith("X86_V")]  # the levels (AVX512_ICL and the like ride on X86_V4)
        like = {"X86_V3": ("Haswell", "avx2", "AVX2"), "baseline": ("Nehalem", "default", "SSE4_2")}
    else:
        like = {"baseline": (None, "default", None)}
    out = {}
    for i in range(len(found)):  # switch off found[i:]: found[i - 1], or the baseline, is on top
        top = found[i - 1] if i else "baseline"
        blas, aten, isa = like.get(top, (None, None, None))
        env = {"NPY_DISABLE_CPU_FEATURES": " ".join(found[i:]), "OPENBLAS_CORETYPE": blas, "ATEN_CPU_CAPABILITY": aten,
               "XLA_FLAGS": isa and f"--xla_cpu_max_isa={isa}"}
        out[top] = {k: v for k, v in env.items() if v}
    return out


LOWER_CPUS = lower_cpus()


def test_this_machine_can_stand_in_for_lesser_cpus():
    """On x86-64 there is always a level below the machine's own to simulate (AVX2 has been
    everywhere since 2015; x86-64-v2 is numpy's baseline), so the byte-equality test below is never
    vacuous there; with AVX-512, as on the developers' machine, two."""
    import platform

    if platform.machine() not in ("x86_64", "AMD64"):
        pytest.skip(f"numpy's levels on {platform.machine()} are not mapped to other libraries' settings here")
    if not LOWER_CPUS and os.environ.get("NPY_DISABLE_CPU_FEATURES"):
        pytest.skip("this run is a lesser CPU already "
                    f"(NPY_DISABLE_CPU_FEATURES={os.environ['NPY_DISABLE_CPU_FEATURES']}):"
                    " its own per-ID exports above are the comparison, and there is no level below it")
    assert LOWER_CPUS and "baseline" in LOWER_CPUS, LOWER_CPUS


@pytest.mark.parametrize("cpu", sorted(LOWER_CPUS))
def test_export_is_byte_identical_on_a_lesser_cpu(tmp_path, cpu, memo_dir):
    """The whole export, made as a lesser CPU would make it (numpy's SIMD level, OpenBLAS's kernel,
    torch's and XLA's vector width: lower_cpus), is the committed vectors byte for byte. Nothing
    between the spec and the file may depend on the CPU: inputs come from correctly rounded or exact
    arithmetic (spec.crmath), expected values from the exact oracle, flags from exact criteria, and
    the seed's literal versions (the Erratum flag) run with correctly rounded sin, cos, atan2, ...
    (impl.core.correctly_rounded). Measured before that was so: 22 files differed on an AMD CPU
    without AVX-512, and under NPY_DISABLE_CPU_FEATURES or OPENBLAS_CORETYPE here.

    The exact part of each test (what mpmath and Fractions compute from the case's exact inputs)
    comes from the memo the default-CPU exports above fill, where they have run first: that part is
    the same bits on any CPU by construction (test_the_exact_part_uses_no_platform_arithmetic),
    and a case drawn differently here has a key of its own, computed afresh."""
    env = dict(os.environ, **LOWER_CPUS[cpu])
    r = subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", "vectors", "export", "--out", str(tmp_path),
                        "--memo", str(memo_dir), "--quiet"], capture_output=True, text=True, cwd=ROOT, env=env,
                       timeout=3000)
    assert r.returncode == 0, r.stderr[-2000:]
    made = sorted(p.name for p in tmp_path.glob("*.json"))
    assert made == sorted(p.name for p in VEC.glob("*.json"))
    differ = [n for n in made if (tmp_path / n).read_bytes() != (VEC / n).read_bytes()]
    assert not differ, f"under {LOWER_CPUS[cpu]} these files differ from the committed ones: {differ}"


def test_export_twice_in_one_process_is_byte_identical(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    V.export(a, ["euclid.cross", "quat.norm"])
    V.export(b, ["quat.norm", "euclid.cross"])
    for name in ("euclid.cross.json", "quat.norm.json", "schema.json"):
        assert (a / name).read_bytes() == (b / name).read_bytes()


# --- right: impl passes, planted bugs fail -----------------------------------------------------------

@pytest.mark.parametrize("backend", ["numpy", "torch"])
def test_impl_passes_every_vector(backend):
    results = V.check(ImplTarget(backend), V.load(VEC, validate=False))  # validity: the test above, per file
    bad = [(r.law, r.dtype, r.message) for r in results if r.status != "pass"]
    assert not bad, bad[:5]
    assert sum(r.examples for r in results) >= 15000


JAX_IDS = ["rotvec.from_quat", "view.ortho_zo", "quat.inverse"]  # answer sets, subnormal inputs and outputs


def test_impl_jax_passes_the_vectors_where_it_flushes_subnormals():
    """jax flushes subnormals: its Subnormal cases are not checked and toleranceFTZ applies. (All 93 IDs pass
    too, `cgconform vectors check --target impl-jax`; jax's eager dispatch makes that 80 s, so CI checks IDs
    with subnormal inputs and outputs and the answer sets.)"""
    results = V.check(ImplTarget("jax"), V.load(VEC, JAX_IDS))
    bad = [(r.law, r.dtype, r.message) for r in results if r.status != "pass"]
    assert not bad, bad[:5]


def test_planted_bugs_that_an_exported_law_catches_fail_the_vectors():
    """The vectors alone catch every planted bug (properties/planted) caught by a law whose cases they carry
    (accuracy, seed examples, bad input, NaN); 387 of the 483 numpy ones. Five others are caught only by
    laws between IDs or on exact endpoints, which a table of cases cannot express, and the batch law's 91
    only by a batch of one."""
    docs = {d["specId"]: d for d in V.load(VEC, validate=False)}
    missed = []
    for p in all_planted():
        if p.backend != "numpy":
            continue
        exported = {g["law"] for g in docs[p.id]["testGroups"]}
        if not exported & set(p.catches):
            continue
        # the groups of the laws that catch it: those must fail (the others may or may not)
        mine = dict(docs[p.id], testGroups=[g for g in docs[p.id]["testGroups"] if g["law"] in p.catches])
        if not any(r.status == "fail" for r in V.check(planted_target(p), [mine], p.dtypes)):
            missed.append(p.name)
    assert not missed


# --- the commands --------------------------------------------------------------------------------

def test_vectors_check_json_and_exit_codes(tmp_path):
    out = tmp_path / "ok.json"
    r = cli("vectors", "check", "--target", "impl-numpy", "--id", "quat.to_matrix", "--json", out, "--quiet")
    assert r.returncode == 0, r.stdout + r.stderr
    (t,) = json.loads(out.read_text())["targets"]
    assert t["status"] == "checked" and t["version"]
    fields = {"id", "law", "status", "worst", "bound", "ratio", "metric", "counterexample", "replay", "examples",
              "failing", "dtype"}
    assert all(fields <= set(x) and x["status"] == "pass" for x in t["results"])

    bad = tmp_path / "bad.json"
    r = cli("vectors", "check", "--target", "tests.targets.planted_adapters:TransposedMatrix", "--id", "quat.to_matrix",
            "--json", bad, "--quiet")
    assert r.returncode == 1, r.stdout + r.stderr
    (t,) = json.loads(bad.read_text())["targets"]
    acc = next(x for x in t["results"] if x["law"] == "quat.to_matrix:accuracy" and x["dtype"] == "float64")
    assert acc["status"] == "fail" and acc["failing"] and acc["ratio"] > 1 and acc["counterexample"]["tcId"]
    # the replay command reproduces the failure on that one test
    replay = acc["replay"].split()
    assert replay[:3] == ["cgconform", "vectors", "check"]
    r = cli(*replay[1:], "--quiet")
    assert r.returncode == 1 and "1 of 1 tests fail" in r.stdout, r.stdout

    assert cli("vectors", "check", "--target", "no-such-target").returncode == 2
    assert cli("vectors", "check", "--target", "impl-numpy", "--vectors", tmp_path / "none").returncode == 2


MUST_HAVE = ["scipy", "opencv", "kornia", "roma", "jax-scipy"]


@pytest.mark.filterwarnings("ignore::UserWarning")  # scipy warns at the gimbal lock, as documented
@pytest.mark.parametrize("name", MUST_HAVE)
def test_must_have_targets_check_record_and_diff(tmp_path, name):
    """`vectors check` on the library by the command line (JSON, exit code); record and diff in process
    (the command-line record and diff are the release test's below)."""
    from cgconform.crosscheck.targets import make_target

    ids = {"scipy": ["quat.slerp", "euler.from_matrix"], "opencv": ["rotvec.from_matrix", "rotvec.to_matrix"],
           "kornia": ["quat.to_matrix", "rotvec.to_quat"], "roma": ["quat.from_matrix", "quat.mul"],
           "jax-scipy": ["rotvec.from_quat"]}[name]
    out = tmp_path / "c.json"
    r = cli("vectors", "check", "--target", name, *[a for i in ids for a in ("--id", i)], "--json", out, "--quiet")
    (t,) = json.loads(out.read_text())["targets"]
    assert t["status"] == "checked" and t["results"], r.stderr
    failing = any(x["status"] == "fail" for x in t["results"])
    assert r.returncode == (1 if failing else 0), r.stdout
    assert any(x["status"] == "pass" for x in t["results"])
    target, docs = make_target(name), V.load(VEC, ids)
    data = V.record(target, docs)
    assert data["target"] == name and data["version"] == t["version"] and set(data["vectors"]) == set(ids)
    statuses = Counter(c["status"] for c in data["cases"].values())
    assert statuses["pass"] > 0 and statuses["fail"] == sum(len(x["failing"]) for x in t["results"])
    assert all(c["severity"] in SEVERITIES[1:] for c in data["cases"].values() if c["status"] == "fail")
    assert all(x["severity"] in SEVERITIES for x in t["results"] if x["status"] in ("pass", "fail"))
    d = V.diff(data, V.record(target, docs))  # the same library again: nothing changed
    assert d["regressions"] == 0 and not d["newlyPassing"] and not d["specChanged"], d


def test_diff_compares_failing_tests_by_their_severity_class():
    def rec(**cases):
        return {"target": "t", "version": "1", "vectors": {}, "cases": {
            k: {"law": "quat.to_matrix:accuracy", "dtype": "float64", "status": "fail", "ratio": r, "severity": sev}
            for k, (r, sev) in cases.items()}}

    before = rec(a=(5.0, "up to 10x"), b=(5.0, "up to 10x"), c=(1e14, "wrong answer"), d=(3.0, "up to 10x"),
                 e=(20.0, "up to 1e3x"))
    after = rec(a=(1e14, "wrong answer"),  # a worse class
                b=(6.0, "up to 10x"),  # the same class, within the factor
                c=(5.0, "up to 10x"),  # better
                d=(300.0, "up to 1e3x"),  # a worse class
                e=(900.0, "up to 1e3x"))  # the same class: a failing test's ratio is not compared
    d = V.diff(before, after)
    assert [r["case"] for r in d["errorGrew"]] == ["a", "d"], d
    assert [r["case"] for r in d["errorShrank"]] == ["c"] and d["regressions"] == 2


def test_diff_finds_the_regression_between_two_releases(tmp_path):
    rec1, rec2 = tmp_path / "r1.json", tmp_path / "r2.json"
    sel = ["--id", "quat.slerp", "--id", "quat.to_matrix"]
    assert cli("vectors", "record", "--target", "tests.targets.versioned:Release1", "--out", rec1,
               *sel).returncode == 0
    out = tmp_path / "d.json"
    r = cli("vectors", "diff", rec1, "--target", "tests.targets.versioned:Release2", "--json", "-")
    assert r.returncode == 1, r.stdout + r.stderr
    d = json.loads(r.stdout)  # `--json -`: the JSON alone on standard output, the text on standard error
    assert f"{d['regressions']} regressions" in r.stderr, r.stderr
    # `record` and `diff` at the top level: the old spellings, the same commands
    assert d["versions"] == {"before": "1.0", "after": "2.0"}
    assert d["newlyFailing"] and all(row["law"].startswith("quat.slerp:") for row in d["newlyFailing"])
    assert not d["newlyPassing"] and d["regressions"] == len(d["newlyFailing"]) + len(d["errorGrew"])
    # back to release 1: the same tests pass again, which is no regression
    assert cli("record", "--target", "tests.targets.versioned:Release2", "--out", rec2, *sel).returncode == 0
    r = cli("diff", rec2, "--target", "tests.targets.versioned:Release1", "--json", out)
    assert r.returncode == 0, r.stdout
    assert len(json.loads(out.read_text())["newlyPassing"]) == len(d["newlyFailing"])
    # an error grown 64 ulps, still within the bound, is a regression by the factor
    r = cli("diff", rec1, "--target", "tests.targets.versioned:Release21", "--json", out)
    d = json.loads(out.read_text())
    assert r.returncode == 1 and d["errorGrew"] and not d["newlyFailing"], r.stdout
    assert all(row["law"].startswith("quat.to_matrix:") for row in d["errorGrew"])
    assert cli("diff", rec1, "--target", "tests.targets.versioned:Release21", "--factor", "1e9").returncode == 0
    # a release without slerp: every slerp test that passed is no longer run, a regression
    r = cli("diff", rec1, "--target", "tests.targets.versioned:Release3", "--json", out)
    d = json.loads(out.read_text())
    assert r.returncode == 1 and d["noLongerRun"] and not d["removed"], r.stdout
    assert {row["law"].split(":")[0] for row in d["noLongerRun"]} == {"quat.slerp"}


def test_known_deviations_accept_only_what_they_list(tmp_path):
    target = "tests.targets.planted_adapters:TransposedMatrix"
    sel = ["--id", "quat.to_matrix", "--dtype", "float64"]
    base = tmp_path / "base.json"
    assert cli("vectors", "check", "--target", target, *sel, "--json", base, "--quiet").returncode == 1
    (t,) = json.loads(base.read_text())["targets"]
    failing = [x for x in t["results"] if x["status"] == "fail"]
    known = tmp_path / "known.json"
    devs = [{"law": x["law"], "dtype": "float64", "tcIds": x["failing"], "reason": "documented"} for x in failing]
    known.write_text(json.dumps({"target": target, "deviations": devs + [
        {"law": "quat.to_matrix:nan", "reason": "passes: stale"}]}))
    out = tmp_path / "k.json"
    r = cli("vectors", "check", "--target", target, *sel, "--known", known, "--json", out)
    assert r.returncode == 0, r.stdout
    assert "stale known deviation" in r.stdout and "quat.to_matrix:nan" in r.stdout
    res = json.loads(out.read_text())["targets"][0]["results"]
    assert {x["law"] for x in res if x["status"] == "known"} == {x["law"] for x in failing}
    # one tcId short of the failures: the gate fails again
    devs[0]["tcIds"] = devs[0]["tcIds"][1:]
    known.write_text(json.dumps({"target": target, "deviations": devs}))
    assert cli("vectors", "check", "--target", target, *sel, "--known", known, "--quiet").returncode == 1
    # the same file format gates `cgconform check` (by law and dtype): list what fails, then it passes
    first = tmp_path / "first.json"
    args = ["check", "--target", target, "--id", "quat.to_matrix", "--dtype", "float64", "--profile", "quick",
            "--quiet"]
    assert cli(*args, "--json", first).returncode == 1
    laws = sorted({x["law"] for x in json.loads(first.read_text())["targets"][0]["results"] if x["status"] == "fail"})
    known.write_text(json.dumps({"deviations": [{"law": l, "dtype": "float64", "reason": "documented"} for l in laws]}))
    r = cli(*args, "--known", known)
    assert r.returncode == 0 and "known" in r.stdout, r.stdout
    known.write_text("{not json")
    assert cli("vectors", "check", "--target", target, *sel, "--known", known).returncode == 2


# NumPy and math functions whose last bits depend on the CPU (SIMD code paths, libm's FMA variants,
# OpenBLAS's kernels): +, -, *, /, sqrt, comparisons and reductions in a fixed order do not.
PLATFORM_NUMPY = {"sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "sinh", "cosh", "tanh", "arcsinh",
                  "arccosh", "arctanh", "exp", "exp2", "expm1", "log", "log2", "log10", "log1p", "power",
                  "float_power", "hypot", "cbrt", "dot", "vdot", "inner", "matmul", "einsum", "tensordot", "linalg",
                  "deg2rad", "rad2deg", "degrees", "radians"}
PLATFORM_MATH = {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh", "acosh",
                 "atanh", "exp", "exp2", "expm1", "log", "log2", "log10", "log1p", "pow", "hypot", "cbrt", "dist",
                 "gamma", "lgamma", "erf", "erfc"}


def _platform_arithmetic(path: Path) -> list[str]:
    import ast

    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
            mod, name = node.value.id, node.attr
            if (mod in ("np", "numpy") and name in PLATFORM_NUMPY) or (mod == "math" and name in PLATFORM_MATH):
                found.append(f"{path.name}:{node.lineno}: {mod}.{name}")
        elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.MatMult):
            found.append(f"{path.name}:{node.lineno}: @ (BLAS)")
    return sorted(found, key=lambda h: int(h.split(":")[1]))


def test_the_exact_part_uses_no_platform_arithmetic():
    """What decides a verdict or a vectors file, the spec (oracles, bounds, domains), the laws and
    their strategies (properties) and the export and judge (crosscheck/vectors*.py, lint.py), computes with mpmath,
    Fractions, IEEE operations and spec.crmath's correctly rounded functions, never with a numpy or
    libm function or a BLAS product whose bits depend on the CPU. (spec.crmath itself is where the
    correctly rounded versions are made; the lint sees it too.) A lint, so that a new law cannot
    bring one back unnoticed; the byte-equality test above is the proof on this machine."""
    files = [*sorted((ROOT / "spec").glob("*.py")), *sorted((ROOT / "properties").glob("*.py")),
             *sorted((ROOT / "crosscheck").glob("vectors*.py")), ROOT / "crosscheck" / "lint.py",
             ROOT / "crosscheck" / "memo.py"]
    found = [hit for p in files for hit in _platform_arithmetic(p)]
    assert not found, found


def test_the_lint_sees_platform_arithmetic(tmp_path):
    """The lint above can fail: it finds each kind of call it forbids."""
    p = tmp_path / "probe.py"
    p.write_text("import math\nimport numpy as np\nx = np.arccos(0.5) + math.sin(1.0)\n"
                 "y = A @ B\nz = np.linalg.norm(v)\n"
                 "w = np.sqrt(2.0) + math.sqrt(2.0)\n")
    hits = _platform_arithmetic(p)
    assert [h.split(": ", 1)[1] for h in hits] == ["np.arccos", "math.sin", "@ (BLAS)", "np.linalg"]


# --- the tolerance lint ------------------------------------------------------------------------------

def _a_test(fid, dtype, where):
    doc = json.loads((VEC / f"{fid}.json").read_text())
    for g in doc["testGroups"]:
        if g["dtype"] == dtype:
            for t in g["tests"]:
                if t["result"] != "invalid" and where(t):
                    return t
    raise AssertionError(f"no such test in {fid}")


def test_the_lint_fails_a_deliberately_loose_tolerance():
    """A well-conditioned test of rotation.x passes the lint; its tolerance widened to 2^10 admits the
    transpose (the inverse rotation) and the identity, which the lint reports by name; the input-rounding
    reach does not excuse them (the problem is well-conditioned)."""
    from cgconform.crosscheck import lint as L

    f = get("rotation.x")
    t = _a_test("rotation.x", "float64", lambda t: "equivalence" not in t
                and "IllConditioned" not in t["flags"] and 0.3 < abs(V.unnum(t["expected"][1][2])) < 0.9)
    wrong = L.wrong_answers(f, t, "float64")
    found, excused = L.lint_test(f, t, "float64", wrong, lambda: L.input_rounding_reach(f, t, "float64"))
    assert not found and not excused, found
    loose = dict(t, tolerance=[[2.0 ** 10 for _ in row] for row in t["tolerance"]])
    found, excused = L.lint_test(f, loose, "float64", wrong, lambda: L.input_rounding_reach(f, loose, "float64"))
    assert any("the transpose passes" in p for p in found) and any("the identity passes" in p for p in found), found
    assert not excused


def test_the_lint_excuses_only_what_the_inputs_rounding_reaches():
    """rotation.x at the largest float: rounding the angle by u moves sin and cos anywhere, so every
    wrong answer is within reach (the test is flagged IllConditioned, and still asks for a finite answer)."""
    from cgconform.crosscheck import lint as L

    f = get("rotation.x")
    t = _a_test("rotation.x", "float64", lambda t: "IllConditioned" in t["flags"])
    assert "within its inputs' rounding of" in t["comment"]
    wrong = L.wrong_answers(f, t, "float64")
    found, excused = L.lint_test(f, t, "float64", wrong, lambda: L.input_rounding_reach(f, t, "float64"))
    assert not found and excused
    with pytest.raises(Exception):
        V.judge(f, t, np.full((3, 3), np.nan), "float64")


def test_the_lint_reach_is_measured_on_a_grid_where_the_answer_is_not_linear():
    """euler.to_quat in float32 at an angle of 7.7e6: a rounding by u moves it by 0.46 rad, by 32 u
    past 2 pi, so the other sign is within the inputs' rounding; 32 times the first move does not
    reach it (the lint flagged the test), the grid k = 1 .. 32 does. And a rotation by 5e-324, whose
    axis lies in entries on the subnormal grid: eta / 2 moves it anywhere, relative moves do not."""
    from cgconform.crosscheck import lint as L

    f = get("euler.to_quat")
    t = _a_test("euler.to_quat", "float32", lambda t: abs(V.unnum(t["inputs"]["angles"][0])) > 7e6
                and V.unnum(t["inputs"]["angles"][2]) == 1)
    other = [("other sign", [-float(V.unnum(x)) for x in t["expected"]])]
    first = L.rounding_reach(f, t, "float32", (1,))
    members = L._members(t)
    assert not L.within_input_rounding(other[0][1], members, [L.REACH * r for r in first])
    found, excused = L.lint_test(f, t, "float32", other, lambda: L.input_rounding_reach(f, t, "float32"))
    assert not found and excused == ["other sign"], (found, excused)

    g = get("axis_angle.from_matrix")
    t = _a_test("axis_angle.from_matrix", "float64", lambda t: V.unnum(t["inputs"]["R"][0][2]) == -5e-324)
    identity = [("identity", [0.0, 1.0, 0.0, 0.0])]
    assert L.lint_test(g, t, "float64", identity, lambda: L.input_rounding_reach(g, t, "float64")) == ([], ["identity"])
    assert L.rounding_reach(g, t, "float64", range(1, 33))[1:] != [0.0, 0.0, 0.0]


def test_the_known_lint_list_is_strict(monkeypatch):
    """An ID on crosscheck/lint.py's KNOWN list that lints clean is an error (the list only shrinks),
    and a finding of an ID not on it is one."""
    from cgconform.crosscheck import lint as L

    monkeypatch.setitem(L.KNOWN, "quat.slerp", "a reason")
    errors, known = L.check_known([], {"quat.slerp"})
    assert errors and "take it off the list" in errors[0]
    errors, known = L.check_known(["quat.to_matrix tcId 1 (float64): the identity passes its tolerance"], set())
    assert errors and not known


def _standard(name):
    """One of the lint's standard wrong answers of a matrix output (crosscheck.lint), by its name."""
    from cgconform.crosscheck import lint as L

    return lambda E: dict(L.standard_wrong_answers(get("rotation.align"), E))[name]


def _loose_axis_tests(dtype, wrong):
    """rotation.align's tests near antiparallel (where rounding may turn the axis and every entry with it)
    whose componentwise tolerance alone, the answer's rotation rule taken away, admits ``wrong``."""
    f = get("rotation.align")
    out = []
    doc = json.loads((VEC / "rotation.align.json").read_text())
    for g in doc["testGroups"]:
        for t in g["tests"]:
            if g["dtype"] == dtype and t["result"] != "invalid" and "Antiparallel" in t["flags"]:
                bare = {k: v for k, v in t.items() if k not in ("trace", "traceTolerance")}
                try:
                    V.judge(f, bare, np.asarray(wrong(np.asarray(t["expected"], dtype=float).tolist()), dtype=dtype),
                            dtype)
                except AssertionError:
                    continue
                out.append((t, bare))
    return out


@pytest.mark.parametrize("dtype,name,wrong", [
    ("float64", "mirror", _standard("mirror (rows 0 and 1 swapped, det -1)")),
    ("float32", "identity", _standard("identity"))])
def test_a_rotation_whose_axis_rounding_may_turn_keeps_its_angle_and_det(dtype, name, wrong):
    """The lint's last two findings (issue 14): near antiparallel the componentwise tolerance of
    rotation.align admits the mirrored half-turn (float64) and the identity (float32); the rule
    "traceTolerance" (det > 0, the trace of the exact angle) rejects both, and impl meets it."""
    from cgconform.impl import axis_angle as I
    from cgconform.properties.law import Violation

    f = get("rotation.align")
    found = _loose_axis_tests(dtype, wrong)
    assert found, f"no rotation.align test in {dtype} where the componentwise tolerance alone admits the {name}"
    for t, _ in found:
        W = np.asarray(wrong(np.asarray(t["expected"], dtype=float).tolist()), dtype=dtype)
        with pytest.raises(Violation, match="not a rotation" if name == "mirror" else "trace"):
            V.judge(f, t, W, dtype)
        got = I.rotation_align(np.asarray(t["inputs"]["a"], dtype=dtype), np.asarray(t["inputs"]["b"], dtype=dtype))
        assert V.judge(f, t, np.asarray(got), dtype) <= 1


def test_a_zero_for_a_tiny_angle_fails_the_vectors():
    """The relative bounds (issue 14): a tiny nonzero angle answered 0 fails euclid.angle's vectors,
    rotvec.from_matrix's near the identity too."""
    for fid in ("euclid.angle", "rotvec.from_matrix"):
        f = get(fid)
        t = _a_test(fid, "float64", lambda t: 0 < max(abs(V.unnum(x)) for x in np.ravel(t["expected"])) < 1e-17)
        with pytest.raises(Exception):
            V.judge(f, t, np.zeros(np.shape(t["expected"])), "float64")


def test_tightness_is_tolerance_over_error_per_id(tmp_path):
    """`vectors tightness` from a record: the inverse of each judged test's ratio, its median and
    largest per ID; an exact answer (ratio 0) is counted, not divided by; invalid tests and exact
    outputs (no ratio) are not judged; an empty record is exit 2, as is neither --record nor --target."""
    from cgconform.crosscheck import lint as L

    def case(status, ratio, fid="quat.norm"):
        c = {"law": f"{fid}:accuracy", "dtype": "float64", "status": status, "ratio": ratio, "answer": 1.0}
        return dict(c, severity="up to 10x") if status == "fail" else c

    cases = {"quat.norm#1": case("pass", 0.5), "quat.norm#2": case("pass", 0.25), "quat.norm#3": case("pass", 0.0),
             "quat.norm#4": case("fail", 4.0), "quat.norm#5": case("pass", None),
             "affine.types#1": case("pass", None, "affine.types")}
    rec = {"schema": "cgconform-record", "schemaVersion": 1, "target": "t", "version": "1", "vectors": {},
           "cases": cases}
    (row,) = L.tightness(rec)
    assert row == {"id": "quat.norm", "judged": 4, "exact": 1, "median": 2.0, "largest": 4.0, "smallest": 0.25}
    assert "| quat.norm | 4 | 1 | 2 | 4 | 0.25 |" in L.tightness_table([row])
    p = tmp_path / "rec.json"
    p.write_text(json.dumps(rec))
    r = cli("vectors", "tightness", "--record", p)
    assert r.returncode == 0 and "| quat.norm | 4 | 1 |" in r.stdout, r.stderr
    p.write_text(json.dumps(dict(rec, cases={"affine.types#1": cases["affine.types#1"]})))
    assert cli("vectors", "tightness", "--record", p).returncode == 2
    assert cli("vectors", "tightness").returncode == 2
