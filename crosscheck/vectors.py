"""Conformance vectors: every spec ID's cases with the oracle's answers, as JSON files any language
can read (vectors/<ID>.json, schema vectors/schema.json), and a target checked against them.

A file holds, per dtype, one test group per law the cases come from (the accuracy law's edge cases
and a seeded sample of its strategy, the seed's worked examples, each bad-input class, NaN input).
A test's ``expected`` is the oracle's answer correctly rounded to the group's dtype; its
``tolerance`` is the spec's bound at the exact inputs plus the rounding of ``expected`` (so that
|got - expected| <= tolerance holds for every answer within the bound of the exact one), rounded up.
Every number is written in the shortest form that reads back to the same double; non-finite values
are the strings "NaN", "Infinity", "-Infinity". Export is deterministic: Hypothesis is derandomised
(and its literal-mixing switched off, properties/runner.py), the oracle is exact.
"""
from __future__ import annotations

import hashlib
import json
import math
from fractions import Fraction
from pathlib import Path

import numpy as np

from cgconform.properties.accuracy import flat as _flat

from . import lint as L
from .vectors_judge import (VectorsError, Outcome, case_of, check, check_group, judge, load,  # noqa: F401
                            replay_command, run_test, skip_reason, skipped_group)
from .vectors_record import diff, load_record, record, record_of  # noqa: F401
from .vectors_schema import (DTYPES, EQUIVALENCES, EXPECTS, NOTES, RULES, SCHEMA, SCHEMA_NAME,  # noqa: F401
                             SCHEMA_VERSION, like, nest, num, round_up, schema_bytes, unnum)

THRESHOLD = 1e-3  # "near" for the regime flags: within 1e-3 (radians, or relative) of the edge

# Cases drawn from an ID's accuracy strategy per dtype (the conversions, where libraries differ
# most, get the most), and from each bad-input and NaN strategy.
SAMPLE = {6: 200, 7: 200, 8: 200, 9: 100}
SAMPLE_OTHER = 60
SAMPLE_BAD = 6
SAMPLE_NAN = 4


# --- export ----------------------------------------------------------------------------------------

def _draw(strategy, n: int) -> list:
    """n cases from a Hypothesis strategy, derandomised: the same on every run of the pinned version."""
    from hypothesis import HealthCheck, Phase, given, settings

    from cgconform.properties import runner  # noqa: F401  (switches off Hypothesis' literal mixing)

    out = []

    @settings(max_examples=n, derandomize=True, database=None, deadline=None, phases=(Phase.generate,),
              suppress_health_check=list(HealthCheck))
    @given(strategy)
    def collect(case):
        out.append(case)

    with np.errstate(all="ignore"):  # strategies that normalise draw zero vectors too (filtered later)
        collect()
    return out


def _key(case) -> str:
    return json.dumps({k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in sorted(case.items())},
                      default=str)


def _laws_of(fid):
    from cgconform.properties import all_laws

    return [l for l in all_laws() if l.primary == fid and l.ids == (fid,)]


def _sources(formula, dtype):
    """(law name, origin, case) for every case of the file's dtype group, in a fixed order (only
    from laws that speak about the dtype)."""
    from cgconform.properties.accuracy import example_cases, representable

    laws = {l.name.split(":", 1)[1]: l for l in _laws_of(formula.id) if dtype.name in l.dtypes}
    main = laws.get("accuracy") or laws.get("table")
    if main is None:
        return
    n = SAMPLE.get(formula.chapter, SAMPLE_OTHER)
    for case, ex in example_cases(formula, dtype):
        if representable(formula, case, ex):  # an example the dtype cannot hold exactly says nothing
            yield "seed_examples" if "seed_examples" in laws else main.name.split(":")[1], f"seed: {ex.source}", case
    for case in (main.fixed(dtype) if main.fixed else []):
        yield main.name.split(":")[1], "edge", case
    drawn = _draw(main.strategy(dtype), n) if main.strategy else []
    for case in drawn:
        yield main.name.split(":")[1], "random", case
    for case in _scaled(formula, drawn, dtype):
        yield main.name.split(":")[1], "scaled", case
    for name, l in sorted(laws.items()):
        if l.bad and dtype.name in l.dtypes:
            cases = (l.fixed(dtype) if l.fixed else []) + (_draw(l.strategy(dtype), SAMPLE_BAD) if l.strategy else [])
            for case in cases:
                yield name, "bad", case
    if "nan" in laws:
        for case in _draw(laws["nan"].strategy(dtype), SAMPLE_NAN):
            yield "nan", "nan", case


