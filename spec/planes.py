"""Chapter 3 of the seed: lines and planes. The parametric plane R(u, v) = A + uP + vQ, the
normal form (X - A) . n = 0 and the membership test built on it, the explicit line y = mx + b
(and why graphics avoids it), convex polygons, the seed's "fast mirroring" and the reflection in
a plane, and the distances of a point from a plane and from a line.

Functions that take a unit normal n (or a unit direction w) check it: |(|n| - 1)| <= UNIT_TOL u
(conventions.UNIT_NORMAL), and never normalise it silently. Their oracles use the n given, as it
is: a float n is rarely exactly unit, and the spec's answer is the formula evaluated exactly on
the inputs the target was given."""
from __future__ import annotations

import itertools
from fractions import Fraction

from . import conventions as C
from .exact import fmt, to_fraction, to_mp, unit_roundoff, vabs, vcross, vcross_products, vdot, vnorm, vsub
from .formula import Arg, Erratum, Formula, Output, Tolerance, register

SEC_PLANE_PARAM = "Parametric equation of a plane: 1) two vectors P, Q inside the plane and a point A"
SEC_PLANE_NORMAL = "Parametric equation of a plane: 2) the normal vector n and a point A"
SEC_EXPLICIT = "Why the explicit form is not good for computer graphics? (y = mx + b)"
SEC_CONVEX = "Convex vs Concave"
SEC_MIRROR = "Fast mirroring"
SEC_PLANE_DIST = "Distance of a point from a plane"
SEC_LINE_DIST = "Distance of a point from a line"

UNIT_RULE = (f"must be a unit vector: |(|{{name}}| - 1)| <= {C.UNIT_TOL} u "
             "(it is checked, never normalised silently)")


def unit_rule(name: str) -> str:
    return UNIT_RULE.format(name=name)


def unit_domain(name: str):
    """dtype -> domain: the input ``name`` is unit to that dtype's accuracy."""
    def for_dtype(dtype):
        u = unit_roundoff(dtype)
        return lambda **ex: is_unit(ex[name], u)

    return for_dtype


# --- the unit check ------------------------------------------------------------------------

def unit_check_tolerance() -> int:
    """How far (in units of u) a computed n . n may be from 1 for n to pass as unit.

    An n with |(|n| - 1)| <= UNIT_TOL u has |n.n - 1| <= 2 UNIT_TOL u + UNIT_TOL^2 u^2; the
    computed n.n (three squares, two sums) is within gamma_3 ~ 3u of n.n, and n.n - 1 is then
    exact (Sterbenz). So |fl(n.n) - 1| <= (2 UNIT_TOL + 3) u + O(u^2) < (2 UNIT_TOL + 4) u for
    every n the convention admits: none of them is rejected. Conversely anything accepted has
    |(|n| - 1)| below about (UNIT_TOL + 3.5) u."""
    return 2 * C.UNIT_TOL + 4


# The unit rule depends on u: a float64 n must be unit to float64 accuracy (dtype_domain).
def is_unit(n, u) -> bool:
    """|(|n| - 1)| <= UNIT_TOL u, decided exactly: (1 - t)^2 <= n.n <= (1 + t)^2."""
    t = C.UNIT_TOL * Fraction(u)
    s = vdot(n, n)
    return (1 - t) ** 2 <= s <= (1 + t) ** 2


# --- 1) the parametric plane ---------------------------------------------------------------

def _parametric(A, P, Q, u, v):
    return [a + u * p + v * q for a, p, q in zip(A, P, Q)]


def _parametric_scale(A, P, Q, u, v):
    return [abs(a) + abs(u * p) + abs(v * q) for a, p, q in zip(A, P, Q)]


