"""Chapter 8 of the seed: quaternions. Hamilton's algebra (i^2 = j^2 = k^2 = ijk = -1), the
product, conjugate, norm and inverse, unit quaternions as rotations (from an axis and angle,
rotating a vector, to and from a rotation matrix), and the table of special rotations.

Quaternions are scalar first, q = [w, x, y, z] = w + x i + y j + z k (the seed's [q0, q1, q2, q3]
and <s, v>), with Hamilton's product; a unit q rotates v by v' = q [0, v] q^-1 (active, column
vectors, right-handed: the same rotations as chapter 4's R_x, R_y, R_z). q and -q are the same
rotation: from_matrix's answer is a set {q, -q} and is compared up to sign (and by the geodesic
angle of the relative quaternion, 2 atan2(|v|, |w|)); every other output is a function of its
input and is compared componentwise.

Unit quaternions and unit axes are checked like the unit normals of chapter 3 (spec.planes):
|(|q| - 1)| <= UNIT_TOL u, never normalised silently, and the oracles use the q given, as it is
(the formula evaluated exactly on the target's inputs). Rotation matrices are checked like
chapter 4's closed-form inverses: |R^T R - I| <= ORTHO_TOL u entrywise, and det R = +1.

Every float input of this chapter must be finite: +-inf raises (FINITE_RULE), NaN propagates."""
from __future__ import annotations

import functools
from fractions import Fraction

from . import conventions as C
from .exact import MP, to_fraction, to_mp, unit_roundoff, vcross, vdot
from .formula import Arg, Erratum, Example, Formula, Output, Tolerance, range_cap, register, require_finite
from .planes import is_unit, unit_rule
from .transforms import ORTHO_TOL, matmul, orthonormal_to, transpose

SEC_MATH = "Quaternion Math: addition, multiplication, inverse, conjugate (and Quaternions (Imaginary Space): ijk = -1)"
SEC_UNIT = "Unit Quaternions: |q| = sqrt(q0^2 + q1^2 + q2^2 + q3^2) = 1"
SEC_ROT = "Quaternions as Rotations: q = [cos(theta/2), a sin(theta/2)]"
SEC_ROTATE = "Rotating Vectors Using Quaternions: v' = q v q^-1"
SEC_MATRIX = "Quaternion to Matrix"

Z, ONE = Fraction(0), Fraction(1)
QUAT_CONVENTION = "Hamilton quaternions, scalar first [w, x, y, z]; v' = q [0, v] q^-1; q and -q are one rotation"

# The unit rule of chapter 3, for 4 components: the computed q . q (four squares, three sums) is
# within gamma_4 ~ 4u of q . q, one u more than for 3 components (spec.planes.unit_check_tolerance).
QUAT_UNIT_CHECK = 2 * C.UNIT_TOL + 5
ZERO_RULE = "must be nonzero (the zero quaternion has no inverse)"
ROTATION_RULE = (f"must be a rotation matrix: orthonormal, |R^T R - I| <= {ORTHO_TOL} u entrywise, and det R = +1 "
                 "(a reflection, det -1, is no rotation; checked, never projected onto a rotation)")


# --- exact quaternion algebra (lists [w, x, y, z] of Fractions or mpf) ----------------------------

def qmul(p, q):
    """Hamilton's product [s1 s2 - v1 . v2, s1 v2 + s2 v1 + v1 x v2]."""
    s1, v1, s2, v2 = p[0], list(p[1:]), q[0], list(q[1:])
    c = vcross(v1, v2)
    return [s1 * s2 - vdot(v1, v2)] + [s1 * b + s2 * a + cc for a, b, cc in zip(v1, v2, c)]


def mul_scale(p, q):
    """Per component, the sum of |the four products| it adds up."""
    a, b = [abs(x) for x in p], [abs(x) for x in q]
    return [a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] + a[3] * b[2],
            a[0] * b[2] + a[2] * b[0] + a[1] * b[3] + a[3] * b[1],
            a[0] * b[3] + a[3] * b[0] + a[1] * b[2] + a[2] * b[1]]


def conj(q):
    return [q[0], -q[1], -q[2], -q[3]]


def qnorm2(q):
    return sum((x * x for x in q), Z)


def qnorm(q):
    return MP.sqrt(to_mp(qnorm2(q)))


def _inverse(q):
    n2 = qnorm2(q)
    return [x / n2 for x in conj(q)]


E = {"1": [ONE, Z, Z, Z], "i": [Z, ONE, Z, Z], "j": [Z, Z, ONE, Z], "k": [Z, Z, Z, ONE]}


