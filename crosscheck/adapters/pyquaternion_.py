"""pyquaternion (Kieran Wynn) as a cgconform target.

One Quaternion object at a time (a pure-python class over a float64 numpy 4-vector), so every op
is looped with ``per_item``. Its order is scalar first [w, x, y, z], Hamilton products, active
rotations of column vectors, radians: the spec's own conventions, so the edge only unpacks arrays
into objects and back."""
from __future__ import annotations

import numpy as np

from cgconform.crosscheck.adapters import Adapter, lookup, only_sequences, per_item, theta_axis


class PyQuaternion(Adapter):
    name = "pyquaternion"
    library = "pyquaternion"
    distribution = "pyquaternion"
    docs = "https://kieranwynn.github.io/pyquaternion/"
    dtypes = ("float64",)  # Quaternion stores np.float64 whatever it is given
    conventions = {
        "quaternion": "Hamilton, scalar first Quaternion(w, x, y, z)",
        "rotations": "active: rotate(v) = q v q*; rotation_matrix multiplies column vectors",
        "units": "radians (degrees= keyword exists, not used)",
        "euler": "only yaw_pitch_roll (documented as z-y'-x'' intrinsic, R = R_x(roll) R_y(pitch) R_z(yaw))",
        "axis-angle": ".angle wrapped to (-pi, pi] (sign carries direction), .axis [0,0,0] at angle 0 "
                      "unless get_axis(undefined=...)",
        "slerp": "minor arc: q0 is negated when q0 . q1 < 0; endpoints normalised, amount clipped to [0, 1]",
        "bad input": "rotation_matrix/rotate/axis/angle/yaw_pitch_roll normalise q silently; "
                     "Quaternion(matrix=R) raises ValueError unless np.allclose(R R^T, I, rtol=1e-5, atol=1e-8) "
                     "and det within the same tolerance; zero axis -> ZeroDivisionError; "
                     "Quaternion(axis=..) renormalises an axis off unit by > 1e-12 in |a|^2",
        "dtype": "float64 only",
    }
    # the policy laws: rotation_matrix, rotate, axis / angle, yaw_pitch_roll and slerp "implicitly normalise"
    # a non-unit quaternion (docs and docstrings, the URLs below); Quaternion(matrix=R) raises: no projection
    bad_input_policy = {"quaternion": "normalises"}
    # the docs (and docstrings) say these normalise a non-unit quaternion "implicitly"
    _NORM = "https://kieranwynn.github.io/pyquaternion/#rotation_matrix"
    documented = {
        "quat.to_matrix:rejects": _NORM,
        "quat.rotate:rejects": "https://kieranwynn.github.io/pyquaternion/#rotate",
        "quat.to_axis_angle:rejects": "https://kieranwynn.github.io/pyquaternion/#axis",
        "euler.from_quat:rejects": "https://kieranwynn.github.io/pyquaternion/#yaw_pitch_roll",
        "quat.slerp:rejects_q1": "https://kieranwynn.github.io/pyquaternion/#slerp",
        "quat.slerp:rejects_q2": "https://kieranwynn.github.io/pyquaternion/#slerp",
        # Quaternion(matrix=R, rtol=1e-05, atol=1e-08): orthogonality checked with np.allclose
        "quat.from_matrix:rejects": "https://kieranwynn.github.io/pyquaternion/#object-initialisation",
    }

    def ops(self):
        Q = self.module.Quaternion
        slerp = lookup(Q, "slerp", required=True)

        def mk(q):
            # Quaternion(array=...) keeps the given components (no normalisation at construction)
            return Q(array=np.asarray(q, dtype=np.float64))

        def to_axis_angle(q):
            obj = mk(q)
            # the library's own choice for the undefined axis at angle 0: the spec's e_x
            axis = obj.get_axis(undefined=np.array([1.0, 0.0, 0.0]))
            return theta_axis(obj.angle, axis)

        def from_axis_angle(axis, angle):
            return Q(axis=np.asarray(axis, dtype=np.float64), angle=float(angle)).q

        # yaw_pitch_roll gives (yaw, pitch, roll); the code computes R = R_x(roll) R_y(pitch) R_z(yaw)
        # (its docstring's formula): intrinsic 'XYZ' (roll, pitch, yaw), the same as extrinsic 'zyx'
        # (yaw, pitch, roll). The value: indices into (yaw, pitch, roll) in seq's angle order
        ypr_order = only_sequences({"XYZ": [2, 1, 0], "zyx": [0, 1, 2]}, "pyquaternion (yaw_pitch_roll only)")

        def euler_from_quat_batched(q, seq):
            order = ypr_order(seq)  # Unsupported before any work
            return per_item(lambda q: np.asarray(mk(q).yaw_pitch_roll)[order], {"q": (4,)}, (3,))(q=q)

        return {
            "quat.mul": per_item(lambda p, q: (mk(p) * mk(q)).q, {"p": (4,), "q": (4,)}, (4,)),
            "quat.conjugate": per_item(lambda q: mk(q).conjugate.q, {"q": (4,)}, (4,)),
            "quat.inverse": per_item(lambda q: mk(q).inverse.q, {"q": (4,)}, (4,)),
            "quat.norm": per_item(lambda q: mk(q).norm, {"q": (4,)}, ()),
            "quat.to_matrix": per_item(lambda q: mk(q).rotation_matrix, {"q": (4,)}, (3, 3)),
            "quat.from_matrix": per_item(lambda R: Q(matrix=np.asarray(R, dtype=np.float64)).q,
                                         {"R": (3, 3)}, (4,)),
            "quat.rotate": per_item(lambda q, v: mk(q).rotate(np.asarray(v, dtype=np.float64)),
                                    {"q": (4,), "v": (3,)}, (3,)),
            "quat.from_axis_angle": per_item(from_axis_angle, {"axis": (3,), "angle": ()}, (4,)),
            "quat.to_axis_angle": per_item(to_axis_angle, {"q": (4,)}, (4,)),
            "quat.slerp": per_item(lambda q1, q2, u: slerp(mk(q1), mk(q2), amount=float(u)).q,
                                   {"q1": (4,), "q2": (4,), "u": ()}, (4,)),
            "euler.from_quat": euler_from_quat_batched,
        }
