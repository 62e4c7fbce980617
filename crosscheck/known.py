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
import json
from pathlib import Path


class KnownFileError(ValueError):
    pass


def load(path) -> dict:
    """{"target": name or None, "deviations": [...]}; KnownFileError when the file is malformed."""
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise KnownFileError(f"known-deviations file {path}: {e}") from None
    devs = data.get("deviations") if isinstance(data, dict) else None
    if not isinstance(devs, list):
        raise KnownFileError(f"known-deviations file {path}: needs a \"deviations\" list")
    for i, d in enumerate(devs):
        if not isinstance(d, dict) or not isinstance(d.get("law"), str) or not d.get("reason"):
            raise KnownFileError(f"known-deviations file {path}: deviation {i} needs \"law\" and \"reason\"")
    return {"target": data.get("target"), "deviations": devs}


def _covers(dev: dict, result: dict) -> bool:
    if not fnmatch.fnmatchcase(result["law"], dev["law"]):
        return False
    if dev.get("dtype") and dev["dtype"] != result.get("dtype"):
        return False
    if dev.get("tcIds") is not None:
        failing = result.get("failing")
        return failing is not None and set(failing) <= set(dev["tcIds"])
    return True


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
