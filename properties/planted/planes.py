"""Planted bugs of chapter 3 (lines and planes): the seed's literal mirroring used as a plane
reflection, unsigned distances, silently normalised normals, the Pythagorean line distance,
convexity tests without the winding check, and the like."""
from __future__ import annotations

import numpy as np

from cgconform.impl import planes as P

from . import Planted
from .generic import float32_inside, nan_swallowed


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def _unit(n):
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def _u(x):
    return np.finfo(x.dtype).eps / 2


# --- plane.parametric ----------------------------------------------------------------------

def _parametric_forgets_A(A, P, Q, u, v):
    return u[..., None] * P + v[..., None] * Q  # the span of P, Q: a plane through the origin


def _parametric_v_times_P(A, P, Q, u, v):
    return A + u[..., None] * P + v[..., None] * P  # copy-paste typo


def _parametric_barycentric(A, P, Q, u, v):
    return (1 - u - v)[..., None] * A + u[..., None] * P + v[..., None] * Q  # P, Q read as points


# --- plane.residual, plane.point_distance ---------------------------------------------------

def _residual_normalises(X, A, n):
    return _dot(X - A, n) / np.linalg.norm(n, axis=-1)  # "robust": divides by |n| instead of checking


def _residual_forgets_A(X, A, n):
    return P.plane_residual(X, np.zeros_like(A), n)  # X . n: the plane through the origin


def _residual_abs(X, A, n):
    return np.abs(P.plane_residual(X, A, n))  # a "distance" that lost its sign


def _point_distance_unsigned(Q, B, n):
    return np.abs(P.plane_point_distance(Q, B, n))  # the seed's words: "size of this vector"


def _point_distance_normalises(Q, B, n):
    return P.plane_point_distance(Q, B, _unit(n))


# --- plane.contains -------------------------------------------------------------------------

def _contains_exact_zero(X, A, n):
    return P.plane_residual(X, A, n) == 0  # exact comparison of a rounded residual


def _contains_absolute_tol(X, A, n):
    return np.abs(P.plane_residual(X, A, n)) <= 1e-6  # the classic hand-tuned epsilon


def _contains_normalises(X, A, n):
    return P.plane_contains(X, A, _unit(n))


def _contains_nan_false(X, A, n):
    d = X - A  # no finiteness check: NaN compares False and comes back as "not contained"
    return np.abs(_dot(d, n)) <= 6 * _u(X) * _dot(np.abs(d), np.abs(n))


# --- line.explicit --------------------------------------------------------------------------

def _mb(P1, P2, dx):
    x1, y1, y2 = P1[..., 0], P1[..., 1], P2[..., 1]
    m = (y2 - y1) / dx
    return np.stack([m, y1 - m * x1], axis=-1)


def _explicit_epsilon(P1, P2):
    dx = P2[..., 0] - P1[..., 0] + P1.dtype.type(1e-12)  # "avoid division by zero"
    return _mb(P1, P2, dx)


def _explicit_b_mixed(P1, P2):
    m = P.line_explicit(P1, P2)[..., 0]
    return np.stack([m, P1[..., 1] - m * P2[..., 0]], axis=-1)  # y1 - m x2: indices mixed


def _explicit_abs_dx(P1, P2):
    P.line_explicit(P1, P2)  # the vertical check, as impl
    return _mb(P1, P2, np.abs(P2[..., 0] - P1[..., 0]))  # |dx|: the sign of the slope is lost


# --- polygon.convex -------------------------------------------------------------------------

