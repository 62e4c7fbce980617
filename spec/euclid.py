"""Chapter 2 of the seed: the Euclidean space. Dot product, size (norm), distance,
normalisation, the angle between vectors, perpendicularity, projections, the cross product."""
from __future__ import annotations

from fractions import Fraction

from . import conventions as C
from .exact import MP, fmt, to_mp, unit_roundoff, vabs, vcross, vdot, vnorm, vscale, vsub
from .formula import Arg, Erratum, Example, Formula, Output, Tolerance, register

SEC_EUCLID = "Euclidean space: |u| = sqrt(u . u)"
SEC_DOT = "the dot product"
NONZERO = "nonzero (the zero vector has no direction)"


def _dot(P, Q):
    return vdot(P, Q)


def _dot_scale(P, Q):
    return vdot(vabs(P), vabs(Q))


register(Formula(
    id="euclid.dot",
    title="Dot product P . Q = Px Qx + Py Qy + Pz Qz = |P||Q| cos a",
    chapter=2,
    section=SEC_DOT,
    statement=r"\mathbf{P}\cdot\mathbf{Q} = P_xQ_x + P_yQ_y + P_zQ_z = |\mathbf{P}||\mathbf{Q}|\cos\alpha",
    inputs=(Arg("P", (3,), "vector"), Arg("Q", (3,), "vector")),
    output=Output("dot", (), "scalar"),
    oracle=_dot,
    tolerance=Tolerance(
        c=3.0,
        condition=r"kappa = \sum|P_i Q_i| / |P \cdot Q| (infinite for perpendicular vectors)",
        why="three products and two sums, recursively: |error| <= gamma_3 sum|P_i Q_i|, gamma_3 ~ 3u",
        scale=_dot_scale,
    ),
    examples=(Example({"P": [0, 1, 1], "Q": [-2, 1, -1]}, 0,
                      "seed: A=[1,0,0], B=[1,1,1], C=[-1,1,-1]; AB . AC = 0, with AC corrected "
                      "(erratum seed-ac-difference)"),
              Example({"P": [1, 0, 0], "Q": [0, -1, 0]}, 0, "seed: P'=(1,0,0), Q'=(0,-1,0), P'.Q' = 0")),
))


def _norm(P):
    return vnorm(P)


register(Formula(
    id="euclid.norm",
    title="Size of a vector |P| = sqrt(Px^2 + Py^2 + Pz^2)",
    chapter=2,
    section="size of a vector",
    statement=r"|\mathbf{P}| = \sqrt{\mathbf{P}\cdot\mathbf{P}} = \sqrt{P_x^2 + P_y^2 + P_z^2}",
    inputs=(Arg("P", (3,), "vector"),),
    output=Output("norm", (), "scalar"),
    oracle=_norm,
    tolerance=Tolerance(
        c=3.0,
        condition="kappa = 1",
        why="squares and sum: 3u relative; sqrt halves that and adds u: 2.5u. Rescaling by a power "
            "of two (exact) keeps the squares of tiny and huge vectors from under- or overflowing",
        scale=lambda P: vnorm(P),
    ),
    notes="Accurate for every vector whose norm is representable: the squares never overflow.",
))


def _distance(A, B):
    return vnorm(vsub(B, A))


register(Formula(
    id="euclid.distance",
    title="Distance of two points |A, B| = |B - A|",
    chapter=2,
    section="example: Dist, distance of two points",
    statement=r"|A, B| = \sqrt{(B_x - A_x)^2 + (B_y - A_y)^2 + (B_z - A_z)^2}",
    inputs=(Arg("A", (3,), "point"), Arg("B", (3,), "point")),
    output=Output("distance", (), "scalar"),
    oracle=_distance,
    tolerance=Tolerance(
        c=4.0,
        condition="kappa = 1",
        why="the norm's 2.5u, plus u for rounding each difference B_i - A_i",
        scale=_distance,
    ),
    conventions=(C.AFFINE_TYPES,),
    errata=(Erratum(
        key="seed-dist-parenthesis",
        seed_says="return sqrt(a[0]-b[0])*(a[0]-b[0]) + (a[1]-b[1])*(a[1]-b[1]) + (a[2]-b[2])*(a[2]-b[2]));",
        correct="return sqrt((a[0]-b[0])*(a[0]-b[0]) + (a[1]-b[1])*(a[1]-b[1]) + (a[2]-b[2])*(a[2]-b[2]));",
        why="the opening parenthesis is misplaced (and the parentheses do not balance): sqrt takes only "
            "a[0]-b[0], so the code returns sqrt(dx) dx + dy^2 + dz^2, NaN when dx < 0. The seed's "
            "own note ('very bad') is about repetition, not this.",
        literal="distance_seed_literal",
    ),),
))


