"""Planted bugs of chapter 4 (transforms): the seed's literal matrices and labels, row-vector and
passive conventions, reversed composition, inverses that do not check what they assume, and a
matrix lerp that re-orthonormalises behind the caller's back."""
from __future__ import annotations

import numpy as np

from cgconform.impl import IMPLS
from cgconform.impl import transforms as T

from . import Planted
from .generic import float32_inside, matmul, nan_swallowed, xp_of

ROTATION_IDS = ("rotation.x", "rotation.y", "rotation.z", "transform.rotate_x", "transform.rotate_y",
                "transform.rotate_z", "rotation.2d")


def _t(M):
    return np.swapaxes(M, -1, -2)


def _embed(A3, t):
    M = np.zeros(A3.shape[:-2] + (4, 4), dtype=A3.dtype)
    M[..., :3, :3] = A3
    M[..., :3, 3] = t
    M[..., 3, 3] = 1
    return M


# --- homogeneous coordinates -----------------------------------------------------------------------

def _to_cartesian_times_w(P):
    return P[..., :3] * P[..., 3:4]  # multiplies where it should divide


def _to_cartesian_unchecked(P):
    return P[..., :3] / P[..., 3:4]  # W = 0 gives inf or NaN, and no error


def _from_cartesian_divides(p, w):
    return np.concatenate([p / w[..., None], w[..., None] + 0 * p[..., :1]], axis=-1)


def _from_cartesian_unchecked(p, w):
    return np.concatenate([p * w[..., None], w[..., None] + 0 * p[..., :1]], axis=-1)


# --- apply, compose, the elementary transforms ------------------------------------------------

def _apply_row_vector(M, P):
    return P @ M  # the row-vector convention: P M is M^T P


def _apply_seed_w_one(M, P):
    """The seed's translation equations, literally: X' = X + X_T (for W = 1 only), W' = 1."""
    xyz = matmul(M[..., :3, :3], P[..., :3, None])[..., 0] + M[..., :3, 3]  # (np.einsum's order is the CPU's)
    return np.concatenate([xyz, np.ones_like(xyz[..., :1])], axis=-1)


def _compose_reversed(A, B):
    return T.compose(B, A)  # "apply A first": the order of the operations, not of the matrices


def _translation_negated(t):
    return T.translation(-t)


def _scale_abs(s):
    return T.scale(np.abs(s))  # "scale factors are sizes": the reflection is lost


def _rotation_2d_degrees(angle):
    return T.rotation_2d(angle * (np.pi / 180))  # the seed's "by theta degrees", taken literally


def _scale_reciprocal(s):
    return T.scale(1 / s)


def _symmetry_from(signs):
    def fn(about):
        if about not in signs:
            raise T.DomainError("about", "unknown")
        return T.scale(np.array(signs[about], dtype=np.float64))

    return fn


# the seed's labels, literally: plane symmetries with two negative factors, axis symmetries with one
_SEED_PLANES = dict(T.S.SYMMETRY_SIGNS, xy=(-1, -1, 1), xz=(-1, 1, -1), yz=(1, -1, -1))
_SEED_AXES = dict(T.S.SYMMETRY_SIGNS, x=(-1, 1, 1), y=(1, -1, 1), z=(1, 1, -1))


def _symmetry_lenient(about):
    signs = T.S.SYMMETRY_SIGNS.get(about, (1, 1, 1))  # an unknown name gives the identity
    return T.scale(np.array(signs, dtype=np.float64))


def _shear_transposed(plane, sh):
    return _t(T.shear(plane, sh))  # the factors in the row: driven by the sheared coordinates


def _shear_lenient(plane, sh):
    return T.shear(plane if plane in T.S.SHEAR_PLANES else "yz", sh)


def _shear_tan(theta):
    H = T.shear_cot(theta).copy()
    H[..., 0, 1] = np.tan(theta)
    return H


def _shear_cot_unchecked(theta):
    H = T.shear_cot(np.where(theta == 0, 1.0, theta).astype(theta.dtype)).copy()
    H[..., 0, 1] = np.cos(theta) / np.sin(theta)
    return H


# --- rotations ------------------------------------------------------------------------------------

def _passive(fid):
    op = IMPLS[fid]
    return Planted(f"{fid}:passive", fid, lambda angle: _t(np.asarray(op(angle))),
                   ("%s:accuracy" % fid, "%s:right_hand_rule" % fid) + _extra(fid, "passive"),
                   "the transpose: the frame rotates instead of the point (passive), or row vectors")


def _scaled(fid):
    op = IMPLS[fid]

    def fn(angle):
        R = np.asarray(op(angle)).copy()
        n = 2 if fid == "rotation.2d" else 3
        R[..., :n, :n] *= 1 + 2.0 ** -40  # cos and sin from a table with a slightly wrong radius
        return R

    return Planted(f"{fid}:not_unit", fid, fn, ("%s:accuracy" % fid, "%s:orthonormal" % fid),
                   "entries off by 2^-40 relative (about 8000 ulps): orthonormal only to about 2e-12")


