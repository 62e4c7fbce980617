"""Chapter 9 of the seed: interpolation. Spherical linear interpolation (slerp) of unit quaternions
along the shorter great arc, cubic Bezier curves in Euclidean space (the seed's matrix form, De
Casteljau's construction and the derivative), and Bezier curves on the 4D sphere: Shoemake's Bisect
and Double, the automatic interior control points a_n, b_n, and De Casteljau by repeated slerp.

Quaternions are chapter 8's (scalar first, Hamilton); q1, q2 and every other quaternion input here
must be unit by chapter 8's rule (spec.quaternions.QUAT_UNIT_CHECK on the computed q . q), checked
and never normalised; the oracles use the inputs as given (the formula evaluated exactly on the
target's floats). The parameter u of every curve lies in [0, 1] (interpolation, not extrapolation:
outside it is rejected, naming u, as chapter 1's affine.interpolate does with t).

The angle of slerp is the 4D angle between q1 and q2' (q2' = q2, or -q2 where q1 . q2 < 0: the
shorter arc, theta in [0, pi/2], a rotation by at most pi), measured stably as
theta = 2 atan2(|q1 - q2'|, |q1 + q2'|), never acos(q1 . q2) (which loses half the digits near 0 and
returns NaN for a rounded q1 . q2 just above 1). Every float input must be finite (FINITE_RULE)."""
from __future__ import annotations

from fractions import Fraction

from . import conventions as C
from .exact import MP, fmt, to_fraction, to_mp, unit_roundoff, vdot
from .formula import Arg, Erratum, Example, Formula, Output, Tolerance, register, require_finite
from .planes import is_unit, unit_rule
from .quaternions import QUAT_CONVENTION

SEC_SLERP = ("Spherical Linear Interpolation (slerp): slerp(q1, q2, u) = "
             "sin((1-u) theta)/sin(theta) q1 + sin(u theta)/sin(theta) q2")
SEC_SHORT = "Spherical Linear Interpolation (slerp): Slerp can go the LONG way! Have to go the short way q1 . q2 > 0"
SEC_BEZ = "Bezier Interpolation in Euclidean Space: P(u) = [u^3 u^2 u 1] M [p0 p1 p2 p3]^T"
SEC_CASTELJAU = "De Casteljau Construction of Bezier Curve: constructing Bezier curve by multiple linear interpolation"
SEC_DERIV = "Bezier Interpolation in Euclidean Space: P'(0) = 3(p1 - p0), P'(1) = 3(p3 - p2)"
SEC_BISECT = "Bezier Interpolation on 4D sphere: Bisect the span"
SEC_DOUBLE = "Bezier Interpolation on 4D sphere: Double the arc"
SEC_CONTROLS = "Bezier Interpolation on 4D sphere: automatically generating interior (spherical) control points"
SEC_SPH_CASTELJAU = "De Casteljau Construction on 4D Sphere: p1 = slerp(q_n, a_n, 1/3), ..., p = slerp(p12, p23, 1/3)"

Z, ONE = Fraction(0), Fraction(1)
U_RULE = "must lie in [0, 1] (a curve segment is interpolated, not extrapolated)"
ANTIPODAL_RULE = "must not be -p: p + q = 0 has no direction to bisect"
CONTROL_RULE = "must not be -Double(q_prev, q): Bisect(Double(q_prev, q), q_next) has no direction"

# The cubic Bezier basis matrix (P(u) = [u^3 u^2 u 1] M [p0 p1 p2 p3]^T)
BEZIER_M = [[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 3, 0, 0], [1, 0, 0, 0]]
SEED_BEZIER_M = [[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 3, 3, 0], [1, 0, 0, 0]]  # the seed's, row 3 wrong


def _mp(x):
    return x if hasattr(x, "_mpf_") else to_mp(to_fraction(x))


def _mpv(v):
    return [_mp(x) for x in v]


def _norm(v):
    return MP.sqrt(sum((x * x for x in v), MP.mpf(0)))


def unit_domain(*names):
    """dtype -> domain: every quaternion named is unit to that dtype's accuracy, and u in [0, 1]."""
    def for_dtype(dtype):
        u = unit_roundoff(dtype)

        def dom(**ex):
            if "u" in ex and not (0 <= to_fraction(ex["u"]) <= 1):
                return False
            return all(is_unit(ex[n], u) for n in names)

        return dom

    return for_dtype


# --- slerp -----------------------------------------------------------------------------------------

def flip(q1, q2):
    """q2' = q2, or -q2 where q1 . q2 < 0 (exactly; the tie q1 . q2 = 0 keeps q2)."""
    d = vdot(q1, q2) if not any(hasattr(x, "_mpf_") for x in list(q1) + list(q2)) else sum(
        (_mp(a) * _mp(b) for a, b in zip(q1, q2)), MP.mpf(0))
    return [-x for x in q2] if d < 0 else list(q2)


def slerp_angle(q1, q2):
    """theta = 2 atan2(|q1 - q2|, |q1 + q2|) (q2 already on q1's side)."""
    a, b = _mpv(q1), _mpv(q2)
    return 2 * MP.atan2(_norm([x - y for x, y in zip(a, b)]), _norm([x + y for x, y in zip(a, b)]))


def slerp_weights(theta, u):
    """(A, B) = (sin((1-u) theta) / sin(theta), sin(u theta) / sin(theta)); (1 - u, u) at theta = 0."""
    u = _mp(u)
    if theta == 0:
        return 1 - u, u
    s = MP.sin(theta)
    return MP.sin((1 - u) * theta) / s, MP.sin(u * theta) / s


def slerp_exact(q1, q2, u, shortest=True):
    """slerp on the given (exact or mpf) quaternions, along the shorter arc."""
    q2 = flip(q1, q2) if shortest else list(q2)
    A, B = slerp_weights(slerp_angle(q1, q2), u)
    return [A * _mp(a) + B * _mp(b) for a, b in zip(q1, q2)]


