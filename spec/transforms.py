"""Chapter 4 of the seed: transformations of a single point. Homogeneous coordinates, the 4x4
transforms (translation, scale, the symmetries, the shears, the rotations about x, y and z and in
2D), rotation about a fixed point, composition, inverses (general and closed-form), instancing,
and keyframing (interpolating translations, and why entries of rotation matrices must not be).

Matrices are column-vector matrices, p' = M p (the seed's P'^T = M P^T), stored row by row: the
oracle's M[i][j] is row i, column j. Homogeneous points have W != 0, vectors W = 0.

Every float input of this chapter must be finite: +-inf raises (FINITE_RULE), NaN propagates."""
from __future__ import annotations

from fractions import Fraction

from . import conventions as C
from .exact import MP, inverse, sum_of_products, to_fraction, to_mp, unit_roundoff
from .formula import Arg, Erratum, Example, Formula, Output, Tolerance, register, require_finite

SEC_HOMOG = "Transformations of a single point: homogeneous coordinates"
SEC_MATRIX = "Transformations: P'^T = M P^T"
SEC_TRANSLATION = "Translation"
SEC_SCALE = "Scale"
SEC_SYMMETRY = "Symmetry: axis symmetry, plane symmetry, symmetry according to the origin; Reflection"
SEC_SHEAR = "Shear in direction"
SEC_SHEAR_COT = "Shear Matrix: x' = x + y cot(theta)"
SEC_ROTATION = "Orientation: around axis X, Y, Z of angle alpha; Rotation about x and y axes"
SEC_ROTATION_2D = "Rotation (2D)"
SEC_FIXED_POINT = "Rotation About a Fixed Point other than the Origin; the line Q = [10, 20, t]"
SEC_COMPOSE = "Compounding Transformations: P' = M1 M2 M3 M4 M5 M6 P"
SEC_PROPERTIES = "Properties of transform: easy to invert (inverse matrix), easy to compose"
SEC_INSTANCE = "Instancing: 1. Scale 2. Orient 3. Locate"
SEC_KEYFRAME = "3D Transformations in Keyframing: Interpolating Translations is Straightforward"
SEC_LERP_ROT = "Interpolating Rotations: interpolate the entries of that matrix?"

Z, ONE = Fraction(0), Fraction(1)
FINITE_RULE = C.FINITE_RULE


# --- exact matrix algebra (rows of Fractions or mpf) ----------------------------------------

def identity(n=4):
    return [[ONE if i == j else Z for j in range(n)] for i in range(n)]


def matmul(A, B):
    if any(len(row) < len(B) for row in A):  # a row too short for B: no silent truncation by zip
        raise IndexError(f"matmul: a row of {min(len(row) for row in A)} entries against {len(B)} rows")
    conv: dict = {}  # each Fraction entry converted to mpf once for the whole product
    cols = [[B[k][j] for k in range(len(B))] for j in range(len(B[0]))]
    return [[sum_of_products(row, col, conv) for col in cols] for row in A]


def matvec(M, p):
    conv: dict = {}
    return [sum_of_products(row, p, conv) for row in M]


def absmat(A):
    return [[abs(x) for x in row] for row in A]


def transpose(A):
    return [list(col) for col in zip(*A)]


def embed(A3, t=(Z, Z, Z)):
    """[[A3, t], [0, 0, 0, 1]]."""
    return [list(A3[0]) + [t[0]], list(A3[1]) + [t[1]], list(A3[2]) + [t[2]], [Z, Z, Z, ONE]]


def inf_norm(A):
    return max(sum((abs(x) for x in row), Z) for row in A)


def is_affine(M) -> bool:
    return list(M[3]) == [0, 0, 0, 1]


# --- homogeneous coordinates ------------------------------------------------------------------

W_POINT_RULE = "W must not be 0: [X, Y, Z, 0] is a vector (a direction), not a point"


def _to_cartesian(P):
    return [P[0] / P[3], P[1] / P[3], P[2] / P[3]]


register(Formula(
    id="homog.to_cartesian",
    title="Cartesian coordinates of a homogeneous point: [X, Y, Z, W] -> (X/W, Y/W, Z/W), W != 0",
    chapter=4,
    section=SEC_HOMOG,
    statement=r"\mathbf{P} = [X, Y, Z, W] \mapsto (x, y, z) = (X/W,\ Y/W,\ Z/W), \quad W \ne 0",
    inputs=(Arg("P", (4,), "homogeneous", "W = P[3] != 0"),),
    output=Output("p", (3,), "point"),
    oracle=_to_cartesian,
    tolerance=Tolerance(
        c=2.0,
        condition="kappa = 1 (a quotient: relative perturbations of X and W of size u move it by 2u)",
        why="a correctly rounded division is within u |x| (eta / 2 where it underflows); c = 2 admits "
            "the multiplication by a rounded reciprocal, X * fl(1/W), that vectorising compilers emit "
            "(XLA on CPU does: jax's [31, 3] / 3 in float32 is 0.67 ulps off), two roundings",
        scale=lambda P: [abs(x) for x in _to_cartesian(P)],
    ),
    domain=lambda P: P[3] != 0,
    bad_input=(("P", W_POINT_RULE),),
    examples=(Example({"P": [2, 4, 12, 2]}, [1, 2, 6], "seed: [2, 4, 12, 2] has Cartesian coordinates [1, 2, 6]"),),
    notes="This is also the perspective division of the display pipeline. Scale invariance: "
          "[wX, wY, wZ, wW] is the same point for every w != 0 (bit for bit when w is a power of two "
          "and nothing over- or underflows).",
))


def _from_cartesian(p, w):
    return [p[0] * w, p[1] * w, p[2] * w, w]


