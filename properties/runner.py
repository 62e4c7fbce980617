"""Run a law on a target: the deterministic edge cases, then Hypothesis (derandomised unless a
seed is given), shrinking any failure to a minimal counterexample with a replay command."""
from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np
from hypothesis import HealthCheck, Phase, Verbosity, given, reject, seed as hseed, settings, target

from .accuracy import skip_if_flushed
from .law import BEHAVIOUR, SEVERITIES, Measured, severity_rank, worse_key
from .law import Law, NotJudged, OutOfDomain, Violation
from .singular import sampler
from .target import Target, TargetError, Unsupported

def _no_local_constants() -> None:
    """Hypothesis (6.1xx) mixes literal numbers it finds in the modules loaded so far into the
    values it draws. Which modules are loaded depends on the test order and on the xdist worker,
    and any edit anywhere changes the literals: draws that depend on that are not reproducible.
    Switch it off (a private hook of the pinned Hypothesis; if it moves, nothing breaks, and the
    suite is only as reproducible as before)."""
    try:
        from hypothesis.internal.conjecture import providers
    except ImportError:  # pragma: no cover
        return
    if hasattr(providers, "_get_local_constants") and hasattr(providers, "Constants"):
        empty = providers.Constants()
        providers._get_local_constants = lambda: empty


_no_local_constants()

PROFILES = {
    # examples per (law, target, dtype); all derandomised by default, so CI cannot flake
    "quick": 15,
    "default": 40,
    "thorough": 1000,
}
# The profiles whose generation climbs (Hypothesis's targeted phase, fed each case's ratio by _climb).
# Not quick or default: at 15 or 40 examples Hypothesis runs one unbounded optimisation pass from
# the half-way point; over 313 laws on impl-numpy it took 2.2 times as long and raised the worst
# ratio of 21 laws and lowered it for 31 (fewer fresh draws). From 1000 examples it interleaves
# bounded passes with generation, the regime it is built for.
CLIMBING = ("thorough",)
MIN_VALID = 3  # fewer in-domain cases than this means the strategy, not the target, is wrong


@dataclass
class LawResult:
    law: str
    ids: tuple
    target: str
    dtype: str
    status: str  # pass | fail | error | skip
    worst: float | None = None  # in units of the bound (1 = at the bound)
    examples: int = 0
    counterexample: dict | None = None
    message: str = ""
    replay: str = ""
    behaviour: str = ""  # what the target did with bad input: "raises ValueError (12), NaN (3)"
    documented: str = ""  # a failure that is the library's documented behaviour: the docs' URL
    severity: str = ""  # of the worst case (properties.law.SEVERITIES); "" for a skip or an error
    failures: int = 0  # cases that failed, of ``examples``
    worst_case: dict | None = None  # the worst case as run: {"inputs", "message", "replay"}
    # an accuracy law's (distance to the ID's singular point, ratio, ulps, bound in ulps) sample
    # (properties.singular); None for the others, and then not in the JSON
    accuracy_profile: dict | None = None

    def to_json(self) -> dict:
        """As in `cgconform check --json`: ``worst`` and ``bound`` in the spec's metric (the error
        and the bound at the worst case), ``ratio`` = worst / bound."""
        d = dict(self.__dict__)
        if d.get("accuracy_profile") is None:
            d.pop("accuracy_profile", None)
        d["ids"] = list(self.ids)
        r = self.worst
        d["ratio"] = _num(float(r)) if r is not None else None
        measured = r is not None and getattr(r, "error", None) is not None and getattr(r, "bound", None) is not None
        d["worst"] = (_num(r.error) if measured else _num(r)) if r is not None else None
        d["bound"] = (_num(r.bound) if measured else 1.0) if r is not None else None
        d["metric"] = (r.metric if measured else "units of the bound") if r is not None else None
        return d

    @classmethod
    def from_json(cls, d: dict) -> "LawResult":
        kw = {k: v for k, v in d.items() if k in cls.__dataclass_fields__}
        kw["ids"] = tuple(kw.get("ids", ()))
        ratio = d.get("ratio")
        kw["worst"] = None if ratio is None else Measured(
            float(ratio), _float(d.get("worst")), _float(d.get("bound")), d.get("metric"))
        return cls(**kw)