def _slerp(q1, q2, u):
    return slerp_exact(q1, q2, u)


def _xcot(x):
    """x cot x (1 at x = 0)."""
    return MP.mpf(1) if x == 0 else x * MP.cos(x) / MP.sin(x)


def slerp_scale(q1, q2, u):
    """Per component, in units of u: k_A A |q1_i| + k_B B |q2_i| with k = 11 + 10 f + 2 g, f = x cot x -
    theta cot theta (theta's error in ln A, x = (1 - u) theta; for B x = u theta) and g = 1 - x cot x (the
    rounding of 1 - u and of the product x), both in [0, 1]: see quat.slerp's why."""
    q2 = flip(q1, q2)
    th = slerp_angle(q1, q2)
    A, B = slerp_weights(th, u)
    um = _mp(u)
    t = _xcot(th)
    kA = 11 + 10 * (_xcot((1 - um) * th) - t) + 2 * (1 - _xcot((1 - um) * th))
    kB = 11 + 10 * (_xcot(um * th) - t) + 2 * (1 - _xcot(um * th))
    return [kA * abs(A * _mp(a)) + kB * abs(B * _mp(b)) for a, b in zip(q1, q2)]


def slerp_lipschitz(x, y, u):
    """(L_x, L_y): the 2-norms of slerp's Jacobians in x and in y (theta <= pi/2, u in [0, 1]), all directions
    including the radial one. In the plane of x and y, a radial change of x by e moves the answer by A e x^
    (theta does not change to first order: |x - y| and |x + y| scale alike), a change along the arc by
    (1 - u) e along the arc at the answer, at angle u theta from x^; off the plane by A e. So L_x is the
    larger of A and the norm of [[A^2, A a s], [A a s, a^2]]^(1/2), a = 1 - u, s = sin(u theta); L_y the same
    with B, u and sin((1 - u) theta). L_x exceeds 1 slightly near theta = pi/2, u = 0 (1.003 at theta = 1.5,
    u = 0.01); L_x + L_y is about 1 for small theta."""
    y = flip(x, y)
    th = slerp_angle(x, y)
    A, B = slerp_weights(th, u)
    um = _mp(u)

    def opn(W, w, sn):
        m = (W * W + w * w) / 2
        d = MP.sqrt(((W * W - w * w) / 2) ** 2 + (W * w * sn) ** 2)
        return max(MP.sqrt(m + d), abs(W))

    return opn(A, 1 - um, MP.sin(um * th)), opn(B, um, MP.sin((1 - um) * th))


SLERP_C = 1.05

register(Formula(
    id="quat.slerp",
    title="Spherical linear interpolation of unit quaternions along the shorter arc",
    chapter=9,
    section=SEC_SLERP,
    statement=r"\mathrm{slerp}(q_1, q_2, u) = \frac{\sin(1-u)\theta}{\sin\theta} q_1 + "
              r"\frac{\sin u\theta}{\sin\theta} q_2', "
              r"\ q_2' = -q_2 \text{ if } q_1\cdot q_2 < 0, \text{ else } q_2,\ "
              r"\theta = 2\,\mathrm{atan2}(\|q_1 - q_2'\|, \|q_1 + q_2'\|)",
    inputs=(Arg("q1", (4,), "unit_quaternion", f"unit: |(|q1| - 1)| <= {C.UNIT_TOL} u"),
            Arg("q2", (4,), "unit_quaternion", f"unit: |(|q2| - 1)| <= {C.UNIT_TOL} u"),
            Arg("u", (), "parameter", "u in [0, 1]")),
    output=Output("q", (4,), "quaternion"),
    oracle=_slerp,
    tolerance=Tolerance(
        c=SLERP_C,
        condition=r"kappa_i = (k_A A |q1_i| + k_B B |q2_i|) / |slerp_i|, A, B <= 1 the two weights, k in [11, 23] "
                  r"(see why): slerp is well conditioned in q1, q2 (theta <= pi/2) and its weights are "
                  r"insensitive to theta near 0",
        why="|q1 -+ q2| (a rounded difference per component, four squares, three sums, a sqrt): 4u relative "
            "each; atan2 of them: (sin phi cos phi / phi)(4u + 4u) <= 8u relative, plus its own ulp (2u): "
            "theta within 10u relative. A = a sinc(a theta) / sinc(theta), a = 1 - u (u), the product a theta "
            "(u), two sinc (sin/x or the even series below |x| = 1/2: 3u each) and a product and a quotient "
            "(2u); theta's error enters ln A with the factor f = x cot x - theta cot theta in [0, 1] (10 f u: "
            "about 10 (1 - a^2) theta^2 / 3 u for small theta, not 10u), a's and the product's with "
            "g = 1 - x cot x in [0, 1] (2 g u): A within k_A = 9 + 10 f + 2 g u relative, B likewise (x = u "
            "theta). A q1_i + B q2_i: two products and a sum, 2u of the scale. Total (k_A + 2) A|q1_i| + "
            "(k_B + 2) B|q2_i| (at most 23u of A|q1_i| + B|q2_i|, the bound before f and g were kept exact), "
            "held in the scale in units of u; c = 1.05 for second-order terms. Underflow: u subnormal makes "
            "u theta, u s / s0 and B q2_i round absolutely (eta/2 each), A q1_i too, and the sum: at most 3 eta "
            "per component (eta_scale 3; a thorough run measured about 1 eta where the bound had 1)",
        scale=slerp_scale,
        eta_scale=lambda q1, q2, u: 3,
    ),
    conventions=(QUAT_CONVENTION, "shortest path: q2 is negated where q1 . q2 < 0 (ties at q1 . q2 = 0 keep q2)"),
    dtype_domain=unit_domain("q1", "q2"),
    bad_input=(("q1", unit_rule("q1")), ("q2", unit_rule("q2")), ("u", U_RULE)),
    errata=(
        Erratum(
            key="seed-slerp-long-way",
            seed_says="slerp(q1, q2, u) = sin((1-u) theta)/sin(theta) q1 + sin(u theta)/sin(theta) q2 (theta "
                      "not defined); 'Slerp can go the LONG way! Have to go the short way q1 . q2 > 0'",
            correct="theta is the 4D angle between q1 and q2' with q2' = -q2 where q1 . q2 < 0 (kept at 0): "
                    "theta in [0, pi/2], the arc of a rotation by at most pi; the formula with q2 as given "
                    "interpolates the long way (a turn of 2 pi - alpha) whenever q1 . q2 < 0",
            why="q and -q are one rotation, so the formula must not depend on q2's sign: slerp(q1, -q2, u) "
                "is the same rotation as slerp(q1, q2, u) only with the flip. quat.slerp:shortest_path, "
                "quat.slerp:sign_invariant and quat.slerp:accuracy fail the literal formula",
            literal="slerp_long_way",
        ),
        Erratum(
            key="seed-slerp-normalize",
            seed_says="'Normalize to regain unit quaternion' (after the slerp formula)",
            correct="slerp of unit quaternions is unit (A^2 + B^2 + 2AB cos theta = 1): nothing needs "
                    "normalising; the inputs are checked, and the endpoints are exact: u = 0 gives q1 and "
                    "u = 1 gives q2' bit for bit",
            why="normalising the result (the step lerp, nlerp, needs) divides by a computed norm that is "
                "1 only to within rounding, so slerp(q1, q2, 0) is no longer q1 exactly; normalising the "
                "inputs hides a caller's non-unit quaternion. quat.slerp:endpoints fails the literal step",
            literal="slerp_normalised",
        ),
    ),
    examples=(
        Example({"q1": [1, 0, 0, 0], "q2": [0, 0, 0, 1], "u": 0}, [1, 0, 0, 0], "endpoint: u = 0 gives q1"),
        Example({"q1": [1, 0, 0, 0], "q2": [0, 0, 0, 1], "u": 1}, [0, 0, 0, 1], "endpoint: u = 1 gives q2"),
        Example({"q1": [1, 0, 0, 0], "q2": [-1, 0, 0, 0], "u": 0.5}, [1, 0, 0, 0],
                "seed: identity is 1 and -1; the short way from 1 to -1 stays at 1"),
    ),
    notes="u = 0 and u = 1 give q1 and q2' exactly (A = sinc/sinc = 1, B = 0). At theta = 0 (q2' = q1) "
          "the weights are 1 - u and u (the limit; impl's sinc series is smooth there, so gradients are "
          "finite and right at equal and nearly equal endpoints). Shortest path: the computed q1 . q2 < 0 "
          "negates q2, and 0 (either sign) keeps it; where |q1 . q2| is within its rounding error "
          "(gamma_4 sum |q1_i q2_i|) of 0 either side is right (quat.slerp:accuracy accepts both). The "
          "derivative does not exist across q1 . q2 = 0 (the answer jumps between the two arcs); impl "
          "returns that of the branch taken (q2 kept at exactly 0). u outside [0, 1] is rejected.",
))


