"""Policy-aware laws (issue 14, item 4): what a target that documents normalising or projecting its
bad input does with it.

The ``rejects`` laws stay: the spec's answer for a non-unit quaternion or a non-orthogonal matrix is
an error. A library may instead document what it does: ``Target.bad_input_policy`` declares it, per
input kind ("quaternion", "rotation matrix"), per spec ID, or per (spec ID, argument):

- "normalises": a nonzero quaternion q is read as q / |q|;
- "projects": a matrix M with det M > 0 is read as its orthogonal polar factor Q (M = Q H, H
  symmetric positive definite): the rotation nearest M in the Frobenius norm (the orthogonal
  Procrustes problem; U V^T of M's SVD);
- anything else (or nothing): no law here (the law is skipped for that target).

``<ID>:policy`` draws bad inputs of the declared kinds (quaternions with |q| from 2^-10 to 2^10, and
1 +- 2^-k near 1, in directions of every kind and with the direction perturbed; matrices with det > 0
and singular values within a factor 4 of each other: scaled rotations, rotations times I + E, general
ones), computes the declared projection P exactly (q / |q| in mpmath at 200 bits; the polar factor
by Newton's iteration X <- (X + X^-T) / 2 at 200 bits, quadratically convergent from any nonsingular
M), and judges the target's answer for the bad input against the ID's own oracle at P (its answer
set where it has one), within

    bound_i = B_i(P) + sum_k |J_ik| delta_k

B(P) is the ID's own bound at the projected input: what the operation itself may cost once it has a
unit quaternion or a rotation. The second term is the projection's rounding carried through the
operation: J = d oracle / d input at P (the oracle differenced at 200 bits with a step of 2^-100 per
input component, so exact to first order, and the radial direction, in which the formula on a
non-unit q moves, included), and delta_k the projection's own error per input component in the
working precision u (eta the dtype's smallest subnormal):

- q / |q|: |q|^2 as a sum of four squares costs gamma_4 ~ 4u relative, the square root halves it
  and adds u (3u), the division u more: 4u |P_k|. delta_k = 8 u |P_k| + 2 eta (a factor 2 for
  q * (1 / |q|), a hypot, a scaled norm).
- the polar factor: a backward stable SVD (or any polar algorithm as accurate) is exact for
  M + dM with |dM|_F <= p u |M|_F, and the polar factor's absolute condition number (Frobenius, real
  matrices) is 2 / (s_2 + s_3) <= 1 / s_3 = |M^-1|_2 (Higham, Functions of Matrices, thm 8.9); so
  |dQ|_F <= p u |M|_F |M^-1|_F + the non-orthogonality of the computed U, V (2 p u) + forming U V^T
  (3 sqrt 3 u). delta = u (p kappa + 2 p + 6) per entry with kappa = |M|_F |M^-1|_F. LAPACK states
  p(n) only as "a modestly growing function"; numpy's SVD (gesdd) projects I + (entries of 1e-14)
  with an error of 50u in an entry (kappa = 3: U and V are each undetermined there, U V^T is not), so
  p = 32. kappa <= 12 for the drawn matrices: delta <= 454 u.

A case whose first-order term is not small is not judged: sum_k |J_ik| > 100 (the projected input
within about 1/100 of a singularity of the ID: the Euler lock, the axis at angle 0, the sign choice
at a half-turn), and nor is one the domain already accepts (the accuracy law's). So the bound stays
below about 100 * 454 u: 1e-11 in float64, 2.7e-3 rad (0.16 degrees) in float32, and no projection
off by a degree passes it: a normaliser by |q|^2 gives a non-unit quaternion (impl-like strict code
raises, anything else answers for another input); w recomputed from the vector part, or rows
orthonormalised in order (Gram-Schmidt, not the polar factor) give another rotation.

The target's answer: finite, in the input's dtype, within bound_i of the nearest member of the ID's
answer set at P (quat.from_matrix: q or -q; Euler angles: the outer ones modulo 2 pi). Raising on
an input the target declares it normalises or projects is a finding (severity "raised"). A failure's
message adds a diagnosis (not a verdict): the target's answer at P rounded to the dtype, an input
inside the domain. Within the bound there, the projection is not the declared one; off there too,
the operation's own error is (at least) part of it, which the ID's accuracy law judges."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import exact as X
from cgconform.spec import transforms as T
from cgconform.spec.errors import DomainError
from cgconform.spec.exact import MP
from cgconform.spec import get

from .accuracy import ANSWER_SETS, as_mp, check_errors, component_bounds, exact_inputs, flat, flushes, in_domain, \
    oracle_of
from .law import NotJudged, OutOfDomain, Violation, dtype_of, law
from .strategies import cast, vectors

POLICIES = {"quaternion": "normalises", "rotation matrix": "projects"}  # kind -> the one policy judged here
KINDS = {"unit_quaternion": "quaternion", "rotation": "rotation matrix"}  # a spec Arg's kind -> input kind
# the IDs judged: those with a unit-quaternion or rotation-matrix input the spec checks
QUAT_IDS = ("quat.to_matrix", "quat.rotate", "rotvec.from_quat", "quat.to_axis_angle", "euler.from_quat",
            "quat.slerp", "quat.bisect", "quat.double")
MATRIX_IDS = ("quat.from_matrix", "rotvec.from_matrix", "axis_angle.from_matrix", "euler.from_matrix")
P_SVD = 32  # p(3): the SVD's backward error constant (module docstring)
CAP = 100  # sum_k |J_ik| above this: the projected input is too near a singularity of the ID to judge
STEP = MP.mpf(2) ** -100  # the oracle's difference step per input component


def declared(target, formula_id: str, arg) -> str | None:
    """The target's declared policy for ``arg`` (a spec Arg) of ``formula_id``: the most specific of
    (ID, argument), ID, input kind; None where it declares none, or one this law does not judge."""
    kind = KINDS.get(arg.kind)
    table = getattr(target, "bad_input_policy", None) or {}
    for key in ((formula_id, arg.name), formula_id, kind):
        if key in table:
            return table[key] if table[key] == POLICIES.get(kind) else None
    return None


def policy_args(formula_id: str) -> list:
    """The inputs of the ID that the spec checks to be unit quaternions or rotations."""
    f = get(formula_id)
    return [a for a in f.inputs if a.kind in KINDS and any(n == a.name for n, _ in f.bad_input)]


# --- the projections, exactly ---------------------------------------------------------------------

def _mp(x):
    return X.to_mp(X.to_fraction(x))


def normalised(q) -> list:
    """q / |q| (mpf at the oracle's precision)."""
    qm = [_mp(x) for x in q]
    n = MP.sqrt(sum((x * x for x in qm), MP.mpf(0)))
    return [x / n for x in qm]


def _det(A):
    return (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
            + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]))


