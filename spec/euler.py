"""Chapter 6 of the seed: orientation by three angles. Fixed angles (rotations about the world
axes) and Euler angles (about the moving, body axes), in all 12 axis sequences (6 Tait-Bryan:
three different axes; 6 proper Euler: the first axis again last), each extrinsic or intrinsic:
24 conventions, named like scipy: upper case intrinsic (moving axes, "Euler": "XYZ", "ZXZ"),
lower case extrinsic (fixed axes: "xyz", "zxz").

With chapter 4's R_x, R_y, R_z (spec.transforms.rotation3: active, right-handed, column vectors):
  extrinsic "xyz" with (a, b, c) is R_z(c) R_y(b) R_x(a): the first angle is applied first, about
  the fixed x axis (the seed's "P' = R_z(90) R_y(45) R_x(10) P: first rotate about x, then y, then z");
  intrinsic "XYZ" with (a, b, c) is R_x(a) R_y(b) R_z(c): each rotation about the axis moved by the
  ones before it. Hence the seed's "x-y-z Euler angles == z-y-x fixed angles", with the angles
  reversed: intrinsic s (a, b, c) = extrinsic reversed(s) (c, b, a).

Back from a rotation, the angles are a set where the middle axis lines the first up with the third
(gimbal lock: Tait-Bryan middle angle +-pi/2, proper Euler 0 or pi): only a + c or a - c is defined.
Outside the lock the answer is unique in the canonical ranges: Tait-Bryan middle in [-pi/2, pi/2],
proper Euler middle in [0, pi], outer angles in (-pi, pi]. In the lock the third angle (of the
sequence as named) is 0, the middle one the lock angle, and the first carries the whole turn about the
aligned axis (checked by euler.from_matrix:lock_convention and euler.from_quat:lock_convention).

Every float input of this chapter must be finite: +-inf raises (FINITE_RULE), NaN propagates."""
from __future__ import annotations

import functools

from . import conventions as C
from .exact import MP, to_fraction, to_mp, unit_roundoff
from .formula import (Arg, Erratum, Example, Formula, Output, Tolerance, range_cap, register, require_finite,
                      within_range)
from .planes import unit_rule
from .quaternions import QUAT_CONVENTION, ROTATION_RULE, from_matrix_domain, mul_scale, polar_factor, qmul
from .transforms import AXES, matmul, rotation3

SEC_FIXED = "Fixed Angle Representation: P' = R_z(90) R_y(45) R_x(10) P"
SEC_EULER = "Euler Angle Representation; Euler Angles vs. Fixed Angles; the 12 sequences"
SEC_REVERSE = ("Euler Angle rotations about moving axes written in reverse order "
               "are the same as the fixed axis rotations")
SEC_MATRIX = "Euler Angles to Matrix Conversion"
SEC_LOCK = "Gimbal Lock"
SEC_INTERP = "Fixed Angles in Interpolation"

TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
PROPER_EULER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
AXIS_SEQUENCES = TAIT_BRYAN + PROPER_EULER  # the seed's table of 12
SEQUENCES = AXIS_SEQUENCES + tuple(s.lower() for s in AXIS_SEQUENCES)  # 24: upper intrinsic, lower extrinsic

SEQ_RULE = ("must be one of the 24 sequences: three of x, y, z with no axis right after itself (the 6 "
            "Tait-Bryan and 6 proper Euler orders), upper case intrinsic (moving axes: 'XYZ', 'ZXZ', ...) "
            "or lower case extrinsic (fixed axes: 'xyz', 'zxz', ...), never mixed")
EULER_CONVENTION = ("upper case intrinsic (moving axes): 'XYZ' (a, b, c) = R_x(a) R_y(b) R_z(c); lower case "
                    "extrinsic (fixed axes): 'xyz' (a, b, c) = R_z(c) R_y(b) R_x(a), the first angle applied first")
RANGES = ("canonical ranges: Tait-Bryan middle angle in [-pi/2, pi/2], proper Euler middle in [0, pi], outer "
          "angles in (-pi, pi]; in gimbal lock the third angle is 0 and the middle one the lock angle. "
          "On floats the ends are the dtype's "
          "roundings fl(pi/2) and fl(pi) (float32's exceed pi/2 and pi), and -fl(pi) is excluded: a turn by "
          "+-pi is given as +fl(pi); a zero angle may be -0.0")

# The computed lock measure s (|cos b| or |sin b|, a hypot of two entries of a matrix whose entries
# carry up to ~7u each: the Newton-Schulz residual of quat.from_matrix, or to_matrix's rounding) is
# rounding noise below LOCK_TOL u: there impl takes the lock (third angle 0, middle angle the lock
# angle). Its cost, the exact s of a snapped rotation (a turn by s), is in GEO_WHY.
LOCK_TOL = 16
# The laws compare the outer angles (which are a set near the lock) only where the exact s exceeds
# ANGLE_BAND u, beyond where impl and the exact answer could disagree on "locked"; everywhere they
# compare the rebuilt rotation and the middle angle.
ANGLE_BAND = 4 * LOCK_TOL

def axes_of(seq):
    """(i, j, k, intrinsic) for a valid sequence name, else None."""
    if not isinstance(seq, str) or seq not in SEQUENCES:
        return None
    i, j, k = (AXES[ch] for ch in seq.lower())
    return i, j, k, seq.isupper()


def is_tait_bryan(seq) -> bool:
    return seq.upper() in TAIT_BRYAN


def reversed_seq(seq):
    """intrinsic 'XYZ' <-> extrinsic 'zyx': the same rotation with the angles reversed."""
    r = seq[::-1]
    return r.lower() if seq.isupper() else r.upper()


# --- angles -> rotation ------------------------------------------------------------------------