def _convex_np(V, *, winding=True, left_only=False, skip_wrap=False, abs_tol=None, check=True):
    """A numpy convexity test with switchable mistakes (impl's algorithm otherwise)."""
    if check:
        P.polygon_convex(V)  # impl's input checks (raises where impl raises)
    W = np.roll(V, -1, axis=-2)
    E = W - V
    if abs_tol is None:
        m = np.max(np.abs(E), axis=-1, keepdims=True)
        E = E / np.where(m > 0, m, 1)
    En = np.roll(E, -1, axis=-2)
    z = E[..., 0] * En[..., 1] - E[..., 1] * En[..., 0]
    if abs_tol is None:
        tol = 8 * (_u(V) * (np.abs(E[..., 0] * En[..., 1]) + np.abs(E[..., 1] * En[..., 0])) + np.finfo(V.dtype).tiny)
    else:
        tol = abs_tol
    left, right = z > tol, z < -tol
    flat = ~left & ~right
    rev = flat & (np.sum(E * En, axis=-1) < 0)
    if skip_wrap:  # the loop stops one turn early: the turn at vertex 0 is never looked at
        left, right, flat, rev = (a[..., :-1] for a in (left, right, flat, rev))
    ok = ~np.any(rev, axis=-1) & np.any(~flat, axis=-1)
    ok &= ~np.any(right, axis=-1) if left_only else ~(np.any(left, axis=-1) & np.any(right, axis=-1))
    if winding:
        xpos = W[..., 0] > V[..., 0]
        ok &= np.sum(xpos & ~np.roll(xpos, -1, axis=-1), axis=-1) == 1
    return ok


def _convex_no_winding(V):
    return _convex_np(V, winding=False)  # turns all one way is not enough (the pentagram)


def _convex_ccw_only(V):
    return _convex_np(V, left_only=True)  # assumes counter-clockwise vertices


def _convex_skips_wrap(V):
    return _convex_np(V, skip_wrap=True)


def _convex_absolute_tol(V):
    return _convex_np(V, abs_tol=1e-9)  # unscaled edges against a hand-tuned epsilon


def _convex_repeats_ok(V):
    if V.shape[-2] < 3 or not np.all(np.isfinite(V)):
        return P.polygon_convex(V)
    return _convex_np(V, check=False)  # no zero-length-edge check: answers anyway


def _convex_few_false(V):
    if V.shape[-2] < 3:
        return np.zeros(V.shape[:-2], dtype=bool)  # "a polygon needs 3 vertices, so: not convex"
    return P.polygon_convex(V)


def _convex_nan_false(V):
    if V.shape[-2] < 3:
        return P.polygon_convex(V)
    return _convex_np(V, check=False)  # NaN turns compare False: an answer instead of an error


# --- mirroring and reflection ---------------------------------------------------------------

def _reflect_seed_literal(v, n):
    P.reflect(v, n)  # the unit check, as impl
    v_par = n * _dot(n, v)[..., None]  # 1) v_parallel = n (n . v)
    v_perp = v - v_par  # 2) v_perpendicular = v - v_parallel
    return v_par - v_perp  # 3) v_mirror = v_parallel - v_perpendicular


def _reflect_forgets_2(v, n):
    return v - n * _dot(n, v)[..., None]  # the projection onto the plane, not the reflection


def _reflect_normalises(v, n):
    return P.reflect(v, _unit(n))


def _mirror_is_reflection(v, n):
    return P.reflect(v, n)  # "fixing" the seed's formula in the wrong function


def _mirror_forgets_2(v, n):
    return n * _dot(n, v)[..., None] - v


def _mirror_normalises(v, n):
    return P.mirror_about_normal(v, _unit(n))


# --- line.point_distance --------------------------------------------------------------------

def _line_pythagoras(Q, B, w):
    P.line_point_distance(Q, B, w)  # the unit check, as impl
    v = Q - B
    return np.sqrt(np.maximum(_dot(v, v) - _dot(w, v) ** 2, 0))  # cancels near the line


def _line_from_B(Q, B, w):
    P.line_point_distance(Q, B, w)
    return np.linalg.norm(Q - B, axis=-1)  # the distance to B, not to the line


def _line_divides(Q, B, w):
    return np.linalg.norm(np.cross(w, Q - B), axis=-1) / np.linalg.norm(w, axis=-1)  # any w accepted