def _inverse(A):
    d = _det(A)
    c = lambda i, j: (A[(i + 1) % 3][(j + 1) % 3] * A[(i + 2) % 3][(j + 2) % 3]  # noqa: E731
                      - A[(i + 1) % 3][(j + 2) % 3] * A[(i + 2) % 3][(j + 1) % 3])
    return [[c(j, i) / d for j in range(3)] for i in range(3)]  # adjugate / det


def _fro(A):
    return MP.sqrt(sum((x * x for row in A for x in row), MP.mpf(0)))


def polar(M):
    """The orthogonal polar factor of a nonsingular 3x3 M (mpf), and kappa = |M|_F |M^-1|_F: Newton's
    iteration X <- (X + X^-T) / 2 from X = M (global, quadratic convergence), to 2^-(prec - 8)."""
    A = [[_mp(x) for x in row] for row in M]
    kappa = _fro(A) * _fro(_inverse(A))
    Xk, eps = A, MP.mpf(2) ** (-MP.prec + 8)
    for _ in range(200):
        inv = _inverse(Xk)
        Y = [[(Xk[i][j] + inv[j][i]) / 2 for j in range(3)] for i in range(3)]
        step = max(abs(Y[i][j] - Xk[i][j]) for i in range(3) for j in range(3))
        Xk = Y
        if step < eps:
            return Xk, kappa
    raise ValueError("the polar iteration did not converge")


