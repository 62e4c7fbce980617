"""scipy.spatial.transform.Rotation (and Slerp) as a cgconform target.

jax.scipy.spatial.transform copies scipy's API, so the op table lives in ``RotationAPI`` and both
adapters use it: scipy on numpy arrays, jax (crosscheck/adapters/jax_rotation.py) on jax arrays.
The mapping at the edge: quaternions are scalar last [x, y, z, w] (scalar_first only from scipy
1.14, and never in jax's from_quat), everything else is already cgconform's (active rotations,
column vectors, upper case intrinsic / lower case extrinsic Euler names, radians).

scipy's API variant ``single`` (Target.variants; the target ``scipy[single]``): the same ops, but
each item given to scipy alone, as 1-D input (a single Rotation from a (4,) quaternion, a (3, 3)
matrix, a (3,) rotation vector, a float angle) and looped over the batch, where the base hands
scipy the whole batch as one stack."""
from __future__ import annotations

import itertools

import numpy as np

from . import Adapter, in_input_dtype, keywords, lookup, per_item, unit_only, wxyz_to_xyzw, xyzw_to_wxyz


def _version_tuple(version: str) -> tuple:
    """'1.11.0rc1' -> (1, 11, 0): the numeric release parts, for version gates."""
    parts = []
    for p in str(version).split("."):
        digits = "".join(itertools.takewhile(str.isdigit, p))
        if not digits:
            break
        parts.append(int(digits))
    return tuple(parts)


def _accepts(fn, keyword: str) -> bool:
    """Whether ``fn`` takes ``keyword`` (scipy < 1.14 has no scalar_first; cython methods may
    have no signature, in which case we reorder ourselves)."""
    return keyword in keywords(fn)


