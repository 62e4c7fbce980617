"""Chapter 5 of the seed: projections and the display pipeline. The seed's perspective and
parallel projections onto the plane z = d (and their 4x4 matrices), then the pipeline as the
graphics APIs build it: the view transform (gluLookAt), the projection matrices (glFrustum,
gluPerspective, glOrtho, and the [0, 1]-depth alternatives of Direct3D/Vulkan/glm's *_ZO), the
viewport transform (glViewport with glDepthRange(0, 1)) and the pixel that contains a point.

Conventions. The seed's own picture (COP at the origin, PP the plane z = d, in practice d > 0:
the camera looks along +z) is kept for the ``project.*`` IDs, whose formulas are the seed's. The
pipeline IDs (``view.*``) use OpenGL's eye space, which the seed itself cites ("OpenGL: looking
towards negative z axis"): right-handed, the eye at the origin looking down -z with y up; clip
coordinates are [X, Y, Z, W] with W = -z_eye for perspective; NDC = clip / W in [-1, 1]^3 (depth
[-1, 1]: OpenGL; the named alternative [0, 1]: Direct3D, Vulkan, glm's *_ZO functions, the
``_zo`` IDs). Matrices act on column vectors (p' = M p) and are returned as 4x4 arrays indexed
[row, column], i.e. the transpose of OpenGL's column-major memory layout."""
from __future__ import annotations

from fractions import Fraction

from . import conventions as C
from .exact import MP, fmt, to_fraction, to_mp, unit_roundoff, vcross, vdot, vnorm, vsub
from .formula import Arg, Erratum, Formula, Output, Tolerance, register, require_finite

SEC_DERIV = "Derivation of the equations: perspective and parallel projection onto the plane z = d"
SEC_PERSP_M = "Camera space -> Image space transformation (the perspective matrix)"
SEC_PAR_M = "Camera space -> Image space transformation: is there any matrix for parallel projection?"
SEC_MODELVIEW = "Modelview transform: eye space, OpenGL looking towards negative z axis"
SEC_PROJ_T = "Projection Transform: the viewing frustum becomes a rectangular solid (cuboid)"
SEC_SCREEN = "Screen Space: Image space -> Screen space"

SEED_CAMERA = ("the seed's projection picture: COP at the origin, plane of projection z = d "
               "(d > 0 in the seed's figure: the camera looks along +z)")
OPENGL_EYE = ("eye space (OpenGL, the spec's choice): right-handed, eye at the origin looking down -z, "
              "y up; the alternative, looking down +z, is the seed's own picture and Direct3D's "
              "left-handed view space")
NDC_GL = ("NDC = clip / W, in [-1, 1]^3 (OpenGL depth range [-1, 1], the spec's choice); the named "
          "alternative is depth in [0, 1] (Direct3D, Vulkan, glm *_ZO): the _zo IDs")
ROW_COL = "4x4 matrices indexed [row, column] for column vectors (the transpose of OpenGL's memory layout)"

ABS = abs


def _abs4(M):
    return [[ABS(x) for x in row] for row in M]


# --- the seed's projections onto z = d ---------------------------------------------------------

def _persp(A, d):
    x, y, z = A
    return [x * d / z, y * d / z, d]


