"""Planted bugs of chapter 7 (axis-angle and the rotation vector): 1 - cos t computed as such, the
transposed (passive) Rodrigues, the wrong sign of K^2, the seed's [0, pi] read as a clamp on the
angle, sin t / t and atan2(n, w) / n without their series (0/0 at the identity), unscaled norms,
acos-based angles, the missing w >= 0 choice, the seed's interpolation transcribed literally
(acos, unnormalised B, B = 0/0 for parallel axes), the 1 + a.b formula of the rotation between two
directions, unchecked and silently normalised inputs."""
from __future__ import annotations

import numpy as np

from cgconform.impl import axis_angle as A
from cgconform.impl import quaternions as Q

from . import Planted
from .generic import nan_swallowed, xp_of


def _skew(a):
    z = np.zeros_like(a[..., 0])
    return np.stack([np.stack([z, -a[..., 2], a[..., 1]], -1), np.stack([a[..., 2], z, -a[..., 0]], -1),
                     np.stack([-a[..., 1], a[..., 0], z], -1)], -2)


def _rod(a, S, V, sign=1.0, eye=True):
    K = _skew(a)
    R = S[..., None, None] * K + sign * V[..., None, None] * (K @ K)
    return (R + np.eye(3, dtype=a.dtype)) if eye else R


def _T(M):
    return np.swapaxes(np.asarray(M), -1, -2)


# --- axis_angle.to_matrix -------------------------------------------------------------------------

def _tm_one_minus_cos(axis, angle):
    return _rod(axis, np.sin(angle), 1 - np.cos(angle)).astype(axis.dtype)  # all of V's digits lost near 0


def _tm_transposed(axis, angle):
    return _T(A.axis_angle_to_matrix(axis, angle))  # the passive rotation, R(-t)


def _tm_minus_K2(axis, angle):
    return _rod(axis, np.sin(angle), 2 * np.sin(angle / 2) ** 2, sign=-1.0).astype(axis.dtype)


def _tm_no_identity(axis, angle):
    return _rod(axis, np.sin(angle), 2 * np.sin(angle / 2) ** 2, eye=False).astype(axis.dtype)


def _tm_range_clamped(axis, angle):
    """The seed's 'magnitude ... in the range [0, pi]' read as a rule on the input: the angle clamped."""
    return np.asarray(A.axis_angle_to_matrix(axis, np.clip(angle, 0, np.pi).astype(angle.dtype)))


def _tm_normalises(axis, angle):
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    a = (axis / np.where(n == 0, 1, n)).astype(axis.dtype)
    return np.asarray(A.axis_angle_to_matrix(a, angle))


# --- from a matrix --------------------------------------------------------------------------------

def _vee(R):
    return np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], -1)


def _acos_parts(R):
    """theta = acos((tr R - 1)/2), a = vee(R - R^T) / (2 sin theta): sqrt(u) near 0, no axis at pi."""
    th = np.arccos(np.clip((np.trace(R, axis1=-2, axis2=-1) - 1) / 2, -1, 1))
    a = _vee(R) / (2 * np.sin(th))[..., None]
    return th, a


def _fm_acos(R):
    th, a = _acos_parts(R)
    return np.concatenate([th[..., None], a], -1).astype(R.dtype)


def _fm_no_sign_fix(R):
    q = np.asarray(Q.quat_from_matrix(R))
    v = q[..., 1:]
    n = np.linalg.norm(v, axis=-1)
    th = 2 * np.arctan2(n, q[..., 0])  # w kept signed: theta in (pi, 2 pi] for w < 0
    ex = np.broadcast_to(np.array([1.0, 0.0, 0.0]), v.shape)  # the defined axis where v = 0, as impl
    a = np.where((n == 0)[..., None], ex, v / np.where(n == 0, 1, n)[..., None])
    return np.concatenate([th[..., None], a], -1).astype(R.dtype)


def _unchecked(core):
    """impl's arithmetic without its checks: a reflection or a scaled matrix silently gets an answer."""
    def fn(R):
        out = core(xp_of(R), R)[0]
        return np.asarray(out)

    return fn


def _rv_fm_acos(R):
    th, a = _acos_parts(R)
    return (th[..., None] * a).astype(R.dtype)