SCALED_CASES = 8  # sample cases carried to huge and tiny magnitudes, per dtype
SCALE_EXPONENT = {"float64": 600, "float32": 80}  # squares overflow (underflow) beyond 2^512 (2^-537)


def _scaled(formula, drawn, dtype) -> list:
    """The first sample cases with every point and vector input multiplied by 2^k and 2^-k (exactly,
    but for what underflows): where sums of squares and products over- and underflow. Only for IDs
    whose points and vectors carry no unit rule; the domain test drops what leaves the domain."""
    args = [a.name for a in formula.inputs if a.kind in ("point", "vector")]
    if not args:
        return []
    k = SCALE_EXPONENT[np.dtype(dtype).name]
    out = []
    for case in drawn[:SCALED_CASES]:
        for e in (k, -k):
            c = dict(case)
            for name in args:
                c[name] = (np.asarray(case[name], dtype=np.float64) * 2.0 ** e).astype(dtype)
            out.append(c)
    return out


def _inputs_json(formula, case) -> dict:
    out = {}
    for arg in formula.inputs:
        v = case[arg.name]
        out[arg.name] = nest(num, v.tolist()) if isinstance(v, np.ndarray) else v
    return out


def _members_json(formula, ans, ex, dtype):
    """(expected, tolerance, tolerance on a target that flushes subnormals or None) for each member
    of the answer set. The flushing tolerance (eta the smallest normal, as the laws allow such a
    target) is written where it differs (as doubles) from the other. The bounds' scales, like the
    answers, have their exact zeros made exact (spec.exact.settled)."""
    from cgconform.properties.accuracy import component_bounds
    from cgconform.spec import exact as X

    if formula.exact_output:
        # exact outputs: a kind, a bool, None (either), or a number the dtype holds exactly (a transpose)
        return [(nest(lambda v: v if v is None or isinstance(v, (bool, str)) else num(X.round_to(v, dtype)), m),
                 None, None) for m in ans["members"]]
    bounds = component_bounds(formula, ex, dtype, settle=True)
    flushed = component_bounds(formula, ex, dtype, flush=True, settle=True)
    out = []
    for m in ans["members"]:
        vals = _flat(m)
        rounded = [X.round_to(X.to_fraction(v), dtype) for v in vals]
        b, bf = (bounds * len(vals), flushed * len(vals)) if len(bounds) == 1 else (bounds, flushed)
        err = [abs(X.to_mp(X.to_fraction(v)) - X.to_mp(X.to_fraction(r))) for v, r in zip(vals, rounded)]
        tol = [round_up(X.to_mp(bi) + e) for bi, e in zip(b, err)]
        ftz = [round_up(X.to_mp(bi) + e) for bi, e in zip(bf, err)]
        out.append((like(m, [num(r) for r in rounded]), like(m, [num(x) for x in tol]),
                    like(m, [num(x) for x in ftz]) if ftz != tol else None))
    return out


def _number_flags(formula, case, dtype) -> set:
    """Signed zeros, subnormals, tiny and huge magnitudes among the float inputs."""
    flags = set()
    fi = np.finfo(dtype)
    for arg in formula.inputs:
        v = case[arg.name]
        if not (isinstance(v, np.ndarray) and v.dtype.kind == "f"):
            continue
        a = np.asarray(v, dtype=np.float64)
        fin = a[np.isfinite(a)]
        if np.any((a == 0) & np.signbit(a)):
            flags.add("SignedZero")
        if np.any((fin != 0) & (np.abs(fin) < fi.tiny)):
            flags.add("Subnormal")
        if np.any((fin != 0) & (np.abs(fin) < math.sqrt(fi.tiny))):
            flags.add("Tiny")
        if np.any(np.abs(fin) > math.sqrt(fi.max)):
            flags.add("Huge")
    return flags