# --- the judgement --------------------------------------------------------------------------------

def _members(f, ex, dtype) -> tuple:
    """The ID's right answers at exact inputs ``ex`` (its answer set where it has one) and whether its
    components 0 and 2 are angles modulo 2 pi (Euler's outer ones)."""
    if f.id.startswith("euler."):
        return [oracle_of(f, dtype, ex)], True
    fn = ANSWER_SETS.get(f.id)
    if fn is None:
        return [oracle_of(f, dtype, ex)], False
    s = fn(ex, dtype)
    if s["equivalence"] == "sign":
        m = s["members"][0]
        return [m, [-x for x in flat(m)]], False
    if s["equivalence"] in ("none", "any-of"):
        return s["members"], False
    raise OutOfDomain(f"{f.id}: the answer set ({s['equivalence']}) at the projected input is not judged here")


def _wrap(d):
    """d reduced to (-pi, pi]."""
    d = d - 2 * MP.pi * MP.floor((d + MP.pi) / (2 * MP.pi))
    return d


def _diff(a, b, angles: bool) -> list:
    out = [as_mp(x) - as_mp(y) for x, y in zip(flat(a), flat(b))]
    if angles:
        out = [_wrap(d) if i in (0, 2) else d for i, d in enumerate(out)]
    return out


def _aligned(f, base, other):
    """For a quaternion answered up to sign (quat.from_matrix): ``other`` on the side of ``base``."""
    if f.id != "quat.from_matrix":
        return other
    s = sum((as_mp(x) * as_mp(y) for x, y in zip(flat(base), flat(other))), MP.mpf(0))
    return other if s >= 0 else [-x for x in flat(other)]


def _propagated(f, ex, dtype, deltas: dict, angles: bool) -> list:
    """sum_k |J_ik| delta_k per output component: J differenced at 200 bits, per input component of
    the projected arguments (``deltas``: argument -> per-component mpf, flattened). OutOfDomain where
    some sum_k |J_ik| exceeds CAP."""
    base = flat(oracle_of(f, dtype, ex))
    total = [MP.mpf(0)] * len(base)
    sens = [MP.mpf(0)] * len(base)
    for name, delta in deltas.items():
        shaped = ex[name]
        for k, d in enumerate(delta):
            moved = dict(ex)
            if isinstance(shaped[0], list):  # a matrix
                i, j = divmod(k, len(shaped[0]))
                m = [list(row) for row in shaped]
                m[i][j] = X.to_fraction(X.to_mp(m[i][j]) + STEP)
                moved[name] = m
            else:
                v = list(shaped)
                v[k] = X.to_fraction(X.to_mp(v[k]) + STEP)
                moved[name] = v
            other = _aligned(f, base, flat(f.oracle_for(dtype)(**moved)))
            for i, dd in enumerate(_diff(other, base, angles)):
                jac = abs(dd) / STEP
                sens[i] += jac
                total[i] += jac * d
    worst = max(sens) if sens else MP.mpf(0)
    if worst > CAP:
        raise OutOfDomain(f"{f.id}: the projected input is within ~1/{float(worst):.3g} of a singularity "
                          f"(sum |J| = {float(worst):.3g} > {CAP}): not judged")
    return total


