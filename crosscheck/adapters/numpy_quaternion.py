"""numpy-quaternion (Mike Boyle; import name ``quaternion``) as a cgconform target.

A numpy dtype ``np.quaternion`` (components w, x, y, z: scalar first, Hamilton products) with
vectorised ufuncs, so the ops are vectorised: the edge converts float arrays (..., 4) to
quaternion arrays (...) with as_quat_array and back with as_float_array. Its Euler angles are its
own single convention, R = exp(alpha z/2) exp(beta y/2) exp(gamma z/2): intrinsic 'ZYZ' (alpha,
beta, gamma), which is extrinsic 'zyz' with the angles reversed; the other 22 sequences are
Unsupported."""
from __future__ import annotations

import numpy as np

from cgconform.crosscheck.adapters import Adapter, lookup, only_sequences, per_item


class NumpyQuaternion(Adapter):
    name = "numpy-quaternion"
    library = "quaternion"
    distribution = "numpy-quaternion"
    docs = "https://quaternion.readthedocs.io/en/latest/"
    dtypes = ("float64",)  # the quaternion dtype is four float64s
    conventions = {
        "quaternion": "Hamilton, scalar first (w, x, y, z); np.quaternion dtype",
        "rotations": "active: as_rotation_matrix(q) @ v == q v q*; column vectors",
        "units": "radians",
        "euler": "only z-y-z: R = exp(alpha z/2) exp(beta y/2) exp(gamma z/2) = intrinsic 'ZYZ' "
                 "(alpha, beta, gamma) = extrinsic 'zyz' (gamma, beta, alpha)",
        "rotation vector": "as_rotation_vector(q) = 2 log(q / |q|) vector part; from_rotation_vector = exp(r/2)",
        "norm": "q.norm() / np.norm is the SQUARED (Cayley) norm; np.abs(q) is |q| (used)",
        "inverse": "np.reciprocal(q) = conj(q) / |q|^2",
        "slerp": "np.slerp_vectorized (= slerp_evaluate) (q1, q2, tau): the C routine takes the shorter arc "
                 "(measured: q1 . q2 < 0 "
                 "interpolates towards -q2); tau is not restricted to [0, 1] (extrapolates)",
        "bad input": "as_rotation_matrix, as_rotation_vector, as_euler_angles accept non-unit q and "
                     "normalise (documented); from_rotation_matrix uses Bar-Itzhack's eigenvector method "
                     "(scipy.linalg.eigh), documented to take the 'closest' orthogonal matrix for a "
                     "non-orthogonal one; zero quaternion -> ZeroDivisionError in as_rotation_matrix",
        "dtype": "float64 only",
    }
    _API = "https://quaternion.readthedocs.io/en/latest/Package%20API%3A/quaternion/"
    # the policy laws, as documented (the URLs below): "The quaternion(s) need not be normalized" (as the
    # documented failures: to_matrix, rotate, rotation vector, Euler angles); from_rotation_matrix: "If rot is
    # not orthogonal the 'closest' orthogonal matrix is used" (Bar-Itzhack's eigenvector: the polar factor)
    bad_input_policy = {**{fid: "normalises" for fid in ("quat.to_matrix", "quat.rotate", "rotvec.from_quat",
                                                         "euler.from_quat")},
                        **{fid: "projects" for fid in ("quat.from_matrix", "rotvec.from_matrix", "euler.from_matrix")}}
    documented = {
        # "The quaternion(s) need not be normalized" (as_rotation_matrix, as_euler_angles, ...)
        "quat.to_matrix:rejects": _API + "#as_rotation_matrix",
        "quat.rotate:rejects": _API + "#rotate_vectors",
        "rotvec.from_quat:rejects": _API + "#as_rotation_vector",
        "euler.from_quat:rejects": _API + "#as_euler_angles",
        # "If rot is not orthogonal the 'closest' orthogonal matrix is used" (Bar-Itzhack)
        "quat.from_matrix:rejects": _API + "#from_rotation_matrix",
        "rotvec.from_matrix:rejects": _API + "#from_rotation_matrix",
        "euler.from_matrix:rejects": _API + "#from_rotation_matrix",
    }

    def ops(self):
        qm = self.module
        as_q = lookup(qm, "as_quat_array", "from_float_array", required=True)
        as_f = lookup(qm, "as_float_array", required=True)
        to_matrix = lookup(qm, "as_rotation_matrix", required=True)
        from_matrix = lookup(qm, "from_rotation_matrix", required=True)
        to_rotvec = lookup(qm, "as_rotation_vector", required=True)
        from_rotvec = lookup(qm, "from_rotation_vector", required=True)
        rotate_vectors = lookup(qm, "rotate_vectors", required=True)
        to_euler = lookup(qm, "as_euler_angles", required=True)
        from_euler = lookup(qm, "from_euler_angles", required=True)
        # the ufunc the package registers on numpy (what quaternion.slerp calls); slerp_evaluate,
        # the same C routine, takes one pair at a time
        slerp_ufunc = lookup(np, "slerp_vectorized")
        slerp_evaluate = lookup(qm, "slerp_evaluate", required=True)

        def Q(q):
            # copy: as_quat_array views the buffer; float64 is the dtype's component type
            return as_q(np.array(q, dtype=np.float64, copy=True))

        def F(q):
            return np.asarray(as_f(q))

        # intrinsic 'ZYZ' is the library's order; extrinsic 'zyz' the same rotation, angles reversed
        euler_order = only_sequences({"ZYZ": slice(None), "zyz": slice(None, None, -1)},
                                     "numpy-quaternion (z-y-z only)")

        def euler_to_quat(angles, seq):
            o = euler_order(seq)
            return F(from_euler(np.asarray(angles, dtype=np.float64)[..., o]))

        def euler_to_matrix(angles, seq):
            o = euler_order(seq)
            return to_matrix(from_euler(np.asarray(angles, dtype=np.float64)[..., o]))

        def euler_from_quat(q, seq):
            o = euler_order(seq)
            return np.asarray(to_euler(Q(q)))[..., o]

        def euler_from_matrix(R, seq):
            o = euler_order(seq)
            return np.asarray(to_euler(from_matrix(np.asarray(R, dtype=np.float64))))[..., o]

        def rotate(q, v):
            # rotate_vectors rotates every vector by every quaternion (an outer product of the
            # batches), so pairs go one at a time
            return np.asarray(rotate_vectors(Q(q), np.asarray(v, dtype=np.float64)))

        def slerp(q1, q2, u):
            if slerp_ufunc is None:
                return per_item(lambda q1, q2, u: F(slerp_evaluate(Q(q1), Q(q2), float(u))),
                                {"q1": (4,), "q2": (4,), "u": ()}, (4,))(q1=q1, q2=q2, u=u)
            return F(slerp_ufunc(Q(q1), Q(q2), np.asarray(u, dtype=np.float64)))

        return {
            "quat.mul": lambda p, q: F(Q(p) * Q(q)),
            "quat.conjugate": lambda q: F(np.conjugate(Q(q))),
            "quat.inverse": lambda q: F(np.reciprocal(Q(q))),
            "quat.norm": lambda q: np.asarray(np.abs(Q(q)), dtype=np.float64),
            "quat.to_matrix": lambda q: np.asarray(to_matrix(Q(q))),
            "quat.from_matrix": lambda R: F(from_matrix(np.asarray(R, dtype=np.float64))),
            "quat.rotate": per_item(rotate, {"q": (4,), "v": (3,)}, (3,)),
            "quat.slerp": slerp,
            "rotvec.from_quat": lambda q: np.asarray(to_rotvec(Q(q))),
            "rotvec.to_quat": lambda r: F(from_rotvec(np.asarray(r, dtype=np.float64))),
            # thin compositions through the library's quaternion
            "rotvec.to_matrix": lambda r: np.asarray(to_matrix(from_rotvec(np.asarray(r, dtype=np.float64)))),
            "rotvec.from_matrix": lambda R: np.asarray(to_rotvec(from_matrix(np.asarray(R, dtype=np.float64)))),
            "euler.to_quat": euler_to_quat,
            "euler.to_matrix": euler_to_matrix,
            "euler.from_quat": euler_from_quat,
            "euler.from_matrix": euler_from_matrix,
        }
