"""Chapter 7 of the seed: axis-angle and the rotation vector ("3D Orientation: Axis-angle
Representation", "Axis Angle Representation", "Interpolating Axis Angle Representations").

A rotation is an angle theta about a unit axis a (Euler's rotation theorem: the seed's 4-tuple
[angle, x, y, z]), or the rotation vector r = theta a. Canonically theta lies in [0, pi]; every
r of any length is a valid rotation (|r| > pi is the rotation by 2 pi - |r| about -r/|r|). At
theta = pi the axis is a set {a, -a}; at theta = 0 every axis is right and the spec defines the
axis e_x = [1, 0, 0]. Rotations are active, right-handed, column vectors: axis_angle.to_matrix(e_x,
t) is chapter 4's R_x(t), and it equals quat.to_matrix(quat.from_axis_angle(a, t)) (chapter 8).

Matrix inputs are checked like quat.from_matrix (spec.quaternions.ROTATION_RULE: orthonormal
within ORTHO_TOL u and det +1, never projected); the answer for a float matrix (which is no exact
rotation) is that of its orthogonal polar factor. Unit axes and quaternions are checked like
chapters 3 and 8 (unit_rule), never normalised. Every float input must be finite."""
from __future__ import annotations

from fractions import Fraction

from . import conventions as C
from . import quaternions as Q
from .exact import MP, PREC_BITS, to_fraction, to_mp, unit_roundoff, vcross, vcross_products, vdot
from .formula import (Arg, Erratum, Example, Formula, Output, Tolerance, range_cap, register, require_finite,
                      within_range)
from .planes import is_unit, unit_rule

SEC_AA = "3D Orientation: Axis-angle Representation"
SEC_TUPLE = "Axis Angle Representation (Euler's Rotation Theorem: angle, vector(x, y, z))"
SEC_INTERP = "Interpolating Axis Angle Representations"

ONE, Z = Fraction(1), Fraction(0)
AA_CONVENTION = ("axis-angle [theta, a_x, a_y, a_z] / rotation vector r = theta a, theta in [0, pi] "
                 "canonically; at theta = pi a and -a are both right; at theta = 0 the axis is e_x")
DEFINED_AXIS = [ONE, Z, Z]  # the axis returned for the identity (any axis is right there)
NONZERO_RULE = "must be nonzero (a zero vector has no direction)"
K_RULE = "must lie in [0, 1] (the seed's k runs from A1 at k = 0 to A2 at k = 1)"


# --- exact building blocks ------------------------------------------------------------------------

def _mp(v):
    return [to_mp(x) if not hasattr(x, "_mpf_") else x for x in v]


def skew(a):
    """K = [a]_x, K v = a x v."""
    x, y, z = a
    return [[0 * x, -z, y], [z, 0 * x, -x], [-y, x, 0 * x]]


def skew2(a):
    """K^2 = a a^T - |a|^2 I, written as impl forms it: off the diagonal a_i a_j, on it
    -(a_j^2 + a_k^2) (no cancellation against 1 for a unit a)."""
    def entry(i, j):
        if i != j:
            return a[i] * a[j]
        o = [k for k in range(3) if k != i]
        return -(a[o[0]] ** 2 + a[o[1]] ** 2)

    return [[entry(i, j) for j in range(3)] for i in range(3)]


def rodrigues(a, S, V):
    """I + S K + V K^2 (S = sin theta, V = 1 - cos theta = 2 sin^2(theta/2)), exactly."""
    K, K2 = skew(a), skew2(a)
    return [[(1 if i == j else 0) + S * K[i][j] + V * K2[i][j] for j in range(3)] for i in range(3)]


def _m(x):
    """x as an mpf, an mpf kept as it is (not rounded to the working 200 bits)."""
    return x if hasattr(x, "_mpf_") else to_mp(x)


def _wp(t):
    """Bits that keep an angle t (and t/2) exact to 2^-200 absolute: 200 + t's exponent + guard bits. An
    |r| of 1e300 at 200 bits is off by 2^800 radians; its sin and cos would be noise."""
    m = MP.mag(t) if t != 0 else 0
    return max(PREC_BITS, MP.prec) + max(0, int(m)) + 32  # never below a caller's raised precision


def _sv(t):
    t = _m(t)
    with MP.workprec(_wp(t)):
        return MP.sin(t), 2 * MP.sin(t / 2) ** 2, MP.cos(t)


def _rodrigues_scale(a, t, extra=0):
    """|R_ij| + |K_ij| (|S| + |t C|) + |K2_ij| (|V| + |t S|) (+ extra): each term's magnitude with
    the backward-stable share of sin and cos (exact for an argument within u of t)."""
    t = _m(t)
    S, V, Cc = _sv(t)
    a = _mp(a)
    R, K, K2 = rodrigues(a, S, V), skew(a), skew2(a)
    ks, kv = abs(S) + abs(t * Cc), abs(V) + abs(t * S)
    return [[abs(R[i][j]) + abs(K[i][j]) * ks + abs(K2[i][j]) * kv + extra for j in range(3)] for i in range(3)]


def _rodrigues_cap(a, t):
    """The ceiling on Rodrigues' error where the argument share outgrows the range: whatever sin t
    and 1 - cos t a computation gets (within [-1, 1] and [0, 2]), R_ij is off by at most
    2 |K_ij| + 2 |K2_ij|, plus the rounding of terms of those sizes (|R_ij| + |K_ij| + 2 |K2_ij|).
    It binds where u |t| nears 1 (|t| from about 1e15 in float64, 1e6 in float32), where the first-
    order share |t cos t| u, |t sin t| u would allow an entry of size 1e-12 an error of 1e93."""
    a = _mp(a)
    S, V, _ = _sv(_m(t))
    R, K, K2 = rodrigues(a, S, V), skew(a), skew2(a)
    return [[[2 * abs(K[i][j]) + 2 * abs(K2[i][j]), abs(R[i][j]) + abs(K[i][j]) + 2 * abs(K2[i][j])]
             for j in range(3)] for i in range(3)]


def _rv_to_matrix_cap(r):
    t, a = _unit_of(r)
    if a is None:
        return [[[MP.mpf(0), MP.mpf(1 if i == j else 0)] for j in range(3)] for i in range(3)]
    return _rodrigues_cap(a, t)


def to_matrix(axis, angle):
    S, V, _ = _sv(angle)
    return rodrigues(_mp(axis), S, V)


def _norm(v):
    """|v|, at the precision that keeps it exact to 2^-200 absolute (rotation-vector angles of any size)."""
    s = sum((to_fraction(x) ** 2 if not hasattr(x, "_mpf_") else x ** 2 for x in v), Z)
    with MP.workprec(_wp(MP.sqrt(to_mp(s)))):
        return MP.sqrt(to_mp(s))


def _unit_of(r):
    """(|r|, r / |r|) exactly (mp); (0, None) for r = 0."""
    n = _norm(r)
    if n == 0:
        return n, None
    return n, [to_mp(x) / n for x in r]


def rv_to_matrix(r):
    t, a = _unit_of(r)
    if a is None:
        return [[MP.mpf(1 if i == j else 0) for j in range(3)] for i in range(3)]
    S, V, _ = _sv(t)
    return rodrigues(a, S, V)