register(Formula(
    id="plane.parametric",
    title="Parametric plane R(u, v) = A + uP + vQ, -inf < u, v < inf",
    chapter=3,
    section=SEC_PLANE_PARAM,
    statement=r"R(u,v) = [x(u,v), y(u,v), z(u,v)] = A + u\mathbf{P} + v\mathbf{Q}, \quad -\infty < u, v < \infty",
    inputs=(Arg("A", (3,), "point"), Arg("P", (3,), "vector"), Arg("Q", (3,), "vector"),
            Arg("u", (), "parameter"), Arg("v", (), "parameter")),
    output=Output("R", (3,), "point"),
    oracle=_parametric,
    tolerance=Tolerance(
        c=3.0,
        condition=r"kappa_i = (|A_i| + |u P_i| + |v Q_i|) / |R_i| (large where the terms cancel)",
        why="four roundings, (A + fl(uP)) + fl(vQ): the term uP meets three (product and two sums), "
            "vQ and A two each, so |error_i| <= 3u (|A_i| + |uP_i| + |vQ_i|) to first order; the "
            "two products may underflow, 2 eta. Perturbing the inputs by u moves R_i by the same "
            "sum, so the scale is also the condition number's",
        scale=_parametric_scale,
    ),
    conventions=(C.AFFINE_TYPES,),
    notes="P and Q span the plane only when they are not parallel (P x Q != 0); the formula itself "
          "is defined for any P, Q (for parallel ones it draws a line, or the point A). R(0, 0) = A, "
          "R(1, 0) = A + P and R(0, 1) = A + Q, each correctly rounded. Its normal is "
          "n = P x Q / |P x Q|: every R(u, v) satisfies (R - A) . n = 0 (plane.residual).",
))


# --- 2) the normal form, and membership ----------------------------------------------------

def _residual(X, A, n):
    return vdot(vsub(X, A), n)


def _offset_scale(X, A, n):
    return sum((abs(c) * (abs(x) + abs(a) + abs(x - a)) for x, a, c in zip(X, A, n)), Fraction(0))


def _offset_tolerance(first, second):
    return Tolerance(
        c=4.0,
        condition=rf"kappa = \sum_i |n_i| (|{first}_i| + |{second}_i| + |{first}_i - {second}_i|) / |result|: "
                  rf"perturbing {first}, {second} and n componentwise by u moves the result by u times "
                  r"that sum (infinite on the plane, where the result is 0)",
        why=f"d = {first} - {second} rounds each component (u |d_i|), then a dot product with n "
            "(gamma_3 sum |d_i n_i|): |error| <= 4u sum |n_i d_i|, within 4u of the scale; the "
            f"plane's offset form n.{first} - n.{second} (n.{first} + D with D = -n.{second}) is within "
            "3u of it too. Three products may underflow: 3 eta",
        scale=(lambda X, A, n: _offset_scale(X, A, n)) if first == "X" else (lambda Q, B, n: _offset_scale(Q, B, n)),
    )


register(Formula(
    id="plane.residual",
    title="Residual of the plane's normal form, (X - A) . n (0 iff X lies in the plane)",
    chapter=3,
    section=SEC_PLANE_NORMAL,
    statement=r"r(X) = (\mathbf{X} - \mathbf{A}) \cdot \mathbf{n}; \quad X \in \text{plane} \iff r(X) = 0",
    inputs=(Arg("X", (3,), "point"), Arg("A", (3,), "point", "a point of the plane"),
            Arg("n", (3,), "unit_vector", f"unit: |(|n| - 1)| <= {C.UNIT_TOL} u")),
    output=Output("r", (), "scalar"),
    oracle=_residual,
    tolerance=_offset_tolerance("X", "A"),
    conventions=(C.AFFINE_TYPES, C.UNIT_NORMAL),
    dtype_domain=unit_domain("n"),
    bad_input=(("n", unit_rule("n")),),
    notes="The seed's why: X - A is a vector of the plane (A is in it) iff it is orthogonal to n. "
          "With a unit n the residual is the signed distance of X from the plane "
          "(plane.point_distance). Where X - A overflows in a component that n does not weigh "
          "(n_i = 0), impl computes that term from halves, so the answer stays finite.",
))


