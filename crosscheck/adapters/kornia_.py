"""kornia (torch) as a cgconform target.

kornia's rotation functions live in ``kornia.geometry.conversions`` (plain tensors), the quaternion
algebra in ``kornia.geometry.quaternion.Quaternion`` and the rotation group in
``kornia.geometry.liegroup.So3``. Its quaternions are Hamilton, real part first (w, x, y, z) from
0.7 on; 0.5-0.6 took an ``order=QuaternionCoeffOrder`` argument (XYZW the deprecated default), so
WXYZ is passed wherever the installed signature still has ``order``. Its "axis_angle" / older
"angle_axis" is the rotation vector theta * a. Matrices act on column vectors, active rotations.
Euler angles are only roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll): scipy's extrinsic
"xyz" (angles in the order roll, pitch, yaw) and the same rotation as intrinsic "ZYX" (angles
yaw, pitch, roll); the other 22 sequences are Unsupported.
"""
from __future__ import annotations

import importlib

from . import TensorAdapter, keywords, lookup, only_sequences

DOCS = "https://kornia.readthedocs.io/en/latest/geometry.conversions.html"
QUAT_DOCS = "https://kornia.readthedocs.io/en/latest/geometry.quaternion.html"
LIE_DOCS = "https://kornia.readthedocs.io/en/latest/geometry.liegroup.html"


def _optional(module: str):
    """A kornia submodule, or None in a version that lacks it (Quaternion, So3 are not in every version)."""
    try:
        return importlib.import_module(module)
    except ImportError:
        return None


def _wxyz(fn, conv):
    """``fn`` called with order=WXYZ where its signature (kornia 0.5-0.6) still has ``order``;
    as it is where kornia is wxyz only."""
    if fn is None:
        return None
    if "order" not in keywords(fn):
        return fn
    order = lookup(conv, "QuaternionCoeffOrder", required=True).WXYZ
    return lambda x: fn(x, order=order)


def _broadcast(torch, *tensors, cores):
    """The tensors broadcast over their batch dimensions (core dims ``cores`` kept): Quaternion's
    product and So3's point map accept only equal-rank or unbatched batches, the spec broadcasts."""
    batch = torch.broadcast_shapes(*(t.shape[:t.dim() - c] for t, c in zip(tensors, cores)))
    return [t.expand(tuple(batch) + tuple(t.shape[t.dim() - c:])) for t, c in zip(tensors, cores)]


