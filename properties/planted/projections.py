"""Planted bugs of chapter 5 (projections and the display pipeline): the seed's literal formulas
(projection onto z = 0, the homogeneous product read without the division, the camera looking
down +z, the depth-collapsing matrix), naive overflow, sign and factor slips in the projection
matrices, half-open pixels closed, and missing input checks."""
from __future__ import annotations

import numpy as np

from cgconform.impl import projections as P

from . import Planted
from .generic import float32_inside, nan_swallowed


def _stack(*cs):
    return np.stack(np.broadcast_arrays(*cs), axis=-1)


# --- project.perspective --------------------------------------------------------------------

def _perspective_onto_xy(A, d):
    R = P.perspective_project(A, d)
    return _stack(R[..., 0], R[..., 1], np.zeros_like(R[..., 2]))  # the seed's "plane xy": z' = 0


def _perspective_no_division(A, d):
    P.perspective_project(A, d)  # impl's checks
    return A.copy()  # [x', y', z', 1] = [x, y, z, z/d] read literally: the first three, undivided


def _perspective_naive(A, d):
    P.perspective_project(A, d)
    return _stack(A[..., 0] * d / A[..., 2], A[..., 1] * d / A[..., 2], d)  # x d may overflow


def _perspective_forgets_d(A, d):
    P.perspective_project(A, d)
    return _stack(A[..., 0] / A[..., 2], A[..., 1] / A[..., 2], d)  # the plane z = 1, labelled d


def _perspective_is_parallel(A, d):
    P.perspective_project(A, d)
    return _stack(A[..., 0], A[..., 1], d)  # no division at all


def _perspective_unchecked(A, d):
    with np.errstate(all="ignore"):
        return _stack(A[..., 0] * (d / A[..., 2]), A[..., 1] * (d / A[..., 2]), d)


def _persp_matrix_d(d):
    M = P.perspective_matrix(d).copy()
    M[..., 3, 2] = d  # d where 1/d belongs
    return M


def _persp_matrix_unchecked(d):
    with np.errstate(all="ignore"):
        M = P.perspective_matrix(np.where(d == 0, 1, d)).copy()
        M[..., 3, 2] = 1 / d
    return M


# --- project.parallel ------------------------------------------------------------------------

def _parallel_onto_z0(A, d):
    R = P.parallel_project(A, d)
    return _stack(R[..., 0], R[..., 1], np.zeros_like(R[..., 2]))  # the seed's A' = [x, y, 0]


def _parallel_divides(A, d):
    with np.errstate(all="ignore"):
        z = np.where(A[..., 2] == 0, 1, A[..., 2])
        return _stack(A[..., 0] * d / z, A[..., 1] * d / z, d)  # perspective where parallel is asked


def _parallel_matrix_z0(d):
    M = P.parallel_matrix(d).copy()
    M[..., 2, 3] = 0  # the seed's [x, y, 0] as a matrix
    return M


# --- view.look_at ----------------------------------------------------------------------------

def _look_at_plus_z(eye, target, up):
    M = P.look_at(eye, target, up).copy()
    M[..., 2, :3] *= -1  # the seed's camera: looking along +z (third row +f, -f.eye)
    M[..., 2, 3] *= -1
    return M


def _look_at_unnormalised_side(eye, target, up):
    M = P.look_at(eye, target, up).copy()
    D = target - eye
    f = D / np.linalg.norm(D, axis=-1, keepdims=True)
    s = np.cross(f, up)  # forgot to normalise f x up
    M[..., 0, :3] = s
    M[..., 0, 3] = -np.sum(s * eye, axis=-1)
    return M


def _look_at_translation_sign(eye, target, up):
    M = P.look_at(eye, target, up).copy()
    M[..., :3, 3] *= -1  # +R eye instead of -R eye
    return M


def _look_at_up_first(eye, target, up):
    D = target - eye
    f = D / np.linalg.norm(D, axis=-1, keepdims=True)
    s = np.cross(up, f)
    s = s / np.linalg.norm(s, axis=-1, keepdims=True)  # up x f: the side vector points left
    u = np.cross(s, f)
    M = np.zeros(f.shape[:-1] + (4, 4), dtype=f.dtype)
    for i, r in enumerate((s, u, -f)):
        M[..., i, :3] = r
        M[..., i, 3] = -np.sum(r * eye, axis=-1)
    M[..., 3, 3] = 1
    P.look_at(eye, target, up)  # impl's checks
    return M