def _neg(q):
    return [-x for x in q]


# the seed's table i^2 = j^2 = k^2 = -1, i = jk = -kj, j = ki = -ik, k = ij = -ji
MUL_TABLE = [("i", "i", _neg(E["1"]), "-1"), ("j", "j", _neg(E["1"]), "-1"), ("k", "k", _neg(E["1"]), "-1"),
             ("j", "k", E["i"], "i"), ("k", "j", _neg(E["i"]), "-i"), ("k", "i", E["j"], "j"),
             ("i", "k", _neg(E["j"]), "-j"), ("i", "j", E["k"], "k"), ("j", "i", _neg(E["k"]), "-k"),
             ("1", "i", E["i"], "i (1 is the identity)"), ("k", "1", E["k"], "k (1 is the identity)")]

register(Formula(
    id="quat.mul",
    title="Hamilton's product pq = [s1 s2 - v1 . v2, s1 v2 + s2 v1 + v1 x v2]",
    chapter=8,
    section=SEC_MATH,
    statement=r"[s_1, \mathbf{v}_1][s_2, \mathbf{v}_2] = [s_1 s_2 - \mathbf{v}_1\cdot\mathbf{v}_2,\ "
              r"s_1\mathbf{v}_2 + s_2\mathbf{v}_1 + \mathbf{v}_1\times\mathbf{v}_2]",
    inputs=(Arg("p", (4,), "quaternion"), Arg("q", (4,), "quaternion")),
    output=Output("pq", (4,), "quaternion"),
    oracle=qmul,
    tolerance=Tolerance(
        c=4.0,
        condition=r"kappa_i = (\sum |p_a q_b| over the four products of component i) / |(pq)_i|",
        why="each component is a signed sum of four products: |error| <= gamma_4 sum |p_a q_b| (~4u, less "
            "with FMA or another summation order, which the bound admits); four products may underflow, "
            "eta / 2 each. No scaling is needed: a product overflows only where the scale does",
        scale=mul_scale,
    ),
    conventions=(QUAT_CONVENTION,),
    examples=tuple(Example({"p": E[a], "q": E[b]}, want, f"seed: {a} {b} = {name}"
                           " (i^2 = j^2 = k^2 = -1, i = jk = -kj, j = ki = -ik, k = ij = -ji)")
                   for a, b, want, name in MUL_TABLE),
    notes="Associative, not commutative: pq - qp = [0, 2 v1 x v2] (quat.mul:commutator); |pq| = |p||q| "
          "(quat.mul:norm_multiplicative); ijk = -1 whichever way it is grouped (quat.mul:ijk). The "
          "seed's 'v1 v2' in the scalar part is the dot product. Adding quaternions is componentwise "
          "(as 4-vectors: affine.vector_sum's algebra) and needs no ID of its own.",
))


register(Formula(
    id="quat.conjugate",
    title="Conjugate q* = [s, -v] (a - bi - cj - dk)",
    chapter=8,
    section=SEC_MATH,
    statement=r"q = a + bi + cj + dk \ \Rightarrow\ q^* = a - bi - cj - dk",
    inputs=(Arg("q", (4,), "quaternion"),),
    output=Output("q*", (4,), "quaternion"),
    oracle=conj,
    conventions=(QUAT_CONVENTION,),
    notes="Exact (negation). (pq)* = q* p*, q q* = [|q|^2, 0] (quat.conjugate:reverses_products). For a "
          "unit q it is the inverse; for any other it is not (quat.inverse).",
))


def _norm_scale(q):
    return qnorm(q)


register(Formula(
    id="quat.norm",
    title="Norm |q| = sqrt(q0^2 + q1^2 + q2^2 + q3^2)",
    chapter=8,
    section=SEC_UNIT,
    statement=r"\|q\| = \sqrt{s^2 + x^2 + y^2 + z^2}",
    inputs=(Arg("q", (4,), "quaternion"),),
    output=Output("norm", (), "scalar"),
    oracle=qnorm,
    tolerance=Tolerance(
        c=4.0,
        condition="kappa = 1",
        why="four squares and three sums: 4u relative (gamma_4); the sqrt halves that and adds u: 3u; "
            "c = 4 leaves room for second-order terms. q is first scaled exactly by a power of two to "
            "max |q_i| in [1, 2) (as euclid.norm), so the squares of tiny and huge q neither underflow "
            "nor overflow; a component whose share is below the smallest normal weighs less than u^2",
        scale=_norm_scale,
    ),
    conventions=(QUAT_CONVENTION,),
    notes="Accurate for every quaternion whose norm is representable.",
))


