"""Planted bugs of chapter 9 (interpolation): the seed's long-way slerp, its normalising step, its
Bezier matrix with the wrong third row and its De Casteljau at 1/3 throughout; lerp and nlerp for
slerp, the naive sin/sin with acos, the quaternion power in the wrong order; reversed and truncated
De Casteljau, the derivative without its 3 or at 1 - u; Bisect unnormalised or of the long arc,
Double with its arguments swapped, controls without Double or at full length (the seed's, without
the 1/3 step); the engine shortcut 'nlerp when q1 . q2 > 0.9995' in slerp and inside the spherical
curve, a 4e-6 drift of the curve; unchecked, normalised and clamped inputs."""
from __future__ import annotations

import numpy as np

from cgconform.impl import interpolation as I
from cgconform.impl import quaternions as Q

from . import Planted
from .generic import float32_inside, matmul, nan_swallowed, xp_of


def _unit(q):
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    return q / np.where(n == 0, 1, n)


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def _flip(q1, q2):
    return np.where((_dot(q1, q2) < 0)[..., None], -q2, q2)


# --- slerp ---------------------------------------------------------------------------------------

def _slerp_long_way(q1, q2, u):
    """The seed's formula literally: theta the angle between q1 and q2 as given (no flip)."""
    xp = xp_of(q1)
    th = 2 * xp.atan2(np.linalg.norm(q1 - q2, axis=-1), np.linalg.norm(q1 + q2, axis=-1))
    s = xp.sin(th)
    A = np.where(th == 0, 1 - u, xp.sin((1 - u) * th) / np.where(th == 0, 1, s))
    B = np.where(th == 0, u, xp.sin(u * th) / np.where(th == 0, 1, s))
    return (A[..., None] * q1 + B[..., None] * q2).astype(q1.dtype)


def _slerp_normalised(q1, q2, u):
    """The seed's 'Normalize to regain unit quaternion' after the slerp: endpoints no longer exact."""
    r = np.asarray(I.slerp(q1, q2, u))
    return (r / np.sqrt(np.sum(r * r, axis=-1, keepdims=True))).astype(q1.dtype)


def _slerp_nlerp(q1, q2, u):
    """Normalised lerp: unit, on the arc, but not at constant angular velocity."""
    r = (1 - u)[..., None] * q1 + u[..., None] * _flip(q1, q2)
    return _unit(r).astype(q1.dtype)


def _slerp_lerp(q1, q2, u):
    return ((1 - u)[..., None] * q1 + u[..., None] * _flip(q1, q2)).astype(q1.dtype)


def _slerp_naive(q1, q2, u):
    """theta = acos(q1 . q2), sin((1-u) theta) / sin(theta): 0/0 at equal endpoints (and NaN when the
    rounded dot exceeds 1)."""
    q2 = _flip(q1, q2)
    with np.errstate(all="ignore"):
        th = np.arccos(_dot(q1, q2))
        s = np.sin(th)
        A, B = np.sin((1 - u) * th) / s, np.sin(u * th) / s
    return (A[..., None] * q1 + B[..., None] * q2).astype(q1.dtype)


def _qpow(x, u):
    """x^u for a unit x = [cos phi, n sin phi]: [cos(u phi), n sin(u phi)]."""
    v = x[..., 1:]
    nv = np.linalg.norm(v, axis=-1)
    phi = np.arctan2(nv, x[..., 0])
    n = v / np.where(nv == 0, 1, nv)[..., None]
    return np.concatenate([np.cos(u * phi)[..., None], np.sin(u * phi)[..., None] * n], axis=-1)


def _slerp_power_wrong_order(q1, q2, u):
    """(q1^-1 q2)^u q1: the relative turn applied on the wrong side (q1 (q1^-1 q2)^u is slerp)."""
    q2 = _flip(q1, q2)
    m = np.asarray(Q.quat_mul(np.asarray(Q.quat_conjugate(q1)), q2))
    return np.asarray(Q.quat_mul(_qpow(m, u).astype(q1.dtype), q1)).astype(q1.dtype)


def _slerp_nlerp_near(q1, q2, u):
    """The engine shortcut: nlerp where q1 . q2' > 0.9995 (a 4D angle below 0.032), slerp elsewhere;
    angle errors of 1e-8 .. 1e-7 just under the threshold."""
    q2 = _flip(q1, q2)
    r = np.asarray(I.slerp(q1, q2, u))
    n = _unit((1 - u)[..., None] * q1 + u[..., None] * q2).astype(q1.dtype)
    return np.where((_dot(q1, q2) > 0.9995)[..., None], n, r).astype(q1.dtype)