def _regime_flags(formula, case, ex, dtype) -> list:
    """What regime the inputs are in (the flags of NOTES), decided exactly on the exact inputs (their
    Fractions, and mpmath where a square root or an angle is needed): the same flags on every machine."""
    from cgconform.spec import exact as X

    flags = _number_flags(formula, case, dtype)
    MP, near = X.MP, Fraction(THRESHOLD)
    vecs = []
    for arg in formula.inputs:
        v = case[arg.name]
        if not (isinstance(v, np.ndarray) and v.dtype.kind == "f") or not np.all(np.isfinite(v)):
            continue
        e, k, shape = ex[arg.name], arg.kind, tuple(arg.shape)
        if k in ("rotation", "matrix", "rigid") and shape in ((3, 3), (4, 4)):
            tr = e[0][0] + e[1][1] + e[2][2]
            flags |= _angle_flags(MP.acos(X.to_mp(min(Fraction(1), max(Fraction(-1), (tr - 1) / 2)))), turn=False)
            if tr + 1 < near:
                flags.add("TraceNearMinusOne")
        elif k in ("quaternion", "unit_quaternion") and shape == (4,):
            n2 = sum(x * x for x in e)
            if n2 > 0:
                flags |= _angle_flags(2 * MP.atan2(X.mp_sqrt(n2 - e[0] * e[0]), abs(X.to_mp(e[0]))), turn=False)
                if e[0] * e[0] < near * near * n2:  # |w| / |q| < 1e-3
                    flags.add("WNearZero")
            if k == "unit_quaternion" and n2 not in (0, 1):
                flags.add("NearUnit")
        elif k == "rotation_vector":
            flags |= _angle_flags(X.vnorm(e))
            if X.to_mp(X.vdot(e, e)) > MP.pi ** 2:
                flags.add("BeyondPi")
        elif k == "angle" and shape == ():
            t = abs(e)
            with MP.workprec(X.PREC_BITS + max(0, t.numerator.bit_length() - t.denominator.bit_length())):
                turns = X.to_mp(t) % (2 * MP.pi)  # exact to 2^-200 whatever the size of t
            flags |= _angle_flags(turns) | (_angle_flags(X.to_mp(t)) & {"NearTwoPi"})
        elif k in ("vector", "unit_vector", "point") and shape == (3,):
            vecs.append(e)
            if sum(x == 0 for x in e) == 2:
                flags.add("OnAxis")
            if k == "unit_vector" and X.vdot(e, e) not in (0, 1):
                flags.add("NearUnit")
    if len(vecs) == 2 and formula.chapter in (2, 7):
        n = X.vnorm(vecs[0]) * X.vnorm(vecs[1])
        if n > 0:
            c = X.to_mp(X.vdot(vecs[0], vecs[1])) / n
            if c > 1 - MP.mpf(10) ** -6:
                flags.add("Parallel")
            elif c < -1 + MP.mpf(10) ** -6:
                flags.add("Antiparallel")
    lock = _lock(formula, ex)
    if lock is not None and lock < THRESHOLD:
        flags.add("GimbalLock")
    return sorted(flags)


def _angle_flags(th, turn=True) -> set:
    """The angle flags of an exact angle (an mpf or Fraction)."""
    from cgconform.spec import exact as X

    pi, near = X.MP.pi, X.MP.mpf(THRESHOLD)
    th = X.to_mp(th) if not hasattr(th, "_mpf_") else th
    out = set()
    if th < near:
        out.add("NearZero")
    if abs(th - pi / 2) < near or abs(th - 3 * pi / 2) < near:
        out.add("NearHalfPi")
    if abs(th - pi) < near:
        out.add("NearPi")
    if turn and abs(th - 2 * pi) < near:
        out.add("NearTwoPi")
    return out


