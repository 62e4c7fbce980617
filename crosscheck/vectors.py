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
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np

from cgconform.properties.accuracy import flat as _flat
from cgconform.properties.law import SEVERITIES, severity_rank, worse_key

from . import lint as L
from .inputs import InputFileError, read_json, schema_error, validator

SCHEMA_NAME = "cgconform-vectors"
SCHEMA_VERSION = 2  # 2: the rules beside the tolerance (RULES)
DTYPES = ("float64", "float32")
THRESHOLD = 1e-3  # "near" for the regime flags: within 1e-3 (radians, or relative) of the edge

# Cases drawn from an ID's accuracy strategy per dtype (the conversions, where libraries differ
# most, get the most), and from each bad-input and NaN strategy.
SAMPLE = {6: 200, 7: 200, 8: 200, 9: 100}
SAMPLE_OTHER = 60
SAMPLE_BAD = 6
SAMPLE_NAN = 4

NOTES = {
    "SeedExample": ("Seed", "a worked example of the seed (the lecture), with the spec's corrected answer"),
    "Erratum": ("SeedErratum", "the seed's formula as written (the erratum named in the comment) gives a wrong "
                               "answer here: a library that transcribed the lecture literally fails it"),
    "EdgeCase": ("EdgeCase", "a deterministic edge case of the accuracy law (identity, half-turns, lock, axes)"),
    "Random": ("Sample", "drawn by the accuracy law's edge-biased strategy, seeded (derandomised Hypothesis)"),
    "Scaled": ("Magnitude", "a sample case with its points and vectors multiplied by 2^600 or 2^-600 (float32: "
                            "2^80, 2^-80): naive sums of squares and products over- or underflow"),
    "NearZero": ("SmallAngle", "rotation angle within 1e-3 of 0: series branches, 1 - cos and sin(x)/x cancellation"),
    "NearHalfPi": ("Branch", "an angle within 1e-3 of pi/2 (or 3 pi/2): tan and branch boundaries"),
    "NearPi": ("HalfTurn", "rotation angle within 1e-3 of pi: the axis from sin(theta) fails, the sign is a choice"),
    "NearTwoPi": ("FullTurn", "an angle within 1e-3 of 2 pi (or a rotation vector near length 2 pi)"),
    "BeyondPi": ("LongRotationVector", "a rotation vector longer than pi: same rotation as a shorter one"),
    "TraceNearMinusOne": ("Branch", "trace of the rotation within 1e-3 of -1: the w-from-trace branch of "
                                    "matrix-to-quaternion loses all digits; Shepperd's method must pick another"),
    "WNearZero": ("HalfTurn", "quaternion w within 1e-3 of 0 (relative): a rotation near a half-turn"),
    "GimbalLock": ("GimbalLock", "the middle Euler angle within 1e-3 of the lock: the outer angles are a set, "
                                 "only their sum or difference is determined"),
    "Parallel": ("Degenerate", "two vectors within 1e-6 of parallel: cross products vanish"),
    "Antiparallel": ("Degenerate", "two vectors within 1e-6 of antiparallel: the rotation between them has no "
                                   "unique axis"),
    "OnAxis": ("Axis", "a vector on a coordinate axis (two zero components)"),
    "NearUnit": ("NonUnitInput", "a unit input off unit by a few u (within the spec's 8 u): the answer as written "
                                 "and the normalised reading's are both right"),
    "SignedZero": ("SignedZero", "a -0.0 among the inputs: atan2 and copysign branches"),
    "Subnormal": ("Underflow", "a subnormal among the inputs; a target that flushes subnormals to zero (FTZ/DAZ) "
                               "may skip these cases (and uses toleranceFTZ, where a test gives one)"),
    "Tiny": ("Underflow", "a nonzero input below sqrt of the smallest normal: naive sums of squares underflow"),
    "Huge": ("Overflow", "an input above sqrt of the largest float: naive sums of squares overflow"),
    "BadInput": ("BadInput", "outside the formula's domain: must raise, or give NaN in every component"),
    "NonUnit": ("BadInput", "a quaternion or axis that must be unit and is not (zero included)"),
    "ZeroNorm": ("BadInput", "a zero vector or quaternion where a direction is needed"),
    "NotRotation": ("BadInput", "a matrix that is not a rotation (not orthogonal, or det -1)"),
    "NotFinite": ("BadInput", "an infinite input"),
    "BadChoice": ("BadInput", "an unknown choice (an Euler sequence no convention has)"),
    "NaNInput": ("NaN", "a NaN among the inputs: NaN must come out (or an error, where the spec says raise)"),
    "IllConditioned": ("IllConditioned", "the tolerance admits a standard wrong answer (named in the comment) that "
                                         "rounding the inputs by u reaches: the problem cannot tell it from the "
                                         "right one; the test still requires a finite answer within the tolerance "
                                         "(crosscheck/lint.py)"),
}

