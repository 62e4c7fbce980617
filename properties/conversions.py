"""Commuting diagrams of every rotation conversion (chapters 6, 7 and 8): going A -> B -> C equals
going A -> C, for the five representations (rotation matrix, unit quaternion, rotation vector,
axis-angle, and Euler / fixed angles in each of the 24 conventions).

The conversions form a graph (EDGES). From each representation A, every simple path of length up
to 3 that ends in some representation Z is compared with the reference path to Z (the direct
conversion where there is one, else through the matrix). The two results are compared as
rotations, never componentwise: Z's value may be a set (q or -q, the axis sign at pi, an Euler
triple in gimbal lock). Each is turned into its exact rotation matrix by the spec's oracle of
Z -> matrix, and the distance is the geodesic angle 2 asin(|Ma - Mb|_F / (2 sqrt 2)).

Bound: each conversion's answer, read as a rotation, lies within STEP u (radians) of the exact
conversion of the input it was given, and every conversion maps a rotation perturbed by delta to
one perturbed by delta (they are isometries of the rotation group, whatever the coordinates'
condition; near the gimbal lock the angles are ill-conditioned but the rotation they rebuild is
not). So the two paths end within (steps of both) * STEP * u of each other. The start value is
one float value shared by both paths, so its own rounding does not count."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import exact as X
from cgconform.spec import get

from .accuracy import call_in_domain, geodesic
from .law import Violation, dtype_of, law
from .quaternions import unit_quaternions

# STEP: each conversion's answer is a closed form of a few operations (a product of three axis
# rotations, Rodrigues with 2 sin^2, Shepperd's branch after one Newton step, atan2 forms); their
# own spec bounds, read as rotation angles, stay below 8 u, and 16 u leaves a factor 2 for
# reading componentwise errors as an angle (|dM|_F <= 3 max|dM_ij|, and the angle is
# |dM|_F / sqrt 2 to first order). The measured worst, on the thorough profile, is 0.28 of the
# path bounds. Angles out of a rotation are the exception: near the gimbal lock their rebuilt
# rotation is bounded by spec.euler.GEO_C u (the lock's snap included), so those steps count that.
STEP = 16


def step_bound(fid: str) -> int:
    """The rebuilt-rotation error one conversion may add, in units of u."""
    from cgconform.spec import euler

    return euler.GEO_C if fid in ("euler.from_matrix", "euler.from_quat") else STEP

REPS = ("matrix", "quat", "rotvec", "axis_angle", "euler")


def _aa_args(x):
    return {"axis": x[..., 1:], "angle": x[..., 0]}


# (from, to) -> (spec ID, value, seq -> the ID's keyword arguments)
EDGES = {
    ("quat", "matrix"): ("quat.to_matrix", lambda x, s: {"q": x}),
    ("matrix", "quat"): ("quat.from_matrix", lambda x, s: {"R": x}),
    ("rotvec", "matrix"): ("rotvec.to_matrix", lambda x, s: {"r": x}),
    ("matrix", "rotvec"): ("rotvec.from_matrix", lambda x, s: {"R": x}),
    ("rotvec", "quat"): ("rotvec.to_quat", lambda x, s: {"r": x}),
    ("quat", "rotvec"): ("rotvec.from_quat", lambda x, s: {"q": x}),
    ("axis_angle", "matrix"): ("axis_angle.to_matrix", lambda x, s: _aa_args(x)),
    ("matrix", "axis_angle"): ("axis_angle.from_matrix", lambda x, s: {"R": x}),
    ("axis_angle", "quat"): ("quat.from_axis_angle", lambda x, s: _aa_args(x)),
    ("quat", "axis_angle"): ("quat.to_axis_angle", lambda x, s: {"q": x}),
    ("euler", "matrix"): ("euler.to_matrix", lambda x, s: {"angles": x, "seq": s}),
    ("matrix", "euler"): ("euler.from_matrix", lambda x, s: {"R": x, "seq": s}),
    ("euler", "quat"): ("euler.to_quat", lambda x, s: {"angles": x, "seq": s}),
    ("quat", "euler"): ("euler.from_quat", lambda x, s: {"q": x, "seq": s}),
}


def _paths(start, max_len=3):
    """Every simple path from ``start`` of 1 to max_len conversions, as tuples of representations."""
    out, frontier = [], [(start,)]
    for _ in range(max_len):
        nxt = []
        for p in frontier:
            for (a, b) in EDGES:
                if a == p[-1] and b not in p:
                    nxt.append(p + (b,))
        out += nxt
        frontier = nxt
    return out


def _reference(start, end):
    return (start, end) if (start, end) in EDGES else (start, "matrix", end)


def diagrams(start):
    """(path, reference) pairs from ``start``: every path that is not the reference of its end."""
    return [(p, _reference(start, p[-1])) for p in _paths(start) if p != _reference(start, p[-1])]


def _ids(start):
    return tuple(sorted({EDGES[e][0] for p, r in diagrams(start) for path in (p, r) for e in zip(path, path[1:])}))


def _seqs():
    return get("euler.to_matrix").inputs[1].choices


# --- exact values: a quaternion's rotation in each representation, and back to a matrix ---------

def _exact_from_quat(rep, q, seq):
    if rep == "quat":
        return q
    fid = {"matrix": "quat.to_matrix", "rotvec": "rotvec.from_quat", "axis_angle": "quat.to_axis_angle",
           "euler": "euler.from_quat"}[rep]
    kw = {"q": q, "seq": seq} if rep == "euler" else {"q": q}
    return get(fid).oracle(**kw)


def _exact_matrix(rep, v, seq):
    """The exact rotation matrix (mpf) of a representation's value v (nested lists of Fractions)."""
    if rep == "matrix":
        return [[X.to_mp(x) for x in row] for row in v]
    if rep == "axis_angle":  # the axis as a direction: a computed axis is unit only to rounding
        n = X.vnorm(v[1:])
        if n == 0:
            return [[X.MP.mpf(int(i == j)) for j in range(3)] for i in range(3)]
        return get("axis_angle.to_matrix").oracle(axis=[X.to_mp(a) / n for a in v[1:]], angle=v[0])
    if rep == "quat":  # as a direction too: q and q / |q| are one rotation
        n = X.vnorm(v)
        return get("quat.to_matrix").oracle(q=[X.to_mp(a) / n for a in v])
    fid, kw = {"rotvec": ("rotvec.to_matrix", {"r": v}), "euler": ("euler.to_matrix", {"angles": v, "seq": seq})}[rep]
    return get(fid).oracle(**kw)