def _lock(formula, ex):
    """The Euler lock measure (|cos| or |sin| of the middle angle) where the ID has one."""
    from cgconform.spec import euler as E

    if "seq" not in ex:
        return None
    try:
        if "angles" in ex:
            from cgconform.properties.euler import lock_measure_angles

            return float(lock_measure_angles(ex["angles"], ex["seq"]))
        if "R" in ex:
            return float(E.lock_measure_matrix(ex["R"], ex["seq"]))
        if "q" in ex:
            return float(E.lock_measure_quat(ex["q"], ex["seq"]))
    except (KeyError, ValueError, TypeError, ZeroDivisionError):
        return None
    return None


def _bad_flags(formula, case, argument, rule) -> list:
    flags = {"BadInput"}
    arg = next(a for a in formula.inputs if a.name == argument)
    v = case[argument]
    if arg.kind == "choice":
        flags.add("BadChoice")
    elif isinstance(v, np.ndarray):
        a = np.asarray(v, dtype=np.float64)
        if np.any(np.isinf(a)):
            flags.add("NotFinite")
        elif a.size and np.all(a == 0):
            flags.add("ZeroNorm")
        if "unit" in rule and np.all(np.isfinite(a)):
            flags.add("NonUnit")
        if "rotation" in rule.lower() or "orthogonal" in rule.lower():
            flags.add("NotRotation")
    return sorted(flags)


def _literals(formula):
    """The seed's literal versions of this ID (the errata's planted bugs, cgconform.properties.planted):
    (erratum key, target)."""
    from cgconform.properties.planted import all_planted, planted_target

    # an erratum's literal version may break another ID than the erratum's own (the seed's mirror,
    # taken as the reflection it is presented as, breaks plane.reflect): it flags that ID's cases
    return [(p.erratum, planted_target(p)) for p in all_planted()
            if p.erratum and p.id == formula.id and p.backend == "numpy"]


def _spec_version(formula) -> str:
    """A digest of the spec's record of the ID (statement, inputs, conventions, errata, bad input,
    bound): it changes when the spec does."""
    t = formula.tolerance
    fields = [formula.id, formula.statement, [(a.name, a.shape, a.kind, a.domain, a.choices) for a in formula.inputs],
              (formula.output.name, formula.output.shape, formula.output.kind), list(formula.conventions),
              [(e.key, e.correct) for e in formula.errata], list(formula.bad_input), formula.nan_policy,
              None if t is None else (t.c, t.condition, t.why)]
    digest = hashlib.sha256(json.dumps(fields, default=str).encode()).hexdigest()[:12]
    return digest


def _generator() -> str:
    """What the vectors were made with: a change of these may change the drawn sample."""
    from importlib.metadata import version

    return "cgconform " + version("cgconform") + " (" + ", ".join(
        f"{p} {version(p)}" for p in ("hypothesis", "mpmath", "numpy")) + ")"