def _extra(fid, kind):
    extra = ()
    if kind == "passive" and fid.startswith("transform.rotate_"):
        extra += (f"{fid}:angle_addition",)
    if kind == "passive" and fid in ("transform.rotate_x", "transform.rotate_y"):
        extra += ("transform.compose:rotations_do_not_commute",)
    return extra


def _rotate_y_seed_first(angle):
    """The seed's first R_y, literally: [[c, 0, -s, 0], [0, 0, 0, 0], [s, 0, c, 0], [0, 0, 0, 1]]."""
    xp = xp_of(np.asarray(angle))
    c, s = xp.cos(angle), xp.sin(angle)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack([np.stack(r, -1) for r in ([c, z, -s, z], [z, z, z, z], [s, z, c, z], [z, z, z, o])], -2)


# --- about a point, inverses -------------------------------------------------------------------------

def _about_point_operations_order(M, p):
    """The seed's reading "the order of the matrices is the order of the operations": T(-p) M T(p)."""
    return T.compose(T.compose(T.translation(-p), M), T.translation(p))


def _about_point_no_return(M, p):
    return T.compose(M, T.translation(-p))  # moves p to the origin and transforms, never moves back


def _about_point_unchecked(M, p):
    return T.compose(T.compose(T.translation(p), M), T.translation(-p))  # fine for affine M only


def _invert_transpose(M):
    return _t(M)  # the inverse of a rotation, used for any matrix


def _invert_pinv(M):
    return np.linalg.pinv(M)  # a "robust" inverse: answers for singular M too


def _translation_inverse_noop(M):
    return M.copy()


def _translation_inverse_unchecked(M):
    return T.translation(-M[..., :3, 3])


def _scale_inverse_negates(M):
    return T.scale(-np.diagonal(M, axis1=-2, axis2=-1)[..., :3])


def _scale_inverse_unchecked(M):
    d = np.diagonal(M, axis1=-2, axis2=-1)[..., :3]
    with np.errstate(divide="ignore"):
        return T.scale(1 / d)


def _rotation_inverse_noop(M):
    return M.copy()


def _rotation_inverse_unchecked(M):
    return _t(M)


def _rigid_inverse_plus(M):
    Rt = _t(M[..., :3, :3])
    return _embed(Rt, np.einsum("...ij,...j->...i", Rt, M[..., :3, 3]))


def _rigid_inverse_no_transpose(M):
    R = M[..., :3, :3]
    return _embed(_t(R), -np.einsum("...ij,...j->...i", R, M[..., :3, 3]))


def _rigid_unchecked(M):
    Rt = _t(M[..., :3, :3])
    return _embed(Rt, -np.einsum("...ij,...j->...i", Rt, M[..., :3, 3]))


# --- instancing and keyframing ---------------------------------------------------------------------

def _instance_scale_after_rotation(s, R, t):
    return _embed(s[..., :, None] * R, t)  # diag(s) R: orients first, then scales along world axes


def _key_translation_difference(t0, t1, u):
    t = t0 + u[..., None] * (t1 - t0)  # the other lerp form: not exactly t1 at u = 1
    return T.translation(t)


def _key_translation_swapped(t0, t1, u):
    return T.translation(u[..., None] * t0 + (1 - u[..., None]) * t1)  # the keyframes the wrong way round


def _key_translation_unchecked(t0, t1, u):
    return T.translation((1 - u[..., None]) * t0 + u[..., None] * t1)


def _matrix_lerp_orthonormalised(R0, R1, u):
    """A "helpful" lerp that projects onto the rotations (the polar factor, by SVD)."""
    M = (1 - u[..., None, None]) * R0 + u[..., None, None] * R1
    U, _, Vt = np.linalg.svd(M)
    return U @ Vt


def _matrix_lerp_unchecked(R0, R1, u):
    return (1 - u[..., None, None]) * R0 + u[..., None, None] * R1