PLANTED = [
    # plane.parametric
    Planted("parametric_forgets_A", "plane.parametric", _parametric_forgets_A,
            ("plane.parametric:accuracy", "plane.parametric:corners", "plane.parametric:normal_form"),
            "uP + vQ: the point A is dropped (the plane through the origin)"),
    Planted("parametric_v_times_P", "plane.parametric", _parametric_v_times_P,
            ("plane.parametric:accuracy", "plane.parametric:corners"), "A + uP + vP: Q never used"),
    Planted("parametric_barycentric", "plane.parametric", _parametric_barycentric,
            ("plane.parametric:accuracy", "plane.parametric:normal_form"),
            "(1 - u - v)A + uP + vQ: the vectors P, Q taken for points"),
    # plane.residual
    Planted("residual_normalises", "plane.residual", _residual_normalises, ("plane.residual:rejects",),
            "divides by |n| instead of checking it: a non-unit normal is silently accepted"),
    Planted("residual_forgets_A", "plane.residual", _residual_forgets_A,
            ("plane.residual:accuracy", "plane.residual:zero_on_plane", "plane.residual:antisymmetric"),
            "X . n: the plane through the origin"),
    Planted("residual_abs", "plane.residual", _residual_abs,
            ("plane.residual:antisymmetric", "plane.residual:accuracy"), "|(X - A) . n|: the sign is lost"),
    float32_inside("plane.residual", ("plane.residual:accuracy",)),
    # plane.contains
    Planted("contains_exact_zero", "plane.contains", _contains_exact_zero,
            ("plane.contains:on_plane", "plane.contains:accuracy"),
            "residual == 0: points exactly on the plane are rejected when the residual rounds"),
    Planted("contains_absolute_tol", "plane.contains", _contains_absolute_tol,
            ("plane.contains:off_plane", "plane.contains:accuracy"),
            "|residual| <= 1e-6: everything small counts as on the plane, big offsets never do"),
    Planted("contains_normalises", "plane.contains", _contains_normalises, ("plane.contains:rejects",),
            "normalises n silently instead of checking it"),
    Planted("contains_nan_false", "plane.contains", _contains_nan_false, ("plane.contains:nan",),
            "no finiteness check: NaN input answers False instead of raising"),
    # line.explicit
    Planted("explicit_epsilon", "line.explicit", _explicit_epsilon, ("line.explicit:rejects",),
            "adds 1e-12 to x2 - x1 'to avoid division by zero': vertical lines get a finite, wrong slope"),
    Planted("explicit_b_mixed", "line.explicit", _explicit_b_mixed,
            ("line.explicit:accuracy", "line.explicit:passes_through"), "b = y1 - m x2: indices mixed"),
    Planted("explicit_abs_dx", "line.explicit", _explicit_abs_dx,
            ("line.explicit:symmetric", "line.explicit:accuracy", "line.explicit:passes_through"),
            "m = (y2 - y1)/|x2 - x1|: right only when the points come left to right"),
    # polygon.convex
    Planted("convex_no_winding", "polygon.convex", _convex_no_winding,
            ("polygon.convex:star_not_convex", "polygon.convex:accuracy"),
            "checks only that all turns agree: the pentagram (turning number 2) passes"),
    Planted("convex_ccw_only", "polygon.convex", _convex_ccw_only,
            ("polygon.convex:regular_convex", "polygon.convex:relabel_invariant", "polygon.convex:accuracy"),
            "requires left turns: clockwise convex polygons are reported concave"),
    Planted("convex_skips_wrap", "polygon.convex", _convex_skips_wrap,
            ("polygon.convex:dent_not_convex", "polygon.convex:relabel_invariant", "polygon.convex:accuracy"),
            "the turn loop stops one short: a dent at vertex 0 goes unseen"),
    Planted("convex_absolute_tol", "polygon.convex", _convex_absolute_tol,
            ("polygon.convex:regular_convex",),
            "unscaled turns against 1e-9: small polygons look flat (not convex), near-collinear big ones bent"),
    Planted("convex_repeats_ok", "polygon.convex", _convex_repeats_ok, ("polygon.convex:rejects",),
            "no check for repeated consecutive vertices: a zero edge, a turn of no direction, answered anyway"),
    Planted("convex_few_false", "polygon.convex", _convex_few_false, ("polygon.convex:rejects_too_few",),
            "fewer than 3 vertices answers False instead of raising"),
    Planted("convex_nan_false", "polygon.convex", _convex_nan_false, ("polygon.convex:nan",),
            "no finiteness check: NaN vertices give an answer"),
    # mirroring and reflection
    Planted("reflect_seed_literal", "plane.reflect", _reflect_seed_literal,
            ("plane.reflect:fixes_in_plane", "plane.reflect:negates_normal", "plane.reflect:det_minus_one",
             "plane.reflect:is_minus_mirror", "plane.reflect:accuracy"),
            "the seed's fast mirroring v_par - v_perp used as the plane's reflection: a half-turn about n",
            ("float32", "float64"), erratum="seed-mirror-is-half-turn"),
    Planted("reflect_forgets_2", "plane.reflect", _reflect_forgets_2,
            ("plane.reflect:involution", "plane.reflect:preserves_length", "plane.reflect:negates_normal",
             "plane.reflect:accuracy"), "v - (n . v) n: projects onto the plane instead of reflecting"),
    Planted("reflect_normalises", "plane.reflect", _reflect_normalises, ("plane.reflect:rejects",),
            "normalises n silently instead of checking it"),
    Planted("mirror_is_reflection", "plane.mirror_about_normal", _mirror_is_reflection,
            ("plane.mirror_about_normal:fixes_normal", "plane.mirror_about_normal:negates_in_plane",
             "plane.mirror_about_normal:det_plus_one", "plane.mirror_about_normal:accuracy"),
            "v - 2(n . v) n: the plane reflection where the seed's half-turn is specified"),
    Planted("mirror_forgets_2", "plane.mirror_about_normal", _mirror_forgets_2,
            ("plane.mirror_about_normal:involution", "plane.mirror_about_normal:preserves_length",
             "plane.mirror_about_normal:accuracy"), "(n . v) n - v: the factor 2 is missing"),
    Planted("mirror_normalises", "plane.mirror_about_normal", _mirror_normalises,
            ("plane.mirror_about_normal:rejects",), "normalises n silently instead of checking it"),
    # plane.point_distance
    Planted("point_distance_unsigned", "plane.point_distance", _point_distance_unsigned,
            ("plane.point_distance:signed_across", "plane.point_distance:equals_residual",
             "plane.point_distance:accuracy"),
            "|n . (Q - B)|: the seed's words ('size of this vector') instead of its signed formula",
            ("float32", "float64"), erratum="seed-plane-distance-size"),
    Planted("point_distance_normalises", "plane.point_distance", _point_distance_normalises,
            ("plane.point_distance:rejects",), "normalises n silently instead of checking it"),
    float32_inside("plane.point_distance", ("plane.point_distance:accuracy",)),
    # line.point_distance
    Planted("line_distance_pythagoras", "line.point_distance", _line_pythagoras,
            ("line.point_distance:on_line", "line.point_distance:accuracy"),
            "sqrt(|v|^2 - (w . v)^2): cancels for points near the line far from B"),
    Planted("line_distance_from_B", "line.point_distance", _line_from_B,
            ("line.point_distance:on_line", "line.point_distance:along_line", "line.point_distance:accuracy"),
            "|Q - B|: the distance to the line's point, not to the line"),
    Planted("line_distance_divides", "line.point_distance", _line_divides, ("line.point_distance:rejects",),
            "|w x v| / |w|: any direction accepted, none checked"),
]
PLANTED += [nan_swallowed(fid) for fid in (
    "plane.parametric", "plane.residual", "line.explicit", "plane.mirror_about_normal", "plane.reflect",
    "plane.point_distance", "line.point_distance")]