def _round(v, dtype):
    return np.asarray(np.vectorize(lambda x: X.round_to(x, dtype), otypes=[np.float64])(np.asarray(v, dtype=object)),
                      dtype=dtype)


def start_value(rep, q, seq, dtype):
    """The rotation of the float64 unit quaternion q in representation ``rep``, rounded once to dtype."""
    return _round(_exact_from_quat(rep, X.fractions_of(np.asarray(q, dtype=np.float64)), seq), dtype)


def _lock_angles(seq, dtype):
    """Euler angles at the gimbal lock of ``seq`` (the middle angle +-pi/2 rounded, or 0, or pi rounded)."""
    return [np.asarray([a, m, c], dtype=dtype) for m in _lock_middles(seq) for a, c in ((0.3, -1.2), (2.9, 0.0))]


def _lock_middles(seq):
    return [0.0, math.pi] if seq[0].lower() == seq[2].lower() else [math.pi / 2, -math.pi / 2]


def near_lock_angles(seq, dtype, k: int, j: int, a=0.3, c=-1.2):
    """Euler angles k u (the dtype's u) inside the lock's neighbourhood of ``seq``: the middle angle
    lock +- k u, where a conversion must decide whether to snap to the lock (k from 1 to 128
    straddles spec.euler's LOCK_TOL and ANGLE_BAND)."""
    u = X.unit_roundoff(dtype)
    m = _lock_middles(seq)[j % 2]
    sign = 1.0 if j < 2 else -1.0
    return np.asarray([a, m + sign * k * u, c], dtype=np.float64).astype(dtype)


def _near_lock_quat(seq, dtype, k, j):
    """A float64 unit quaternion of the rotation with near-lock angles (for starts other than Euler)."""
    ang = X.fractions_of(near_lock_angles(seq, dtype, k, j).astype(np.float64))
    return cr.unit([float(x) for x in get("euler.to_quat").oracle(angles=ang, seq=seq)])


def _run_path(target, path, x, seq):
    v = x
    for a, b in zip(path, path[1:]):
        fid, args = EDGES[(a, b)]
        v = np.asarray(call_in_domain(target, get(fid), args(v, seq)))
        if not np.all(np.isfinite(v)):
            raise Violation(f"{fid} gave {v.tolist()} on the path {' -> '.join(path)}", math.inf)
    return v