EQUIVALENCES = {
    "none": "one answer: |got_i - expected_i| <= tolerance_i for every component i",
    "sign": "q and -q are one rotation: expected or its negation, componentwise within tolerance",
    "any-of": "expected and tolerance are lists of alternatives; any one, componentwise within its tolerance",
    "either": "an exact output whose null components may take either value",
    "unit-axis": "[theta, axis] at theta = 0: theta within tolerance[0], any axis with | |axis| - 1 | <= "
                 "axisNormTolerance",
    "euler-set": "Euler angles (the outer ones a set at the lock): in the canonical ranges (Tait-Bryan middle in "
                 "[-pi/2, pi/2], proper middle in [0, pi], outer angles in (-pi, pi], the bounds rounded to the "
                 "dtype); the rotation the answer builds (exactly) within rotationTolerance radians of `rotation`, "
                 "in the geodesic angle 2 asin(|A - B|_F / (2 sqrt 2)); the middle angle within tolerance[1]; the "
                 "outer angles, modulo 2 pi, within theirs where outerJudged",
}

# Rules a test may carry beside its componentwise tolerance, each named by the field that sets it.
RULES = {
    "traceTolerance": "the answer is a proper rotation by the exact angle, whatever its axis (rotation.align near "
                      "antiparallel, where rounding may turn the axis and with it every entry): det(got) > 0 and "
                      "|got_00 + got_11 + got_22 - trace| <= traceTolerance, decided exactly, beside the "
                      "componentwise tolerance",
}

EXPECTS = {
    "raise-or-nan": "bad input: an error, or NaN in every output component; a finite answer is silently wrong",
    "nan": "NaN input: a NaN in the output (the spec propagates NaN; an error is a violation)",
    "raise": "NaN input where the spec says raise: an error",
}


# The JSON Schema of a vectors file (written as vectors/schema.json by export).
# A value and a tolerance are written as type lists, not anyOf alternatives: the same files are
# valid, and jsonschema checks them 2.5 times as fast (it tries each alternative of an anyOf).
_NUMBER = {"anyOf": [{"type": "number"}, {"enum": ["NaN", "Infinity", "-Infinity"]}]}
_VALUE = {"type": ["number", "string", "boolean", "null", "array"], "items": {"$ref": "#/$defs/value"}}  # NaN: a string
_TOL = {"type": ["number", "string", "array"], "minimum": 0, "if": {"type": "string"}, "then": {"const": "Infinity"},
        "items": {"$ref": "#/$defs/tolerance"}}
SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "$id": "https://cgconform.invalid/vectors/schema.json",
    "title": f"{SCHEMA_NAME} {SCHEMA_VERSION}: conformance vectors of one spec ID",
    "type": "object",
    "$defs": {
        "value": _VALUE,
        "tolerance": _TOL,
        "test": {
            "type": "object",
            "required": ["tcId", "comment", "flags", "inputs", "result", "expected"],
            "additionalProperties": False,
            "properties": {
                "tcId": {"type": "integer", "minimum": 1},
                "comment": {"type": "string"},
                "flags": {"type": "array", "items": {"enum": sorted(NOTES)}, "uniqueItems": True},
                "inputs": {"type": "object", "additionalProperties": {"$ref": "#/$defs/value"}},
                "result": {"enum": ["valid", "acceptable", "invalid"]},
                "equivalence": {"enum": sorted(EQUIVALENCES)},
                "expected": {"$ref": "#/$defs/value"},
                "tolerance": {"$ref": "#/$defs/tolerance"},
                "expect": {"enum": sorted(EXPECTS)},
                "rotation": {"type": "array", "items": {"type": "array", "items": {"type": "number"}}},
                "rotationTolerance": {"type": "number", "minimum": 0},
                "outerJudged": {"type": "boolean"},
                "axisNormTolerance": {"type": "number", "minimum": 0},
                "trace": {"type": "number"},
                "traceTolerance": {"type": "number", "minimum": 0},
                "toleranceFTZ": {"$ref": "#/$defs/tolerance"},
                "argument": {"type": "string"},
            },
            "allOf": [
                {"if": {"properties": {"result": {"const": "invalid"}}},
                 "then": {"required": ["expect"], "properties": {"expected": {"type": "null"}}}},
                {"if": {"properties": {"result": {"const": "acceptable"}}},
                 "then": {"required": ["equivalence"], "properties": {"equivalence": {"not": {"const": "none"}}}}},
                {"if": {"properties": {"result": {"const": "valid"}}}, "then": {"not": {"required": ["equivalence"]}}},
                {"if": {"properties": {"equivalence": {"const": "euler-set"}}, "required": ["equivalence"]},
                 "then": {"required": ["rotation", "rotationTolerance", "outerJudged", "tolerance"]}},
                {"if": {"properties": {"equivalence": {"const": "unit-axis"}}, "required": ["equivalence"]},
                 "then": {"required": ["axisNormTolerance", "tolerance"]}},
                {"if": {"required": ["traceTolerance"]}, "then": {"required": ["trace", "tolerance"]}},
                {"if": {"properties": {"equivalence": {"const": "any-of"}}, "required": ["equivalence"]},
                 "then": {"properties": {"expected": {"type": "array", "minItems": 2},
                                         "tolerance": {"type": "array", "minItems": 2}}}},
            ],
        },
    },
    "required": ["schema", "schemaVersion", "specId", "specVersion", "generatedBy", "conventions", "inputs", "output",
                 "metric", "bound", "nanPolicy", "numberOfTests", "notes", "testGroups"],
    # a file whose metric is not exact has a tolerance on every test that is not invalid
    "if": {"properties": {"metric": {"not": {"const": "exact"}}}},
    "then": {"properties": {"testGroups": {"items": {"properties": {"tests": {"items": {
        "if": {"properties": {"result": {"not": {"const": "invalid"}}}}, "then": {"required": ["tolerance"]}}}}}}}},
    "properties": {
        "schema": {"const": SCHEMA_NAME},
        "schemaVersion": {"const": SCHEMA_VERSION},
        "specId": {"type": "string", "pattern": "^[a-z0-9_]+\\.[a-z0-9_.]+$"},
        "specVersion": {"type": "string"},
        "generatedBy": {"type": "string"},
        "conventions": {"type": "array", "items": {"type": "string"}},
        "inputs": {"type": "array", "items": {"type": "object", "required": ["name", "shape", "kind"]}},
        "output": {"type": "object", "required": ["name", "shape", "kind"]},
        "metric": {"enum": ["exact", "absolute error per component"]},
        "bound": {"oneOf": [{"type": "null"}, {"type": "object", "required": ["rule", "c", "condition", "why"]}]},
        "nanPolicy": {"enum": ["propagate", "raise"]},
        "numberOfTests": {"type": "integer", "minimum": 1},
        "notes": {"type": "object", "additionalProperties": {
            "type": "object", "required": ["bugType", "description"]}},
        "testGroups": {"type": "array", "minItems": 1, "items": {
            "type": "object", "required": ["dtype", "law", "type", "tests"],
            "properties": {"dtype": {"enum": list(DTYPES)}, "law": {"type": "string"},
                           "type": {"enum": ["conformance", "invalid"]},
                           "tests": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/test"}}}}},
    },
}


# --- numbers ---------------------------------------------------------------------------------------

def num(x):
    """A float as JSON: the shortest decimal that reads back to the same double; non-finite as text."""
    if isinstance(x, (bool, str)) or x is None:
        return x
    x = float(x)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "Infinity" if x > 0 else "-Infinity"
    return x


def unnum(x):
    if isinstance(x, str):
        return {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}.get(x, x)
    return x


def _nest(f, v):
    if isinstance(v, (list, tuple)):
        return [_nest(f, x) for x in v]
    return f(v)


def _like(template, values):
    """``values`` (flat) in the nesting of ``template``."""
    it = iter(values)

    def go(t):
        return [go(x) for x in t] if isinstance(t, (list, tuple)) else next(it)

    return go(template)


def _up(x) -> float:
    """An mpf or Fraction rounded up to a double (a tolerance must never be rounded down)."""
    from cgconform.spec import exact as X

    f = float(X.to_mp(x) if not hasattr(x, "_mpf_") else x)
    if not math.isfinite(f):
        return f
    if X.to_fraction(f) < X.to_fraction(x):
        f = math.nextafter(f, math.inf)
    return f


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
    from cgconform.properties.accuracy import _example_cases, representable

    laws = {l.name.split(":", 1)[1]: l for l in _laws_of(formula.id) if dtype.name in l.dtypes}
    main = laws.get("accuracy") or laws.get("table")
    if main is None:
        return
    n = SAMPLE.get(formula.chapter, SAMPLE_OTHER)
    for case, ex in _example_cases(formula, dtype):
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
        out[arg.name] = _nest(num, v.tolist()) if isinstance(v, np.ndarray) else v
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
        return [(_nest(lambda v: v if v is None or isinstance(v, (bool, str)) else num(X.round_to(v, dtype)), m),
                 None, None) for m in ans["members"]]
    bounds = component_bounds(formula, ex, dtype, settle=True)
    flushed = component_bounds(formula, ex, dtype, flush=True, settle=True)
    out = []
    for m in ans["members"]:
        vals = _flat(m)
        rounded = [X.round_to(X.to_fraction(v), dtype) for v in vals]
        b, bf = (bounds * len(vals), flushed * len(vals)) if len(bounds) == 1 else (bounds, flushed)
        err = [abs(X.to_mp(X.to_fraction(v)) - X.to_mp(X.to_fraction(r))) for v, r in zip(vals, rounded)]
        tol = [_up(X.to_mp(bi) + e) for bi, e in zip(b, err)]
        ftz = [_up(X.to_mp(bi) + e) for bi, e in zip(bf, err)]
        out.append((_like(m, [num(r) for r in rounded]), _like(m, [num(x) for x in tol]),
                    _like(m, [num(x) for x in ftz]) if ftz != tol else None))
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
            from cgconform.properties.euler import _lock_measure

            return float(_lock_measure(ex["angles"], ex["seq"]))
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
    record = [formula.id, formula.statement, [(a.name, a.shape, a.kind, a.domain, a.choices) for a in formula.inputs],
              (formula.output.name, formula.output.shape, formula.output.kind), list(formula.conventions),
              [(e.key, e.correct) for e in formula.errata], list(formula.bad_input), formula.nan_policy,
              None if t is None else (t.c, t.condition, t.why)]
    digest = hashlib.sha256(json.dumps(record, default=str).encode()).hexdigest()[:12]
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
                    passed.append((key_, _nest(unnum, o.answer)))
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
            t[k] = _up(v) if hasattr(v, "_mpf_") or isinstance(v, Fraction) else _nest(num, v)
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
    (out / "schema.json").write_text(json.dumps(SCHEMA, indent=1) + "\n")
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


# --- reading and judging ------------------------------------------------------------------------

class VectorsError(InputFileError):
    """No vectors where they were looked for, or a vectors file that cgconform cannot use."""


def _no_vectors(folder, why, ids=(), hint=True) -> VectorsError:
    return VectorsError(f"no conformance vectors{' for ' + ', '.join(ids) if ids else ''} in {folder}: {why}"
                        + ("; `cgconform vectors export` writes them" if hint else ""))


def load(folder: Path, ids=None, every_id: bool = True, validate: bool = True) -> list[dict]:
    """The vectors files in ``folder`` (those of the spec IDs ``ids`` only, when given), each valid
    against SCHEMA and readable by this cgconform (its spec IDs, their inputs). JSON files of other
    kinds beside them are left alone. VectorsError, naming the folder or the file and why: no such
    folder; no vectors in it; no file for an ID of ``ids`` (for any one of them when ``every_id``,
    else for all of them); a file that is not JSON (truncated), of a schema name or version this
    cgconform does not read, invalid against the schema, or for a spec ID or inputs it lacks."""
    folder = Path(folder)
    if not folder.is_dir():
        raise _no_vectors(folder, "no such folder" if not folder.exists() else "not a folder")
    files = sorted(p for p in folder.glob("*.json") if p.name != "schema.json")
    if not files:
        raise _no_vectors(folder, "it has no .json files (besides schema.json)")
    found = []
    for p in files:
        try:
            data = p.read_bytes()
        except OSError as e:
            raise VectorsError(f"vectors file {p}: cannot be read: {e.strerror or e}") from None
        doc = read_json(p, "vectors file", data)
        if _is_vectors(p, doc):
            found.append((p, data, doc))
    if not found:
        raise _no_vectors(folder, f"no .json file in it is a {SCHEMA_NAME} file (\"schema\": \"{SCHEMA_NAME}\"; "
                                  f"{len(files)} looked at)")
    if ids:
        want = list(dict.fromkeys(ids))
        found = [x for x in found if x[2].get("specId") in want]
        missing = [i for i in want if i not in {x[2]["specId"] for x in found}]
        if missing and (every_id or len(missing) == len(want)):
            from cgconform.spec import all_formulas

            unknown = [i for i in missing if i not in {f.id for f in all_formulas()}]
            raise _no_vectors(folder, f"none of its files is for {'it' if len(missing) == 1 else 'them'}" + (
                f" ({', '.join(unknown)}: no such spec ID, see `cgconform spec list`)" if unknown else ""), missing,
                hint=len(unknown) < len(missing))
    seen = {}
    for p, data, doc in found:
        if validate:
            _validate(p, data, doc)
        fid = doc.get("specId")
        if fid in seen:
            raise VectorsError(f"vectors files {seen[fid]} and {p} both hold spec ID {fid}: keep one")
        seen[fid] = p
    return [doc for _, _, doc in found]


def _is_vectors(path, doc) -> bool:
    """Whether a JSON file is a vectors file (by its "schema"); VectorsError for one of a schema
    name or version that this cgconform does not read."""
    name = doc.get("schema") if isinstance(doc, dict) else None
    if not isinstance(name, str) or not name.startswith(SCHEMA_NAME):
        return False
    reads = f"this cgconform reads {SCHEMA_NAME!r} version {SCHEMA_VERSION} only"
    if name != SCHEMA_NAME:
        raise VectorsError(f"vectors file {path}: $.schema: {name!r} is not a schema name cgconform knows: {reads}")
    if "schemaVersion" in doc and doc["schemaVersion"] != SCHEMA_VERSION:
        raise VectorsError(f"vectors file {path}: $.schemaVersion: {doc['schemaVersion']!r} is not understood: {reads}")
    return True


_VALIDATOR = _SCHEMA_DIGEST = None  # built once a process


def _validate(path, data: bytes, doc) -> None:
    """VectorsError unless the file is valid against SCHEMA and readable by this cgconform.

    Validating is slow (jsonschema in pure Python: about a second a file, 1.5 to 2 minutes for the
    93 committed files), so a file's content digest is remembered, per schema digest, in the user's
    cache once it has validated: the same bytes against the same schema (and jsonschema release)
    need no second look, and any change to the file is validated afresh. What depends on this
    cgconform's spec (its IDs, their inputs) is cheap and checked every time."""
    global _VALIDATOR
    marker = _cache_marker(data)
    if marker is None or not marker.exists():
        if _VALIDATOR is None:
            _VALIDATOR = validator(SCHEMA)
        err = schema_error(_VALIDATOR, doc)
        if err:
            raise VectorsError(f"vectors file {path}: {err}")
        if marker is not None:
            try:
                marker.parent.mkdir(parents=True, exist_ok=True)
                marker.touch()
            except OSError:  # a read-only cache: validate every time
                pass
    err = _unreadable(doc)
    if err:
        raise VectorsError(f"vectors file {path}: {err}")


def _cache_marker(data: bytes):
    """The cache file that says these bytes are valid against SCHEMA ($XDG_CACHE_HOME/cgconform, or
    ~/.cache/cgconform), or None when there is no home for it."""
    import importlib.metadata
    import os

    global _SCHEMA_DIGEST
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    if not os.path.isabs(base):
        return None
    if _SCHEMA_DIGEST is None:
        blob = json.dumps(SCHEMA, sort_keys=True) + importlib.metadata.version("jsonschema")
        _SCHEMA_DIGEST = hashlib.sha256(blob.encode()).hexdigest()[:16]
    return Path(base) / "cgconform" / "validated" / f"{_SCHEMA_DIGEST}-{hashlib.sha256(data).hexdigest()}"


def _unreadable(doc) -> str | None:
    """Why this cgconform cannot check a schema-valid file: a spec ID it lacks, a test whose inputs
    are not the ID's; None when it can."""
    from cgconform.spec import get

    try:
        formula = get(doc["specId"])
    except KeyError:
        return f"$.specId: {doc['specId']!r} is not a spec ID of this cgconform (`cgconform spec list`)"
    names = sorted(a.name for a in formula.inputs)
    for i, g in enumerate(doc["testGroups"]):
        for j, t in enumerate(g["tests"]):
            if sorted(t["inputs"]) != names:
                return (f"$.testGroups[{i}].tests[{j}].inputs: has {', '.join(sorted(t['inputs'])) or 'none'}; "
                        f"the inputs of {formula.id} are {', '.join(names)}")
    return None


def case_of(formula, test, dtype_name) -> dict:
    """The test's inputs as the laws' case: numpy arrays of the group's dtype, choices as given."""
    case = {}
    for arg in formula.inputs:
        v = test["inputs"][arg.name]
        case[arg.name] = v if isinstance(v, str) or v is None else np.asarray(_nest(unnum, v), dtype=dtype_name)
    return case


def _a_value(h) -> bool:
    return isinstance(h, (bool, str)) or (isinstance(h, (int, float)) and math.isfinite(h))


def _ratio(e: Fraction, b: Fraction) -> float:
    try:
        return float(e / b)
    except OverflowError:
        return math.inf


def judge(formula, test, got, dtype_name, flush: bool = False) -> float | None:
    """A valid or acceptable test against the target's answer, by the file's rule: the worst
    component's |got - expected| / tolerance (None for exact outputs). Raises Violation above 1.
    ``flush``: the target flushes subnormals, and toleranceFTZ (where given) is its tolerance."""
    from cgconform.properties.law import Measured, Violation
    from cgconform.spec import exact as X

    eq = test.get("equivalence", "none")
    if formula.exact_output:
        have = _flat(np.asarray(got).tolist()) if not isinstance(got, str) else [got]
        want = [unnum(w) for w in _flat(test["expected"])]
        if len(have) != len(want) or any(w is not None and h != w for h, w in zip(have, want)):
            raise Violation(f"got {have}, expected {want}", math.inf)
        if any(w is None and not _a_value(h) for h, w in zip(have, want)):
            raise Violation(f"got {have}: a null component (either answer) still needs a finite answer", math.inf)
        return None
    got = np.asarray(got)
    if got.dtype != np.dtype(dtype_name):
        raise Violation(f"dtype not preserved: {dtype_name} in, {got.dtype} out", math.inf)
    want_shape = np.shape(test["expected"][0] if eq == "any-of" else test["expected"])
    if got.shape != want_shape:  # the right values in another shape (an extra batch axis) are not the answer
        raise Violation(f"answered an array of shape {got.shape}, not {want_shape}", math.inf, severity="wrong answer")
    have = _flat(got.tolist())
    if not all(math.isfinite(h) for h in have):
        raise Violation(f"non-finite output {have}", math.inf, severity="NaN or inf")
    tolerance = test["toleranceFTZ"] if flush and "toleranceFTZ" in test else test["tolerance"]
    if eq == "euler-set":
        from cgconform.properties.euler import euler_set_judge

        return euler_set_judge(have, test["inputs"]["seq"], np.dtype(dtype_name), test["expected"],
                               tolerance, test["rotation"], test["rotationTolerance"], test["outerJudged"])
    if eq == "any-of":
        members = list(zip(test["expected"], tolerance))
    elif eq == "sign":
        members = [(test["expected"], tolerance), (_nest(lambda x: -unnum(x), test["expected"]), tolerance)]
    else:
        members = [(test["expected"], tolerance)]
    best, detail = math.inf, ""
    for want, tol in members:
        want, tol = [unnum(w) for w in _flat(want)], _flat(tol)
        if eq == "unit-axis":
            want, tol = want[:1], tol[:1]
        if len(have) != len(_flat(test["expected"] if eq != "any-of" else test["expected"][0])):
            raise Violation(f"got {len(have)} components, expected {len(want)}", math.inf)
        worst, at, err, inside = 0.0, 0, 0.0, True
        for i, (h, w, b) in enumerate(zip(have, want, tol)):
            e = abs(Fraction(h) - Fraction(w))
            inside = inside and e <= Fraction(b)  # decided exactly; the ratio is for the report
            r = _ratio(e, Fraction(b))
            if r > worst or i == 0:  # |error| may pass the largest float (+-1e308 answered for -+1e308)
                worst, at, err = r, i, _ratio(e, Fraction(1))
        worst = min(worst, 1.0) if inside else max(worst, math.nextafter(1.0, math.inf))
        if worst < best:
            best = Measured(worst, err, tol[at], magnitude=abs(float(want[at])))
            detail = (f"component {at}: got {have[at]!r}, expected {want[at]!r}, "
                      f"|error| {err:.3g} > tolerance {tol[at]:.3g}")
    if eq == "unit-axis" and math.isfinite(best):
        n = X.MP.sqrt(sum((X.to_mp(Fraction(h)) ** 2 for h in have[1:]), X.MP.mpf(0)))
        e = float(abs(n - 1))
        if e > test["axisNormTolerance"]:
            raise Violation(f"| |axis| - 1 | = {e:.3g} > {test['axisNormTolerance']:.3g}",
                            e / test["axisNormTolerance"])
    if best > 1:
        raise Violation(detail, best)
    if "traceTolerance" in test:
        best = max(best, _rotation_rule(have, test), key=float)
    return best


def _rotation_rule(have: list, test: dict):
    """RULES["traceTolerance"] on a 3x3 answer (flat): its ratio, or Violation."""
    from cgconform.properties.law import Measured, Violation

    R = [[Fraction(have[3 * i + j]) for j in range(3)] for i in range(3)]
    det = (R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) - R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0])
           + R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]))
    if det <= 0:
        raise Violation(f"det = {float(det):.3g}: not a rotation", math.inf, severity="wrong answer")
    e = abs(R[0][0] + R[1][1] + R[2][2] - Fraction(unnum(test["trace"])))
    tol = Fraction(test["traceTolerance"])
    r = _ratio(e, tol)
    r = min(r, 1.0) if e <= tol else max(r, math.nextafter(1.0, math.inf))
    m = Measured(r, float(e), float(tol), metric="absolute error of the trace",
                 magnitude=abs(float(unnum(test["trace"]))))
    if r > 1:
        raise Violation(f"trace {float(R[0][0] + R[1][1] + R[2][2])!r}, the exact angle's {test['trace']!r}: "
                        f"|error| {float(e):.3g} > traceTolerance {float(tol):.3g}", m)
    return m


