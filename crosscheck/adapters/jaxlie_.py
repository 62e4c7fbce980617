"""jaxlie (Brent Yi's Lie groups on jax) as a cgconform target, with jax's autodiff for the gradient
laws.

jaxlie's ``SO3`` holds one quaternion, ``wxyz``: Hamilton, scalar first [w, x, y, z], the spec's
own order (``from_quaternion_xyzw`` / ``as_quaternion_xyzw`` are the scalar-last doors, not used).
Rotations are active and act on column vectors (``as_matrix() @ p == SO3 @ p``); ``a @ b``
(``multiply``) is the Hamilton product, b applied first. Every matrix goes through that quaternion:
``as_matrix()`` of the SO3 and ``SO3.from_matrix`` (so the matrix ops are what a jaxlie user writes,
``SO3.exp(r).as_matrix()`` and so on). Tangents are rotation vectors theta * axis (``exp`` /
``log``). Euler angles are only ``from_rpy_radians(roll, pitch, yaw)`` = R_z(yaw) R_y(pitch)
R_x(roll) (its "ZYX mobile robot convention", roll applied first): the spec's extrinsic 'xyz' with
(roll, pitch, yaw), which is the same rotation as intrinsic 'ZYX' with (yaw, pitch, roll); the
other 22 sequences are Unsupported. jaxlie checks nothing (every method is jax-jitted by
``register_lie_group``), so the edge only splits and stacks arrays."""
from __future__ import annotations

from cgconform.properties.target import probe_flush

from . import TensorAdapter, only_sequences, unit_only

DOCS = "https://brentyi.github.io/jaxlie/"
SO3_DOCS = "https://brentyi.github.io/jaxlie/api/jaxlie/_so3/"
SO3_SRC = "https://github.com/brentyi/jaxlie/blob/v1.5.0/jaxlie/_so3.py"
UTILS_SRC = "https://github.com/brentyi/jaxlie/blob/v1.5.0/jaxlie/utils/_utils.py"