def contains_tolerance() -> int:
    """The membership test's tolerance, in units of u * sum|s_i n_i| (+ the smallest normal),
    s = (X - A) 2^-E scaled exactly to max component in [1, 2).

    The computed s has relative error u per component (the difference; the scaling is exact);
    the three products u, the two sums 2u: |error| <= 4u sum|s_i n_i| + 3 underflows of at most
    half an ulp of the smallest normal (a whole one where subnormals flush). 6 covers it, and the
    oracle's 'either' zone (twice the tolerance, its underflow term tiny * max|d_i|, within a
    factor 2 of impl's tiny * 2^E) still leaves impl's answer decided wherever the oracle's is."""
    return 6


def _contains_oracle_for(dtype):
    u = Fraction(unit_roundoff(dtype))
    tiny = Fraction(2) ** fmt(dtype)[1]  # smallest normal: the underflow term, flushing or not
    k = contains_tolerance()

    def oracle(X, A, n):
        d = vsub(X, A)
        r = vdot(d, n)
        if r == 0:
            return True
        m = max(abs(x) for x in d)
        tol = k * (u * vdot(vabs(d), vabs(n)) + tiny * m)
        if abs(r) > 2 * tol:
            return False
        return None  # within rounding of the plane: either answer is right

    return oracle


register(Formula(
    id="plane.contains",
    title="Is X in the plane (A, n)? (X - A) . n = 0, float-aware",
    chapter=3,
    section=SEC_PLANE_NORMAL,
    statement=r"X \in \text{plane}(A, \mathbf{n}) \iff (\mathbf{X} - \mathbf{A}) \cdot \mathbf{n} = 0",
    inputs=(Arg("X", (3,), "point"), Arg("A", (3,), "point", "a point of the plane"),
            Arg("n", (3,), "unit_vector", f"unit: |(|n| - 1)| <= {C.UNIT_TOL} u")),
    output=Output("contains", (), "bool"),
    oracle=_contains_oracle_for("float64"),
    dtype_oracle=_contains_oracle_for,
    conventions=(C.AFFINE_TYPES, C.UNIT_NORMAL),
    dtype_domain=unit_domain("n"),
    nan_policy="raise",
    differentiable=False,
    bad_input=(("n", unit_rule("n")), ("X", "must be finite (membership is a yes/no question)")),
    notes="The computed residual of a point exactly on the plane is rarely exactly 0, so the test is "
          "|(X - A) . n| <= 6 (u sum|d_i n_i| + m tiny), d = X - A, m = max|d_i|, tiny the smallest "
          "normal (impl evaluates it on d scaled exactly by a power of two to max component in [1, 2), "
          "so that tiny and huge offsets neither underflow nor overflow). "
          "Exactly on the plane (X = A included) is always "
          "True; beyond twice the tolerance always False; in between either answer is right. "
          "Non-finite input raises: a yes/no answer has no NaN to give.",
))


# --- the explicit line y = mx + b ------------------------------------------------------------

def _explicit(P1, P2):
    (x1, y1), (x2, y2) = P1, P2
    dx = x2 - x1
    return [(y2 - y1) / dx, (x2 * y1 - x1 * y2) / dx]


def _explicit_scale(P1, P2):
    (x1, y1), (x2, y2) = P1, P2
    dx = abs(x2 - x1)
    m = abs((y2 - y1) / (x2 - x1))
    return [(abs(y1) + abs(y2) + m * (abs(x1) + abs(x2))) / dx,
            (abs(x2 * y1) + abs(x1 * y2) + 2 * m * abs(x1 * x2)) / dx]


