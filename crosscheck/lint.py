"""The tolerance lint of the vectors (as Wycheproof lints its files): every valid or acceptable test
must reject a standard set of wrong answers wherever they differ from the expected answer by more
than rounding. A tolerance that admits one of them is vacuous there, and an export error.

The wrong answers, for an output of the kind that has them:
  matrices (3x3, 4x4)   the transpose, the mirror (rows 0 and 1 swapped: det -1), the inverse, the identity
  quaternions           the conjugate (the inverse rotation), the identity, the other sign (where the
                        answer is not the set {q, -q})
  rotation vectors      -r (the inverse rotation)
  axis and angle        [theta, -a] (the inverse rotation), the identity [0, e_x]
  every float output    zero; in float64 groups the answer computed in float32 (the oracle at the
                        inputs rounded to float32, rounded to float32: the best a float32 computation
                        can do); the seed's literal errata (the planted literal versions' answers)

"More than rounding": some component differs from every right answer (every member of an answer
set) by more than sqrt(u) |expected_i| + 64 (u max_j |expected_j| + eta), u the group's unit
roundoff, eta its smallest subnormal (a rotation by 32 u and its inverse are one answer to rounding;
a zero for a tiny answer is not). The
errata's literal versions are right to a few ulps away from their bad regimes: there they are
rounding, not wrong. Euler-angle sets (judged on the rotation they build) are not linted.

A wrong answer that the inputs' own rounding reaches (rounding each input component by up to 32 times
its rounding, u |x| or eta / 2 on the subnormal grid, moves the exact answer that far:
lint.input_rounding_reach, measured on the oracle) is excused, and the test flagged IllConditioned:
there no answer can be told wrong by its distance, only by being finite (a rotation by 5e-324, whose
axis lies in entries on the subnormal grid; an angle of 7.7e6 in float32, which its rounding moves
by more than 2 pi).
"""
from __future__ import annotations

import math
import sys
from fractions import Fraction

import numpy as np

from cgconform.properties.accuracy import flat

ROUNDING = 64  # "rounding": up to 64 u of the answer's largest component (an inverse rotation by 32 u is one)
REACH = 32  # the inputs rounded by up to 32 u: the spec's c (at most 32) on their rounding
QUATERNION_KINDS = ("quaternion", "unit_quaternion", "quaternion_set")


def _members(test) -> list[list[float]]:
    """The right answers of a test, flat; for "unit-axis" (theta = 0) only theta counts."""
    from .vectors_schema import unnum

    eq = test.get("equivalence", "none")
    if eq == "any-of":
        ms = [[float(unnum(x)) for x in flat(m)] for m in test["expected"]]
    else:
        ms = [[float(unnum(x)) for x in flat(test["expected"])]]
    if eq == "sign":
        ms.append([-x for x in ms[0]])
    if eq == "unit-axis":
        ms = [m[:1] for m in ms]
    return ms


def differs(w: list, members: list, u: float, eta: float = 0.0) -> bool:
    """w differs from every right answer by more than rounding (module docstring)."""
    for m in members:
        top = max((abs(x) for x in m), default=0.0)
        if not any(abs(a - b) > math.sqrt(u) * abs(b) + ROUNDING * (u * top + eta) for a, b in zip(w, m)):
            return False
    return True


def _identity(shape):
    return [[1.0 if i == j else 0.0 for j in range(shape[1])] for i in range(shape[0])]


def _inverse(M):
    """The exact inverse (spec.exact.inverse), rounded to floats; None if singular or beyond range."""
    from cgconform.spec.exact import inverse

    inv = inverse(M)
    if inv is None:
        return None
    try:
        return [[float(x) for x in row] for row in inv]
    except OverflowError:  # beyond the dtype's range: no float answer to offer
        return None


def _nest_floats(v):
    from .vectors_schema import unnum

    return [_nest_floats(x) for x in v] if isinstance(v, list) else float(unnum(v))


