"""Planted bugs for the commuting diagrams of the rotation conversions (properties/conversions.py):
one conversion out of five representations each, wrong in a way users meet (a passive sign, a
missing half angle, the reversed product order, an intrinsic sequence read as extrinsic). Each is
caught by the diagrams from its start representation, without any law about that ID alone."""
from __future__ import annotations

import numpy as np

from cgconform import impl as I

from . import Planted


def _rotvec_from_matrix_passive(R):
    """The log map of R^T: the frame's rotation, not the vector's."""
    return -np.asarray(I.rotvec_from_matrix(R))


def _euler_from_quat_extrinsic(q, seq):
    """An intrinsic sequence's angles computed as if it were extrinsic (the two conventions mixed)."""
    return np.asarray(I.euler_from_quat(q, seq.swapcase()))


def _rotvec_to_quat_full_angle(r):
    """[cos |r|, sin |r| r^]: the half angle forgotten (the quaternion of twice the rotation)."""
    r = np.asarray(r)
    t = np.linalg.norm(r, axis=-1)
    a = np.where(t[..., None] > 0, r / np.where(t > 0, t, 1)[..., None], np.array([1.0, 0, 0], dtype=r.dtype))
    return np.asarray(I.quat_from_axis_angle(a.astype(r.dtype), (2 * t).astype(r.dtype)))


def _from_axis_angle_passive(axis, angle):
    """[cos(t/2), -sin(t/2) a]: the conjugate, the passive rotation."""
    q = np.asarray(I.quat_from_axis_angle(axis, angle)).copy()
    q[..., 1:] *= -1
    return q


def _euler_to_quat_reversed(angles, seq):
    """The three axis quaternions multiplied in the reverse order (q_z(c) q_y(b) q_x(a) for 'XYZ')."""
    return np.asarray(I.euler_to_quat(angles, seq.swapcase()))


PLANTED = [
    Planted("diagram_rotvec_from_matrix_passive", "rotvec.from_matrix", _rotvec_from_matrix_passive,
            ("quat.from_matrix:commutes_from_matrix",), _rotvec_from_matrix_passive.__doc__,
            ("float32", "float64")),
    Planted("diagram_euler_from_quat_extrinsic", "euler.from_quat", _euler_from_quat_extrinsic,
            ("quat.to_matrix:commutes_from_quat",), _euler_from_quat_extrinsic.__doc__),
    Planted("diagram_rotvec_to_quat_full_angle", "rotvec.to_quat", _rotvec_to_quat_full_angle,
            ("rotvec.to_matrix:commutes_from_rotvec",), _rotvec_to_quat_full_angle.__doc__),
    Planted("diagram_from_axis_angle_passive", "quat.from_axis_angle", _from_axis_angle_passive,
            ("axis_angle.to_matrix:commutes_from_axis_angle",), _from_axis_angle_passive.__doc__),
    Planted("diagram_euler_to_quat_reversed", "euler.to_quat", _euler_to_quat_reversed,
            ("euler.to_matrix:commutes_from_euler",), _euler_to_quat_reversed.__doc__,
            ("float32", "float64")),
]