class RotationAPI:
    """The spec IDs of a scipy-like Rotation/Slerp module (``self.module``), on array namespace
    ``self.xp``. Batch dimensions are flattened to one (scipy before 1.17 takes only 1-D stacks
    of rotations) and restored on the answer."""

    xp = np

    def _setup_names(self):
        R = self.module.Rotation
        self.R = R
        # names across versions: as_dcm/from_dcm before scipy 1.4 (removed in 1.6)
        self._from_matrix = lookup(R, "from_matrix", "from_dcm", required=True)
        self._as_matrix = lookup(R, "as_matrix", "as_dcm", required=True)
        self._from_quat_scalar_first = _accepts(R.from_quat, "scalar_first")
        self._as_quat_scalar_first = _accepts(R.as_quat, "scalar_first")
        # scipy: Slerp(times, rotations); jax: Slerp.init(times, rotations)
        slerp = self.module.Slerp
        self._make_slerp = lookup(slerp, "init") or slerp

    # --- the edge --------------------------------------------------------------------------------

    def _flat(self, fn, out_core, **arrays):
        """fn on the inputs broadcast over their batch dims and flattened to (N, core...);
        ``arrays`` maps name -> (array, core ndim)."""
        xp = self.xp
        if getattr(self, "one_at_a_time", False):  # the variant "single": one item, unbatched, per call
            cores = {name: a.shape[a.ndim - k:] for name, (a, k) in arrays.items()}
            # np.array: a writable copy of each item (per_item's are read-only views; see below)
            return per_item(lambda **kw: fn(**{k: np.array(v) for k, v in kw.items()}), cores, out_core)(
                **{name: a for name, (a, _) in arrays.items()})
        batch = np.broadcast_shapes(*(a.shape[:a.ndim - k] for a, k in arrays.values()))
        n = int(np.prod(batch, dtype=np.int64))
        flat = {}
        for name, (a, k) in arrays.items():
            core = a.shape[a.ndim - k:]
            b = xp.broadcast_to(a, batch + core)
            if xp is np:
                # broadcast_to gives a read-only view, which scipy's cython apply/from_rotvec reject
                # ("buffer source array is read-only"; noted in the findings): a writable copy
                b = np.array(b)
            flat[name] = xp.reshape(b, (n,) + core)
        out = fn(**flat)
        return xp.reshape(out, batch + tuple(out_core))

    def _rot(self, q):
        """A Rotation from cgconform's [w, x, y, z] (the library normalises it: documented)."""
        if self._from_quat_scalar_first:
            return self.R.from_quat(q, scalar_first=True)
        return self.R.from_quat(wxyz_to_xyzw(q))

    def _quat(self, rot):
        """cgconform's [w, x, y, z] of a Rotation, as stored (no canonical sign asked for)."""
        if self._as_quat_scalar_first:
            return rot.as_quat(scalar_first=True)
        return xyzw_to_wxyz(rot.as_quat())

    def _pairs(self, fn, out_core, **arrays):
        """fn on one item at a time (for calls whose batch is not the library's: Slerp's keys,
        align_vectors' vector sets); overridden on jax with vmap."""
        cores = {k: a.shape[a.ndim - n:] for k, (a, n) in arrays.items()}
        return per_item(fn, cores, out_core)(**{k: a for k, (a, _) in arrays.items()})

    # --- the op table ----------------------------------------------------------------------------

    def rotation_ops(self) -> dict:
        self._setup_names()
        Rot = self.R
        xp = self.xp
        ops = {}

        def elementary(axis):
            # R_x(angle) etc: from_euler with a single axis (scipy's own elementary rotation)
            # (a float angle, one at a time, is a single Rotation)
            return lambda angle: self._flat(lambda angle: self._as_matrix(
                Rot.from_euler(axis, angle[:, None] if np.ndim(angle) else float(angle))), (3, 3), angle=(angle, 0))

        for axis in "xyz":
            ops[f"rotation.{axis}"] = elementary(axis)

        ops["quat.to_matrix"] = lambda q: self._flat(lambda q: self._as_matrix(self._rot(q)), (3, 3), q=(q, 1))
        ops["quat.from_matrix"] = lambda R: self._flat(lambda m: self._quat(self._from_matrix(m)), (4,), m=(R, 2))
        ops["rotvec.to_matrix"] = lambda r: self._flat(lambda r: self._as_matrix(Rot.from_rotvec(r)), (3, 3), r=(r, 1))
        ops["rotvec.to_quat"] = lambda r: self._flat(lambda r: self._quat(Rot.from_rotvec(r)), (4,), r=(r, 1))
        ops["rotvec.from_matrix"] = lambda R: self._flat(lambda m: self._from_matrix(m).as_rotvec(), (3,), m=(R, 2))
        ops["rotvec.from_quat"] = lambda q: self._flat(lambda q: self._rot(q).as_rotvec(), (3,), q=(q, 1))

        # Euler: the library names the 24 sequences as cgconform does ('XYZ' intrinsic, 'xyz' extrinsic)
        ops["euler.to_matrix"] = lambda angles, seq: self._flat(
            lambda a: self._as_matrix(Rot.from_euler(seq, a)), (3, 3), a=(angles, 1))
        ops["euler.to_quat"] = lambda angles, seq: self._flat(
            lambda a: self._quat(Rot.from_euler(seq, a)), (4,), a=(angles, 1))
        ops["euler.from_matrix"] = lambda R, seq: self._flat(
            lambda m: self._from_matrix(m).as_euler(seq), (3,), m=(R, 2))
        ops["euler.from_quat"] = lambda q, seq: self._flat(lambda q: self._rot(q).as_euler(seq), (3,), q=(q, 1))

        # composition of rotations is the Hamilton product of their (normalised) quaternions
        # (for unit quaternions only: the library has rotations, not the quaternion algebra)
        ops["quat.mul"] = unit_only(lambda p, q: self._flat(lambda p, q: self._quat(self._rot(p) * self._rot(q)),
                                                            (4,), p=(p, 1), q=(q, 1)), "p", "q")
        ops["quat.rotate"] = lambda q, v: self._flat(lambda q, v: self._rot(q).apply(v), (3,), q=(q, 1), v=(v, 1))
        # the rotation inverse: q* / |q| (= q^-1 for a unit q only). No quat.conjugate: the library
        # has no conjugate, and inv() acts on q / |q|, so it cannot stand for the exact q*
        ops["quat.inverse"] = unit_only(
            lambda q: self._flat(lambda q: self._quat(self._rot(q).inv()), (4,), q=(q, 1)), "q")

        def slerp_one(q1, q2, u):
            keys = self._rot(xp.stack([q1, q2]))
            times = xp.asarray([0.0, 1.0], dtype=q1.dtype)
            return self._quat(self._make_slerp(times, keys)(u))

        ops["quat.slerp"] = lambda q1, q2, u: self._pairs(slerp_one, (4,), q1=(q1, 1), q2=(q2, 1), u=(u, 0))
        return ops


