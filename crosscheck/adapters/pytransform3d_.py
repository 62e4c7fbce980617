"""pytransform3d (pytransform3d.rotations) as a cgconform target.

Conventions (from its docs): Hamilton quaternions [w, x, y, z]; active matrices on column vectors;
axis-angle as [ax, ay, az, theta] (reordered here to the spec's [theta, ax, ay, az]); compact
axis-angle = rotation vector; Euler angles as (e, i, j, k, extrinsic) with axis indices 0, 1, 2,
"intrinsic" R = R_i R_j R_k and "extrinsic" R = R_k R_j R_i (scipy's upper/lower case).

The single-rotation functions are the documented API; they call check_* on their input (float64,
quaternions and axes normalised, matrices checked against 1e-6 and det < 0). Every op loops them
(per_item), batched or not: pytransform3d.batch_rotations checks nothing, so using it for batched
inputs would make an op a different function depending on the input's shape.

The batched API (pytransform3d.batch_rotations: matrices_from_quaternions, quaternions_from_matrices,
...) is the target's API variant ``batch`` (Target.variants), judged as a target of its own,
``pytransform3d[batch]``: every op is the batch function called once on the whole (..., core)
array, with the same conventions converted at the same edge (the axis-angle reordered, the Euler
name mapped to axis indices, slerp on the short arc). Where a batch function takes no broadcast
(batch_concatenate_quaternions wants two batches of one shape; quaternion_slerp_batch one pair of
quaternions and a vector of steps) the edge broadcasts, or loops over the pairs."""
from __future__ import annotations

import numpy as np

from cgconform.crosscheck.adapters import Adapter, lookup, per_item, theta_axis
from cgconform.crosscheck.targets import import_library
from cgconform.properties.target import Unsupported

_AXIS = {"x": 0, "y": 1, "z": 2}


def _seq(seq):
    """scipy-style name -> (i, j, k, extrinsic). Only names the library's API can express (three of
    x, y, z, one case) are mapped; repeated axes ('XXY') are passed on for the library to judge."""
    s = str(seq)
    if len(s) != 3 or not (s.islower() or s.isupper()) or any(c not in _AXIS for c in s.lower()):
        raise Unsupported(f"pytransform3d takes axis indices; {seq!r} names none")
    i, j, k = (_AXIS[c] for c in s.lower())
    return i, j, k, s.islower()


