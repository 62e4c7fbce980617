"""spatialmath-python (Peter Corke) as a cgconform target, through ``spatialmath.base``.

The base functions are the library's numerics (the SO3 / UnitQuaternion classes wrap them and add
checks); they take one rotation at a time, so every op is looped with ``per_item``. Quaternions
are scalar first [s, x, y, z] (order='sxyz', the default), Hamilton products, active rotations of
column vectors, radians (unit='rad'). Euler angles: eul2r / tr2eul are z-y-z, R = R_z(phi) R_y(theta)
R_z(psi): intrinsic 'ZYZ' (phi, theta, psi) = extrinsic 'zyz' reversed. rpy2r / tr2rpy take the
angles as (roll, pitch, yaw) with order 'zyx': R = R_z(yaw) R_y(pitch) R_x(roll) = extrinsic 'xyz';
order 'xyz': R = R_x(yaw) R_y(pitch) R_z(roll) = extrinsic 'zyx'; order 'yxz': R = R_y(yaw) R_x(pitch)
R_z(roll) = extrinsic 'zxy'; each also serves the intrinsic sequence of reversed letters with the
angles reversed. The other 16 sequences are Unsupported."""
from __future__ import annotations

import numpy as np

from cgconform.crosscheck.adapters import Adapter, lookup, only_sequences, per_item, theta_axis

# spec sequence -> (library family, rpy order or None, reverse the angles?)
_EULER = {
    "ZYZ": ("eul", None, False), "zyz": ("eul", None, True),
    "xyz": ("rpy", "zyx", False), "ZYX": ("rpy", "zyx", True),
    "zyx": ("rpy", "xyz", False), "XYZ": ("rpy", "xyz", True),
    "zxy": ("rpy", "yxz", False), "YXZ": ("rpy", "yxz", True),
}