register(Formula(
    id="line.explicit",
    title="Explicit (slope-intercept) form y = mx + b of the 2D line through two points",
    chapter=3,
    section=SEC_EXPLICIT,
    statement=r"y = mx + b, \quad m = \frac{y_2 - y_1}{x_2 - x_1}, \quad b = \frac{x_2 y_1 - x_1 y_2}{x_2 - x_1}, "
              r"\quad x_1 \ne x_2",
    inputs=(Arg("P1", (2,), "point", "(x1, y1)"), Arg("P2", (2,), "point", "(x2, y2) with x2 != x1")),
    output=Output("mb", (2,), "scalar"),
    oracle=_explicit,
    tolerance=Tolerance(
        c=5.0,
        condition=r"kappa_m |m| = (|y_1| + |y_2| + |m|(|x_1| + |x_2|)) / |x_2 - x_1|, "
                  r"kappa_b |b| = (|x_2 y_1| + |x_1 y_2| + 2|m||x_1 x_2|) / |x_2 - x_1|: both grow like "
                  r"1/|x_2 - x_1| (and |m| itself does), without bound as the line turns vertical",
        why="the scale is the condition number's (sum of |partial derivative * input|). impl: "
            "m = fl(dy)/fl(dx), 3u|m|. b = y_k - m x_k at the point with the smaller |x|, where "
            "|m x_k| <= kappa_b|b| (|dx| <= 2|x_other|): 4u|m x_k| + u|b|, so 5u. m x_k is formed as "
            "m * x_k or (x_k / dx) * dy, whichever multiplies the possibly underflowing quotient by "
            "the smaller factor (< 8 tiny), so underflow costs about eta, not eta/|dx|. Differences "
            "that overflow are taken from halves",
        scale=_explicit_scale,
    ),
    domain=lambda P1, P2: P1[0] != P2[0],
    bad_input=(("P2", "must not have the same x as P1: the line through them is vertical (x = c), which "
                      "y = mx + b cannot represent"),),
    notes="The seed's three reasons why graphics does not use y = mx + b: it cannot represent "
          "vertical lines (x1 = x2 raises here, naming P2), it cannot represent line segments (only "
          "infinite lines), and it cannot represent lines in 3D. Near-vertical lines are "
          "representable but ill-conditioned: m and b grow like 1/|x2 - x1| and so do their "
          "condition numbers. Use the parametric line (line.parametric) instead. The spec "
          "evaluates b = (x2 y1 - x1 y2)/(x2 - x1), symmetric in the two points; impl computes "
          "b = y_k - m x_k from the point nearer the y axis.",
))


# --- convex polygons -------------------------------------------------------------------------

def convex_tolerance() -> int:
    """The orientation test's tolerance, in units of u (|a_x b_y| + |a_y b_x|) (+ the smallest
    normal) of successive edges a, b, each scaled exactly (by a power of two) to max component in
    [1, 2).

    Each scaled component carries u (the difference); the two products u each, their difference
    u: |error| <= 4u (|a_x b_y| + |a_y b_x|) + two underflows. 8 covers it with room for the
    abs-sum being computed too, and for the oracle's underflow term tiny |a|_inf |b|_inf being up
    to 4 times impl's tiny 2^(E_a + E_b)."""
    return 8


def _edges(V):
    n = len(V)
    return [vsub(V[(i + 1) % n], V[i]) for i in range(n)]


def _convex_decision(signs, rev, xpos):
    """The convexity rule on turn signs (+1, -1, 0), reversal flags (a 0 turn that goes back) and
    the edges' "x > 0" flags: one sign throughout, some turn, no reversal, and the direction leaves
    the half-plane x > 0 exactly once (turning number +-1)."""
    if any(s > 0 for s in signs) and any(s < 0 for s in signs):
        return False
    if all(s == 0 for s in signs):
        return False
    if any(r and s == 0 for s, r in zip(signs, rev)):
        return False
    n = len(xpos)
    leaves = sum(1 for i in range(n) if xpos[i] and not xpos[(i + 1) % n])
    return leaves == 1


def _convex_oracle_for(dtype):
    u = Fraction(unit_roundoff(dtype))
    tiny = Fraction(2) ** fmt(dtype)[1]
    k = convex_tolerance()

    def oracle(V):
        E = _edges(V)
        n = len(E)
        z, rev, options = [], [], []
        for i in range(n):
            a, b = E[i], E[(i + 1) % n]
            zi = a[0] * b[1] - a[1] * b[0]
            di = a[0] * b[0] + a[1] * b[1]
            sa, sb = max(abs(a[0]), abs(a[1])), max(abs(b[0]), abs(b[1]))
            tol = k * (u * (abs(a[0] * b[1]) + abs(a[1] * b[0])) + tiny * sa * sb)
            sign = (zi > 0) - (zi < 0)
            if zi == 0:
                options.append((0,))
            elif abs(zi) > 2 * tol:
                options.append((sign,))
            else:
                options.append((0, sign))  # within rounding of collinear: read either way
            z.append(zi)
            rev.append(di < 0)
        xpos = [e[0] > 0 for e in E]
        answers = {_convex_decision(s, rev, xpos) for s in itertools.product(*options)}
        return answers.pop() if len(answers) == 1 else None

    return oracle


