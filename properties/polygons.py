"""Laws of chapter 3 for convex polygons (polygon.convex): regular polygons and collinear
rectangles are convex, stars and dented polygons are not, and the answer does not depend on
labelling."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import get

from .accuracy import accuracy_law, call_in_domain, nan_law, rejects_law
from .accuracy import exact_of as _fr
from .law import OutOfDomain, Violation, law
from .strategies import cast, exp_range, floats, vectors

V = vectors


# --- polygon.convex -------------------------------------------------------------------------

def _poly_vertices(n, orient, phase, r, cx, cy, k=1):
    j = np.arange(n)
    ang = phase + orient * 2 * np.pi * k * j / n
    return np.stack([cx + r * cr.cos(ang), cy + r * cr.sin(ang)], axis=-1)


def _scale_and_center(dtype):
    lo, hi = exp_range(dtype)
    e = st.one_of(st.integers(-8, 8), st.integers(lo + 40, hi - 4))
    return st.tuples(e, floats(dtype, -4.0, 4.0), floats(dtype, -4.0, 4.0))


def _finite_poly(V):
    return np.all(np.isfinite(V)) and get("polygon.convex").domain(_fr(V))


def _regular(dtype, k_of=lambda n: st.just(1), ns=tuple(range(3, 13))):
    def build(n, orient, phase, sc, k):
        e, a, b = sc
        r = 2.0 ** e
        with np.errstate(all="ignore"):
            return cast(dtype, _poly_vertices(n, orient, phase, r, a * r, b * r, k))

    return st.sampled_from(ns).flatmap(lambda n: st.builds(
        build, st.just(n), st.sampled_from([1, -1]), st.floats(0, 2 * np.pi), _scale_and_center(dtype), k_of(n))
    ).filter(_finite_poly)


def _collinear_rectangle(dtype):
    """An axis-aligned rectangle with its edges' midpoints as extra vertices: exactly collinear."""
    def build(a, b, e, orient, shift):
        s = 2.0 ** e
        pts = np.array([[0, 0], [a, 0], [2 * a, 0], [2 * a, b], [2 * a, 2 * b], [a, 2 * b], [0, 2 * b], [0, b]], float)
        pts = pts[::orient] * s
        return cast(dtype, np.roll(pts, shift, axis=0))

    return st.builds(build, st.integers(1, 64), st.integers(1, 64), st.integers(-20, 20), st.sampled_from([1, -1]),
                     st.integers(0, 7)).filter(_finite_poly)