def _inverse_scale(q):
    return [abs(x) for x in _inverse(q)]


register(Formula(
    id="quat.inverse",
    title="Inverse q^-1 = q* / |q|^2 (so that q q^-1 = q^-1 q = [1, 0, 0, 0])",
    chapter=8,
    section=SEC_MATH,
    statement=r"q^{-1} = \frac{q^*}{\|q\|^2} = (1/\|q\|)^2 [s, -\mathbf{v}], \quad q \ne 0",
    inputs=(Arg("q", (4,), "quaternion", "q != 0"),),
    output=Output("q^-1", (4,), "quaternion"),
    oracle=_inverse,
    tolerance=Tolerance(
        c=6.0,
        condition="kappa = 1 per component (a quotient of q_i by a sum of squares)",
        why="q = s 2^E exactly (s's largest component in [1, 2)); q^-1 = s* / (s . s) 2^-E. s . s: four "
            "squares and three sums, 4u relative (gamma_4); the division adds u; the power-of-two "
            "scaling back is exact unless it underflows (two roundings of eta / 2 at most): 5u relative "
            "plus eta, c = 6 with second-order slack. |q|^2 itself would overflow for |q| > 1e154 in "
            "float64 (and underflow for tiny q); the scaled sum cannot. A component whose share of q is "
            "below the smallest normal is subnormal in the scaled units (in s, or in s_i / (s . s)): it "
            "rounds there by eta / 2, and scaling back multiplies that by 2^-E, hence eta_scale = "
            "1 + 2^-E (2^E the binade of max |q_i|; found by the thorough profile: q = [0, 2^-8, "
            "0.0586, 1.7e-310] is 7.9 ulps off in its last component, within eta 2^-E)",
        scale=_inverse_scale,
        eta_scale=lambda q: [1 + 1 / binade(q)] * 4,
    ),
    conventions=(QUAT_CONVENTION,),
    domain=lambda q: any(x != 0 for x in q),
    bad_input=(("q", ZERO_RULE),),
    notes="The seed's two forms agree: (1/||q||)^2 [s, -v] = q* / ||q||^2. For a unit q, q^-1 = q*; "
          "a non-unit q needs the division (the conjugate alone gives |q|^2 q^-1).",
))


# --- unit quaternions as rotations -----------------------------------------------------------------

def from_axis_angle(axis, angle):
    h = to_mp(angle) / 2
    c, s = MP.cos(h), MP.sin(h)
    return [c] + [s * to_mp(a) for a in axis]


def _from_axis_angle_scale(axis, angle):
    h = abs(to_mp(angle)) / 2
    c, s = abs(MP.cos(to_mp(angle) / 2)), abs(MP.sin(to_mp(angle) / 2))
    return [c + h * s] + [abs(to_mp(a)) * (s + h * c) for a in axis]


def unit_domain4(name):
    def for_dtype(dtype):
        u = unit_roundoff(dtype)
        return lambda **ex: is_unit(ex[name], u)

    return for_dtype


register(Formula(
    id="quat.from_axis_angle",
    title="The rotation by theta about the unit axis a: q = [cos(theta/2), sin(theta/2) a]",
    chapter=8,
    section=SEC_ROT,
    statement=r"\mathbf{q} = \left\langle \cos\frac{\theta}{2},\ \mathbf{a}\sin\frac{\theta}{2} \right\rangle, "
              r"\quad |\mathbf{a}| = 1",
    inputs=(Arg("axis", (3,), "unit_vector", f"unit: |(|axis| - 1)| <= {C.UNIT_TOL} u"),
            Arg("angle", (), "angle", "any finite angle, in radians")),
    output=Output("q", (4,), "quaternion"),
    oracle=from_axis_angle,
    tolerance=Tolerance(
        c=3.0,
        condition=r"kappa_w = 1 + |theta/2 tan(theta/2)|, kappa_i = 1 + |theta/2 cot(theta/2)|: the "
                  r"backward-stable share of cos and sin (exact for an argument within u of theta/2)",
        why="theta/2 is exact (a halving; below the smallest normal it rounds by eta / 2, which the sine "
            "passes on with a factor |a_i| <= 1); cos and sin within an ulp each (2u |x|) plus the share "
            "|theta/2| |derivative| u of an argument reduced modulo pi/2; the product by a_i adds u: c = 3. "
            "Capped at the range where u |t| nears 1 "
            "(spec.formula.range_cap: a unit answer is off by at most 1 + |exact_i|)",
        scale=_from_axis_angle_scale,
        cap=lambda **ex: range_cap(from_axis_angle(**ex)),
    ),
    conventions=(QUAT_CONVENTION, C.RADIANS, C.ACTIVE_RIGHT_HAND, C.UNIT_NORMAL),
    dtype_domain=unit_domain4("axis"),
    bad_input=(("axis", unit_rule("axis")),),
    examples=(
        Example({"axis": [1, 0, 0], "angle": 0}, [1, 0, 0, 0], "seed: the identity is 1 (any axis, angle 0)"),
    ),
    notes="If a is unit then so is q (the seed's derivation); a is checked (a zero or non-unit axis is "
          "an error naming axis), never normalised. theta and theta + 2 pi give -q and q: the same "
          "rotation. to_matrix(from_axis_angle(e_x, t)) is chapter 4's R_x(t) "
          "(quat.from_axis_angle:matches_axis_rotations), and angle pi about e_x, e_y, e_z gives i, j, k.",
))


