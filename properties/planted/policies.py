"""Planted bugs for the policy laws (properties/policies.py): targets that declare a bad-input policy
(normalises: q / |q|; projects: the orthogonal polar factor) and implement another projection.

- w rebuilt from the vector part: v / |q| kept, w = sqrt(1 - |v / |q||^2) (a unit quaternion, so
  impl accepts it, but w's sign is lost: for w < 0 another rotation);
- divided by |q|^2 instead of |q|, then the (unit-only) matrix formula applied to it;
- rows orthonormalised in order (Gram-Schmidt, twice for orthogonality to rounding) instead of the
  polar factor: a rotation, but not the nearest one unless M's non-orthogonality is symmetric.

Each then runs impl on the projected input, and declares the policy it breaks."""
from __future__ import annotations

import numpy as np

from cgconform.impl import IMPLS
from cgconform.properties.policies import MATRIX_IDS, QUAT_IDS, policy_args

from . import Planted

NORMALISES = (("quaternion", "normalises"),)
PROJECTS = (("rotation matrix", "projects"),)


def _w_rebuilt(q):
    q = np.asarray(q)
    v = q[..., 1:] / np.sqrt(np.sum(q * q, axis=-1, keepdims=True))
    w = np.sqrt(np.maximum(0, 1 - np.sum(v * v, axis=-1, keepdims=True)))
    return np.concatenate([w, v], axis=-1).astype(q.dtype)


def _gram_schmidt(M):
    """The rows of M orthonormalised in order (modified Gram-Schmidt, run twice)."""
    M = np.array(M, copy=True)
    for _ in range(2):
        for i in range(3):
            for j in range(i):
                M[..., i, :] -= np.sum(M[..., i, :] * M[..., j, :], axis=-1, keepdims=True) * M[..., j, :]
            M[..., i, :] /= np.sqrt(np.sum(M[..., i, :] * M[..., i, :], axis=-1, keepdims=True))
    return M


def _projected_then_impl(fid, project, kind):
    """impl's fid on the inputs of ``kind`` passed through ``project`` first."""
    names = {a.name for a in policy_args(fid) if a.kind == kind}
    fn = IMPLS[fid]

    def op(**kw):
        return np.asarray(fn(**{k: project(v) if k in names else v for k, v in kw.items()}))

    return op


def _to_matrix_by_norm_squared(q):
    """q / |q|^2 (the wrong power), then the unit quaternion's matrix formula on it as it is."""
    q = np.asarray(q)
    w, x, y, z = np.moveaxis(q / np.sum(q * q, axis=-1, keepdims=True), -1, 0)
    R = np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                  np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                  np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)
    return R.astype(q.dtype)


def _name(fid):
    return fid.replace(".", "_")


PLANTED = [
    Planted(f"{_name(fid)}_policy_w_rebuilt", fid, _projected_then_impl(fid, _w_rebuilt, "unit_quaternion"),
            (f"{fid}:policy",), "declares it normalises q, but keeps v / |q| and rebuilds w = sqrt(1 - |v|^2): "
            "w's sign is lost (another rotation for w < 0)", dtypes=("float64", "float32"), policy=NORMALISES)
    for fid in QUAT_IDS
] + [
    Planted("quat_to_matrix_policy_norm_squared", "quat.to_matrix", _to_matrix_by_norm_squared,
            ("quat.to_matrix:policy",), "declares it normalises q, but divides by |q|^2, then applies the unit "
            "formula", dtypes=("float64", "float32"), policy=NORMALISES),
] + [
    Planted(f"{_name(fid)}_policy_gram_schmidt", fid, _projected_then_impl(fid, _gram_schmidt, "rotation"),
            (f"{fid}:policy",), "declares it projects R onto the nearest rotation (the polar factor), but "
            "orthonormalises its rows in order (Gram-Schmidt)", dtypes=("float64", "float32"), policy=PROJECTS)
    for fid in MATRIX_IDS
]
