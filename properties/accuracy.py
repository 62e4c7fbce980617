"""The accuracy check: a target against the spec's exact oracle, in the spec's metric and bound,
and the generic laws every ID gets from its spec record (accuracy, the seed's worked examples,
NaN propagation, rejection of bad input)."""
from __future__ import annotations

import math

import numpy as np

from cgconform.spec import exact as X
from cgconform.spec.errors import DomainError
from cgconform.spec import Formula, get

from .law import Measured, OutOfDomain, Violation, dtype_of, law, note_behaviour
from .target import TargetError


def flat(x) -> list:
    if isinstance(x, (list, tuple)):
        return [v for item in x for v in flat(item)]
    return [x]


def exact_inputs(formula: Formula, case: dict) -> dict:
    """The case's inputs as exact numbers (nested lists of Fractions); non-numbers pass."""
    out = {}
    for arg in formula.inputs:
        v = case[arg.name]
        if isinstance(v, np.ndarray) and v.dtype.kind == "f":
            if not np.all(np.isfinite(v)):
                raise OutOfDomain(f"{arg.name} is not finite")
            out[arg.name] = X.fractions_of(v)
        else:
            out[arg.name] = v
    return out


_CACHE: dict = {}
_CACHE_SIZE = 4096


def _frozen(v):
    if isinstance(v, (list, tuple)):
        return tuple(_frozen(x) for x in v)
    return v


def cached(kind: str, formula: Formula, dtype, ex: dict, compute):
    """The oracle's answer (or the bound's scale) at exact inputs ``ex``, computed once: a law
    asks for it in its domain test, its bound and its measure, at 60 digits each time. The values
    are immutable (Fractions, mpf, in lists nobody mutates); the cache is bounded."""
    try:
        key = (kind, formula.id, str(dtype), X.MP.prec, tuple((k, _frozen(v)) for k, v in sorted(ex.items())))
        hash(key)
    except TypeError:
        return compute()
    hit = _CACHE.get(key)
    if hit is None:
        if len(_CACHE) >= _CACHE_SIZE:
            _CACHE.clear()
        hit = _CACHE[key] = compute()
    return hit


def clear_cache() -> None:
    """Forget every cached oracle answer (a benchmark's cold start)."""
    _CACHE.clear()


def oracle_of(formula: Formula, dtype, ex: dict):
    return cached("oracle", formula, dtype, ex, lambda: formula.oracle_for(dtype)(**ex))


def scale_of(formula: Formula, ex: dict):
    return cached("scale", formula, "", ex, lambda: formula.tolerance.scale(**ex))


def bound_of(formula: Formula, dtype, scale, flush: bool = False, eta_factor=1) -> float:
    """c * (u * scale + eta * eta_factor), as an mpf."""
    tol = formula.tolerance
    return X.MP.mpf(tol.c) * (X.MP.mpf(X.unit_roundoff(dtype)) * X.to_mp(scale)
                              + X.MP.mpf(X.eta(dtype, flush)) * X.to_mp(eta_factor))


def component_bounds(formula: Formula, ex: dict, dtype, flush: bool = False, settle: bool = False) -> list:
    """The spec's bound for every output component at exact inputs ``ex`` (mpf list): the one
    place where laws get the bounds they compose. ``settle``: the scales' exact zeros made exact
    (spec.exact.settled; the vectors export writes tolerances so)."""
    tol = formula.tolerance

    def scales_and_etas():
        return flat(scale_of(formula, ex)), flat(tol.eta_scale(**ex)) if tol.eta_scale is not None else [1]

    scales, etas = X.settled(scales_and_etas) if settle else scales_and_etas()
    n = max(len(scales), len(etas), len(flat(oracle_of(formula, dtype, ex))))
    scales = scales * n if len(scales) == 1 else scales
    etas = etas * n if len(etas) == 1 else etas
    bounds = [bound_of(formula, dtype, s, flush, e) for s, e in zip(scales, etas)]
    if tol.cap is None:
        return bounds
    if tol.cap_rounding:
        rounding = {"u": X.MP.mpf(X.unit_roundoff(dtype)), "eta": X.MP.mpf(X.eta(dtype, flush))}
        caps = flat(cached("cap", formula, f"{dtype}{'/flush' if flush else ''}", ex,
                           lambda: tol.cap(**ex, **rounding)))
    else:
        caps = flat(cached("cap", formula, "", ex, lambda: tol.cap(**ex)))
    return [min(b, X.to_mp(a) + bound_of(formula, dtype, s, flush, e))
            for b, (a, s), e in zip(bounds, zip(caps[0::2], caps[1::2]), etas)]