def rotation_factors(angles, seq):
    """The three (axis, angle) factors in the order they multiply, left to right."""
    i, j, k, intrinsic = axes_of(seq)
    f = list(zip("xyz"[i] + "xyz"[j] + "xyz"[k], angles))
    return f if intrinsic else f[::-1]


def to_matrix(angles, seq):
    A, B, Cm = [rotation3(ax, a) for ax, a in rotation_factors(angles, seq)]
    return matmul(matmul(A, B), Cm)


def _elementary_scale(axis, angle):
    """|R| + |angle| |dR/dangle| (chapter 4's scale), with the 1 on the axis."""
    a = to_mp(angle)
    c, s = abs(MP.cos(a)), abs(MP.sin(a))
    n = AXES[axis]
    i, j = (n + 1) % 3, (n + 2) % 3
    S = [[MP.mpf(0)] * 3 for _ in range(3)]
    S[n][n] = MP.mpf(1)
    S[i][i] = S[j][j] = c + abs(a) * s
    S[i][j] = S[j][i] = s + abs(a) * c
    return S


def _to_matrix_scale(angles, seq):
    """sum_k |R_0| .. S_k .. |R_2| (first order: one factor's scale at a time). The product S_0 S_1 S_2
    multiplied the factors' argument shares together (|angle_0| |angle_2| u, second order): the
    tolerance lint found it admitting the transpose at angles of 6e4."""
    fs = rotation_factors(angles, seq)
    S = [_elementary_scale(ax, a) for ax, a in fs]
    R = [[[abs(x) for x in row] for row in rotation3(ax, a)] for ax, a in fs]
    def factor(k, j):  # term k takes factor j's scale where j = k, its magnitudes elsewhere
        return S[j] if j == k else R[j]

    terms = [matmul(matmul(factor(k, 0), factor(k, 1)), factor(k, 2)) for k in range(3)]
    return [[sum(t[i][j] for t in terms) for j in range(3)] for i in range(3)]


TO_MATRIX_C = 13.0


def _to_matrix_cap(angles, seq, u, eta):
    """The product's error with each factor's error bounded by its own range: |R_k hat - R_k| <= D_k =
    min(c u S_k, 1 + |R_k|) entrywise (0 where R_k's entry is an exact 0; c the formula's, 13, where
    2u S_k is the direct product's: the first-order sum is then the main bound, and the ceiling binds
    only where a factor's range does), and |A^ B^ C^ - A B C| <= sum
    over the nonempty sets of factors taken as D_k (the others as |R_k|) of the products, plus the
    two products' rounding (gamma_3 of |A^||B^||C^|, 6.01u). Where u |t| nears 1 a factor's first-order
    share (2u |t| |R'|) outgrows its range; the range of each factor, not of the whole matrix, keeps
    an entry that the lost angle barely moves known (R_22 of 'XZX' with a = c = 3 moves with b by at
    most 2 sin^2 3 = 0.04: the tolerance lint found a zero passing the whole range there)."""
    fs = rotation_factors(angles, seq)
    S = [_elementary_scale(ax, a) for ax, a in fs]
    R = [[[abs(x) for x in row] for row in rotation3(ax, a)] for ax, a in fs]
    D = [[[min(TO_MATRIX_C * u * s, 1 + r) if s != 0 else MP.mpf(0) for s, r in zip(srow, rrow)]
          for srow, rrow in zip(Sk, Rk)] for Sk, Rk in zip(S, R)]
    total = [[MP.mpf(0)] * 3 for _ in range(3)]
    for mask in range(1, 8):
        f = [D[k] if mask >> k & 1 else R[k] for k in range(3)]
        t = matmul(matmul(f[0], f[1]), f[2])
        total = [[x + y for x, y in zip(r1, r2)] for r1, r2 in zip(total, t)]
    up = [[[r + d for r, d in zip(rr, dr)] for rr, dr in zip(Rk, Dk)] for Rk, Dk in zip(R, D)]
    rounding = matmul(matmul(up[0], up[1]), up[2])
    exact = to_matrix(angles, seq)
    return [[within_range([t + MP.mpf("6.01") * u * r, MP.mpf(0)], x) for t, r, x in zip(trow, rrow, xrow)]
            for trow, rrow, xrow in zip(total, rounding, exact)]


def _axis_quat(axis, angle):
    h = to_mp(angle) / 2
    q = [MP.cos(h), MP.mpf(0), MP.mpf(0), MP.mpf(0)]
    q[1 + AXES[axis]] = MP.sin(h)
    return q


def _axis_quat_scale(axis, angle):
    """from_axis_angle's scale for a coordinate axis: [|c| + h|s|, |s| + h|c| on the axis, 0]."""
    h = abs(to_mp(angle)) / 2
    c, s = abs(MP.cos(h)), abs(MP.sin(h))
    q = [c + h * s, MP.mpf(0), MP.mpf(0), MP.mpf(0)]
    q[1 + AXES[axis]] = s + h * c
    return q


def _to_quat(angles, seq):
    a, b, c = [_axis_quat(ax, t) for ax, t in rotation_factors(angles, seq)]
    return qmul(qmul(a, b), c)


def _to_quat_scale(angles, seq):
    """sum_k |q_0| x .. scale_k .. x |q_2| (Hamilton products of the magnitudes; first order, as for
    euler.to_matrix: the product of the three scales multiplied the argument shares together)."""
    fs = rotation_factors(angles, seq)
    S = [_axis_quat_scale(ax, t) for ax, t in fs]
    A = [[abs(x) for x in _axis_quat(ax, t)] for ax, t in fs]
    def factor(k, j):
        return S[j] if j == k else A[j]

    terms = [mul_scale(mul_scale(factor(k, 0), factor(k, 1)), factor(k, 2)) for k in range(3)]
    return [sum(t[i] for t in terms) for i in range(4)]


# --- rotation -> angles (exact) -------------------------------------------------------------------