register(Formula(
    id="project.perspective",
    title="Perspective projection onto the plane z = d, COP at the origin: A' = [x d/z, y d/z, d]",
    chapter=5,
    section=SEC_DERIV,
    statement=r"P(t) = t A,\ t = d/z:\quad A' = [x', y', d],\ x' = x\,d/z,\ y' = y\,d/z",
    inputs=(Arg("A", (3,), "point", "z != 0 (not in the plane z = 0 of the COP)"),
            Arg("d", (), "distance", "d != 0 (the plane of projection does not pass through the COP)")),
    output=Output("A_proj", (3,), "point"),
    oracle=_persp,
    tolerance=Tolerance(
        c=3.0,
        condition="kappa = 1 per component (a product and a quotient: relative perturbations of x, "
                  "d, z by u move x d / z by at most 3u relative)",
        why="impl splits x, d, z exactly into mantissas in [1, 2) and powers of two, forms "
            "(m_x m_d) / m_z (two roundings, 2u + u^2, and no overflow or underflow possible) and "
            "applies the power of two 2^(e_x + e_d - e_z) as three exact factors of which only the "
            "last may round, into the subnormal range (half an eta). So the answer is right wherever "
            "it is representable, even where x d or d / z alone would overflow or underflow. "
            "The third component is d itself, exact",
        scale=lambda A, d: [ABS(v) for v in _persp(A, d)],
    ),
    conventions=(C.COLUMN_VECTORS, SEED_CAMERA),
    domain=lambda A, d: A[2] != 0 and d != 0,
    bad_input=(("A", "must not lie in the plane z = 0 of the COP (the line through the COP and A is "
                     "parallel to the plane of projection)"),
               ("d", "must be nonzero (a plane of projection through the COP maps every point to it)")),
    errata=(
        Erratum(
            key="seed-perspective-plane-xy",
            seed_says="for plane xy we have d = t z, i.e. t = d/z",
            correct="the plane of projection is z = d (the equation d = t z says so), not the plane xy "
                    "(z = 0): the projected point is [x d/z, y d/z, d], its third coordinate d",
            why="a ray from the COP meets the plane xy only at the COP itself (t = 0); read literally "
                "the projection would land on z = 0 and contradict the seed's own matrix result "
                "[x d/z, y d/z, d]",
            literal="perspective_onto_xy",
        ),
        Erratum(
            key="seed-perspective-looks-down-plus-z",
            seed_says="the camera is placed in [0, 0, 0] and corresponds to COP; screen is placed at "
                      "distance d and is parallel to xy (PP z = d, d > 0), and later: 'OpenGL: looking "
                      "towards negative z axis'",
            correct="a convention difference, not an error: the seed's projection looks along +z; the "
                    "spec's pipeline (view.*) uses OpenGL's eye space looking down -z, where the "
                    "plane of projection is z = -d and x' = x d / (-z). project.perspective keeps the "
                    "seed's formula for any d != 0 (d < 0 is the OpenGL picture)",
            why="mixing the two flips the image (a point in front of one camera is behind the other); "
                "view.look_at builds the -z convention, and a look-at that puts the target on +z is "
                "the seed's picture transcribed into OpenGL",
            literal="look_at_plus_z",
        ),
        Erratum(
            key="seed-vanishing-point-lines",
            seed_says="Parallel lines do not remain parallel; Lines that are not parallel to PP meet at "
                      "vanishing point",
            correct="parallel lines that are parallel to the PP (v_z = 0) do remain parallel; a FAMILY "
                    "of parallel lines with direction v, v_z != 0, meets at the vanishing point "
                    "(d v_x / v_z, d v_y / v_z). Two lines that are not parallel have different "
                    "vanishing points",
            why="x' = d (a_x + t v_x)/(a_z + t v_z) tends to d v_x / v_z as t grows, which depends on v "
                "only; for v_z = 0 the image is a_x d/a_z + t v_x d/a_z, a line with direction (v_x, v_y) "
                "whatever a is",
        ),
    ),
    notes="Points with z of the other sign than d (behind the COP) project through the COP onto the "
          "plane: the formula is the line through the COP, with no clipping. Size varies with depth: "
          "a segment at depth z is scaled by d / z (doubling z halves it). Midpoints are not "
          "preserved when the two z differ.",
))


def _persp_matrix(d):
    return [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1 / d, 0]]


register(Formula(
    id="project.perspective_matrix",
    title="The seed's perspective matrix [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1/d,0]]",
    chapter=5,
    section=SEC_PERSP_M,
    statement=r"\mathbf{M} = \begin{bmatrix} 1&0&0&0\\0&1&0&0\\0&0&1&0\\0&0&1/d&0 \end{bmatrix},\ "
              r"\mathbf{M}[x,y,z,1]^T = [x, y, z, z/d]^T \to [x d/z, y d/z, d]",
    inputs=(Arg("d", (), "distance", "d != 0"),),
    output=Output("M", (4, 4), "matrix"),
    oracle=_persp_matrix,
    tolerance=Tolerance(
        c=1.0,
        condition="kappa = 1 per entry",
        why="the entries are 0 and 1 (exact) and 1/d, one correctly rounded division (u)",
        scale=lambda d: _abs4(_persp_matrix(d)),
    ),
    conventions=(C.COLUMN_VECTORS, SEED_CAMERA, ROW_COL),
    domain=lambda d: d != 0,
    bad_input=(("d", "must be nonzero (1/d: a plane of projection through the COP)"),),
    errata=(Erratum(
        key="seed-perspective-w-not-one",
        seed_says="A' = [x', y', z', 1] = M [x, y, z, 1]^T = [x, y, z, z/d]",
        correct="M [x, y, z, 1]^T = [x, y, z, z/d]^T: homogeneous coordinates with W = z/d, not 1, so "
                "[x', y', z', 1] cannot equal it. Only after dividing by W is the point Cartesian: "
                "[x d/z, y d/z, d]",
        why="the 4th component of the product is the row [0, 0, 1/d, 0] times [x, y, z, 1], which is "
            "z/d; reading the product's first three components as the projected point forgets the "
            "perspective division, and with it the perspective",
        literal="perspective_no_division",
    ),),
    notes="Singular (rank 3): every point of a ray from the COP goes to the same image. The third "
          "row keeps z, so after the division z' = d for every point: the depth is lost "
          "(erratum seed-projection-collapses-depth on view.frustum).",
))


def _parallel(A, d):
    return [A[0], A[1], d]


EXACT_COPY = ("c = 1/2 of the answer's own magnitude: the answer is a copy of inputs, exact; half an "
              "ulp admits no other float (its neighbours are at least an ulp away, and 1/2 eta below "
              "the smallest subnormal)")

