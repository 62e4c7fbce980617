"""PyPose (pypose, Lie groups on torch) as a cgconform target.

pypose's rotations are LieTensors: ``pp.SO3`` holds a quaternion stored scalar last [x, y, z, w]
(Hamilton; reordered to the spec's [w, x, y, z] at the edge, nowhere else), ``pp.so3`` a rotation
vector theta * axis (the Lie algebra). ``SO3.matrix()`` is the active matrix on column vectors,
``SO3.Act(p)`` = R p = q [0, p] q*, ``SO3 @ SO3`` the Hamilton product p q (q applied first),
``SO3.Inv()`` = [-v, w] (the conjugate, for any q), ``so3.Exp()`` / ``SO3.Log()`` the exponential
and logarithm, ``pp.mat2SO3`` a matrix's quaternion. Euler angles are roll, pitch, yaw only,
R = Rz(yaw) Ry(pitch) Rx(roll) (``pp.euler2SO3``, ``SO3.euler()``): scipy's extrinsic 'xyz' with
the angles in their order; every other sequence is Unsupported. pypose converts Euler angles and
matrices only through SO3 ("we only provide converting functions between Lie Groups and other data
structures", LieTensor's docs), so euler.to_matrix is ``euler2SO3(a).matrix()`` and the matrix
readers are ``mat2SO3(R).Log()`` / ``.euler()``: the API a pypose user has.

Gradients: LieTensor's operations are custom autograd Functions that backpropagate in the tangent
space (Teed and Deng's tangent space backpropagation): the gradient they give an SO3 input is a
3-vector of left perturbations padded with 0 for w, not d/dq. The vjp is torch's backward of the
ops as a user calls them (TensorAdapter), so the gradient laws judge exactly that."""
from __future__ import annotations

from . import TensorAdapter, keywords, lookup, only_sequences, unit_only, wxyz_to_xyzw, xyzw_to_wxyz

DOCS = "https://pypose.org/docs/main/"
_GEN = DOCS + "generated/pypose."
SO3_DOC = _GEN + "SO3"  # "Normalization is not required at initialization as it is done internally"
MAT_DOC = _GEN + "mat2SO3"  # check=True, rtol=1e-5, atol=1e-5
EULER_DOC = _GEN + "euler"  # roll, pitch, yaw; "only returns one of them"; eps=2e-4 at gimbal lock
EULER2_DOC = _GEN + "euler2SO3"
INV_DOC = _GEN + "Inv"  # SO3: "y_i = conj(x_i) = [-nu_i, w_i]"


def _options(fn, **wanted):
    """The keyword options ``fn``'s signature has, from ``wanted`` (passed explicitly, so a changed
    default in another version does not change the function judged); {} without a signature."""
    params = keywords(fn)
    return {k: v for k, v in wanted.items() if k in params}