def _look_at_epsilon(eye, target, up):
    D = target - eye
    f = D / (np.linalg.norm(D, axis=-1, keepdims=True) + 1e-12)  # "never divide by zero"
    s = np.cross(f, up)
    s = s / (np.linalg.norm(s, axis=-1, keepdims=True) + 1e-12)
    u = np.cross(s, f)
    M = np.zeros(f.shape[:-1] + (4, 4), dtype=f.dtype)
    for i, r in enumerate((s, u, -f)):
        M[..., i, :3] = r
        M[..., i, 3] = -np.sum(r * eye, axis=-1)
    M[..., 3, 3] = 1
    return M


# --- projection matrices ---------------------------------------------------------------------

def _frustum_np(l, r, b, t, n, f, zo=False):
    with np.errstate(all="ignore"):
        o = np.zeros(np.broadcast(l, r, b, t, n, f).shape, dtype=np.result_type(l, n))
        if zo:
            m22, m23 = -f / (f - n) + o, -f * n / (f - n) + o
        else:
            m22, m23 = -(f + n) / (f - n) + o, -2 * f * n / (f - n) + o
        rows = [[2 * n / (r - l), o, (r + l) / (r - l), o], [o, 2 * n / (t - b), (t + b) / (t - b), o],
                [o, o, m22, m23], [o, o, -1 + o, o]]
        return np.stack([np.stack(np.broadcast_arrays(*row), axis=-1) for row in rows], axis=-2)


def _frustum_seed_depth(left, right, bottom, top, near, far):
    M = P.frustum(left, right, bottom, top, near, far).copy()
    M[..., 2, :] = 0
    M[..., 2, 2] = 1  # the seed's third row [0, 0, 1, 0]: z / (-z) = -1 for every point
    return M


def _frustum_depth_sign(left, right, bottom, top, near, far):
    M = P.frustum(left, right, bottom, top, near, far).copy()
    M[..., 2, 3] *= -1  # +2fn/(f - n)
    return M


def _frustum_half_width(left, right, bottom, top, near, far):
    M = P.frustum(left, right, bottom, top, near, far).copy()
    M[..., 0, 0] /= 2  # n / (r - l): the factor 2 forgotten
    return M


def _frustum_unchecked(left, right, bottom, top, near, far):
    return _frustum_np(left, right, bottom, top, near, far)


def _frustum_zo_is_gl(left, right, bottom, top, near, far):
    return P.frustum(left, right, bottom, top, near, far)  # the [-1, 1] matrix where [0, 1] is asked


def _frustum_zo_depth_sign(left, right, bottom, top, near, far):
    M = P.frustum_zo(left, right, bottom, top, near, far).copy()
    M[..., 2, 3] *= -1
    return M


def _frustum_zo_unchecked(left, right, bottom, top, near, far):
    return _frustum_np(left, right, bottom, top, near, far, zo=True)


def _perspective_full_angle(fovy, aspect, near, far):
    return _with_cot(P.perspective(fovy, aspect, near, far), fovy, aspect, np.tan(fovy))


def _with_cot(M, fovy, aspect, t):
    M = M.copy()
    with np.errstate(all="ignore"):
        M[..., 0, 0] = 1 / t / aspect
        M[..., 1, 1] = 1 / t
    return M


def _perspective_aspect_times(fovy, aspect, near, far):
    M = P.perspective(fovy, aspect, near, far).copy()
    M[..., 0, 0] = M[..., 1, 1] * aspect  # f * aspect where f / aspect belongs
    return M


def _view_perspective_unchecked(fovy, aspect, near, far):
    with np.errstate(all="ignore"):
        f = 1 / np.tan(fovy / 2)
        o = np.zeros(np.broadcast(fovy, aspect, near, far).shape, dtype=np.result_type(fovy, near))
        rows = [[f / aspect + o, o, o, o], [o, f + o, o, o],
                [o, o, (far + near) / (near - far) + o, 2 * far * near / (near - far) + o], [o, o, o - 1, o]]
        return np.stack([np.stack(np.broadcast_arrays(*row), axis=-1) for row in rows], axis=-2)