def _judge(target, f, case: dict, which: dict):
    dt = dtype_of(case)
    u = MP.mpf(X.unit_roundoff(dt))
    eta = MP.mpf(X.eta(dt, flushes(target)))
    raw = exact_inputs(f, case)
    domain = f.domain_for(dt)
    if domain is None or domain(**raw):
        raise OutOfDomain("inside the domain already: the accuracy law's case")
    ex, deltas = dict(raw), {}
    call_case = dict(case)
    for a in policy_args(f.id):
        if a.kind == "unit_quaternion":
            if not any(X.to_fraction(x) != 0 for x in raw[a.name]):
                raise OutOfDomain(f"{a.name} = 0 has no direction")
            P = normalised(raw[a.name])
            delta = [8 * u * abs(x) + 2 * eta for x in P]
            ex[a.name] = [X.to_fraction(x) for x in P]
        else:
            if _det([[X.to_fraction(x) for x in row] for row in raw[a.name]]) <= 0:
                raise OutOfDomain(f"det {a.name} <= 0: its polar factor is no rotation")
            P, kappa = polar(raw[a.name])
            delta = [u * (P_SVD * kappa + 2 * P_SVD + 6)] * 9
            ex[a.name] = [[X.to_fraction(x) for x in row] for row in P]
        if a.name in which:
            deltas[a.name] = delta
        else:  # an argument the target declares nothing for: given as the projection, rounded
            call_case[a.name] = np.asarray(np.array([float(x) for x in flat(P)]).reshape(case[a.name].shape),
                                           dtype=dt)
            ex[a.name] = exact_inputs(f, {**case, a.name: call_case[a.name]})[a.name]
    try:
        if not in_domain(f, ex, dt):
            raise OutOfDomain("the projected input lies outside the formula's domain")
        members, angles = _members(f, ex, dt)
        prop = _propagated(f, ex, dt, deltas, angles)
        bounds = [b + p for b, p in zip(component_bounds(f, ex, dt, flushes(target)), prop)]
    except ValueError as e:  # an infinite scale (the ID's own singularity): no bound to judge by
        raise OutOfDomain(f"{f.id} has no finite bound at the projected input: {e}") from None
    try:
        got = target.call(f.id, **call_case)
    except DomainError as e:
        raise Violation(f"raised on input it declares it {'/'.join(sorted(set(which.values())))}: {e}",
                        math.inf, severity="raised") from None
    got = np.asarray(got)
    if got.dtype != dt:
        raise Violation(f"dtype not preserved: {dt} in, {got.dtype} out", math.inf)
    if not np.all(np.isfinite(got)):
        raise Violation(f"{got.tolist()} is not finite", math.inf, severity="NaN or inf")
    what = (f"{f.id} on the bad input vs the oracle at its declared projection "
            f"({', '.join(f'{k}: {v}' for k, v in sorted(which.items()))})")
    try:
        return _against(got, members, bounds, angles, what)
    except Violation as v:
        raise Violation(str(v) + _at_rounded(target, f, call_case, which, ex, members, bounds, angles),
                        v.ratio, v.severity) from None


def _against(got, members, bounds, angles, what):
    """The worst ratio of ``got`` against the nearest member; Violation above 1."""
    have = [X.to_fraction(x) for x in flat(np.asarray(got).tolist())]
    first = None
    for m in sorted(members, key=lambda m: max(abs(d) for d in _diff(have, m, angles))):
        try:
            return check_errors([abs(d) for d in _diff(have, m, angles)], bounds, what)
        except Violation as v:
            first = first or v
    raise first


def _at_rounded(target, f, call_case, which, ex, members, bounds, angles) -> str:
    """A diagnosis for the message, not a verdict: the target's answer at the declared projection
    rounded to the dtype (an input inside the domain). Within the bound there: the target's projection
    is not the declared one; as far off there: the operation's own error (see its accuracy law)."""
    dt = dtype_of(call_case)
    at = dict(call_case)
    for name in which:
        at[name] = np.array([float(x) for x in flat(ex[name])]).reshape(call_case[name].shape).astype(dt)
    try:
        r = _against(target.call(f.id, **at), members, bounds, angles, "")
        return (f" [at the projection rounded to {dt} the answer is within the bound ({float(r):.3g}): the "
                f"target's projection is not the declared one]")
    except Violation as v:
        return (f" [at the projection rounded to {dt}, an input inside the domain, the answer is off too "
                f"({float(v.ratio or math.inf):.3g} x the bound): not the projection's error alone, see "
                f"{f.id}:accuracy]")
    except Exception as e:  # noqa: BLE001 (a diagnosis only)
        return f" [at the projection rounded to {dt} the target raised {type(e).__name__}]"