def _normalize(P):
    n = vnorm(P)
    return [MP.mpf(x.numerator) / x.denominator / n for x in P]


register(Formula(
    id="euclid.normalize",
    title="Normalized vector P' = P / |P|",
    chapter=2,
    section="normalized vector",
    statement=r"\mathbf{P}' = \mathbf{P}/|\mathbf{P}|, \quad \mathbf{P} \ne \mathbf{0}",
    inputs=(Arg("P", (3,), "vector", NONZERO),),
    output=Output("unit", (3,), "unit_vector"),
    oracle=_normalize,
    tolerance=Tolerance(
        c=4.0,
        condition="kappa = 1 per component",
        why="the norm's 2.5u (of the vector rescaled by a power of two, exactly) and one division",
        scale=lambda P: [abs(x) for x in _normalize(P)],
    ),
    domain=lambda P: any(x != 0 for x in P),
    bad_input=(("P", "must be a nonzero vector"),),
    examples=(Example({"P": [10, 0, 0]}, [1, 0, 0], "seed: P=(10,0,0), P'=(1,0,0)"),
              Example({"P": [0, -5, 0]}, [0, -1, 0], "seed: Q=(0,-5,0), Q'=(0,-1,0)")),
    notes="Not to be confused with the normal vector (the seed's warning). Nothing is normalised "
          "silently anywhere else: functions that need unit vectors check them.",
))


def _angle(P, Q):
    c = vcross(P, Q)
    return MP.atan2(vnorm(c), MP.mpf(vdot(P, Q).numerator) / vdot(P, Q).denominator)


def _angle_condition(P, Q):
    """sum_i |d alpha / d x_i| |x_i| over the six components: how far rounding each component by u
    (relatively) moves the angle, in units of u. With c = P x Q != 0 the gradients are
    -((c x P) / (|c| |P|^2)) and -((c x Q) / (|c| |Q|^2)) (each of length 1/|P|, 1/|Q|: the unit
    direction in the plane, perpendicular to the vector). Where c = 0 (alpha = 0 or pi) the angle has
    no gradient; the first-order change is |d_perp|, d_i = dQ_i/|Q| - dP_i/|P| in the box
    |d_i| <= u (|P_i|/|P| + |Q_i|/|Q|), largest at a corner. At most 2 (each term is at most 1)."""
    c = vcross(P, Q)
    nP, nQ = vnorm(P), vnorm(Q)
    if any(x != 0 for x in c):
        nc = vnorm(c)
        return sum(sum(abs(to_mp(g * x)) for g, x in zip(vcross(c, V), V)) / (nc * nV * nV)
                   for V, nV in ((P, nP), (Q, nQ)))
    w = [abs(to_mp(p)) / nP + abs(to_mp(q)) / nQ for p, q in zip(P, Q)]
    unit = [to_mp(p) / nP for p in P]
    corners = []
    for s in ((1, 1, 1), (1, 1, -1), (1, -1, 1), (1, -1, -1)):  # -s gives the same |d_perp|
        d = [si * wi for si, wi in zip(s, w)]
        along = sum(x * y for x, y in zip(d, unit))
        corners.append(MP.sqrt(max(sum(x * x for x in d) - along * along, 0)))
    return max(corners)


def _angle_scale(P, Q):
    alpha = _angle(P, Q)
    return alpha + min(1, _angle_condition(P, Q))