# --- a target against the vectors ------------------------------------------------------------------

@dataclass
class Outcome:
    """One test on one target: pass | fail | unsupported | not-checked, the error in units of the
    tolerance, what the target answered (or raised), and why it failed."""

    status: str
    ratio: float | None = None
    answer: object = None
    message: str = ""
    severity: str = ""  # of a failure (properties.law.SEVERITIES)


def run_test(target, formula, test, dtype_name) -> Outcome:
    from cgconform.properties.accuracy import flushes
    from cgconform.properties.law import Violation
    from cgconform.properties.target import TargetError, Unsupported
    from cgconform.spec.errors import DomainError

    if flushes(target) and "Subnormal" in test["flags"]:
        return Outcome("not-checked", message="subnormal input on a target that flushes subnormals")
    case = case_of(formula, test, dtype_name)
    try:
        with np.errstate(all="ignore"):
            got = target.call(formula.id, **case)
    except Unsupported as e:
        return Outcome("unsupported", message=str(e))
    except (DomainError, TargetError) as e:
        what = type(getattr(e, "original", e)).__name__
        why = _rejection(formula, test, target, e)
        if why is None:
            return Outcome("pass", answer=f"raises {what}")
        return Outcome("fail", math.inf, f"raises {what}", f"raised {what}: {e} ({why})", "raised")
    answer = _nest(num, np.asarray(got).tolist()) if not isinstance(got, str) else got
    if test["result"] == "invalid":
        arr = np.asarray(got, dtype=float)
        ok = {"raise": False, "nan": bool(np.any(np.isnan(arr))), "raise-or-nan": bool(np.all(np.isnan(arr)))}
        if ok[test["expect"]]:
            return Outcome("pass", answer=answer)
        return Outcome("fail", math.inf, answer, f"{test['comment']}: gave {answer} ({EXPECTS[test['expect']]})",
                       "wrong answer")
    try:
        r = judge(formula, test, got, dtype_name, flushes(target))
    except Violation as v:
        return Outcome("fail", v.ratio if v.ratio is not None else math.inf, answer, str(v), v.severity)
    return Outcome("pass", r, answer)