register(Formula(
    id="homog.from_cartesian",
    title="Homogeneous coordinates of a point: (x, y, z) -> [x w, y w, z w, w], w != 0",
    chapter=4,
    section=SEC_HOMOG,
    statement=r"(x, y, z) \mapsto [x w,\ y w,\ z w,\ w], \quad w \ne 0 \quad (\text{usually } w = 1)",
    inputs=(Arg("p", (3,), "point"), Arg("w", (), "scalar", "w != 0")),
    output=Output("P", (4,), "homogeneous"),
    oracle=_from_cartesian,
    tolerance=Tolerance(
        c=1.0,
        condition="kappa = 1",
        why="one correctly rounded product per component (W is copied): u |x w|, eta / 2 on underflow",
        scale=lambda p, w: [abs(x) for x in _from_cartesian(p, w)],
    ),
    domain=lambda p, w: w != 0,
    bad_input=(("w", "must not be 0: W = 0 is a vector, not a point"),),
    examples=(Example({"p": [1, 2, 3], "w": 2}, [2, 4, 6, 2], "seed: [1, 2, 3] is [1w, 2w, 3w, w], e.g. [2, 4, 6, 2]"),
              Example({"p": [1, 2, 3], "w": 1}, [1, 2, 3, 1], "seed: e.g. [1, 2, 3, 1]")),
))


# --- applying and composing ---------------------------------------------------------------------

def _apply_scale(M, P):
    return matvec(absmat(M), [abs(x) for x in P])


register(Formula(
    id="transform.apply",
    title="Transform a homogeneous point or vector: P' = M P",
    chapter=4,
    section=SEC_MATRIX,
    statement=r"\mathbf{P}' = \mathbf{M}\mathbf{P}, \quad X' = m_{11}X + m_{12}Y + m_{13}Z + m_{14}W, \ \dots",
    inputs=(Arg("M", (4, 4), "matrix"), Arg("P", (4,), "homogeneous", "a point (W != 0) or a vector (W = 0)")),
    output=Output("P'", (4,), "homogeneous"),
    oracle=lambda M, P: matvec(M, P),
    tolerance=Tolerance(
        c=4.0,
        condition=r"kappa_i = \sum_j |m_{ij} P_j| / |P'_i|",
        why="a dot product of length 4: |error_i| <= gamma_4 sum_j |m_ij P_j| (~4u; less with FMA or "
            "pairwise sums); four products may underflow, each by eta / 2",
        scale=_apply_scale,
    ),
    notes="A translation moves points and never vectors: its column 4 meets W = 0 (transform.translation).",
))


def _compose_scale(A, B):
    return matmul(absmat(A), absmat(B))


register(Formula(
    id="transform.compose",
    title="Composition M = M1 M2 (apply M2 first): P' = M1 M2 ... P",
    chapter=4,
    section=SEC_COMPOSE,
    statement=r"\mathbf{M} = \mathbf{M}_1\mathbf{M}_2, \quad "
              r"\mathbf{P}' = \mathbf{M}\mathbf{P} = \mathbf{M}_1(\mathbf{M}_2\mathbf{P})",
    inputs=(Arg("A", (4, 4), "matrix"), Arg("B", (4, 4), "matrix")),
    output=Output("M", (4, 4), "matrix"),
    oracle=lambda A, B: matmul(A, B),
    tolerance=Tolerance(
        c=4.0,
        condition=r"kappa_{ij} = (|A| |B|)_{ij} / |(AB)_{ij}|",
        why="each entry is a dot product of length 4: gamma_4 (|A||B|)_ij, four products may underflow",
        scale=_compose_scale,
    ),
    errata=(Erratum(
        key="seed-compose-order",
        seed_says="M = T R T^-1 ... We are multiplying from the right, so the order of the matrices is "
                  "exactly the same as the order of the performed operations (1) move point to the "
                  "origin 2) rotate 3) move back)",
        correct="with column vectors, P' = M1 M2 M3 P applies M3 first: the order of the matrices is the "
                "REVERSE of the order of the operations. T(p) R T(-p) moves p to the origin (T(-p), "
                "rightmost), rotates, and moves back (T(p), leftmost)",
        why="(M1 M2) P = M1 (M2 P). Writing the matrices in the order of the operations gives "
            "T(-p) R T(p), which moves p to 2 R p - p and does not fix it (transform.about_point:"
            "fixed_point fails); the seed's own formula M = T(p_f) R(theta) T(-p_f) is right",
        literal="about_point_operations_order",
    ),),
    notes="Associative, not commutative: (AB)C = A(BC) within the bounds of both ways; rotations about "
          "different axes do not commute (transform.compose:rotations_do_not_commute).",
))


# --- the elementary transforms -------------------------------------------------------------------

def translation_matrix(t):
    return embed(identity(3), t)


register(Formula(
    id="transform.translation",
    title="Translation T(t): X' = X + X_T W, Y' = Y + Y_T W, Z' = Z + Z_T W",
    chapter=4,
    section=SEC_TRANSLATION,
    statement=r"\mathbf{T} = \begin{bmatrix} 1&0&0&X_T \\ 0&1&0&Y_T \\ 0&0&1&Z_T \\ 0&0&0&1 \end{bmatrix}",
    inputs=(Arg("t", (3,), "vector"),),
    output=Output("T", (4, 4), "matrix"),
    oracle=translation_matrix,
    errata=(Erratum(
        key="seed-translation-w-one",
        seed_says="Translation ... what is in fact: X' = X + X_T, Y' = Y + Y_T, Z' = Z + Z_T, W' = 1 "
                  "(and for the scale: X' = S_x X, ..., W' = 1)",
        correct="X' = X + X_T W, Y' = Y + Y_T W, Z' = Z + Z_T W, W' = W (and W' = W for the scale): "
                "the seed's equations hold for W = 1 only",
        why="the matrix's column 4 meets W: for [2, 4, 6, 2], the point (1, 2, 3), T gives "
            "[2 + 2X_T, ...], the point (1 + X_T, ...), while X' = X + X_T gives (1 + X_T/2, ...); and "
            "W' = 1 would turn a vector (W = 0) into a point, which a translation must never move",
        literal="apply_seed_w_one",
    ), Erratum(
        key="seed-translation-linear",
        seed_says="Transformations: linear (translation, scale, rotation, shear) ... Linear are expressed "
                  "as a matrix 3x3, affine by 4x4",
        correct="translation is affine, not linear: no 3x3 matrix moves every point by t (a linear map "
                "fixes the origin). It takes the 4x4 homogeneous matrix; scale, rotation and shear are "
                "linear (3x3, embedded in 4x4)",
        why="T(0) = t != 0, and T(p + q) = p + q + t != T(p) + T(q) = p + q + 2t: translation is not "
            "additive. This is why homogeneous coordinates are needed at all",
    ),),
    notes="Exact (entries are copied). The point is moved in the direction of t (point + vector is a "
          "point); a vector (W = 0) is not moved. T(a) T(b) = T(a + b), T(t)^-1 = T(-t).",
))