register(Formula(
    id="euclid.angle",
    title="Angle between two vectors, in [0, pi]",
    chapter=2,
    section="how can we get the angle between two lines?",
    statement=r"\alpha = \operatorname{atan2}(|\mathbf{P}\times\mathbf{Q}|, \mathbf{P}\cdot\mathbf{Q}) "
              r"= \arccos\frac{\mathbf{P}\cdot\mathbf{Q}}{|\mathbf{P}||\mathbf{Q}|}",
    inputs=(Arg("P", (3,), "vector", NONZERO), Arg("Q", (3,), "vector", NONZERO)),
    output=Output("alpha", (), "angle"),
    oracle=_angle,
    tolerance=Tolerance(
        c=8.0,
        condition=r"componentwise: kappa = 1 + min(1, k) / alpha, k = \sum_i |\partial\alpha/\partial x_i| "
                  r"|x_i| over P's and Q's components (relative rounding of each moves alpha by k u). k is "
                  r"small where alpha is: for P = (1,0,0), Q = (1,t,0) k = 2t, so the bound is relative and a "
                  r"0 for a tiny nonzero angle fails. k <= 2; at most 1 u of absolute error is allowed anywhere",
        why="the vectors are rescaled by powers of two (exactly); then y = |P x Q| is within "
            "(2 sqrt 2 + 2.5) u |P||Q| and x = P . Q within 3u |P||Q|, so atan2(y, x) moves by at most "
            "(|x| 5.4u + |y| 3u) |P||Q| / (|P|^2 |Q|^2) <= 6.2u; atan2's own rounding adds about u alpha "
            "(the 1 in min(1, k)). Finer, the cross product's error is u (|P_i Q_j| + |P_j Q_i|) per "
            "component; projected on c / |c| it is at most 3 u k |P||Q| (the products P_i Q_j it rounds are "
            "those k weighs, and c is perpendicular to P), so near 0 and pi the error is a few u k; the "
            "dot product's 3u relative and atan2's u relative add u alpha each (the alpha). Measured: at "
            "most 1.8 u (alpha + min(1, k)) on 4000 nearly parallel and antiparallel pairs",
        scale=_angle_scale,
    ),
    conventions=(C.RADIANS, C.ANGLE_RANGE),
    domain=lambda P, Q: any(x != 0 for x in P) and any(x != 0 for x in Q),
    bad_input=(("P", "must be a nonzero vector"), ("Q", "must be a nonzero vector")),
    examples=(Example({"P": [10, 0, 0], "Q": [0, -5, 0]}, MP.pi / 2,
                      "seed: P=(10,0,0), Q=(0,-5,0): P'.Q' = 0, the angle is pi/2"),),
    errata=(Erratum(
        key="seed-angle-arccos",
        seed_says="normalise P and Q, then arccos(P' . Q') gives the angle",
        correct="atan2(|P x Q|, P . Q)",
        why="arccos has infinite slope at +-1: a rounding of u in P'.Q' moves the angle by sqrt(2u), "
            "so nearly parallel and antiparallel vectors lose half their digits (an angle of 1e-8 "
            "comes out as 0 or 1.5e-8 in float64), and P'.Q' can round to just above 1, giving NaN.",
        literal="angle_seed_arccos",
    ),),
))


def perpendicular_tol(P, Q, u, tiny):
    """6 (u sum|P_i Q_i| + tiny max|P| max|Q|): the dot product's rounding, and its underflow
    (impl works on P, Q rescaled exactly to max component in [1, 2), where an underflowing
    product loses at most tiny; in the inputs' units that is below tiny max|P| max|Q|)."""
    mp, mq = max(abs(x) for x in P), max(abs(x) for x in Q)
    return 6 * (Fraction(u) * vdot(vabs(P), vabs(Q)) + Fraction(tiny) * mp * mq)