def _rejection(formula, test, target, e) -> str | None:
    """None when the error rejects the test's input as the laws require (rejects_law, nan_law): a
    DomainError naming the bad argument; from another library, its own ValueError or ArithmeticError
    (KeyError for a bad choice), unless the target is strict. Else why not."""
    from cgconform.spec.errors import DomainError

    if test["result"] != "invalid" or test["expect"] == "nan":
        return "an error where an answer (or NaN) is due"
    if isinstance(e, DomainError):
        arg = test.get("argument")
        return None if arg is None or e.argument == arg else f"the error names {e.argument!r}, not {arg!r}"
    if test["expect"] == "raise":
        return "the spec's NaN policy asks for a DomainError"
    from cgconform.properties.accuracy import own_rejection

    return (None if own_rejection(formula, target, test.get("argument", ""), e)
            else "not a rejection of the input (a crash)")


def skip_reason(target_name: str, supported: bool, target_dtypes, fid: str, dtype: str) -> str:
    """Why a test group is not run on a target ("" when it is): it lacks the ID, or does not
    compute in the group's dtype."""
    if not supported:
        return f"target lacks {fid}"
    if dtype not in target_dtypes:
        return f"{target_name} computes in {', '.join(target_dtypes)} only"
    return ""


def skipped_group(target_name: str, fid: str, group: dict, why: str, tc=None, outcomes=None):
    """The result of a group not run (``why``); its tests are recorded as unsupported in
    ``outcomes``, so that `diff` sees a dropped function."""
    from cgconform.properties import LawResult

    res = LawResult(group["law"], (fid,), target_name, group["dtype"], "skip", message=why)
    res.failing = []
    if outcomes is not None:
        for test in group["tests"]:
            if tc is None or test["tcId"] in tc:
                outcomes[(fid, test["tcId"])] = (group["law"], group["dtype"], Outcome("unsupported", message=why))
    return res