def _num(x):
    x = float(x)
    return x if math.isfinite(x) else ("inf" if x > 0 else "-inf") if not math.isnan(x) else "nan"


def _float(x):
    return None if x is None else float(x)


def case_to_json(case: dict) -> dict:
    out = {}
    for k, v in case.items():
        if isinstance(v, np.ndarray):
            out[k] = {"dtype": str(v.dtype), "value": [repr(float(x)) for x in v.reshape(-1)], "shape": list(v.shape)}
        else:
            out[k] = v
    return out


def case_from_json(data: dict) -> dict:
    out = {}
    for k, v in data.items():
        if isinstance(v, dict) and "dtype" in v:
            out[k] = np.array([float(x) for x in v["value"]], dtype=v["dtype"]).reshape(v["shape"])
        else:
            out[k] = v
    return out


def replay_command(law: Law, target: Target, case: dict) -> str:
    blob = json.dumps(case_to_json(case), separators=(",", ":"))
    # a target given by import path is replayed by that path (its display name may differ)
    return f"cgconform replay {law.name} --target {getattr(target, 'replay_name', target.name)} --case '{blob}'"


def run_once(law: Law, target: Target, case: dict):
    """One case; returns (ratio or None). Raises Violation, OutOfDomain or the target's error.

    On a target that flushes subnormals to zero (FTZ/DAZ), cases with subnormal inputs are not
    checked: such hardware reads them as 0, which IEEE laws cannot allow for. They are counted
    and reported, never silently dropped."""
    skip_if_flushed(target, case)
    return law.check(target, case)


