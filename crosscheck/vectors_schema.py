"""The vectors' format: the names and rules a file uses (notes, equivalences, rules, expects), its
JSON Schema (written as vectors/schema.json by export), and how numbers are written (shortest
round-trip decimals; non-finite values as "NaN", "Infinity", "-Infinity")."""
from __future__ import annotations

import json
import math



SCHEMA_NAME = "cgconform-vectors"
SCHEMA_VERSION = 2  # 2: the rules beside the tolerance (RULES)
DTYPES = ("float64", "float32")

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


# A number where NaN and the infinities are written as strings (the record's schema uses it too).
NUMBER = {"anyOf": [{"type": "number"}, {"enum": ["NaN", "Infinity", "-Infinity"]}]}


def schema_bytes() -> bytes:
    """vectors/schema.json, the JSON Schema of a vectors file: package data beside the vectors."""
    from importlib.resources import files

    return files("cgconform.vectors").joinpath("schema.json").read_bytes()


SCHEMA = json.loads(schema_bytes())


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


def nest(f, v):
    if isinstance(v, (list, tuple)):
        return [nest(f, x) for x in v]
    return f(v)


def like(template, values):
    """``values`` (flat) in the nesting of ``template``."""
    it = iter(values)

    def go(t):
        return [go(x) for x in t] if isinstance(t, (list, tuple)) else next(it)

    return go(template)


def round_up(x) -> float:
    """An mpf or Fraction rounded up to a double (a tolerance must never be rounded down)."""
    from cgconform.spec import exact as X

    f = float(X.to_mp(x) if not hasattr(x, "_mpf_") else x)
    if not math.isfinite(f):
        return f
    if X.to_fraction(f) < X.to_fraction(x):
        f = math.nextafter(f, math.inf)
    return f