def _ortho_np(l, r, b, t, n, f, zo=False):
    with np.errstate(all="ignore"):
        o = np.zeros(np.broadcast(l, r, b, t, n, f).shape, dtype=np.result_type(l, n))
        depth = [o, o, -1 / (f - n) + o, -n / (f - n) + o] if zo else [o, o, -2 / (f - n) + o, -(f + n) / (f - n) + o]
        rows = [[2 / (r - l) + o, o, o, -(r + l) / (r - l) + o], [o, 2 / (t - b) + o, o, -(t + b) / (t - b) + o],
                depth, [o, o, o, o + 1]]
        return np.stack([np.stack(np.broadcast_arrays(*row), axis=-1) for row in rows], axis=-2)


def _ortho_offset_sign(left, right, bottom, top, near, far):
    M = P.ortho(left, right, bottom, top, near, far).copy()
    M[..., 0, 3] *= -1  # +(r + l)/(r - l)
    return M


def _ortho_unchecked(left, right, bottom, top, near, far):
    return _ortho_np(left, right, bottom, top, near, far)


def _ortho_zo_is_gl(left, right, bottom, top, near, far):
    return P.ortho(left, right, bottom, top, near, far)


def _ortho_zo_unchecked(left, right, bottom, top, near, far):
    return _ortho_np(left, right, bottom, top, near, far, zo=True)


# --- viewport and pixels ----------------------------------------------------------------------

def _viewport_full_width(ndc, x, y, width, height):
    W = P.viewport(ndc, x, y, width, height).copy()
    W[..., 0] = x + (ndc[..., 0] + 1) * width  # w where w/2 belongs
    return W


def _viewport_skipped(ndc, x, y, width, height):
    P.viewport(ndc, x, y, width, height)
    return ndc.copy()  # image space taken for screen space: no viewport transform


def _viewport_depth_unmapped(ndc, x, y, width, height):
    W = P.viewport(ndc, x, y, width, height).copy()
    W[..., 2] = ndc[..., 2]  # depth left in [-1, 1]
    return W


def _viewport_unchecked(ndc, x, y, width, height):
    return _stack(x + (ndc[..., 0] + 1) * (0.5 * width), y + (ndc[..., 1] + 1) * (0.5 * height),
                  (ndc[..., 2] + 1) * 0.5)


def _pixel_round(ndc, x, y, width, height):
    return np.round(P.viewport(ndc, x, y, width, height)[..., :2])  # nearest pixel corner, not containing pixel


def _pixel_truncates(ndc, x, y, width, height):
    return np.trunc(P.viewport(ndc, x, y, width, height)[..., :2])  # toward 0: wrong left of the origin


def _pixel_closed_right(ndc, x, y, width, height):
    ij = P.pixel(ndc, x, y, width, height)
    last = _stack(x + width - 1, y + height - 1)
    return np.minimum(ij, np.maximum(last, _stack(x, y)))  # the right/top edge closed into the last pixel


def _pixel_unchecked(ndc, x, y, width, height):
    with np.errstate(all="ignore"):
        W = _viewport_unchecked(ndc, x, y, width, height)
        return np.floor(np.where(np.isnan(W[..., 2:]), np.nan, W[..., :2]))