def _rv_fm_transposed(R):
    return np.asarray(A.rotvec_from_matrix(_T(R)))  # -r: the seed's row-vector matrix read back


def _rv_fm_mild_then_wrong_at_half_turns(R):
    """200 u |r| too long everywhere (a few times the bound: the bound is relative near the identity),
    and another half-turn (the axis' components rotated) wherever tr R = -1."""
    r = np.asarray(A.rotvec_from_matrix(R))
    u = np.finfo(r.dtype).eps / 2
    r = (r * (1 + 200 * u)).astype(r.dtype)
    half = np.trace(R, axis1=-2, axis2=-1) <= -1 + 1e-9
    return np.where(half[..., None], r[..., [1, 2, 0]], r)


def _rv_fm_snaps_small(R):
    """impl's r, but 0 below |r| = 1e-14 ('no rotation'): within the old absolute bound (2.3e-14)."""
    r = np.asarray(A.rotvec_from_matrix(R))
    return np.where((np.linalg.norm(r.astype(np.float64), axis=-1) < 1e-14)[..., None], 0 * r, r)


def _fm_snaps_small(R):
    """impl's axis and angle, but the identity's [0, e_x] below theta = 1e-14."""
    aa = np.asarray(A.axis_angle_from_matrix(R))
    ident = np.zeros_like(aa)
    ident[..., 1] = 1
    return np.where((aa[..., :1] < 1e-14), ident, aa)


# --- rotation vectors -----------------------------------------------------------------------------

def _rv_tm_no_series(r):
    t = np.linalg.norm(r, axis=-1)
    return _rod(r / t[..., None], np.sin(t), 2 * np.sin(t / 2) ** 2).astype(r.dtype)  # 0/0 at r = 0


def _rv_tm_unscaled(r):
    """impl's series near 0 kept, but |r| = sqrt(r . r) unscaled: r . r overflows for huge r (inf, then NaN)."""
    t2 = np.sum(r * r, axis=-1)
    small = t2 < np.sqrt(np.finfo(r.dtype).eps / 2)
    t = np.sqrt(np.where(small, 1, t2))
    a = np.where(small[..., None], r, r / t[..., None])
    Sv = np.where(small, 1 - t2 / 6 + t2 * t2 / 120, np.sin(t))
    Vv = np.where(small, 0.5 - t2 / 24 + t2 * t2 / 720, 2 * np.sin(t / 2) ** 2)
    return _rod(a, Sv, Vv).astype(r.dtype)


def _rv_tm_transposed(r):
    return _T(A.rotvec_to_matrix(r))


def _rv_tq_full_angle(r):
    return np.asarray(A.rotvec_to_quat(2 * r))  # [cos t, sin t a]: the half angle forgotten


def _rv_tq_no_series(r):
    t = np.linalg.norm(r, axis=-1)
    return np.concatenate([np.cos(t / 2)[..., None], (np.sin(t / 2) / t)[..., None] * r], -1).astype(r.dtype)


def _fq_parts(q):
    w, v = q[..., 0], q[..., 1:]
    return w, v, np.linalg.norm(v, axis=-1)


def _rv_fq_no_sign_fix(q):
    w, v, n = _fq_parts(q)
    return (2 * np.arctan2(n, w) / np.where(n == 0, 1, n))[..., None] * v


def _rv_fq_acos(q):
    q = np.where(q[..., :1] < 0, -q, q)
    w, v, n = _fq_parts(q)
    return (2 * np.arccos(np.clip(w, -1, 1)) / np.where(n == 0, 1, n))[..., None] * v


def _rv_fq_half(q):
    return np.asarray(A.rotvec_from_quat(q)) / 2  # atan2 without its factor 2


def _rv_fq_no_series(q):
    q = np.where(q[..., :1] < 0, -q, q)
    w, v, n = _fq_parts(q)
    return (2 * np.arctan2(n, w) / n)[..., None] * v  # 0/0 at the identity


def _rv_fq_unchecked(q):
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    return np.asarray(A.rotvec_from_quat((q / np.where(n == 0, 1, n)).astype(q.dtype)))


def _ta_half(q):
    out = np.asarray(A.quat_to_axis_angle(q)).copy()
    out[..., 0] /= 2
    return out