def scale_matrix(s):
    return [[s[i] if i == j else Z for j in range(3)] + [Z] for i in range(3)] + [[Z, Z, Z, ONE]]


register(Formula(
    id="transform.scale",
    title="Scale S(s): X' = S_x X, Y' = S_y Y, Z' = S_z Z",
    chapter=4,
    section=SEC_SCALE,
    statement=r"\mathbf{S} = \operatorname{diag}(S_x, S_y, S_z, 1)",
    inputs=(Arg("s", (3,), "vector"),),
    output=Output("S", (4, 4), "matrix"),
    oracle=scale_matrix,
    notes="Exact. Negative factors are reflections (transform.symmetry); det S = S_x S_y S_z. "
          "S(a) S(b) = S(a b) componentwise; S(s)^-1 = S(1/s) for s_i != 0.",
))


# The seed's symmetries, by what they fix. An axis symmetry is the half-turn about that axis
# (two negative factors, det +1); a plane symmetry is the reflection in that plane (one negative
# factor: the normal's coordinate; det -1); the origin symmetry negates all three (det -1).
SYMMETRY_SIGNS = {
    "x": (1, -1, -1), "y": (-1, 1, -1), "z": (-1, -1, 1),
    "yz": (-1, 1, 1), "xz": (1, -1, 1), "xy": (1, 1, -1),
    "origin": (-1, -1, -1),
}
SYMMETRY_RULE = "must be one of " + ", ".join(repr(k) for k in SYMMETRY_SIGNS)


def _symmetry(about):
    return scale_matrix([Fraction(s) for s in SYMMETRY_SIGNS[about]])


register(Formula(
    id="transform.symmetry",
    title="Symmetry about an axis (a half-turn), a coordinate plane (a reflection) or the origin",
    chapter=4,
    section=SEC_SYMMETRY,
    statement=r"\text{axis } x: \operatorname{diag}(1,-1,-1,1); \ \text{plane } xy: \operatorname{diag}(1,1,-1,1); "
              r"\ \text{origin}: \operatorname{diag}(-1,-1,-1,1)",
    inputs=(Arg("about", (), "choice", SYMMETRY_RULE, choices=tuple(SYMMETRY_SIGNS)),),
    output=Output("S", (4, 4), "matrix"),
    oracle=_symmetry,
    differentiable=False,
    bad_input=(("about", SYMMETRY_RULE),),
    errata=(
        Erratum(
            key="seed-plane-symmetry-labels",
            seed_says="Plane symmetry: S_X = -1 and S_Y = -1 symmetry according to the plane xy; S_X = -1 "
                      "and S_Z = -1 symmetry according to the plane xy; S_Y = -1 and S_Z = -1 symmetry "
                      "according to the plane yz",
            correct="the symmetry according to the plane xy negates z only (S_Z = -1); plane yz negates x, "
                    "plane xz negates y. Two negative factors make a half-turn about the remaining axis: "
                    "S_X = S_Y = -1 is the symmetry about the axis z",
            why="a reflection in a plane fixes every point of the plane and negates the normal; "
                "diag(-1, -1, 1) moves [1, 0, 0] of the plane xy to [-1, 0, 0], and its determinant is "
                "+1 (a rotation), a reflection's is -1. The seed also names the plane xy twice. (Read as "
                "'reverse the axes x and y', the factors are right and only the names are wrong: the "
                "spec names a symmetry by what it fixes)",
            literal="symmetry_seed_plane_labels",
        ),
        Erratum(
            key="seed-axis-symmetry-labels",
            seed_says="Axis symmetry: S_X = -1 (X), S_Y = -1 (Y), S_Z = -1 (Z)",
            correct="S_X = -1 alone is the symmetry according to the plane yz (it fixes that plane); "
                    "the symmetry about the axis x negates y and z: S_Y = S_Z = -1",
            why="a symmetry about the axis x fixes the points of that axis and turns every other point "
                "half-way round it; diag(-1, 1, 1) moves [1, 0, 0], a point of the axis x, to [-1, 0, 0]",
            literal="symmetry_seed_axis_labels",
        ),
    ),
    notes="'Reflection corresponds to negative scale factors' (seed): every symmetry here is a scale "
          "by +-1, but only an odd number of -1 factors is a reflection (det -1). Exact.",
))


SHEAR_PLANES = {
    # the seed's name (the directions that are sheared) -> (driving coordinate, sheared coordinates)
    "yz": (0, (1, 2)), "xz": (1, (0, 2)), "xy": (2, (0, 1)),
}
SHEAR_RULE = "must be one of 'yz', 'xz', 'xy' (the directions the shear moves points in)"


def _shear(plane, sh):
    k, (a, b) = SHEAR_PLANES[plane]
    M = identity(4)
    M[a][k], M[b][k] = sh[0], sh[1]
    return M


register(Formula(
    id="transform.shear",
    title="Shear in the directions yz, xz or xy, driven by the remaining coordinate",
    chapter=4,
    section=SEC_SHEAR,
    statement=r"\text{YZ}: y' = y + SH_Y x,\ z' = z + SH_Z x; \quad \text{XZ}: x' = x + SH_X y,\ z' = z + SH_Z y; "
              r"\quad \text{XY}: x' = x + SH_X z,\ y' = y + SH_Y z",
    inputs=(Arg("plane", (), "choice", SHEAR_RULE, choices=tuple(SHEAR_PLANES)),
            Arg("sh", (2,), "vector", "the two factors, in the order of the plane's name")),
    output=Output("H", (4, 4), "matrix"),
    oracle=_shear,
    bad_input=(("plane", SHEAR_RULE),),
    notes="Exact. det H = 1 (a shear keeps volumes); the driving coordinate is unchanged, and the "
          "points where it is 0 are fixed.",
))


SHEAR_COT_RULE = "must not be 0 (a multiple of pi): cot(theta) is infinite there"


def cot(theta):
    t = to_mp(theta)
    return MP.cos(t) / MP.sin(t)


def _shear_cot(theta):
    M = [[to_mp(x) for x in row] for row in identity(4)]
    M[0][1] = cot(theta)
    return M