def _slerp_normalises_inputs(q1, q2, u):
    return np.asarray(I.slerp(_unit(q1).astype(q1.dtype), _unit(q2).astype(q2.dtype), u))


def _slerp_clamps_u(q1, q2, u):
    return np.asarray(I.slerp(q1, q2, np.clip(u, 0, 1)))


# --- Euclidean Bezier ------------------------------------------------------------------------------

def _cubic_seed_matrix(points, u):
    """The seed's matrix, row 3 = [-3, 3, 3, 0]."""
    M = np.asarray([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 3, 3, 0], [1, 0, 0, 0]], dtype=points.dtype)
    mono = np.stack([u * u * u, u * u, u, np.ones_like(u)], axis=-1)  # (u^3 by np.power is the CPU's pow)
    return matmul(matmul(mono[..., None, :], M), points)[..., 0, :].astype(points.dtype)


def _clamps(fn):
    return lambda points, u: np.asarray(fn(points, np.clip(u, 0, 1)))


def _casteljau_one_level_short(points, u):
    """Two levels over p0, p1, p2: the quadratic of the first three points (p3 dropped)."""
    w = u[..., None]
    p = [points[..., j, :] for j in range(3)]
    while len(p) > 1:
        p = [(1 - w) * p[j] + w * p[j + 1] for j in range(len(p) - 1)]
    return p[0].astype(points.dtype)


def _casteljau_reversed(points, u):
    """u a + (1 - u) b: the curve run backwards."""
    return np.asarray(I.bezier_de_casteljau(points, (1 - u).astype(u.dtype)))


def _derivative_without_three(points, u):
    return (np.asarray(I.bezier_derivative(points, u)) / 3).astype(points.dtype)


def _derivative_reversed(points, u):
    """P'(1 - u): the parameter reversed."""
    return np.asarray(I.bezier_derivative(points, (1 - u).astype(u.dtype)))


# --- Bisect, Double, controls -------------------------------------------------------------------------

def _bisect_unnormalised(p, q):
    return ((p + q) / 2).astype(p.dtype)


def _bisect_long_arc(p, q):
    return -np.asarray(I.bisect(p, q))


def _bisect_normalises(p, q):
    return np.asarray(I.bisect(_unit(p).astype(p.dtype), _unit(q).astype(q.dtype)))


def _bisect_epsilon(p, q):
    s = p + q
    return (s / (np.linalg.norm(s, axis=-1, keepdims=True) + 1e-30)).astype(p.dtype)


def _bisect_weighted(p, q):
    """(2p + q) / |2p + q|: nearer p than q."""
    return _unit(2 * p + q).astype(p.dtype)


def _double_swapped(p, q):
    """2 (p . q) p - q: q reflected through p."""
    return (2 * _dot(p, q)[..., None] * p - q).astype(p.dtype)


def _double_normalises(p, q):
    return np.asarray(I.double(_unit(p).astype(p.dtype), _unit(q).astype(q.dtype)))


def _third(q, a, b):
    """The 1/3 step from q (impl's slerp): [slerp(q, a, 1/3), slerp(q, b, 1/3)]."""
    t = np.asarray(1 / 3, dtype=q.dtype)
    a, b = a.astype(q.dtype), b.astype(q.dtype)
    xp = xp_of(q)
    return np.stack([np.asarray(I.slerp_unchecked(xp, q, a, t)), np.asarray(I.slerp_unchecked(xp, q, b, t))],
                    axis=-2).astype(q.dtype)


def _controls_bisect_without_double(q_prev, q, q_next):
    """The seed's Bisect(q'_{n-1}, q_{n+1}) read with q' = q_{n-1}: abar_n the neighbours' midpoint (the 1/3
    step kept, so that only the reading of the prime is wrong)."""
    a = _unit(q_prev + q_next)
    b = 2 * _dot(a, q)[..., None] * q - a
    return _third(q, a, b)


def _controls_full_length(q_prev, q, q_next):
    """The seed's controls literally: abar_n, bbar_n at full length (no 1/3 step): the curve stops at each
    segment's midpoint for keys equally spaced on a great circle."""
    a = _unit(2 * _dot(q_prev, q)[..., None] * q - q_prev + q_next)
    b = 2 * _dot(a, q)[..., None] * q - a
    return np.stack([a, b], axis=-2).astype(q.dtype)