def policy_law(formula_id: str, strategy, fixed=None):
    f = get(formula_id)
    args = policy_args(formula_id)

    def check(target, case):
        which = {a.name: p for a in args if (p := declared(target, formula_id, a)) is not None}
        if not which:
            raise NotJudged(f"{target.name} declares no bad-input policy for {formula_id}'s "
                            f"{', '.join(a.name for a in args)}")
        return _judge(target, f, case, which)

    kinds = sorted({KINDS[a.kind] for a in args})
    law("policy", formula_id, strategy,
        f"where the target declares (bad_input_policy) what it does with a non-unit quaternion (normalises: "
        f"q / |q|) or a non-orthogonal matrix (projects: the orthogonal polar factor), its answer for such "
        f"input ({', '.join(a.name for a in args)}: {', '.join(kinds)}) agrees with the oracle at the exact "
        f"projection, within the ID's bound there plus the projection's rounding carried through the "
        f"oracle's derivative (properties/policies.py); skipped without a declaration",
        fixed=fixed, applies=_declares(formula_id, args))(check)


def _declares(formula_id, args):
    def why_not(target):
        if any(declared(target, formula_id, a) is not None for a in args):
            return None
        return (f"{target.name} declares no bad-input policy (normalises or projects) for {formula_id}'s "
                f"{', '.join(a.name for a in args)}")

    return why_not


# --- strategies ------------------------------------------------------------------------------------

def _p(dtype):
    return 24 if np.dtype(dtype) == np.float32 else 53


def bad_quaternions(dtype):
    """Non-unit quaternions: unit directions of every kind (chapter 8's strategy, in float64) scaled by
    m 2^k (m in [1, 2), k in [-10, 9]) or by 1 +- 2^-k (k from 3 to p - 6: beyond the domain's 8u), and directions
    perturbed by 2^-k noise; rounded to the dtype, nonzero."""
    from .quaternions import unit_quaternions

    p = _p(dtype)
    d = unit_quaternions(np.float64)
    # m 2^k with m in [1, 2): exact, where 2.0 ** e for a real e would be the platform's pow
    scale = st.one_of(st.builds(lambda m, k: math.ldexp(m, k), st.floats(1.0, 2.0, exclude_max=True),
                                st.integers(-10, 9)),
                      st.builds(lambda k, s: 1.0 + s * 2.0 ** -k, st.integers(3, p - 6), st.sampled_from([1.0, -1.0])))
    noise = st.builds(lambda v, k: np.asarray(v) * 2.0 ** -k, st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4),
                      st.integers(1, p - 6))
    return st.builds(lambda q, s, n: cast(dtype, (np.asarray(q, dtype=np.float64) + n) * s), d, scale, noise).filter(
        lambda q: np.all(np.isfinite(q)) and np.any(q != 0))


def _well_conditioned(M) -> bool:
    """det M > 0 and the singular values within a factor 4 (the eigenvalues of M^T M within 16),
    decided on M's exact values (Fractions, and mpmath's symmetric eigensolver at the oracle's
    precision), never by the platform's LAPACK: the draws must be the same on every CPU."""
    if not np.all(np.isfinite(M)):
        return False
    F = X.fractions_of(np.asarray(M, dtype=np.float64))
    det = (F[0][0] * (F[1][1] * F[2][2] - F[1][2] * F[2][1]) - F[0][1] * (F[1][0] * F[2][2] - F[1][2] * F[2][0])
           + F[0][2] * (F[1][0] * F[2][1] - F[1][1] * F[2][0]))
    if not det > 0:
        return False
    G = T.matmul(T.transpose(F), F)
    lam = sorted(MP.eigsy(MP.matrix([[X.to_mp(x) for x in row] for row in G]), eigvals_only=True))
    return bool(lam[0] > 0 and lam[-1] <= 16 * lam[0])


def _product(A, B) -> np.ndarray:
    """A B exactly, rounded once to float64 (no BLAS: the same bits on every CPU)."""
    P = T.matmul(X.fractions_of(np.asarray(A, dtype=np.float64)), X.fractions_of(np.asarray(B, dtype=np.float64)))
    return np.array([[float(x) for x in row] for row in P])


