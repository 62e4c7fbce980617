"""Gradient laws: on a target with its own autodiff (``target.vjp``: jax, torch, kornia, roma,
OpenCV's Jacobian output), the derivative of each rotation ID agrees with the oracle's.

``<ID>:gradient`` draws the cases of ``<ID>:accuracy`` (its fixed edge cases too, every k-th of
them up to MAX_FIXED: the identity, r = 0, near pi, near the lock), weights the output by fixed w (1.0 to 1.5, so no
component
cancels another), and compares the target's d/dx sum(w * f(x)) with the oracle's, found by
differences at 60 digits (steps 1e-25 relative; where the forward and backward quotients differ,
f has no derivative at x, a branch switch or the lock, and the case is not counted).

The bound, per component i: C (u + eta / min|x|) max(1, |g|_inf) + 4 |g_i(x (1 + 2u s)) - g_i(x)|,
min|x| the smallest norm among the input vectors. Every differentiable input must get a gradient.
- The first term is autodiff of an expression of k rounded operations, within about k u of the
  gradient's size; C = 64 covers every rotation formula here (as tests/test_backends.py has it).
- eta / min|x| (eta the dtype's smallest subnormal, or normal where the target flushes): near
  underflow an input vector, and the intermediates proportional to it, hold eta / |x| relative
  digits.
- The last is the gradient's own condition: any float implementation rounds its inputs and
  intermediates (|r|, the trace) by u, and the exact gradient at a relative perturbation 2u (signs
  s = +-1 by component) shows how much that moves it: large for huge angles (cos |r| at
  |r| = 1e10), 1/s near the lock. No input range is cut off; the bound grows where the derivative
  is ill-conditioned.
A target whose branch differs from the oracle's (q for -q is handled: the quaternion case flips
the sign; a value more than 1000 bounds away is another set member, or wrong, for the accuracy
law to judge) is not counted."""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from cgconform.spec import exact as X
from cgconform.spec import get

from .accuracy import exact_inputs, flat, flushes, in_domain
from .law import LAWS, Measured, NotJudged, OutOfDomain, Violation, dtype_of, law

C_GRAD = 64
MAX_FIXED = 32
STEP = Fraction(1, 10 ** 25)
CHAPTERS = (6, 7, 8, 9)  # the rotation chapters: what the autodiff targets (kornia, roma, ...) have
# The Euclidean Bezier curves' outputs scale with their points, and so do their derivatives'
# rounding errors (d/du of a curve through points of size 1e3): "64u of the gradient's size" is
# no bound there, and no adapter has them; impl's are checked in tests/test_backends.py.
EXCLUDED = ("bezier.",)


def weights_for(n: int) -> list:
    return [1 + Fraction((7 * k) % 11, 22) for k in range(n)]


def _shift(ex: dict, name: str, k: int, d) -> dict:
    """ex with component k (row-major) of input ``name`` moved by d."""
    out = dict(ex)
    vals = flat(ex[name]) if isinstance(ex[name], list) else [ex[name]]
    vals = list(vals)
    vals[k] = vals[k] + d
    out[name] = _reshape(vals, ex[name])
    return out


def _reshape(vals, like):
    if not isinstance(like, list):
        return vals[0]
    it = iter(vals)

    def build(node):
        return [build(c) for c in node] if isinstance(node, list) else next(it)

    return build(like)


def _values(v) -> list:
    return flat(v) if isinstance(v, list) else [v]


def oracle_gradient(formula, ex: dict, weights: list, names, h=STEP) -> dict:
    """{name: [d/dx_k sum(w * f)]} by differences of the exact oracle at a step h relative to each
    input's size (a power of two, so polynomial oracles stay exact). Each output component is
    differenced on its own before the weighted sum (a sum first would lose a 1e-300 component
    next to a 1). OutOfDomain where the forward and backward quotients disagree: f has a kink or
    a jump at x (a branch switch, the lock, antiparallel directions), no derivative to compare."""
    mp = X.MP
    sizes = {n: max(abs(v) for v in _values(ex[n])) for n in names}
    largest = max(sizes.values())
    out = {}
    for name in names:
        vals = _values(ex[name])
        # the precision is raised by the case's range of scales, so that an O(1) output still shows
        # a step 1e-25 of an input of 1e-46, and x + h keeps h at x = 1e30
        # steps relative to an input below 1 (a kink at 0 stays outside them), absolute above it
        # (angles vary on the scale of a radian however large they are)
        scale = _pow2_at_least(min(sizes[name], Fraction(1))) if sizes[name] else Fraction(1)
        step = h * scale
        extra = int(mp.log(max(largest, 1) / scale, 2))
        with mp.workprec(X.PREC_BITS + min(extra, 4000) + 100):
            hs = X.to_mp(step)
            base = [X.to_mp(o) for o in flat(formula.oracle(**ex))]
            grad = []
            for k in range(len(vals)):
                up = [X.to_mp(o) for o in flat(formula.oracle(**_shift(ex, name, k, step)))]
                down = [X.to_mp(o) for o in flat(formula.oracle(**_shift(ex, name, k, -step)))]
                fwd = mp.fsum(X.to_mp(w) * (a - b) for w, a, b in zip(weights, up, base)) / hs
                bwd = mp.fsum(X.to_mp(w) * (b - c) for w, b, c in zip(weights, base, down)) / hs
                if abs(fwd - bwd) > mp.mpf(10) ** -12 * (1 + abs(fwd) + abs(bwd)):
                    raise OutOfDomain(f"f is not differentiable here (one-sided quotients in {name}[{k}] differ)")
                grad.append((fwd + bwd) / 2)
        out[name] = grad
    return out