def check_group(target, formula, group, tc=None, outcomes=None, before=None):
    """One test group on the target (which has the ID and computes in the dtype): a LawResult named
    after the group's law, with the failing tcIds. ``tc``: only these tcIds (None: all);
    ``outcomes`` (a dict) collects each test's Outcome by (spec ID, tcId); ``before(tcId)`` is
    called before each test (the worker records it, for a crash)."""
    from cgconform.properties import LawResult
    from cgconform.properties.law import Measured

    res = LawResult(group["law"], (formula.id,), target.name, group["dtype"], "pass")
    failing, worst, at_worst, counts = [], None, None, {}
    for test in group["tests"]:
        if tc is not None and test["tcId"] not in tc:
            continue
        if before is not None:
            before(test["tcId"])
        o = run_test(target, formula, test, group["dtype"])
        if outcomes is not None:
            outcomes[(formula.id, test["tcId"])] = (group["law"], group["dtype"], o)
        counts[o.status] = counts.get(o.status, 0) + 1
        if isinstance(o.answer, str) and o.answer.startswith("raises"):
            counts[o.answer] = counts.get(o.answer, 0) + 1
        if o.status == "fail":
            failing.append(test["tcId"])
            if at_worst is None or worse_key(o.severity, o.ratio) > worse_key(at_worst[1].severity, at_worst[1].ratio):
                at_worst = (test, o)
        if o.ratio is not None and o.status in ("pass", "fail"):
            worst = o.ratio if worst is None or o.ratio > worst else worst
    res.examples = counts.get("pass", 0) + counts.get("fail", 0)
    res.worst = worst if worst is None or isinstance(worst, Measured) else Measured(float(worst))
    res.behaviour = ", ".join(f"{k} ({v})" for k, v in sorted(counts.items()) if k.startswith("raises"))
    res.severity = SEVERITIES[0] if res.examples else ""
    if at_worst:
        test, o = at_worst
        res.status, res.severity, res.failures = "fail", o.severity, len(failing)
        res.message = (f"{len(failing)} of {res.examples} tests fail; the worst, tcId {test['tcId']} ({o.severity}): "
                       f"{o.message}")
        res.counterexample = {"tcId": test["tcId"], "inputs": test["inputs"]}
        res.replay = replay_command(getattr(target, "replay_name", target.name), formula.id, test["tcId"])
        doc_url = (getattr(target, "documented", None) or {}).get(group["law"])
        if doc_url:
            res.documented = doc_url
    elif res.examples == 0:
        res.status = "skip"
        res.message = ("no test run: " + ", ".join(f"{v} {k}" for k, v in counts.items())) if counts else \
            "no test selected"
    res.failing = failing
    return res