def _shear_cot_scale(theta):
    t = to_mp(theta)
    s = [[MP.mpf(0)] * 4 for _ in range(4)]
    s[0][1] = abs(cot(theta)) + abs(t) / MP.sin(t) ** 2  # |cot| + |theta cot'(theta)|
    return s


register(Formula(
    id="transform.shear_cot",
    title="Shear along x by the angle theta: x' = x + y cot(theta)",
    chapter=4,
    section=SEC_SHEAR_COT,
    statement=r"\mathbf{H}(\theta) = \begin{bmatrix} 1&\cot\theta&0&0 \\ 0&1&0&0 \\ 0&0&1&0 \\ 0&0&0&1 \end{bmatrix}",
    inputs=(Arg("theta", (), "angle", "theta != 0 (mod pi)"),),
    output=Output("H", (4, 4), "matrix"),
    oracle=_shear_cot,
    tolerance=Tolerance(
        c=2.0,
        condition=r"kappa = |theta cot'(theta) / cot(theta)| = |theta / (sin theta cos theta)|",
        why="cot from cos / sin: a backward-stable cos and sin are exact for an argument within u of "
            "theta, so the entry is within u |theta| / sin^2 theta (the condition's share) plus the "
            "roundings of cos, sin and the quotient (~u |cot| each, c = 2 for both parts)",
        scale=_shear_cot_scale,
    ),
    domain=lambda theta: theta != 0,
    bad_input=(("theta", SHEAR_COT_RULE),),
    notes="theta is the angle between the image of the y axis, H e_y = (cot theta, 1), and the x axis: "
          "theta = pi/2 is the identity. No float other than 0 is a multiple of pi.",
))


# --- rotations ----------------------------------------------------------------------------------

AXES = {"x": 0, "y": 1, "z": 2}


def plane_of(axis):
    """(i, j): the rotation about ``axis`` turns e_i towards e_j (right-hand rule: x: y -> z,
    y: z -> x, z: x -> y)."""
    k = AXES[axis]
    return (k + 1) % 3, (k + 2) % 3


def rotation3(axis, angle):
    """R_axis(angle), exact (mpf), 3x3: [[c, -s], [s, c]] in the plane (i, j)."""
    a = to_mp(angle)
    c, s = MP.cos(a), MP.sin(a)
    i, j = plane_of(axis)
    R = [[MP.mpf(1) if r == q else MP.mpf(0) for q in range(3)] for r in range(3)]
    R[i][i], R[i][j], R[j][i], R[j][j] = c, -s, s, c
    return R


def _rotation_scale3(axis, angle):
    """|R| + |angle| |dR/dangle|: the entries' rounding plus the condition's share of a
    backward-stable cos and sin (exact for an argument within u of the angle)."""
    a = to_mp(angle)
    c, s = abs(MP.cos(a)), abs(MP.sin(a))
    i, j = plane_of(axis)
    S = [[MP.mpf(0)] * 3 for _ in range(3)]
    S[i][i] = S[j][j] = c + abs(a) * s
    S[i][j] = S[j][i] = s + abs(a) * c
    return S


def pad4(R3):
    z = MP.mpf(0)
    return [list(R3[0]) + [z], list(R3[1]) + [z], list(R3[2]) + [z], [z, z, z, MP.mpf(1)]]


def _scale_pad(S3):
    z = MP.mpf(0)
    return [list(S3[0]) + [z], list(S3[1]) + [z], list(S3[2]) + [z], [z] * 4]


ROTATION_WHY = ("cos and sin to within an ulp each (c = 2 covers one ulp, 2u |x|), with the backward-"
                "stable share |angle| |dR/dangle| u: libraries reduce the argument modulo pi/2 and "
                "are exact for an argument within u of the given one, which near pi/2 and pi is all "
                "that can be asked. Entries 0 and 1 are exact")
ROTATION_CONDITION = r"kappa_{ij} = |angle R'_{ij}| / |R_{ij}| + 1 (infinite at the zeros of cos and sin)"


def _rotation_formula(fid, axis, size):
    seed_matrix = {
        "x": r"\begin{bmatrix} 1&0&0 \\ 0&\cos\alpha&-\sin\alpha \\ 0&\sin\alpha&\cos\alpha \end{bmatrix}",
        "y": r"\begin{bmatrix} \cos\alpha&0&\sin\alpha \\ 0&1&0 \\ -\sin\alpha&0&\cos\alpha \end{bmatrix}",
        "z": r"\begin{bmatrix} \cos\alpha&-\sin\alpha&0 \\ \sin\alpha&\cos\alpha&0 \\ 0&0&1 \end{bmatrix}",
    }[axis]
    if size == 4:
        oracle = lambda angle: pad4(rotation3(axis, angle))  # noqa: E731
        scale = lambda angle: _scale_pad(_rotation_scale3(axis, angle))  # noqa: E731
    else:
        oracle = lambda angle: rotation3(axis, angle)  # noqa: E731
        scale = lambda angle: _rotation_scale3(axis, angle)  # noqa: E731
    i, j = plane_of(axis)
    errata = ()
    if axis == "y" and size == 4:
        errata = (Erratum(
            key="seed-rotation-y-first",
            seed_says="Around axis Y of angle alpha: M = [[cos a, 0, -sin a, 0], [0, 0, 0, 0], "
                      "[sin a, 0, cos a, 0], [0, 0, 0, 1]]",
            correct="R_y(a) = [[cos a, 0, sin a, 0], [0, 1, 0, 0], [-sin a, 0, cos a, 0], [0, 0, 0, 1]], "
                    "as the seed itself gives it twice later (Rotation about x and y axes; 3D "
                    "Transformations)",
            why="the 0 at (2, 2) sends every point to y = 0: the matrix is singular (det 0), not a "
                "rotation (R^T R != I). Its signs are those of R_y(-a), a passive (frame) rotation or "
                "the transpose: for a > 0 it turns z away from x, against the right-hand rule that "
                "the seed's R_x and R_z follow",
            literal="rotate_y_seed_first",
        ),)
    return Formula(
        id=fid,
        title=f"Rotation about the axis {axis} by an angle ({size}x{size})",
        chapter=4,
        section=SEC_ROTATION,
        statement=(r"\mathbf{R}_" + axis + r"(\alpha) = " + seed_matrix
                   + (r" \text{ (upper-left block of the 4x4 homogeneous matrix)}" if size == 4 else "")),
        inputs=(Arg("angle", (), "angle", "any finite angle, in radians"),),
        output=Output("R", (size, size), "rotation"),
        oracle=oracle,
        tolerance=Tolerance(c=2.0, condition=ROTATION_CONDITION, why=ROTATION_WHY, scale=scale),
        conventions=(C.COLUMN_VECTORS, C.RADIANS, C.ACTIVE_RIGHT_HAND),
        errata=errata,
        notes=f"Active, right-handed: a positive angle turns e_{'xyz'[i]} towards e_{'xyz'[j]}. "
              "Orthonormal with det +1 within the bound; "
              + ("R(a) R(b) = R(a + b)." if axis == "z" else "rotations about different axes do not commute."),
    )