class Spatialmath(Adapter):
    name = "spatialmath"
    library = "spatialmath"
    distribution = "spatialmath-python"
    docs = "https://bdaiinstitute.github.io/spatialmath-python/"
    dtypes = ("float64",)  # smb.getvector casts every input to float64
    conventions = {
        "quaternion": "Hamilton, scalar first [s, x, y, z] (order='sxyz')",
        "rotations": "active, column vectors: q2r(q) @ v = qvmul(q, v)",
        "units": "radians (unit='rad')",
        "euler": "eul2r/tr2eul: ZYZ (phi, theta, psi); rpy2r/tr2rpy (roll, pitch, yaw): order 'zyx' = "
                 "extrinsic xyz, 'xyz' = extrinsic zyx, 'yxz' = extrinsic zxy (+ the reversed intrinsic ones)",
        "axis-angle": "angvec2r(theta, v) normalises v (unitvec); tr2angvec(R) -> (theta, v), v = 0 at theta 0",
        "rotation vector": "trexp(r) (Rodrigues), trlog(R, twist=True)",
        "slerp": "qslerp(q0, q1, s, shortest=True) (shortest=False is the default; the spec's is shortest)",
        "bad input": "q2r/qvmul do not normalise (formulas for unit q); r2q, tr2eul, tr2rpy, tr2angvec: "
                     "check=False by default (only the 3x3 shape is checked); trlog: check=True, isR within "
                     "tol=20 eps (|R R^T - I| and det); qslerp raises ValueError for s outside [0, 1]; "
                     "unitvec raises ValueError for a (near) zero vector",
        "dtype": "float64 only",
    }
    _Q = "https://bdaiinstitute.github.io/spatialmath-python/func_quat.html"
    _3D = "https://bdaiinstitute.github.io/spatialmath-python/func_3d.html"
    documented = {
        # "There is no check that the passed value is a unit-quaternion" (q2r, qvmul, qslerp)
        "quat.to_matrix:rejects": _Q + "#spatialmath.base.quaternions.q2r",
        "quat.rotate:rejects": _Q + "#spatialmath.base.quaternions.qvmul",
        "quat.slerp:rejects_q1": _Q + "#spatialmath.base.quaternions.qslerp",
        "quat.slerp:rejects_q2": _Q + "#spatialmath.base.quaternions.qslerp",
        # r2q: "There is no check that the passed matrix is a valid rotation matrix"
        "quat.from_matrix:rejects": _Q + "#spatialmath.base.quaternions.r2q",
        # tr2eul / tr2rpy / tr2angvec: check=False by default (validity checked only on request)
        "euler.from_matrix:rejects": _3D + "#spatialmath.base.transforms3d.tr2eul",
        "axis_angle.from_matrix:rejects": _3D + "#spatialmath.base.transforms3d.tr2angvec",
        # angvec2r: V "need not be a unit vector" (normalised)
        "axis_angle.to_matrix:rejects": _3D + "#spatialmath.base.transforms3d.angvec2r",
        # angvec2r: "If theta is zero (within tol) then return the identity matrix": for |theta|
        # below tol = 20 eps (4.4e-15) it returns I, where R_x(theta) is not (the failing case is
        # theta = 3.55e-15, off by theta itself)
        "axis_angle.to_matrix:matches_axis_rotations": _3D + "#spatialmath.base.transforms3d.angvec2r",
        # tr2eul: at theta = 0 "phi = 0" and psi carries the sum; tr2rpy: roll = 0 at the singularity
        "euler.from_matrix:lock_convention": _3D + "#spatialmath.base.transforms3d.tr2eul",
    }

    def ops(self):
        b = lookup(self.module, "base", required=True)
        f = {n: lookup(b, n, required=True) for n in
             ("rotx", "roty", "rotz", "q2r", "r2q", "qqmul", "qconj", "qnorm", "qvmul", "qslerp",
              "angvec2r", "tr2angvec", "trexp", "trlog", "eul2r", "tr2eul", "rpy2r", "tr2rpy")}

        def arr(x):
            return np.array(x, dtype=np.float64)

        euler_map = only_sequences(_EULER, "spatialmath (eul2r / rpy2r families)")

        def euler_to_matrix(angles, seq):
            fam, order, rev = euler_map(seq)
            a = arr(angles)[::-1] if rev else arr(angles)
            return f["eul2r"](a) if fam == "eul" else f["rpy2r"](a, order=order)

        def euler_from_matrix(R, seq):
            fam, order, rev = euler_map(seq)
            a = f["tr2eul"](arr(R)) if fam == "eul" else f["tr2rpy"](arr(R), order=order)
            return np.asarray(a)[::-1] if rev else np.asarray(a)

        def batch_seq(fn, cores, out):
            def op(seq, **kw):
                euler_map(seq)  # Unsupported before any work
                return per_item(lambda **k: fn(seq=seq, **k), cores, out)(**kw)
            return op

        def to_axis_angle(R):
            theta, v = f["tr2angvec"](arr(R))
            return theta_axis(theta, np.asarray(v, dtype=np.float64))

        def rot(g):
            return per_item(lambda angle: g(float(angle)), {"angle": ()}, (3, 3))

        return {
            "rotation.x": rot(f["rotx"]),
            "rotation.y": rot(f["roty"]),
            "rotation.z": rot(f["rotz"]),
            "quat.to_matrix": per_item(lambda q: f["q2r"](arr(q)), {"q": (4,)}, (3, 3)),
            "quat.from_matrix": per_item(lambda R: f["r2q"](arr(R)), {"R": (3, 3)}, (4,)),
            "quat.mul": per_item(lambda p, q: f["qqmul"](arr(p), arr(q)), {"p": (4,), "q": (4,)}, (4,)),
            "quat.conjugate": per_item(lambda q: f["qconj"](arr(q)), {"q": (4,)}, (4,)),
            "quat.norm": per_item(lambda q: f["qnorm"](arr(q)), {"q": (4,)}, ()),
            "quat.rotate": per_item(lambda q, v: f["qvmul"](arr(q), arr(v)), {"q": (4,), "v": (3,)}, (3,)),
            "quat.slerp": per_item(lambda q1, q2, u: f["qslerp"](arr(q1), arr(q2), float(u), shortest=True),
                                   {"q1": (4,), "q2": (4,), "u": ()}, (4,)),
            "axis_angle.to_matrix": per_item(lambda axis, angle: f["angvec2r"](float(angle), arr(axis)),
                                             {"axis": (3,), "angle": ()}, (3, 3)),
            "axis_angle.from_matrix": per_item(to_axis_angle, {"R": (3, 3)}, (4,)),
            "rotvec.to_matrix": per_item(lambda r: f["trexp"](arr(r)), {"r": (3,)}, (3, 3)),
            "rotvec.from_matrix": per_item(lambda R: f["trlog"](arr(R), twist=True), {"R": (3, 3)}, (3,)),
            "euler.to_matrix": batch_seq(euler_to_matrix, {"angles": (3,)}, (3, 3)),
            "euler.from_matrix": batch_seq(euler_from_matrix, {"R": (3, 3)}, (3,)),
        }
