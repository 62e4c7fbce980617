"""RoMa (naver/roma) as a cgconform target.

RoMa is a PyTorch library: unit quaternions XYZW (scalar last), column vectors (R X), active
rotations, radians, Euler conventions named like scipy ('XYZ' intrinsic, 'xyz' extrinsic). It does
no implicit normalisation of quaternions ("we assume unit quaternions to be of unit length"), so
the only edge work here is the quaternion order and the batch layout of unitquat_slerp."""
from __future__ import annotations

from cgconform.crosscheck.adapters import TensorAdapter, keywords, lookup, wxyz_to_xyzw, xyzw_to_wxyz


def _flag(fn, value, *names):
    """``{name: value}`` for the first of ``names`` that ``fn``'s signature has (roma renamed
    shortest_path to shortest_arc in 1.3.0, and its default changed: False in 1.2.x), so the flag
    is always passed explicitly; {} when it has neither."""
    params = keywords(fn)
    return next(({n: value} for n in names if n in params), {})


class Roma(TensorAdapter):
    name = "roma"
    library = "roma"
    distribution = "roma"
    backend = "torch"
    docs = "https://naver.github.io/roma/"
    conventions = {
        "quaternion": "Hamilton, XYZW (scalar last); reordered to [w, x, y, z] at the edge",
        "active/passive": "active",
        "vectors": "column vectors, R X",
        "euler": "convention string like scipy: upper case intrinsic 'XYZ', lower case extrinsic "
                 "'xyz' (euler_to_* accept any axis string; unitquat_to_euler asserts no axis "
                 "follows itself); degrees=False (radians) is the default and is used",
        "units": "radians",
        "rotvec": "angle * axis; unitquat_to_rotvec(shortest_arc=True, passed: w >= 0 chosen)",
        "slerp": "unitquat_slerp(q0, q1, steps, shortest_arc=True passed; shortest_path, default "
                 "False, in 1.2.x): steps is a tensor of shape B, the answer B x A x 4 (every step "
                 "against every pair); output normalised",
        "bad input": "no checks and no normalisation of unit quaternions (documented: 'We assume "
                     "unit quaternions to be of unit length, and do not perform implicit "
                     "normalization'); rotmat_to_unitquat normalises its answer; asserts on shapes",
        "dtype": "float32 and float64 (computes in the input's dtype)",
    }
    # roma's documented policy: unit quaternions are assumed, never checked or normalised; slerp
    # extrapolates outside [0, 1]; quat_action takes any quaternion (true inverse); euler_to_*
    # take any sequence of D axes
    _UNIT = "https://naver.github.io/roma/#supported-rotation-representations"
    documented = {
        "quat.to_matrix:rejects": _UNIT,
        "rotvec.from_quat:rejects": _UNIT,
        "euler.from_quat:rejects": _UNIT,
        "quat.slerp:rejects_q1": _UNIT,
        "quat.slerp:rejects_q2": _UNIT,
        "quat.slerp:rejects_u": "https://naver.github.io/roma/#roma.utils.unitquat_slerp",
        "quat.rotate:rejects": "https://naver.github.io/roma/#roma.utils.quat_action",
        "euler.to_matrix:rejects": "https://naver.github.io/roma/#roma.euler.euler_to_unitquat",
        "euler.to_quat:rejects": "https://naver.github.io/roma/#roma.euler.euler_to_unitquat",
    }

    def tensor_ops(self):
        import torch

        roma = self.module
        ops = {}

        # --- rotation vectors (all versions >= 1.2) ---
        rotvec_to_rotmat = lookup(roma, "rotvec_to_rotmat", "mappings.rotvec_to_rotmat")
        rotmat_to_rotvec = lookup(roma, "rotmat_to_rotvec", "mappings.rotmat_to_rotvec")
        rotvec_to_unitquat = lookup(roma, "rotvec_to_unitquat", "mappings.rotvec_to_unitquat")
        unitquat_to_rotvec = lookup(roma, "unitquat_to_rotvec", "mappings.unitquat_to_rotvec")
        unitquat_to_rotmat = lookup(roma, "unitquat_to_rotmat", "mappings.unitquat_to_rotmat")
        rotmat_to_unitquat = lookup(roma, "rotmat_to_unitquat", "mappings.rotmat_to_unitquat")
        if rotvec_to_rotmat:
            ops["rotvec.to_matrix"] = lambda r: rotvec_to_rotmat(r)
        if rotmat_to_rotvec:
            ops["rotvec.from_matrix"] = lambda R: rotmat_to_rotvec(R)
        if rotvec_to_unitquat:
            ops["rotvec.to_quat"] = lambda r: xyzw_to_wxyz(rotvec_to_unitquat(r))
        if unitquat_to_rotvec:
            # shortest_arc=True (passed, not assumed as the default) is the spec's w >= 0 choice
            arc = _flag(unitquat_to_rotvec, True, "shortest_arc", "shortest_path")
            ops["rotvec.from_quat"] = lambda q: unitquat_to_rotvec(wxyz_to_xyzw(q), **arc)
        if unitquat_to_rotmat:
            ops["quat.to_matrix"] = lambda q: unitquat_to_rotmat(wxyz_to_xyzw(q))
        if rotmat_to_unitquat:
            ops["quat.from_matrix"] = lambda R: xyzw_to_wxyz(rotmat_to_unitquat(R))

        # --- quaternion algebra ---
        quat_product = lookup(roma, "quat_product", "utils.quat_product")
        quat_conjugation = lookup(roma, "quat_conjugation", "utils.quat_conjugation")
        quat_inverse = lookup(roma, "quat_inverse", "utils.quat_inverse")
        quat_action = lookup(roma, "quat_action", "utils.quat_action")  # roma >= 1.3.0
        if quat_product:
            ops["quat.mul"] = lambda p, q: xyzw_to_wxyz(quat_product(wxyz_to_xyzw(p), wxyz_to_xyzw(q)))
        if quat_conjugation:
            ops["quat.conjugate"] = lambda q: xyzw_to_wxyz(quat_conjugation(wxyz_to_xyzw(q)))
        if quat_inverse:
            ops["quat.inverse"] = lambda q: xyzw_to_wxyz(quat_inverse(wxyz_to_xyzw(q)))
        if quat_action:
            # is_normalized left at its default (False): q v q^-1 with the true inverse, as the spec
            ops["quat.rotate"] = lambda q, v: quat_action(wxyz_to_xyzw(q), v)

        # --- slerp ---
        slerp = lookup(roma, "unitquat_slerp", "utils.unitquat_slerp")
        if slerp:
            # the short arc asked for explicitly: shortest_arc from 1.3.0, shortest_path (default
            # False) in 1.2.x
            arc_s = _flag(slerp, True, "shortest_arc", "shortest_path")

            def quat_slerp(q1, q2, u):
                # unitquat_slerp interpolates every step against every pair (B x A x 4), so each
                # item goes in alone (one pair, one step)
                batch = torch.broadcast_shapes(q1.shape[:-1], q2.shape[:-1], u.shape)
                a = torch.broadcast_to(q1, batch + (4,)).reshape(-1, 4)
                b = torch.broadcast_to(q2, batch + (4,)).reshape(-1, 4)
                s = torch.broadcast_to(u, batch).reshape(-1)
                outs = [slerp(wxyz_to_xyzw(a[i:i + 1]), wxyz_to_xyzw(b[i:i + 1]), s[i:i + 1], **arc_s)[0, 0]
                        for i in range(a.shape[0])]
                out = torch.stack(outs) if outs else a[:0]
                return xyzw_to_wxyz(out.reshape(batch + (4,)))

            ops["quat.slerp"] = quat_slerp

        # --- Euler angles (added after the 1.2 series: left out when absent) ---
        euler_to_rotmat = lookup(roma, "euler_to_rotmat", "euler.euler_to_rotmat")
        euler_to_unitquat = lookup(roma, "euler_to_unitquat", "euler.euler_to_unitquat")
        rotmat_to_euler = lookup(roma, "rotmat_to_euler", "euler.rotmat_to_euler")
        unitquat_to_euler = lookup(roma, "unitquat_to_euler", "euler.unitquat_to_euler")
        if euler_to_rotmat:
            # roma's convention strings are the spec's names (upper intrinsic, lower extrinsic)
            ops["euler.to_matrix"] = lambda angles, seq: euler_to_rotmat(seq, angles)
            # one-axis conventions are roma's own elementary rotations
            ops["rotation.x"] = lambda angle: euler_to_rotmat("x", angle[..., None])
            ops["rotation.y"] = lambda angle: euler_to_rotmat("y", angle[..., None])
            ops["rotation.z"] = lambda angle: euler_to_rotmat("z", angle[..., None])
        if euler_to_unitquat:
            ops["euler.to_quat"] = lambda angles, seq: xyzw_to_wxyz(euler_to_unitquat(seq, angles))
        if rotmat_to_euler:
            ops["euler.from_matrix"] = lambda R, seq: rotmat_to_euler(seq, R)
        if unitquat_to_euler:
            ops["euler.from_quat"] = lambda q, seq: unitquat_to_euler(seq, wxyz_to_xyzw(q))
        return ops