for _axis in "xyz":
    register(_rotation_formula(f"transform.rotate_{_axis}", _axis, 4))
    register(_rotation_formula(f"rotation.{_axis}", _axis, 3))


def _rotation_2d(angle):
    R = rotation3("z", angle)
    return [R[0][:2], R[1][:2]]


def _rotation_2d_scale(angle):
    S = _rotation_scale3("z", angle)
    return [S[0][:2], S[1][:2]]


register(Formula(
    id="rotation.2d",
    title="Rotation about the origin in the plane by theta: x' = x cos - y sin, y' = x sin + y cos",
    chapter=4,
    section=SEC_ROTATION_2D,
    statement=r"\begin{bmatrix} x' \\ y' \end{bmatrix} = "
              r"\begin{bmatrix} \cos\theta & -\sin\theta \\ \sin\theta & \cos\theta \end{bmatrix} "
              r"\begin{bmatrix} x \\ y \end{bmatrix}",
    inputs=(Arg("angle", (), "angle", "any finite angle, in radians"),),
    output=Output("R", (2, 2), "rotation"),
    oracle=_rotation_2d,
    tolerance=Tolerance(c=2.0, condition=ROTATION_CONDITION, why=ROTATION_WHY, scale=_rotation_2d_scale),
    conventions=(C.COLUMN_VECTORS, C.RADIANS, C.ACTIVE_RIGHT_HAND),
    errata=(Erratum(
        key="seed-rotation-degrees",
        seed_says="Consider rotation about the origin by theta degrees",
        correct="the spec's angles are radians (conventions.RADIANS), as the cos and sin of every "
                "library take them; an angle in degrees must be converted at the edge (theta pi / 180)",
        why="a convention difference, not a mistake in the seed's algebra: cos(90) taken in radians is "
            "-0.448, not 0. A rotation 'by 90' handed on in degrees is off by 5066 degrees",
        literal="rotation_2d_degrees",
    ),),
    notes="The seed's derivation: the radius stays, the angle grows by theta (the angle-sum formulas). "
          "Counter-clockwise for theta > 0.",
))


# --- rotation about a fixed point ---------------------------------------------------------------

AFFINE_RULE = "must be an affine transform: its last row must be [0, 0, 0, 1]"


def _about_point(M, p):
    """T(p) M T(-p) for affine M, in its closed form (which does not read M's last row: that row
    is [0, 0, 0, 1] by the domain, so nothing depends on it)."""
    A = [row[:3] for row in M[:3]]
    Ap = matvec(A, p)
    return embed(A, [M[i][3] + (p[i] - Ap[i]) for i in range(3)])


def _about_point_scale(M, p):
    out = [[Z] * 4 for _ in range(4)]
    for i in range(3):
        out[i][3] = abs(M[i][3]) + abs(p[i]) + sum((abs(M[i][j] * p[j]) for j in range(3)), Z)
    return out