register(Formula(
    id="project.parallel",
    title="Parallel (orthographic) projection onto the plane z = d: A' = [x, y, d]",
    chapter=5,
    section=SEC_DERIV,
    statement=r"A' = [x', y', d],\quad x' = x,\ y' = y",
    inputs=(Arg("A", (3,), "point"), Arg("d", (), "distance", "any d (the plane z = d)")),
    output=Output("A_proj", (3,), "point"),
    oracle=_parallel,
    tolerance=Tolerance(c=0.5, condition="kappa = 1 (a copy)", why=EXACT_COPY,
                        scale=lambda A, d: [ABS(v) for v in _parallel(A, d)]),
    conventions=(C.COLUMN_VECTORS, SEED_CAMERA),
    errata=(Erratum(
        key="seed-parallel-onto-z0",
        seed_says="Let PP be the plane z = d ... Parallel projection: A' = [x, y, 0], x' = x, y' = y, we "
                  "simply 'forget' the z coordinate",
        correct="onto the plane z = d the parallel projection is A' = [x, y, d], as the seed's own "
                "parallel matrix gives ([x, y, d, 1]); [x, y, 0] is the projection onto z = 0",
        why="the derivation sets PP = z = d and A' = [x', y', d] one line earlier; the matrix "
            "[[1,0,0,0],[0,1,0,0],[0,0,0,d],[0,0,0,1]] puts d in the third row",
        literal="parallel_onto_z0",
    ),),
    notes="Size does not depend on depth, parallel lines stay parallel, midpoints are preserved "
          "(all exact: the projection copies coordinates).",
))


def _parallel_matrix(d):
    return [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, d], [0, 0, 0, 1]]


register(Formula(
    id="project.parallel_matrix",
    title="The seed's parallel projection matrix [[1,0,0,0],[0,1,0,0],[0,0,0,d],[0,0,0,1]]",
    chapter=5,
    section=SEC_PAR_M,
    statement=r"\mathbf{M} = \begin{bmatrix} 1&0&0&0\\0&1&0&0\\0&0&0&d\\0&0&0&1 \end{bmatrix},\ "
              r"\mathbf{M}[x,y,z,1]^T = [x, y, d, 1]^T",
    inputs=(Arg("d", (), "distance", "any d"),),
    output=Output("M", (4, 4), "matrix"),
    oracle=_parallel_matrix,
    tolerance=Tolerance(c=0.5, condition="kappa = 1 (a copy)", why=EXACT_COPY,
                        scale=lambda d: _abs4(_parallel_matrix(d))),
    conventions=(C.COLUMN_VECTORS, SEED_CAMERA, ROW_COL),
    notes="W stays 1: no division is needed (project.parallel).",
))


# --- view.look_at ----------------------------------------------------------------------------

def look_at_parts(eye, target, up):
    """Exact pieces: D = target - eye, |D|, c = D x up (the direction of s), |c|."""
    D = vsub(target, eye)
    L = vnorm(D)
    c = vcross(D, up)
    return D, L, c, vnorm(c)


def _look_at(eye, target, up):
    D, L, c, nc = look_at_parts(eye, target, up)
    w = vcross(c, D)  # u = s x f = (c x D) / (|c| |D|)
    s = [to_mp(x) / nc for x in c]
    u = [to_mp(x) / (nc * L) for x in w]
    f = [to_mp(x) / L for x in D]
    return [s + [-to_mp(vdot(c, eye)) / nc],
            u + [-to_mp(vdot(w, eye)) / (nc * L)],
            [-x for x in f] + [to_mp(vdot(D, eye)) / L],
            [0, 0, 0, 1]]


def look_at_angle(eye, target, up):
    """(kappa, sin phi): kappa = (|target| + |eye|)/|target - eye|, phi the angle between the view
    direction and up (exact, as mpf)."""
    D, L, c, nc = look_at_parts(eye, target, up)
    kappa = (vnorm(target) + vnorm(eye)) / L
    return kappa, nc / (L * vnorm(up))


def _look_at_scale(eye, target, up):
    # f = (T - E) / |T - E| at exact inputs: T - E is one correctly rounded subtraction per
    # component (relative error u, however T and E cancel), so f's direction has no kappa; the
    # kappa of look_at_angle is the sensitivity to inputs that already carry errors, which the
    # vectors and laws do not assume (they judge at the floats given). Issue 14 measured the
    # bound with kappa: tolerances of 8134 on entries of size <= 1, a left-handed answer passing.
    _, sn = look_at_angle(eye, target, up)
    k = 1
    e = vnorm(eye)
    m = MP.mpf
    return [[4 * k / sn] * 3 + [m(4.5) * k * e / sn],
            [m(6.5) * k / sn] * 3 + [7 * k * e / sn],
            [k] * 3 + [m(1.5) * k * e],
            [0, 0, 0, 0]]


def _look_at_eta(eye, target, up):
    k, sn = look_at_angle(eye, target, up)
    D = vsub(target, eye)
    g = 1 + k + 4 / vnorm(D)  # underflow in T - E (scaled: eta kappa; flushed: eta / |T - E|)
    e = 1 + vnorm(eye)
    return [[2 * g / sn] * 3 + [2 * g * e / sn], [3 * g / sn] * 3 + [3 * g * e / sn], [g] * 3 + [g * e],
            [1, 1, 1, 1]]


LOOK_AT_REJECT = 16  # impl rejects up where |fl(f x up')| <= 16 u |up'| (up' = up scaled exactly)
LOOK_AT_SURE = 4  # exact sin(phi) <= 4u: certainly rejected
LOOK_AT_SAFE = 32  # exact sin(phi) >= 32u: certainly accepted (the accuracy law's domain)