class Jaxlie(TensorAdapter):
    name = "jaxlie"
    backend = "jax"
    library = "jaxlie"
    distribution = "jaxlie"
    docs = DOCS
    conventions = {
        "quaternion": "Hamilton, scalar first SO3(wxyz=[w, x, y, z]) (the spec's order, passed as it is); "
                      "the sign as computed: from_matrix's q has the sign of its branch's largest "
                      "component (positive), never chosen w >= 0",
        "rotations": "active, column vectors: as_matrix() @ p == SO3 @ p == apply(p) = q [0, p] q*; "
                     "a @ b (multiply) is the Hamilton product a b: b applied first",
        "rotation vector": "tangent omega = theta * axis (radians): exp (Taylor series below |omega|^2 "
                           "< eps: 1e-10 in float64, 1e-5 in float32); log = sign(w) 2 atan2(|v|, |w|) "
                           "v / |v|, with a series below |v|^2 < eps, and +-pi v / |v| exactly once "
                           "|w| < eps",
        "euler": "only from_rpy_radians(roll, pitch, yaw) = R_z(yaw) R_y(pitch) R_x(roll) ('ZYX "
                 "mobile robot convention', roll applied first): extrinsic 'xyz' (roll, pitch, yaw) "
                 "= intrinsic 'ZYX' (yaw, pitch, roll); no other sequence. as_rpy_radians: roll and "
                 "yaw by atan2, pitch by arcsin (not clipped) of the quaternion's components; no "
                 "gimbal-lock branch",
        "elementary rotations": "from_x_radians / from_y_radians / from_z_radians(theta) = exp(theta "
                                "e_k), then as_matrix()",
        "matrices": "as_matrix() of the quaternion (q scaled by sqrt(2 / |q|^2) first); "
                    "SO3.from_matrix: Mike Day's four-branch method (branch by the diagonal), "
                    "no orthogonalisation",
        "units": "radians",
        "bad input": "no checks (every method jax-jitted; shapes asserted only); as_matrix normalises "
                     "(divides by |q|^2); log reads q / |q| (2 atan2(|v|, |w|) v / |v| is "
                     "scale-invariant); apply is q [0, p] q* (|q|^2 R p for a non-unit q); "
                     "inverse() negates the vector part (the conjugate: quat.inverse for unit q "
                     "only, quat.conjugate for any q); as_rpy_radians takes q as given (no "
                     "normalisation); from_matrix takes any 3x3 matrix; normalize() is the user's "
                     "own projection",
        "dtype": "float32 and float64, computed in the input's dtype, except apply: it pads the "
                 "point with jnp.zeros of jax's default dtype, float64 under jax_enable_x64 (set "
                 "by the backend loader), so a float32 point is rotated in float64 and rounded at "
                 "the edge",
    }
    # the policy laws (properties/policies.py) judge what jaxlie's source does with a non-unit q:
    # as_matrix scales q by sqrt(2 / |q|^2) (SO3_SRC, as_matrix); log's 2 atan2(|v|, |w|) v / |v|
    # is homogeneous of degree 0 in q (SO3_SRC, log). Nothing else normalises (apply and
    # as_rpy_radians take q as it is) and from_matrix projects nothing: nothing is declared there
    bad_input_policy = {"quat.to_matrix": "normalises", "rotvec.from_quat": "normalises"}
    # jaxlie's documented behaviour, in its source (SO3_SRC; the API page, SO3_DOCS, has the same
    # docstrings): SO3 is the dataclass of its wxyz parameters, checked nowhere (each method is
    # jax-jitted by register_lie_group, UTILS_SRC: no value-dependent raise), and normalize() is
    # the projection the user calls ("Normalize/projects values and returns"). as_matrix
    # normalises q and log reads q / |q| (declared above); apply is q [0, p] q* (inverse() as q^-1);
    # as_rpy_radians uses the unit-quaternion formulas on q as given; from_matrix reads any 3x3.
    # inverse() negates the vector part ("Negate complex terms"): the conjugate, so off the exact
    # unit sphere (|q| within the 8u unit_only admits) it is |q|^2 q^-1, and its derivative is the
    # conjugate's, not that of q* / |q|^2
    documented = {
        **{f"{fid}:rejects": SO3_SRC for fid in (
            "quat.to_matrix", "rotvec.from_quat", "quat.rotate", "euler.from_quat",
            "quat.from_matrix", "rotvec.from_matrix", "euler.from_matrix")},
        **{f"quat.inverse:{law}": SO3_SRC for law in ("accuracy", "inverse", "gradient")},
    }

    def __init__(self):
        super().__init__()
        # XLA on CPU flushes subnormals (the laws then allow for it, as for impl-jax and jax-scipy)
        self.flushes_subnormals = probe_flush(self.backend)

    def tensor_ops(self):
        import jax.numpy as jnp

        SO3 = self.module.SO3
        ops = {}

        # --- quaternions: SO3's own parameters are the spec's [w, x, y, z] ---
        ops["quat.to_matrix"] = lambda q: SO3(q).as_matrix()
        ops["quat.from_matrix"] = lambda R: SO3.from_matrix(R).wxyz
        ops["quat.mul"] = lambda p, q: SO3(p).multiply(SO3(q)).wxyz
        ops["quat.rotate"] = lambda q, v: SO3(q).apply(v)
        ops["quat.conjugate"] = lambda q: SO3(q).inverse().wxyz
        # inverse() is the conjugate: the inverse of a unit quaternion only
        ops["quat.inverse"] = unit_only(lambda q: SO3(q).inverse().wxyz, "q")

        # --- rotation vectors: the tangent space ---
        ops["rotvec.to_quat"] = lambda r: SO3.exp(r).wxyz
        ops["rotvec.to_matrix"] = lambda r: SO3.exp(r).as_matrix()
        ops["rotvec.from_quat"] = lambda q: SO3(q).log()
        ops["rotvec.from_matrix"] = lambda R: SO3.from_matrix(R).log()

        # --- elementary rotations ---
        ops["rotation.x"] = lambda angle: SO3.from_x_radians(angle).as_matrix()
        ops["rotation.y"] = lambda angle: SO3.from_y_radians(angle).as_matrix()
        ops["rotation.z"] = lambda angle: SO3.from_z_radians(angle).as_matrix()

        # --- Euler angles: roll-pitch-yaw only ---
        # seq -> the indices of (roll, pitch, yaw) in the spec's angle order: 'xyz' (a, b, c) is
        # R_z(c) R_y(b) R_x(a), roll = a; 'ZYX' (a, b, c) is R_z(a) R_y(b) R_x(c), roll = c. The
        # permutation is its own inverse, so it maps the answer of as_rpy_radians back too
        rpy_order = only_sequences({"xyz": (0, 1, 2), "ZYX": (2, 1, 0)}, "jaxlie (roll-pitch-yaw only)")

        def rpy(angles, seq):
            order = rpy_order(seq)
            return SO3.from_rpy_radians(*(angles[..., i] for i in order))

        def angles_of(rot, seq):
            order = rpy_order(seq)
            out = rot.as_rpy_radians()  # (roll, pitch, yaw)
            return jnp.stack([out[i] for i in order], axis=-1)

        ops["euler.to_quat"] = lambda angles, seq: rpy(angles, seq).wxyz
        ops["euler.to_matrix"] = lambda angles, seq: rpy(angles, seq).as_matrix()
        ops["euler.from_quat"] = lambda q, seq: angles_of(SO3(q), seq)
        ops["euler.from_matrix"] = lambda R, seq: angles_of(SO3.from_matrix(R), seq)
        return ops
