"""Reading the vectors and judging a target against them: each file validated against the schema
and the spec, each test judged by the file's own rule (nothing is recomputed), a group's verdict
at its worst test."""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np

from cgconform.properties.accuracy import flat as _flat
from cgconform.properties.law import SEVERITIES, worse_key

from .inputs import InputFileError, read_json, schema_error, validator
from .vectors_schema import DTYPES, EXPECTS, SCHEMA, SCHEMA_NAME, SCHEMA_VERSION, nest, num, unnum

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
        case[arg.name] = v if isinstance(v, str) or v is None else np.asarray(nest(unnum, v), dtype=dtype_name)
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
        members = [(test["expected"], tolerance), (nest(lambda x: -unnum(x), test["expected"]), tolerance)]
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
    from cgconform.spec.crmath import det_sign

    R = [[Fraction(have[3 * i + j]) for j in range(3)] for i in range(3)]
    if det_sign([have[0:3], have[3:6], have[6:9]]) <= 0:
        raise Violation("det(got) <= 0 (its sign, exactly): not a rotation", math.inf, severity="wrong answer")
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
    answer = nest(num, np.asarray(got).tolist()) if not isinstance(got, str) else got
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