# --- Euclidean Bezier --------------------------------------------------------------------------------

def _pts(points):
    return [[to_fraction(x) for x in row] for row in points]


def bernstein(u):
    u = to_fraction(u)
    v = 1 - u
    return [v ** 3, 3 * u * v * v, 3 * u * u * v, u ** 3]


def cubic(points, u):
    b = bernstein(u)
    P = _pts(points)
    return [sum((b[j] * P[j][i] for j in range(4)), Z) for i in range(3)]


def matrix_form(points, u, M=BEZIER_M):
    P = _pts(points)
    u = to_fraction(u)
    mono = [u ** 3, u ** 2, u, ONE]
    return [sum((mono[k] * M[k][j] * P[j][i] for k in range(4) for j in range(4)), Z) for i in range(3)]


def _casteljau_scale(points, u):
    b = bernstein(u)
    P = _pts(points)
    return [sum((b[j] * abs(P[j][i]) for j in range(4)), Z) for i in range(3)]


def _derivative(points, u):
    P = _pts(points)
    u = to_fraction(u)
    v = 1 - u
    b = [v * v, 2 * u * v, u * u]
    d = [[3 * (P[j + 1][i] - P[j][i]) for i in range(3)] for j in range(3)]
    return [sum((b[j] * d[j][i] for j in range(3)), Z) for i in range(3)]


def _derivative_scale(points, u):
    P = _pts(points)
    u = to_fraction(u)
    v = 1 - u
    b = [v * v, 2 * u * v, u * u]
    return [sum((b[j] * abs(3 * (P[j + 1][i] - P[j][i])) for j in range(3)), Z) for i in range(3)]


def _u_domain(points, u):
    return 0 <= to_fraction(u) <= 1


def _differences_domain(dtype):
    """u in [0, 1], and the differences 3 |p_{j+1} - p_j| representable."""
    fmax = fmt(dtype)[2]

    def dom(points, u):
        if not _u_domain(points, u):
            return False
        P = _pts(points)
        return all(3 * abs(P[j + 1][i] - P[j][i]) <= fmax for j in range(3) for i in range(3))

    return dom


POINTS = Arg("points", (4, 3), "point", "four control points p0, p1, p2, p3 (rows)")
U_ARG = Arg("u", (), "parameter", "u in [0, 1]")