register(Formula(
    id="transform.about_point",
    title="Transform about a fixed point p: T(p) M T(-p) (move p to the origin, transform, move back)",
    chapter=4,
    section=SEC_FIXED_POINT,
    statement=r"\mathbf{M}' = \mathbf{T}(\mathbf{p}_f)\,\mathbf{M}\,\mathbf{T}(-\mathbf{p}_f) = "
              r"\begin{bmatrix} \mathbf{A} & \mathbf{a} + \mathbf{p} - \mathbf{A}\mathbf{p} \\ 0 & 1 \end{bmatrix}",
    inputs=(Arg("M", (4, 4), "affine_matrix", AFFINE_RULE), Arg("p", (3,), "point", "the fixed point")),
    output=Output("M'", (4, 4), "matrix"),
    oracle=_about_point,
    tolerance=Tolerance(
        c=5.0,
        condition=r"kappa_i = (|a_i| + |p_i| + \sum_j |A_{ij} p_j|) / |t_i| for the translation column",
        why="the linear block A is copied; the column a + p - A p is a sum of 5 terms (3 products): "
            "gamma_5 times the sum of their magnitudes; three products may underflow",
        scale=_about_point_scale,
    ),
    domain=lambda M, p: is_affine(M),
    bad_input=(("M", AFFINE_RULE),),
    examples=(Example(
        {"M": [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "p": [10, 20, 0]},
        [[0, -1, 0, 30], [1, 0, 0, 10], [0, 0, 1, 0], [0, 0, 0, 1]],
        "seed: rotation about the line Q = [10, 20, t] (the axis z moved to [10, 20, 0]), here by 90 degrees"),),
    notes="p is fixed: M' [p, 1] = [p, 1]; for a rotation about z the whole line [p_x, p_y, t] is fixed. "
          "M needs no rotation: any affine M (a scale about a point, say) works the same way.",
))


# --- inverses -------------------------------------------------------------------------------------

# "Singular to working precision" is measured by the condition number of M equilibrated by powers
# of two (each row, then each column, scaled to largest entry in [1, 2), as LAPACK's geequ does):
# kappa_eq = ||R M C||_inf ||(R M C)^-1||_inf. It does not change when rows or columns are scaled,
# so a translation by 1e8 (whose plain condition number is about 1e16, from mixing the units of
# the translation column and W) is as invertible as the identity, and LU inverts it exactly. It
# bounds rho(|M^-1| |M|), the reciprocal of the relative entrywise distance to singularity.
INVERT_LIMIT = Fraction(1, 2 ** 10)  # impl rejects where u kappa_eq (computed) exceeds this
INVERT_DOMAIN = Fraction(1, 2 ** 14)  # the accuracy law speaks where u kappa_eq (exact) is below this
INVERT_RULE = ("must be invertible: det M != 0, and not singular to working precision "
               "(u kappa(R M C) <= 2^-10, R and C the power-of-two row and column equilibration)")
PIVOT_TIE = Fraction(1, 2 ** 10)  # pivots this close in size may be chosen either way by rounding


def _invert(M):
    X = inverse(M)
    if X is None:
        raise ValueError("singular")  # outside the domain; never asked for
    return X


def lu_factors(A):
    """Exact (L, U, order) of Gaussian elimination with partial pivoting, for every pivot order
    that rounding could choose: at each column, every candidate within a factor 1 - PIVOT_TIE of
    the largest |pivot| (LAPACK's getrf takes the largest of its computed, rounded candidates).
    Row i of L U is row order[i] of A."""
    n = len(A)
    out = []

    def go(c, U, L, order):
        if c == n:
            out.append((L, U, order))
            return
        big = max(abs(U[r][c]) for r in range(c, n))
        for p in [r for r in range(c, n) if abs(U[r][c]) >= (1 - PIVOT_TIE) * big]:
            U2, L2, o2 = [row[:] for row in U], [row[:] for row in L], order[:]
            U2[c], U2[p] = U2[p], U2[c]
            L2[c], L2[p] = L2[p], L2[c]
            o2[c], o2[p] = o2[p], o2[c]
            L2[c][c] = ONE
            if U2[c][c] != 0:
                for r in range(c + 1, n):
                    f = U2[r][c] / U2[c][c]
                    L2[r][c] = f
                    U2[r] = [x - f * y for x, y in zip(U2[r], U2[c])]
            go(c + 1, U2, L2, o2)

    go(0, [[to_fraction(x) for x in row] for row in A], [[Z] * n for _ in range(n)], list(range(n)))
    return out


def _binade_factor(row):
    """2^-e with max |row| 2^-e in [1, 2) (1 for a zero row)."""
    m = max(abs(to_fraction(x)) for x in row)
    if m == 0:
        return ONE
    e = m.numerator.bit_length() - m.denominator.bit_length()
    if Fraction(2) ** e > m:
        e -= 1
    return Fraction(2) ** -e


def equilibrate(M):
    """(r, c, R M C): each row, then each column, scaled by a power of two to largest entry in
    [1, 2) (impl: core.to_binade on the rows, then on the columns)."""
    M = [[to_fraction(x) for x in row] for row in M]
    r = [_binade_factor(row) for row in M]
    M1 = [[x * ri for x in row] for row, ri in zip(M, r)]
    c = [_binade_factor(col) for col in zip(*M1)]
    return r, c, [[x * cj for x, cj in zip(row, c)] for row in M1]


def equilibrated_condition(M):
    """kappa_inf(R M C) (Fraction); None if M is singular."""
    r, c, Meq = equilibrate(M)
    Xeq = inverse(Meq)
    return None if Xeq is None else inf_norm(Meq) * inf_norm(Xeq)


def _unscale(A, r, c):
    """R^-1 A C^-1."""
    return [[A[i][j] / (r[i] * c[j]) for j in range(len(A))] for i in range(len(A))]


def _invert_scale(M):
    """max over the pivot orders of |X| R^-1 P^T |L| |U| C^-1 |X|, L U = P R M C: the first-order
    error of inverting the equilibrated matrix through LU with partial pivoting and scaling back.
    |L||U| is |R M C| up to fill-in and pivot growth (so a zero of |X||M||X| need not be one of
    the computed inverse)."""
    X = _invert(M)
    aX = absmat(X)
    r, c, Meq = equilibrate(M)
    worst = None
    for L, U, order in lu_factors(Meq):
        LU = matmul(absmat(L), absmat(U))
        unpermuted = [None] * len(M)
        for i, k in enumerate(order):
            unpermuted[k] = LU[i]
        S = matmul(matmul(aX, _unscale(unpermuted, r, c)), aX)
        worst = S if worst is None else [[max(a, b) for a, b in zip(r1, r2)] for r1, r2 in zip(worst, S)]
    return worst


def _invert_eta_scale(M):
    """1 + |X| R^-1 J C^-1 |X|, J all ones: the answer's own underflow, and an absolute error eta
    in any entry of the equilibrated factors, which moves X by |X| R^-1 eta C^-1 |X|."""
    aX = absmat(_invert(M))
    r, c, _ = equilibrate(M)
    J = _unscale([[ONE] * len(M) for _ in M], r, c)
    return [[1 + x for x in row] for row in matmul(matmul(aX, J), aX)]


def _invert_domain(dtype):
    u = Fraction(unit_roundoff(dtype))

    def dom(M):
        k = equilibrated_condition(M)
        return k is not None and u * k <= INVERT_DOMAIN

    return dom


register(Formula(
    id="transform.invert",
    title="The inverse matrix M^-1 (the general one: equilibrate, then LU with partial pivoting)",
    chapter=4,
    section=SEC_PROPERTIES,
    statement=r"\mathbf{M}^{-1}\mathbf{M} = \mathbf{M}\mathbf{M}^{-1} = \mathbf{I}, \quad \det\mathbf{M} \ne 0",
    inputs=(Arg("M", (4, 4), "matrix", "invertible"),),
    output=Output("X", (4, 4), "matrix"),
    oracle=_invert,
    tolerance=Tolerance(
        c=16.0,
        condition=r"kappa_{ij} = (|M^{-1}| R^{-1} |L| |U| C^{-1} |M^{-1}|)_{ij} / |M^{-1}_{ij}|, L U = P R M C by "
                  r"partial pivoting (Skeel's componentwise condition when |L||U| = |R M C|)",
        why="M is equilibrated exactly (R, C powers of two: rows, then columns, to largest entry in "
            "[1, 2)), R M C is inverted by Gaussian elimination with partial pivoting and triangular "
            "solves, and X = C (R M C)^-1 R. To first order |X^ - X| <= gamma_{3n} |X| R^-1 |L^||U^| C^-1 "
            "|X| (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., ch. 14); with L^, U^ "
            "within O(u) of the exact factors of the pivot order taken: c = 3n + 4 = 16 for n = 4. The "
            "scale is the largest over the pivot orders that rounding could take (near-ties), with the "
            "exact factors, so fill-in and pivot growth (at most 2^(n-1) = 8) are in it, not in c. "
            "Unequilibrated, a matrix whose rows differ in scale by 1e11 (a huge translation) loses "
            "digits in its small entries: the bound is for the equilibrated algorithm",
        scale=_invert_scale,
        eta_scale=_invert_eta_scale,
    ),
    dtype_domain=_invert_domain,
    bad_input=(("M", INVERT_RULE),),
    notes="Near-singular matrices (u kappa_eq between 2^-14 and 2^-10) may be answered or rejected; beyond "
          "2^-10 the answer would have no correct digits and is rejected. Scaling rows or columns "
          "(a translation by 1e8, a scale by 1e-30) does not make M closer to singular.",
))


TRANSLATION_RULE = "must be a translation matrix [[I, t], [0, 0, 0, 1]]"
SCALE_RULE = "must be a scale matrix diag(s_x, s_y, s_z, 1) with every s_i != 0"
ORTHO_TOL = 32  # |R^T R - I| <= ORTHO_TOL u, entry by entry: a rotation computed in floats passes
ROTATION_RULE = (f"must be [[R, 0], [0, 1]] with R orthonormal: |R^T R - I| <= {ORTHO_TOL} u entrywise "
                 "(checked, never re-orthonormalised)")
RIGID_RULE = (f"must be rigid, [[R, t], [0, 0, 0, 1]] with R orthonormal: |R^T R - I| <= {ORTHO_TOL} u "
              "entrywise (checked, never re-orthonormalised)")


def is_translation(M):
    return is_affine(M) and all(M[i][j] == (1 if i == j else 0) for i in range(3) for j in range(3))


def is_scale(M):
    return (is_affine(M) and all(M[i][j] == 0 for i in range(3) for j in range(4) if i != j)
            and all(M[i][i] != 0 for i in range(3)))


def orthonormal_to(R3, u, tol=ORTHO_TOL // 4):
    """|R^T R - I| <= tol u entrywise, exactly. The domain uses a quarter of impl's rule (the
    computed check rounds by a few u)."""
    G = matmul(transpose(R3), R3)
    return all(abs(G[i][j] - (1 if i == j else 0)) <= tol * Fraction(u) for i in range(3) for j in range(3))


def _block(M):
    return [row[:3] for row in M[:3]]


def _rigid_domain(dtype, translation_free=False):
    u = unit_roundoff(dtype)

    def dom(M):
        if not is_affine(M) or (translation_free and any(M[i][3] != 0 for i in range(3))):
            return False
        return orthonormal_to(_block(M), u)

    return dom


def _translation_inverse(M):
    return translation_matrix([-M[i][3] for i in range(3)])


register(Formula(
    id="transform.translation_inverse",
    title="Inverse of a translation, in closed form: T(t)^-1 = T(-t)",
    chapter=4,
    section=SEC_PROPERTIES,
    statement=r"\mathbf{T}(\mathbf{t})^{-1} = \mathbf{T}(-\mathbf{t})",
    inputs=(Arg("M", (4, 4), "translation_matrix", TRANSLATION_RULE),),
    output=Output("X", (4, 4), "matrix"),
    oracle=_translation_inverse,
    domain=is_translation,
    bad_input=(("M", TRANSLATION_RULE),),
    notes="Exact (negation). Agrees with transform.invert within its bound.",
))


def _scale_inverse(M):
    return scale_matrix([1 / M[i][i] for i in range(3)])


register(Formula(
    id="transform.scale_inverse",
    title="Inverse of a scale, in closed form: S(s)^-1 = S(1/s)",
    chapter=4,
    section=SEC_PROPERTIES,
    statement=r"\mathbf{S}(s_x, s_y, s_z)^{-1} = \mathbf{S}(1/s_x, 1/s_y, 1/s_z)",
    inputs=(Arg("M", (4, 4), "scale_matrix", SCALE_RULE),),
    output=Output("X", (4, 4), "matrix"),
    oracle=_scale_inverse,
    tolerance=Tolerance(
        c=1.0,
        condition="kappa = 1",
        why="one correctly rounded reciprocal per diagonal entry (eta / 2 where it underflows)",
        scale=lambda M: absmat(_scale_inverse(M)),
    ),
    domain=is_scale,
    bad_input=(("M", SCALE_RULE),),
))


register(Formula(
    id="transform.rotation_inverse",
    title="Inverse of a rotation, in closed form: R^-1 = R^T",
    chapter=4,
    section=SEC_PROPERTIES,
    statement=r"\mathbf{R}^{-1} = \mathbf{R}^T \quad (\mathbf{R}^T\mathbf{R} = \mathbf{I})",
    inputs=(Arg("M", (4, 4), "rotation", ROTATION_RULE),),
    output=Output("X", (4, 4), "matrix"),
    oracle=lambda M: transpose(M),
    dtype_domain=lambda dtype: _rigid_domain(dtype, translation_free=True),
    bad_input=(("M", ROTATION_RULE),),
    notes="Exact (a transpose). It is the inverse of any orthogonal matrix, reflections included; for "
          "a float R that is orthonormal only to within rounding it differs from transform.invert by "
          "about |R^T R - I|.",
))


def _rigid_inverse(M):
    R = _block(M)
    t = [M[i][3] for i in range(3)]
    Rt = transpose(R)
    return embed(Rt, [-x for x in matvec(Rt, t)])


def _rigid_inverse_scale(M):
    out = [[Z] * 4 for _ in range(4)]
    for i in range(3):
        out[i][3] = sum((abs(M[j][i] * M[j][3]) for j in range(3)), Z)
    return out


register(Formula(
    id="transform.rigid_inverse",
    title="Inverse of a rigid transform, in closed form: [R t; 0 1]^-1 = [R^T, -R^T t; 0 1]",
    chapter=4,
    section=SEC_PROPERTIES,
    statement=r"\begin{bmatrix} \mathbf{R} & \mathbf{t} \\ 0 & 1 \end{bmatrix}^{-1} = "
              r"\begin{bmatrix} \mathbf{R}^T & -\mathbf{R}^T\mathbf{t} \\ 0 & 1 \end{bmatrix}",
    inputs=(Arg("M", (4, 4), "rigid", RIGID_RULE),),
    output=Output("X", (4, 4), "matrix"),
    oracle=_rigid_inverse,
    tolerance=Tolerance(
        c=3.0,
        condition=r"kappa_i = \sum_j |R_{ji} t_j| / |(R^T t)_i|",
        why="R^T is copied; -R^T t is a dot product of length 3 (gamma_3), three products may underflow",
        scale=_rigid_inverse_scale,
    ),
    dtype_domain=_rigid_domain,
    bad_input=(("M", RIGID_RULE),),
    notes="Translations and rotations are rigid; so are their products. The formula evaluated exactly on "
          "the given M; it is M^-1 as far as R is orthonormal.",
))


# --- instancing -------------------------------------------------------------------------------------

def _instance(s, R, t):
    return embed([[R[i][j] * s[j] for j in range(3)] for i in range(3)], t)


register(Formula(
    id="transform.instance",
    title="Instance transformation: scale, then orient, then locate: M = T(t) R S(s)",
    chapter=4,
    section=SEC_INSTANCE,
    statement=r"\mathbf{M}_{inst} = \mathbf{T}(\mathbf{t})\,\mathbf{R}\,\mathbf{S}(\mathbf{s}) = "
              r"\begin{bmatrix} \mathbf{R}\operatorname{diag}(\mathbf{s}) & \mathbf{t} \\ 0 & 1 \end{bmatrix}",
    inputs=(Arg("s", (3,), "vector", "scale factors"), Arg("R", (3, 3), "rotation", "the orientation"),
            Arg("t", (3,), "vector", "the location")),
    output=Output("M", (4, 4), "matrix"),
    oracle=_instance,
    tolerance=Tolerance(
        c=1.0,
        condition="kappa = 1",
        why="one correctly rounded product R_ij s_j per entry; t and the last row are copied",
        scale=lambda s, R, t: absmat(_instance(s, R, t)),
    ),
    notes="The object, modelled at the origin, aligned with the axes and at a standard size, is "
          "scaled first, then oriented, then located: p' = t + R (s * p). R is used as given.",
))


# --- keyframing -----------------------------------------------------------------------------------

def _lerp(a, b, u):
    return (1 - u) * a + u * b


def _lerp_scale(a, b, u):
    return abs(1 - u) * abs(a) + abs(u) * abs(b)


KEY_RULE = "must lie in [0, 1] (between the two keyframes)"


def _key_translation(t0, t1, u):
    return translation_matrix([_lerp(a, b, u) for a, b in zip(t0, t1)])


def _key_translation_scale(t0, t1, u):
    out = [[Z] * 4 for _ in range(4)]
    for i in range(3):
        out[i][3] = _lerp_scale(t0[i], t1[i], u)
    return out


register(Formula(
    id="keyframe.translation",
    title="In-between translation: T((1 - u) t0 + u t1), linear in each of t_x, t_y, t_z",
    chapter=4,
    section=SEC_KEYFRAME,
    statement=r"\mathbf{T}(u) = \mathbf{T}\big((1-u)\mathbf{t}_0 + u\,\mathbf{t}_1\big), \quad 0 \le u \le 1",
    inputs=(Arg("t0", (3,), "vector", "the first keyframe's translation"),
            Arg("t1", (3,), "vector", "the second keyframe's translation"),
            Arg("u", (), "parameter", "0 <= u <= 1")),
    output=Output("T", (4, 4), "matrix"),
    oracle=_key_translation,
    tolerance=Tolerance(
        c=3.0,
        condition=r"kappa_i = (|1-u||t0_i| + |u||t1_i|) / |t_i|",
        why="as affine.interpolate: 1 - u, two products and a sum, each within u of the terms",
        scale=_key_translation_scale,
    ),
    domain=lambda t0, t1, u: 0 <= u <= 1,
    bad_input=(("u", KEY_RULE),),
    notes="Exactly T(t0) at u = 0 and T(t1) at u = 1 (the blending form). Interpolating translations "
          "is straightforward: every in-between matrix is a translation.",
))


def matrix_lerp(R0, R1, u):
    return [[_lerp(a, b, u) for a, b in zip(r0, r1)] for r0, r1 in zip(R0, R1)]


register(Formula(
    id="keyframe.matrix_lerp",
    title="Entry-by-entry interpolation of rotation matrices, (1 - u) R0 + u R1 (not a rotation)",
    chapter=4,
    section=SEC_LERP_ROT,
    statement=r"\mathbf{R}(u) = (1-u)\mathbf{R}_0 + u\,\mathbf{R}_1 \quad \text{(entry by entry)}",
    inputs=(Arg("R0", (3, 3), "rotation"), Arg("R1", (3, 3), "rotation"), Arg("u", (), "parameter", "0 <= u <= 1")),
    output=Output("R", (3, 3), "matrix"),
    oracle=matrix_lerp,
    tolerance=Tolerance(
        c=3.0,
        condition=r"kappa_{ij} = (|1-u||R0_{ij}| + |u||R1_{ij}|) / |R_{ij}|",
        why="as affine.interpolate, entry by entry",
        scale=lambda R0, R1, u: [[_lerp_scale(a, b, u) for a, b in zip(r0, r1)] for r0, r1 in zip(R0, R1)],
    ),
    domain=lambda R0, R1, u: 0 <= u <= 1,
    bad_input=(("u", KEY_RULE),),
    examples=(Example(
        {"R0": [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], "R1": [[0, 0, -1], [0, 1, 0], [1, 0, 0]], "u": 0.5},
        [[0, 0, 0], [0, 1, 0], [0, 0, 0]],
        "seed: halfway from +90 to -90 degrees about y: not a rotation matrix, not orthonormal"),),
    notes="The seed's demonstration of what NOT to do: for R0 != R1 and 0 < u < 1 the result is never "
          "a rotation (|R(u) x| < |x| for some x: the basis vectors get shorter in the middle). "
          "keyframe.matrix_lerp:not_a_rotation shows it; interpolate rotations with quaternions.",
))


# +-inf is bad input for every float argument of the chapter (enforced by impl.core.implements)
require_finite(4)