def standard_wrong_answers(formula, expected) -> list[tuple[str, object]]:
    """(name, answer) for the output's kind, from one right answer ``expected`` (nested floats)."""
    kind, shape = formula.output.kind, np.shape(expected)
    E = expected
    out = [("zero", np.zeros(shape).tolist())]
    if len(shape) == 2 and shape[0] == shape[1]:
        T = np.asarray(E).T.tolist()
        out.append(("transpose", T))
        mirror = [list(E[1]), list(E[0])] + [list(r) for r in E[2:]]
        out.append(("mirror (rows 0 and 1 swapped, det -1)", mirror))
        out.append(("identity", _identity(shape)))
        inv = _inverse(E) if all(math.isfinite(x) for x in flat(E)) else None
        if inv is not None and inv != T:
            out.append(("inverse", inv))
    elif kind in QUATERNION_KINDS and shape == (4,):
        out.append(("conjugate (the inverse rotation)", [E[0], -E[1], -E[2], -E[3]]))
        out.append(("identity", [1.0, 0.0, 0.0, 0.0]))
        out.append(("other sign", [-x for x in E]))
    elif kind == "rotation_vector":
        out.append(("-r (the inverse rotation)", [-x for x in E]))
    elif kind == "axis_angle":
        out.append(("[theta, -a] (the inverse rotation)", [E[0]] + [-x for x in E[1:]]))
        out.append(("identity", [0.0, 1.0, 0.0, 0.0]))
    return out


def float32_answer(formula, test):
    """The oracle at the test's inputs rounded to float32, rounded to float32 (nested floats); None
    where those inputs leave the domain or the answer float32's range."""
    from cgconform.properties.accuracy import exact_inputs, oracle_of
    from cgconform.spec import exact as X

    from .vectors_judge import case_of

    case = case_of(formula, test, "float32")
    if any(isinstance(v, np.ndarray) and not np.all(np.isfinite(v)) for v in case.values()):
        return None
    ex = exact_inputs(formula, case)
    rule = formula.domain_for(np.dtype(np.float32))
    try:
        if rule is not None and not rule(**ex):
            return None
        want = oracle_of(formula, np.dtype(np.float32), ex)
    except (ValueError, ZeroDivisionError, ArithmeticError):
        return None
    vals = flat(want)
    if any(v is None or isinstance(v, (bool, str)) for v in vals):
        return None
    r = [X.round_to(v, np.float32) for v in vals]
    if not all(math.isfinite(x) for x in r):
        return None
    one = test["expected"][0] if test.get("equivalence") == "any-of" else test["expected"]
    return np.reshape(np.asarray(r), np.shape(one)).tolist()


def input_rounding_reach(formula, test, dtype_name) -> list | None:
    """How far rounding the inputs by up to REACH times their rounding moves the exact answer, per output
    component (flat floats): the larger of rounding_reach over k = 1 .. REACH and REACH times
    rounding_reach at k = 1. The grid of k finds what a single sample misses where the answer is not
    linear in the inputs at that scale: an angle whose rounding at 32 u |t| passes 2 pi turns a
    quaternion's sign, an axis that a 32 u rounding turns anywhere. REACH times the first move covers
    an answer linear in the inputs, or one a rounding by u already moves anywhere (sin of 1e300).
    None where a perturbed input leaves the oracle's domain."""
    first, whole = (rounding_reach(formula, test, dtype_name, (1,)),
                    rounding_reach(formula, test, dtype_name, range(1, REACH + 1)))
    if first is None or whole is None:
        return None
    return [max(REACH * a, b) for a, b in zip(first, whole)]