register(Formula(
    id="bezier.cubic",
    title="The cubic Bezier curve in the seed's matrix form P(u) = [u^3 u^2 u 1] M [p0 p1 p2 p3]^T",
    chapter=9,
    section=SEC_BEZ,
    statement=r"P(u) = [u^3\ u^2\ u\ 1] \begin{pmatrix} -1 & 3 & -3 & 1 \\ 3 & -6 & 3 & 0 \\ -3 & 3 & 0 & 0 \\ "
              r"1 & 0 & 0 & 0 \end{pmatrix} \begin{pmatrix} p_0 \\ p_1 \\ p_2 \\ p_3 \end{pmatrix} = "
              r"\sum_j \binom{3}{j} u^j (1-u)^{3-j} p_j",
    inputs=(POINTS, U_ARG),
    output=Output("P(u)", (3,), "point"),
    oracle=cubic,
    tolerance=Tolerance(
        c=10.0,
        condition=r"kappa_i = \sum_j B_j(u) |p_{j,i}| / |P_i(u)| (B_j the Bernstein weights, all >= 0): the "
                  r"problem's, as for bezier.de_casteljau",
        why="impl evaluates the same polynomial in the Bernstein form: v = 1 - u (exact for u >= 1/2, else "
            "within u), the weights v^3, 3u v^2, 3u^2 v, u^3 within 5u each, the products by p_j and three "
            "sums: within 9u of sum_j B_j(u) |p_j|, c = 10. Underflowed products add eta each (a few), inside "
            "c eta. The matrix form as written (monomial coefficients c = M p, then Horner) cancels: |c_k| "
            "reaches 8 max|p| while P(u) stays in the hull, so its error is u times the large points even "
            "where the answer is made of the small ones (points of 1e64 beside 1e44 at u ~ 1, or a point of "
            "1e-38 at u = 1 beside points of 1); that is the algorithm's, not the problem's (the tolerance "
            "lint found the seed's wrong matrix row, and zero, passing the monomial bound there)",
        scale=_casteljau_scale,
    ),
    conventions=(C.COLUMN_VECTORS, "control points are rows p0..p3 of points; u in [0, 1]"),
    domain=_u_domain,
    bad_input=(("u", U_RULE),),
    errata=(Erratum(
        key="seed-bezier-matrix-row3",
        seed_says="M = [[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 3, 3, 0], [1, 0, 0, 0]]",
        correct="the third row is [-3, 3, 0, 0]: the coefficient of u is 3(p1 - p0), so that P'(0) = "
                "3(p1 - p0) (the seed's own next line) and every column but the last sums to 0 (P(1) = p3)",
        why="with the seed's row, P(1) = 3 p2 + p3 and P'(0) = -3 p0 + 3 p1 + 3 p2: the curve does not end "
            "at p3, and its rows are not the Bernstein basis (3u(1-u)^2 expands to 3u - 6u^2 + 3u^3). "
            "bezier.cubic:accuracy, :endpoints and :matches_de_casteljau fail the literal matrix",
        literal="cubic_seed_matrix",
    ),),
    examples=(
        Example({"points": [[0, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0]], "u": 0}, [0, 0, 0], "endpoint: P(0) = p0"),
        Example({"points": [[0, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0]], "u": 1}, [4, 0, 0], "endpoint: P(1) = p3"),
        Example({"points": [[0, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0]], "u": 0.5}, [2, Fraction(3, 2), 0],
                "midpoint: (p0 + 3 p1 + 3 p2 + p3) / 8"),
    ),
    notes="The matrix form is the Bernstein form expanded in monomials; both are the same curve "
          "(bezier.cubic:matches_de_casteljau). Affine invariant: the curve of transformed control points "
          "is the transformed curve (the basis sums to 1).",
))

register(Formula(
    id="bezier.de_casteljau",
    title="De Casteljau's construction of the cubic Bezier curve: three levels of linear interpolation",
    chapter=9,
    section=SEC_CASTELJAU,
    statement=r"p_{j}^{(r)} = (1-u) p_j^{(r-1)} + u p_{j+1}^{(r-1)},\ p_j^{(0)} = p_j,\ P(u) = p_0^{(3)}",
    inputs=(POINTS, U_ARG),
    output=Output("P(u)", (3,), "point"),
    oracle=cubic,
    tolerance=Tolerance(
        c=10.0,
        condition=r"kappa_i = \sum_j B_j(u) |p_{j,i}| / |P_i(u)| (B_j the Bernstein weights, all >= 0)",
        why="each lerp (1 - u) a + u b adds at most 3u relative to (1 - u)|a| + u|b| (1 - u rounded, two "
            "products, a sum) and passes on the errors of a and b with weights summing to 1: after three "
            "levels 9u sum_j B_j(u) |p_j|, c = 10. Underflowed products: eta each, a few",
        scale=_casteljau_scale,
    ),
    conventions=(C.COLUMN_VECTORS, "control points are rows p0..p3 of points; u in [0, 1]"),
    domain=_u_domain,
    bad_input=(("u", U_RULE),),
    examples=(
        Example({"points": [[0, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0]], "u": 0.5}, [2, Fraction(3, 2), 0],
                "midpoint: (p0 + 3 p1 + 3 p2 + p3) / 8"),
    ),
    notes="Numerically the better form: every intermediate is a convex combination, so the error is "
          "relative to the points' magnitudes, never to the monomial coefficients'.",
))