def flushes(target) -> bool:
    """Does the target's arithmetic flush subnormals to zero (FTZ/DAZ)? Then eta is the
    smallest normal, and inputs with subnormal components say nothing (they are read as 0)."""
    return bool(getattr(target, "flushes_subnormals", False))


def eta_for(target, dtype) -> float:
    return X.eta(dtype, flushes(target))


def skip_if_flushed(target, case: dict) -> None:
    if not flushes(target):
        return
    for v in case.values():
        if isinstance(v, np.ndarray) and v.dtype.kind == "f":
            fi = np.finfo(v.dtype)
            if np.any((v != 0) & (np.abs(v) < fi.tiny)):
                raise OutOfDomain("subnormal input on a target that flushes subnormals")


def in_domain(formula: Formula, ex: dict, dtype) -> bool:
    """Inside the formula's float domain: its own rule, and no exact value (result or scale)
    beyond the dtype's range (there an overflow to inf is the right answer, not an error)."""
    domain = formula.domain_for(dtype)
    if domain is not None and not domain(**ex):
        return False
    if formula.exact_output:
        return True
    fmax = X.fmt(dtype)[2]
    vals = flat(oracle_of(formula, dtype, ex)) + flat(scale_of(formula, ex))
    return all(abs(X.to_fraction(v) if not isinstance(v, bool) else 0) <= fmax for v in vals)


def measure(formula: Formula, case: dict, got, expected=None, flush: bool = False) -> float | None:
    """Error of ``got`` in units of the bound (worst component; None for exact outputs, which are
    right or wrong); raises Violation above 1."""
    dtype = dtype_of(case)
    ex = exact_inputs(formula, case)
    exp = oracle_of(formula, dtype, ex) if expected is None else expected
    if formula.exact_output:
        want = flat(exp)
        have = flat(np.asarray(got).tolist()) if not isinstance(got, str) else [got]
        for i, (h, w) in enumerate(zip(have, want)):
            if w is None:  # either answer is right here (the spec's acceptable zone)
                continue
            if h != w:
                raise Violation(f"component {i}: got {h!r}, the spec says {w!r}", math.inf)
        if len(have) != len(want):
            raise Violation(f"got {len(have)} components, expected {len(want)}", math.inf)
        return None  # exact: no error to measure
    got = np.asarray(got)
    if got.dtype != dtype:
        raise Violation(f"dtype not preserved: {dtype} in, {got.dtype} out", math.inf)
    have = flat(got.tolist())
    want = flat(exp)
    scales = flat(scale_of(formula, ex))
    if len(scales) == 1 and len(want) > 1:
        scales = scales * len(want)
    if len(have) != len(want):
        raise Violation(f"got shape {got.shape}, expected {len(want)} components", math.inf)
    bounds = component_bounds(formula, ex, dtype, flush)
    worst, detail, nonfinite = Measured(0.0), "", False
    for i, (h, w, s, b) in enumerate(zip(have, want, scales, bounds)):
        if not math.isfinite(h):
            err = math.inf
            ratio = math.inf
        else:
            err = abs(X.to_mp(X.to_fraction(h)) - X.to_mp(w))
            ratio = float(err / b)  # mpf -> float: inf, never an error
        if ratio > worst or (i == 0 and worst == 0):
            nonfinite = not math.isfinite(h)
            worst = Measured(ratio, float(err), float(b), magnitude=float(abs(X.to_mp(w))))
            ulps = (float(X.to_mp(abs(X.to_fraction(h) - X.to_fraction(w)) / X.ulp(w, dtype)))
                    if math.isfinite(h) else math.inf)
            detail = (f"component {i}: got {h!r}, exact {X.round_to(w, dtype)!r} ({ulps:.3g} ulps), "
                      f"error {ratio:.3g} x bound (c={formula.tolerance.c}, scale={float(X.to_mp(s)):.3g})")
    if worst > 1:
        alt = None if expected is not None else _normalised(formula, ex)
        if alt is not None:
            try:
                return measure(formula, case, got, expected=oracle_of(formula, dtype, alt), flush=flush)
            except Violation:
                pass
        raise Violation(detail, worst, severity="NaN or inf" if nonfinite else None)
    return worst