def rounding_reach(formula, test, dtype_name, sizes) -> list | None:
    """Per output component (flat floats), the sum over the input components x_j of the largest move
    of the exact answer when x_j alone moves by k r_j, k = +-each of ``sizes``, r_j = max(u |x_j|,
    eta / 2) (its rounding to the float grid: relative where x_j is normal, eta / 2 below, a zero
    too), u the group's unit roundoff: a componentwise condition measured on the oracle, not taken
    from the spec's bound. None where a moved input leaves the oracle's domain."""
    from cgconform.properties.accuracy import exact_inputs
    from cgconform.spec import exact as X

    from .vectors_judge import case_of

    dtype = np.dtype(dtype_name)
    ex = exact_inputs(formula, case_of(formula, test, dtype_name))
    u = Fraction(X.unit_roundoff(dtype))
    half_eta = Fraction(X.eta(dtype)) / 2
    base = [X.to_mp(v) for v in flat(formula.oracle(**ex))]
    reach = [X.MP.mpf(0)] * len(base)
    try:
        for arg in formula.inputs:
            v = ex[arg.name]
            if not isinstance(v, (list, Fraction)):
                continue
            n = len(flat(v))
            for j in range(n):
                worst = [X.MP.mpf(0)] * len(base)
                for step in (sign * k for k in sizes for sign in (1, -1)):
                    vals = [x + step * max(u * abs(x), half_eta) if i == j else x for i, x in enumerate(flat(v))]
                    moved = dict(ex)
                    moved[arg.name] = np.reshape(np.asarray(vals, dtype=object),
                                                 np.shape(np.asarray(v, dtype=object))).tolist() \
                        if isinstance(v, list) else vals[0]
                    got = [X.to_mp(x) for x in flat(formula.oracle(**moved))]
                    worst = [max(w, abs(g - b)) for w, g, b in zip(worst, got, base)]
                reach = [r + w for r, w in zip(reach, worst)]
    except (ValueError, ZeroDivisionError, ArithmeticError):
        return None
    return [float(r) for r in reach]


def within_input_rounding(w, members, reach) -> bool:
    """Every component of w is within the inputs' rounding reach of some right answer."""
    return any(all(abs(a - b) <= r for a, b, r in zip(w, m, reach)) for m in members)


def lint_test(formula, test, dtype_name, wrong, reach=None) -> tuple[list[str], list[str]]:
    """The wrong answers ``wrong`` [(name, answer)] this test accepts though they differ by more than
    rounding: (problems, excused). A wrong answer within the reach of the inputs' own rounding (by REACH u)
    (input_rounding_reach, a callable giving it, called only when needed) is excused: the problem itself
    cannot tell it from the right one there (an angle of 1e300, where sin is determined only to the
    argument's rounding; a point on a plane to within its coordinates' rounding). The test is flagged
    IllConditioned. Anything else is a problem: an export error."""
    from cgconform.properties.law import Violation

    from .vectors_judge import judge

    if test["result"] == "invalid" or formula.exact_output or test.get("equivalence") == "euler-set":
        return [], []
    u = float(np.finfo(np.dtype(dtype_name)).eps) / 2
    eta = float(np.finfo(np.dtype(dtype_name)).smallest_subnormal)
    members = _members(test)
    out, excused = [], []
    known = []
    for name, w in wrong:
        got = np.asarray(w, dtype=np.float64).astype(dtype_name)
        if not np.all(np.isfinite(got)):
            continue
        wf = [float(x) for x in got.reshape(-1)]
        if test.get("equivalence") == "unit-axis":
            wf = wf[:1]
        if not differs(wf, members, u, eta):
            continue
        try:
            ratio = judge(formula, test, got, dtype_name)
        except Violation:
            continue
        if reach is not None and not known:
            known.append(reach())
        r = known[0] if known else None
        if r is not None and test.get("equivalence") != "unit-axis" and within_input_rounding(wf, members, r):
            excused.append(name)
            continue
        out.append(f"{formula.id} tcId {test['tcId']} ({dtype_name}): the {name} passes its tolerance "
                   f"(worst component at {ratio:.3g} of it)")
    return out, excused