register(Formula(
    id="bezier.derivative",
    title="The derivative P'(u) of the cubic Bezier curve: 3 times the quadratic curve of the differences",
    chapter=9,
    section=SEC_DERIV,
    statement=r"P'(u) = 3\left[(1-u)^2 (p_1 - p_0) + 2u(1-u)(p_2 - p_1) + u^2 (p_3 - p_2)\right],\ "
              r"P'(0) = 3(p_1 - p_0),\ P'(1) = 3(p_3 - p_2)",
    inputs=(POINTS, U_ARG),
    output=Output("P'(u)", (3,), "vector"),
    oracle=_derivative,
    tolerance=Tolerance(
        c=9.0,
        condition=r"kappa_i = \sum_j B^2_j(u) |d_{j,i}| / |P'_i(u)|, d_j = 3(p_{j+1} - p_j)",
        why="d_j = 3 (p_{j+1} - p_j): a rounded difference and a product, 2u relative to d_j; two levels "
            "of lerp (3u each, as bezier.de_casteljau): 8u sum_j B^2_j |d_j|, c = 9",
        scale=_derivative_scale,
    ),
    conventions=(C.COLUMN_VECTORS, "control points are rows p0..p3 of points; u in [0, 1]"),
    dtype_domain=_differences_domain,
    bad_input=(("u", U_RULE),),
    errata=(Erratum(
        key="seed-colinear-c1",
        seed_says="'Colinearity of the control points at either side of an endpoint guarantees the 1st order "
                  "continuity', with P'(0) = 3(p1 - p0), P'(1) = 3(p3 - p2)",
        correct="collinearity of p2, p3 = q0, q1 (with p3 between them) makes the tangent directions agree "
                "(G1); the first derivatives agree (C1) only if also p3 - p2 = q1 - q0, i.e. p3 is the "
                "midpoint of p2 and q1",
        why="by the seed's own endpoint derivatives, P'(1) = 3(p3 - p2) and Q'(0) = 3(q1 - q0) are parallel "
            "but of different lengths when |q1 - q0| != |p3 - p2|; tests/test_interpolation.py shows it, and "
            "bezier.derivative:c1 checks the midpoint condition",
    ),),
    examples=(
        Example({"points": [[0, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0]], "u": 0}, [3, 6, 0],
                "seed: P'(0) = 3(p1 - p0)"),
        Example({"points": [[0, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0]], "u": 1}, [3, -6, 0],
                "seed: P'(1) = 3(p3 - p2)"),
    ),
    notes="Colinearity: two segments (p0..p3) and (q0..q3) with p3 = q0 and p2, p3, q1 collinear with p3 "
          "the midpoint of p2 and q1 have P'(1) = Q'(0) (C1; the seed's 'colinearity ... guarantees the 1st "
          "order continuity' needs the equal lengths for C1, collinearity alone gives G1).",
))


# --- Bisect, Double ------------------------------------------------------------------------------------

def bisect(p, q):
    s = [_mp(a) + _mp(b) for a, b in zip(p, q)]
    n = _norm(s)
    return [x / n for x in s]


def _bisect_scale(p, q):
    return [abs(x) for x in bisect(p, q)]


def _bisect_domain(dtype):
    u = unit_roundoff(dtype)
    return lambda p, q: is_unit(p, u) and is_unit(q, u) and any(to_fraction(a) + to_fraction(b) != 0
                                                                for a, b in zip(p, q))


register(Formula(
    id="quat.bisect",
    title="Bisect(p, q) = (p + q) / |p + q|: the midpoint of the arc from p to q",
    chapter=9,
    section=SEC_BISECT,
    statement=r"\mathrm{Bisect}(p, q) = \frac{p + q}{\|p + q\|}",
    inputs=(Arg("p", (4,), "unit_quaternion", f"unit: |(|p| - 1)| <= {C.UNIT_TOL} u"),
            Arg("q", (4,), "unit_quaternion", "unit, and q != -p")),
    output=Output("Bisect", (4,), "quaternion"),
    oracle=bisect,
    tolerance=Tolerance(
        c=7.0,
        condition="kappa = 1 componentwise: the inputs are exact, so p + q is one rounding per component "
                  "even where it cancels (p, q nearly antipodal)",
        why="s = p + q: u relative per component; s scaled exactly by a power of two (core.to_binade), "
            "|s| from four squares, three sums and a sqrt: 3u relative, plus u from the components' own "
            "rounding; the quotient u: 6u |Bisect_i|, c = 7",
        scale=_bisect_scale,
    ),
    conventions=(QUAT_CONVENTION,),
    dtype_domain=_bisect_domain,
    bad_input=(("p", unit_rule("p")), ("q", unit_rule("q")), ("q", ANTIPODAL_RULE)),
    examples=(Example({"p": [0, 1, 0, 0], "q": [0, 1, 0, 0]}, [0, 1, 0, 0], "Bisect(q, q) = q"),),
    notes="Bisect of the shorter arc only where p . q >= 0; for p . q < 0 it bisects the long arc (the seed "
          "applies it to q_n's neighbours on one side, which the caller keeps in one hemisphere). "
          "p + q = 0 (q = -p exactly) raises, naming q.",
))


def double(p, q):
    d = sum((_mp(a) * _mp(b) for a, b in zip(p, q)), MP.mpf(0))
    return [2 * d * _mp(b) - _mp(a) for a, b in zip(p, q)]


def _double_scale(p, q):
    D = sum((abs(_mp(a) * _mp(b)) for a, b in zip(p, q)), MP.mpf(0))
    return [2 * abs(_mp(b)) * D + abs(_mp(a)) for a, b in zip(p, q)]


register(Formula(
    id="quat.double",
    title="Double(p, q) = 2 (p . q) q - p: the reflection of p through q (q is the arc's midpoint)",
    chapter=9,
    section=SEC_DOUBLE,
    statement=r"\mathrm{Double}(p, q) = 2 (p \cdot q)\, q - p",
    inputs=(Arg("p", (4,), "unit_quaternion", f"unit: |(|p| - 1)| <= {C.UNIT_TOL} u"),
            Arg("q", (4,), "unit_quaternion", f"unit: |(|q| - 1)| <= {C.UNIT_TOL} u")),
    output=Output("Double", (4,), "quaternion"),
    oracle=double,
    tolerance=Tolerance(
        c=8.0,
        condition=r"kappa_i = (2 |q_i| \sum_j |p_j q_j| + |p_i|) / |Double_i|",
        why="p . q within gamma_4 D (D = sum |p_j q_j|); 2 (p . q) exact; times q_i (u) and minus p_i (u): "
            "8u |q_i| D + 2u |q_i| D + u (2 D |q_i| + |p_i|) <= 7u (2 |q_i| D + |p_i|), c = 8",
        scale=_double_scale,
    ),
    conventions=(QUAT_CONVENTION,),
    dtype_domain=unit_domain("p", "q"),
    bad_input=(("p", unit_rule("p")), ("q", unit_rule("q"))),
    examples=(Example({"p": [1, 0, 0, 0], "q": [0, 1, 0, 0]}, [-1, 0, 0, 0], "Double(1, i) = -1 (p . q = 0)"),),
    notes="The seed's double(q_{n-1}, q_n) = 2 (q_{n-1} . q_n) q_n - q_{n-1} is right: for unit q it is the "
          "reflection of p in the line through q, so q = Bisect(p, Double(p, q)) where p . q > 0, and "
          "Double(Double(p, q), q) = p.",
))


