"""The process a target runs in (crosscheck/check.py starts one per target, and a new one after a
crash or a hang). Protocol, one JSON object per line:

- first, it writes the target's header ({"name", "version", "conventions", "ids"}, or
  {"skip": reason, "kind": "not-installed" | "import-error"} when its library is not installed
  or is installed but its import raised, {"error": ...} when it cannot be built);
- then, for each request read from stdin, it writes the LawResult as JSON: for {"law", "dtype"},
  the law's; for {"vectors": {"specId", "group"}, "tc": [tcIds] or null, "outcomes": bool}, the
  test group's (vectors.check_group, with "failing", and with "outcomes", [[tcId, status, ratio,
  answer, message], ...], when asked).

Lines it writes start with MARK, so that whatever a library prints on stdout is ignored. Before
every call into the target it writes the call's inputs (and the vectors test's tcId) to the case
file, so that the parent can report the input a crash or a hang happened on."""
from __future__ import annotations

import argparse
import json
import os
import shlex
import sys

MARK = "@@cgconform "


def _send(obj) -> None:
    sys.__stdout__.write(MARK + json.dumps(obj) + "\n")
    sys.__stdout__.flush()


class Traced:
    """A target whose every call first records its inputs in ``path``."""

    def __init__(self, target, path, replay_name):
        from cgconform.properties.runner import case_to_json

        self._target, self._path, self._to_json = target, path, case_to_json
        self.replay_name = replay_name
        self.tc, self._fd = None, None  # the vectors test being run

    def __getattr__(self, name):
        return getattr(self._target, name)

    def at_test(self, tc):
        """Before a vectors test: its tcId in the case file, as one write of a fixed-width record
        (a crash cannot leave half of it, so no rename is needed: a rename per test doubled the
        time of `vectors check`). Its inputs are the parent's already, so calls are not traced."""
        self.tc = tc
        if tc is not None:
            if self._fd is None:
                self._fd = os.open(self._path, os.O_WRONLY)
            os.pwrite(self._fd, json.dumps({"tcId": tc}).ljust(40).encode(), 0)

    def _trace(self, formula_id, inputs):
        if self.tc is not None:
            return
        tmp = self._path + ".tmp"
        with open(tmp, "w") as f:
            json.dump({"id": formula_id, "inputs": self._to_json(inputs)}, f)
        os.replace(tmp, self._path)
        if self._fd is not None:  # at_test's file was the one replaced
            os.close(self._fd)
            self._fd = None

    def call(self, formula_id, **inputs):
        self._trace(formula_id, inputs)
        return self._target.call(formula_id, **inputs)

    @property
    def vjp(self):
        inner = self._target.vjp
        if inner is None:
            return None

        def traced(formula_id, weights, **inputs):
            self._trace(formula_id, inputs)
            return inner(formula_id, weights, **inputs)

        return traced


def describe(target) -> dict:
    """The header: what `cgconform targets` and the reports say of a target."""
    from cgconform.properties.target import VariantTarget

    conv = target.describe_conventions() if hasattr(target, "describe_conventions") else target.conventions
    return {"name": target.name, "version": target.version, "conventions": conv, "ids": sorted(target._ops()),
            "dtypes": list(getattr(target, "dtypes", ())), "autodiff": getattr(target, "vjp", None) is not None,
            "docs": getattr(target, "docs", ""),
            "flushes_subnormals": bool(getattr(target, "flushes_subnormals", False)),
            # the target's API variants (Target.variants), each judged as a target of its own,
            # ``name[variant]``: {variant: its spec IDs}; a variant names its base
            "variants": {v: sorted(ops) for v, ops in sorted(target._variants().items())},
            "variant_of": getattr(target.base, "name", "") if isinstance(target, VariantTarget) else ""}


def main(argv=None) -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--target", required=True)
    p.add_argument("--profile", default="default")
    p.add_argument("--seed", type=int, default=None)
    p.add_argument("--case-file", required=True)
    args = p.parse_args(argv)
    sys.stdout = sys.stderr  # the protocol owns the real stdout; prints from libraries go to stderr

    from cgconform.properties import get_law, run_law

    from .targets import TargetUnavailable, UnknownTarget, make_target

    try:
        target = make_target(args.target)
        head = describe(target)
    except TargetUnavailable as e:
        _send({"skip": e.reason, "kind": e.kind})
        return 0
    except UnknownTarget as e:
        _send({"error": str(e.args[0])})
        return 0
    except Exception as e:  # the adapter's own constructor (or its ops) failed
        _send({"error": f"{type(e).__name__}: {e}"})
        return 0
    _send(head)
    traced = Traced(target, args.case_file, shlex.quote(args.target))  # 'name[variant]': brackets are a shell glob
    for line in sys.stdin:
        req = json.loads(line)
        if "vectors" in req:
            _send(_group(traced, req))
            continue
        r = run_law(get_law(req["law"]), traced, req["dtype"], args.profile, args.seed)
        d = r.to_json()
        doc = (getattr(target, "documented", None) or {}).get(r.law)
        if doc and r.status == "fail":
            d["documented"] = doc  # the library's documented, deliberate behaviour: still a failure
        _send(d)
    return 0


def _group(traced, req) -> dict:
    """A vectors test group on the target (a request {"vectors", "tc", "outcomes"})."""
    from cgconform.properties import LawResult
    from cgconform.spec import get

    from . import vectors as V

    fid, group = req["vectors"]["specId"], req["vectors"]["group"]
    outcomes = {} if req.get("outcomes") else None
    try:
        r = V.check_group(traced, get(fid), group, None if req.get("tc") is None else set(req["tc"]), outcomes,
                          before=traced.at_test)
    except Exception as e:  # noqa: BLE001 - the check's own code (the target's errors are outcomes)
        r = LawResult(group["law"], (fid,), traced.name, group["dtype"], "error",
                      message=f"the vectors check raised {type(e).__name__}: {e}")
        r.failing = []
    finally:
        traced.at_test(None)
    d = r.to_json()
    if outcomes is not None:
        d["outcomes"] = [[tc, o.status, o.ratio, o.answer, o.message, o.severity]
                         for (_, tc), (_, _, o) in outcomes.items()]
    return d


if __name__ == "__main__":
    sys.exit(main())