def _stars(dtype):
    def ks(n):
        return [k for k in range(2, (n + 1) // 2) if math.gcd(n, k) == 1]

    return _regular(dtype, lambda n: st.sampled_from(ks(n)), tuple(n for n in range(5, 13) if ks(n)))


def _dents(dtype):
    def build(n, orient, phase, sc, i, delta):
        e, a, b = sc
        r = 2.0 ** e
        P = _poly_vertices(n, orient, phase, r, a * r, b * r)
        ang = phase + orient * 2 * np.pi * i / n
        rho = r * (cr.cos(2 * np.pi / n) - delta)  # inside the chord between its neighbours
        P[i] = [a * r + rho * cr.cos(ang), b * r + rho * cr.sin(ang)]
        with np.errstate(all="ignore"):
            return cast(dtype, P)

    return st.integers(4, 12).flatmap(lambda n: st.builds(
        build, st.just(n), st.sampled_from([1, -1]), st.floats(0, 2 * np.pi), _scale_and_center(dtype),
        st.one_of(st.just(0), st.integers(0, n - 1)), st.floats(0.05, 0.9))).filter(_finite_poly)


def _pushed_midpoint(dtype):
    """A regular polygon with an extra vertex at an edge's midpoint, pushed out or in by
    2^-k of the radius: convex, concave, or within rounding of collinear."""
    def build(n, phase, i, k, sign):
        P = _poly_vertices(n, 1, phase, 1.0, 0.0, 0.0)
        a, b = P[i], P[(i + 1) % n]
        mid = (a + b) / 2
        out = cr.unit(mid)
        Q = np.insert(P, i + 1, mid + sign * 2.0 ** -k * out, axis=0)
        return cast(dtype, Q)

    return st.builds(build, st.integers(3, 8), st.floats(0, 2 * np.pi), st.integers(0, 2), st.integers(1, 60),
                     st.sampled_from([1.0, -1.0])).filter(_finite_poly)


def _random_polygons(dtype):
    return st.integers(3, 8).flatmap(lambda n: st.lists(V(dtype, 2), min_size=n, max_size=n)).map(
        lambda vs: cast(dtype, np.stack(vs))).filter(_finite_poly)


def _polygons(dtype):
    return st.one_of(_random_polygons(dtype), _regular(dtype), _stars(dtype), _dents(dtype),
                     _pushed_midpoint(dtype), _collinear_rectangle(dtype))


def _poly_cases(dtype):
    return _polygons(dtype).map(lambda V: {"V": V})


accuracy_law("polygon.convex", _poly_cases)
nan_law("polygon.convex", _poly_cases)
rejects_law("polygon.convex",
            lambda dtype: st.builds(lambda V, i: {"V": np.insert(V, i % len(V), V[i % len(V)], axis=0)},
                                    _polygons(dtype), st.integers(0, 11)),
            "V", "consecutive vertices must be distinct")
rejects_law("polygon.convex",
            lambda dtype: st.integers(1, 2).flatmap(lambda n: st.lists(V(dtype, 2), min_size=n, max_size=n)).map(
                lambda vs: {"V": cast(dtype, np.stack(vs))}),
            "V", "must have at least 3 vertices", name="rejects_too_few")


def _poly_law(name, strategy, want, doc):
    @law(name, "polygon.convex", lambda dtype: strategy(dtype).map(lambda V: {"V": V}), doc)
    def check(target, c):
        oracle = get("polygon.convex").oracle_for(c["V"].dtype)
        if oracle(_fr(c["V"])) is not want:
            raise OutOfDomain("the rounded vertices changed the answer (or made it either)")
        got = bool(np.asarray(call_in_domain(target, get("polygon.convex"), c)))
        if got is not want:
            raise Violation(f"{name}: got {got} for V = {c['V'].tolist()}")

    return check


_poly_law("regular_convex", lambda dt: st.one_of(_regular(dt), _collinear_rectangle(dt)), True,
          "regular polygons, either orientation, any size and place, and rectangles with exactly "
          "collinear extra vertices, are convex")
_poly_law("star_not_convex", _stars, False,
          "star polygons {n/k} (the pentagram, ...) turn one way at every vertex but wind k > 1 times: "
          "not convex")
_poly_law("dent_not_convex", _dents, False, "a convex polygon with one vertex pushed inside is not convex")


@law("relabel_invariant", "polygon.convex",
     lambda dtype: st.builds(lambda c, j, rev: dict(c, shift=j, reverse=rev), _poly_cases(dtype),
                             st.integers(0, 11), st.booleans()),
     "convexity does not depend on which vertex comes first or on the orientation: a cyclic shift "
     "and a reversal of the vertices give the same answer (where the spec decides one)")
def _relabel(target, c):
    V = c["V"]
    if get("polygon.convex").oracle_for(V.dtype)(_fr(V)) is None:
        raise OutOfDomain("within rounding: the spec accepts either answer")
    W = np.roll(V, c["shift"] % len(V), axis=0)
    if c["reverse"]:
        W = W[::-1].copy()
    f = get("polygon.convex")
    a = bool(np.asarray(call_in_domain(target, f, {"V": V})))
    b = bool(np.asarray(call_in_domain(target, f, {"V": W})))
    if a != b:
        raise Violation(f"convex(V) = {a} but {b} after shifting by {c['shift']}"
                        f"{' and reversing' if c['reverse'] else ''}; V = {V.tolist()}")