def replay_command(target_name: str, fid: str, tc: int) -> str:
    return f"cgconform vectors check --target {target_name} --id {fid} --tc {tc}"


def check(target, docs, dtypes=DTYPES, tc=None, outcomes=None):
    """Every test group of ``docs`` on the target, in this process: one LawResult per group (named
    after the law the cases come from, as `cgconform check` names its results), with the failing
    tcIds. ``outcomes`` (a dict) collects each test's Outcome by (spec ID, tcId), for `record` and
    `diff`. (The commands run the same groups in a worker process: check.check_vectors.)"""
    from cgconform.spec import get

    results = []
    for doc in docs:
        formula = get(doc["specId"])
        for g in doc["testGroups"]:
            if g["dtype"] not in dtypes:
                continue
            why = skip_reason(target.name, target.supports(formula.id), getattr(target, "dtypes", DTYPES),
                              formula.id, g["dtype"])
            results.append(skipped_group(target.name, formula.id, g, why, tc, outcomes) if why else
                           check_group(target, formula, g, tc, outcomes))
    return results


# --- the regression oracle -------------------------------------------------------------------------

RECORD_SCHEMA = "cgconform-record"
# what `diff` reads of a record (its other fields are for people)
RECORD_FILE_SCHEMA = {
    "type": "object",
    "required": ["schema", "schemaVersion", "target", "version", "vectors", "cases"],
    "properties": {
        "schema": {"const": RECORD_SCHEMA},
        "schemaVersion": {"const": 1},
        "target": {"type": "string"},
        "version": {"type": ["string", "null"]},
        "vectors": {"type": "object", "additionalProperties": {"type": "string"}},
        "cases": {"type": "object", "additionalProperties": {
            "type": "object", "required": ["law", "dtype", "status", "ratio"],
            "properties": {"law": {"type": "string"}, "dtype": {"enum": list(DTYPES)},
                           "status": {"enum": ["pass", "fail", "unsupported", "not-checked"]},
                           "ratio": {"anyOf": [_NUMBER, {"type": "null"}]},
                           "severity": {"enum": list(SEVERITIES)}}}},
    },
}