def _intrinsic_angles(P, i, j, k3, zero_first, lock_below=0):
    """Angles (a, b, c) of the intrinsic sequence (i, j, k3) of the rotation P (mpf, exactly
    orthonormal), and the lock measure s (|cos b| Tait-Bryan, |sin b| proper Euler).

    With k the axis not in {i, j} and eps = +1 when (i, j, k) is cyclic, -1 otherwise:
      Tait-Bryan (k3 = k): P_ik = eps sin b, (P_ii, P_ij) = cos b (cos c, -eps sin c),
        (P_jk, P_kk) = cos b (-eps sin a, cos a);
      proper Euler (k3 = i): P_ii = cos b, (P_ij, P_ik) = sin b (sin c, eps cos c),
        (P_ji, P_ki) = sin b (sin a, -eps cos a).
    The middle angle is an atan2 of a hypot and an entry (never asin/acos of one entry). The third
    angle is then read from row j of R_i(-a) P = R_j(b) R_k3(c), which is row j of R_k3(c): that row,
    m = cos a P_j + eps sin a P_k, is consistent with whatever a was taken, so the rebuilt rotation is
    right even where a is ill-determined (near the lock). In the lock (s = 0): the third angle is 0
    and a = atan2(eps P_kj, P_jj) (column j of P is R_i(a) e_j there); with zero_first (used for the
    extrinsic sequences, whose third angle is the intrinsic first), a = 0 and c comes from m. In the
    lock b is the lock angle itself (+-pi/2, 0 or pi; what atan2 gives at s = 0 anyway). ``lock_below``
    takes the lock branch for every s <= lock_below (0 for the oracle; tests force impl's branch)."""
    k = 3 - i - j
    eps = 1 if (j - i) % 3 == 1 else -1
    tait = k3 != i
    if tait:
        s = MP.sqrt(P[i][i] ** 2 + P[i][j] ** 2)
        b = MP.atan2(eps * P[i][k], s)
        a_gen = MP.atan2(-eps * P[j][k], P[k][k])
    else:
        s = MP.sqrt(P[i][j] ** 2 + P[i][k] ** 2)
        b = MP.atan2(s, P[i][i])
        a_gen = MP.atan2(P[j][i], -eps * P[k][i])
    locked = s <= lock_below
    if locked:
        if tait:
            b = MP.pi / 2 if eps * P[i][k] > 0 else -MP.pi / 2
        else:
            b = MP.mpf(0) if P[i][i] > 0 else MP.pi
        a = MP.mpf(0) if zero_first else MP.atan2(eps * P[k][j], P[j][j])
    else:
        a = a_gen
    ca, sa = MP.cos(a), MP.sin(a)
    m = [ca * P[j][n] + eps * sa * P[k][n] for n in range(3)]
    c = MP.atan2(eps * m[i], m[j]) if tait else MP.atan2(-eps * m[k], m[j])
    if locked and not zero_first:
        c = MP.mpf(0)
    return [a, b, c], s


def angles_of(P, seq, lock_below=0):
    """(angles in the canonical ranges, lock measure s) of the exact rotation P for ``seq``; the lock
    branch where s <= lock_below (0: only the exact lock)."""
    i, j, k, intrinsic = axes_of(seq)
    if intrinsic:
        return _intrinsic_angles(P, i, j, k, False, lock_below)
    out, s = _intrinsic_angles(P, k, j, i, True, lock_below)
    return out[::-1], s


@functools.lru_cache(maxsize=8192)
def _from_matrix_of(key, seq, prec):  # prec: the working precision is part of the answer
    ang, s = angles_of(polar_factor([list(r) for r in key]), seq)
    return tuple(ang), s


def _key(R):
    return tuple(tuple(to_fraction(x) for x in row) for row in R)


def _from_matrix(R, seq):
    """The angles of R's orthogonal polar factor (the nearest rotation, as quat.from_matrix)."""
    return list(_from_matrix_of(_key(R), seq, MP.prec)[0])


def lock_measure_matrix(R, seq):
    return _from_matrix_of(_key(R), seq, MP.prec)[1]


def _angle_scale(s):
    """[1 + 1/s, 1, 1 + 1/s]: the outer angles' condition (inf at the lock), the middle one's 1."""
    k = MP.inf if s == 0 else 1 + 1 / s
    return [k, MP.mpf(1), k]


def _from_matrix_scale(R, seq):
    return _angle_scale(lock_measure_matrix(R, seq))


def quat_rotation(q):
    """The rotation matrix of q / |q| (exact, mpf): the homogeneous form, each entry over q . q."""
    w, x, y, z = [to_mp(v) for v in q]
    n = w * w + x * x + y * y + z * z
    return [[1 - 2 * (y * y + z * z) / n, 2 * (x * y - w * z) / n, 2 * (x * z + w * y) / n],
            [2 * (x * y + w * z) / n, 1 - 2 * (x * x + z * z) / n, 2 * (y * z - w * x) / n],
            [2 * (x * z - w * y) / n, 2 * (y * z + w * x) / n, 1 - 2 * (x * x + y * y) / n]]


@functools.lru_cache(maxsize=8192)
def _from_quat_of(key, seq, prec):
    ang, s = angles_of(quat_rotation(list(key)), seq)
    return tuple(ang), s


def _from_quat(q, seq):
    return list(_from_quat_of(tuple(to_fraction(x) for x in q), seq, MP.prec)[0])


def lock_measure_quat(q, seq):
    return _from_quat_of(tuple(to_fraction(x) for x in q), seq, MP.prec)[1]


def _from_quat_scale(q, seq):
    return _angle_scale(lock_measure_quat(q, seq))