def _perpendicular_oracle_for(dtype):
    u, tiny = unit_roundoff(dtype), 2.0 ** fmt(dtype)[1]

    def oracle(P, Q):
        d = vdot(P, Q)
        if d == 0:
            return True
        if abs(d) > 2 * perpendicular_tol(P, Q, u, tiny):
            return False
        return None  # within rounding of 0: either answer is right

    return oracle


def _perpendicular(P, Q):
    """Exact answer where it is decided; None (either) within twice the tolerance of 0. The
    tolerance depends on the dtype (dtype_oracle); without one, float64's."""
    return _perpendicular_oracle_for("float64")(P, Q)


register(Formula(
    id="euclid.perpendicular",
    title="Are two vectors perpendicular? P . Q = 0, float-aware",
    chapter=2,
    section="why is it so important? (are the lines AB and AC perpendicular?)",
    statement=r"\mathbf{P} \perp \mathbf{Q} \iff \mathbf{P}\cdot\mathbf{Q} = 0",
    inputs=(Arg("P", (3,), "vector"), Arg("Q", (3,), "vector")),
    output=Output("perpendicular", (), "bool"),
    oracle=_perpendicular,
    dtype_oracle=_perpendicular_oracle_for,
    nan_policy="raise",
    differentiable=False,
    bad_input=(("P", "must be finite"),),
    examples=(Example({"P": [0, 1, 1], "Q": [-2, 1, -1]}, True,
                      "seed: A=[1,0,0], B=[1,1,1], C=[-1,1,-1]: AB and AC are perpendicular "
                      "(AC corrected, erratum seed-ac-difference)"),),
    errata=(Erratum(
        key="seed-ac-difference",
        seed_says="AC = C - A = [-1,1,-1] - [1,0,0] = (-1,1,-1)",
        correct="AC = (-2,1,-1); AB . AC = 0(-2) + 1*1 + 1(-1) = 0, so the conclusion stands",
        why="-1 - 1 = -2: the seed subtracted only in the y and z components",
    ),),
    notes="A computed dot product of exactly perpendicular vectors is rarely exactly 0, so the test "
          "is |P . Q| <= 6 (u sum|P_i Q_i| + tiny) (of the vectors rescaled exactly to max component "
          "in [1, 2); tiny the smallest normal, for products that underflow): exactly "
          "perpendicular inputs always give True; |P . Q| beyond twice that always gives False; in "
          "between either answer is right. The zero vector is perpendicular to everything.",
))


def _scalar_projection(A, B):
    return to_mp(vdot(A, B)) / vnorm(B)


register(Formula(
    id="euclid.scalar_projection",
    title="Scalar projection of A onto B: A . B / |B|",
    chapter=2,
    section="vector projection / scalar projection",
    statement=r"\operatorname{comp}_{\mathbf{B}}\mathbf{A} = \mathbf{A}\cdot\mathbf{B}/|\mathbf{B}|",
    inputs=(Arg("A", (3,), "vector"), Arg("B", (3,), "vector", NONZERO)),
    output=Output("length", (), "scalar"),
    oracle=_scalar_projection,
    tolerance=Tolerance(
        c=8.0,
        condition=r"kappa = \sum|A_i B_i| / |A \cdot B|",
        why="B is normalised first (4u per component), then a dot product (3u): 7u of sum|A_i B_i|/|B| "
            "to first order. A component of b = B/|B| that underflows (B's components spanning more "
            "than the exponent range) loses up to eta, which A then multiplies: eta (1 + sum|A_i|). "
            "Forming A . B first would avoid that but overflows where the answer does not",
        scale=lambda A, B: to_mp(vdot(vabs(A), vabs(B))) / vnorm(B),
        eta_scale=lambda A, B: 1 + sum(abs(a) for a in A),
    ),
    domain=lambda A, B: any(x != 0 for x in B),
    bad_input=(("B", "must be a nonzero vector"),),
    notes="The seed names it and leaves the formula blank; this is the standard definition.",
))


def _vector_projection(A, B):
    d = vdot(A, B) / vdot(B, B)
    return vscale(d, B)