def build(formula, memo=None) -> dict:
    """The vectors file of one spec ID, as a dict (written by ``write``). ``memo`` (crosscheck.memo):
    the exact part of each valid test (its domain, expected values, tolerances, flags) is taken from
    it where it holds the same case, and put there otherwise."""
    from cgconform.impl.core import correctly_rounded

    literals = _literals(formula)
    groups, tc, seen, linted = [], 0, set(), []
    for dtype_name in DTYPES:
        dtype = np.dtype(dtype_name)
        by_law: dict = {}
        for law_name, origin, case in _sources(formula, dtype):
            key = _key(case)
            if (law_name, dtype_name, key) in seen:
                continue
            if origin in ("bad", "nan"):
                test = _invalid_test(formula, law_name, origin, case, dtype)
            else:
                test = _exact_part(formula, origin, case, dtype, key, memo)
                if test is None:
                    continue
            # the literal versions check no input, so bad input and NaN say nothing of the erratum; they
            # run with correctly rounded elementary functions, so that the flag is the same everywhere
            passed = []  # the literal answers this test accepts: the lint asks if they are rounding
            for key_, target in (literals if test["result"] != "invalid" else []):
                with correctly_rounded():
                    o = run_test(target, formula, test, dtype_name)
                if o.status == "fail":
                    test["flags"] = sorted(set(test["flags"]) | {"Erratum"})
                    test["comment"] += f"; the seed as written ({key_}) fails here"
                elif o.status == "pass" and isinstance(o.answer, list):
                    passed.append((key_, nest(unnum, o.answer)))
            if test["result"] != "invalid":
                f32 = _float32_part(formula, origin, case, test, dtype, key, memo)
                linted.append((test, dtype_name, lambda t=test, d=dtype_name, f=f32, p=passed:
                               L.wrong_answers(formula, t, d, f, p), [formula.id, dtype.name, origin, key]))
            seen.add((law_name, dtype_name, key))
            by_law.setdefault(law_name, []).append(test)
        for law_name, tests in by_law.items():
            for t in tests:
                tc += 1
                t["tcId"] = tc
            groups.append((dtype_name, law_name, tests))
    problems = []
    for test, d, wrong, mkey in linted:
        found, excused = L.lint_test(formula, test, d, wrong(), _reach(formula, test, d, mkey, memo))
        problems += found
        if excused:
            test["flags"] = sorted(set(test["flags"]) | {"IllConditioned"})
            test["comment"] += f"; within its inputs' rounding of: {', '.join(excused)}"
    groups = [{"dtype": d, "law": f"{formula.id}:{law_name}", "type": _group_type(tests),
               "tests": [_ordered(t) for t in tests]} for d, law_name, tests in groups]
    doc = _header(formula, groups, tc)
    if problems:
        raise L.LintError(problems, doc)
    return doc


def _reach(formula, test, dtype_name, mkey, memo):
    """The lint's input-rounding reach of a test (exact: memoised), as a callable."""
    def reach():
        hit = memo.get("input-rounding-reach-grid-32u", mkey) if memo is not None else None
        if hit is not None:
            return hit["reach"]
        r = L.input_rounding_reach(formula, test, dtype_name)
        if memo is not None:
            memo.put("input-rounding-reach-grid-32u", mkey, {"reach": r})
        return r

    return reach


def _float32_part(formula, origin, case, test, dtype, key, memo):
    """The lint's float32 answer to a float64 test (an exact part: memoised as the test is)."""
    if dtype != np.float64:
        return None
    mkey = [formula.id, dtype.name, origin, key]
    hit = memo.get("float32-answer", mkey) if memo is not None else None
    if hit is not None:
        return hit["answer"]
    answer = L.float32_answer(formula, test)
    if memo is not None:
        memo.put("float32-answer", mkey, {"answer": answer})
    return answer


def _exact_part(formula, origin, case, dtype, key, memo) -> dict | None:
    """A valid test of the case, before the Erratum flag: its expected values, tolerances, flags
    (exact functions of the case); None when the case lies outside the formula's domain."""
    from cgconform.properties.accuracy import exact_inputs
    from cgconform.properties.law import OutOfDomain

    mkey = [formula.id, dtype.name, origin, key]
    hit = memo.get("valid-test", mkey) if memo is not None else None
    if hit is not None:
        return hit["test"]
    try:
        ex = exact_inputs(formula, case)
        test = _valid_test(formula, origin, case, ex, dtype) if _in_domain(formula, ex, dtype) else None
    except OutOfDomain:
        test = None
    if memo is not None:
        memo.put("valid-test", mkey, {"test": test})
    return test


def _in_domain(formula, ex, dtype) -> bool:
    """in_domain, where an infinite condition (the outer Euler angles at the lock: the answer is
    finite, its bound not) leaves the formula's own rule to decide, as the Euler set laws do."""
    from cgconform.properties.accuracy import in_domain

    try:
        return in_domain(formula, ex, dtype)
    except ValueError:
        rule = formula.domain_for(dtype)
        return rule is not None and bool(rule(**ex))