def look_at_domain(dtype):
    u = Fraction(unit_roundoff(dtype))

    def domain(eye, target, up):
        if eye == target or all(x == 0 for x in up):
            return False
        _, sn = look_at_angle(eye, target, up)
        return sn >= to_mp(LOOK_AT_SAFE * u)

    return domain


UP_RULE = ("must be nonzero and not parallel to target - eye (the side vector f x up has no direction): "
           "rejected where |fl(f x up)| <= 16 u |up| (certainly where sin(angle) <= 4u, never where it "
           "is >= 32u)")

register(Formula(
    id="view.look_at",
    title="View matrix world -> eye (gluLookAt): the eye at the origin looking down -z, up in the y-z plane",
    chapter=5,
    section=SEC_MODELVIEW,
    statement=r"f = \frac{T - E}{|T - E|},\ s = \frac{f \times up}{|f \times up|},\ u = s \times f,\ "
              r"V = \begin{bmatrix} s^T & -s\cdot E\\ u^T & -u\cdot E\\ -f^T & f\cdot E\\ 0 & 1 \end{bmatrix}",
    inputs=(Arg("eye", (3,), "point"), Arg("target", (3,), "point", "target != eye"),
            Arg("up", (3,), "vector", "nonzero, not parallel to target - eye")),
    output=Output("V", (4, 4), "matrix"),
    oracle=_look_at,
    tolerance=Tolerance(
        c=6.0,
        condition=r"kappa = 1 for f (T - E from exact inputs: one correctly rounded subtraction, relative "
                  r"error u, however T and E cancel; (|T| + |E|)/|T - E| would be the sensitivity to inputs "
                  r"that carry errors already), times 1/sin(phi) for s and u, phi = angle(T - E, up) (a small "
                  r"error in f turns f x up by up to that much more); the translations add |E|",
        why="f: |fl(T-E) - (T-E)| <= u|T-E| componentwise, so the direction is off by 2u, "
            "and normalising (2.5u norm + u division) adds 3.5u: theta_f <= 5.5 u, within 6 u "
            "(kappa = 1 in what follows). s = normalize(f x up'): the cross product is off by (theta_f + 4.25u)|up'| "
            "(3 sqrt(2) u of its products), its direction by twice that over |f x up'| = sin(phi)|up'|, "
            "plus 3.5u to normalise: theta_s <= 23 u kappa / sin(phi) < 6 * 4. u = s x f: theta_s + "
            "theta_f + 4.25u + theta_s theta_f < 6 * 6.5 u kappa/sin(phi). Translations -s.E, -u.E, "
            "f.E: theta |E| + gamma_3 |E|: 27, 42 and 9 u kappa |E| (/ sin(phi)) within the scales. "
            "Underflow (eta_scale): T - E is formed from T and E scaled up by 2^(2p) where both are "
            "tiny, so it is never subnormal; components whose share of the larger point is below the "
            "smallest normal add eta kappa to f's direction, a difference flushed to 0 (FTZ targets) "
            "eta / |T - E|, the products of the scaled vectors ~eta each: g = 1 + kappa + 4/|T - E| for "
            "f, twice and three times g / sin(phi) for s and u (6 g covers 3.5 eta kappa + eta; 12 g/sin "
            "covers 2(3.5 kappa + 1.7) + 1 over sin, 18 g/sin the sum for u), times (1 + |E|) for the "
            "translations",
        scale=_look_at_scale,
        eta_scale=_look_at_eta,
    ),
    conventions=(C.COLUMN_VECTORS, OPENGL_EYE, ROW_COL),
    domain=look_at_domain("float64"),
    dtype_domain=look_at_domain,
    bad_input=(("target", "must differ from eye (the view direction target - eye is the zero vector)"),
               ("up", UP_RULE)),
    notes="The rows s, u, -f are an orthonormal right-handed basis (det +1); the eye maps to the "
          "origin, the target to (0, 0, -|T - E|), up into the half-plane x = 0, y >= 0. up need "
          "not be unit or orthogonal to the view direction. Near the rejection threshold (exact "
          "sin(phi) between 4u and 32u) either answer (rejection, or the matrix) is right, and the "
          "matrix is then ill-conditioned. Where T - E overflows it is taken from halves.",
))


# --- projection matrices -------------------------------------------------------------------------

def _frustum(left, right, bottom, top, near, far, zo=False):
    rl, tb, fn = right - left, top - bottom, far - near
    if zo:
        depth = [0, 0, -far / fn, -far * near / fn]
    else:
        depth = [0, 0, -(far + near) / fn, -2 * far * near / fn]
    return [[2 * near / rl, 0, (right + left) / rl, 0],
            [0, 2 * near / tb, (top + bottom) / tb, 0],
            depth,
            [0, 0, -1, 0]]


def _frustum_scale(left, right, bottom, top, near, far, zo=False):
    M = _frustum(left, right, bottom, top, near, far, zo)
    S = _abs4(M)
    S[0][2] = (ABS(right) + ABS(left)) / ABS(right - left)
    S[1][2] = (ABS(top) + ABS(bottom)) / ABS(top - bottom)
    S[3][2] = 0
    return S


