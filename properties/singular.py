"""How far a case lies from its spec ID's singular point (the rotation angle's 0 and pi, the gimbal
lock, q1 = +-q2, ...), for the accuracy profiles of `cgconform report`: the runner keeps, per
accuracy-law run, a small sample of (distance, error) points (LawResult.accuracy_profile).

Read only: the distances are computed in float64 from the case's inputs, never change a case, a
draw or a verdict, and a case whose distance cannot be computed is left out of the sample. They go
into the results JSON, so they are the same on every machine: IEEE operations and spec.crmath's
correctly rounded functions, never numpy's or libm's (tests/test_vectors.py's lint)."""
from __future__ import annotations

import math

import numpy as np

from numpy.linalg import LinAlgError

from cgconform.spec import crmath

CAP = 48  # points kept per law run: evenly spaced in distance, plus the worst case


def _unit(x):
    x = np.asarray(x, np.float64).reshape(-1)
    return x / crmath.norm(x)


def _to_pi(theta: float) -> float:
    """A rotation's angle reduced to [0, pi] (theta and 2 pi - theta are one rotation)."""
    t = abs(float(theta)) % (2 * math.pi)
    return min(t, 2 * math.pi - t)


def _end(theta: float) -> float:
    """The distance of an angle in [0, pi] to the nearer of 0 and pi."""
    return min(theta, math.pi - theta)


def _q_angle(q) -> float:
    q = _unit(q)
    return 2 * crmath.atan2(crmath.norm(q[1:]), abs(float(q[0])))


def _R_angle(R) -> float:
    R = np.asarray(R, np.float64).reshape(3, 3)
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return crmath.atan2(crmath.norm(v) / 2, (float(np.trace(R)) - 1) / 2)


def _between(a, b) -> float:
    a, b = _unit(a), _unit(b)
    return crmath.atan2(crmath.norm(np.cross(a, b)), crmath.dot(a, b))