UNIT_KINDS = ("unit_quaternion", "unit_vector")


def _normalised(formula: Formula, ex: dict):
    """The exact inputs with every unit quaternion and unit vector divided by its norm (to 2^-200),
    or None when all are unit already. A unit input off unit by a few u (the domain admits up to
    8u) leaves its answer ambiguous by that much: the formula applied as written and the answer
    for q / |q| (what a library that normalises, or uses the homogeneous form, returns) are both
    right (spec.conventions.UNIT_READINGS), so measure accepts the nearer of the two, each within
    the spec's bound."""
    out, moved = dict(ex), False
    for arg in formula.inputs:
        if arg.kind in UNIT_KINDS and isinstance(ex.get(arg.name), list) and ex[arg.name] \
                and not isinstance(ex[arg.name][0], list):
            vals = ex[arg.name]
            n2 = sum(v * v for v in vals)
            if n2 in (0, 1):
                continue
            n = X.MP.sqrt(X.to_mp(n2))
            out[arg.name] = [X.to_fraction(X.to_mp(v) / n) for v in vals]
            moved = True
    return out if moved else None


# How a right answer may differ from the oracle's, for the exported vectors (crosscheck/vectors.py):
# ID -> fn(ex, dtype) -> {"equivalence": name, "members": [exact answers], ...extra fields}. Each
# set-valued ID registers it beside its accuracy law, in the same terms as that law.
ANSWER_SETS: dict = {}


def answer_set(formula_id: str):
    def deco(fn):
        ANSWER_SETS[formula_id] = fn
        return fn

    return deco


def answers(formula: Formula, ex: dict, dtype, settle: bool = False) -> dict:
    """The right answers at exact inputs ``ex``: the ID's own answer set where it has one; else the
    oracle's answer and, for a near-unit input, the normalised reading's (UNIT_READINGS), as
    ``measure`` accepts; "either" where an exact output has components either value of which is
    right (None in the oracle's answer). ``settle``: exact zeros made exact (spec.exact.settled;
    the vectors export writes its expected values so), the domain decided at the oracle's precision."""
    fn = ANSWER_SETS.get(formula.id)
    if fn is not None:
        return X.settled(lambda: fn(ex, dtype)) if settle else fn(ex, dtype)

    def value(read):  # the oracle's answer for the reading read() of the inputs
        return X.settled(lambda: oracle_of(formula, dtype, read())) if settle else oracle_of(formula, dtype, read())

    want = value(lambda: ex)
    if formula.exact_output:
        return {"equivalence": "either" if None in flat(want) else "none", "members": [want]}
    alt = _normalised(formula, ex)
    if alt is not None and in_domain(formula, alt, dtype):
        other = value(lambda: _normalised(formula, ex))
        if not _same(flat(other), flat(want)):
            return {"equivalence": "any-of", "members": [want, other]}
    return {"equivalence": "none", "members": [want]}