def _q_eta(entry, den, num=0):
    """eta factor of a quotient entry num/den whose operands may underflow: an absolute error eta
    in the numerator (|num| the size it is rounded at) or in the denominator moves the entry by
    eta (1 + |entry|)/|den| (only where subnormals flush: under gradual underflow a difference
    is exact), plus eta for the entry's own underflow."""
    return 1 + (ABS(num) + ABS(entry)) / ABS(den)


def _frustum_eta(left, right, bottom, top, near, far, zo=False):
    M = _frustum(left, right, bottom, top, near, far, zo)
    rl, tb, fn = right - left, top - bottom, far - near
    E = [[1] * 4 for _ in range(4)]
    E[0][0], E[0][2] = _q_eta(M[0][0], rl), _q_eta(M[0][2], rl, 1)
    E[1][1], E[1][2] = _q_eta(M[1][1], tb), _q_eta(M[1][2], tb, 1)
    E[2][2], E[2][3] = _q_eta(M[2][2], fn, 1), _q_eta(M[2][3], fn)
    return E


def _ortho_eta(left, right, bottom, top, near, far, zo=False):
    M = _ortho(left, right, bottom, top, near, far, zo)
    rl, tb, fn = right - left, top - bottom, far - near
    E = [[1] * 4 for _ in range(4)]
    E[0][0], E[0][3] = _q_eta(M[0][0], rl), _q_eta(M[0][3], rl, 1)
    E[1][1], E[1][3] = _q_eta(M[1][1], tb), _q_eta(M[1][3], tb, 1)
    E[2][2], E[2][3] = _q_eta(M[2][2], fn), _q_eta(M[2][3], fn, 1)
    return E


def _lrbt_rules():
    return (("right", "must differ from left (a frustum of zero width)"),
            ("top", "must differ from bottom (a frustum of zero height)"))


NEAR_RULE = "must be positive (the near plane lies in front of the eye, z = -near < 0)"
FAR_RULE = "must be greater than near"  # stricter than glFrustum, which accepts 0 < far < near
FRUSTUM_WHY = ("each entry is at most three correctly rounded operations on the inputs (2n/(r-l): a "
               "difference and a quotient, 2n exact; (r+l)/(r-l): sum, difference, quotient, the sum "
               "rounding at u(|r| + |l|); -(f+n)/(f-n) likewise; -2fn/(f-n) as (2n)(f/(f-n)): three): "
               "3u + 3u^2 + u^3, and an underflow of eta; c = 4 covers both. Differences and sums "
               "that overflow are taken from halves (exact at that size). eta_scale: an absolute "
               "error eta in a numerator or denominator (a difference flushed to 0 or to the smallest "
               "normal on FTZ targets; exact under gradual underflow) moves num/den by "
               "eta (|num| + |entry|)/|den|")


def _frustum_formula(fid, zo):
    depth = (r"-\frac{f}{f-n}, -\frac{fn}{f-n}" if zo else r"-\frac{f+n}{f-n}, -\frac{2fn}{f-n}")
    errata = () if zo else (Erratum(
        key="seed-projection-collapses-depth",
        seed_says="Image space: result of the projection ... Sometimes called Normalized Device "
                  "Coordinate Space (NDC); Camera space -> Image space transformation: M = [[1,0,0,0], "
                  "[0,1,0,0],[0,0,1,0],[0,0,1/d,0]] (the later slide, 'Viewing frustum becomes a "
                  "rectangular solid (cuboid)', is right, but gives no matrix)",
        correct="image space (the plane of projection, 2D) is not NDC (a 3D cube): the seed's M sends "
                "every point to z' = d after the division, so no depth is left to sort surfaces by. "
                "The projection matrix that maps the frustum onto the NDC cube keeps a pseudo-depth: "
                "glFrustum's third row [0, 0, -(f+n)/(f-n), -2fn/(f-n)] gives z_ndc from -1 (near) to "
                "+1 (far), monotone in the distance",
        why="with the third row [0, 0, 1, 0] the division by W = z/d gives z d / z = d for every "
            "point; image space on the plane z = d is 2D, NDC is the 3D cube",
        literal="frustum_seed_depth",
    ),)
    register(Formula(
        id=fid,
        title=("Perspective projection matrix of a frustum (glFrustum), NDC depth " +
               ("[0, 1] (Direct3D/Vulkan, glm frustumRH_ZO)" if zo else "[-1, 1] (OpenGL)")),
        chapter=5,
        section=SEC_PROJ_T,
        statement=(r"\begin{bmatrix} \frac{2n}{r-l}&0&\frac{r+l}{r-l}&0\\ 0&\frac{2n}{t-b}&\frac{t+b}{t-b}&0\\"
                   r" 0&0&" + depth.split(", ")[0] + "&" + depth.split(", ")[1] + r"\\ 0&0&-1&0 \end{bmatrix}"),
        inputs=(Arg("left", (), "left"), Arg("right", (), "right", "right != left"),
                Arg("bottom", (), "bottom"), Arg("top", (), "top", "top != bottom"),
                Arg("near", (), "near", "near > 0"), Arg("far", (), "far", "far > near")),
        output=Output("P", (4, 4), "matrix"),
        oracle=(lambda left, right, bottom, top, near, far: _frustum(left, right, bottom, top, near, far, zo)),
        tolerance=Tolerance(
            c=4.0,
            condition=r"kappa = 1 per entry, except (r+l)/(r-l) and (t+b)/(t-b): scale (|r| + |l|)/|r - l| "
                      r"(the sum cancels for symmetric frusta)",
            why=FRUSTUM_WHY,
            scale=(lambda left, right, bottom, top, near, far:
                   _frustum_scale(left, right, bottom, top, near, far, zo)),
            eta_scale=(lambda left, right, bottom, top, near, far:
                       _frustum_eta(left, right, bottom, top, near, far, zo)),
        ),
        conventions=(C.COLUMN_VECTORS, OPENGL_EYE, NDC_GL, ROW_COL),
        domain=lambda left, right, bottom, top, near, far: right != left and top != bottom and 0 < near < far,
        bad_input=_lrbt_rules() + (("near", NEAR_RULE), ("far", FAR_RULE)),
        errata=errata,
        notes=("The near plane z = -near maps to NDC depth " + ("0" if zo else "-1") + ", the far plane "
               "to +1, the frustum's corners to the NDC cube's, and depth is monotone in the distance. "
               "left > right or bottom > top mirror the image (allowed, as in glFrustum). " +
               ("glm's frustumRH_ZO; Direct3D's right-handed D3DXMatrixPerspectiveOffCenterRH is the "
                "same matrix." if zo else "")),
    ))


