"""The regression oracle: a target's answers to the vectors recorded (`cgconform vectors record`) and
two records compared (`cgconform vectors diff`): a test that got worse by more than a factor."""
from __future__ import annotations

import hashlib
import json


from cgconform.properties.law import SEVERITIES, severity_rank

from .inputs import InputFileError, read_json, schema_error, validator
from .vectors_judge import check
from .vectors_schema import DTYPES, NUMBER, num, unnum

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
                           "ratio": {"anyOf": [NUMBER, {"type": "null"}]},
                           "severity": {"enum": list(SEVERITIES)}}}},
    },
}


def load_record(path) -> dict:
    """A record written by `cgconform vectors record`; InputFileError naming the file, the JSON path and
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