def _group_type(tests) -> str:
    kinds = {t["result"] for t in tests}
    return "invalid" if kinds == {"invalid"} else "conformance"


ORDER = ("tcId", "comment", "flags", "inputs", "result", "equivalence", "expected", "tolerance", "expect")


def _ordered(t: dict) -> dict:
    out = {k: t[k] for k in ORDER if k in t}
    out.update({k: v for k, v in t.items() if k not in out})
    return out


def _valid_test(formula, origin, case, ex, dtype) -> dict:
    from cgconform.properties.accuracy import answers

    ans = answers(formula, ex, dtype, settle=True)  # exact zeros written as zeros, not mpmath's noise
    members = _members_json(formula, ans, ex, dtype)
    eq = ans["equivalence"]
    if eq == "any-of" and len(members) == 1:
        eq = "none"
    flags = _regime_flags(formula, case, ex, dtype)
    flags.append({"edge": "EdgeCase", "random": "Random", "scaled": "Scaled"}.get(origin, "SeedExample"))
    comment = {"edge": "edge case of the accuracy law", "random": "seeded sample of the accuracy law's strategy",
               "scaled": "a sample case with its points and vectors scaled by a huge or tiny power of two"}.get(
        origin, origin)
    t = {"comment": comment, "flags": sorted(flags), "inputs": _inputs_json(formula, case),
         "result": "valid" if eq == "none" else "acceptable"}
    if eq != "none":
        t["equivalence"] = eq
    if eq == "any-of":
        t["expected"] = [m for m, _, _ in members]
        t["tolerance"] = [b for _, b, _ in members]
        if any(f is not None for _, _, f in members):
            t["toleranceFTZ"] = [f if f is not None else b for _, b, f in members]
    else:
        t["expected"] = members[0][0]
        if members[0][1] is not None:
            t["tolerance"] = members[0][1]
        if members[0][2] is not None:
            t["toleranceFTZ"] = members[0][2]
    for k, v in ans.items():
        if k not in ("equivalence", "members"):
            t[k] = round_up(v) if hasattr(v, "_mpf_") or isinstance(v, Fraction) else nest(num, v)
    return t


def _invalid_test(formula, law_name, origin, case, dtype) -> dict:
    extra = sorted(_number_flags(formula, case, dtype))
    if origin == "nan":
        expect = "nan" if formula.nan_policy == "propagate" else "raise"
        flags, comment = ["NaNInput"], "NaN input"
    else:
        from cgconform.properties import get_law

        argument, rule = get_law(f"{formula.id}:{law_name}").bad
        flags, comment, expect = (_bad_flags(formula, case, argument, rule), f"bad input: {argument} {rule}",
                                  "raise-or-nan")
    t = {"comment": comment, "flags": sorted(set(flags) | set(extra)), "inputs": _inputs_json(formula, case),
         "result": "invalid", "expected": None, "expect": expect}
    if origin != "nan":
        t["argument"] = argument  # an error must name it (as the rejects laws require of impl)
    return t