_frustum_formula("view.frustum", False)
_frustum_formula("view.frustum_zo", True)


def _perspective(fovy, aspect, near, far):
    f = MP.cot(to_mp(fovy) / 2)
    fn = far - near
    return [[f / to_mp(aspect), 0, 0, 0], [0, f, 0, 0],
            [0, 0, -(far + near) / fn, -2 * far * near / fn], [0, 0, -1, 0]]


def _perspective_scale(fovy, aspect, near, far):
    S = [[ABS(x) for x in row] for row in _perspective(fovy, aspect, near, far)]
    S[3][2] = 0
    return S


def pi_below(dtype) -> float:
    """The largest float of ``dtype`` below pi (float64's rounded pi is below pi, float32's above)."""
    import numpy as np

    if np.dtype(dtype) == np.float32:
        p32 = np.float32(np.pi)
        return float(np.nextafter(p32, np.float32(0))) if Fraction(float(p32)) > to_fraction(+MP.pi) else float(p32)
    return float(np.pi)


def _perspective_eta(fovy, aspect, near, far):
    M = _perspective(fovy, aspect, near, far)
    fn = far - near
    E = [[1] * 4 for _ in range(4)]
    # fovy/2 may underflow (flushed): cot(h) ~ 1/h moves by |cot| eta / h
    E[0][0], E[1][1] = 1 + 2 * ABS(M[0][0]) / to_mp(fovy), 1 + 2 * ABS(M[1][1]) / to_mp(fovy)
    E[2][2], E[2][3] = _q_eta(M[2][2], fn, 1), _q_eta(M[2][3], fn)
    return E


register(Formula(
    id="view.perspective",
    title="Symmetric perspective projection matrix (gluPerspective), NDC depth [-1, 1]",
    chapter=5,
    section=SEC_PROJ_T,
    statement=r"f = \cot(fovy/2):\ \begin{bmatrix} f/aspect&0&0&0\\ 0&f&0&0\\ 0&0&\frac{far+near}{near-far}&"
              r"\frac{2\,far\,near}{near-far}\\ 0&0&-1&0 \end{bmatrix}",
    inputs=(Arg("fovy", (), "fov", "0 < fovy < pi (radians)"), Arg("aspect", (), "aspect", "aspect > 0"),
            Arg("near", (), "near", "near > 0"), Arg("far", (), "far", "far > near")),
    output=Output("P", (4, 4), "matrix"),
    oracle=_perspective,
    tolerance=Tolerance(
        c=8.0,
        condition="kappa = 1 per entry: the inputs are exact, fovy/2 is exact, and tan's error is "
                  "relative to its result (a correctly rounded-ish tan; no argument reduction error "
                  "counts against the caller)",
        why="cot(fovy/2) = 1/tan(fovy/2): tan within 2 ulps (4u; glibc, SLEEF and XLA are within 1-2 "
            "ulps), one division (u), one more for f/aspect (u): 6u + O(u^2); the depth entries as "
            "view.frustum's (3u). c = 8 for the worst tan of the backends",
        scale=_perspective_scale,
        eta_scale=_perspective_eta,
    ),
    conventions=(C.COLUMN_VECTORS, C.RADIANS, OPENGL_EYE, NDC_GL, ROW_COL),
    domain=lambda fovy, aspect, near, far: 0 < fovy < to_fraction(+MP.pi) and aspect > 0 and 0 < near < far,
    bad_input=(("fovy", "must lie in (0, pi) radians (the vertical field of view)"),
               ("aspect", "must be positive (width / height)"),
               ("near", NEAR_RULE), ("far", FAR_RULE)),
    notes="Equals view.frustum(-near tan(fovy/2) aspect, near tan(fovy/2) aspect, -near tan(fovy/2), "
          "near tan(fovy/2), near, far). gluPerspective takes fovy in degrees; the spec, as glm, in "
          "radians (conventions.RADIANS).",
))