def _ta_nan_axis(q):
    q = np.where(q[..., :1] < 0, -q, q)
    w, v, n = _fq_parts(q)
    return np.concatenate([(2 * np.arctan2(n, w))[..., None], v / n[..., None]], -1)


def _ta_unchecked(q):
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    return np.asarray(A.quat_to_axis_angle((q / np.where(n == 0, 1, n)).astype(q.dtype)))


# --- axis_angle.interpolate -----------------------------------------------------------------------

def _interp_with(a1, theta1, a2, theta2, k, phi=None, B_unit=True, guard=True, reverse=False):
    xp = xp_of(a1)
    c = np.cross(a1, a2)
    n = np.linalg.norm(c, axis=-1)
    d = np.sum(a1 * a2, axis=-1)
    if phi is None:
        phi = xp.atan2(n, d)
    if guard:
        B = np.asarray(A.defined_perpendicular(xp, a1))
        B = np.where((n > 0)[..., None], c / np.where(n > 0, n, 1)[..., None], B)
    else:
        B = c / n[..., None]
    kp = k * phi
    if B_unit:
        Ak = xp.cos(kp)[..., None] * a1 + xp.sin(kp)[..., None] * np.cross(B, a1)
    else:  # Rodrigues about the unnormalised B = a1 x a2, literally
        Ak = a1 + xp.sin(kp)[..., None] * np.cross(c, a1) + (1 - xp.cos(kp))[..., None] * np.cross(c, np.cross(c, a1))
    tk = (k * theta1 + (1 - k) * theta2) if reverse else ((1 - k) * theta1 + k * theta2)
    tk = np.broadcast_to(tk, Ak.shape[:-1])
    return np.concatenate([tk[..., None], Ak], -1).astype(a1.dtype)


def _ip_seed_acos(a1, theta1, a2, theta2, k):
    d = np.sum(a1 * a2, axis=-1) / (np.linalg.norm(a1, axis=-1) * np.linalg.norm(a2, axis=-1))
    return _interp_with(a1, theta1, a2, theta2, k, phi=xp_of(a1).acos(d))  # the seed's cos^-1 (NaN past +-1)


def _ip_seed_unnormalised(a1, theta1, a2, theta2, k):
    return _interp_with(a1, theta1, a2, theta2, k, B_unit=False)


def _ip_zero_B(a1, theta1, a2, theta2, k):
    return _interp_with(a1, theta1, a2, theta2, k, guard=False)


def _ip_theta_reversed(a1, theta1, a2, theta2, k):
    return _interp_with(a1, theta1, a2, theta2, k, reverse=True)


def _ip_lerp_axes(a1, theta1, a2, theta2, k):
    Ak = (1 - k)[..., None] * a1 + k[..., None] * a2 if np.ndim(k) else (1 - k) * a1 + k * a2
    tk = np.broadcast_to((1 - k) * theta1 + k * theta2, Ak.shape[:-1])
    return np.concatenate([tk[..., None], Ak], -1).astype(a1.dtype)


class _plain_cross:
    """impl with its exact-product cross product replaced by the plain one (a_j b_k - a_k b_j rounded: u |a||b|
    absolute, all of the direction of a x b lost near antiparallel, so B leaves the plane normal to a)."""

    def __enter__(self):
        self.saved = A.cross_accurate
        A.cross_accurate = lambda xp, a, b: A.plain_cross(xp, a, b)

    def __exit__(self, *exc):
        A.cross_accurate = self.saved


def _ip_plain_cross(a1, theta1, a2, theta2, k):
    with _plain_cross():
        return np.asarray(A.axis_angle_interpolate(a1, theta1, a2, theta2, k))


def _ip_unchecked(a1, theta1, a2, theta2, k):
    return _interp_with(a1, theta1, a2, theta2, k)


# --- rotation.align -------------------------------------------------------------------------------

def _units(a, b):
    return a / np.linalg.norm(a, axis=-1, keepdims=True), b / np.linalg.norm(b, axis=-1, keepdims=True)


def _al_one_plus_d(a, b):
    ah, bh = _units(a, b)
    c = np.cross(ah, bh)
    d = np.sum(ah * bh, axis=-1)
    K = _skew(c)
    return (np.eye(3) + K + (K @ K) / (1 + d)[..., None, None]).astype(a.dtype)  # 1 + d ~ 0 near antiparallel