def _vec_rotate(q, v):
    """v + 2w (u x v) + 2 u x (u x v): q [0, v] q^-1 for a unit q (the seed's derivation)."""
    w, u = q[0], list(q[1:])
    t = [2 * x for x in vcross(u, v)]
    ut = vcross(u, t)
    return [a + w * b + c for a, b, c in zip(v, t, ut)]


def rotate(q, v):
    return _vec_rotate(q, v)


def _plus_cross(a, b):
    """|a| x |b| with every term added: the magnitudes that a x b's two products have."""
    a, b = [abs(x) for x in a], [abs(x) for x in b]
    return [a[1] * b[2] + a[2] * b[1], a[2] * b[0] + a[0] * b[2], a[0] * b[1] + a[1] * b[0]]


def binade(x):
    """2^E with max|x_i| 2^-E in [1, 2) (1 for 0): the factor impl scales by (core.to_binade)."""
    m = max(abs(to_fraction(y)) for y in x)
    if m == 0:
        return ONE
    e = m.numerator.bit_length() - m.denominator.bit_length()
    if Fraction(2) ** e > m:
        e -= 1
    return Fraction(2) ** e


def _rotate_scale(q, v):
    w, u = abs(q[0]), [abs(x) for x in q[1:]]
    T = [2 * x for x in _plus_cross(u, v)]
    uT = _plus_cross(u, T)
    return [abs(a) + w * b + c for a, b, c in zip(v, T, uT)]


register(Formula(
    id="quat.rotate",
    title="Rotate a vector by a unit quaternion: v' = q [0, v] q^-1",
    chapter=8,
    section=SEC_ROTATE,
    statement=r"[0, \mathbf{v}'] = \mathbf{q}\,[0, \mathbf{v}]\,\mathbf{q}^{-1} = "
              r"[0,\ \mathbf{v} + 2w(\mathbf{u}\times\mathbf{v}) + 2\mathbf{u}\times(\mathbf{u}\times\mathbf{v})], "
              r"\quad \mathbf{q} = [w, \mathbf{u}],\ |\mathbf{q}| = 1",
    inputs=(Arg("q", (4,), "unit_quaternion", f"unit: |(|q| - 1)| <= {C.UNIT_TOL} u"), Arg("v", (3,), "vector")),
    output=Output("v'", (3,), "vector"),
    oracle=rotate,
    tolerance=Tolerance(
        c=7.0,
        condition=r"kappa_i = (|v_i| + |w| T_i + (|u| \times_+ T)_i) / |v'_i|, T = 2 |u| \times_+ |v| (cross "
                  r"products with every term added)",
        why="impl scales v exactly by a power of two to max |v_i| in [1, 2), then t = 2 u x v (two products "
            "and a difference: gamma_2 T), v' = v + w t + u x t (four terms: gamma_4 of their magnitudes, "
            "plus the propagated error of t, |w| + |u_j| + |u_k| times gamma_2 T): at most (4 + 2) u times "
            "the scale, c = 7 with second-order slack; FMA or another order only lowers it. Underflowed "
            "products (eta / 2 each, seven of them, weighted by components <= 1) count in the scaled "
            "units, hence eta_scale = 2^E + 1 (2^E the binade of max |v_i|; the 1 for scaling back)",
        scale=_rotate_scale,
        eta_scale=lambda q, v: [binade(v) + 1] * 3,
    ),
    conventions=(QUAT_CONVENTION, C.ACTIVE_RIGHT_HAND, C.COLUMN_VECTORS),
    dtype_domain=unit_domain4("q"),
    bad_input=(("q", unit_rule("q")),),
    errata=(Erratum(
        key="seed-rotate-conjugate-as-inverse",
        seed_says="v' = Rot(v) = q v q^-1 ... q q_p q^-1 = [w, v] [0, p] [w, -v] = [w, v] [p . v, w p - p x v] "
                  "= ... (q^-1 written as [w, -v])",
        correct="q^-1 = [w, -v] / |q|^2 (the seed's own inverse); [w, -v] is q^-1 only for a unit q. The "
                "expansion (and its result v' = (w^2 - v.v) p + 2w v x p + 2(v.p) v) holds for |q| = 1, "
                "which must be required (and is checked here), not assumed",
        why="for |q| != 1, q [0, p] q* = |q|^2 [0, R p]: the vector is rotated and scaled by |q|^2. A "
            "rotation that accepts any q and uses the conjugate returns 4 p' for q = 2 [1, 0, 0, 0]; "
            "quat.rotate:rejects fails it",
        literal="rotate_conjugate_any_q",
    ),),
    notes="Requires a unit q (checked: |q . q - 1| <= "
          f"{QUAT_UNIT_CHECK} u on the computed q . q; never normalised). The oracle is the formula "
          "evaluated exactly on the q given, which is q v q^-1 when q is exactly unit and within "
          "2 |(|q|^2 - 1)| |v| of it otherwise. rotate(q, v) = rotate(-q, v) = to_matrix(q) v; |v'| = |v|.",
))