def _rv_to_matrix_scale(r):
    t, a = _unit_of(r)
    if a is None:
        return [[MP.mpf(1 if i == j else 0) for j in range(3)] for i in range(3)]
    return _rodrigues_scale(a, t)


def aa_of_quat(q):
    """[theta, a] of the quaternion q as given: theta = 2 atan2(|v|, |w|) in [0, pi], a = sign(w)
    v / |v| (w >= 0 canonical; at w = 0 the axis v / |v| as it is); a = e_x where v = 0."""
    w, v = to_mp(q[0]) if not hasattr(q[0], "_mpf_") else q[0], _mp(q[1:])
    n = MP.sqrt(sum((x * x for x in v), MP.mpf(0)))
    theta = 2 * MP.atan2(n, abs(w))
    if n == 0:
        return [theta] + [to_mp(x) for x in DEFINED_AXIS]
    s = -1 if w < 0 else 1
    return [theta] + [s * x / n for x in v]


def rv_of_quat(q):
    aa = aa_of_quat(q)
    return [aa[0] * x for x in aa[1:]]


def aa_of_matrix(R):
    return aa_of_quat(Q.from_matrix(R))


def rv_of_matrix(R):
    return rv_of_quat(Q.from_matrix(R))


def _qscale(q):
    """|(1 + 3|q_i|)|_2: the 2-norm of quat.from_matrix's per-component scale at q."""
    return MP.sqrt(sum(((1 + 3 * abs(to_mp(x))) ** 2 for x in q), MP.mpf(0)))


_FM_C = 8.0  # axis_angle.from_matrix's c
_ANY_AXIS = 2 / (_FM_C * MP.mpf(unit_roundoff("float64")))


def _fm_parts(R):
    """(q, theta, a, |w|, |v|, b_w, |b_v|_2, b_v) at R: the oracle's quaternion and axis-angle, and
    impl's error in q's components in units of u (quat.from_matrix's from_matrix_errors)."""
    q = Q.from_matrix(R)
    aa = aa_of_quat(q)
    b = Q.from_matrix_errors(R)
    bv = MP.sqrt(sum(x * x for x in b[1:]))
    return q, aa[0], aa[1:], abs(to_mp(q[0])), MP.sqrt(sum(to_mp(x) ** 2 for x in q[1:])), b[0], bv, b[1:]


def _fm_theta_axis_scale(R):
    q, t, a, w, v, bw, bv, b = _fm_parts(R)
    # componentwise (from q's per-component errors): theta = 2 atan2(|v|, |w|) moves by
    # 2 (|w| |dv| + |v| |dw|), plus atan2's ulp and the sqrt (3u theta); a = v / |v| by
    # (|dv_i| + |a_i| |dv|) / |v|, plus the normalisation's 3u |a_i|
    fine_t = (2 * (w * bv + v * bw) + 3 * t) / _FM_C
    fine_a = [((bi + abs(x) * bv) / v + 3 * abs(x)) / _FM_C if v != 0 else _ANY_AXIS for bi, x in zip(b, a)]
    sq = _qscale(q)
    sh = MP.sin(t / 2)
    # at theta = 0 every unit axis is right: the scale must allow the components' whole range (2) in every
    # dtype, c u scale >= 2, so 2 / (c u) at the smallest u supported (float64's; in float32 it allows more,
    # which is no looser: any axis is right). The scale has no dtype to be exact per dtype (Tolerance.scale
    # takes the inputs only); it must stay finite (in_domain checks scales against the dtype's max).
    # _set_accuracy checks |a| = 1 with the dtype's own u instead.
    axis = [2 * sq / sh + abs(x) if sh != 0 else _ANY_AXIS for x in a]
    return [min(2 * sq + t, fine_t)] + [min(x, y) for x, y in zip(axis, fine_a)]


def _fm_theta_axis_eta(R):
    """Underflow: v = N / (2 sqrt m) with subnormal numerators loses up to a few eta, which the axis
    v / |v| divides by |v| (a rotation by 5e-324 has no axis to speak of): eta's factor 8 / |v| on
    the axis, 4 on theta."""
    q = Q.from_matrix(R)
    v = MP.sqrt(sum(to_mp(x) ** 2 for x in q[1:]))
    return [MP.mpf(4)] + [8 / v if v != 0 else MP.mpf(1)] * 3


def _fm_rv_scale(R):
    q, t, a, w, v, bw, bv, b = _fm_parts(R)
    sq = _qscale(q)
    sh = MP.sin(t / 2)
    ts = t / sh if sh != 0 else 2  # theta / sin(theta/2) -> 2 at 0, pi at pi
    k = 2 * (1 + ts)
    if v == 0:
        a = [MP.mpf(1)] * 3  # r = 0: any direction
    # componentwise: r_i = theta a_i moves by |a_i| |dtheta| + theta |da_i| (the two above), plus
    # rotvec.from_quat's 7u |r_i|
    fine = [(abs(x) * 2 * (w * bv + v * bw) + ts * (bi + abs(x) * bv) + 7 * abs(t * x)) / 8
            for bi, x in zip(b, a)]
    return [min(k * sq + 2 * abs(t * x), y) for x, y in zip(a, fine)]


def _q_domain(name):
    def for_dtype(dtype):
        u = unit_roundoff(dtype)
        return lambda **ex: is_unit(ex[name], u)

    return for_dtype


# --- axis_angle.to_matrix -------------------------------------------------------------------------

ACOS_ERRATUM = Erratum(
    key="seed-axis-angle-acos",
    seed_says="phi = cos^-1( A1 . A2 / (|A1| |A2|) )",
    correct="phi = atan2(|A1 x A2|, A1 . A2) (the same angle, and no division by the norms)",
    why="acos has an infinite derivative at +-1: for nearly parallel (or antiparallel) axes the "
        "rounding of the quotient (u) becomes an angle error of sqrt(2u) ~ 1e-8 in float64 (the "
        "angle 1e-9 comes out 0 or acos(1 - 2^-53) = 1.49e-8), and a quotient that rounds past 1 "
        "gives NaN. atan2 of the cross and dot products is accurate to a few u at every angle. "
        "axis_angle.interpolate:accuracy "
        "and :angle_fraction fail the literal version",
    literal="interpolate_seed_acos",
)