def _pow2_at_least(x: Fraction) -> Fraction:
    """A power of two >= x > 0 (a step that scales exactly)."""
    p = Fraction(1)
    while p < x:
        p *= 2
    while p / 2 >= x:
        p /= 2
    return p


def tangent(kind: str, x: list, g: list) -> list:
    """The part of a gradient g (at input x) that the function's values define. Functions of a
    rotation matrix, a unit quaternion or a unit vector are defined on a manifold and extended off
    it however an implementation likes (Shepperd's branches, q / |q|, ...): only the derivative
    along the manifold is comparable. For a rotation R, the derivatives along R [e_i]_x, i = 1..3
    (<G, R E_i>); for a unit vector, g without its radial part. Other inputs: g as it is."""
    mp = X.MP
    xs = [X.to_mp(v) for v in x]
    if kind == "rotation":
        R = [xs[0:3], xs[3:6], xs[6:9]]
        G = [g[0:3], g[3:6], g[6:9]]
        out = []
        for i in range(3):
            E = [[0] * 3 for _ in range(3)]  # [e_i]_x
            j, k = (i + 1) % 3, (i + 2) % 3
            E[k][j], E[j][k] = 1, -1
            RE = [[mp.fsum(R[a][c] * E[c][b] for c in range(3)) for b in range(3)] for a in range(3)]
            out.append(mp.fsum(G[a][b] * RE[a][b] for a in range(3) for b in range(3)))
        return out
    if kind in ("unit_quaternion", "unit_vector"):
        n2 = mp.fsum(v * v for v in xs)
        if n2 == 0:
            return list(g)
        radial = mp.fsum(a * b for a, b in zip(g, xs)) / n2
        return [a - radial * b for a, b in zip(g, xs)]
    return list(g)


def _perturbed(ex: dict, names, dtype) -> dict:
    """ex with every float input component scaled by (1 + 2u s), s = +1, -1, +1, ..."""
    u = Fraction(X.unit_roundoff(dtype))
    out = dict(ex)
    for name in names:
        vals = flat(ex[name]) if isinstance(ex[name], list) else [ex[name]]
        out[name] = _reshape([v * (1 + 2 * u * (1 if k % 2 == 0 else -1)) for k, v in enumerate(vals)], ex[name])
    return out


_WHAT = {"rotation": "along R [e_k]_x", "unit_quaternion": "tangent part", "unit_vector": "tangent part"}