def lock_sign(seq, b):
    """sigma with to_matrix(a + t, b, c - sigma t) = to_matrix(a, b, c) at a lock b (sigma = +-1):
    found on the exact oracle at the exact lock angle (b = +-pi/2 Tait-Bryan, 0 or pi proper), where
    the difference vanishes to the working precision (checked: tests/test_euler.py)."""
    a, c, t = MP.mpf(1) / 3, MP.mpf(-2) / 7, MP.mpf(1) / 2
    base = to_matrix([a, b, c], seq)
    for sigma in (1, -1):
        moved = to_matrix([a + t, b, c - sigma * t], seq)
        if max(abs(x - y) for r1, r2 in zip(base, moved) for x, y in zip(r1, r2)) < MP.mpf(2) ** -150:
            return sigma
    raise AssertionError(f"{seq}: {b} is no lock angle")


def lock_angles(seq):
    """The exact middle angles of the lock."""
    return (MP.pi / 2, -MP.pi / 2) if is_tait_bryan(seq) else (MP.mpf(0), MP.pi)


def canonical(angles, seq, dtype) -> str:
    """'' if the float angles lie in the canonical ranges for ``dtype``, else what is wrong."""
    import numpy as np

    pi_f = float(np.asarray(np.pi, dtype=dtype))
    half_f = float(np.asarray(np.pi / 2, dtype=dtype))
    a, b, c = [float(x) for x in angles]
    # -0.0 is 0 (in [0, pi]); -fl(pi) is excluded (RANGES): a library whose range is [-pi, pi] fails
    # the canonical range there, a documented difference where its docs say so
    for name, v in (("first", a), ("third", c)):
        if not -pi_f < v <= pi_f:
            return f"{name} angle {v!r} not in (-pi, pi]"
    if is_tait_bryan(seq):
        if not -half_f <= b <= half_f:
            return f"middle angle {b!r} not in [-pi/2, pi/2]"
    elif not 0 <= b <= pi_f:
        return f"middle angle {b!r} not in [0, pi]"
    return ""


# --- the seed's formulas, as it writes them (the errata) -------------------------------------------

def seed_matrix_xyz(angles):
    """The seed's 'R_x . R_y . R_z' with its matrices: [[1, 0, 0], [0, c, s], [0, -s, c]], ... (each the
    transpose of chapter 4's), and its product as printed."""
    x, y, z = [to_mp(v) for v in angles]
    cx, sx, cy, sy, cz, sz = MP.cos(x), MP.sin(x), MP.cos(y), MP.sin(y), MP.cos(z), MP.sin(z)
    factors = ([[1, 0, 0], [0, cx, sx], [0, -sx, cx]], [[cy, 0, -sy], [0, 1, 0], [sy, 0, cy]],
               [[cz, sz, 0], [-sz, cz, 0], [0, 0, 1]])
    printed = [[cy * cz, cy * sz, -sy],
               [sx * sy * cz - cx * sz, sx * sy * sz + cx * cz, sx * cy],
               [cx * sy * cz + sx * sz, cx * sy * sz - sx * cz, cx * cy]]
    return factors, printed


def seed_moving_axes(alpha, beta, gamma):
    """The seed's two expansions, as printed, for the x-y-z axes:
    (R_x(a) R_y(b) R_x(a) R_x(-a), R_x(a) R_y(b) R_z(g) R_y(-a) R_x(-b) R_y(b) R_x(a))."""
    R = rotation3
    one = matmul(matmul(matmul(R("x", alpha), R("y", beta)), R("x", alpha)), R("x", -to_mp(alpha)))
    two = R("x", alpha)
    for ax, t in (("y", beta), ("z", gamma), ("y", -to_mp(alpha)), ("x", -to_mp(beta)), ("y", beta), ("x", alpha)):
        two = matmul(two, R(ax, t))
    return one, two


def degrees(*d):
    return [MP.radians(MP.mpf(x)) for x in d]


# The seed's interpolation example, fixed x-y-z, in degrees
INTERP_START, INTERP_END = (0, 90, 0), (90, 45, 90)
INTERP_LERP = (45, 67.5, 45)  # the seed's "interpolate directly, get (45, 67.5, 45)"
INTERP_SEED_TEXT = (90, 22.5, 90)  # the seed's text: "Desired result is (90, 22.5, 90)"
INTERP_MIDPOINT = (90, 67.5, 90)  # the seed's figure, "(90, 67.5, 90) Desired interpolation": right


# --- the records ------------------------------------------------------------------------------------

SEQ_ARG = Arg("seq", (), "choice", SEQ_RULE, choices=SEQUENCES)
ANGLES_ARG = Arg("angles", (3,), "euler_angles", "any finite angles, in radians (a, b, c) in the order of seq")
LOCK_NOTE = (f"In gimbal lock (computed |cos b| (Tait-Bryan) or |sin b| (proper) <= {LOCK_TOL} u: rounding "
             "noise) the third angle is 0, the middle angle the lock angle (+-pi/2, or 0 or pi, rounded) and the "
             "first carries the turn about the aligned axis; the exact lock reading is a turn by the exact s "
             "(below (LOCK_TOL + 15) u) from the rotation, and the answer rebuilds it within 49u (GEO_WHY).")

def _general_rotation_examples():
    """The seed's General Rotation About the Origin, R_z(theta_z) R_y(theta_y) R_x(theta_x), at exact binary
    angles: fixed 'xyz' (tx, ty, tz) and Euler 'ZYX' (tz, ty, tx)."""
    tx, ty, tz = 0.5, 0.25, -0.75
    want = matmul(matmul(rotation3("z", tz), rotation3("y", ty)), rotation3("x", tx))
    src = ("seed, General Rotation About the Origin: R(theta) = R_z(theta_z) R_y(theta_y) R_x(theta_x) is fixed "
           "'xyz' (tx, ty, tz) = Euler 'ZYX' (tz, ty, tx) (erratum seed-general-rotation-naming)")
    return (Example({"angles": [tx, ty, tz], "seq": "xyz"}, want, src),
            Example({"angles": [tz, ty, tx], "seq": "ZYX"}, want, src))


