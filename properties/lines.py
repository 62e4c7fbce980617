"""Laws of chapter 3 for lines: the explicit line (line.explicit) and the distance from a line
(line.point_distance).

Every bound below is the sum of the spec bounds of what the law composes (``_bound``: the spec's
c (u scale + eta) per component, at the exact inputs that were actually used), plus the exact
effect of what the law itself rounds or of a unit vector that is unit only to within rounding
(eps = |n|^2 - 1, computed exactly). No hand-set tolerances."""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import exact as EX
from cgconform.spec import get
from cgconform.spec.exact import to_fraction, vnorm

from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import accuracy_law, call_in_domain, nan_law, rejects_law, skip_if_flushed
from .law import dtype_of, law
from .accuracy import abs_errors as _err, as_mp as _mp, check_errors as _check, exact_of as _fr, spec_bounds as _bound
from .strategies import case, cast, floats, unit_vectors, vectors
from .planes import along_normal, line_parameters, mpnorm, non_unit, rounding_of_step

V = vectors
U = unit_vectors


# --- line.explicit --------------------------------------------------------------------------

def _explicit_cases(dtype):
    P = V(dtype, 2)
    p = EX.fmt(dtype)[0]  # 53, 24: -log2 u

    def near_vertical(a, k, y, s):
        x = float(a[0])
        return a, cast(dtype, [x * (1 + s * 2.0 ** -k) if x != 0 else s * 2.0 ** -k, y])

    cases = st.one_of(
        st.tuples(P, P),
        st.builds(near_vertical, P, st.integers(1, p - 1), floats(dtype), st.sampled_from([1.0, -1.0])),
        st.builds(lambda a, x: (a, cast(dtype, [x, a[1]])), P, floats(dtype)),  # horizontal
        st.builds(lambda a, y: (a, cast(dtype, [-a[0], y])), P, floats(dtype)),  # |x1| = |x2|
        st.builds(lambda a, k: (a, cast(dtype, a.astype(np.float64) * 2.0 ** k)), P, st.integers(-20, 20)),  # b = 0
    )
    return cases.map(lambda t: {"P1": t[0], "P2": t[1]}).filter(
        lambda c: np.all(np.isfinite(c["P2"])) and c["P1"][0] != c["P2"][0])


accuracy_law("line.explicit", _explicit_cases)
nan_law("line.explicit", _explicit_cases)
rejects_law("line.explicit",
            lambda dtype: st.one_of(
                st.builds(lambda a, y: {"P1": a, "P2": cast(dtype, [a[0], y])}, V(dtype, 2), floats(dtype)),
                V(dtype, 2).map(lambda a: {"P1": a, "P2": a.copy()})),  # the same point twice
            "P2", "must not have the same x as P1 (a vertical line has no slope-intercept form)")


@law("passes_through", "line.explicit", _explicit_cases,
     "both points satisfy y = m x + b: |y_i - (m x_i + b)| <= |x_i| bound_m + bound_b")
def _passes_through(target, c):
    dt = dtype_of(c)
    ex = {"P1": _fr(c["P1"]), "P2": _fr(c["P2"])}
    bm, bb = _bound("line.explicit", target, dt, **ex)
    got = call_in_domain(target, get("line.explicit"), c)
    _finite(got)
    m, b = _fr(got)
    errs, bounds = [], []
    for x, y in (ex["P1"], ex["P2"]):
        errs.append(abs(_mp(y - (m * x + b))))
        bounds.append(abs(_mp(x)) * bm + bb)
    return _check(errs, bounds, f"(m, b) = {np.asarray(got).tolist()}")


@law("symmetric", "line.explicit", _explicit_cases,
     "the line through P1, P2 is the line through P2, P1: (m, b) agree within the sum of both bounds")
def _explicit_symmetric(target, c):
    dt = dtype_of(c)
    ex = {"P1": _fr(c["P1"]), "P2": _fr(c["P2"])}
    bnd = _bound("line.explicit", target, dt, **ex)
    f = get("line.explicit")
    a = call_in_domain(target, f, c)
    b = call_in_domain(target, f, {"P1": c["P2"], "P2": c["P1"]})
    _finite(a, b)
    return _check(_err(a, _fr(b)), [2 * x for x in bnd], f"{np.asarray(a).tolist()} vs {np.asarray(b).tolist()}")


# --- line.point_distance --------------------------------------------------------------------

def _line_cases(dtype):
    def near_line(B, w, t, m, k):
        with np.errstate(all="ignore"):
            w64 = w.astype(np.float64)
            off = np.cross(w64, m.astype(np.float64))
            Q = cast(dtype, B.astype(np.float64) + float(t) * w64 + 2.0 ** -k * off)
        return {"Q": Q, "B": B, "w": w}

    near = st.builds(near_line, V(dtype), U(dtype), line_parameters(dtype), V(dtype), st.integers(0, 60)).filter(
        lambda c: np.all(np.isfinite(c["Q"])))
    return st.one_of(case(Q=V(dtype), B=V(dtype), w=U(dtype)), near)


accuracy_law("line.point_distance", _line_cases)
nan_law("line.point_distance", _line_cases)
rejects_law("line.point_distance", lambda dtype: case(Q=V(dtype), B=V(dtype), w=non_unit(dtype)), "w",
            "must be a unit vector (the zero vector is no direction)")


@law("on_line", "line.point_distance", lambda dtype: along_normal(dtype, ("B", "w", "t")),
     "Q = B + t w (rounded) is on the line: its distance is at most |w| |e| + the bound, e the "
     "a-priori rounding of Q (|w x (t w + e)| = |w x e|)")
def _on_line(target, c):
    B, w, t = c["B"], c["w"], c["t"]
    dt = B.dtype
    Q, e = rounding_of_step(B, t, w, dt)
    skip_if_flushed(target, {"Q": Q})
    wf = _fr(w)
    b = _bound("line.point_distance", target, dt, Q=_fr(Q), B=_fr(B), w=wf)[0]
    d = call_in_domain(target, get("line.point_distance"), {"Q": Q, "B": B, "w": w})
    return _check(_err(d, [0]), [b + vnorm(wf) * mpnorm(e)], f"dist(B + t w) = {float(d)!r}")


@law("along_line", "line.point_distance",
     lambda dtype: st.builds(lambda c, t: dict(c, t=t), _line_cases(dtype), line_parameters(dtype)),
     "moving Q along the line does not change its distance: |d(Q + t w) - d(Q)| <= |w||e| + both "
     "bounds, e the a-priori rounding of Q + t w")
def _along_line(target, c):
    Q, B, w, t = c["Q"], c["B"], c["w"], c["t"]
    dt = B.dtype
    Q2, e = rounding_of_step(Q, t, w, dt)
    skip_if_flushed(target, {"Q": Q2})
    wf, Bf = _fr(w), _fr(B)
    b1 = _bound("line.point_distance", target, dt, Q=_fr(Q), B=Bf, w=wf)[0]
    b2 = _bound("line.point_distance", target, dt, Q=_fr(Q2), B=Bf, w=wf)[0]
    f = get("line.point_distance")
    d1 = call_in_domain(target, f, {"Q": Q, "B": B, "w": w})
    d2 = call_in_domain(target, f, {"Q": Q2, "B": B, "w": w})
    _finite(d1)
    return _check(_err(d2, [to_fraction(float(d1))]), [b1 + b2 + vnorm(wf) * mpnorm(e)],
                  f"d(Q) = {float(d1)!r}, d(Q + t w) = {float(d2)!r}")