def wrong_answers(formula, test, dtype_name, f32=None, literal_answers=()) -> list:
    """The standard set for one test: from its first right answer, plus the float32 answer ``f32``
    (float64 groups) and the errata's literal answers [(erratum key, answer)]."""

    if test["result"] == "invalid" or formula.exact_output or test.get("equivalence") == "euler-set":
        return []
    E = test["expected"][0] if test.get("equivalence") == "any-of" else test["expected"]
    E = np.asarray(_nest_floats(E), dtype=np.float64).tolist()
    out = standard_wrong_answers(formula, E)
    if f32 is not None and dtype_name == "float64":
        out.append(("answer computed in float32", f32))
    out += [(f"seed's literal version ({key})", a) for key, a in literal_answers]
    return out


# IDs whose vectors still hold tests that accept a standard wrong answer, each with what is wrong in
# its bound (issue 14, item 2). Their findings are printed by the export, not raised; every other ID's
# are export errors, and an ID listed here that lints clean is one too (take it off the list).
KNOWN: dict = {}


def check_known(problems: list[str], linted: set) -> tuple[list[str], list[str]]:
    """(errors, known): problems of IDs outside KNOWN are errors, as is a KNOWN ID among ``linted``
    (the IDs exported) with no problem left."""
    errors = [p for p in problems if p.split(" ", 1)[0] not in KNOWN]
    known = [p for p in problems if p.split(" ", 1)[0] in KNOWN]
    found = {p.split(" ", 1)[0] for p in known}
    errors += [f"{fid}: listed in crosscheck/lint.py KNOWN but lints clean now: take it off the list"
               for fid in sorted(set(KNOWN) & linted - found)]
    return errors, known


class LintError(ValueError):
    """Tests whose tolerance admits a standard wrong answer (the lines name them)."""

    def __init__(self, problems: list[str], doc=None):
        self.problems, self.doc = problems, doc  # doc: the file as built, for export to write all the same
        head = f"{len(problems)} vectors test(s) accept a wrong answer (the tolerance lint, crosscheck/lint.py):"
        super().__init__("\n  ".join([head] + problems[:40] + ([f"... and {len(problems) - 40} more"]
                                                                 if len(problems) > 40 else [])))


# --- tightness: how much room a tolerance leaves a good implementation --------------------------

def tightness(record: dict) -> list[dict]:
    """Per spec ID, from a target's record (`cgconform vectors record`): over its tests judged against a
    tolerance, the ratio tolerance / error at each test's tightest component (the inverse of the
    judge's ratio), its median and largest, and how many answers were exact (error 0: no ratio).
    A large median says the bound is loose for that target; the lint says whether it is vacuous."""
    from .vectors_schema import unnum

    per: dict[str, list] = {}
    for key, c in record["cases"].items():
        fid = key.rsplit("#", 1)[0]
        row = per.setdefault(fid, [0, 0, []])  # judged, exact, tolerance / error
        r = c.get("ratio")
        if c["status"] not in ("pass", "fail") or r is None:
            continue
        r = float(unnum(r))
        row[0] += 1
        if r == 0:
            row[1] += 1
        else:
            row[2].append(1 / r if r > 1 / sys.float_info.max else math.inf)  # r subnormal: beyond floats
    out = []
    for fid, (n, exact, room) in sorted(per.items()):
        if not n:
            continue
        room.sort()
        out.append({"id": fid, "judged": n, "exact": exact,
                    "median": float(np.median(room)) if room else None, "largest": room[-1] if room else None,
                    "smallest": room[0] if room else None})
    return out


def tightness_table(rows: list[dict]) -> str:
    """The rows as a Markdown table (as the README gives it)."""
    def f(x):
        if x is None:
            return "-"
        return f"{x:.3g}" if x < 1e6 else (f"{x:.1e}" if x < math.inf else "> 1.8e308")

    lines = ["| ID | tests judged | exact | tolerance / error: median | largest | smallest |",
             "|---|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['id']} | {r['judged']} | {r['exact']} | {f(r['median'])} | {f(r['largest'])} | "
                     f"{f(r['smallest'])} |")
    return "\n".join(lines)