def _controls_b_swapped(q_prev, q, q_next):
    """b_n = Double(q_n, a_n) (q_n reflected through a_n) instead of Double(a_n, q_n)."""
    r = np.asarray(I.bezier_controls(q_prev, q, q_next)).copy()
    a = r[..., 0, :]
    r[..., 1, :] = 2 * _dot(q, a)[..., None] * a - q
    return r


def _controls_normalises(q_prev, q, q_next):
    return np.asarray(I.bezier_controls(*[_unit(x).astype(x.dtype) for x in (q_prev, q, q_next)]))


def _controls_epsilon(q_prev, q, q_next):
    d = 2 * _dot(q_prev, q)[..., None] * q - q_prev
    s = d + q_next
    a = s / (np.linalg.norm(s, axis=-1, keepdims=True) + 1e-30)
    b = 2 * _dot(a, q)[..., None] * q - a
    return np.stack([a, b], axis=-2).astype(q.dtype)


# --- the spherical curve ---------------------------------------------------------------------------------

def _sph_one_third(q0, a, b, q1, u):
    """The seed's construction literally: every slerp at 1/3, whatever u."""
    third = np.full(np.shape(u), 1 / 3, dtype=np.asarray(u).dtype)
    return np.asarray(I.sph_bezier(q0, a, b, q1, third))


def _sph_lerp(q0, a, b, q1, u, normalise=True):
    """Euclidean De Casteljau on the four quaternions (flipped into q0's hemisphere), then normalised."""
    p = [q0, _flip(q0, a), _flip(q0, b), _flip(q0, q1)]
    w = u[..., None]
    while len(p) > 1:
        p = [(1 - w) * p[j] + w * p[j + 1] for j in range(len(p) - 1)]
    return (_unit(p[0]) if normalise else p[0]).astype(q0.dtype)


def _sph_unnormalised(q0, a, b, q1, u):
    return _sph_lerp(q0, a, b, q1, u, normalise=False)


def _sph_nlerp_near(q0, a, b, q1, u):
    """De Casteljau with the engine shortcut inside: each slerp is nlerp where x . y' > 0.9995."""
    p = [q0, a, b, q1]
    while len(p) > 1:
        p = [_slerp_nlerp_near(p[j], p[j + 1], u) for j in range(len(p) - 1)]
    return p[0].astype(q0.dtype)


def _sph_drift(q0, a, b, q1, u):
    """The curve off by 4e-6 in w (about 70 ulp of float32 at 0.5, e.g. a float32 constant or a sloppy
    sin): inside quat.bezier's bound before it kept slerp's Lipschitz constants and theta factors exact."""
    r = np.asarray(I.sph_bezier(q0, a, b, q1, u)).copy()
    r[..., 0] += 4e-6
    return r.astype(q0.dtype)


def _sph_normalises(q0, a, b, q1, u):
    return np.asarray(I.sph_bezier(*[_unit(x).astype(x.dtype) for x in (q0, a, b, q1)], u))


def _sph_clamps_u(q0, a, b, q1, u):
    return np.asarray(I.sph_bezier(q0, a, b, q1, np.clip(u, 0, 1)))