register(Formula(
    id="euclid.vector_projection",
    title="Vector projection of A onto B: (A . B) B / |B|^2",
    chapter=2,
    section="vector projection",
    statement=r"\operatorname{proj}_{\mathbf{B}}\mathbf{A} = (\mathbf{A}\cdot\mathbf{B})\,\mathbf{B}/|\mathbf{B}|^2",
    inputs=(Arg("A", (3,), "vector"), Arg("B", (3,), "vector", NONZERO)),
    output=Output("projection", (3,), "vector"),
    oracle=_vector_projection,
    tolerance=Tolerance(
        c=13.0,
        condition=r"kappa_i = (\sum_j|A_j B_j|) |B_i| / (|B|^2 |proj_i|)",
        why="b = B/|B| (4u per component), A . b (7u of sum|A_j B_j|/|B|), times b_i (4u + u): 12u "
            "of sum|A_j B_j| |B_i| / |B|^2 to first order. Underflow in b (eta each) is multiplied "
            "by A: eta (1 + sum|A_j|), as for the scalar projection",
        eta_scale=lambda A, B: 1 + sum(abs(a) for a in A),
        scale=lambda A, B: [vdot(vabs(A), vabs(B)) * abs(b) / vdot(B, B) for b in B],
    ),
    domain=lambda A, B: any(x != 0 for x in B),
    bad_input=(("B", "must be a nonzero vector"),),
))


def _cross(P, Q):
    return vcross(P, Q)


def _cross_scale(P, Q):
    return [abs(P[1] * Q[2]) + abs(P[2] * Q[1]), abs(P[0] * Q[2]) + abs(P[2] * Q[0]),
            abs(P[0] * Q[1]) + abs(P[1] * Q[0])]


register(Formula(
    id="euclid.cross",
    title="Vector (cross) product P x Q",
    chapter=2,
    section="the vector product (cross product)",
    statement=r"\mathbf{P}\times\mathbf{Q} = (P_yQ_z - P_zQ_y,\ -(P_xQ_z - P_zQ_x),\ P_xQ_y - P_yQ_x) = "
              r"\begin{vmatrix} \mathbf{i} & \mathbf{j} & \mathbf{k} \\ "
              r"P_x & P_y & P_z \\ Q_x & Q_y & Q_z \end{vmatrix}",
    inputs=(Arg("P", (3,), "vector"), Arg("Q", (3,), "vector")),
    output=Output("R", (3,), "vector"),
    oracle=_cross,
    tolerance=Tolerance(
        c=2.0,
        condition=r"kappa_i = (|P_jQ_k| + |P_kQ_j|) / |R_i| (infinite for parallel vectors)",
        why="two products and a difference: |error| <= u|a| + u|b| + u|a - b| <= 2u (|a| + |b|)",
        scale=_cross_scale,
    ),
    examples=(Example({"P": [2, -3, 1], "Q": [-2, 1, 1]}, [-4, -4, -4],
                      "seed: (2,-3,1) x (-2,1,1), corrected (erratum seed-cross-example)"),),
    errata=(Erratum(
        key="seed-cross-example",
        seed_says="x1 x x2 for x1 = (2,-3,1), x2 = (-2,1,1): [(2)(1) - (-2)(-3)] k = ... = -4i - 4j + 8k",
        correct="-4i - 4j - 4k: (2)(1) - (-2)(-3) = 2 - 6 = -4",
        why="the seed's own bracket evaluates to -4; (-4,-4,8) is not even perpendicular to x1: "
            "(-4,-4,8) . (2,-3,1) = 12",
    ), Erratum(
        key="seed-cross-basis",
        seed_says="P, Q, R = P x Q form a basis of the coordinate system",
        correct="they form a (right-handed) basis only when P and Q are not parallel; it is orthogonal "
                "only when moreover P is perpendicular to Q",
        why="for parallel P, Q (or a zero vector) R = 0 and det[P, Q, R] = |P x Q|^2 = 0",
    ),),
    notes="The oracle expands the seed's determinant along the row (i, j, k); impl evaluates the "
          "component form. Anticommutative: Q x P = -(P x Q) exactly, rounding included.",
))