def _convex_domain(V):
    return len(V) >= 3 and all(any(c != 0 for c in e) for e in _edges(V))


register(Formula(
    id="polygon.convex",
    title="Is a 2D polygon convex? One turn orientation throughout and turning number +-1",
    chapter=3,
    section=SEC_CONVEX,
    statement=r"e_i = V_{i+1} - V_i,\ z_i = e_i \times e_{i+1}: \text{convex} \iff "
              r"(\forall i\ z_i \ge 0 \ \lor\ \forall i\ z_i \le 0),\ \exists i\ z_i \ne 0,\ "
              r"\text{no reversal},\ \tfrac{1}{2\pi}\sum_i \angle(e_i, e_{i+1}) = \pm 1",
    inputs=(Arg("V", ("n", 2), "point", "n >= 3 vertices in order, consecutive ones distinct"),),
    output=Output("convex", (), "bool"),
    oracle=_convex_oracle_for("float64"),
    dtype_oracle=_convex_oracle_for,
    domain=_convex_domain,
    nan_policy="raise",
    differentiable=False,
    bad_input=(("V", "consecutive vertices must be distinct (a zero-length edge has no direction)"),
               ("V", "must have at least 3 vertices"),
               ("V", "must be finite (convexity is a yes/no question)")),
    notes="The seed's definition: a set is convex when the segment between any two of its points "
          "lies in it. For a closed polygon that is: all turns one way (collinear vertices, z = 0 "
          "going on straight, are allowed; a reversal, z = 0 going back, is not) and the edge "
          "directions wind around exactly once. Turns alone are not enough: a pentagram turns "
          "the same way at every vertex and winds twice. The winding is counted exactly, without "
          "angles: with monotone turns the direction leaves the half-plane x > 0 once per "
          "revolution. Float-aware: a turn within rounding of collinear "
          "(|z| <= 8 (u (|a_x b_y| + |a_y b_x|) + tiny |a|_inf |b|_inf)) reads as collinear; "
          "exactly collinear vertices always do, and where the answer depends on how such turns "
          "are read the oracle accepts either. Either orientation (clockwise or not) is convex.",
))


# --- mirroring: the seed's formula, and the reflection in a plane ----------------------------

def _mirror(v, n):
    s = vdot(n, v)
    return [2 * s * c - x for x, c in zip(v, n)]


def _reflect(v, n):
    s = vdot(n, v)
    return [x - 2 * s * c for x, c in zip(v, n)]


def _mirror_scale(v, n):
    t = vdot(vabs(n), vabs(v))
    return [2 * abs(c) * t + abs(x) for x, c in zip(v, n)]


def _mirror_tolerance():
    return Tolerance(
        c=5.0,
        condition=r"kappa_i = (2|n_i| \sum_j |n_j v_j| + |v_i|) / |result_i|: the two terms "
                  r"2(n.v)n_i and v_i, n.v at its rounding scale (large where they cancel)",
        why="s = n.v within 3u sum|n_j v_j| (gamma_3); s * 2n_i adds u (2n_i is exact), so the term "
            "is within 4u of 2|n_i| sum|n_j v_j|; the difference with v_i adds u of both terms: "
            "5u of the scale. Four products may underflow (about 3.5 eta after the factor 2|n_i|)",
        scale=_mirror_scale,
    )