def _settings(profile: str, seed: int | None, shrink: bool = True, cost: int = 1):
    return settings(
        max_examples=max(1, PROFILES[profile] // cost),
        derandomize=seed is None,
        database=None,
        deadline=None,
        print_blob=False,
        verbosity=Verbosity.quiet,
        phases=(Phase.explicit, Phase.reuse, Phase.generate) + ((Phase.target,) if profile in CLIMBING else ())
        + ((Phase.shrink,) if shrink else ()),
        suppress_health_check=list(HealthCheck),
    )


class _Worst(Exception):
    """Raised by the shrinking pass at a case of the worst severity class: what Hypothesis shrinks."""


_STRATEGIES: dict = {}


def strategy_of(law: Law, dtype: str):
    """The law's strategy for a dtype, built once per process: Hypothesis describes a strategy (the
    source of each lambda in it, parsed) the first time it draws from it, which cost more than the
    drawing itself when every run built it anew. One object or a new equal one draws the same."""
    key = (law.strategy, str(dtype))  # the function itself: a test's law of the same name has its own
    if key not in _STRATEGIES:
        _STRATEGIES[key] = law.strategy(np.dtype(dtype))
    return _STRATEGIES[key]


def _run_all(law: Law, dtype: str, profile: str, seed: int | None, judge, shrink: bool = True,
             fixed: bool = True) -> None:
    """The law's fixed cases (unless ``fixed`` is False), then Hypothesis's. ``judge(case,
    generated)`` judges a case and says whether it was in the law's domain."""
    for case in (law.fixed(np.dtype(dtype)) if fixed and law.fixed else []):
        judge(case, False)
    if law.strategy is None:
        return
    one = lambda case: judge(case, True)  # noqa: E731

    # body's source text seeds the derandomised draws (Hypothesis hashes it): keep it as it is
    def body(case):
        if not one(case):
            reject()

    test = _settings(profile, seed, shrink, law.cost)(given(strategy_of(law, dtype))(body))
    if seed is not None:
        test = hseed(seed)(test)
    test()


def _climb(ratio, failed: bool) -> None:
    """Each case's ratio, observed for Hypothesis's targeted phase, which mutates the cases with the
    largest (finite, so inf and a failure without a ratio, a raise or a yes/no law's, count as the
    largest; a passing yes/no case has no ratio and says nothing). In the profiles of CLIMBING,
    Hypothesis's targeted phase mutates the cases with the largest ratios, so generation climbs
    toward the worst case; it changes which cases are drawn, not their determinism."""
    if ratio is None and not failed:
        return
    r = math.inf if ratio is None else float(ratio)
    if r == r:  # never NaN
        target(min(r, 1e300), label="ratio")


def _behaviour() -> str:
    return ", ".join(f"{k} ({n})" for k, n in sorted(BEHAVIOUR.items(), key=lambda kv: -kv[1]))


def run_law(law: Law, target: Target, dtype: str, profile: str = "default", seed: int | None = None,
            shrink: bool = True) -> LawResult:
    """The law on the target in one dtype. ``shrink=False`` reports the first failing case as it
    was drawn (for asking only whether a law fails, as the planted-bug tests do)."""
    res = LawResult(law.name, law.ids, target.name, dtype, "pass", worst=None)
    missing = [i for i in law.ids if not target.supports(i)]
    if missing:
        res.status, res.message = "skip", f"target lacks {', '.join(missing)}"
        return res
    if dtype not in law.dtypes:
        res.status, res.message = "skip", f"law is for {', '.join(law.dtypes)}"
        return res
    if law.needs and not target.can(law.needs, law.primary):
        res.status, res.message = "skip", f"{target.name} has no {law.needs} for {law.primary} (no autodiff)"
        return res
    why_not = law.applies(target) if law.applies is not None else None
    if why_not:
        res.status, res.message = "skip", why_not
        return res
    if dtype not in getattr(target, "dtypes", (dtype,)):
        res.status, res.message = "skip", f"{target.name} computes in {', '.join(target.dtypes)} only"
        return res
    state = {"worst": None, "n": 0, "fail": None, "failures": 0, "flushed": 0, "error": None, "unsupported": 0,
             "not_judged": 0, "shrunk": None}
    first_only = not shrink
    sample = sampler(law, dtype)  # read only: the cases' distances and ratios, for the report

    def judge(case):
        """(ratio, finding): finding = (severity, ratio, message) for a failing case, else None.
        None for a case the law does not judge."""
        try:
            return run_once(law, target, case), None
        except OutOfDomain as e:
            state["flushed"] += "flushes subnormals" in str(e)
            state["not_judged"] += isinstance(e, NotJudged)
            return None
        except Unsupported:  # the target lacks this choice (one Euler sequence of 24): not counted
            state["unsupported"] += 1
            return None
        except Violation as v:
            return v.ratio, (v.severity, v.ratio, str(v))
        except TargetError as e:  # a target's crash is a finding, with its input
            return None, ("raised", None, f"the target raised {e}")
        except Exception as e:  # the law's own code failed: an error of the suite, not a finding
            state["error"] = (case, f"the law raised {type(e).__name__}: {e}")
            raise

    def one(case, generated):
        judged = judge(case)
        if judged is None:
            return False
        r, finding = judged
        state["n"] += 1
        if r is not None:
            state["worst"] = r if state["worst"] is None else max(state["worst"], r)
        if generated:
            _climb(finding[1] if finding else r, finding is not None)
        if sample is not None:
            sample.add(case, finding[1] if finding else r)
        if finding is not None:
            state["failures"] += 1
            if state["fail"] is None or worse_key(*finding[:2]) > worse_key(*state["fail"][1][:2]):
                state["fail"] = (case, finding, generated)
            if first_only:
                raise _Worst
        return True

    def at_worst(case, generated):
        """The shrinking pass: the same draws (climbing the same way), failing at the worst class."""
        judged = judge(case)
        if judged is None:
            return False
        r, finding = judged
        _climb(finding[1] if finding else r, finding is not None)
        if finding is not None and severity_rank(finding[0]) >= severity_rank(state["fail"][1][0]):
            state["shrunk"] = (case, finding)
            raise _Worst
        return True

    BEHAVIOUR.clear()
    try:
        with np.errstate(all="ignore"):  # overflow to inf is the targets' business, judged by the laws
            _run_all(law, dtype, profile, seed, one, shrink=False)
    except Exception as e:
        if not isinstance(e, _Worst) or state["error"] is not None:
            res.behaviour = _behaviour()
            if state["error"] is None and state["fail"] is None and state["unsupported"] and not state["n"]:
                res.status, res.message = "skip", f"{target.name} has none of the choices (sequences) this law draws"
                return res
            if state["error"] is None and state["fail"] is None and state["not_judged"] and not state["n"]:
                res.status, res.message = "skip", (f"no case judged: {state['not_judged']} of {target.name}'s "
                                                   "answers were outside this law (another answer, or wrong: see "
                                                   "its accuracy law)")
                return res
            case, msg = state["error"] or ({}, f"{type(e).__name__}: {e}")
            res.status, res.message, res.counterexample = "error", msg, case_to_json(case)
            res.replay = replay_command(law, target, case) if case else ""
            return res
    res.behaviour = _behaviour()
    res.examples = state["n"]
    res.accuracy_profile = sample.to_json() if sample is not None else None
    if state["fail"] is not None:
        case, (severity, ratio, msg), generated = state["fail"]
        res.status, res.severity, res.failures = "fail", severity, state["failures"]
        ratios = [r for r in (ratio, state["worst"]) if r is not None]
        res.worst = max(ratios) if ratios else None
        res.message = msg if first_only else f"{state['failures']} of {state['n']} cases fail; the worst: {msg}"
        res.worst_case = {"inputs": case_to_json(case), "message": msg, "replay": replay_command(law, target, case)}
        shrunk = (case, msg)
        if shrink and generated:  # Hypothesis's own draws: shrink within the worst case's class
            try:
                with np.errstate(all="ignore"):
                    _run_all(law, dtype, profile, seed, at_worst, shrink=True, fixed=False)
            except _Worst:
                pass
            except Exception:  # the shrinker met a case the law cannot judge: keep the worst as run
                state["shrunk"] = None
            if state["shrunk"] is not None and severity_rank(state["shrunk"][1][0]) == severity_rank(severity):
                shrunk = (state["shrunk"][0], state["shrunk"][1][2])
        res.counterexample = case_to_json(shrunk[0])
        res.replay = replay_command(law, target, shrunk[0])
        if res.counterexample != res.worst_case["inputs"]:  # the shrinker found a smaller case
            res.message += f"; shrunk within its class ({severity}) to: {shrunk[1]}"
        return res
    res.worst = state["worst"]
    res.severity = SEVERITIES[0]
    if state["flushed"]:
        res.message = f"{state['flushed']} cases with subnormal inputs not checked: the target flushes subnormals"
    if state["unsupported"] and res.examples < MIN_VALID:
        # too few to say anything: skipped, never a pass on one or two cases
        res.status = "skip"
        res.message = (f"only {res.examples} cases: {target.name} has few of the choices (sequences) this law draws "
                       f"({state['unsupported']} not counted)")
    elif state["not_judged"] and res.examples < MIN_VALID:
        res.status = "skip"
        res.message = (f"only {res.examples} cases judged: {state['not_judged']} of {target.name}'s answers were "
                       "outside this law (another answer, or wrong: see its accuracy law)")
    elif res.examples < MIN_VALID and law.strategy is not None:
        res.status = "error"
        res.message = f"only {res.examples} in-domain cases: the law's strategy misses its domain"
    elif res.examples == 0:
        res.status = "skip"
        res.message = "no case representable in this dtype"
    return res