register(Formula(
    id="axis_angle.to_matrix",
    title="Rodrigues: the rotation by theta about the unit axis a, R = I + sin theta K + (1 - cos theta) K^2",
    chapter=7,
    section=SEC_TUPLE,
    statement=r"\mathbf{R} = \mathbf{I} + \sin\theta\,\mathbf{K} + (1 - \cos\theta)\,\mathbf{K}^2,\ "
              r"\mathbf{K} = [\mathbf{a}]_\times,\ 1 - \cos\theta = 2\sin^2(\theta/2),\ |\mathbf{a}| = 1",
    inputs=(Arg("axis", (3,), "unit_vector", f"unit: |(|axis| - 1)| <= {C.UNIT_TOL} u"),
            Arg("angle", (), "angle", "any finite angle, in radians")),
    output=Output("R", (3, 3), "rotation"),
    oracle=to_matrix,
    tolerance=Tolerance(
        c=10.0,
        condition=r"kappa_{ij} = (|R_{ij}| + |K_{ij}| (|\sin t| + |t \cos t|) + |K^2_{ij}| (|1 - \cos t| + "
                  r"|t \sin t|)) / |R_{ij}|: each term's size plus the backward-stable share of sin, cos",
        why="sin t within an ulp (2u) plus the argument share |t cos t| u; 1 - cos t as 2 sin^2(t/2): t/2 "
            "exact, sin(t/2) within 2u plus its share, squared and doubled: 5u |V| + |t sin t| u; K^2's "
            "entries a_i a_j (u) and -(a_j^2 + a_k^2) (gamma_2); the products by S and V (u each) and the "
            "sums (u |R_ij| for the last, u for the one before): at most 9u of the scale, c = 10. 1 - cos t "
            "computed as such would lose every digit of V for |t| < 1e-8 (cos t rounds to 1). Where u |t| "
            "nears 1 the shares outgrow what sin and 1 - cos t can move (their ranges): the bound is capped "
            "at 2 |K_ij| + 2 |K2_ij| plus c u (|R_ij| + |K_ij| + 2 |K2_ij|)",
        scale=lambda axis, angle: _rodrigues_scale(axis, angle),
        cap=lambda axis, angle: _rodrigues_cap(axis, angle),
    ),
    conventions=(C.COLUMN_VECTORS, C.RADIANS, C.ACTIVE_RIGHT_HAND, C.UNIT_NORMAL),
    dtype_domain=_q_domain("axis"),
    bad_input=(("axis", unit_rule("axis")),),
    examples=(
        Example({"axis": [1, 0, 0], "angle": 0}, [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "the identity (angle 0)"),
    ),
    errata=(Erratum(
        key="seed-scaled-axis-range",
        seed_says="the scaled axis representation ... the magnitude of the vector gives the angle in the "
                  "range [0, pi] (a negative angle is equivalent to a positive rotation in the opposite direction)",
        correct="every vector r is a rotation (|r| = theta, any theta): [0, pi] is the canonical range of an "
                "answer, not a restriction on inputs. |r| and 2 pi - |r| about -r/|r| are one rotation, and "
                "at theta = pi r and -r are the same rotation, so the canonical r is a set there",
        why="a converter that assumes |r| <= pi (and clamps, or rejects, or maps the angle with acos) "
            "breaks on integrated angular velocities; and one that returns only +r at pi fails a "
            "matrix -> rotvec round trip compared componentwise. rotvec.to_matrix:accuracy runs r of "
            "any length; axis_angle.to_matrix:two_pi_complement checks theta about a = 2 pi - theta about "
            "-a, and rotvec.from_matrix:accuracy accepts either sign at pi. The literal reading (the angle "
            "clamped to [0, pi]) fails axis_angle.to_matrix:accuracy and :two_pi_complement",
        literal="aa_to_matrix_range_clamped",
    ),),
    notes="The axis is checked (unit rule), never normalised. axis_angle.to_matrix(e_x, t) = R_x(t) "
          "(axis_angle.to_matrix:matches_axis_rotations) and = quat.to_matrix(quat.from_axis_angle(a, t)) "
          "(axis_angle.to_matrix:matches_quaternion). Orthonormal with det +1 within the bound.",
))


# --- axis_angle.from_matrix -----------------------------------------------------------------------

register(Formula(
    id="axis_angle.from_matrix",
    title="The axis and angle [theta, a] of a rotation matrix, theta in [0, pi]",
    chapter=7,
    section=SEC_TUPLE,
    statement=r"\theta = 2\,\operatorname{atan2}(|\mathbf{v}|, |w|),\ \mathbf{a} = \operatorname{sign}(w)\,"
              r"\mathbf{v}/|\mathbf{v}|,\ [w, \mathbf{v}] = \text{quat.from\_matrix}(\mathbf{R})",
    inputs=(Arg("R", (3, 3), "rotation", Q.ROTATION_RULE),),
    output=Output("theta_axis", (4,), "axis_angle"),
    oracle=aa_of_matrix,
    tolerance=Tolerance(
        c=_FM_C,
        condition=r"theta: absolute (kappa = 1 to a perturbation of R's entries); the axis: 1/sin(theta/2) "
                  r"(the axis of a rotation by theta moves by |dR| / sin(theta/2): undefined at 0)",
        why="impl takes quat.from_matrix's q (within 7u (1 + 3|q_i|) per component, |dq|_2 <= 7u s, s = "
            "|(1 + 3|q_i|)|_2) and theta = 2 atan2(|v|, |w|): dtheta <= 2 |dq|_2 (the angle between q and "
            "q + dq, doubled), plus atan2's ulp and the sqrt: 2 (7u) s + 3u theta; the axis v / |v| moves by "
            "<= 2 |dv| / |v|, |v| = sin(theta/2), plus the normalisation's 3u |a_i|. c = 8 on scales 2s + "
            "theta and 2s / sin(theta/2) + |a_i|. Never acos((tr R - 1)/2): its error is sqrt(u) near 0 "
            "and pi",
        scale=_fm_theta_axis_scale,
        eta_scale=_fm_theta_axis_eta,
    ),
    conventions=(AA_CONVENTION, C.COLUMN_VECTORS),
    dtype_domain=Q.from_matrix_domain,
    bad_input=(("R", Q.ROTATION_RULE),),
    examples=(
        Example({"R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}, [0, 1, 0, 0], "the identity: angle 0, the defined axis e_x"),
        Example({"R": [[1, 0, 0], [0, 0, -1], [0, 1, 0]]}, [MP.pi / 2, 1, 0, 0], "R_x(pi/2) (chapter 4)"),
    ),
    notes="A set at theta = pi ({a, -a}: compared by the equivalence, either representative within the "
          "bound) and at theta = 0 (any unit axis; impl and the oracle give e_x). Near theta = 0 the axis "
          "is as ill-conditioned as the rotation is small; theta stays accurate to a few u at every angle, "
          "exactly pi included (Shepperd's branch in quat.from_matrix, never a division by sin theta). "
          "Non-rotations and det -1 matrices are rejected naming R.",
))


# --- the rotation vector --------------------------------------------------------------------------

def rv_to_quat(r):
    t, a = _unit_of(r)
    if a is None:
        return [MP.mpf(1), MP.mpf(0), MP.mpf(0), MP.mpf(0)]
    with MP.workprec(_wp(t)):
        h = t / 2
        ch, sh = MP.cos(h), MP.sin(h)
    return [ch] + [sh * x for x in a]


def _rv_to_quat_scale(r):
    t, a = _unit_of(r)
    if a is None:
        return [MP.mpf(1), MP.mpf(0), MP.mpf(0), MP.mpf(0)]
    with MP.workprec(_wp(t)):
        h = t / 2
        c, s = abs(MP.cos(h)), abs(MP.sin(h))
    return [c + h * s] + [abs(x) * (s + h * c) for x in a]


register(Formula(
    id="rotvec.to_matrix",
    title="The rotation matrix of a rotation vector r = theta a (any length)",
    chapter=7,
    section=SEC_AA,
    statement=r"\mathbf{R}(\mathbf{r}) = \mathbf{I} + \frac{\sin\theta}{\theta}[\mathbf{r}]_\times + "
              r"\frac{2\sin^2(\theta/2)}{\theta^2}[\mathbf{r}]_\times^2,\ "
              r"\theta = |\mathbf{r}|\ (\mathbf{R}(0) = \mathbf{I})",
    inputs=(Arg("r", (3,), "rotation_vector", "any finite vector: its length is the angle"),),
    output=Output("R", (3, 3), "rotation"),
    oracle=rv_to_matrix,
    tolerance=Tolerance(
        c=16.0,
        condition="as axis_angle.to_matrix at a = r/|r|, theta = |r|",
        why="r is scaled exactly by a power of two (no overflow or underflow in r . r); theta = |r| within "
            "3u (relative: an argument share); a = r / |r| within 4u per component, so K within 4u |K_ij| "
            "and K^2 within 9u |K2_ij|; then Rodrigues as axis_angle.to_matrix (9u): up to 15u, c = 16. "
            "Below |r| = u^(1/4) the series 1 - t^2/6 + t^4/120 and 1/2 - t^2/24 + t^4/720 of sin t / t and "
            "(1 - cos t)/t^2 multiply [r]_x and [r]_x^2 directly (no 0/0 at r = 0, the right gradient: the "
            "skew generator). Capped as axis_angle.to_matrix where u |r| nears 1",
        scale=_rv_to_matrix_scale,
        cap=_rv_to_matrix_cap,
    ),
    conventions=(AA_CONVENTION, C.COLUMN_VECTORS, C.ACTIVE_RIGHT_HAND),
    examples=(Example({"r": [0, 0, 0]}, [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "r = 0: the identity"),),
    notes="Every r is a rotation; d R / d r at r = 0 is the skew generator (dR/dr_k = [e_k]_x). "
          "rotvec.to_matrix = quat.to_matrix o rotvec.to_quat (rotvec.to_matrix:matches_quaternion).",
))

register(Formula(
    id="rotvec.to_quat",
    title="The unit quaternion of a rotation vector: [cos(theta/2), sin(theta/2)/theta r]",
    chapter=7,
    section=SEC_AA,
    statement=r"\mathbf{q}(\mathbf{r}) = \left[\cos\frac{\theta}{2},\ \frac{\sin(\theta/2)}{\theta}\mathbf{r}\right],"
              r"\ \theta = |\mathbf{r}|\ (\mathbf{q}(0) = [1, 0, 0, 0])",
    inputs=(Arg("r", (3,), "rotation_vector", "any finite vector: its length is the angle"),),
    output=Output("q", (4,), "quaternion"),
    oracle=rv_to_quat,
    tolerance=Tolerance(
        c=8.0,
        condition="as quat.from_axis_angle at a = r/|r|, theta = |r|",
        why="r scaled exactly by a power of two; theta = |r| within 3u (a relative argument error, the "
            "shares theta/2 |sin| and theta/2 |cos|); cos and sin within an ulp (2u); a = r/|r| within 4u; "
            "the product by a_i u: 7u, c = 8. Below |r| = u^(1/4) sin(theta/2)/theta is the series "
            "1/2 - t^2/48 + t^4/3840 times r (no 0/0; the gradient at 0 is [0; I/2]). "
            "Capped at the range where u |t| nears 1 "
            "(spec.formula.range_cap: a unit answer is off by at most 1 + |exact_i|)",
        scale=_rv_to_quat_scale,
        cap=lambda **ex: range_cap(rv_to_quat(**ex)),
    ),
    conventions=(AA_CONVENTION, Q.QUAT_CONVENTION),
    examples=(Example({"r": [0, 0, 0]}, [1, 0, 0, 0], "r = 0: the identity quaternion"),),
    notes="Any length: |r| = 2 pi gives -1 (the identity), |r| > 2 pi wraps. The result is unit to a few u.",
))


def _fq_scale(q):
    """|r_i| (relative accuracy): r_i = f(|v|, |w|) v_i with f = 2 atan2(|v|, |w|) / |v|."""
    return [abs(x) for x in rv_of_quat(q)]


register(Formula(
    id="rotvec.from_quat",
    title="The rotation vector of a unit quaternion: r = 2 atan2(|v|, w) v / |v| (w >= 0 chosen)",
    chapter=7,
    section=SEC_AA,
    statement=r"\mathbf{r} = \operatorname{sign}(w)\,\frac{2\operatorname{atan2}(|\mathbf{v}|, |w|)}{|\mathbf{v}|}"
              r"\,\mathbf{v},\ \mathbf{q} = [w, \mathbf{v}],\ |\mathbf{q}| = 1",
    inputs=(Arg("q", (4,), "unit_quaternion", f"unit: |(|q| - 1)| <= {C.UNIT_TOL} u"),),
    output=Output("r", (3,), "rotation_vector"),
    oracle=rv_of_quat,
    tolerance=Tolerance(
        c=8.0,
        condition="kappa = 1 (relative, per component)",
        why="v scaled exactly by a power of two: |v| within 3u; atan2 within an ulp (2u), and |v|'s 3u "
            "passes with a factor |v||w| / (atan2 (v^2 + w^2)) <= 1; the division and the product by v_i: "
            "2u; 7u relative, c = 8. Below |v|/|w| = u^(1/4) f is the series (2/|w|)(1 - x/3 + x^2/5), x = "
            "|v|^2/w^2 (no 0/0)",
        scale=_fq_scale,
    ),
    conventions=(AA_CONVENTION, Q.QUAT_CONVENTION),
    dtype_domain=_q_domain("q"),
    bad_input=(("q", unit_rule("q")),),
    examples=(Example({"q": [1, 0, 0, 0]}, [0, 0, 0], "the identity"),
              Example({"q": [-1, 0, 0, 0]}, [0, 0, 0], "-1: the identity too"),
              Example({"q": [0, 0, 0, 1]}, [0, 0, MP.pi], "k: the half-turn about z")),
    notes="q and -q give the same r (w >= 0 is chosen), except at w = 0 (theta = pi) where they give r "
          "and -r, both right. The oracle is the formula on q as given.",
))

register(Formula(
    id="quat.to_axis_angle",
    title="The axis and angle [theta, a] of a unit quaternion (the inverse of quat.from_axis_angle)",
    chapter=7,
    section=SEC_TUPLE,
    statement=r"\theta = 2\operatorname{atan2}(|\mathbf{v}|, |w|) \in [0, \pi],\ \mathbf{a} = "
              r"\operatorname{sign}(w)\,\mathbf{v}/|\mathbf{v}|\ "
              r"(\mathbf{a} = \mathbf{e}_x \text{ for } \mathbf{v} = 0)",
    inputs=(Arg("q", (4,), "unit_quaternion", f"unit: |(|q| - 1)| <= {C.UNIT_TOL} u"),),
    output=Output("theta_axis", (4,), "axis_angle"),
    oracle=aa_of_quat,
    tolerance=Tolerance(
        c=8.0,
        condition="kappa = 1 (relative, per component)",
        why="as rotvec.from_quat: v scaled exactly; |v| within 3u, atan2 within 2u with |v|'s error passed "
            "on with a factor <= 1, doubling exact: 5u relative in theta; a_i = s_i / |s|: 4u. c = 8",
        scale=lambda q: [abs(x) for x in aa_of_quat(q)],
    ),
    conventions=(AA_CONVENTION, Q.QUAT_CONVENTION),
    dtype_domain=_q_domain("q"),
    bad_input=(("q", unit_rule("q")),),
    examples=(Example({"q": [1, 0, 0, 0]}, [0, 1, 0, 0], "the identity: angle 0, the defined axis e_x"),
              Example({"q": [0, 1, 0, 0]}, [MP.pi, 1, 0, 0], "i: the half-turn about x")),
    notes="The inverse of quat.from_axis_angle up to the equivalences (theta + 2 pi, -theta about -a). "
          "w < 0 is answered as -q (the angle stays in [0, pi]). Tiny v (1e-200) keeps its digits: v is "
          "scaled before its norm.",
))

register(Formula(
    id="rotvec.from_matrix",
    title="The rotation vector r = theta a of a rotation matrix, theta in [0, pi] (either sign at pi)",
    chapter=7,
    section=SEC_AA,
    statement=r"\mathbf{r} = \text{rotvec.from\_quat}(\text{quat.from\_matrix}(\mathbf{R}))",
    inputs=(Arg("R", (3, 3), "rotation", Q.ROTATION_RULE),),
    output=Output("r", (3,), "rotation_vector"),
    oracle=rv_of_matrix,
    tolerance=Tolerance(
        c=8.0,
        condition=r"kappa = 1 absolute: |dr| <= 2 (1 + theta / sin(theta/2)) |dq|_2 (<= 2 (1 + pi) |dq|)",
        why="quat.from_matrix's q within 7u (1 + 3|q_i|) per component (|dq|_2 <= 7u s, s its 2-norm); "
            "r = f(q): the angle moves by <= 2|dq|, the axis by <= 2|dq| / sin(theta/2), times theta: "
            "|dr| <= 2 (1 + theta/sin(theta/2)) 7u s; rotvec.from_quat's own 7u |r_i| (below 2u |r_i| "
            "doubled). c = 8 on scale 2 (1 + theta/sin(theta/2)) s + 2 |r_i|",
        scale=_fm_rv_scale,
    ),
    conventions=(AA_CONVENTION, C.COLUMN_VECTORS),
    dtype_domain=Q.from_matrix_domain,
    bad_input=(("R", Q.ROTATION_RULE),),
    examples=(Example({"R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}, [0, 0, 0], "the identity"),),
    notes="A set at theta = pi ({r, -r}) and, within the bound of pi, either representative (r or "
          "r - 2 pi a) is accepted. Where the derivative does not exist (theta = pi: r jumps to -r) impl "
          "returns the gradient of the branch it took (finite: Shepperd's branch never divides by 0; "
          "tests/test_axis_angle.py checks it). At R = I the gradient is the vee of the skew part: "
          "dr/dR_{21} = 1/2, dr/dR_{12} = -1/2 (x), and so on.",
))


# --- interpolation --------------------------------------------------------------------------------

def defined_perpendicular(a):
    """The unit axis used where the great circle is not unique (a1, a2 antiparallel; align(a, -a)):
    a x e_m / |a x e_m|, e_m the coordinate axis of a's smallest |component| (the first of ties)."""
    m = min(range(3), key=lambda i: (abs(a[i]), i))
    e = [ONE if i == m else Z for i in range(3)]
    c = vcross(a, e)
    n = _norm(c)
    return [to_mp(x) / n for x in c]


def cross_terms(a, b):
    """T_k = |a_i b_j| + |a_j b_i|, the products component k of a x b rounds (mpf): its componentwise
    error is u T_k. None where a nonzero product is below 2^-100, where an underflow's absolute error
    (in float32 below 2^-126) would not be relative to it."""
    prods = [[to_mp(x) for x in pair] for pair in vcross_products(a, b)]
    if any(0 < p < MP.mpf(2) ** -100 for pair in prods for p in pair):
        return None
    return [p + q for p, q in prods]


INTERP_C, ALIGN_C = 10.0, 8.0  # the formulas' c, also the backward error their ceilings allow a x b


def cross_box(a, b, u, eta, backward):
    """(c, D): c = a x b exactly and D_k the reach of its computed component k, backward (u T_k + eta)
    (cross_axis_error)."""
    T = [p + q for p, q in ([to_mp(x) for x in pair] for pair in vcross_products(a, b))]
    D = [backward * (u * t + eta) if t != 0 else MP.mpf(0) for t in T]
    return [to_mp(x) for x in vcross(a, b)], D


def axis_products_error(c, D, B, u):
    """Per (i, j), how far B^_i B^_j can be from B_i B_j, B^ = c^ / |c^| for c^ in the box c +- D
    (cross_box), plus the normalisation's rounding (3u per component). Bounding B^_i and B^_j apart
    misses that they share |c^|: an axis that the box turns anywhere on the half great circle through
    e_x and (0, -1, 1)/sqrt 2 has |B^_x B^_z| <= 1/(2 sqrt 2), not 1 (the tolerance lint found a
    mirrored half-turn passing there). Diagonal: B^_i^2 = x^2 / (x^2 + o^2), monotone in x = |c^_i| and
    the rest's norm o. Off the diagonal: g = x y / (x^2 + y^2 + m^2) (x, y = |c^_i|, |c^_j|, m = |c^_k|)
    has no stationary point inside a box with m > 0 (and is constant on rays where m = 0), so its
    largest value is on an edge: at x = sqrt(y^2 + m^2) clamped, for y at either end (and the same with
    x and y swapped); its smallest is at least x_lo y_lo / (x_hi^2 + y_hi^2 + m_hi^2)."""
    if all(abs(x) <= d for x, d in zip(c, D)):  # c^ may be 0: any unit axis, |B^_i B^_j| <= 1/2 off the diagonal
        return [[max(1 - B[i] ** 2, B[i] ** 2) + 7 * u if i == j else abs(B[i] * B[j]) + MP.mpf(1) / 2 + 7 * u
                 for j in range(3)] for i in range(3)]
    lo = [max(0, abs(x) - d) for x, d in zip(c, D)]
    hi = [abs(x) + d for x, d in zip(c, D)]
    definite = [abs(x) > d for x, d in zip(c, D)]  # the sign of c^_k is c_k's

    def g(x, y, m):
        den = x * x + y * y + m * m
        return x * y / den if den != 0 else MP.mpf(1) / 2

    def clamp(v, a, b):
        return min(max(v, a), b)

    out = [[MP.mpf(0)] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            exact = B[i] * B[j]
            if i == j:
                o_lo = MP.sqrt(sum(lo[k] ** 2 for k in range(3) if k != i))
                o_hi = MP.sqrt(sum(hi[k] ** 2 for k in range(3) if k != i))
                top = hi[i] ** 2 / (hi[i] ** 2 + o_lo ** 2) if hi[i] ** 2 + o_lo ** 2 != 0 else MP.mpf(1)
                bot = lo[i] ** 2 / (lo[i] ** 2 + o_hi ** 2) if lo[i] ** 2 + o_hi ** 2 != 0 else MP.mpf(0)
                worst = max(top - exact, exact - bot)
            else:
                k = 3 - i - j
                cands = []
                for y in (lo[j], hi[j]):
                    cands.append(g(clamp(MP.sqrt(y * y + lo[k] ** 2), lo[i], hi[i]), y, lo[k]))
                for x in (lo[i], hi[i]):
                    cands.append(g(x, clamp(MP.sqrt(x * x + lo[k] ** 2), lo[j], hi[j]), lo[k]))
                top = min(max(cands), MP.mpf(1) / 2)
                bot = lo[i] * lo[j] / (hi[i] ** 2 + hi[j] ** 2 + hi[k] ** 2) if lo[i] * lo[j] != 0 else MP.mpf(0)
                if definite[i] and definite[j] and exact != 0:
                    worst = max(top - abs(exact), abs(exact) - bot)
                else:
                    worst = abs(exact) + top
            out[i][j] = worst + 7 * u
    return out


def cross_axis_error(a, b, n, B, u, eta, backward):
    """Per component, how far the unit axis B = c / n (c = a x b, n = |c|) computed by any method that
    forms c's components from the products a_i b_j and normalises can be from B: (e, G), G the cross
    product's relative error |dc| / n.

    Each c_k is within D_k = backward (u T_k + eta), the formula's c (T_k = |a_i b_j| +
    |a_j b_i|, cross_terms: a plain cross product is within 2u T_k + eta, its two products' and their
    difference's roundings and each product's underflow eta / 2, and directions normalised first add
    4u T_k; exactly 0 where T_k = 0: products of exact zeros are exact zeros), so c within G n,
    G = |D| / n. With x = dc / n, c / |c| moves by P x + r, P = I - B B^T,
    |r_i| <= 15.5 |B_i| |x|^2 + 4.875 |x_i| |x| for |x| <= 1/4
    (Taylor of (1 + g)^(-1/2), g = 2 B.x + |x|^2); for any G, the range over the box of c's errors
    (below); the smaller; normalising in floats adds 3u. Exact zeros of a x b
    whose products are zero keep the axis; the normwise account (u |T| / n on every component) cannot
    see that (the tolerance lint found answers with the axis in the wrong half-space passing)."""
    c, D = cross_box(a, b, u, eta, backward)
    G = MP.sqrt(sum(d * d for d in D)) / n
    # any size of error: B^_i = x / sqrt(x^2 + o^2), x = c^_i in [c_i - D_i, c_i + D_i], o the rest's
    # norm in [o_min, o_max], is monotone in x and o, so its range is that of the box's corners. Where
    # the axis is lost (a 1e-38 axis beside a 1e-21 error) a component the error cannot reach (R_zz
    # of a half-turn about y or x) stays known, and a sign the error cannot flip stays
    def unit(x, o):
        return x / MP.sqrt(x * x + o * o) if x != 0 or o != 0 else None

    if all(abs(x) <= d for x, d in zip(c, D)):  # c^ may be 0: no axis (a library takes any it likes)
        return [1 + abs(x) + 3 * u for x in B], G
    e = []
    for i in range(3):
        rest = [k for k in range(3) if k != i]
        o_min = MP.sqrt(sum(max(0, abs(c[k]) - D[k]) ** 2 for k in rest))
        o_max = MP.sqrt(sum((abs(c[k]) + D[k]) ** 2 for k in rest))
        lo, hi = c[i] - D[i], c[i] + D[i]
        top = unit(hi, o_min if hi > 0 else o_max)
        bot = unit(lo, o_max if lo >= 0 else o_min)
        e.append(1 + abs(B[i]) if top is None or bot is None else max(top - B[i], B[i] - bot))
    if G <= MP.mpf(1) / 4:
        e = [min(e[i], sum(abs((1 if i == k else 0) - B[i] * B[k]) * D[k] for k in range(3)) / n
                 + MP.mpf("15.5") * abs(B[i]) * G * G + MP.mpf("4.875") * (D[i] / n) * G) for i in range(3)]
    return [x + 3 * u for x in e], G


def _interp_parts(a1, a2, k):
    """(c, n, phi, B, w) exactly: c = a1 x a2, n = |c|, phi = atan2(n, a1 . a2), B = c / n (the
    defined perpendicular where c = 0), w = B x a1."""
    c = vcross(a1, a2)
    n = _norm(c)
    d = vdot(a1, a2)
    phi = MP.atan2(n, to_mp(d))
    if n == 0:
        B = defined_perpendicular(a1)
    else:
        B = [to_mp(x) / n for x in c]
    w = vcross(B, _mp(a1))
    return c, n, phi, B, w


def _interpolate(a1, theta1, a2, theta2, k):
    _, _, phi, _, w = _interp_parts(a1, a2, k)
    kp = to_mp(k) * phi
    ck, sk = MP.cos(kp), MP.sin(kp)
    tk = (1 - to_mp(k)) * to_mp(theta1) + to_mp(k) * to_mp(theta2)
    return [tk] + [ck * to_mp(x) + sk * y for x, y in zip(a1, w)]


def _interpolate_scale(a1, theta1, a2, theta2, k):
    c, n, phi, B, w = _interp_parts(a1, a2, k)
    k = to_mp(k)
    kp = k * phi
    sk = abs(MP.sin(kp))
    # B's error is |dc| / n (|dc| <= 2u, and <= 2u |T|, T_k = |a1_i a2_j| + |a1_j a2_i| the products
    # a1 x a2 rounds: small where exact zeros keep the axis, as rotation.align); where c = 0 the
    # defined perpendicular (|a1 x e_m| >= sqrt(2/3))
    if n != 0:
        T = cross_terms(a1, a2)
        cond = sk * (min(1, MP.sqrt(sum(x * x for x in T))) if T is not None else 1) / n
    else:
        cond = sk * 2 if phi != 0 else 0
    ak = _interpolate(a1, theta1, a2, theta2, k)[1:]
    st = abs((1 - k) * to_mp(theta1)) + abs(k * to_mp(theta2))
    return [st] + [(abs(to_mp(x)) + abs(y)) * (1 + kp) + cond + abs(z) for x, y, z in zip(a1, w, ak)]


def _interpolate_cap(a1, theta1, a2, theta2, k, u, eta):
    """The componentwise ceiling on A_k (cross_axis_error): sin(k phi) times B's error crossed with A1,
    and the angle's share of a x b's error (|d phi| <= G sin phi, |a1| |a2| ~ 1); theta_k keeps the
    main bound."""
    c, n, phi, B, w = _interp_parts(a1, a2, k)
    none = [[MP.inf, 0] for _ in range(4)]
    if n == 0:
        return none
    e, G = cross_axis_error(a1, a2, n, B, u, eta, INTERP_C)
    k = to_mp(k)
    kp = k * phi
    sk = abs(MP.sin(kp))  # k phi <= pi at 60 digits: an absolute 1e-60 (beside G's, never the whole)
    _, D = cross_box(a1, a2, u, eta, INTERP_C)
    dphi = k * MP.sqrt(sum(d * d for d in D)) / (_norm(a1) * _norm(a2))  # G sin phi
    ak = _interpolate(a1, theta1, a2, theta2, k)[1:]
    A1 = [abs(to_mp(x)) for x in a1]
    out = [[MP.inf, 0]]
    for i in range(3):
        j, m = (i + 1) % 3, (i + 2) % 3
        axis = sk * (e[j] * A1[m] + e[m] * A1[j])
        out.append(within_range([axis + (A1[i] + abs(w[i])) * dphi, (A1[i] + abs(w[i])) * (1 + kp) + abs(ak[i])],
                                ak[i]))
    return out


def _interp_domain(dtype):
    u = unit_roundoff(dtype)
    return lambda a1, theta1, a2, theta2, k: is_unit(a1, u) and is_unit(a2, u) and 0 <= k <= 1


register(Formula(
    id="axis_angle.interpolate",
    title="Interpolating axis and angle separately: A_k = R_B(k phi) A1 about B = A1 x A2, "
          "theta_k = (1 - k) theta1 + k theta2",
    chapter=7,
    section=SEC_INTERP,
    statement=r"\mathbf{B} = \frac{\mathbf{A}_1 \times \mathbf{A}_2}{|\mathbf{A}_1 \times \mathbf{A}_2|},\ "
              r"\phi = \operatorname{atan2}(|\mathbf{A}_1\times\mathbf{A}_2|, \mathbf{A}_1\cdot\mathbf{A}_2),\ "
              r"\mathbf{A}_k = R_{\mathbf{B}}(k\phi)\mathbf{A}_1,\ \theta_k = (1 - k)\theta_1 + k\theta_2",
    inputs=(Arg("a1", (3,), "unit_vector", f"unit: |(|a1| - 1)| <= {C.UNIT_TOL} u"),
            Arg("theta1", (), "angle", "any finite angle"),
            Arg("a2", (3,), "unit_vector", f"unit: |(|a2| - 1)| <= {C.UNIT_TOL} u"),
            Arg("theta2", (), "angle", "any finite angle"),
            Arg("k", (), "parameter", "k in [0, 1]")),
    output=Output("theta_axis", (4,), "axis_angle"),
    oracle=_interpolate,
    tolerance=Tolerance(
        c=INTERP_C,
        condition=r"theta_k: kappa = (|(1-k) theta_1| + |k theta_2|) / |theta_k|; A_k: absolute, 1 + k phi + "
                  r"|sin(k phi)| / |A_1 x A_2| (the plane of A1, A2 is ill-conditioned near antiparallel)",
        why="theta_k: 1 - k, two products and a sum, 3u of the scale (exact at k = 0 and k = 1). A_k = cos(k "
            "phi) A1 + sin(k phi) (B x A1), B x A1 the unit vector of the plane, perpendicular to A1 "
            "(R_B(k phi) A1 by Rodrigues with B . A1 = 0): c = A1 x A2 from exact (Dekker) products, within "
            "2u |c_i| + 2u^2 (2u absolute, as the problem's condition allows for), A1 . A2 within 3u, so phi "
            "within 6u (atan2 is 1-Lipschitz in (|c|, d) on the unit circle) and k phi "
            "within 6u + u k phi; cos, sin within an ulp plus that share; B = c / |c| within 4u / |c| (so "
            "B x A1 within 4u / |c| + 2u), times sin(k phi); two products and a sum (2u |A_k,i|): c = 10 "
            "on the scale (|A1_i| + |w_i|)(1 + k phi) + |sin(k phi)| / |c| + |A_k,i|. For A1 . A2 >= 0 (phi <= "
            "pi/2) impl uses the same great circle as (sin((1 - k) phi) A1 + sin(k phi) A2') / sin phi, A2' = "
            "|A1| / |A2| A2 (within 3u; then the same function as the oracle's for any lengths), the weights "
            "(1 - k) s1, s1 = sinc((1 - k) phi) / sinc phi and k s2, s2 = sinc(k phi) / sinc phi (the series 1 - "
            "x^2/6 + x^4/120 below x^2 = sqrt(u)): weights <= 1 within 6u + u k phi, two products and a sum 3u, "
            "A2'_i = cos phi A1_i + sin phi w_i so |A2'_i| <= |A1_i| + |w_i|: inside the same scale. "
            "It is smooth at A1 = A2 (the "
            "rotation form takes its axis from B, undefined there), and written A1 + k s2 (A2' - A1) + m A1 (m the "
            "weights' sum - 1 as (1 - k)(s1 - 1) + k (s2 - 1)) exactly A1 at k = 0 and for parallel axes. "
            "Ceiling (_interpolate_cap): B's error componentwise, each c_k within c (u T_k + eta), through "
            "the box of a1 x a2 (cross_axis_error): exact zeros keep the great circle's plane",
        scale=_interpolate_scale,
        cap=_interpolate_cap,
        cap_rounding=True,
    ),
    conventions=(AA_CONVENTION, C.ACTIVE_RIGHT_HAND),
    dtype_domain=_interp_domain,
    bad_input=(("a1", unit_rule("a1")), ("a2", unit_rule("a2")), ("k", K_RULE)),
    errata=(ACOS_ERRATUM, Erratum(
        key="seed-interpolate-unnormalised-B",
        seed_says="B = A1 x A2, A_k = R_B(k phi) A1",
        correct="R_B means the rotation about the unit axis B / |B| (|A1 x A2| = sin phi is not 1): B must "
                "be normalised before Rodrigues (or R_B read as a rotation about a direction)",
        why="Rodrigues with the unnormalised B = sin(phi) B^ gives I + sin(t) K + (1 - cos t) K^2 with K "
            "scaled by sin phi and K^2 by sin^2 phi: no rotation (not orthonormal), and A_k leaves the "
            "unit sphere and misses A2 at k = 1. axis_angle.interpolate:accuracy and :endpoints fail it",
        literal="interpolate_seed_unnormalised_B",
    ), Erratum(
        key="seed-interpolate-parallel",
        seed_says="B = A1 x A2 (and phi from acos of the normalised dot product), for any A1, A2",
        correct="parallel axes (A1 x A2 = 0, A1 . A2 > 0): phi = 0 and A_k = A1 for every k (B is not "
                "needed). Antiparallel (A1 x A2 = 0, A1 . A2 < 0): every great circle through A1 and A2 "
                "is one, so the answer is a set; the spec defines B = A1 x e_m / |A1 x e_m| with e_m the "
                "coordinate axis of A1's smallest component (impl and the oracle agree)",
        why="B = 0 / 0 gives NaN for every k, though the parallel case has the obvious answer A1. "
            "axis_angle.interpolate:accuracy runs exactly parallel and antiparallel pairs",
        literal="interpolate_zero_B",
    )),
    notes="The axis moves on the great circle from A1 to A2 at constant speed (angle k phi from A1, in "
          "the plane of A1 and A2) and the angle linearly; this is not the rotation interpolation of slerp "
          "(chapter 9), and the seed's 'can't efficiently compose' stands. k outside [0, 1] is rejected. "
          "Differentiable at parallel axes (the slerp form for A1 . A2 >= 0): at A1 = A2 = e_x, k = 1/2, "
          "dA_y/dA2_y = 1/2.",
))


# --- the rotation between two directions ----------------------------------------------------------

def _align_parts(a, b):
    c = vcross(a, b)
    n = _norm(c)
    phi = MP.atan2(n, to_mp(vdot(a, b)))
    if n == 0:
        B = defined_perpendicular([to_mp(x) for x in a])
    else:
        B = [to_mp(x) / n for x in c]
    return n, phi, B


def _align(a, b):
    _, phi, B = _align_parts(a, b)
    S, V, _ = _sv(phi)
    return rodrigues(B, S, V)


def _align_cap(a, b, u, eta):
    """The componentwise ceiling (cross_axis_error): R_ij = cos phi d_ij - sin phi eps_ijk B_k + (1 - cos
    phi) B_i B_j moves with B by sin phi e_k (i != j) and (1 - cos phi) times the smaller of e_i |B_j| +
    |B_i| e_j + e_i e_j and axis_products_error's bound,
    and with phi by at most 3 |d phi|, |d phi| <= |dc| / (|a| |b|) = G sin phi for a x b's share; the
    rest (phi's other roundings, Rodrigues') is the main bound's 2 + |R_ij| under the same c."""
    n, phi, B = _align_parts(a, b)
    none = [[[MP.inf, 0] for _ in range(3)] for _ in range(3)]
    if n == 0:
        return none
    e, G = cross_axis_error(a, b, n, B, u, eta, ALIGN_C)
    c, D = cross_box(a, b, u, eta, ALIGN_C)
    P = axis_products_error(c, D, B, u)
    S, V, _ = _sv(phi)
    R = rodrigues(B, S, V)
    dphi = 3 * MP.sqrt(sum(d * d for d in D)) / (_norm(a) * _norm(b))  # G sin phi (mpmath's sin near pi is 1e-60 off)
    out = []
    for i in range(3):
        row = []
        for j in range(3):
            axis = V * min(e[i] * abs(B[j]) + abs(B[i]) * e[j] + e[i] * e[j], P[i][j])
            if i != j:
                axis += n / (_norm(a) * _norm(b)) * e[3 - i - j]  # sin phi, exactly
            row.append(within_range([axis + dphi, 2 + abs(R[i][j])], R[i][j]))
        out.append(row)
    return out


def _align_scale(a, b):
    n, phi, B = _align_parts(a, b)
    S, V, _ = _sv(phi)
    R = rodrigues(B, S, V)
    # B's share, (1 - cos phi) times B's error in units of u: normwise 2 / sin(phi) (2 tan(phi/2) in
    # all), componentwise 2 |T| / |c|, T_k = |a_i b_j| + |a_j b_i| the products a x b rounds (exact zeros
    # and small products keep the axis: the tolerance lint found 2e8 allowed where a x b is exact);
    # the smaller. Exactly antiparallel (n = 0, phi = pi: mpmath's sin(pi) is 1e-60, not 0) the defined
    # perpendicular is exact, and the share is 2
    if n != 0:
        T = cross_terms(a, b)
        t = V * (min(2 / S, 2 * MP.sqrt(sum(x * x for x in T)) / n) if T is not None else 2 / S)
    else:
        t = MP.mpf(2) if phi != 0 else MP.mpf(0)
    return [[2 + abs(R[i][j]) + t for j in range(3)] for i in range(3)]


register(Formula(
    id="rotation.align",
    title="The smallest rotation taking the direction a to the direction b",
    chapter=7,
    section=SEC_AA,
    statement=r"\mathbf{R} = \text{axis\_angle.to\_matrix}\left(\frac{\mathbf{a}\times\mathbf{b}}{|\mathbf{a}"
              r"\times\mathbf{b}|}, "
              r"\operatorname{atan2}(|\mathbf{a}\times\mathbf{b}|, \mathbf{a}\cdot\mathbf{b})\right)",
    inputs=(Arg("a", (3,), "vector", "nonzero, any length"), Arg("b", (3,), "vector", "nonzero, any length")),
    output=Output("R", (3, 3), "rotation"),
    oracle=_align,
    tolerance=Tolerance(
        c=ALIGN_C,
        condition=r"absolute: 2 + |R_{ij}| + (1 - cos phi) min(2 / sin phi, 2 |T| / |a x b|), T_k = |a_i b_j| + "
                  r"|a_j b_i| (the axis a x b / |a x b| is ill-conditioned near antiparallel, normwise by 1/sin phi, "
                  r"componentwise by |T| / |a x b|, which exact zeros keep small: its error is multiplied by "
                  r"1 - cos phi ~ 2)",
        why="a, b scaled exactly by powers of two; c = a x b from exact (Dekker) products, within 2u |c_i| + "
            "2u^2 |a||b|, a . b within 3u |a||b|, so phi within 6u; B = c / |c| within 4u + 4u^2 / sin phi "
            "(impl is that accurate; the bound keeps the problem's condition, a relative perturbation u of a "
            "or b turning the axis by u / sin phi, i.e. B within 4u / sin phi); Rodrigues (axis_angle.to_matrix: "
            "9u of its scale, <= 3u per entry here) with the error of B passed on by sin phi (4u) and by "
            "1 - cos phi (8u tan(phi/2) as 2 V / sin phi): c = 8 on 2 + |R_ij| + 2 tan(phi/2). For a^ . b^ >= 0 "
            "impl uses I + [c]_x + [c]_x^2 / (1 + d), c = a^ x b^, d = a^ . b^ (a^, b^ normalised within 2u, c "
            "within 4u, d within 4u, 1 + d >= 1 so the quotient within 7u): a few u per entry, inside the same "
            "bound, and smooth at a = b (the atan2 form's axis is undefined there and its gradient vanishes). "
            "For d < 0 that form divides by 1 + d ~ 0 (relative error u / (1 + d)) and fails this bound. "
            "Ceiling (_align_cap): the axis's share taken componentwise, each c_k within c (u T_k + eta) and "
            "B = c / |c| over that box (cross_axis_error, axis_products_error), so exact zeros of a x b keep "
            "the axis where the normwise share allows any",
        scale=_align_scale,
        cap=_align_cap,
        cap_rounding=True,
    ),
    conventions=(C.COLUMN_VECTORS, C.ACTIVE_RIGHT_HAND),
    domain=lambda a, b: any(x != 0 for x in a) and any(x != 0 for x in b),
    bad_input=(("a", NONZERO_RULE), ("b", NONZERO_RULE)),
    examples=(Example({"a": [1, 0, 0], "b": [0, 1, 0]}, [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
                      "x to y: R_z(pi/2) (chapter 4)"),
              Example({"a": [2, 0, 0], "b": [3, 0, 0]}, [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "parallel: I")),
    notes="Not in the seed; the seed's B = A1 x A2, phi construction applied to two directions. Parallel: "
          "I. Antiparallel: a set (every half-turn about an axis perpendicular to a); the spec defines "
          "the half-turn about a x e_m / |a x e_m| (e_m a's smallest component). R a/|a| = b/|b|, the "
          "angle of R is the angle between a and b, and its axis is perpendicular to both. Differentiable at "
          "parallel a, b (the 1 + d form for a . b >= 0): at a = b = e_x, dR_10/db_y = 1.",
))


require_finite(7)