class Kornia(TensorAdapter):
    name = "kornia"
    library = "kornia"
    distribution = "kornia"
    backend = "torch"
    docs = DOCS
    conventions = {
        "quaternion": "Hamilton, [w, x, y, z] (0.5-0.6: order=QuaternionCoeffOrder.WXYZ passed; "
                      "0.7+: wxyz only)",
        "rotation": "active, column vectors p' = R p, right-handed",
        "rotation vector": "axis_angle (old name angle_axis) = theta * a, radians",
        "euler": "roll, pitch, yaw (radians) with R = Rz(yaw) Ry(pitch) Rx(roll): extrinsic 'xyz' "
                 "(roll, pitch, yaw) = intrinsic 'ZYX' (yaw, pitch, roll); no other sequence",
        "units": "radians",
        "bad input": "documented as unchecked: quaternions are normalised internally "
                     "(to_matrix, to_axis_angle, euler_from_quaternion, slerp); matrices are not "
                     "checked unless check_rotation=True (default False, kept); no finiteness checks",
        "eps": "rotation_matrix_to_quaternion eps=1e-8 default kept (a floor on each sqrt radicand)",
        "dtype": "float32 and float64 computed as given (float16/bfloat16 in float32)",
    }
    # the policy laws: quaternions "normalised internally" (DOCS, QUAT_DOCS, LIE_DOCS as cited below);
    # matrices are not projected (unchecked unless check_rotation=True), so nothing is declared for them
    bad_input_policy = {"quaternion": "normalises"}
    # failures that are kornia's documented, deliberate behaviour (still reported)
    documented = {
        # quaternions are normalised internally: "The input is normalized first, so it need not be unit"
        "quat.to_matrix:rejects": DOCS,
        "rotvec.from_quat:rejects": DOCS,  # "The input need not be unit"
        "euler.from_quat:rejects": DOCS,  # "the input is normalised with normalize_quaternion first"
        # matrices are "not checked to be a rotation unless check_rotation=True" (default False)
        "quat.from_matrix:rejects": DOCS,
        "rotvec.from_matrix:rejects": DOCS,
        # at gimbal lock "roll exactly 0 and that one combination in yaw" (the spec zeroes the third angle)
        "euler.from_quat:lock_convention": DOCS,
        # slerp reads only the direction of q; "t ... is not validated: values outside [0, 1] extrapolate"
        "quat.slerp:rejects_q1": QUAT_DOCS,
        "quat.slerp:rejects_q2": QUAT_DOCS,
        "quat.slerp:rejects_u": QUAT_DOCS,
        # So3: "a non-unit quaternion stands for the rotation of its direction q / |q|"
        "quat.rotate:rejects": LIE_DOCS,
    }

    # the ops built on Quaternion (So3 wraps one): where Quaternion stores its data as an
    # nn.Parameter (kornia 0.6/0.7: self._data = Parameter(data)) the graph to the input is cut, so
    # the gradient laws would see zeros (backend_vjp fills a None grad with 0): left out of vjp_ids
    QUATERNION_IDS = ("quat.mul", "quat.conjugate", "quat.inverse", "quat.norm", "quat.slerp",
                      "quat.rotate", "rotation.x", "rotation.y", "rotation.z")

    def __init__(self):
        super().__init__()
        import torch

        quat_mod = _optional("kornia.geometry.quaternion")
        Q = lookup(quat_mod, "Quaternion") if quat_mod is not None else None
        if Q is not None and isinstance(getattr(Q(torch.zeros(1, 4)), "_data", None), torch.nn.Parameter):
            self.vjp_ids = tuple(fid for fid in self._tensor_ops() if fid not in self.QUATERNION_IDS)

    def tensor_ops(self):
        import torch

        conv = lookup(self.module, "geometry.conversions", required=True)
        quat_mod = _optional("kornia.geometry.quaternion")
        lie = _optional("kornia.geometry.liegroup")
        Q = lookup(quat_mod, "Quaternion") if quat_mod is not None else None
        So3 = lookup(lie, "So3") if lie is not None else None

        # names across versions: axis_angle_* since 0.7 (angle_axis_* before, deprecated aliases after)
        aa_to_R = lookup(conv, "axis_angle_to_rotation_matrix", "angle_axis_to_rotation_matrix")
        R_to_aa = lookup(conv, "rotation_matrix_to_axis_angle", "rotation_matrix_to_angle_axis")
        aa_to_q = _wxyz(lookup(conv, "axis_angle_to_quaternion", "angle_axis_to_quaternion"), conv)
        q_to_aa = _wxyz(lookup(conv, "quaternion_to_axis_angle", "quaternion_to_angle_axis"), conv)
        q_to_R = _wxyz(lookup(conv, "quaternion_to_rotation_matrix"), conv)
        R_to_q = _wxyz(lookup(conv, "rotation_matrix_to_quaternion"), conv)  # default eps kept
        q_from_euler = lookup(conv, "quaternion_from_euler")
        euler_from_q = lookup(conv, "euler_from_quaternion")

        def one_batch(fn, core_in, core_out):
            # kornia <= 0.6 takes exactly (B, core) (angle_axis_to_rotation_matrix indexes dim 2 of
            # its own (B, 3, 3)); later versions take any batch: (B, core) suits both
            def op(**kw):
                (x,) = kw.values()  # the one input, by the spec's name (r, R or q)
                batch = tuple(x.shape[:x.dim() - len(core_in)])
                out = fn(x.reshape((-1,) + core_in))
                return out.reshape(batch + core_out)
            return op

        ops = {}
        for fid, fn, core_in, core_out in (("rotvec.to_matrix", aa_to_R, (3,), (3, 3)),
                                           ("rotvec.from_matrix", R_to_aa, (3, 3), (3,)),
                                           ("rotvec.to_quat", aa_to_q, (3,), (4,)),
                                           ("rotvec.from_quat", q_to_aa, (4,), (3,)),
                                           ("quat.to_matrix", q_to_R, (4,), (3, 3)),
                                           ("quat.from_matrix", R_to_q, (3, 3), (4,))):
            if fn is not None:
                ops[fid] = one_batch(fn, core_in, core_out)

        # the spec's angles (a, b, c) in the order of seq -> kornia's (roll, pitch, yaw), by index
        rpy_order = only_sequences({"xyz": (0, 1, 2), "ZYX": (2, 1, 0)}, "kornia (roll-pitch-yaw only)")

        if q_from_euler is not None:
            def euler_to_quat(angles, seq):
                order = rpy_order(seq)
                parts = angles.unbind(-1)
                return torch.stack(q_from_euler(*(parts[i] for i in order)), dim=-1)

            ops["euler.to_quat"] = euler_to_quat
        if euler_from_q is not None:
            def euler_from_quat(q, seq):
                order = rpy_order(seq)
                rpy = euler_from_q(*q.unbind(-1))
                # the same permutation maps (roll, pitch, yaw) back to seq's order (it is its own inverse)
                return torch.stack([rpy[i] for i in order], dim=-1)

            ops["euler.from_quat"] = euler_from_quat

        # Quaternion and So3: older kornia (0.6/0.7) checks the shape (B, 4) and stores the data as
        # an nn.Parameter, so the inputs go in flattened to (B, 4) and the answer is reshaped back
        # (the graph question is handled by vjp_ids, in __init__)
        q_methods = {n: lookup(Q, n) for n in ("__mul__", "conj", "inv", "norm", "slerp")} if Q is not None else {}

        def flat(*tensors, cores):
            # broadcast over the batch dims, then one batch dim: (B, core...)
            tensors = _broadcast(torch, *tensors, cores=cores)
            batch = tuple(tensors[0].shape[:tensors[0].dim() - cores[0]])
            return batch, [t.reshape((-1,) + tuple(t.shape[t.dim() - c:])) for t, c in zip(tensors, cores)]

        def unflat(out, batch, core):
            return out.reshape(batch + core)

        if q_methods.get("__mul__") is not None:
            def mul(p, q):
                batch, (p, q) = flat(p, q, cores=(1, 1))
                return unflat(q_methods["__mul__"](Q(p), Q(q)).data, batch, (4,))

            ops["quat.mul"] = mul
        for fid, method, core in (("quat.conjugate", "conj", (4,)), ("quat.inverse", "inv", (4,)),
                                  ("quat.norm", "norm", ())):
            fn = q_methods.get(method)
            if fn is not None:
                def unary(q, fn=fn, core=core):
                    batch, (q,) = flat(q, cores=(1,))
                    out = fn(Q(q))
                    return unflat(out.data if isinstance(out, Q) else out, batch, core)

                ops[fid] = unary
        if q_methods.get("slerp") is not None:
            def slerp(q1, q2, u):
                # u given per quaternion, shaped like q.w (kornia's documented per-item ratio)
                batch, (q1, q2, u) = flat(q1, q2, u, cores=(1, 1, 0))
                return unflat(q_methods["slerp"](Q(q1), Q(q2), u).data, batch, (4,))

            ops["quat.slerp"] = slerp
        # no euler.to_matrix / from_matrix: kornia has no Euler <-> matrix function (chaining
        # through the quaternion would judge the chain, not a kornia op)

        if So3 is not None and Q is not None:
            def rotate(q, v):
                batch, (q, v) = flat(q, v, cores=(1, 1))
                return unflat(So3(Q(q)) * v, batch, (3,))

            ops["quat.rotate"] = rotate
            for axis in "xyz":
                rot = lookup(So3, f"rot_{axis}")
                if rot is not None:
                    def elementary(angle, rot=rot):
                        batch = tuple(angle.shape)
                        return unflat(rot(angle.reshape(-1)).matrix(), batch, (3, 3))

                    ops[f"rotation.{axis}"] = elementary
        return ops