GENERAL_ROTATION_EXAMPLES = _general_rotation_examples()

TO_MATRIX_WHY = ("impl multiplies chapter 4's three elementary rotations (cos and sin within an ulp each with "
                 "the backward-stable share |angle| |R'| u: |R_k hat - R_k| <= 2u S_k entrywise, S_k = |R_k| + "
                 "|angle_k| |R_k'|) in the order of the product, by two 3x3 products. First order: "
                 "sum_k 2u |R_0| .. S_k .. |R_2| (the scale: one factor's S_k at a time; the product S_0 S_1 S_2 "
                 "would multiply the argument shares), and each product's dot products (three terms) gamma_3 ~ "
                 "3u of |A||B|: 6u |R_0||R_1||R_2| more, <= 2u of the scale. c = 13 covers 12u with room for "
                 "second-order terms, and the few underflowing products (eta / 2 each, weighted by entries <= 1). "
                 "Capped where u |t| nears 1 by "
                 "each factor's error bounded by its own range (_to_matrix_cap), or the entry's range (spec.formula."
                 "range_cap: a unit answer is off by at most 1 + |exact_i|)")

register(Formula(
    id="euler.to_matrix",
    title="The rotation matrix of three fixed or Euler angles, in any of the 24 conventions",
    chapter=6,
    section=SEC_MATRIX,
    statement=r"\text{'XYZ'}(a, b, c) = \mathbf{R}_x(a)\mathbf{R}_y(b)\mathbf{R}_z(c),\quad "
              r"\text{'xyz'}(a, b, c) = \mathbf{R}_z(c)\mathbf{R}_y(b)\mathbf{R}_x(a)",
    inputs=(ANGLES_ARG, SEQ_ARG),
    output=Output("R", (3, 3), "rotation"),
    oracle=to_matrix,
    tolerance=Tolerance(
        c=TO_MATRIX_C,
        condition=r"kappa_{ij} = (\sum_k |R_0| .. S_k .. |R_2|)_{ij} / |R_{ij}|, S_k = |R_k| + |angle_k| |R_k'| "
                  r"(chapter 4's elementary scales, one at a time, in the product's order)",
        why=TO_MATRIX_WHY,
        scale=_to_matrix_scale,
        cap=_to_matrix_cap,
        cap_rounding=True,
    ),
    conventions=(EULER_CONVENTION, C.COLUMN_VECTORS, C.RADIANS, C.ACTIVE_RIGHT_HAND),
    bad_input=(("seq", SEQ_RULE),),
    examples=tuple(Example({"angles": [0, 0, 0], "seq": s}, [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                           "seed: zero angles are no rotation, in every one of the 12 sequences, fixed or Euler")
                   for s in SEQUENCES) + GENERAL_ROTATION_EXAMPLES,
    errata=(
        Erratum(
            key="seed-general-rotation-naming",
            seed_says="General Rotation About the Origin: R(theta) = R_z(theta_z) R_y(theta_y) R_x(theta_x); "
                      "theta_x theta_y theta_z are called the Euler angles",
            correct="the product is right, the name clashes with the seed's own later 'Euler angles rotate about "
                    "moving axes': R_z(tz) R_y(ty) R_x(tx) is fixed angles, extrinsic 'xyz' with (tx, ty, tz) (x "
                    "applied first, about the world axes), which equals Euler (intrinsic) 'ZYX' with the angles "
                    "reversed: to_matrix([tx, ty, tz], 'xyz') = R_z R_y R_x = to_matrix([tz, ty, tx], 'ZYX'). "
                    "As Euler angles in the seed's later sense (intrinsic 'XYZ' with (tx, ty, tz)) it would be "
                    "R_x(tx) R_y(ty) R_z(tz), another rotation",
            why="a naming clash, exactly on the oracle (tests/test_euler.py) and by euler.to_matrix:seed_examples "
                "(two examples: 'xyz' (0.5, 0.25, -0.75) and 'ZYX' (-0.75, 0.25, 0.5), both R_z(-0.75) R_y(0.25) "
                "R_x(0.5)); the literal reading (Euler angles theta_x theta_y theta_z as the product R_z R_y R_x, "
                "so intrinsic sequences multiplied as the fixed-axis ones) fails accuracy, seed_examples and "
                "reversal",
            literal="euler_to_matrix_seed_general_rotation",
        ),
        Erratum(
            key="seed-euler-matrix-transposed",
            seed_says="Euler Angles to Matrix Conversion: R_x . R_y . R_z = [[1, 0, 0], [0, c_x, s_x], [0, -s_x, c_x]] "
                      ". [[c_y, 0, -s_y], [0, 1, 0], [s_y, 0, c_y]] . [[c_z, s_z, 0], [-s_z, c_z, 0], [0, 0, 1]] = "
                      "[[c_y c_z, c_y s_z, -s_y], [s_x s_y c_z - c_x s_z, s_x s_y s_z + c_x c_z, s_x c_y], "
                      "[c_x s_y c_z + s_x s_z, c_x s_y s_z - s_x c_z, c_x c_y]]",
            correct="with chapter 4's (active, column-vector) R_x, R_y, R_z, R_x(a) R_y(b) R_z(c) = [[c_y c_z, "
                    "-c_y s_z, s_y], [c_x s_z + s_x s_y c_z, c_x c_z - s_x s_y s_z, -s_x c_y], [s_x s_z - c_x s_y "
                    "c_z, s_x c_z + c_x s_y s_z, c_x c_y]] (intrinsic 'XYZ' = extrinsic 'zyx'). The seed's factors "
                    "are the transposes R_x(-a), R_y(-b), R_z(-c) (row vectors, or passive); its product is "
                    "consistent with them (checked entry by entry, exactly: tests/test_euler.py) and equals "
                    "(R_z(c) R_y(b) R_x(a))^T: the inverse of extrinsic 'xyz', not 'XYZ'",
            why="for (a, b, c) = (0, 0, t) the seed's entry (0, 1) is +sin t where R_z(t) has -sin t: it turns "
                "e_x towards -e_y, against the right-hand rule of the seed's own chapter-4 matrices. "
                "euler.to_matrix:accuracy and euler.to_matrix:elementary_product fail the literal transcription",
            literal="euler_to_matrix_seed_transposed",
        ),
        Erratum(
            key="seed-moving-axes-expansion",
            seed_says="R_y'(b) R_x(a) = R_x(a) R_y(b) R_x(a) R_x(-a) = R_x(a) R_y(b); R_z''(g) R_y'(b) R_x(a) = "
                      "R_x(a) R_y(b) R_z(g) R_y(-a) R_x(-b) R_y(b) R_x(a) = R_x(a) R_y(b) R_z(g)",
            correct="the moved axes give R_y'(b) = R_x(a) R_y(b) R_x(-a) and R_z''(g) = (R_x(a) R_y(b)) R_z(g) "
                    "(R_x(a) R_y(b))^-1 = R_x(a) R_y(b) R_z(g) R_y(-b) R_x(-a), so R_y'(b) R_x(a) = R_x(a) R_y(b) "
                    "R_x(-a) R_x(a) and R_z''(g) R_y'(b) R_x(a) = R_x(a) R_y(b) R_z(g) R_y(-b) R_x(-a) R_x(a) R_y(b), "
                    "which telescope to the fixed-axis products. The conclusions are right",
            why="the first middle term has R_x(a) R_x(-a) where R_x(-a) R_x(a) belongs (equal only because both "
                "are I: the conjugation is written backwards); the second swaps a and b in the inverse, R_y(-a) "
                "R_x(-b), and reverses its last two factors: R_y(-a) R_x(-b) R_y(b) R_x(a) != I, and the printed "
                "middle expression differs from R_x(a) R_y(b) R_z(g) by up to ~1 per entry for (a, b, g) = (-60, "
                "30, 45) degrees (tests/test_euler.py). An intrinsic to_matrix built on it fails "
                "euler.to_matrix:accuracy and euler.to_matrix:reversal",
            literal="euler_to_matrix_seed_moving_axes",
        ),
        Erratum(
            key="seed-interpolation-midpoint",
            seed_says="Halfway between (0, 90, 0) & (90, 45, 90): interpolate directly, get (45, 67.5, 45); "
                      "Desired result is (90, 22.5, 90) (the figure beside it says '(90, 67.5, 90) Desired "
                      "interpolation')",
            correct="fixed x-y-z, degrees: the rotation halfway along the geodesic (45 degrees about the world x "
                    "axis from start to end) is (90, 67.5, 90), 22.5 degrees from either end, as the figure says; "
                    "(90, 22.5, 90) is 67.5 degrees from the start and 45 from the midpoint. The direct "
                    "interpolation (45, 67.5, 45) is 17.1 degrees off the midpoint (the seed's point stands)",
            why="exactly, on the oracle (tests/test_euler.py), and on every target by "
                "euler.to_matrix:interpolation",
        ),
        Erratum(
            key="seed-repeated-axis-wording",
            seed_says="Many possible orderings: x-y-z, x-y-x, y-x-z - as long as axis does immediately follow "
                      "itself such as x-x-y",
            correct="as long as no axis immediately follows itself: x-x-y is not a sequence (R_x(a) R_x(b) = "
                    "R_x(a + b) loses a degree of freedom); impl rejects it naming seq",
            why="a word is missing; tests/test_euler.py shows 'xxy' and 'XXY' rejected",
        ),
    ),
    notes="Not clamped or reduced: any finite angles, including huge ones (whose rounding the bound admits "
          "through chapter 4's backward-stable scale). The reversal law (intrinsic s (a, b, c) = extrinsic "
          "reversed(s) (c, b, a)) is exact in the oracle and holds bit for bit in impl, which computes both as "
          "the same product. Seed example: z-x-z Euler (-60, 30, 45) = z-x-z fixed (45, 30, -60) degrees "
          "(euler.to_matrix:reversal's fixed case). Gimbal lock: at b = +-pi/2 (Tait-Bryan) or 0, pi (proper) "
          "the map angles -> R has rank 2: (a + t, b, c - sigma t) gives the same matrix (lock_sign gives "
          "sigma; euler.to_matrix:gimbal_lock). Gradients: smooth everywhere (products of cos and sin).",
))

TO_QUAT_WHY = ("impl forms the three half-angle quaternions [cos(t/2), sin(t/2) e_axis] (quat.from_axis_angle's "
               "analysis: within 3u of its scale per component) and multiplies them in the product's order with "
               "Hamilton's product. First order 3u of T = sum_k |q_0| x .. scale_k .. x |q_2| (one factor's "
               "scale at a time, _mul_scale twice; T >= 3 |q_0| x |q_1| x |q_2|); "
               "the first product of two axis quaternions has one nonzero "
               "term per component (exact but for one rounding, u), the second two (gamma_2, 2u): 12u, c = 13. "
               "Capped at the range where u |t| nears 1 "
               "(spec.formula.range_cap: a unit answer is off by at most 1 + |exact_i|)")

register(Formula(
    id="euler.to_quat",
    title="The unit quaternion of three fixed or Euler angles: the product of the three axis quaternions",
    chapter=6,
    section=SEC_EULER,
    statement=r"\text{'XYZ'}(a, b, c) = q_x(a) q_y(b) q_z(c),\ \text{'xyz'}(a, b, c) = q_z(c) q_y(b) q_x(a),\ "
              r"q_n(t) = [\cos\tfrac{t}{2}, \sin\tfrac{t}{2}\,\mathbf{e}_n]",
    inputs=(ANGLES_ARG, SEQ_ARG),
    output=Output("q", (4,), "quaternion"),
    oracle=_to_quat,
    tolerance=Tolerance(
        c=13.0,
        condition=r"kappa_i = T_i / |q_i|, T = \sum_k the Hamilton product (every term added) of the three "
                  r"half-angle quaternions' magnitudes with the k-th one's scale (|c| + h|s|, |s| + h|c|)",
        why=TO_QUAT_WHY,
        scale=_to_quat_scale,
        cap=lambda **ex: range_cap(_to_quat(**ex)),
    ),
    conventions=(EULER_CONVENTION, QUAT_CONVENTION, C.RADIANS, C.ACTIVE_RIGHT_HAND),
    bad_input=(("seq", SEQ_RULE),),
    examples=tuple(Example({"angles": [0, 0, 0], "seq": s}, [1, 0, 0, 0], "zero angles: the identity quaternion 1")
                   for s in SEQUENCES),
    notes="The sign is that of the plain product (not made canonical: angles (a, b, c) and (a + 2 pi, b, c) "
          "give q and -q, the same rotation); the output is a function of the angles and is compared "
          "componentwise. quat.to_matrix(to_quat(a)) = to_matrix(a) (euler.to_quat:matches_matrix) and "
          "quat.from_matrix(to_matrix(a)) = +-to_quat(a) (euler.to_quat:from_matrix_commutes).",
))

FROM_WHY = ("Per angle, absolute. The matrix read: quat.from_matrix's Newton-Schulz step P = R (3I - R^T R) / 2 "
            "(its residual F from the exact polar factor Q: |F_ij| <= 6.6u, quat.from_matrix's analysis), or "
            "for euler.from_quat the homogeneous R(q) / (q . q) (to_matrix's 3u of a scale <= 3, and the "
            "division: |F_ij| <= 10u). The middle angle is atan2 of an entry and a hypot of two, all within "
            "|F|; a unit vector's elevation moves by at most |its perturbation|_2 <= sqrt(3) 10u, atan2 and "
            "hypot add 2u: kappa 1 and 19u; in the lock branch b is the lock angle, off the exact b by the exact "
            "s <= LOCK_TOL u + sqrt 2 x 10u (the computed s is a hypot of two entries within 10u each) plus "
            "the lock angle's rounding: 16u + 14.2u + 0.5u < 31u, so c = 32 holds there too. "
            "The first angle is atan2 of two entries of size s (|cos b| "
            "Tait-Bryan, |sin b| proper) within 10u each: sqrt(2) 10u / s + u; the third is read from the row "
            "m = cos a P_j + eps sin a P_k, consistent with the computed a, so it takes over a's error (times "
            "|sin b| <= 1) plus m's own (2 sqrt(2) 10u): scale 1 + 1/s, 14u / s + 30u < 32 (1 + 1/s) u. c = 32")
GEO_C = 100  # the rebuilt rotation's geodesic angle from the exact one, in u: see GEO_WHY
# the first angle at an exact lock (euler.*:lock_convention), in u: atan2 of column j's unit-size pair
LOCK_FIRST_C = 20
LOCK_FIRST_WHY = ("At the lock the first angle is atan2(eps P_kj, P_jj) (for the extrinsic orders, whose lock zeroes "
                  "the intrinsic first angle, atan2 of two entries of row j: the same bound), "
                  "a pair of size sqrt(1 - P_ij^2) ~ 1 whose "
                  "entries are within 10u each of the exact rotation's: it turns by at most sqrt 2 x 10u, and "
                  "atan2 rounds an angle <= pi by <= 4u: 18.2u, LOCK_FIRST_C = 20 (against the exact rotation's "
                  "lock reading, spec.euler.angles_of with lock_below = its s, s <= u)")
GEO_WHY = ("The rebuilt rotation R' = R_i(a') R_j(b') R_k3(c') (exact, from the computed angles) against the exact "
           "rotation Q = R_i(a) R_j(b) R_k3(c), where the matrix read P is within |F_mn| <= 10u of Q entrywise (F as "
           "above); e = sqrt 2 x 10u = 14.2u bounds the perturbation of any pair of entries. General branch "
           "(computed s > LOCK_TOL u): with a' = a + delta, and c* the third angle read exactly from Q's row m "
           "for the computed a', d(R', Q) <= |b' - b| + |c' - c*| + rho, rho = d(R_i(a') R_j(b) R_k3(c*), Q): "
           "(i) b' is within |F_i|_2 + 3u <= 21u (atan2, hypot and its sum of squares: three roundings); (ii) c' "
           "is atan2 of m's two in-plane components, a pair of size ~1 within |F_j|_2 + |F_k|_2 + 8u <= 43u of "
           "Q's (cos and sin of a', two products and a sum per component, sqrt 2 for the row); (iii) rho is the "
           "turn c* cannot take back: |delta| s to first order and at most 2 s for any delta (both measured on "
           "the oracle, tests/test_euler.py). a' is atan2 of a pair of size s within e, so where e < s, "
           "|delta| <= asin(e / s) and rho <= (pi / 2) e, and where e >= s, rho <= 2 s <= 2 e; atan2's own "
           "rounding (<= 4u of an angle <= pi) adds 4u s: rho <= 2 e + 4u = 33u. 21 + 43 + 33 = 97u. Lock "
           "branch (computed s <= LOCK_TOL u: third angle 0, middle the lock angle, first from column j): the "
           "exact lock reading of Q is a turn by the exact s from Q (to first order exactly s; measured ratio "
           "1.00, tests/test_euler.py: with b taken as atan2 instead of the lock angle it would be 2 s), and "
           "s <= LOCK_TOL u + e = 30.2u (the computed s is a hypot of two entries within e); the first angle "
           "adds e + 4u = 18.2u (LOCK_FIRST_WHY) and the rounded lock angle 0.5u: 49u. GEO_C = 100, the larger "
           "of 97 and 49. (Earlier: 64, summed wrongly; then 96 = 30 + 21 + 43 'whatever a was taken', which "
           "left out rho and the lock's own error, 2 s with b from atan2: 32u measured at s = 16u; the profiles "
           "then drew no input within 2^-52 of a lock but the exact ones, so their worst, 22u, hid it.) Near-lock "
           "inputs at the lock +- k u, k = 1 .. 2 ANGLE_BAND, are now drawn by every rotation/quaternion "
           "strategy of properties/euler.py and properties/euler_from.py")


FROM_NOTES = ("The answer is a set near and at the gimbal lock: the laws compare the rebuilt rotation (geodesic "
              f"angle within {GEO_C} u, computed stably as 2 asin(|R_a - R_b|_F / (2 sqrt 2))) everywhere, the "
              "middle angle everywhere, and the outer angles where the exact lock measure s exceeds "
              f"{ANGLE_BAND} u (ANGLE_BAND), modulo 2 pi. " + LOCK_NOTE + " Gradients (jax, torch): finite and "
              "the derivative of the formula away from the lock (large, ~1/s, near it). At the lock the "
              "derivative does not exist; impl returns a finite value, the derivative of the lock branch: "
              "the first angle's is that of atan2 of column j (of the matrix read: for from_quat through "
              "R(q) / (q . q)), the middle and third angles' are 0 (constants there: the lock angle and 0; the "
              "hypot's sqrt is guarded at exactly 0, where its gradient is taken as 0, never NaN); the unused "
              "branches are fed safe values, so no NaN leaks through where(). Tested in tests/test_euler.py "
              "(from_matrix and from_quat; to_matrix and to_quat everywhere), on jax and torch alike. "
              "The rotation bound: " + GEO_WHY[0].lower() + GEO_WHY[1:] + ".")

register(Formula(
    id="euler.from_matrix",
    title="The fixed or Euler angles of a rotation matrix, in the canonical ranges (a set in gimbal lock)",
    chapter=6,
    section=SEC_EULER,
    statement=r"\text{'XYZ'}: b = \operatorname{atan2}(R_{02}, \sqrt{R_{00}^2 + R_{01}^2}),\ a = \operatorname{atan2}"
              r"(-R_{12}, R_{22}),\ c \text{ from row } y \text{ of } \mathbf{R}_x(-a)\mathbf{R} = \mathbf{R}_y(b)"
              r"\mathbf{R}_z(c);\ \text{the other 23 alike}",
    inputs=(Arg("R", (3, 3), "rotation", ROTATION_RULE), SEQ_ARG),
    output=Output("angles", (3,), "euler_set"),
    oracle=_from_matrix,
    tolerance=Tolerance(
        c=32.0,
        condition="kappa = 1 + 1/s for the outer angles (s = |cos b| Tait-Bryan, |sin b| proper Euler: infinite "
                  "at the lock), 1 for the middle angle; absolute",
        why="The oracle: the angles of R's orthogonal polar factor (the nearest rotation, exactly: Newton-Schulz "
            "at 200 bits, as quat.from_matrix), by the same formulas in exact arithmetic. " + FROM_WHY,
        scale=_from_matrix_scale,
    ),
    conventions=(EULER_CONVENTION, RANGES, C.COLUMN_VECTORS, C.RADIANS),
    dtype_domain=lambda dtype: (lambda R, seq: from_matrix_domain(dtype)(R)),
    bad_input=(("R", ROTATION_RULE), ("seq", SEQ_RULE)),
    notes="Not in the seed (Euler Angle Concatenation: 'extract euler angles from resulting matrix'). "
          "R is checked like quat.from_matrix checks it: orthonormal within ORTHO_TOL u, det +1; "
          "non-orthonormal and det -1 matrices raise naming R. " + FROM_NOTES,
))


def _from_quat_domain(dtype):
    from .planes import is_unit

    u = unit_roundoff(dtype)
    return lambda q, seq: is_unit(q, u)


register(Formula(
    id="euler.from_quat",
    title="The fixed or Euler angles of a unit quaternion, in the canonical ranges (a set in gimbal lock)",
    chapter=6,
    section=SEC_EULER,
    statement=r"\text{angles of } \mathbf{R}(q) / (q \cdot q) \text{ (homogeneous), as euler.from\_matrix}",
    inputs=(Arg("q", (4,), "unit_quaternion", f"unit: |(|q| - 1)| <= {C.UNIT_TOL} u"), SEQ_ARG),
    output=Output("angles", (3,), "euler_set"),
    oracle=_from_quat,
    tolerance=Tolerance(
        c=32.0,
        condition="kappa = 1 + 1/s for the outer angles (s = |cos b| Tait-Bryan, |sin b| proper Euler), 1 for "
                  "the middle angle; absolute",
        why="The oracle: the angles of the rotation of q / |q| (q and -q give the same angles). " + FROM_WHY,
        scale=_from_quat_scale,
    ),
    conventions=(EULER_CONVENTION, RANGES, QUAT_CONVENTION, C.RADIANS),
    dtype_domain=_from_quat_domain,
    bad_input=(("q", unit_rule("q")), ("seq", SEQ_RULE)),
    notes="q must be unit by chapter 8's rule (|q . q - 1| <= QUAT_UNIT_CHECK u, computed; never normalised: "
          "a zero or non-unit q raises naming q). impl builds the homogeneous matrix R(q) / (q . q), the "
          "rotation of q / |q| exactly (so its gradient is the oracle's, tangent to the sphere), then extracts "
          "as from_matrix. " + FROM_NOTES,
))


require_finite(6)