class Pytransform3d(Adapter):
    name = "pytransform3d"
    library = "pytransform3d.rotations"
    distribution = "pytransform3d"
    docs = "https://dfki-ric.github.io/pytransform3d/api.html#module-pytransform3d.rotations"
    dtypes = ("float64",)  # check_* cast every input to float64 (np.asarray(..., dtype=float64))
    conventions = {
        "quaternion": "Hamilton, scalar first [w, x, y, z]",
        "matrices": "active, column vectors (p' = R p), right-handed",
        "axis-angle": "[ax, ay, az, theta], theta in [0, pi] (norm_axis_angle); compact = theta a",
        "euler": "(e, i, j, k, extrinsic): extrinsic R = R_k(c) R_j(b) R_i(a) (scipy 'ijk'), "
                 "intrinsic R = R_i(a) R_j(b) R_k(c) (scipy 'IJK')",
        "units": "radians",
        "slerp": "quaternion_slerp(start, end, t, shortest_path=False): default is the long way "
                 "when start . end < 0; the adapter asks for shortest_path=True",
        "bad input": "check_quaternion normalises (unit=True) silently; check_axis_angle "
                     "normalises the axis and maps the angle to [0, pi]; check_matrix raises "
                     "ValueError when |R R^T - I| > 1e-6 or det R < 0 (strict_check=True); the "
                     "batch functions check nothing (the variant pytransform3d[batch])",
        "float dtype": "float64 only",
    }
    _API = "https://dfki-ric.github.io/pytransform3d/_apidoc/pytransform3d.rotations."
    Q_DOC = _API + "check_quaternion.html"  # unit=True: "Normalize the quaternion"
    AA_DOC = _API + "norm_axis_angle.html"  # axis normalised, angle to [0, pi], axis sign at pi
    M_DOC = _API + "check_matrix.html"  # tolerance 1e-6; ValueError otherwise (strict_check)
    # the policy laws: check_quaternion(unit=True) "Normalize the quaternion" (Q_DOC); check_matrix raises
    bad_input_policy = {"quaternion": "normalises"}
    documented = {
        # check_quaternion normalises silently
        "quat.to_matrix:rejects": Q_DOC, "quat.rotate:rejects": Q_DOC, "quat.to_axis_angle:rejects": Q_DOC,
        "rotvec.from_quat:rejects": Q_DOC, "euler.from_quat:rejects": Q_DOC, "quat.slerp:rejects_q1": Q_DOC,
        "quat.slerp:rejects_q2": Q_DOC, "quat.slerp:endpoints": Q_DOC,
        # check_axis_angle / norm_axis_angle normalise axis and angle (from_axis_angle: theta > pi
        # is mapped into [0, pi], which flips q; the spec's outputs use that range already, so no
        # accuracy law of an output in it is excused)
        "axis_angle.to_matrix:rejects": AA_DOC, "quat.from_axis_angle:rejects": AA_DOC,
        "quat.from_axis_angle:accuracy": AA_DOC, "axis_angle.interpolate:rejects": AA_DOC,
        "axis_angle.interpolate:rejects_a2": AA_DOC, "axis_angle.interpolate:endpoints": AA_DOC,
        # check_matrix: tolerance 1e-6, ValueError (also for NaN)
        "quat.from_matrix:rejects": M_DOC, "axis_angle.from_matrix:rejects": M_DOC,
        "rotvec.from_matrix:rejects": M_DOC, "euler.from_matrix:rejects": M_DOC,
        "quat.from_matrix:nan": M_DOC, "axis_angle.from_matrix:nan": M_DOC,
        "rotvec.from_matrix:nan": M_DOC, "euler.from_matrix:nan": M_DOC,
    }

    def ops(self):
        r = self.module
        ops = {}

        def loop(fn, cores, out_core):
            # every op is the documented single-rotation function, looped: the same function (and
            # the same check_* on its input) whatever the input's batch shape. The batch_rotations
            # module is not used: it checks nothing, so a batched input would be judged by another
            # function than an unbatched one. per_item answers in the input's dtype.
            return per_item(fn, cores, out_core)

        m_from_q = lookup(r, "matrix_from_quaternion")
        q_from_m = lookup(r, "quaternion_from_matrix")
        m_from_aa = lookup(r, "matrix_from_axis_angle")
        aa_from_m = lookup(r, "axis_angle_from_matrix")
        m_from_rv = lookup(r, "matrix_from_compact_axis_angle")
        rv_from_m = lookup(r, "compact_axis_angle_from_matrix")
        q_from_aa = lookup(r, "quaternion_from_axis_angle")
        aa_from_q = lookup(r, "axis_angle_from_quaternion")
        q_from_rv = lookup(r, "quaternion_from_compact_axis_angle")
        rv_from_q = lookup(r, "compact_axis_angle_from_quaternion")
        qmul = lookup(r, "concatenate_quaternions")
        qrot = lookup(r, "q_prod_vector")
        qconj = lookup(r, "q_conj")
        slerp = lookup(r, "quaternion_slerp")
        aa_slerp = lookup(r, "axis_angle_slerp")
        aa_two = lookup(r, "axis_angle_from_two_directions")
        rot = lookup(r, "active_matrix_from_angle")

        def reorder(a):  # the library's [ax, ay, az, theta] -> the spec's [theta, ax, ay, az]
            a = np.asarray(a)
            return theta_axis(a[..., 3], a[..., :3])

        if m_from_q:
            ops["quat.to_matrix"] = loop(lambda q: m_from_q(q), {"q": (4,)}, (3, 3))
        if q_from_m:
            ops["quat.from_matrix"] = loop(lambda R: q_from_m(R), {"R": (3, 3)}, (4,))
        if m_from_aa:
            ops["axis_angle.to_matrix"] = loop(lambda axis, angle: m_from_aa(np.append(axis, angle)),
                                               {"axis": (3,), "angle": ()}, (3, 3))
        if aa_from_m:
            ops["axis_angle.from_matrix"] = loop(lambda R: reorder(aa_from_m(R)), {"R": (3, 3)}, (4,))
        if m_from_rv:
            ops["rotvec.to_matrix"] = loop(lambda r: m_from_rv(r), {"r": (3,)}, (3, 3))
        if rv_from_m:
            ops["rotvec.from_matrix"] = loop(lambda R: rv_from_m(R), {"R": (3, 3)}, (3,))
        if q_from_aa:
            ops["quat.from_axis_angle"] = loop(lambda axis, angle: q_from_aa(np.append(axis, angle)),
                                               {"axis": (3,), "angle": ()}, (4,))
        if aa_from_q:
            ops["quat.to_axis_angle"] = loop(lambda q: reorder(aa_from_q(q)), {"q": (4,)}, (4,))
        if q_from_rv:
            ops["rotvec.to_quat"] = loop(lambda r: q_from_rv(r), {"r": (3,)}, (4,))
        if rv_from_q:
            ops["rotvec.from_quat"] = loop(lambda q: rv_from_q(q), {"q": (4,)}, (3,))
        if qmul:
            ops["quat.mul"] = loop(lambda p, q: qmul(p, q), {"p": (4,), "q": (4,)}, (4,))
        if qrot:
            ops["quat.rotate"] = loop(lambda q, v: qrot(q, v), {"q": (4,), "v": (3,)}, (3,))
        if qconj:
            ops["quat.conjugate"] = loop(lambda q: qconj(q), {"q": (4,)}, (4,))
        if slerp:
            # the library's own flag for the short arc (its default, False, is the literal formula)
            ops["quat.slerp"] = loop(lambda q1, q2, u: slerp(q1, q2, float(u), shortest_path=True),
                                     {"q1": (4,), "q2": (4,), "u": ()}, (4,))
        if aa_slerp:
            def interp(a1, theta1, a2, theta2, k):
                return reorder(aa_slerp(np.append(a1, theta1), np.append(a2, theta2), float(k)))
            ops["axis_angle.interpolate"] = loop(
                interp, {"a1": (3,), "theta1": (), "a2": (3,), "theta2": (), "k": ()}, (4,))
        if aa_two and m_from_aa:
            # a thin composition of two library calls: the axis-angle taking a to b, as a matrix
            ops["rotation.align"] = loop(lambda a, b: m_from_aa(aa_two(a, b)), {"a": (3,), "b": (3,)}, (3, 3))
        if rot:
            for basis, axis in enumerate("xyz"):
                ops[f"rotation.{axis}"] = loop(lambda angle, _b=basis: rot(_b, float(angle)), {"angle": ()}, (3, 3))
        ops.update(self._euler_ops())
        return ops

    def variants(self):
        try:
            b = import_library("pytransform3d.batch_rotations", self.distribution)
        except ImportError:  # a version without the batched API: no variant
            return {}
        return {"batch": self._batch_ops(b)}

    def _batch_ops(self, b):
        """The batched API: spec ID -> op calling the batch function once on the whole array."""
        ops = {}

        def reorder(a):  # the library's [ax, ay, az, theta] -> the spec's [theta, ax, ay, az]
            a = np.asarray(a)
            return theta_axis(a[..., 3], a[..., :3])

        def f64(x):  # the batch functions compute in float64 (np.empty without a dtype)
            return np.asarray(x, dtype=np.float64)

        def same_shape(*xs):  # the batch functions take batches of one shape: broadcast here
            return [np.array(x) for x in np.broadcast_arrays(*(f64(x) for x in xs))]  # copies, 0-d kept

        def broadcast(axis, angle):  # (..., 3) and (...) to one batch shape
            axis, angle = f64(axis), f64(angle)
            batch = np.broadcast_shapes(axis.shape[:-1], angle.shape)
            return np.array(np.broadcast_to(axis, batch + (3,))), np.array(np.broadcast_to(angle, batch))

        m_from_q = lookup(b, "matrices_from_quaternions")
        q_from_m = lookup(b, "quaternions_from_matrices")
        aa_from_m = lookup(b, "axis_angles_from_matrices")
        aa_from_q = lookup(b, "axis_angles_from_quaternions")
        m_from_rv = lookup(b, "matrices_from_compact_axis_angles")
        qmul = lookup(b, "batch_concatenate_quaternions")
        qconj = lookup(b, "batch_q_conj")
        slerp = lookup(b, "quaternion_slerp_batch")
        rot = lookup(b, "active_matrices_from_angles")
        eu_ext = lookup(b, "active_matrices_from_extrinsic_euler_angles")
        eu_int = lookup(b, "active_matrices_from_intrinsic_euler_angles")

        if m_from_q:  # normalize_quaternions=True (its default), as check_quaternion normalises
            ops["quat.to_matrix"] = lambda q: m_from_q(f64(q))
        if q_from_m:
            ops["quat.from_matrix"] = lambda R: q_from_m(f64(R))
        if aa_from_m:
            ops["axis_angle.from_matrix"] = lambda R: reorder(aa_from_m(f64(R)))
        if aa_from_q:
            ops["quat.to_axis_angle"] = lambda q: reorder(aa_from_q(f64(q)))
        if m_from_rv:
            ops["rotvec.to_matrix"] = lambda r: m_from_rv(f64(r))
            # the documented (axes, angles) form, for unit axes (the spec's axis is one)
            ops["axis_angle.to_matrix"] = lambda axis, angle: m_from_rv(None, *broadcast(axis, angle))
        if qmul:
            ops["quat.mul"] = lambda p, q: qmul(*same_shape(p, q))
        if qconj:
            ops["quat.conjugate"] = lambda q: qconj(f64(q))
        if slerp:
            # one pair of quaternions and a vector of steps per call: the pairs are looped, each
            # item's step given as a vector of one; the library's flag for the short arc
            ops["quat.slerp"] = per_item(lambda q1, q2, u: slerp(q1, q2, np.reshape(u, (1,)), shortest_path=True)[0],
                                         {"q1": (4,), "q2": (4,), "u": ()}, (4,))
        if rot:
            for basis, axis in enumerate("xyz"):
                ops[f"rotation.{axis}"] = lambda angle, _b=basis: rot(_b, f64(angle))
        if eu_ext and eu_int:
            def euler(angles, seq):
                i, j, k, ext = _seq(seq)
                return (eu_ext if ext else eu_int)(i, j, k, f64(angles))
            ops["euler.to_matrix"] = euler
        return ops

    def _euler_ops(self):
        r = self.module
        ops = {}
        gen_to_m = lookup(r, "matrix_from_euler")  # general form (newer versions)
        gen_from_m = lookup(r, "euler_from_matrix")
        gen_to_q = lookup(r, "quaternion_from_euler")
        gen_from_q = lookup(r, "euler_from_quaternion")

        def named(seq, to_matrix):
            # older per-convention functions, e.g. active_matrix_from_intrinsic_euler_xyz (active)
            i, j, k, ext = _seq(seq)
            axes = "".join("xyz"[n] for n in (i, j, k))
            frame = "extrinsic" if ext else "intrinsic"
            name = (f"active_matrix_from_{frame}_euler_{axes}" if to_matrix
                    else f"{frame}_euler_{axes}_from_active_matrix")
            fn = lookup(r, name)
            if fn is None:
                raise Unsupported(f"pytransform3d {self.version} has no {name}")
            return fn

        def to_matrix_one(angles, seq):
            if gen_to_m is not None:
                i, j, k, ext = _seq(seq)
                return gen_to_m(angles, i, j, k, ext)
            return named(seq, True)(angles)

        ops["euler.to_matrix"] = lambda angles, seq: per_item(
            to_matrix_one, {"angles": (3,)}, (3, 3))(angles=angles, seq=seq)

        def from_matrix_one(R, seq):
            if gen_from_m is not None:
                i, j, k, ext = _seq(seq)
                return gen_from_m(R, i, j, k, ext)
            return named(seq, False)(R)

        ops["euler.from_matrix"] = lambda R, seq: per_item(from_matrix_one, {"R": (3, 3)}, (3,))(R=R, seq=seq)

        if gen_to_q is not None:
            def to_quat_one(angles, seq):
                i, j, k, ext = _seq(seq)
                return gen_to_q(angles, i, j, k, ext)
            ops["euler.to_quat"] = lambda angles, seq: per_item(
                to_quat_one, {"angles": (3,)}, (4,))(angles=angles, seq=seq)
        if gen_from_q is not None:
            def from_quat_one(q, seq):
                i, j, k, ext = _seq(seq)
                return gen_from_q(q, i, j, k, ext)
            ops["euler.from_quat"] = lambda q, seq: per_item(from_quat_one, {"q": (4,)}, (3,))(q=q, seq=seq)
        return ops