def load_record(path) -> dict:
    """A record written by `cgconform record`; InputFileError naming the file, the JSON path and
    the rule when it is not one."""
    rec = read_json(path, "record file")
    if not isinstance(rec, dict) or rec.get("schema") != RECORD_SCHEMA:
        raise InputFileError(f"{path} is not a record written by `cgconform record` "
                             f"($.schema is not {RECORD_SCHEMA!r})")
    err = schema_error(validator(RECORD_FILE_SCHEMA), rec)
    if err:
        raise InputFileError(f"record file {path}: {err}")
    return rec


def record(target, docs, dtypes=DTYPES) -> dict:
    """The target's answers and errors on every test, with its version and the vectors' versions."""
    outcomes: dict = {}
    check(target, docs, dtypes, outcomes=outcomes)
    return record_of(target.name, target.version, docs, outcomes)


def record_of(name: str, version: str, docs, outcomes: dict) -> dict:
    """The record of a target's ``outcomes`` (spec ID, tcId) -> (law, dtype, Outcome) on ``docs``."""
    cases = {}
    for (fid, tc), (law, dtype, o) in sorted(outcomes.items()):
        cases[f"{fid}#{tc}"] = {"law": law, "dtype": dtype, "status": o.status,
                                "ratio": None if o.ratio is None else num(float(o.ratio)), "answer": o.answer}
        if o.status == "fail":
            cases[f"{fid}#{tc}"]["severity"] = o.severity
    return {"schema": RECORD_SCHEMA, "schemaVersion": 1, "target": name, "version": version,
            "vectors": {d["specId"]: tests_digest(d) for d in docs}, "cases": cases}


def tests_digest(doc) -> str:
    """A digest of a file's spec version and tests: it changes when the spec or the oracle does."""
    blob = json.dumps([doc["specVersion"], doc["testGroups"]], sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _r(entry) -> float | None:
    r = entry.get("ratio")
    return None if r is None else float(unnum(r))


def _worse(y: dict, x: dict) -> bool:
    """Is failing test entry ``y`` in a worse severity class than ``x``? (Within a class a failing
    test's ratio is not compared: beyond 1e3x it spans any size, set by its tightest component.)"""
    return x["status"] == y["status"] == "fail" and severity_rank(y.get("severity")) > severity_rank(x.get("severity"))


def diff(before: dict, after: dict, factor: float = 10.0, floor: float = 0.01) -> dict:
    """What changed between two records of a target on the same vectors. Regressions: a test that
    passed and now fails (or is no longer run), a passing test's error (in units of the
    tolerance, below ``floor`` counted as ``floor``) grown by more than ``factor``, and a failing
    test gone into a worse severity class (properties.law.SEVERITIES). Also reported: newly passing,
    errors shrunk by more than the factor, tests added or removed, spec IDs whose tests changed
    (the spec or the oracle)."""
    out = {k: [] for k in ("newlyFailing", "noLongerRun", "errorGrew", "newlyPassing", "errorShrank", "added",
                           "removed")}
    b, a = before["cases"], after["cases"]
    for key in sorted(set(b) | set(a)):
        if key not in a:
            out["removed"].append({"case": key, **b[key]})
            continue
        if key not in b:
            out["added"].append({"case": key, **a[key]})
            continue
        x, y = b[key], a[key]
        row = {"case": key, "law": y["law"], "dtype": y["dtype"], "before": x, "after": y}
        if x["status"] == "pass" and y["status"] == "fail":
            out["newlyFailing"].append(row)
        elif x["status"] == "fail" and y["status"] == "pass":
            out["newlyPassing"].append(row)
        elif x["status"] == "pass" and y["status"] in ("unsupported", "not-checked"):
            out["noLongerRun"].append(row)
        elif _worse(y, x) or _worse(x, y):
            out["errorGrew" if _worse(y, x) else "errorShrank"].append(row)
        elif x["status"] == y["status"] == "pass" and _r(x) is not None and _r(y) is not None:
            r0, r1 = max(_r(x), floor), max(_r(y), floor)
            if r1 > factor * r0:
                out["errorGrew"].append(row)
            elif r0 > factor * r1:
                out["errorShrank"].append(row)
    out["specChanged"] = sorted(k for k in set(before.get("vectors", {})) & set(after.get("vectors", {}))
                                if before["vectors"][k] != after["vectors"][k])
    out["versions"] = {"before": before.get("version"), "after": after.get("version")}
    out["regressions"] = len(out["newlyFailing"]) + len(out["noLongerRun"]) + len(out["errorGrew"])
    return out
