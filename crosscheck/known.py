"""Known deviations: a CI gate's list of a library's documented behaviour, accepted so that the gate
fails only on new violations (`cgconform check --known FILE`, `cgconform vectors check --known FILE`).

The file is JSON: {"target": "...", "deviations": [{"law": "<spec ID>:<law>" (fnmatch patterns
such as "quat.*:rejects*" allowed), "dtype": "float64" (optional), "tcIds": [...] (optional, vectors
only: the deviation covers just these tests), "reason": "...", "url": "..." (optional)}]}.
A failing result that a deviation covers becomes "known" (it does not fail the run); a deviation
that covers no failing result is stale, and is reported so that the file shrinks as libraries
improve."""
from __future__ import annotations

import fnmatch

from .inputs import InputFileError, read_json, schema_error, validator


class KnownFileError(InputFileError):
    pass


SCHEMA = {
    "type": "object",
    "required": ["deviations"],
    "additionalProperties": False,
    "properties": {
        "target": {"type": "string"},
        "version": {"type": "string"},  # the library's release the file was written for (for people)
        "deviations": {"type": "array", "items": {
            "type": "object",
            "required": ["law", "reason"],
            "additionalProperties": False,
            "properties": {
                "law": {"type": "string"},  # the pattern's form: _pattern_error
                "dtype": {"enum": ["float32", "float64"]},
                "tcIds": {"type": "array", "minItems": 1, "items": {"type": "integer", "minimum": 1}},
                "reason": {"type": "string", "minLength": 1},
                "url": {"type": "string"},
            }}},
    },
}


def load(path) -> dict:
    """{"target": name or None, "deviations": [...]}; KnownFileError, naming the file, the JSON path
    and the rule, when the file is malformed (not JSON, a key the format lacks, a law pattern that
    could never match a law, a bad dtype or tcIds, no reason)."""
    try:
        data = read_json(path, "known-deviations file")
    except InputFileError as e:
        raise KnownFileError(str(e)) from None
    err = schema_error(validator(SCHEMA), data)
    if err is None:
        err = next((f"$.deviations[{i}].law: {e}" for i, d in enumerate(data["deviations"])
                    for e in [_pattern_error(d["law"])] if e), None)
    if err:
        raise KnownFileError(f"known-deviations file {path}: {err}")
    return {"target": data.get("target"), "deviations": data["deviations"]}


def _pattern_error(pattern: str) -> str | None:
    """Why a deviation's law pattern could never match a law's result; None when it matches some."""
    from cgconform.properties import all_laws

    fid, sep, law = pattern.partition(":")
    if not sep or not fid or not law or ":" in law:
        return f"{pattern!r} is not <spec ID pattern>:<law pattern> (e.g. \"quat.*:rejects*\")"
    if _unclosed_bracket(pattern):
        return f"{pattern!r} has a '[' that no ']' closes (fnmatch reads it as a plain '[', which no law has)"
    if not any(fnmatch.fnmatchcase(l.name, pattern) for l in all_laws()):
        return f"{pattern!r} matches no law of this cgconform (`cgconform laws` lists them)"
    return None


def _unclosed_bracket(pattern: str) -> bool:
    """A '[' that fnmatch would read literally: no ']' closes its set (fnmatch.translate's rule)."""
    i, n = 0, len(pattern)
    while i < n:
        c, i = pattern[i], i + 1
        if c == "[":
            j = i + (i < n and pattern[i] == "!")
            j += j < n and pattern[j] == "]"
            while j < n and pattern[j] != "]":
                j += 1
            if j >= n:
                return True
            i = j + 1
    return False


def _covers(dev: dict, result: dict) -> bool:
    if not fnmatch.fnmatchcase(result["law"], dev["law"]):
        return False
    if dev.get("dtype") and dev["dtype"] != result.get("dtype"):
        return False
    if dev.get("tcIds") is not None:
        failing = result.get("failing")
        return failing is not None and set(failing) <= set(dev["tcIds"])
    return True


def covering(known: dict | None, law: str, dtype: str, names) -> dict | None:
    """The deviation of ``known`` that covers a failure of ``law`` in ``dtype`` on a target called
    one of ``names`` (a law run's, as `check` judges it: a deviation with tcIds is the vectors'), or
    None. The pytest plugin marks such a law xfail."""
    if not known or (known.get("target") and known["target"] not in names):
        return None
    return next((d for d in known["deviations"]
                 if d.get("tcIds") is None and _covers(d, {"law": law, "dtype": dtype})), None)


def apply(results: list[dict], known: dict | None, names, vectors: bool) -> tuple[list[dict], str]:
    """Mark the failing results (LawResult JSON dicts) that a deviation covers as "known", with its
    reason. Only the deviations of the file's target apply (its "target", when given, must be one of
    ``names``: the target's name or the name it was given by), and those with tcIds only in a
    vectors run (`cgconform check` has no tcIds). Returns (stale deviations, a note when the file is
    for another target)."""
    if not known:
        return [], ""
    if known.get("target") and known["target"] not in names:
        return [], f"known deviations are for {known['target']!r}, not {' / '.join(sorted(set(names)))}: not applied"
    devs = [d for d in known["deviations"] if vectors or d.get("tcIds") is None]
    used = [False] * len(devs)
    for r in results:
        if r["status"] != "fail":
            continue
        for i, d in enumerate(devs):
            if _covers(d, r):
                used[i] = True
                r["status"] = "known"
                r["known"] = d["reason"] + (f" ({d['url']})" if d.get("url") else "")
                break
    return [d for d, u in zip(devs, used) if not u], ""