def bad_matrices(dtype):
    """Non-orthogonal matrices with det > 0 and singular values within a factor 4: rotations (chapter
    8's, in float64) scaled by m 2^k (m in [1, 2), k in [-4, 3]), times I + 2^-k E (E entries in [-1, 1], k from 2 to
    p - 6), and general matrices (entries in [-1, 1]); rounded to the dtype."""
    from .quaternions import rotation_matrices

    p = _p(dtype)
    R = rotation_matrices(np.float64)
    E = st.lists(st.floats(-1.0, 1.0), min_size=9, max_size=9).map(lambda v: np.asarray(v).reshape(3, 3))
    scaled = st.builds(lambda r, m, k: cast(dtype, np.asarray(r) * math.ldexp(m, k)), R,
                       st.floats(1.0, 2.0, exclude_max=True), st.integers(-4, 3))
    perturbed = st.builds(lambda r, e, k: cast(dtype, _product(r, np.eye(3) + e * 2.0 ** -k)), R, E,
                          st.integers(2, p - 6))
    general = E.map(lambda m: cast(dtype, m))
    return st.one_of(scaled, perturbed, general).filter(_well_conditioned)


def _extras(formula_id: str, dtype) -> dict:
    if formula_id == "quat.rotate":
        return {"v": vectors(dtype)}
    if formula_id == "quat.slerp":
        return {"u": st.floats(0.05, 0.95).map(lambda u: cast(dtype, u))}
    if formula_id.startswith("euler."):
        from .euler import seqs

        return {"seq": seqs()}
    return {}


def _strategy(formula_id: str):
    def strategy(dtype):
        parts = {a.name: (bad_quaternions(dtype) if a.kind == "unit_quaternion" else bad_matrices(dtype))
                 for a in policy_args(formula_id)}
        return st.fixed_dictionaries({**parts, **_extras(formula_id, dtype)})

    return strategy


_FIXED_Q = ([0.9, -1.5, 2.1, 1.2], [-0.3, 0.2, -0.1, 0.05], [0.7, 0.1, -0.2, 0.6])
_FIXED_M = ([[0.72, 0.96, -1.6], [-1.6, 1.2, 0.0], [0.96, 1.28, 1.2]],  # 2 R (R exactly orthonormal)
            [[0.36, 0.55, -0.8], [-0.8, 0.6, 0.1], [0.48, 0.64, 0.6]],  # R sheared
            [[1.0, 0.3, -0.2], [-0.1, 0.8, 0.4], [0.2, -0.3, 1.1]])  # general


def _slightly_off(dtype):
    """A rotation times I + 2^-(p - 12) E, E not symmetric: off orthogonal by ~4e-13 in float64, where a
    library that projects only beyond a tolerance (scipy: |R R^T - I| > 1e-12) answers for M itself."""
    R = np.array([[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]])
    E = np.array([[0.0, 1.0, -0.5], [0.25, 0.0, 0.75], [-1.0, 0.5, 0.0]])
    return [_product(R, np.eye(3) + 2.0 ** -(_p(dtype) - 12) * E),
            _product(R, np.eye(3) + 2.0 ** -(_p(dtype) - 20) * E.T)]


def _fixed(formula_id: str):
    def fixed(dtype):
        args = policy_args(formula_id)
        extra = {"v": cast(dtype, [1.0, -2.0, 0.5]), "u": cast(dtype, 1.0 / 3.0), "seq": "ZYX"}
        names = {a.name for a in get(formula_id).inputs}
        mats = list(_FIXED_M) + _slightly_off(dtype)
        out = []
        for i in range(len(mats) if any(a.kind == "rotation" for a in args) else 3):
            c = {a.name: cast(dtype, _FIXED_Q[(i + n) % 3] if a.kind == "unit_quaternion" else mats[i])
                 for n, a in enumerate(args)}
            c.update({k: v for k, v in extra.items() if k in names})
            out.append(c)
        return out

    return fixed


for _fid in QUAT_IDS + MATRIX_IDS:
    policy_law(_fid, _strategy(_fid), fixed=_fixed(_fid))