def _q_matrix(q):
    w, x, y, z = _unit(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _lock(R, seq) -> float:
    """The spec's lock measure s of R for ``seq`` (spec.euler: |cos b| Tait-Bryan, |sin b| proper
    Euler), from row i of R, i the first axis of the intrinsic sequence."""
    R = np.asarray(R, np.float64).reshape(3, 3)
    axes = ["xyz".index(c) for c in (seq.lower() if seq.isupper() else seq[::-1])]
    i, j, k3 = axes
    k = 3 - i - j  # the axis not in {i, j}
    return float(crmath.hypot(R[i, i], R[i, j]) if k3 != i else crmath.hypot(R[i, j], R[i, k]))


def _middle(angles, seq) -> float:
    """The lock measure of the angles' middle one: |cos b| Tait-Bryan, |sin b| proper Euler."""
    b = float(np.asarray(angles, np.float64).reshape(-1)[1])
    return abs(crmath.cos(b)) if seq[0].lower() != seq[2].lower() else abs(crmath.sin(b))


def _inverse_condition(M) -> float:
    """1 / (|M|_F |M^-1|_F), the Frobenius condition number's inverse (0 for a singular M)."""
    M = np.asarray(M, np.float64)
    try:
        inverse = crmath.inv(M)
    except LinAlgError:
        return 0.0
    return float(1 / (crmath.norm(M.reshape(-1)) * crmath.norm(inverse.reshape(-1))))


ANGLE = "distance of the rotation angle to 0 or pi (rad)"
LOCK = "lock measure s = |cos b| (Tait-Bryan), |sin b| (proper Euler)"

# spec ID -> (what the distance is, case -> distance); IDs without a singular point have none
DISTANCES = {
    "quat.to_matrix": (ANGLE, lambda c: _end(_q_angle(c["q"]))),
    "quat.rotate": (ANGLE, lambda c: _end(_q_angle(c["q"]))),
    "quat.to_axis_angle": (ANGLE, lambda c: _end(_q_angle(c["q"]))),
    "rotvec.from_quat": (ANGLE, lambda c: _end(_q_angle(c["q"]))),
    "quat.from_matrix": (ANGLE, lambda c: _end(_R_angle(c["R"]))),
    "rotvec.from_matrix": (ANGLE, lambda c: _end(_R_angle(c["R"]))),
    "axis_angle.from_matrix": (ANGLE, lambda c: _end(_R_angle(c["R"]))),
    "rotvec.to_matrix": (ANGLE, lambda c: _end(_to_pi(crmath.norm(np.asarray(c["r"], np.float64))))),
    "rotvec.to_quat": (ANGLE, lambda c: _end(_to_pi(crmath.norm(np.asarray(c["r"], np.float64))))),
    "axis_angle.to_matrix": (ANGLE, lambda c: _end(_to_pi(c["angle"]))),
    "quat.from_axis_angle": (ANGLE, lambda c: _end(_to_pi(c["angle"]))),
    "euler.from_matrix": (LOCK, lambda c: _lock(c["R"], c["seq"])),
    "euler.from_quat": (LOCK, lambda c: _lock(_q_matrix(c["q"]), c["seq"])),
    "euler.to_matrix": (LOCK, lambda c: _middle(c["angles"], c["seq"])),
    "euler.to_quat": (LOCK, lambda c: _middle(c["angles"], c["seq"])),
    "quat.slerp": ("1 - |q1 . q2|", lambda c: max(0.0, 1 - abs(crmath.dot(_unit(c["q1"]), _unit(c["q2"]))))),
    "quat.bisect": ("1 + p . q", lambda c: max(0.0, 1 + crmath.dot(_unit(c["p"]), _unit(c["q"])))),
    "rotation.align": ("pi - angle(a, b)", lambda c: math.pi - _between(c["a"], c["b"])),
    "euclid.angle": ("distance of angle(P, Q) to 0 or pi (rad)", lambda c: _end(_between(c["P"], c["Q"]))),
    "axis_angle.interpolate": ("distance of angle(a1, a2) to 0 or pi (rad)",
                               lambda c: _end(_between(c["a1"], c["a2"]))),
    "view.look_at": ("distance of angle(up, target - eye) to 0 or pi (rad)",
                     lambda c: _end(_between(c["up"], np.asarray(c["target"], np.float64)
                                             - np.asarray(c["eye"], np.float64)))),
    "transform.invert": ("1 / kappa_F(M) = 1 / (|M|_F |M^-1|_F) (relative distance to a singular matrix)",
                         lambda c: _inverse_condition(c["M"])),
}


def _round(x):
    if x is None:
        return None
    x = float(x)
    return float(f"{x:.4g}") if math.isfinite(x) else ("inf" if x > 0 else "-inf") if x == x else "nan"


class Sampler:
    """The (distance, ratio, error in ulps, bound in ulps) of each case an accuracy law judges."""

    def __init__(self, formula_id: str, dtype: str):
        self.what, self.distance = DISTANCES[formula_id]
        self.dtype = np.dtype(dtype)
        self.points: list = []

    def add(self, case: dict, ratio) -> None:
        try:
            with np.errstate(all="ignore"):
                d = float(self.distance(case))
                ulps = bound_ulps = None
                err, bound, mag = (getattr(ratio, k, None) for k in ("error", "bound", "magnitude"))
                if mag is not None and mag > 0 and math.isfinite(mag):
                    ulp = float(np.spacing(self.dtype.type(mag)))
                    if ulp > 0 and math.isfinite(ulp):
                        ulps = None if err is None else err / ulp
                        bound_ulps = None if bound is None else bound / ulp
        except Exception:  # noqa: BLE001 - a distance the case does not define: no point
            return
        if math.isfinite(d):
            self.points.append((d, None if ratio is None else float(ratio), ulps, bound_ulps))

    def to_json(self) -> dict:
        """At most CAP points, sorted by distance: evenly spaced through the sorted cases, and the
        worst (the largest ratio; a failure without one, a raise, counts as the largest)."""
        pts = sorted(self.points, key=lambda p: p[0])
        keep = set(range(len(pts)))
        if len(pts) > CAP:
            worst = max(keep, key=lambda n: math.inf if pts[n][1] is None else pts[n][1])
            keep = {round(n * (len(pts) - 1) / (CAP - 2)) for n in range(CAP - 1)} | {worst}
        return {"distance": self.what, "cases": len(pts),
                "points": [[_round(x) for x in pts[n]] for n in sorted(keep)]}


def sampler(law, dtype: str):
    """A Sampler for an accuracy law of an ID with a singular point, else None."""
    fid = law.ids[0]
    return Sampler(fid, dtype) if law.name == f"{fid}:accuracy" and fid in DISTANCES else None