def to_matrix(q):
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def _to_matrix_scale(q):
    w, x, y, z = [abs(c) for c in q]
    R = to_matrix(q)
    d = [2 * (y * y + z * z), 2 * (x * x + z * z), 2 * (x * x + y * y)]
    off = {(0, 1): x * y + w * z, (1, 0): x * y + w * z, (0, 2): x * z + w * y, (2, 0): x * z + w * y,
           (1, 2): y * z + w * x, (2, 1): y * z + w * x}
    return [[abs(R[i][j]) + d[i] if i == j else 2 * off[(i, j)] for j in range(3)] for i in range(3)]


register(Formula(
    id="quat.to_matrix",
    title="The rotation matrix of a unit quaternion (column vectors, active)",
    chapter=8,
    section=SEC_MATRIX,
    statement=r"\mathbf{R}(q) = \begin{bmatrix} 1 - 2y^2 - 2z^2 & 2xy - 2wz & 2xz + 2wy \\ "
              r"2xy + 2wz & 1 - 2x^2 - 2z^2 & 2yz - 2wx \\ 2xz - 2wy & 2yz + 2wx & 1 - 2x^2 - 2y^2 \end{bmatrix}",
    inputs=(Arg("q", (4,), "unit_quaternion", f"unit: |(|q| - 1)| <= {C.UNIT_TOL} u"),),
    output=Output("R", (3, 3), "rotation"),
    oracle=to_matrix,
    tolerance=Tolerance(
        c=3.0,
        condition=r"kappa_{ii} = (|R_{ii}| + |1 - R_{ii}|) / |R_{ii}|; "
                  r"kappa_{ij} = 2(|q_a q_b| + |q_c q_d|) / |R_{ij}|",
        why="a diagonal entry is 1 - 2(y^2 + z^2): two squares and a sum (gamma_2 of y^2 + z^2, doubled "
            "exactly) and the subtraction's rounding (u |R_ii|); an off-diagonal one is 2(q_a q_b -+ q_c q_d): "
            "gamma_2 of the two products' magnitudes. c = 3 covers gamma_2 (2u (1 + 2u)) with a whole u to "
            "spare, and two underflowed products (eta / 2 each, doubled)",
        scale=_to_matrix_scale,
    ),
    conventions=(QUAT_CONVENTION, C.COLUMN_VECTORS, C.ACTIVE_RIGHT_HAND),
    dtype_domain=unit_domain4("q"),
    bad_input=(("q", unit_rule("q")),),
    errata=(Erratum(
        key="seed-quat-matrix-transposed",
        seed_says="Quaternion to Matrix: [[1 - 2q2^2 - 2q3^2, 2q1q2 + 2q0q3, 2q1q3 - 2q0q2], "
                  "[2q1q2 - 2q0q3, 1 - 2q1^2 - 2q3^2, 2q2q3 + 2q0q1], "
                  "[2q1q3 + 2q0q2, 2q2q3 - 2q0q1, 1 - 2q1^2 - 2q2^2]]",
        correct="with column vectors (p' = R p, as the seed's own rotation matrices) and v' = q v q^-1, R is "
                "the transpose: [[1 - 2y^2 - 2z^2, 2xy - 2wz, 2xz + 2wy], [2xy + 2wz, 1 - 2x^2 - 2z^2, "
                "2yz - 2wx], [2xz - 2wy, 2yz + 2wx, 1 - 2x^2 - 2y^2]]. The seed's matrix is R(q)^T = R(q*), "
                "the rotation by -theta: the row-vector (p' = p R) or passive convention",
        why="for q = [cos(t/2), 0, 0, sin(t/2)] (t about z) the seed's entry (1, 2) is 2 q0 q3 = sin t, "
            "while the seed's own R_z(t) (chapter 4) has -sin t there, and q [0, e_x] q^-1 = "
            "[0, cos t, sin t, 0] is R_z(t) e_x, not its transpose's. quat.to_matrix:accuracy, "
            "quat.to_matrix:composition and quat.from_axis_angle:matches_axis_rotations fail it",
        literal="to_matrix_seed_transposed",
    ),),
    examples=(
        Example({"q": [1, 0, 0, 0]}, [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "seed table: identity (no rotation): 1"),
        Example({"q": [-1, 0, 0, 0]}, [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "seed table: identity (no rotation): -1"),
        Example({"q": [0, 1, 0, 0]}, [[1, 0, 0], [0, -1, 0], [0, 0, -1]], "seed table: 180 degrees about x: i"),
        Example({"q": [0, -1, 0, 0]}, [[1, 0, 0], [0, -1, 0], [0, 0, -1]], "seed table: 180 degrees about x: -i"),
        Example({"q": [0, 0, 1, 0]}, [[-1, 0, 0], [0, 1, 0], [0, 0, -1]], "seed table: 180 degrees about y: j"),
        Example({"q": [0, 0, -1, 0]}, [[-1, 0, 0], [0, 1, 0], [0, 0, -1]], "seed table: 180 degrees about y: -j"),
        Example({"q": [0, 0, 0, 1]}, [[-1, 0, 0], [0, -1, 0], [0, 0, 1]], "seed table: 180 degrees about z: k"),
        Example({"q": [0, 0, 0, -1]}, [[-1, 0, 0], [0, -1, 0], [0, 0, 1]], "seed table: 180 degrees about z: -k"),
    ),
    notes="Requires a unit q (checked, never normalised); the oracle is the formula on the q given. "
          "Even in q: R(-q) = R(q) bit for bit (every term is a product of two components). "
          "R(pq) = R(p) R(q) (composition) up to the exact difference of the two sides for q, p "
          "unit only to within rounding.",
))


# --- from a rotation matrix --------------------------------------------------------------------------

def _mp_matrix(R):
    return [[to_mp(x) for x in row] for row in R]


def polar_factor(R):
    """The orthogonal polar factor Q of a nonsingular 3x3 R (mpf), by Newton-Schulz iteration
    X <- X (3I - X^T X) / 2 from X = R (quadratic convergence while |X^T X - I| < 1; R is
    orthonormal to within a few ulps in the domain, so 7 steps reach 2^-200)."""
    X = _mp_matrix(R)
    eps = MP.mpf(2) ** (-MP.prec + 8)
    for _ in range(60):
        G = matmul(transpose(X), X)
        err = max(abs(G[i][j] - (1 if i == j else 0)) for i in range(3) for j in range(3))
        if err < eps:
            break
        Y = [[(3 if i == j else 0) - G[i][j] for j in range(3)] for i in range(3)]
        X = [[v / 2 for v in row] for row in matmul(X, Y)]
    else:
        raise ValueError("R is too far from orthonormal for the polar iteration")
    return X


def shepperd(Q):
    """The quaternion of the rotation Q (mpf), by the branch of the largest of 4w^2, 4x^2, 4y^2, 4z^2
    (read from the diagonal); that component is made positive."""
    d = [1 + Q[0][0] + Q[1][1] + Q[2][2], 1 + Q[0][0] - Q[1][1] - Q[2][2],
         1 - Q[0][0] + Q[1][1] - Q[2][2], 1 - Q[0][0] - Q[1][1] + Q[2][2]]
    k = max(range(4), key=lambda i: d[i])
    N = shepperd_numerators(Q, d[k])[k]
    r = 2 * MP.sqrt(d[k])
    return [n / r for n in N]


def shepperd_numerators(R, m):
    """Per branch k, the 4-vector 4 q_k q (with the chosen component's 4 q_k^2 = m)."""
    a = R[2][1] - R[1][2]
    b = R[0][2] - R[2][0]
    c = R[1][0] - R[0][1]
    xy, xz, yz = R[0][1] + R[1][0], R[0][2] + R[2][0], R[1][2] + R[2][1]
    return [[m, a, b, c], [a, m, xy, xz], [b, xy, m, yz], [c, xz, yz, m]]


@functools.lru_cache(maxsize=4096)
def _from_matrix_of(key, prec):  # prec: the working precision is part of the answer
    return tuple(shepperd(polar_factor([list(row) for row in key])))


def from_matrix(R):
    """The quaternion of R's orthogonal polar factor (cached: the laws ask for it several times)."""
    return list(_from_matrix_of(tuple(tuple(to_fraction(x) for x in row) for row in R), MP.prec))


FROM_MATRIX_C = 7.0


# the entries of R each numerator of Shepperd's branches reads: R21, R12 (a and yz), R02, R20 (b and
# xz), R10, R01 (c and xy); m reads the diagonal. Per branch, the pair (or "d") behind each component.
_PAIRS = {"x": ((2, 1), (1, 2)), "y": ((0, 2), (2, 0)), "z": ((1, 0), (0, 1)), "d": ((0, 0), (1, 1), (2, 2))}
_BRANCH_READS = (("d", "x", "y", "z"), ("x", "d", "z", "y"), ("y", "z", "d", "x"), ("z", "y", "x", "d"))


@functools.lru_cache(maxsize=4096)
def _from_matrix_errors_of(key):
    R = [list(row) for row in key]
    A = [[abs(x) for x in row] for row in R]
    AAA = matmul(A, matmul(transpose(A), A))
    G = matmul(transpose(R), R)
    D = [[abs(G[i][j] - (1 if i == j else 0)) for j in range(3)] for i in range(3)]
    e = max(max(row) for row in D)
    DD = matmul(A, matmul(D, D)) if e else None
    f = [[Fraction(3, 2) * AAA[i][j] + 4 * A[i][j] + (3 * DD[i][j] / e if e else 0) for j in range(3)]
         for i in range(3)]
    sums = {k: sum(f[i][j] for i, j in ij) for k, ij in _PAIRS.items()}
    d = [1 + R[0][0] + R[1][1] + R[2][2], 1 + R[0][0] - R[1][1] - R[2][2],
         1 - R[0][0] + R[1][1] - R[2][2], 1 - R[0][0] - R[1][1] + R[2][2]]
    q = [abs(x) for x in from_matrix(R)]
    out = [MP.mpf(0)] * 4
    for k in range(4):
        if d[k] < Fraction(7, 8):  # impl's branch has the largest m >= 1; near a tie, either one
            continue
        m = to_mp(d[k])
        reads = _BRANCH_READS[k]
        for i in range(4):
            b = to_mp(sums[reads[i]]) / (2 * MP.sqrt(m)) + q[i] * to_mp(sums["d"]) / (2 * m) + 9 * q[i]
            out[i] = max(out[i], b)
    return tuple(out)


def from_matrix_errors(R):
    """impl's error in each component of quat.from_matrix's q, in units of u, from R's entries (the
    componentwise form of the analysis in quat.from_matrix's tolerance): the Newton-Schulz step's
    rounding F_ij <= u (1.5 (|R| |R|^T |R|)_ij + 4 |R_ij|) and its second-order term (3/8) (|R| D^2)_ij,
    D = |R^T R - I| (written as u 3 (|R| D^2)_ij / max D, as max D <= 8u in the domain), then Shepperd's
    q = N / (2 sqrt m): dq_i <= dN_i / (2 sqrt m) + |q_i| dm / (2m) + 9u |q_i| (its own rounding).
    Every product of three entries in |R| |R|^T |R|_ij (i != j) has an off-diagonal factor: near the
    identity (and near a half-turn about an axis) the numerators' errors are as small as the entries
    they read, and so is the rotation's. The largest over the branches impl may take (m >= 7/8)."""
    return list(_from_matrix_errors_of(tuple(tuple(to_fraction(x) for x in row) for row in R)))


def _from_matrix_scale(R):
    """The smaller of the two analyses (both bound impl's error): the normwise 6.6u (1 + 3|q_i|) and the
    componentwise from_matrix_errors (c = 7 taken out of it)."""
    fine = from_matrix_errors(R)
    return [min(1 + 3 * abs(x), b / FROM_MATRIX_C) for x, b in zip(from_matrix(R), fine)]


def from_matrix_domain(dtype):
    u = unit_roundoff(dtype)

    def dom(R):
        R = [[to_fraction(x) for x in row] for row in R]
        if not orthonormal_to(R, u):
            return False
        det = (R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) - R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0])
               + R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]))
        return det > 0

    return dom