def _header(formula, groups, n) -> dict:
    from cgconform.spec import exact as X

    t = formula.tolerance
    used = sorted({f for g in groups for test in g["tests"] for f in test["flags"]})
    eqs = sorted({test.get("equivalence", "none") for g in groups for test in g["tests"]
                  if test["result"] != "invalid"})
    expects = sorted({test["expect"] for g in groups for test in g["tests"] if test["result"] == "invalid"})
    rules = sorted({k for g in groups for test in g["tests"] for k in RULES if k in test})
    return {
        "schema": SCHEMA_NAME,
        "schemaVersion": SCHEMA_VERSION,
        "specId": formula.id,
        "specVersion": _spec_version(formula),
        "generatedBy": _generator(),
        "title": formula.title,
        "source": f"seed chapter {formula.chapter}: {formula.section}",
        "statement": formula.statement,
        "conventions": list(formula.conventions),
        "inputs": [{"name": a.name, "shape": list(a.shape), "kind": a.kind, "domain": a.domain}
                   | ({"choices": list(a.choices)} if a.choices else {}) for a in formula.inputs],
        "output": {"name": formula.output.name, "shape": list(formula.output.shape), "kind": formula.output.kind},
        "metric": "exact" if t is None else "absolute error per component",
        "bound": None if t is None else {
            "rule": "|got_i - expected_i| <= tolerance_i; tolerance_i = c (u scale_i + eta eta_scale_i) at the exact "
                    "inputs, or the spec's ceiling where that is lower (the range of a component, or a "
                    "componentwise account, named in why), plus |exact_i - expected_i|, rounded up; "
                    "toleranceFTZ, where a test has it, is the "
                    "tolerance for a target that flushes subnormals to zero (eta the smallest normal)",
            "c": t.c, "condition": t.condition, "why": t.why,
            "unitRoundoff": {d: X.unit_roundoff(d) for d in DTYPES}, "eta": {d: X.eta(d) for d in DTYPES}},
        "nanPolicy": formula.nan_policy,
        "badInput": [{"argument": a, "rule": r} for a, r in formula.bad_input],
        "errata": [{"key": e.key, "seedSays": e.seed_says, "correct": e.correct, "why": e.why} for e in formula.errata],
        "numberOfTests": n,
        "notes": {k: {"bugType": NOTES[k][0], "description": NOTES[k][1]} for k in used},
        "equivalences": {k: EQUIVALENCES[k] for k in eqs},
        **({"rules": {k: RULES[k] for k in rules}} if rules else {}),
        "expects": {k: EXPECTS[k] for k in expects},
        "testGroups": groups,
    }


def write(doc: dict, path: Path) -> None:
    """One test per line (diffs stay readable), the header indented; byte-identical for equal docs."""
    head = {k: v for k, v in doc.items() if k != "testGroups"}
    lines = [json.dumps(head, indent=1, allow_nan=False)[:-2] + ",", ' "testGroups": [']
    for gi, g in enumerate(doc["testGroups"]):
        gh = {k: v for k, v in g.items() if k != "tests"}
        lines.append("  " + json.dumps(gh, allow_nan=False)[:-1] + ', "tests": [')
        for ti, t in enumerate(g["tests"]):
            lines.append("   " + json.dumps(t, allow_nan=False, separators=(",", ":"))
                         + ("," if ti < len(g["tests"]) - 1 else ""))
        lines.append("  ]}" + ("," if gi < len(doc["testGroups"]) - 1 else ""))
    lines += [" ]", "}"]
    path.write_text("\n".join(lines) + "\n")


def export(out: Path, ids=None, progress=None, memo_dir=None) -> list[Path]:
    """vectors/<ID>.json for every spec ID (or ``ids``) and schema.json, in ``out``. ``memo_dir``: a
    folder for crosscheck.memo, where the exact part of every test is kept for the next export
    (a second export with the same code then redoes only what floating point computes: the draws
    and the seed's literal versions)."""
    from cgconform.spec import all_formulas

    from .memo import Memo

    out.mkdir(parents=True, exist_ok=True)
    (out / "schema.json").write_bytes(schema_bytes())  # the package's own, beside the files it describes
    paths = []
    formulas = [f for f in all_formulas() if not ids or f.id in ids]
    memo = Memo(memo_dir) if memo_dir else None
    problems, known = [], []
    try:
        for i, f in enumerate(formulas):
            if progress:
                progress(i, len(formulas), f.id)
            p = out / f"{f.id}.json"
            with np.errstate(all="ignore"):  # the regime flags take norms of huge inputs
                try:
                    doc = build(f, memo)
                except L.LintError as e:  # written all the same, to be read; the export fails
                    errors, listed = L.check_known(e.problems, {f.id})
                    problems += errors
                    known += listed
                    doc = e.doc
                else:
                    problems += L.check_known([], {f.id})[0]
                write(doc, p)
            paths.append(p)
    finally:
        if memo is not None:
            memo.close()
    if problems:
        raise L.LintError(problems)
    LINT_KNOWN[:] = known  # what the export leaves to KNOWN, for the command to report
    return paths


LINT_KNOWN: list = []