# --- the interior control points -------------------------------------------------------------------------

THIRD = Fraction(1, 3)


def _controls_full(q_prev, q, q_next):
    """The seed's formula at full length: a = Bisect(Double(q_prev, q), q_next), b = Double(a, q)."""
    d = double(q_prev, q)
    a = bisect(d, q_next)
    b = double(a, q)
    return [a, b]


def controls(q_prev, q, q_next):
    """The usable controls: the full-length a, b drawn back to a third of their arcs from q
    (Shoemake 1985; Parent): a_n = slerp(q_n, abar_n, 1/3), b_n = slerp(q_n, bbar_n, 1/3)."""
    a, b = _controls_full(q_prev, q, q_next)
    return [slerp_exact(q, a, THIRD), slerp_exact(q, b, THIRD)]


def _full_scale(q_prev, q, q_next):
    """Bounds on the full-length rows abar, bbar, in units of u: Double's own 8u scale, passed through
    Bisect (|d(s/|s|)| <= |ds|_2 / |s|) plus Bisect's own 7u |a_i|; then Double(a, q)'s own 8u scale plus
    the propagated 2 |da|_2 |q_i| + |da_i|."""
    sd = [8 * x for x in _double_scale(q_prev, q)]
    d = double(q_prev, q)
    s = _norm([x + _mp(y) for x, y in zip(d, q_next)])
    a = bisect(d, q_next)
    ed = _norm(sd)
    sa = [7 * abs(x) + ed / s for x in a]
    ea = _norm(sa)
    sb = [8 * x + 2 * ea * abs(_mp(y)) + e for x, y, e in zip(_double_scale(a, q), q, sa)]
    return [sa, sb]


def _controls_scale(q_prev, q, q_next):
    """Bounds on the two rows (2-norm, the same for the four components), in units of u (c = 1.05 covers
    the second-order terms): slerp(q, abar, 1/3)'s own |scale|_2, plus abar's error |sa|_2 times the
    slerp's Lipschitz constant in its second input (slerp_lipschitz, below 1 at u = 1/3), plus theta / 3 for the
    rounding of 1/3 to the dtype
    (|d slerp / du| = theta, |fl(1/3) - 1/3| <= u / 3); the same for b."""
    a, b = _controls_full(q_prev, q, q_next)
    sa, sb = _full_scale(q_prev, q, q_next)
    rows = []
    for x, sx in ((a, sa), (b, sb)):
        xp = flip(q, x)
        th = slerp_angle(q, xp)
        rows.append([_norm(slerp_scale(q, x, THIRD)) + slerp_lipschitz(q, x, THIRD)[1] * _norm(sx) + th / 3] * 4)
    return rows


def _controls_domain(dtype):
    u = unit_roundoff(dtype)

    def dom(q_prev, q, q_next):
        """Unit keys; s = Double(q_prev, q) + q_next farther from 0 than twice the rounding error of the
        computed s (Double's bound, 8u of its scale, plus the sum's u): closer, the direction of s is
        rounding noise (a computed s = 0 raises, naming q_next); and q . abar (= q . bbar) farther from 0
        than 4 times abar's error bound, so that the shorter arc of the 1/3 slerp is decided."""
        if not all(is_unit(x, u) for x in (q_prev, q, q_next)):
            return False
        d = double(q_prev, q)
        s = [x + _mp(y) for x, y in zip(d, q_next)]
        err = 8 * _norm(_double_scale(q_prev, q)) + _norm([abs(x) for x in s])
        if not _norm(s) > 2 * err * MP.mpf(u):
            return False
        a, _ = _controls_full(q_prev, q, q_next)
        sa, sb = _full_scale(q_prev, q, q_next)
        dqa = abs(sum((_mp(x) * y for x, y in zip(q, a)), MP.mpf(0)))
        return dqa > 4 * (max(_norm(sa), _norm(sb)) + 8) * MP.mpf(u)

    return dom