register(Formula(
    id="quat.from_matrix",
    title="The unit quaternion of a rotation matrix (Shepperd's stable branch choice); the answer is q or -q",
    chapter=8,
    section=SEC_MATRIX,
    statement=r"4w^2 = 1 + \operatorname{tr}\mathbf{R},\ 4x^2 = 1 + R_{00} - R_{11} - R_{22},\ \dots;\ "
              r"\text{with the largest, } \mathbf{q} = \tfrac{1}{2\sqrt{m}}[m, R_{21} - R_{12}, R_{02} - R_{20}, "
              r"R_{10} - R_{01}] \text{ (branch } w\text{), etc.}",
    inputs=(Arg("R", (3, 3), "rotation", ROTATION_RULE),),
    output=Output("q", (4,), "quaternion_set"),
    oracle=from_matrix,
    tolerance=Tolerance(
        c=FROM_MATRIX_C,
        condition="kappa = 1: a rotation by angle alpha moves q by 2 sin(alpha / 4) <= alpha / 2 (an "
                  "isometry up to that factor); per component of the representative of {q, -q} nearest the "
                  "answer, and 2 |bound| in the geodesic angle. Componentwise where R's entries are small: "
                  "rounding R_ij by u |R_ij| moves the numerators that read it by as much, so near the "
                  "identity the vector part's bound is relative (a rotation by 1e-20 is not the identity)",
        why="The oracle: a float R is orthonormal only to within rounding, so it is no rotation and has "
            "no quaternion. The spec's answer is the quaternion of its orthogonal polar factor Q (the "
            "nearest rotation, computed exactly: Newton-Schulz at 200 bits). impl first takes one "
            "Newton-Schulz step R' = R (3I - R^T R) / 2: exactly, R = Q (I + E) gives R' = Q (I - 3E^2/2 - "
            "E^3/2), so |R^T R - I| (<= 8u in the domain, 2|E|) enters only squared (<= 96 u^2: in c's "
            "slack), and the step's derivative is the polar factor's. Rounded, R' = Q + F with "
            "|F_ij| <= u (1.5 (|R||R|^T|R|)_ij + 4 |R_ij|) <= 6.6u (|R|^T|R| <= 1 entrywise). Shepperd on R' "
            "(branch of the largest m = 4 q_k^2 >= 1, q = N / (2 sqrt m)): F moves each numerator by at "
            "most 2 max|F| and m by 3 max|F|, so q_i by <= 6.6u + 10u |q_i|; its own rounding (m from three "
            "sums of terms <= 1: 12u absolute, 12u relative as m >= 1, halved by the sqrt; a sum in the "
            "numerator, the sqrt and the division) adds 9u |q_i|. Total 6.6u (1 + 3 |q_i|) per component: "
            "scale 1 + 3 |q_i|, c = 7. Entry by entry (from_matrix_errors), F_ij's bound and the numerators' "
            "sums give dq_i <= u (sum_N_i f / (2 sqrt m) + |q_i| sum_m f / (2m) + 9 |q_i|); the scale is the "
            "smaller of the two, divided by c",
        scale=_from_matrix_scale,
    ),
    conventions=(QUAT_CONVENTION, C.COLUMN_VECTORS),
    dtype_domain=from_matrix_domain,
    bad_input=(("R", ROTATION_RULE),),
    differentiable=True,
    examples=(
        Example({"R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}, [1, 0, 0, 0], "seed table: identity (no rotation): 1, -1"),
        Example({"R": [[1, 0, 0], [0, -1, 0], [0, 0, -1]]}, [0, 1, 0, 0], "seed table: 180 degrees about x: i, -i"),
        Example({"R": [[-1, 0, 0], [0, 1, 0], [0, 0, -1]]}, [0, 0, 1, 0], "seed table: 180 degrees about y: j, -j"),
        Example({"R": [[-1, 0, 0], [0, -1, 0], [0, 0, 1]]}, [0, 0, 0, 1], "seed table: 180 degrees about z: k, -k"),
    ),
    notes="Not in the seed (which converts only the other way); needed to round-trip. The answer is a set "
          "{q, -q}: impl makes the largest-magnitude component positive (the branch's), the laws compare "
          "up to sign. The trace-only formula w = sqrt(1 + tr R) / 2 divides by w ~ 0 for every turn near "
          "180 degrees (trace near -1); Shepperd's branch has m >= 1 always (the four m add up to 4). "
          "Non-orthonormal and det -1 matrices are rejected, naming R.",
))


# +-inf is bad input for every float argument of the chapter (enforced by impl.core.implements;
# impl.quaternions also checks it first, with transforms._finite_in)
require_finite(8)