class PyPose(TensorAdapter):
    name = "pypose"
    library = "pypose"
    distribution = "pypose"
    backend = "torch"
    docs = DOCS
    conventions = {
        "quaternion": "Hamilton; SO3 LieTensor data [x, y, z, w] (scalar last), reordered to "
                      "[w, x, y, z] at the edge",
        "rotation": "active, column vectors: SO3.matrix() = R, SO3.Act(p) = R p = q [0, p] q* "
                    "(p + 2w (u x p) + 2u x (u x p)); SO3 @ SO3 = Hamilton product p q (apply q, then p)",
        "rotation vector": "so3 LieTensor = theta * axis, radians; so3.Exp() -> SO3 (Taylor series "
                           "for theta <= eps of the dtype); SO3.Log() = 2 atan(|v| / w) v / |v| "
                           "(theta in [0, pi]: a w < 0 quaternion read as -q; pi v / |v| at "
                           "|w| <= eps; 2 v / w (Taylor) at |v| <= eps)",
        "from matrix": "mat2SO3(R, check=True, rtol=1e-5, atol=1e-5), the defaults, passed "
                       "explicitly: ValueError unless R R^T = I and det R = 1 within atol + rtol "
                       "(torch.allclose over the whole batch: one bad matrix fails all, NaN fails); "
                       "the branch by R_22 < atol and the signs of R_00 -+ R_11 (each radicand >= "
                       "1 - atol); the sign of q is the branch's, not canonical",
        "euler": "roll, pitch, yaw (radians): euler2SO3 = q_z(yaw) q_y(pitch) q_x(roll), "
                 "R = Rz(yaw) Ry(pitch) Rx(roll): extrinsic 'xyz' with the angles in order (the "
                 "same rotation as intrinsic 'ZYX' with them reversed: not mapped); no other "
                 "sequence. SO3.euler(eps=2e-4, the default kept): pitch = asin(clamp(2(wy - zx) "
                 "/ |q|^2)); gimbal lock declared where |2(wy - zx) / |q|^2| >= 1 - eps: roll = 0, "
                 "yaw = -2 sign atan2(x, w) (in [-2 pi, 2 pi], not reduced)",
        "inverse": "SO3.Inv() = [-v, w]: the conjugate for every q (quat.conjugate); quat.inverse "
                   "for unit q only (others Unsupported: the conjugate is not q^-1 there)",
        "units": "radians",
        "bad input": "no checks of quaternions and no normalisation, though the SO3 docs say "
                     "normalisation 'is done internally by the library right before further "
                     "computation': matrix() and Act() apply the formula to q as given (not a "
                     "rotation for |q| != 1); Log() and euler() read only q's direction; Inv() is "
                     "the conjugate; mat2SO3 checks as above (tolerance 1e-5, not 32u); no "
                     "finiteness checks",
        "gradients": "LieTensor ops (so3_Exp, SO3_Log, SO3_Act, SO3_Mul, SO3_Inv) are custom "
                     "autograd Functions with tangent-space backward passes: an SO3 input's "
                     "gradient is [left-perturbation 3-vector, 0], an SO3 output's gradient is "
                     "read as a tangent vector (its w slot dropped); euler2SO3, euler() and "
                     "mat2SO3 are plain torch ops",
        "dtype": "float32 and float64, computed in the input's dtype",
    }
    # the policy laws judge what the docs say (SO3_DOC): a non-unit quaternion is normalised
    # "internally by the library right before further computation"
    bad_input_policy = {"quaternion": "normalises"}
    # failures that are pypose's documented behaviour (still reported)
    documented = {
        # SO3 takes any quaternion: "Normalization is not required at initialization"
        "quat.to_matrix:rejects": SO3_DOC,
        "quat.rotate:rejects": SO3_DOC,
        "rotvec.from_quat:rejects": SO3_DOC,
        "euler.from_quat:rejects": SO3_DOC,
        # mat2SO3 accepts a matrix within its documented rtol = atol = 1e-5 of a rotation
        "quat.from_matrix:rejects": MAT_DOC,
        "rotvec.from_matrix:rejects": MAT_DOC,
        "euler.from_matrix:rejects": MAT_DOC,
        # check=True: "illegal input will raise a ValueError" (a NaN matrix fails the allclose test)
        "quat.from_matrix:nan": MAT_DOC,
        "rotvec.from_matrix:nan": MAT_DOC,
        "euler.from_matrix:nan": MAT_DOC,
        # SO3's Inv is documented as the conjugate [-v, w]: q^-1 only for |q| = 1 exactly
        "quat.inverse:accuracy": INV_DOC,
        "quat.inverse:inverse": INV_DOC,
        # at gimbal lock "there is always more than one solution ... this function only returns one
        # of them": roll 0, yaw carries the turn (the spec zeroes the third angle)
        "euler.from_quat:lock_convention": EULER_DOC,
        "euler.from_matrix:lock_convention": EULER_DOC,
    }

    def tensor_ops(self):
        pp = self.module
        SO3 = lookup(pp, "SO3", required=True)
        so3 = lookup(pp, "so3", required=True)
        mat2SO3 = lookup(pp, "mat2SO3", "lietensor.mat2SO3")
        euler2SO3 = lookup(pp, "euler2SO3", "lietensor.euler2SO3")

        def rot(q):  # the spec's [w, x, y, z] -> an SO3 LieTensor (data [x, y, z, w])
            return SO3(wxyz_to_xyzw(q))

        def quat(X):  # an SO3 LieTensor -> the spec's [w, x, y, z], as a plain tensor
            return xyzw_to_wxyz(X.tensor())

        ops = {
            "quat.to_matrix": lambda q: rot(q).matrix(),
            "quat.rotate": lambda q, v: rot(q).Act(v),
            "quat.mul": lambda p, q: quat(rot(p) @ rot(q)),
            "quat.conjugate": lambda q: quat(rot(q).Inv()),
            # Inv() is the conjugate, the inverse of a unit quaternion only
            "quat.inverse": unit_only(lambda q: quat(rot(q).Inv()), "q"),
            "rotvec.to_quat": lambda r: quat(so3(r).Exp()),
            "rotvec.to_matrix": lambda r: so3(r).matrix(),
            "rotvec.from_quat": lambda q: rot(q).Log().tensor(),
        }

        if mat2SO3 is not None:
            # the documented defaults, passed explicitly (atol also picks mat2SO3's branch)
            opts = _options(mat2SO3, check=True, rtol=1e-5, atol=1e-5)

            def from_matrix(R):
                return mat2SO3(R, **opts)

            ops["quat.from_matrix"] = lambda R: quat(from_matrix(R))
            ops["rotvec.from_matrix"] = lambda R: from_matrix(R).Log().tensor()

        # the spec's (a, b, c) in seq's order are pypose's (roll, pitch, yaw) for 'xyz' only
        rpy = only_sequences({"xyz": (0, 1, 2)}, "pypose (roll, pitch, yaw: extrinsic 'xyz' only)")
        if euler2SO3 is not None:
            def euler_to_quat(angles, seq):
                rpy(seq)  # Unsupported before any work
                return quat(euler2SO3(angles))

            def euler_to_matrix(angles, seq):
                rpy(seq)
                return euler2SO3(angles).matrix()

            ops["euler.to_quat"] = euler_to_quat
            ops["euler.to_matrix"] = euler_to_matrix
        if lookup(pp, "LieTensor.euler") is not None:
            def euler_from_quat(q, seq):
                rpy(seq)
                return rot(q).euler()  # eps=2e-4, the default

            ops["euler.from_quat"] = euler_from_quat
            if mat2SO3 is not None:
                def euler_from_matrix(R, seq):
                    rpy(seq)
                    return from_matrix(R).euler()

                ops["euler.from_matrix"] = euler_from_matrix
        return ops