def _ortho(left, right, bottom, top, near, far, zo=False):
    rl, tb, fn = right - left, top - bottom, far - near
    depth = [0, 0, -1 / fn, -near / fn] if zo else [0, 0, -2 / fn, -(far + near) / fn]
    return [[2 / rl, 0, 0, -(right + left) / rl],
            [0, 2 / tb, 0, -(top + bottom) / tb],
            depth, [0, 0, 0, 1]]


def _ortho_scale(left, right, bottom, top, near, far, zo=False):
    S = _abs4(_ortho(left, right, bottom, top, near, far, zo))
    S[0][3] = (ABS(right) + ABS(left)) / ABS(right - left)
    S[1][3] = (ABS(top) + ABS(bottom)) / ABS(top - bottom)
    S[2][3] = (ABS(near) / ABS(far - near)) if zo else (ABS(far) + ABS(near)) / ABS(far - near)
    return S


def _ortho_formula(fid, zo):
    register(Formula(
        id=fid,
        title="Orthographic projection matrix (glOrtho), NDC depth " + ("[0, 1] (glm orthoRH_ZO)" if zo else "[-1, 1]"),
        chapter=5,
        section=SEC_PROJ_T,
        statement=(r"\begin{bmatrix} \frac{2}{r-l}&0&0&-\frac{r+l}{r-l}\\ 0&\frac{2}{t-b}&0&-\frac{t+b}{t-b}\\"
                   + (r" 0&0&-\frac{1}{f-n}&-\frac{n}{f-n}" if zo else r" 0&0&-\frac{2}{f-n}&-\frac{f+n}{f-n}")
                   + r"\\ 0&0&0&1 \end{bmatrix}"),
        inputs=(Arg("left", (), "left"), Arg("right", (), "right", "right != left"),
                Arg("bottom", (), "bottom"), Arg("top", (), "top", "top != bottom"),
                Arg("near", (), "near", "any, near != far"), Arg("far", (), "far", "far != near")),
        output=Output("P", (4, 4), "matrix"),
        oracle=lambda left, right, bottom, top, near, far: _ortho(left, right, bottom, top, near, far, zo),
        tolerance=Tolerance(
            c=4.0,
            condition=r"kappa = 1 per entry; the offsets -(r+l)/(r-l) etc. at scale (|r| + |l|)/|r - l| "
                      r"(the sum cancels for symmetric boxes)",
            why="2/(r-l): a difference and a quotient (2u); the offsets sum, difference and quotient "
                "(3u of the scale); (1 + u)^3 - 1 and an underflow (2/(r - l) is subnormal for "
                "|r - l| near the overflow threshold): c = 4. Overflowing differences from halves",
            scale=lambda left, right, bottom, top, near, far: _ortho_scale(left, right, bottom, top, near, far, zo),
            eta_scale=lambda left, right, bottom, top, near, far: _ortho_eta(left, right, bottom, top, near, far, zo),
        ),
        conventions=(C.COLUMN_VECTORS, OPENGL_EYE, NDC_GL, ROW_COL),
        domain=lambda left, right, bottom, top, near, far: right != left and top != bottom and near != far,
        bad_input=_lrbt_rules() + (("far", "must differ from near (a box of zero depth)"),),
        notes="The box [l, r] x [b, t] x [-far, -near] maps onto the NDC cube (depth " +
              ("[0, 1]" if zo else "[-1, 1]") + "); near and far may be negative (the box behind the eye). "
              "W stays 1.",
    ))


_ortho_formula("view.ortho", False)
_ortho_formula("view.ortho_zo", True)


# --- viewport and pixels ---------------------------------------------------------------------

def _viewport(ndc, x, y, width, height):
    X, Y, Z = ndc
    return [x + (X + 1) * width / 2, y + (Y + 1) * height / 2, (Z + 1) / 2]


def _viewport_scale(ndc, x, y, width, height):
    X, Y, Z = ndc
    return [ABS(x) + (ABS(X) + 1) * ABS(width) / 2, ABS(y) + (ABS(Y) + 1) * ABS(height) / 2, (ABS(Z) + 1) / 2]


def _viewport_eta(ndc, x, y, width, height):
    X, Y, Z = ndc
    return [2 + ABS(X), 2 + ABS(Y), 1]  # w/2 may underflow, then times (X + 1); the products may


SIZE_RULES = (("width", "must not be negative (glViewport)"), ("height", "must not be negative (glViewport)"))