def _al_plain_cross(a, b):
    with _plain_cross():
        return np.asarray(A.rotation_align(a, b))


def _al_transposed(a, b):
    return _T(A.rotation_align(a, b))  # takes b to a


def _al_bisector(a, b):
    ah, bh = _units(a, b)
    m = ah + bh
    m = m / np.linalg.norm(m, axis=-1, keepdims=True)
    return (2 * m[..., :, None] * m[..., None, :] - np.eye(3)).astype(a.dtype)  # a half-turn: not the smallest


def _al_zero_ok(a, b):
    za = np.all(a == 0, axis=-1, keepdims=True)
    zb = np.all(b == 0, axis=-1, keepdims=True)
    one = np.ones_like(a)
    out = np.asarray(A.rotation_align(np.where(za, one, a), np.where(zb, one, b)))
    return out  # a zero direction silently 'aligned' as if it were (1, 1, 1)


ID = "axis_angle.to_matrix"
FM = "axis_angle.from_matrix"
IP = "axis_angle.interpolate"

PLANTED = [
    # axis_angle.to_matrix
    Planted("aa_to_matrix_one_minus_cos", ID, _tm_one_minus_cos, (f"{ID}:accuracy",),
            "1 - cos t computed as such: every digit of (1 - cos t) K^2 is lost for small t"),
    Planted("aa_to_matrix_transposed", ID, _tm_transposed,
            (f"{ID}:accuracy", f"{ID}:matches_axis_rotations", f"{ID}:matches_quaternion"),
            "returns R^T: the passive (frame) rotation, R(-t)", ("float32", "float64")),
    Planted("aa_to_matrix_minus_K2", ID, _tm_minus_K2, (f"{ID}:accuracy", f"{ID}:orthonormal"),
            "I + sin t K - (1 - cos t) K^2: the sign of K^2 wrong (no rotation)"),
    Planted("aa_to_matrix_no_identity", ID, _tm_no_identity, (f"{ID}:accuracy", f"{ID}:seed_examples"),
            "sin t K + (1 - cos t) K^2: the identity forgotten"),
    Planted("aa_to_matrix_range_clamped", ID, _tm_range_clamped, (f"{ID}:accuracy", f"{ID}:two_pi_complement"),
            "clamps the angle to the seed's [0, pi]", erratum="seed-scaled-axis-range"),
    Planted("aa_to_matrix_normalises", ID, _tm_normalises, (f"{ID}:rejects",),
            "normalises the axis silently (a zero or non-unit axis is a caller's bug it hides)"),
    nan_swallowed(ID),
    # axis_angle.from_matrix
    Planted("aa_from_matrix_acos", FM, _fm_acos, (f"{FM}:accuracy", f"{FM}:seed_examples"),
            "theta = acos((tr R - 1)/2), a = vee(R - R^T) / (2 sin theta): sqrt(u) near 0, 0/0 at 0 and pi"),
    Planted("aa_from_matrix_no_sign_fix", FM, _fm_no_sign_fix, (f"{FM}:accuracy", f"{FM}:matches_quaternion"),
            "theta = 2 atan2(|v|, w) with w signed (the defined axis e_x kept): angles in (pi, 2 pi] "
            "where quat.from_matrix gives w < 0"),
    Planted("aa_from_matrix_snaps_small", FM, _fm_snaps_small, (f"{FM}:accuracy",),
            "the identity's [0, e_x] for every rotation below 1e-14 rad (an absolute bound passes it)"),
    Planted("aa_from_matrix_unchecked", FM, _unchecked(A.aa_from_matrix_core), (f"{FM}:rejects",),
            "no orthonormality or det check: a reflection gets an axis and an angle"),
    nan_swallowed(FM),
    # rotvec.to_matrix
    Planted("rotvec_to_matrix_no_series", "rotvec.to_matrix", _rv_tm_no_series,
            ("rotvec.to_matrix:accuracy", "rotvec.to_matrix:seed_examples"),
            "a = r / |r| with no series: 0/0 at r = 0"),
    Planted("rotvec_to_matrix_unscaled", "rotvec.to_matrix", _rv_tm_unscaled, ("rotvec.to_matrix:accuracy",),
            "impl's series kept, |r| = sqrt(r . r) unscaled: r . r overflows for huge r (NaN)"),
    Planted("rotvec_to_matrix_transposed", "rotvec.to_matrix", _rv_tm_transposed,
            ("rotvec.to_matrix:accuracy", "rotvec.to_matrix:matches_quaternion", "rotvec.to_matrix:round_trip",
             "rotvec.from_matrix:round_trip"),
            "returns R(r)^T = R(-r)", ("float32", "float64")),
    nan_swallowed("rotvec.to_matrix"),
    # rotvec.to_quat
    Planted("rotvec_to_quat_full_angle", "rotvec.to_quat", _rv_tq_full_angle,
            ("rotvec.to_quat:accuracy", "rotvec.to_quat:round_trip", "rotvec.to_matrix:matches_quaternion"),
            "[cos t, sin t a]: the half angle forgotten"),
    Planted("rotvec_to_quat_no_series", "rotvec.to_quat", _rv_tq_no_series,
            ("rotvec.to_quat:accuracy", "rotvec.to_quat:seed_examples"), "sin(t/2) / t with no series: 0/0 at r = 0"),
    nan_swallowed("rotvec.to_quat"),
    # rotvec.from_quat
    Planted("rotvec_from_quat_no_sign_fix", "rotvec.from_quat", _rv_fq_no_sign_fix,
            ("rotvec.from_quat:accuracy", "rotvec.from_quat:sign_invariant"),
            "no w >= 0 choice: -q gives a rotation vector of length 2 pi - theta"),
    Planted("rotvec_from_quat_acos", "rotvec.from_quat", _rv_fq_acos, ("rotvec.from_quat:accuracy",),
            "theta = 2 acos(w): sqrt(u) absolute near the identity"),
    Planted("rotvec_from_quat_half", "rotvec.from_quat", _rv_fq_half,
            ("rotvec.from_quat:accuracy", "rotvec.from_quat:round_trip", "rotvec.to_quat:round_trip"),
            "atan2(|v|, w) without the factor 2: half the angle"),
    Planted("rotvec_from_quat_no_series", "rotvec.from_quat", _rv_fq_no_series,
            ("rotvec.from_quat:accuracy", "rotvec.from_quat:seed_examples"),
            "2 atan2(n, w) / n with no series: 0/0 at the identity"),
    Planted("rotvec_from_quat_unchecked", "rotvec.from_quat", _rv_fq_unchecked, ("rotvec.from_quat:rejects",),
            "normalises q silently (the formula is scale-invariant, so a non-unit q passes unnoticed)"),
    nan_swallowed("rotvec.from_quat"),
    # quat.to_axis_angle
    Planted("to_axis_angle_half_angle", "quat.to_axis_angle", _ta_half,
            ("quat.to_axis_angle:accuracy", "quat.to_axis_angle:inverts_from_axis_angle"),
            "theta = atan2(|v|, |w|): the half angle of q returned as the angle"),
    Planted("to_axis_angle_nan_axis", "quat.to_axis_angle", _ta_nan_axis,
            ("quat.to_axis_angle:accuracy", "quat.to_axis_angle:seed_examples"),
            "a = v / |v| with no defined axis: NaN for the identity"),
    Planted("to_axis_angle_unchecked", "quat.to_axis_angle", _ta_unchecked, ("quat.to_axis_angle:rejects",),
            "normalises q silently"),
    nan_swallowed("quat.to_axis_angle"),
    # rotvec.from_matrix
    Planted("rotvec_from_matrix_acos", "rotvec.from_matrix", _rv_fm_acos,
            ("rotvec.from_matrix:accuracy", "rotvec.from_matrix:seed_examples"),
            "theta from acos((tr R - 1)/2), axis from the skew part / (2 sin theta)"),
    Planted("rotvec_from_matrix_transposed", "rotvec.from_matrix", _rv_fm_transposed,
            ("rotvec.from_matrix:accuracy", "rotvec.from_matrix:matches_quaternion", "rotvec.from_matrix:round_trip"),
            "reads R transposed: -r, the inverse rotation", ("float32", "float64")),
    Planted("rotvec_from_matrix_mild_then_wrong_at_half_turns", "rotvec.from_matrix",
            _rv_fm_mild_then_wrong_at_half_turns, ("rotvec.from_matrix:accuracy",),
            "a few times the bound everywhere and another rotation at half-turns: reported at a half-turn, "
            "as a wrong answer (tests/test_planted.py)"),
    Planted("rotvec_from_matrix_snaps_small", "rotvec.from_matrix", _rv_fm_snaps_small,
            ("rotvec.from_matrix:accuracy",), "0 for every rotation below 1e-14 rad (an absolute bound passes it)"),
    Planted("rotvec_from_matrix_unchecked", "rotvec.from_matrix", _unchecked(A.rv_from_matrix_core),
            ("rotvec.from_matrix:rejects",), "no orthonormality or det check"),
    nan_swallowed("rotvec.from_matrix"),
    # axis_angle.interpolate
    Planted("interpolate_seed_acos", IP, _ip_seed_acos, (f"{IP}:accuracy", f"{IP}:angle_fraction"),
            "the seed's phi = cos^-1(A1 . A2 / (|A1| |A2|)): sqrt(u) near parallel, NaN past 1",
            erratum="seed-axis-angle-acos"),
    Planted("interpolate_seed_unnormalised_B", IP, _ip_seed_unnormalised, (f"{IP}:accuracy", f"{IP}:endpoints"),
            "the seed's R_B with B = A1 x A2 as it is (|B| = sin phi): not a rotation",
            erratum="seed-interpolate-unnormalised-B"),
    Planted("interpolate_zero_B", IP, _ip_zero_B, (f"{IP}:accuracy",),
            "B = A1 x A2 / |A1 x A2| unguarded: 0/0 (NaN) for parallel axes", erratum="seed-interpolate-parallel"),
    Planted("interpolate_theta_reversed", IP, _ip_theta_reversed, (f"{IP}:accuracy", f"{IP}:endpoints"),
            "theta_k = k theta1 + (1 - k) theta2: the weights swapped"),
    Planted("interpolate_lerp_axes", IP, _ip_lerp_axes,
            (f"{IP}:accuracy", f"{IP}:unit_and_plane", f"{IP}:angle_fraction"),
            "A_k = (1 - k) A1 + k A2: the chord, not the great circle (not unit, wrong angle)"),
    Planted("interpolate_plain_cross", IP, _ip_plain_cross, (f"{IP}:unit_and_plane", f"{IP}:angle_fraction"),
            "impl with the plain cross product: near antiparallel B is rounding noise, not normal to A1, so A_k "
            "leaves the unit sphere and its angle from A1 is not k phi"),
    Planted("interpolate_unchecked", IP, _ip_unchecked, (f"{IP}:rejects", f"{IP}:rejects_a2", f"{IP}:rejects_k"),
            "no checks: non-unit axes and k outside [0, 1] silently interpolated"),
    nan_swallowed(IP),
    # rotation.align
    Planted("align_one_plus_d", "rotation.align", _al_one_plus_d, ("rotation.align:accuracy",),
            "I + [c]_x + [c]_x^2 / (1 + a . b): divides by ~0 near antiparallel (NaN at it)"),
    Planted("align_plain_cross", "rotation.align", _al_plain_cross, ("rotation.align:maps_a_to_b",),
            "impl with the plain cross product: near antiparallel the axis is rounding noise, not perpendicular "
            "to a, so R a^ misses b^ (a rotation by the right angle about the wrong axis)"),
    Planted("align_transposed", "rotation.align", _al_transposed,
            ("rotation.align:accuracy", "rotation.align:maps_a_to_b", "rotation.align:seed_examples"),
            "returns R^T: the rotation taking b to a", ("float32", "float64")),
    Planted("align_bisector", "rotation.align", _al_bisector,
            ("rotation.align:accuracy", "rotation.align:angle_and_axis"),
            "the half-turn about the bisector (a^ + b^): takes a to b, but is not the smallest rotation"),
    Planted("align_zero_ok", "rotation.align", _al_zero_ok, ("rotation.align:rejects", "rotation.align:rejects_b"),
            "a zero direction silently replaced by (1, 1, 1)"),
    nan_swallowed("rotation.align"),
]