register(Formula(
    id="plane.mirror_about_normal",
    title="The seed's fast mirroring v_par - v_perp = 2(n . v) n - v: the mirror image about the normal line",
    chapter=3,
    section=SEC_MIRROR,
    statement=r"\mathbf{v}_\parallel = \mathbf{n}(\mathbf{n}\cdot\mathbf{v}),\ "
              r"\mathbf{v}_\perp = \mathbf{v} - \mathbf{v}_\parallel,\ "
              r"\mathbf{v}_{mirror} = \mathbf{v}_\parallel - \mathbf{v}_\perp = "
              r"2(\mathbf{n}\cdot\mathbf{v})\mathbf{n} - \mathbf{v}",
    inputs=(Arg("v", (3,), "vector"), Arg("n", (3,), "unit_vector", f"unit: |(|n| - 1)| <= {C.UNIT_TOL} u")),
    output=Output("mirror", (3,), "vector"),
    oracle=_mirror,
    tolerance=_mirror_tolerance(),
    conventions=(C.UNIT_NORMAL,),
    dtype_domain=unit_domain("n"),
    bad_input=(("n", unit_rule("n")),),
    errata=(Erratum(
        key="seed-mirror-is-half-turn",
        seed_says="Plane is defined by a point B and normalized normal vector n. We want to mirror "
                  "vector v wrt n: v_parallel = n(n.v), v_perpendicular = v - v_parallel, then the "
                  "mirror reflection is v_mirror = v_parallel - v_perpendicular",
        correct="v_parallel - v_perpendicular = 2(n.v)n - v is the mirror image about the normal LINE "
                "(a half-turn, rotation by pi about n; det +1), as in Phong's R = 2(N.L)N - L. The "
                "mirror image in the plane (B, n) is its negative, v_perpendicular - v_parallel = "
                "v - 2(n.v)n (det -1): plane.reflect",
        why="the section is framed as mirroring by a plane, but the formula keeps the component along "
            "n and flips the ones in the plane; a reflection in the plane does the opposite. Used as "
            "the plane's reflection it turns in-plane vectors around and leaves n fixed.",
        literal="reflect_seed_literal",
    ),),
    notes="Takes a vector: for a point X mirror X - B and add B back. With a unit n it is an "
          "involution, preserves length, fixes n and negates vectors of the plane.",
))


register(Formula(
    id="plane.reflect",
    title="Reflection of a vector in the plane with unit normal n: v - 2(n . v) n = v_perp - v_par",
    chapter=3,
    section=SEC_MIRROR,
    statement=r"\mathbf{v}' = \mathbf{v} - 2(\mathbf{n}\cdot\mathbf{v})\mathbf{n} = "
              r"\mathbf{v}_\perp - \mathbf{v}_\parallel",
    inputs=(Arg("v", (3,), "vector"), Arg("n", (3,), "unit_vector", f"unit: |(|n| - 1)| <= {C.UNIT_TOL} u")),
    output=Output("reflection", (3,), "vector"),
    oracle=_reflect,
    tolerance=_mirror_tolerance(),
    conventions=(C.UNIT_NORMAL,),
    dtype_domain=unit_domain("n"),
    bad_input=(("n", unit_rule("n")),),
    notes="The linear map I - 2nn^T (a Householder reflection, det -1): an involution that preserves "
          "length, fixes the vectors of the plane and negates n. It is the negative of the seed's "
          "fast mirroring (erratum seed-mirror-is-half-turn on plane.mirror_about_normal); impl "
          "computes exactly the negated expression, so the two agree to the bit up to sign.",
))


# --- distances -------------------------------------------------------------------------------

def _point_distance(Q, B, n):
    return vdot(n, vsub(Q, B))


register(Formula(
    id="plane.point_distance",
    title="Signed distance of a point Q from the plane (B, unit n): n . (Q - B)",
    chapter=3,
    section=SEC_PLANE_DIST,
    statement=r"\operatorname{dist} = \mathbf{n}\cdot(Q - B) = |\mathbf{v}|\cos\alpha, \quad \mathbf{v} = Q - B",
    inputs=(Arg("Q", (3,), "point"), Arg("B", (3,), "point", "a point of the plane"),
            Arg("n", (3,), "unit_vector", f"unit: |(|n| - 1)| <= {C.UNIT_TOL} u")),
    output=Output("dist", (), "scalar"),
    oracle=_point_distance,
    tolerance=_offset_tolerance("Q", "B"),
    conventions=(C.AFFINE_TYPES, C.UNIT_NORMAL),
    dtype_domain=unit_domain("n"),
    bad_input=(("n", unit_rule("n")),),
    errata=(Erratum(
        key="seed-plane-distance-size",
        seed_says="3) Size of this vector is the distance: dist = n . (Q - B)",
        correct="n . (Q - B) is the SIGNED distance: positive on the side n points to, negative on "
                "the other; the size (the unsigned distance) is |n . (Q - B)|",
        why="the projection |v| cos(alpha) is negative for alpha > pi/2; the seed's words say 'size', "
            "its formula keeps the sign. The spec follows the formula (the sign tells the side, "
            "which culling and clipping need)",
        literal="point_distance_unsigned",
    ),),
    notes="The same number as the normal form's residual (plane.residual with X = Q, A = B).",
))