_DOCS = "https://docs.scipy.org/doc/scipy/reference/generated/scipy.spatial.transform.Rotation."
# laws that fail by documented design (shared with jax, whose docs defer to scipy's): from_quat
# normalises every nonzero q ("Each quaternion will be normalized to unit norm"), so non-unit q
# are accepted and mul / inv() act on q / |q|. (as_euler's documented [-180, 180] outer range is
# accepted by the spec now; the Euler accuracy laws fail for the lock threshold, not documented.)
NORMALISES_Q = ("quat.to_matrix:rejects", "quat.rotate:rejects", "euler.from_quat:rejects",
                "rotvec.from_quat:rejects", "quat.slerp:rejects_q1", "quat.slerp:rejects_q2",
                "quat.mul:accuracy", "quat.mul:commutator", "quat.inverse:accuracy", "quat.inverse:inverse")


class ScipyRotation(RotationAPI, Adapter):
    name = "scipy"
    library = "scipy.spatial.transform"
    distribution = "scipy"
    docs = "https://docs.scipy.org/doc/scipy/reference/generated/scipy.spatial.transform.Rotation.html"
    conventions = {
        "quaternion": "Hamilton, scalar last [x, y, z, w] (scalar_first=True from 1.14); as_quat sign "
                      "as stored unless canonical=True",
        "rotations": "active (apply(v) = R v), column vectors; compose p * q = apply q then p",
        "euler": "'XYZ' upper case intrinsic, 'xyz' lower case extrinsic, all 24 (as cgconform); "
                 "gimbal lock: UserWarning, third angle set to 0; ranges: outer [-pi, pi], middle "
                 "[-pi/2, pi/2] (Tait-Bryan) or [0, pi]",
        "units": "radians (degrees=True optional)",
        "bad input": "from_quat normalises any nonzero q (zero norm: ValueError); from_matrix "
                     "orthogonalises a non-orthogonal matrix (nearest rotation); Slerp raises "
                     "ValueError for times outside the keys",
        "dtype": "numpy input is promoted to float64 (float32 not kept: array API support keeps "
                 "dtype only for non-numpy backends)",
    }
    # numpy arrays are always promoted to float64 (scipy/spatial/transform/_rotation.py _promote)
    dtypes = ("float64",)
    # what the policy laws judge (properties/policies.py): from_quat, "Each quaternion will be normalized to
    # unit norm" (_DOCS + "from_quat.html"); from_matrix, "If the input is not orthogonal, an approximation is
    # created by orthogonalizing the input matrix using the method described in [2]", [2] the orthogonal
    # Procrustes problem: the nearest rotation, the polar factor (_DOCS + "from_matrix.html", 1.17's docstring)
    bad_input_policy = {"quaternion": "normalises", "rotation matrix": "projects"}
    # from_matrix also orthogonalises a non-orthogonal matrix ("an approximation is created by
    # orthogonalizing the input matrix")
    documented = {
        **{law: _DOCS + "from_quat.html" for law in NORMALISES_Q},
        **{law: _DOCS + "from_matrix.html" for law in (
            "quat.from_matrix:rejects", "euler.from_matrix:rejects", "rotvec.from_matrix:rejects")},
    }

    def ops(self):
        ops = self.rotation_ops()
        R = self.R
        # a single pair is align_vectors' documented minimal-rotation special case only from scipy
        # 1.11 on; before that it is Kabsch on one pair (a warning, and not the minimal rotation):
        # the op is left out there
        align = lookup(R, "align_vectors") if _version_tuple(self.version) >= (1, 11) else None

        def align_one(a, b):
            # align_vectors(x, y) is the rotation taking y onto x: so (b, a) takes a onto b
            return np.reshape(self._as_matrix(align(b[None, :], a[None, :])[0]), (3, 3))

        if align is not None:
            ops["rotation.align"] = lambda a, b: self._pairs(align_one, (3, 3), a=(a, 1), b=(b, 1))

        # answers in the input's float dtype (scipy computes in float64)
        return {fid: in_input_dtype(fn) for fid, fn in ops.items()}

    def variants(self):
        """``single``: every op with each item given to scipy alone (``one_at_a_time``), on a copy
        of this adapter (the base's ops keep the stack)."""
        import copy

        single = copy.copy(self)
        single.one_at_a_time = True
        single._ops_cache = single._variants_cache = None
        return {"single": single.ops()}