SL = "quat.slerp"
PLANTED = [
    Planted("slerp_long_way", SL, _slerp_long_way,
            (f"{SL}:accuracy", f"{SL}:shortest_path", f"{SL}:sign_invariant", f"{SL}:seed_examples"),
            "the seed's formula with q2 as given: the long way round whenever q1 . q2 < 0",
            ("float32", "float64"), erratum="seed-slerp-long-way"),
    Planted("slerp_normalised", SL, _slerp_normalised, (f"{SL}:endpoints",),
            "the seed's 'normalize to regain unit quaternion' after slerp: u = 0 no longer gives q1 exactly",
            erratum="seed-slerp-normalize"),
    Planted("slerp_nlerp", SL, _slerp_nlerp, (f"{SL}:accuracy", f"{SL}:constant_velocity"),
            "normalised lerp: unit and on the arc, but the angle is not u theta"),
    Planted("slerp_lerp", SL, _slerp_lerp, (f"{SL}:accuracy", f"{SL}:unit_norm"),
            "(1 - u) q1 + u q2' unnormalised: cuts the chord, |q| < 1 inside"),
    Planted("slerp_naive", SL, _slerp_naive, (f"{SL}:accuracy", f"{SL}:identical"),
            "theta = acos(q1 . q2) and sin/sin with no limit: 0/0 at equal endpoints, NaN for a dot above 1"),
    Planted("slerp_power_wrong_order", SL, _slerp_power_wrong_order,
            (f"{SL}:accuracy", f"{SL}:great_circle", f"{SL}:endpoints", f"{SL}:reversal"),
            "(q1^-1 q2)^u q1: the relative rotation applied on the wrong side, off the great circle"),
    Planted("slerp_nlerp_near", SL, _slerp_nlerp_near, (f"{SL}:accuracy", f"{SL}:constant_velocity"),
            "nlerp where q1 . q2' > 0.9995 (a common engine shortcut): angle errors of 1e-8 .. 1e-7 at small angles"),
    Planted("slerp_normalises_inputs", SL, _slerp_normalises_inputs, (f"{SL}:rejects_q1", f"{SL}:rejects_q2"),
            "normalises q1 and q2 silently (a non-unit quaternion is a caller's bug it hides)"),
    Planted("slerp_clamps_u", SL, _slerp_clamps_u, (f"{SL}:rejects_u",), "clamps u to [0, 1] silently"),
    float32_inside(SL, (f"{SL}:accuracy",)),
    nan_swallowed(SL),
    Planted("cubic_seed_matrix", "bezier.cubic", _cubic_seed_matrix,
            ("bezier.cubic:accuracy", "bezier.cubic:seed_examples", "bezier.cubic:endpoints",
             "bezier.cubic:matches_de_casteljau", "bezier.cubic:affine_invariance"),
            "the seed's basis matrix, third row [-3, 3, 3, 0]: P(1) = 3 p2 + p3", ("float32", "float64"),
            erratum="seed-bezier-matrix-row3"),
    Planted("cubic_clamps_u", "bezier.cubic", _clamps(I.bezier_cubic), ("bezier.cubic:rejects",),
            "clamps u to [0, 1] silently"),
    nan_swallowed("bezier.cubic"),
    float32_inside("bezier.cubic", ("bezier.cubic:accuracy",)),
    Planted("casteljau_one_level_short", "bezier.de_casteljau", _casteljau_one_level_short,
            ("bezier.de_casteljau:accuracy", "bezier.de_casteljau:seed_examples", "bezier.de_casteljau:endpoints"),
            "the quadratic of p0, p1, p2 (p3 dropped): a level short"),
    Planted("casteljau_reversed", "bezier.de_casteljau", _casteljau_reversed,
            ("bezier.de_casteljau:accuracy", "bezier.de_casteljau:endpoints"),
            "u a + (1 - u) b in each lerp: the curve backwards"),
    Planted("casteljau_clamps_u", "bezier.de_casteljau", _clamps(I.bezier_de_casteljau),
            ("bezier.de_casteljau:rejects",), "clamps u to [0, 1] silently"),
    nan_swallowed("bezier.de_casteljau"),
    Planted("derivative_without_three", "bezier.derivative", _derivative_without_three,
            ("bezier.derivative:accuracy", "bezier.derivative:seed_examples", "bezier.derivative:endpoint_derivatives"),
            "the factor 3 of P'(u) = 3 [...] forgotten"),
    Planted("derivative_reversed", "bezier.derivative", _derivative_reversed,
            ("bezier.derivative:accuracy", "bezier.derivative:endpoint_derivatives", "bezier.derivative:c1"),
            "P'(1 - u): the parameter reversed"),
    Planted("derivative_clamps_u", "bezier.derivative", _clamps(I.bezier_derivative), ("bezier.derivative:rejects",),
            "clamps u to [0, 1] silently"),
    nan_swallowed("bezier.derivative"),
    Planted("bisect_unnormalised", "quat.bisect", _bisect_unnormalised, ("quat.bisect:accuracy", "quat.bisect:unit"),
            "(p + q) / 2: the chord's midpoint, not the arc's"),
    Planted("bisect_long_arc", "quat.bisect", _bisect_long_arc, ("quat.bisect:accuracy", "quat.bisect:seed_examples"),
            "-(p + q) / |p + q|: the midpoint of the other arc"),
    Planted("bisect_weighted", "quat.bisect", _bisect_weighted, ("quat.bisect:accuracy", "quat.bisect:equidistant"),
            "(2p + q) / |2p + q|: nearer p than q"),
    Planted("bisect_normalises", "quat.bisect", _bisect_normalises, ("quat.bisect:rejects_p", "quat.bisect:rejects_q"),
            "normalises p and q silently"),
    Planted("bisect_epsilon", "quat.bisect", _bisect_epsilon, ("quat.bisect:rejects_antipodal",),
            "adds 1e-30 to |p + q| 'to avoid division by zero': q = -p silently gives 0"),
    nan_swallowed("quat.bisect"),
    Planted("double_swapped", "quat.double", _double_swapped,
            ("quat.double:accuracy", "quat.double:reflection", "quat.double:seed_examples"),
            "2 (p . q) p - q: q reflected through p"),
    Planted("double_normalises", "quat.double", _double_normalises, ("quat.double:rejects_p", "quat.double:rejects_q"),
            "normalises p and q silently"),
    nan_swallowed("quat.double"),
    Planted("controls_bisect_without_double", "quat.bezier_controls", _controls_bisect_without_double,
            ("quat.bezier_controls:accuracy", "quat.bezier_controls:constant_speed"),
            "the seed's Bisect(q'_{n-1}, q_{n+1}) with q' read as q_{n-1}: a_n the neighbours' midpoint",
            erratum="seed-bisect-prime"),
    Planted("controls_full_length", "quat.bezier_controls", _controls_full_length,
            ("quat.bezier_controls:accuracy", "quat.bezier_controls:constant_speed"),
            "the seed's controls at full length (no 1/3 step): the curve stops at each segment's midpoint",
            ("float32", "float64"), erratum="seed-controls-one-third"),
    Planted("controls_b_swapped", "quat.bezier_controls", _controls_b_swapped,
            ("quat.bezier_controls:accuracy", "quat.bezier_controls:c1"),
            "b_n = Double(q_n, a_n): q_n reflected through a_n, not a_n through q_n"),
    Planted("controls_normalises", "quat.bezier_controls", _controls_normalises,
            ("quat.bezier_controls:rejects_q_prev", "quat.bezier_controls:rejects_q",
             "quat.bezier_controls:rejects_q_next"), "normalises the three keys silently"),
    Planted("controls_epsilon", "quat.bezier_controls", _controls_epsilon, ("quat.bezier_controls:rejects_antipodal",),
            "adds 1e-30 to the norm in Bisect: Double(q_prev, q) = -q_next silently gives a_n = 0"),
    nan_swallowed("quat.bezier_controls"),
    Planted("sph_bezier_one_third", "quat.bezier", _sph_one_third,
            ("quat.bezier:accuracy", "quat.bezier:endpoints", "quat.bezier:reduces_to_slerp"),
            "the seed's De Casteljau on the sphere literally: slerp at 1/3 at every level, whatever u",
            ("float32", "float64"), erratum="seed-de-casteljau-one-third"),
    Planted("sph_bezier_lerp", "quat.bezier", _sph_lerp, ("quat.bezier:accuracy", "quat.bezier:reduces_to_slerp"),
            "Euclidean De Casteljau on the quaternions, normalised: on the sphere, not the spherical curve"),
    Planted("sph_bezier_nlerp_near", "quat.bezier", _sph_nlerp_near,
            ("quat.bezier:accuracy", "quat.bezier:reduces_to_slerp"),
            "each slerp of the construction nlerp where x . y' > 0.9995 (the engine shortcut inside)"),
    Planted("sph_bezier_drift", "quat.bezier", _sph_drift, ("quat.bezier:accuracy", "quat.bezier:reduces_to_slerp"),
            "the curve off by 4e-6 absolute in float32 (about 70 ulp): caught only with the tightened bound",
            ("float32",)),
    Planted("sph_bezier_unnormalised", "quat.bezier", _sph_unnormalised, ("quat.bezier:unit_norm",),
            "Euclidean De Casteljau on the quaternions, not normalised: inside the sphere"),
    Planted("sph_bezier_normalises", "quat.bezier", _sph_normalises,
            ("quat.bezier:rejects_q0", "quat.bezier:rejects_a", "quat.bezier:rejects_b", "quat.bezier:rejects_q1"),
            "normalises the control quaternions silently"),
    Planted("sph_bezier_clamps_u", "quat.bezier", _sph_clamps_u, ("quat.bezier:rejects_u",),
            "clamps u to [0, 1] silently"),
    nan_swallowed("quat.bezier"),
]