def _line_distance(Q, B, w):
    return to_fraction(vnorm(vcross(w, vsub(Q, B))))  # |w x v| to 200 bits, held exactly


def _line_distance_scale(Q, B, w):
    # v = Q - B is one correctly rounded subtraction per component at exact inputs (u |v_i|, however Q
    # and B cancel): |Q| + |B| was the sensitivity to inputs already off by u, which the laws and the
    # vectors do not assume (the tolerance lint found it admitting 0 for a distance of 2). The rounding
    # of v and of w x v's products is componentwise: T_k = |w_i v_j| + |w_j v_i|, exact where w is on
    # an axis. Scale |T|_2 + dist
    v = vsub(Q, B)
    T = [x + y for x, y in vcross_products(w, v)]
    return to_fraction(vnorm(T) + to_mp(_line_distance(Q, B, w)))


register(Formula(
    id="line.point_distance",
    title="Distance of a point Q from the line (B, unit direction w): |v_perp| = |w x v|, v = Q - B",
    chapter=3,
    section=SEC_LINE_DIST,
    statement=r"\mathbf{v} = Q - B,\ \mathbf{v}_\parallel = \mathbf{w}(\mathbf{w}\cdot\mathbf{v}),\ "
              r"\mathbf{v}_\perp = \mathbf{v} - \mathbf{v}_\parallel,\ "
              r"\operatorname{dist} = |\mathbf{v}_\perp| = |\mathbf{w} \times \mathbf{v}|",
    inputs=(Arg("Q", (3,), "point"), Arg("B", (3,), "point", "a point of the line"),
            Arg("w", (3,), "unit_vector", f"unit direction: |(|w| - 1)| <= {C.UNIT_TOL} u")),
    output=Output("dist", (), "scalar"),
    oracle=_line_distance,
    tolerance=Tolerance(
        c=10.0,
        condition=r"kappa = (|T| + dist) / dist, T_k = |w_i v_j| + |w_j v_i| (the products in w x v): v = Q - B "
                  r"from exact inputs is within u|v_i| (one correctly rounded subtraction, however Q and B "
                  r"cancel), and rounding v or w by u moves w x v by u T componentwise (infinite on the "
                  r"line, where the distance is 0)",
        why="v = Q - B rounds by u|v_i|, which moves component k of w x v by u T_k; its two products "
            "round by u T_k and their difference by u of it: |fl(w x v) - w x v| <= 3u |T|_2; the scaled "
            "norm adds 5u of the distance: 8u (|T| + dist), c = 10. Six "
            "products may underflow (sqrt(3) eta in the norm). Pythagoras "
            "sqrt(|v|^2 - (w.v)^2) cancels and is off by ~u|v|^2/dist",
        scale=_line_distance_scale,
    ),
    conventions=(C.AFFINE_TYPES, C.UNIT_NORMAL),
    dtype_domain=unit_domain("w"),
    bad_input=(("w", unit_rule("w") + "; the zero vector is no direction"),),
    notes="For an exactly unit w, |v_perp| = |w x v| = sqrt(|v|^2 - (w.v)^2); the spec's exact value "
          "is |w x v| for the w given (for a w off unit by e = |w|^2 - 1 the seed's |v - (w.v)w| "
          "differs by at most |e|(dist/2 + |v|)). Computing v_perp as v - (w.v)w is accurate to "
          "about u|v| too; the Pythagorean form is not.",
))