register(Formula(
    id="quat.bezier_controls",
    title="Shoemake's interior control points at q_n, drawn back to a third: a_n = slerp(q_n, abar_n, 1/3), "
          "b_n = slerp(q_n, Double(abar_n, q_n), 1/3), abar_n = Bisect(Double(q_{n-1}, q_n), q_{n+1})",
    chapter=9,
    section=SEC_CONTROLS,
    statement=r"\bar a_n = \mathrm{Bisect}(\mathrm{Double}(q_{n-1}, q_n), q_{n+1}),\ \bar b_n = "
              r"\mathrm{Double}(\bar a_n, q_n),\quad a_n = \mathrm{slerp}(q_n, \bar a_n, 1/3),\ "
              r"b_n = \mathrm{slerp}(q_n, \bar b_n, 1/3)",
    inputs=(Arg("q_prev", (4,), "unit_quaternion", "q_{n-1}, unit"),
            Arg("q", (4,), "unit_quaternion", "q_n, unit"),
            Arg("q_next", (4,), "unit_quaternion", "q_{n+1}, unit, not -Double(q_prev, q)")),
    output=Output("[a_n, b_n]", (2, 4), "quaternion"),
    oracle=controls,
    tolerance=Tolerance(
        c=1.05,
        condition=r"kappa ~ 1 / |Double(q_{n-1}, q_n) + q_{n+1}| (Bisect of a computed Double), then slerp "
                  r"(1-Lipschitz in its inputs)",
        why="abar, bbar composed from quat.double's (8u) and quat.bisect's (7u) bounds: Double's error passes "
            "through Bisect as |ds|_2 / |s| (s = Double + q_next, |d(s/|s|)| <= |ds| / |s|), and abar's error "
            "through Double(abar, q) = 2 (abar . q) q - abar as 2 |da|_2 |q_i| + |da_i|. The 1/3 slerp from "
            "the exact q adds quat.slerp's own bound (|scale|_2 of quat.slerp's scale), passes abar's error "
            "on with factor L_y (the 2-norm of d slerp / d q2, spec.interpolation.slerp_lipschitz, < 1 at "
            "u = 1/3) and adds theta/3 u for 1/3 rounded to "
            "the dtype (|d slerp / du| = theta); 2-norm bounds, the same for each component; the scale "
            "holds these in units of u, c = 1.05 covers second-order terms",
        scale=_controls_scale,
    ),
    conventions=(QUAT_CONVENTION, "the sequence q_{n-1}, q_n, q_{n+1} is used with the signs given; the 1/3 "
                                  "slerps take the shorter arc (quat.slerp)"),
    dtype_domain=_controls_domain,
    bad_input=(("q_prev", unit_rule("q_prev")), ("q", unit_rule("q")), ("q_next", unit_rule("q_next")),
               ("q_next", CONTROL_RULE)),
    errata=(Erratum(
        key="seed-bisect-prime",
        seed_says="Bisect(q'_{n-1}, q_{n+1}) = (q'_{n-1} + q_{n+1}) / |q'_{n-1} + q_{n+1}| with q'_{n-1} not "
                  "defined, next to 'double(q_{n-1}, q_n)'",
        correct="q'_{n-1} = Double(q_{n-1}, q_n) (Shoemake 1985): abar_n = Bisect(Double(q_{n-1}, q_n), q_{n+1}), "
                "and bbar_n = Double(abar_n, q_n) (abar_n reflected through q_n), so that bbar_n, q_n, abar_n lie "
                "on one great circle with q_n the midpoint: the angular velocity is the same on both sides of q_n",
        why="read without the prime (abar_n = Bisect(q_{n-1}, q_{n+1})), abar_n is the midpoint of the "
            "neighbours, not a point along the tangent at q_n (for q_{n-1}, q_n, q_{n+1} on one great circle, "
            "equally spaced, Shoemake's abar_n is q_{n+1} itself, the literal reading gives q_n); bbar_n = "
            "Double(abar_n, q_n) keeps C1, so quat.bezier_controls:accuracy and :constant_speed see it (the "
            "planted bug keeps the 1/3 step)",
        literal="controls_bisect_without_double",
    ), Erratum(
        key="seed-controls-one-third",
        seed_says="a_n = Bisect(Double(q_{n-1}, q_n), q_{n+1}), b_n = Double(a_n, q_n), used as the segment's "
                  "controls in p1 = slerp(q_n, a_n, .), p2 = slerp(a_n, b_{n+1}, .), ... (no step between)",
        correct="the controls are drawn back to a third of those arcs (Shoemake 1985; Parent, the analogue of "
                "a_n = p_n + (abar_n - p_n)/3 in Euclidean space): a_n = slerp(q_n, abar_n, 1/3), b_n = "
                "slerp(q_n, bbar_n, 1/3)",
        why="at full length, keys equally spaced on one great circle (4D angle t) give abar_n = q_{n+1} and "
            "bbar_{n+1} = q_n, so each segment's controls are (q_n, q_{n+1}, q_n, q_{n+1}): the curve's "
            "angular speed is 3t at u = 0 and 1, 3t/4 at u = 1/4 and 3/4 and 0 at u = 1/2 (the curve stops "
            "at each segment's midpoint), against t for slerp; with the 1/3 step the controls are "
            "slerp(q_n, q_{n+1}, 1/3) and 2/3, and the curve is slerp (quat.bezier:reduces_to_slerp). "
            "quat.bezier_controls:accuracy and :constant_speed fail the full-length version",
        literal="controls_full_length",
    ),),
    notes="For the spherical curve through q_0, ..., q_N, segment n is quat.bezier(q_n, a_n, b_{n+1}, q_{n+1}, u). "
          "The signs matter: make the sequence hemisphere-consistent first (q_{n+1} . q_n >= 0, flipping "
          "q_{n+1}), as slerp's shortest path does; the ID does not flip the keys (it is the formula on the "
          "quaternions given), but the two 1/3 slerps take the shorter arc from q_n. C1 at q_n whatever the "
          "signs: quat.bezier_controls:c1; keys equally spaced on a great circle give slerp at constant speed: "
          "quat.bezier_controls:constant_speed. Where |Double(q_{n-1}, q_n) + q_{n+1}| is within twice its own "
          "rounding error of 0 (q_{n+1} = -q_{n-1} = -q_n, say: a constant rotation written with a sign "
          "change) its direction is rounding noise: the domain leaves those inputs out, and impl raises "
          "(naming q_next) where the computed sum is 0; it also leaves out q_n . abar_n within 4 times "
          "abar_n's bound of 0 (the 1/3 slerp's arc undecided).",
))


# --- De Casteljau on the sphere --------------------------------------------------------------------------

def sph_chain(q0, a, b, q1, u):
    """The six slerps of the construction (mpf), in order: p1, p2, p3, p12, p23, p."""
    p1 = slerp_exact(q0, a, u)
    p2 = slerp_exact(a, b, u)
    p3 = slerp_exact(b, q1, u)
    p12 = slerp_exact(p1, p2, u)
    p23 = slerp_exact(p2, p3, u)
    p = slerp_exact(p12, p23, u)
    return [(q0, a, p1), (a, b, p2), (b, q1, p3), (p1, p2, p12), (p2, p3, p23), (p12, p23, p)]


def sph_bezier(q0, a, b, q1, u):
    return sph_chain(q0, a, b, q1, u)[-1][2]