PLANTED = [
    Planted("to_cartesian_times_w", "homog.to_cartesian", _to_cartesian_times_w,
            ("homog.to_cartesian:accuracy", "homog.to_cartesian:seed_examples", "homog.to_cartesian:scale_invariance"),
            "multiplies by W instead of dividing", ("float32", "float64")),
    Planted("to_cartesian_unchecked", "homog.to_cartesian", _to_cartesian_unchecked, ("homog.to_cartesian:rejects",),
            "divides by W = 0 (inf or NaN, no error): a vector taken for a point"),
    nan_swallowed("homog.to_cartesian"),
    Planted("from_cartesian_divides", "homog.from_cartesian", _from_cartesian_divides,
            ("homog.from_cartesian:accuracy", "homog.from_cartesian:seed_examples", "homog.from_cartesian:round_trip"),
            "divides by w where it should multiply"),
    Planted("from_cartesian_unchecked", "homog.from_cartesian", _from_cartesian_unchecked,
            ("homog.from_cartesian:rejects",), "w = 0 accepted: a vector made out of a point"),
    nan_swallowed("homog.from_cartesian"),
    Planted("apply_row_vector", "transform.apply", _apply_row_vector,
            ("transform.apply:accuracy", "transform.apply:translation_moves_points_not_vectors"),
            "P M for a column-vector matrix (the row-vector convention): a translation moves vectors"),
    Planted("apply_seed_w_one", "transform.apply", _apply_seed_w_one,
            ("transform.apply:accuracy", "transform.apply:translation_moves_points_not_vectors"),
            "the seed's X' = X + X_T, W' = 1: right for W = 1 only, and it moves vectors",
            erratum="seed-translation-w-one"),
    nan_swallowed("transform.apply"),
    Planted("compose_reversed", "transform.compose", _compose_reversed,
            ("transform.compose:accuracy", "transform.compose:applies_in_order",
             "transform.compose:rotations_do_not_commute"),
            "B A for compose(A, B): matrices in the order of the operations"),
    float32_inside("transform.compose", ("transform.compose:accuracy", "transform.compose:associative")),
    nan_swallowed("transform.compose"),
    Planted("translation_negated", "transform.translation", _translation_negated,
            ("transform.translation:accuracy", "transform.translation:group"), "T(-t): the inverse"),
    nan_swallowed("transform.translation"),
    Planted("scale_reciprocal", "transform.scale", _scale_reciprocal,
            ("transform.scale:accuracy", "transform.scale:group"), "S(1/s): the inverse"),
    Planted("scale_abs", "transform.scale", _scale_abs,
            ("transform.scale:accuracy", "transform.scale:determinant"), "S(|s|): negative factors dropped"),
    nan_swallowed("transform.scale"),
    Planted("symmetry_seed_plane_labels", "transform.symmetry", _symmetry_from(_SEED_PLANES),
            ("transform.symmetry:accuracy", "transform.symmetry:fixes_what_it_is_named_after"),
            "the seed's plane symmetries: S_X = S_Y = -1 for the plane xy (a half-turn about z)",
            erratum="seed-plane-symmetry-labels"),
    Planted("symmetry_seed_axis_labels", "transform.symmetry", _symmetry_from(_SEED_AXES),
            ("transform.symmetry:accuracy", "transform.symmetry:fixes_what_it_is_named_after"),
            "the seed's axis symmetries: S_X = -1 alone for the axis x (a reflection in the plane yz)",
            erratum="seed-axis-symmetry-labels"),
    Planted("symmetry_lenient", "transform.symmetry", _symmetry_lenient, ("transform.symmetry:rejects",),
            "an unknown name gives the identity instead of an error"),
    Planted("shear_transposed", "transform.shear", _shear_transposed,
            ("transform.shear:accuracy", "transform.shear:driving_coordinate_fixed"),
            "the factors in the row: x' = x + SH y + SH z for the shear 'yz'"),
    Planted("shear_lenient", "transform.shear", _shear_lenient, ("transform.shear:rejects",),
            "an unknown plane is taken as 'yz'"),
    nan_swallowed("transform.shear"),
    Planted("shear_tan", "transform.shear_cot", _shear_tan,
            ("transform.shear_cot:accuracy", "transform.shear_cot:angle"), "tan(theta) for cot(theta)"),
    Planted("shear_cot_unchecked", "transform.shear_cot", _shear_cot_unchecked, ("transform.shear_cot:rejects",),
            "theta = 0 gives an infinite entry, no error"),
    nan_swallowed("transform.shear_cot"),
    *[p for fid in ROTATION_IDS for p in (_passive(fid), _scaled(fid), nan_swallowed(fid))],
    Planted("rotation_2d_degrees", "rotation.2d", _rotation_2d_degrees, ("rotation.2d:accuracy",),
            "the angle read in degrees", erratum="seed-rotation-degrees"),
    Planted("rotate_y_seed_first", "transform.rotate_y", _rotate_y_seed_first,
            ("transform.rotate_y:accuracy", "transform.rotate_y:orthonormal", "transform.rotate_y:right_hand_rule"),
            "the seed's first R_y: a 0 at (2, 2) and the signs of R_y(-a)", erratum="seed-rotation-y-first"),
    Planted("about_point_operations_order", "transform.about_point", _about_point_operations_order,
            ("transform.about_point:accuracy", "transform.about_point:seed_examples",
             "transform.about_point:fixed_point"),
            "T(-p) M T(p): the matrices written in the order of the operations", erratum="seed-compose-order"),
    Planted("about_point_no_return", "transform.about_point", _about_point_no_return,
            ("transform.about_point:accuracy", "transform.about_point:fixed_point"), "M T(-p): never moves back"),
    Planted("about_point_unchecked", "transform.about_point", _about_point_unchecked,
            ("transform.about_point:rejects",), "a projective M accepted: p is then not fixed"),
    nan_swallowed("transform.about_point"),
    Planted("invert_transpose", "transform.invert", _invert_transpose,
            ("transform.invert:accuracy", "transform.invert:inverse"), "M^T: right for rotations only"),
    float32_inside("transform.invert", ("transform.invert:accuracy", "transform.invert:inverse")),
    Planted("invert_pinv", "transform.invert", _invert_pinv, ("transform.invert:rejects",),
            "the pseudo-inverse: a silent answer for a singular M"),
    nan_swallowed("transform.invert"),
    Planted("translation_inverse_noop", "transform.translation_inverse", _translation_inverse_noop,
            ("transform.translation_inverse:accuracy", "transform.translation_inverse:matches_general"),
            "returns T(t) itself"),
    Planted("translation_inverse_unchecked", "transform.translation_inverse", _translation_inverse_unchecked,
            ("transform.translation_inverse:rejects",), "any M taken for a translation: its block is dropped"),
    nan_swallowed("transform.translation_inverse"),
    Planted("scale_inverse_negates", "transform.scale_inverse", _scale_inverse_negates,
            ("transform.scale_inverse:accuracy", "transform.scale_inverse:matches_general"), "S(-s) for S(1/s)"),
    Planted("scale_inverse_unchecked", "transform.scale_inverse", _scale_inverse_unchecked,
            ("transform.scale_inverse:rejects",), "reads the diagonal of any M"),
    nan_swallowed("transform.scale_inverse"),
    Planted("rotation_inverse_noop", "transform.rotation_inverse", _rotation_inverse_noop,
            ("transform.rotation_inverse:accuracy", "transform.rotation_inverse:matches_general"), "returns R"),
    Planted("rotation_inverse_unchecked", "transform.rotation_inverse", _rotation_inverse_unchecked,
            ("transform.rotation_inverse:rejects",), "transposes anything: the inverse only of orthonormal R"),
    nan_swallowed("transform.rotation_inverse"),
    Planted("rigid_inverse_plus", "transform.rigid_inverse", _rigid_inverse_plus,
            ("transform.rigid_inverse:accuracy", "transform.rigid_inverse:matches_general"), "+R^T t for -R^T t"),
    Planted("rigid_inverse_no_transpose", "transform.rigid_inverse", _rigid_inverse_no_transpose,
            ("transform.rigid_inverse:accuracy", "transform.rigid_inverse:matches_general"), "-R t for -R^T t"),
    Planted("rigid_inverse_unchecked", "transform.rigid_inverse", _rigid_unchecked,
            ("transform.rigid_inverse:rejects",),
            "any M taken for a rigid transform"),
    nan_swallowed("transform.rigid_inverse"),
    Planted("instance_scale_after_rotation", "transform.instance", _instance_scale_after_rotation,
            ("transform.instance:accuracy", "transform.instance:scale_orient_locate"),
            "diag(s) R: orients first, then scales along the world's axes"),
    nan_swallowed("transform.instance"),
    Planted("key_translation_difference", "keyframe.translation", _key_translation_difference,
            ("keyframe.translation:endpoints_and_translations",), "t0 + u (t1 - t0): not exactly t1 at u = 1"),
    Planted("key_translation_swapped", "keyframe.translation", _key_translation_swapped,
            ("keyframe.translation:accuracy", "keyframe.translation:endpoints_and_translations"),
            "u t0 + (1 - u) t1: starts at the second keyframe"),
    Planted("key_translation_unchecked", "keyframe.translation", _key_translation_unchecked,
            ("keyframe.translation:rejects",), "u outside [0, 1] extrapolates without a word"),
    nan_swallowed("keyframe.translation"),
    Planted("matrix_lerp_orthonormalised", "keyframe.matrix_lerp", _matrix_lerp_orthonormalised,
            ("keyframe.matrix_lerp:accuracy", "keyframe.matrix_lerp:seed_examples",
             "keyframe.matrix_lerp:not_a_rotation"),
            "projects the lerp back onto the rotations (SVD): not the formula, and hides the seed's point"),
    Planted("matrix_lerp_unchecked", "keyframe.matrix_lerp", _matrix_lerp_unchecked, ("keyframe.matrix_lerp:rejects",),
            "u outside [0, 1] accepted"),
    nan_swallowed("keyframe.matrix_lerp"),
]