PLANTED = [
    # project.perspective
    Planted("perspective_onto_xy", "project.perspective", _perspective_onto_xy,
            ("project.perspective:accuracy", "project.perspective:matrix_then_divide"),
            "the seed's 'for plane xy': the projected point on z = 0 instead of z = d", ("float32", "float64"),
            erratum="seed-perspective-plane-xy"),
    Planted("perspective_no_division", "project.perspective", _perspective_no_division,
            ("project.perspective:accuracy", "project.perspective:matrix_then_divide",
             "project.perspective:size_halves", "project.perspective:midpoint_not_preserved"),
            "the seed's [x', y', z', 1] = [x, y, z, z/d] read literally: the product's first three components, "
            "without the perspective division", ("float32", "float64"), erratum="seed-perspective-w-not-one"),
    Planted("perspective_naive", "project.perspective", _perspective_naive, ("project.perspective:accuracy",),
            "x * d / z in that order: x d overflows (or underflows) where x d / z is representable"),
    Planted("perspective_forgets_d", "project.perspective", _perspective_forgets_d,
            ("project.perspective:accuracy", "project.perspective:vanishing_point",
             "project.perspective:matrix_then_divide"), "x / z: the plane z = 1 whatever d is"),
    Planted("perspective_is_parallel", "project.perspective", _perspective_is_parallel,
            ("project.perspective:midpoint_not_preserved", "project.perspective:size_halves",
             "project.perspective:vanishing_point"), "[x, y, d]: no division by depth"),
    Planted("perspective_unchecked", "project.perspective", _perspective_unchecked,
            ("project.perspective:rejects", "project.perspective:rejects_d"),
            "no checks: z = 0 gives inf, d = 0 collapses everything to the origin silently"),
    nan_swallowed("project.perspective"),
    # project.perspective_matrix
    Planted("perspective_matrix_d", "project.perspective_matrix", _persp_matrix_d,
            ("project.perspective_matrix:accuracy", "project.perspective:matrix_then_divide"),
            "d in the W row where 1/d belongs"),
    Planted("perspective_matrix_unchecked", "project.perspective_matrix", _persp_matrix_unchecked,
            ("project.perspective_matrix:rejects",), "1/0 = inf in the matrix, no error"),
    nan_swallowed("project.perspective_matrix"),
    # project.parallel
    Planted("parallel_onto_z0", "project.parallel", _parallel_onto_z0,
            ("project.parallel:accuracy", "project.parallel:matrix_then_divide"),
            "the seed's A' = [x, y, 0] although the plane of projection is z = d", ("float32", "float64"),
            erratum="seed-parallel-onto-z0"),
    Planted("parallel_divides", "project.parallel", _parallel_divides,
            ("project.parallel:accuracy", "project.parallel:parallel_lines", "project.parallel:midpoint",
             "project.parallel:size_unchanged"), "x d / z: a perspective projection where parallel is asked"),
    nan_swallowed("project.parallel"),
    # project.parallel_matrix
    Planted("parallel_matrix_z0", "project.parallel_matrix", _parallel_matrix_z0,
            ("project.parallel_matrix:accuracy", "project.parallel:matrix_then_divide"),
            "the matrix of the seed's [x, y, 0]: the third row 0"),
    nan_swallowed("project.parallel_matrix"),
    # view.look_at
    Planted("look_at_plus_z", "view.look_at", _look_at_plus_z,
            ("view.look_at:accuracy", "view.look_at:target_on_axis", "view.look_at:rotation",
             "view.viewport:pipeline"),
            "the seed's camera looking along +z transcribed into OpenGL's eye space: det -1, the target on +z",
            ("float32", "float64"), erratum="seed-perspective-looks-down-plus-z"),
    Planted("look_at_unnormalised_side", "view.look_at", _look_at_unnormalised_side,
            ("view.look_at:accuracy", "view.look_at:rotation"), "s = f x up not normalised"),
    Planted("look_at_translation_sign", "view.look_at", _look_at_translation_sign,
            ("view.look_at:accuracy", "view.look_at:eye_to_origin"), "translation +R eye instead of -R eye"),
    Planted("look_at_up_first", "view.look_at", _look_at_up_first,
            ("view.look_at:accuracy", "view.look_at:up_in_yz", "view.viewport:pipeline"),
            "s = up x f: the image turned half-way round (det still +1)"),
    Planted("look_at_epsilon", "view.look_at", _look_at_epsilon,
            ("view.look_at:rejects", "view.look_at:rejects_up"),
            "|v| + 1e-12 in every normalisation: degenerate views give a garbage matrix, no error"),
    float32_inside("view.look_at", ("view.look_at:accuracy",)),
    nan_swallowed("view.look_at"),
    # view.frustum
    Planted("frustum_seed_depth", "view.frustum", _frustum_seed_depth,
            ("view.frustum:accuracy", "view.frustum:corners", "view.frustum:depth_monotone"),
            "the seed's depth row [0, 0, 1, 0]: every point at NDC depth -1, the frustum flattened",
            ("float32", "float64"), erratum="seed-projection-collapses-depth"),
    Planted("frustum_depth_sign", "view.frustum", _frustum_depth_sign,
            ("view.frustum:accuracy", "view.frustum:corners", "view.frustum:depth_monotone"),
            "+2fn/(f - n): depth decreasing with distance"),
    Planted("frustum_half_width", "view.frustum", _frustum_half_width,
            ("view.frustum:accuracy", "view.frustum:corners"), "n / (r - l): the factor 2 forgotten"),
    Planted("frustum_unchecked", "view.frustum", _frustum_unchecked,
            ("view.frustum:rejects_near", "view.frustum:rejects_far", "view.frustum:rejects_right",
             "view.frustum:rejects_top"), "glFrustum's formulas with none of its checks"),
    nan_swallowed("view.frustum"),
    # view.frustum_zo
    Planted("frustum_zo_is_gl", "view.frustum_zo", _frustum_zo_is_gl,
            ("view.frustum_zo:accuracy", "view.frustum_zo:corners"),
            "the OpenGL [-1, 1] matrix where the [0, 1] depth range is asked"),
    Planted("frustum_zo_depth_sign", "view.frustum_zo", _frustum_zo_depth_sign,
            ("view.frustum_zo:depth_monotone", "view.frustum_zo:corners"), "+fn/(f - n): depth reversed"),
    Planted("frustum_zo_unchecked", "view.frustum_zo", _frustum_zo_unchecked,
            ("view.frustum_zo:rejects_near", "view.frustum_zo:rejects_far", "view.frustum_zo:rejects_right",
             "view.frustum_zo:rejects_top"), "no input checks"),
    nan_swallowed("view.frustum_zo"),
    # view.perspective
    Planted("perspective_full_angle", "view.perspective", _perspective_full_angle,
            ("view.perspective:accuracy", "view.perspective:equals_frustum"),
            "cot(fovy) where cot(fovy/2) belongs (fovy taken as the half angle)"),
    Planted("perspective_aspect_times", "view.perspective", _perspective_aspect_times,
            ("view.perspective:accuracy", "view.perspective:equals_frustum"), "f * aspect where f / aspect belongs"),
    Planted("view_perspective_unchecked", "view.perspective", _view_perspective_unchecked,
            ("view.perspective:rejects_fovy", "view.perspective:rejects_aspect", "view.perspective:rejects_near",
             "view.perspective:rejects_far"), "gluPerspective's formulas with no checks"),
    nan_swallowed("view.perspective"),
    # view.ortho, view.ortho_zo
    Planted("ortho_offset_sign", "view.ortho", _ortho_offset_sign, ("view.ortho:accuracy", "view.ortho:corners"),
            "+(r + l)/(r - l): the box shifted the wrong way"),
    Planted("ortho_unchecked", "view.ortho", _ortho_unchecked,
            ("view.ortho:rejects_right", "view.ortho:rejects_top", "view.ortho:rejects_far"), "no input checks"),
    nan_swallowed("view.ortho"),
    Planted("ortho_zo_is_gl", "view.ortho_zo", _ortho_zo_is_gl, ("view.ortho_zo:accuracy", "view.ortho_zo:corners"),
            "the OpenGL [-1, 1] matrix where the [0, 1] depth range is asked"),
    Planted("ortho_zo_unchecked", "view.ortho_zo", _ortho_zo_unchecked,
            ("view.ortho_zo:rejects_right", "view.ortho_zo:rejects_top", "view.ortho_zo:rejects_far"),
            "no input checks"),
    nan_swallowed("view.ortho_zo"),
    # view.viewport
    Planted("viewport_full_width", "view.viewport", _viewport_full_width,
            ("view.viewport:accuracy", "view.viewport:pipeline"), "x + (X + 1) w: the NDC cube's width 2 forgotten"),
    Planted("viewport_skipped", "view.viewport", _viewport_skipped,
            ("view.viewport:accuracy", "view.viewport:pipeline"),
            "the seed's 'camera space -> screen space' read literally: the projected point used as window "
            "coordinates, without the viewport transform", ("float32", "float64"),
            erratum="seed-camera-to-screen-heading"),
    Planted("viewport_depth_unmapped", "view.viewport", _viewport_depth_unmapped, ("view.viewport:accuracy",),
            "depth left in [-1, 1] instead of mapped to [0, 1]"),
    Planted("viewport_unchecked", "view.viewport", _viewport_unchecked,
            ("view.viewport:rejects_width", "view.viewport:rejects_height"), "negative sizes accepted (a mirror)"),
    nan_swallowed("view.viewport"),
    # view.pixel
    Planted("pixel_round", "view.pixel", _pixel_round, ("view.pixel:accuracy",),
            "round() instead of floor(): the nearest pixel corner, not the pixel containing the point"),
    Planted("pixel_truncates", "view.pixel", _pixel_truncates, ("view.pixel:accuracy",),
            "truncation toward 0 (int()): wrong for negative window coordinates"),
    Planted("pixel_closed_right", "view.pixel", _pixel_closed_right, ("view.pixel:edges",),
            "the right/top edge closed into the last pixel (the spec's pixels are half-open)"),
    Planted("pixel_unchecked", "view.pixel", _pixel_unchecked,
            ("view.pixel:rejects_width", "view.pixel:rejects_height"),
            "negative sizes accepted"),
    nan_swallowed("view.pixel"),
]