def _same(a: list, b: list) -> bool:
    """Equal to 2^-100 (relative): two readings that give one answer are one member. Closer members
    would round to the same float in any dtype; a bound fixed at half the oracle's 200 bits, not
    the working precision, keeps the set the same at every precision (spec.exact.settled uses two)."""
    tol = X.MP.mpf(2) ** -(X.PREC_BITS // 2)
    for x, y in zip(a, b):
        if isinstance(x, bool) or isinstance(y, bool) or x is None or y is None:
            if x != y:
                return False
            continue
        x, y = as_mp(x), as_mp(y)
        if abs(x - y) > tol * max(abs(x), abs(y)):
            return False
    return len(a) == len(b)


def call_in_domain(target, formula: Formula, case: dict):
    """The target's answer on an input inside the domain. Raising there is a Violation, and so is an
    answer of another shape than the inputs' batch shape and the spec's output shape (an extra
    batch axis has the right values in the wrong place, and a law composing answers would fail on
    its own arithmetic)."""
    try:
        got = target.call(formula.id, **case)
    except DomainError as e:
        raise Violation(f"raised on an input inside the domain: {e}", math.inf, severity="raised") from None
    want = _answer_shape(formula, case)
    if want is not None and not isinstance(got, str) and np.shape(got) != want:
        raise Violation(f"{formula.id} answered an array of shape {np.shape(got)}, not {want}", math.inf,
                        severity="wrong answer")
    return got


def accuracy_law(formula_id: str, strategy, fixed=None, doc=""):
    """impl (or any target) against the oracle, within the spec's bound, on in-domain cases."""
    formula = get(formula_id)

    def check(target, case):
        ex = exact_inputs(formula, case)
        if not in_domain(formula, ex, dtype_of(case)):
            raise OutOfDomain("outside the formula's domain")
        return measure(formula, case, call_in_domain(target, formula, case), flush=flushes(target))

    law("accuracy", formula_id, strategy,
        doc or ("agrees with the exact oracle within the spec's bound" if not formula.exact_output
                else "gives the oracle's exact answer"),
        fixed=fixed)(check)


def example_cases(formula: Formula, dtype):
    cases = []
    for ex in formula.examples:
        case = {}
        for arg in formula.inputs:
            v = ex.inputs[arg.name]
            case[arg.name] = np.asarray(v, dtype=dtype) if not isinstance(v, str) and v is not None else v
        cases.append((case, ex))
    return cases




def examples_law(formula_id: str, equivalents=None):
    """The seed's worked examples: the target reproduces the seed's stated results. Where the
    answer is a set (r or -r at a half-turn), ``equivalents(expected)`` lists its members and
    the nearest is the one compared."""
    formula = get(formula_id)

    def check(target, case):
        case = dict(case)
        i = case.pop("_example")
        ex = formula.examples[i]
        if not representable(formula, case, ex):  # an example the dtype cannot hold exactly says nothing
            raise OutOfDomain("example not representable in this dtype")
        expected = _exactly(ex.expected)
        got = call_in_domain(target, formula, case)
        members = equivalents(expected) if equivalents else [expected]
        best, first = None, None
        for member in members:  # the nearest member is the one compared
            try:
                r = measure(formula, case, got, expected=member, flush=flushes(target))
            except Violation as e:
                first = first or e
                continue
            best = r if best is None or (r is not None and r < best) else best
        if best is None and first is not None:
            raise first
        return best

    law("seed_examples", formula_id, None,
        "reproduces the seed's worked examples: " + "; ".join(sorted({e.source for e in formula.examples})),
        fixed=lambda dtype: [dict(c, _example=i) for i, (c, _) in enumerate(example_cases(formula, dtype))])(check)


def representable(formula: Formula, case: dict, example) -> bool:
    """Does the case (an example's inputs cast to a dtype) hold the example's inputs exactly?"""
    return all(not isinstance(case[a.name], np.ndarray)
               or X.fractions_of(case[a.name]) == _exactly(example.inputs[a.name])
               for a in formula.inputs)


def _exactly(v):
    if isinstance(v, (list, tuple)):
        return [_exactly(x) for x in v]
    if isinstance(v, (bool, str)) or v is None:
        return v
    return X.to_fraction(v)


def nan_law(formula_id: str, strategy):
    """NaN in gives NaN out (or, where the spec's nan_policy is 'raise', a clear error)."""
    formula = get(formula_id)
    from hypothesis import strategies as st

    float_args = [a.name for a in formula.inputs if a.kind not in ("op", "kind", "choice")]

    def poisoned(dtype):
        def poison(case, which, pos):
            case = dict(case)
            v = np.array(case[float_args[which % len(float_args)]], copy=True)
            flat_v = v.reshape(-1)
            flat_v[pos % flat_v.size] = np.nan
            case[float_args[which % len(float_args)]] = v
            return case

        return st.tuples(strategy(dtype), st.integers(0, 10), st.integers(0, 10)).map(lambda t: poison(*t))

    def check(target, case):
        try:
            got = target.call(formula.id, **case)
        except DomainError as e:
            note_behaviour("raises DomainError")
            if formula.nan_policy == "raise":
                return None
            raise Violation(f"NaN input raised {e!r}; the spec says NaN out") from None
        except TargetError as e:
            note_behaviour(f"raises {type(e.original).__name__}")
            raise
        if formula.nan_policy == "raise":
            raise Violation(f"NaN input gave {got!r}; the spec says raise")
        if not np.any(np.isnan(np.asarray(got, dtype=float))):
            note_behaviour("silently wrong")
            raise Violation(f"NaN input gave {np.asarray(got).tolist()!r}: a NaN was swallowed")
        note_behaviour("NaN")
        return None

    doc = "NaN in gives NaN out" if formula.nan_policy == "propagate" else "NaN in raises a clear error"
    law("nan", formula_id, poisoned, doc)(check)


def _choices(formula) -> set:
    return {a.name for a in formula.inputs if a.kind == "choice"}


def own_rejection(formula: Formula, target, argument: str, error) -> bool:
    """Does another library's own error (a TargetError) reject bad input in ``argument``? A
    ValueError or ArithmeticError does, or a KeyError where the argument is a name (an unknown
    sequence looked up in a table); nothing does on a target with strict_errors."""
    own = (ValueError, ArithmeticError) + ((KeyError,) if argument in _choices(formula) else ())
    return not getattr(target, "strict_errors", False) and isinstance(getattr(error, "original", None), own)


def rejects_law(formula_id: str, strategy, argument: str, rule: str, name="rejects"):
    """Bad input is rejected: a raised error (DomainError naming ``argument`` from impl) or NaN;
    a finite answer is silently wrong."""
    formula = get(formula_id)

    def check(target, case):
        try:
            got = target.call(formula.id, **case)
        except DomainError as e:
            if e.argument != argument:
                raise Violation(f"the error names {e.argument!r}, not {argument!r}: {e}") from None
            note_behaviour("raises DomainError")
            return None
        except TargetError as e:
            if own_rejection(formula, target, argument, e):
                note_behaviour(f"raises {type(e.original).__name__}")
                return None  # another library's own error: rejected, reported as behaviour
            raise Violation(f"bad input ({argument}: {rule}) raised {e}, "
                            f"not a DomainError naming {argument!r}") from None
        arr = np.asarray(got, dtype=float)
        if np.all(np.isnan(arr)):
            note_behaviour("NaN")
            return None
        note_behaviour("silently wrong" if np.all(np.isfinite(arr)) else "partly NaN")
        raise Violation(f"bad input ({argument}: {rule}) gave {arr.tolist()!r}: silently wrong")

    law(name, formula_id, strategy, f"rejects bad input: {argument} {rule}", bad=(argument, rule))(check)


# --- helpers for laws that compose several spec bounds --------------------------------------

def exact_of(a):
    return X.fractions_of(np.asarray(a))


def as_mp(x):
    return X.to_mp(X.to_fraction(x)) if not hasattr(x, "_mpf_") else x


def spec_bounds(fid, target, dtype, **ex):
    """The spec's bound per output component at exact inputs ``ex``; OutOfDomain where the
    formula's float domain does not reach (an overflowing result or scale)."""
    f = get(fid)
    if not in_domain(f, ex, dtype):
        raise OutOfDomain(f"{fid} out of its domain")
    return component_bounds(f, ex, dtype, flushes(target))


def check_errors(err, bound, what, metric="absolute error per component"):
    """err, bound: lists of mpf. Returns the worst ratio (with its error and bound), raises
    Violation above 1."""
    worst, at = 0.0, 0
    for i, (e, b) in enumerate(zip(err, bound)):
        r = math.inf if not X.MP.isfinite(e) else (float(e / b) if b > 0 else (0.0 if e == 0 else math.inf))
        if r > worst:
            worst, at = r, i
    m = Measured(worst, float(err[at]), float(bound[at]), metric) if err else Measured(0.0)
    if worst > 1:
        raise Violation(f"{what}: component {at} off by {float(err[at]):.3g}, bound {float(bound[at]):.3g}", m,
                        severity=None if X.MP.isfinite(err[at]) else "NaN or inf")
    return m


def abs_errors(got, exact):
    """|got - exact| per component, exactly (mpf); inf where got is not finite."""
    out = []
    for g, x in zip(flat(np.asarray(got, dtype=np.float64).tolist()), flat(exact)):
        out.append(X.MP.inf if not math.isfinite(g) else abs(X.to_mp(X.to_fraction(g)) - as_mp(x)))
    return out


def finite_or_out_of_domain(*arrays):
    """Arrays formed on the way (by a target or by the law) that over- or underflowed to inf or
    NaN: the case lies outside what the law speaks about."""
    for a in arrays:
        if not np.all(np.isfinite(np.asarray(a, dtype=np.float64))):
            raise OutOfDomain("overflow")


# --- small helpers the chapter law modules share -------------------------------------------------

def call(target, fid, **kw) -> np.ndarray:
    """The target's answer for ``fid`` on an input inside the domain (raising there is a Violation)."""
    return np.asarray(call_in_domain(target, get(fid), kw))


def _answer_shape(formula: Formula, kw: dict):
    """The batch shape of the array inputs (broadcast) and the output's shape; None where unknown."""
    batch = []
    for a in formula.inputs:
        x = kw.get(a.name)
        if a.kind in ("choice", "op", "kind") or not isinstance(x, np.ndarray) or a.shape is None:
            continue
        core = tuple(a.shape)
        if not all(isinstance(d, int) for d in core):  # ("n", 3): any number of points
            return None
        if x.ndim < len(core) or tuple(x.shape[x.ndim - len(core):]) != core:
            return None
        batch.append(x.shape[:x.ndim - len(core)])
    shape = getattr(formula.output, "shape", None)
    if not batch or shape is None or formula.exact_output or not all(isinstance(d, int) for d in shape):
        return None
    try:
        return tuple(np.broadcast_shapes(*batch)) + tuple(shape)
    except ValueError:
        return None


def need(fid, dtype, **ex) -> None:
    """OutOfDomain unless the exact inputs ``ex`` lie in ``fid``'s float domain."""
    if not in_domain(get(fid), ex, dtype):
        raise OutOfDomain(f"{fid}: outside its domain")


def compare(got, want, bound, what):
    """|got - want| <= bound componentwise (exact or mpf values, nested as they come), else Violation."""
    err = [abs(as_mp(g) - as_mp(w)) for g, w in zip(flat(got), flat(want))]
    return check_errors(err, [as_mp(b) for b in flat(bound)], what)


def grid(xs, n=3):
    """A flat list of n * n entries as n rows."""
    return [xs[i * n:(i + 1) * n] for i in range(n)]


def norm_mp(xs):
    """The 2-norm of the (nested) values, in mpf."""
    return X.MP.sqrt(sum((as_mp(x) ** 2 for x in flat(xs)), X.MP.mpf(0)))


def geodesic(A, B):
    """The rotation angle between two (near-)rotation matrices, stably (the design's metric, never acos of
    a trace): 2 asin(|A - B|_F / (2 sqrt 2)), in mpf."""
    f = norm_mp([as_mp(x) - as_mp(y) for x, y in zip(flat(A), flat(B))])
    return 2 * X.MP.asin(min(X.MP.mpf(1), f / (2 * X.MP.sqrt(2))))