def _sph_scale(q0, a, b, q1, u):
    """A 2-norm bound (units of u) per level: slerp's own |scale|_2 (quat.slerp's scale, units of u) plus
    the errors of its two inputs times slerp's Lipschitz constants in them (slerp_lipschitz, at the exact
    intermediate points). The same for all four components."""
    chain = sph_chain(q0, a, b, q1, u)
    own = [_norm(slerp_scale(x, y, u)) for x, y, _ in chain]
    L = [slerp_lipschitz(x, y, u) for x, y, _ in chain]
    e1, e2, e3 = own[0], own[1], own[2]
    e12 = own[3] + L[3][0] * e1 + L[3][1] * e2
    e23 = own[4] + L[4][0] * e2 + L[4][1] * e3
    return [own[5] + L[5][0] * e12 + L[5][1] * e23] * 4


def sph_margin(q0, a, b, q1, u, dtype):
    """The smallest |x . y| over the six slerps, against 4 times the chain's bound (the distance from a
    flip of the shorter arc that rounding could cross)."""
    chain = sph_chain(q0, a, b, q1, u)
    dots = [abs(sum((_mp(s) * _mp(t) for s, t in zip(x, y)), MP.mpf(0))) for x, y, _ in chain]
    return min(dots), 4 * _sph_scale(q0, a, b, q1, u)[0] * MP.mpf(unit_roundoff(dtype))


def _sph_domain(dtype):
    base = unit_domain("q0", "a", "b", "q1")(dtype)

    def dom(q0, a, b, q1, u):
        if not base(q0=q0, a=a, b=b, q1=q1, u=u):
            return False
        m, need = sph_margin(q0, a, b, q1, u, dtype)
        return m > need

    return dom


register(Formula(
    id="quat.bezier",
    title="The spherical cubic Bezier curve: De Casteljau's construction by repeated slerp at u",
    chapter=9,
    section=SEC_SPH_CASTELJAU,
    statement=r"p_1 = \mathrm{slerp}(q_n, a_n, u),\ p_2 = \mathrm{slerp}(a_n, b_{n+1}, u),\ p_3 = "
              r"\mathrm{slerp}(b_{n+1}, q_{n+1}, u),\ p_{12} = \mathrm{slerp}(p_1, p_2, u),\ p_{23} = "
              r"\mathrm{slerp}(p_2, p_3, u),\ p = \mathrm{slerp}(p_{12}, p_{23}, u)",
    inputs=(Arg("q0", (4,), "unit_quaternion", "q_n, unit"), Arg("a", (4,), "unit_quaternion", "a_n, unit"),
            Arg("b", (4,), "unit_quaternion", "b_{n+1}, unit"), Arg("q1", (4,), "unit_quaternion", "q_{n+1}, unit"),
            Arg("u", (), "parameter", "u in [0, 1]")),
    output=Output("p", (4,), "quaternion"),
    oracle=sph_bezier,
    tolerance=Tolerance(
        c=1.05,
        condition="absolute, per component: slerp (theta <= pi/2, u in [0, 1]) moves its output by at most "
                  "L_x, L_y times the movement of its inputs (spec.interpolation.slerp_lipschitz: the 2-norms "
                  "of its Jacobians, radial directions included; L_x + L_y is about 1 for small theta)",
        why="each of the six slerps adds quat.slerp's bound (|scale|_2 of its per-component scale) and passes "
            "on its two inputs' errors with factors L_x, L_y (computed at the exact intermediate points): "
            "level 1 e_k, level 2 e + L_x e_k + L_y e_{k+1}, level 3 e + L_x e_12 + L_y e_23 (the scale holds "
            "it in units of u; c = 1.05 for second-order terms: slerp's own, and the Lipschitz constants "
            "taken at the exact rather than the computed points). Bounding L by 1 (the bound before) "
            "over-counted by about 2 for small arcs, and was not quite right: L_x reaches 1.003 near "
            "theta = pi/2, u = 0. The construction "
            "jumps where an intermediate x . y crosses 0 (the shorter arc flips): the domain keeps every "
            "|x . y| above 4 times the bound, where no rounding can cross it; inside that band either "
            "branch is right",
        scale=_sph_scale,
    ),
    conventions=(QUAT_CONVENTION, "each slerp takes the shorter arc (quat.slerp)"),
    dtype_domain=_sph_domain,
    bad_input=(("q0", unit_rule("q0")), ("a", unit_rule("a")), ("b", unit_rule("b")), ("q1", unit_rule("q1")),
               ("u", U_RULE)),
    errata=(Erratum(
        key="seed-de-casteljau-one-third",
        seed_says="p1 = slerp(q_n, a_n, 1/3), p2 = slerp(a_n, b_{n+1}, 1/3), p3 = slerp(b_{n+1}, q_{n+1}, 1/3), "
                  "p12 = slerp(p1, p2, 1/3), p23 = slerp(p2, p3, 1/3), p = slerp(p12, p23, 1/3)",
        correct="every level interpolates at the curve's parameter u: p1 = slerp(q_n, a_n, u), ..., "
                "p = slerp(p12, p23, u); with 1/3 throughout the construction gives the single point at "
                "u = 1/3, not the curve",
        why="the seed's construction is constant in u: it misses both endpoints (u = 0 must give q_n, u = 1 "
            "q_{n+1}). quat.bezier:endpoints, :accuracy and :reduces_to_slerp fail the literal version",
        literal="sph_bezier_one_third",
    ),),
    notes="u = 0 gives q0 and u = 1 gives q1 (up to sign) exactly. With a = slerp(q0, q1, 1/3) and "
          "b = slerp(q0, q1, 2/3) it is slerp(q0, q1, u) (quat.bezier:reduces_to_slerp). With the controls "
          "of quat.bezier_controls consecutive segments join with equal angular velocity "
          "(quat.bezier_controls:c1). Unit to within the bound.",
))


require_finite(9)