register(Formula(
    id="view.viewport",
    title="Viewport transform NDC -> window coordinates (glViewport, glDepthRange(0, 1))",
    chapter=5,
    section=SEC_SCREEN,
    statement=r"x_w = x + (x_{ndc} + 1)\frac{w}{2},\ y_w = y + (y_{ndc} + 1)\frac{h}{2},\ z_w = \frac{z_{ndc} + 1}{2}",
    inputs=(Arg("ndc", (3,), "point", "any (the cube [-1, 1]^3 maps onto the viewport)"),
            Arg("x", (), "origin", "the viewport's lower-left corner"), Arg("y", (), "origin"),
            Arg("width", (), "size", "width >= 0"), Arg("height", (), "size", "height >= 0")),
    output=Output("window", (3,), "point"),
    oracle=_viewport,
    tolerance=Tolerance(
        c=4.0,
        condition=r"kappa_x |x_w| = |x| + (|x_{ndc}| + 1) w/2 (the sum cancels where x is negative); "
                  r"depth: (|z_{ndc}| + 1)/2",
        why="x + (X + 1)(w/2): w/2 exact, X + 1 rounds (u (|X| + 1)), the product (u), the sum (u): 3u "
            "of the scale to first order; c = 4 covers the second-order terms and w/2's underflow",
        scale=_viewport_scale,
        eta_scale=_viewport_eta,
    ),
    conventions=(C.COLUMN_VECTORS, NDC_GL, "window coordinates: origin at the viewport's lower-left "
                 "corner (OpenGL), depth range [0, 1]"),
    domain=lambda ndc, x, y, width, height: width >= 0 and height >= 0,
    bad_input=SIZE_RULES,
    errata=(Erratum(
        key="seed-camera-to-screen-heading",
        seed_says="Camera space -> screen space transformation: A' = M A^T ... = [x d/z, y d/z, d] (the "
                  "perspective matrix, under a heading that first said 'Camera space -> Image space')",
        correct="the perspective matrix and the division take camera space to image space (the plane of "
                "projection; after a projection matrix such as glFrustum's, to NDC). Screen space, with "
                "the image resolution's discrete coordinates (the seed's own definition), needs one more "
                "transform: the viewport, x_w = x + (x_ndc + 1) w/2, ..., then the pixel (view.pixel)",
        why="[x d/z, y d/z, d] is in the scene's units on the plane z = d; pixel coordinates depend on the "
            "viewport's origin and size, which the seed's matrix does not contain. The seed's last slide "
            "('Image space -> Screen space') is that missing step",
        literal="viewport_skipped",
    ),),
    notes="NDC x = -1 maps to x, +1 to x + width (the viewport's edges); the NDC centre to the "
          "viewport's centre. Window y grows upward (OpenGL); image rows that grow downward "
          "(Direct3D, most image libraries) are y' = H - y_w. Depth: NDC z in [-1, 1] (OpenGL) goes to "
          "(z + 1) / 2 in [0, 1]; after the [0, 1] depth-range matrices (view.frustum_zo, ortho_zo) NDC z "
          "is already the window depth, and this viewport would squeeze it into [0.5, 1]: take it as is.",
))


def _pixel_oracle_for(dtype):
    u = to_mp(Fraction(unit_roundoff(dtype)))
    tiny = to_mp(Fraction(2) ** fmt(dtype)[1])  # the flushing eta: the widest either-zone
    c = 4

    def oracle(ndc, x, y, width, height):
        ndc = [to_fraction(v) for v in ndc]
        x, y, width, height = (to_fraction(v) for v in (x, y, width, height))
        W = _viewport(ndc, x, y, width, height)
        S = _viewport_scale(ndc, x, y, width, height)
        H = _viewport_eta(ndc, x, y, width, height)
        out = []
        for w, s, h in zip(W[:2], S[:2], H[:2]):
            k = w.numerator // w.denominator  # floor, exactly
            tol = c * (u * to_mp(s) + tiny * to_mp(h))
            near = min(to_mp(w - k), to_mp(k + 1 - w))
            out.append(None if near <= tol else k)
        return out

    return oracle


register(Formula(
    id="view.pixel",
    title="The pixel (i, j) that contains the image of an NDC point: floor of its window coordinates",
    chapter=5,
    section=SEC_SCREEN,
    statement=r"(i, j) = (\lfloor x_w \rfloor, \lfloor y_w \rfloor):\ \text{pixel } (i, j) = [i, i+1) \times [j, j+1)",
    inputs=(Arg("ndc", (3,), "point"), Arg("x", (), "origin"), Arg("y", (), "origin"),
            Arg("width", (), "size", "width >= 0"), Arg("height", (), "size", "height >= 0")),
    output=Output("ij", (2,), "pixel"),
    oracle=_pixel_oracle_for("float64"),
    dtype_oracle=_pixel_oracle_for,
    conventions=(NDC_GL, "pixel (i, j) covers [i, i+1) x [j, j+1) in window coordinates (half-open: a "
                 "point on a boundary belongs to the pixel to its right/top); the right and top edges of "
                 "the viewport (NDC = +1) are NOT closed into the last pixel: they fall in pixel "
                 "x + width (y + height), just outside, so adjacent viewports never share a pixel"),
    domain=lambda ndc, x, y, width, height: width >= 0 and height >= 0,
    bad_input=SIZE_RULES,
    differentiable=False,
    notes="Integer-valued floats. The window point is computed as view.viewport does; where its exact "
          "value lies within that rounding bound (4 (u scale + tiny)) of a pixel boundary either "
          "neighbouring pixel is right (the oracle says None). Pixel centres are at (i + 1/2, j + 1/2).",
))


# +-inf is bad input for every float argument of the chapter (enforced by impl.core.implements)
require_finite(5)