def _check(target, case):
    path, ref = tuple(case["path"].split(">")), tuple(case["reference"].split(">"))
    x, seq = case["x"], case.get("seq", "xyz")
    dtype = dtype_of(case)
    end = path[-1]
    a, b = _run_path(target, path, x, seq), _run_path(target, ref, x, seq)
    d = geodesic(_exact_matrix(end, X.fractions_of(a), seq), _exact_matrix(end, X.fractions_of(b), seq))
    budget = sum(step_bound(EDGES[e][0]) for p in (path, ref) for e in zip(p, p[1:]))
    bound = X.MP.mpf(budget) * X.MP.mpf(X.unit_roundoff(dtype))
    ratio = float(d / bound)
    if ratio > 1:
        raise Violation(f"{' -> '.join(path)} and {' -> '.join(ref)} differ by {float(d):.3g} rad as rotations "
                        f"({ratio:.3g} x the bound {budget} u, the sum of the steps'): {a.tolist()} vs {b.tolist()}",
                        ratio)
    return ratio


def _case(start, dtype, q, seq, i):
    path, ref = diagrams(start)[i]
    return {"x": start_value(start, q, seq, dtype), "seq": seq, "path": ">".join(path), "reference": ">".join(ref)}


def _strategy(start):
    def strat(dtype):
        n = len(diagrams(start))
        seqs, paths, ks = st.sampled_from(_seqs()), st.integers(0, n - 1), st.integers(1, 128)
        generic = st.builds(lambda q, s, i: _case(start, dtype, q, s, i), unit_quaternions(np.float64), seqs, paths)
        if start != "euler":
            near = st.builds(lambda s, k, j, i: _case(start, dtype, _near_lock_quat(s, dtype, k, j), s, i),
                             seqs, ks, st.integers(0, 3), paths)
            return st.one_of(generic, near)

        def angles_case(x, s, i):
            return {"x": x, "seq": s, "path": ">".join(diagrams(start)[i][0]),
                    "reference": ">".join(diagrams(start)[i][1])}

        locked = st.builds(lambda s, j, i: angles_case(_lock_angles(s, dtype)[j], s, i), seqs, st.integers(0, 3), paths)
        near = st.builds(lambda s, k, j, i: angles_case(near_lock_angles(s, dtype, k, j), s, i),
                         seqs, ks, st.integers(0, 3), paths)
        return st.one_of(generic, locked, near)
    return strat


_FIXED_QUATS = [[1.0, 0, 0, 0], [0.0, 1.0, 0, 0], [0.0, 0.6, 0.0, 0.8], [cr.cos(0.5e-7), 0, cr.sin(0.5e-7), 0],
                [1e-9, 0.48, 0.6, 0.64], [0.3, -0.5, 0.7, -0.4]]


def _fixed(start):
    """Every diagram from ``start`` once, on rotations cycling through the identity, half-turns,
    a tiny turn, a turn within 2e-9 of pi and a generic one; Euler paths cycle through all 24
    conventions, and every convention is also met at its gimbal lock."""
    def fixed(dtype):
        seqs, out = _seqs(), []
        for i, (path, ref) in enumerate(diagrams(start)):
            q = np.asarray(_FIXED_QUATS[i % len(_FIXED_QUATS)], dtype=np.float64)
            out.append(_case(start, dtype, cr.unit(q), seqs[i % len(seqs)], i))
        if start == "euler":
            n = len(diagrams(start))
            for j, s in enumerate(seqs):
                path, ref = diagrams(start)[j % n]
                out.append({"x": _lock_angles(s, dtype)[j % 4], "seq": s, "path": ">".join(path),
                            "reference": ">".join(ref)})
        return out
    return fixed


# the ID each law is filed under: the conversion out of its start representation
PRIMARY = {"matrix": "quat.from_matrix", "quat": "quat.to_matrix", "rotvec": "rotvec.to_matrix",
           "axis_angle": "axis_angle.to_matrix", "euler": "euler.to_matrix"}

for _start in REPS:
    law(f"{PRIMARY[_start]}:commutes_from_{_start}",
        (PRIMARY[_start],) + tuple(i for i in _ids(_start) if i != PRIMARY[_start]),
        _strategy(_start),
        f"every path of conversions from the {_start} (up to 3 steps, through any representation and all 24 "
        "Euler conventions) gives the rotation the direct conversion gives (compared as rotations)",
        fixed=_fixed(_start))(_check)