def gradient_law(formula_id: str) -> None:
    formula = get(formula_id)
    acc = LAWS[f"{formula_id}:accuracy"]
    names = [a.name for a in formula.inputs if a.kind not in ("op", "kind", "choice")]
    kinds = {a.name: a.kind for a in formula.inputs}
    quaternion_out = formula.output.kind == "quaternion"

    def check(target, case):
        dtype = dtype_of(case)
        for n in names:
            if np.asarray(case[n]).ndim > len(_core_shape(formula, n)):
                raise OutOfDomain("the gradient law takes one item at a time")
        ex = exact_inputs(formula, case)
        try:
            inside = in_domain(formula, ex, dtype)
        except ValueError:  # an infinite condition number: at a singularity, no derivative
            inside = False
        if not inside:
            raise OutOfDomain("outside the domain")
        u = X.MP.mpf(X.unit_roundoff(dtype))
        # near underflow an input x carries relative precision eta / |x| only, and so do the
        # intermediates proportional to it (x / |x|, the scaled x) that the chain rule multiplies:
        # a relative term eta / |x|, x each input vector (negligible unless one is nearly subnormal)
        norms = [X.MP.sqrt(X.to_mp(sum(v * v for v in _values(ex[n])))) for n in names]
        norms = [v for v in norms if v != 0]
        under = X.MP.mpf(X.eta(dtype, flushes(target))) / min(norms) if norms else 0
        if (formula.tolerance is not None
                and max(abs(X.to_mp(c)) for c in flat(formula.tolerance.scale(**ex))) * C_GRAD * u > 1):
            # the value's own condition number exceeds 1/(C u): the spec's bound on the value is
            # O(1) (in the lock zone, at |r| = 1e15), and so says nothing of its derivative
            raise OutOfDomain("the value is too ill-conditioned here for its derivative to be judged")
        got = np.asarray(target.call(formula.id, **case), dtype=np.float64)
        want = [X.to_mp(v) for v in flat(formula.oracle(**ex))]
        if not np.all(np.isfinite(got)):
            raise NotJudged("the value is not finite (the accuracy law judges it)")
        sign = 1
        if quaternion_out and sum(float(g) * float(w) for g, w in zip(got.reshape(-1), want)) < 0:
            sign = -1  # the target chose -q: its derivative is that of -f
        # a value far outside the spec's bound (1000 of them) is another member of the answer set
        # (or a wrong value, which the accuracy law judges): its derivative is not the oracle's
        vb = _value_bounds(formula, ex, dtype, target)
        if any(abs(X.to_mp(Fraction(float(g))) - sign * w) > 1000 * b for g, w, b in zip(got.reshape(-1), want, vb)):
            raise NotJudged("the target's value is another member of the answer set, or wrong (see its accuracy law)")
        # the weights as the target gets them, rounded to its dtype (the exact gradient uses those)
        w = [Fraction(float(v)) for v in np.array([float(x) for x in weights_for(len(want))], dtype=dtype)]
        g1 = oracle_gradient(formula, ex, w, names)
        fmax = X.fmt(dtype)[2]
        if any(abs(v) > X.to_mp(fmax) / 4 for n in names for v in g1[n]):
            raise OutOfDomain("the gradient lies beyond the dtype's range")
        wts = np.array([float(v) * sign for v in w], dtype=dtype).reshape(got.shape)
        grads = target.vjp(formula.id, wts, **{k: v for k, v in case.items() if not k.startswith("_")})
        missing = [n for n in names if n not in grads]
        if missing:  # a detach, or a vjp that forgets an argument
            raise Violation(f"vjp gave no gradient for {missing} (got {sorted(grads)})", float("inf"))
        rows = []  # (input, k, got, exact, size) on the tangent space
        for n in names:
            g = np.asarray(grads[n], dtype=np.float64).reshape(-1)
            if not np.all(np.isfinite(g)):
                raise Violation(f"d/d{n} of sum(w f) is {g.tolist()}: not finite where f is smooth", float("inf"),
                                severity="NaN or inf")
            x = _values(ex[n])
            g = tangent(kinds[n], x, [X.to_mp(Fraction(float(v))) for v in g])
            exact = [sign * v for v in tangent(kinds[n], x, g1[n])]
            size = max(X.MP.mpf(1), max(abs(v) for v in exact))
            rows += [(n, k, gk, xk, size) for k, (gk, xk) in enumerate(zip(g, exact))]
        rounding = {id(r): C_GRAD * (u + under) * r[4] for r in rows}
        moved = {}
        if any(abs(r[2] - r[3]) > rounding[id(r)] for r in rows):
            # only then the condition term (another 2n + 1 oracle calls): the exact gradient at
            # the perturbed inputs
            gp = oracle_gradient(formula, _perturbed(ex, names, dtype), w, names)
            for n in names:
                xp = _values(_perturbed(ex, names, dtype)[n])
                moved[n] = [sign * v for v in tangent(kinds[n], xp, gp[n])]
        worst = 0.0
        for row in rows:
            n, k, gk, xk, _ = row
            bound = rounding[id(row)] + (4 * abs(moved[n][k] - xk) if moved else 0)
            err = abs(gk - xk)
            r = float(err / bound)
            if r > 1:
                raise Violation(f"d/d{n}[{k}] of sum(w f) ({_WHAT.get(kinds[n], 'component')}): got {float(gk):.17g}, "
                                f"exact {float(xk):.17g} (w = {[float(v) for v in w]}), {r:.3g} x bound", r)
            if r >= worst:
                worst = Measured(r, float(err), float(bound), "absolute error of the gradient, per component")
        return worst

    def fixed(dtype):
        # every k-th of the accuracy law's fixed cases, at most MAX_FIXED: a gradient case costs
        # ~3n oracle evaluations (n inputs) and one autodiff pass, and the Euler IDs have ~120
        # fixed cases (every convention times every regime); a stride keeps both spread
        cases = acc.fixed(dtype) if acc.fixed else []
        k = max(1, -(-len(cases) // MAX_FIXED))
        return cases[::k]

    law("gradient", formula_id, acc.strategy,
        "autodiff gradient = the oracle's derivative, within 64u of its size plus its condition "
        "(the exact gradient's change under a 2u input perturbation)",
        fixed=fixed, dtypes=acc.dtypes, needs="vjp", cost=4)(check)


def _value_bounds(formula, ex, dtype, target):
    """The spec's bound on each output component (a floor of u where the output is exact)."""
    from .accuracy import component_bounds

    if formula.tolerance is None:
        return [X.MP.mpf(X.unit_roundoff(dtype))] * len(flat(formula.oracle(**ex)))
    return component_bounds(formula, ex, dtype, flushes(target))


def _core_shape(formula, name):
    return next(a.shape for a in formula.inputs if a.name == name)


def register() -> None:
    from cgconform.spec import all_formulas

    for f in all_formulas():
        if (f.chapter in CHAPTERS and f.differentiable and not f.id.startswith(EXCLUDED)
                and f"{f.id}:accuracy" in LAWS and f"{f.id}:gradient" not in LAWS):
            gradient_law(f.id)
