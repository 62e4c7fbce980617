"""Laws of chapter 4 for the inverses: transform.invert and the closed forms
transform.translation_inverse, transform.scale_inverse, transform.rotation_inverse and
transform.rigid_inverse.

The laws behind the seed's "properties of transform": inverses (general and closed-form) agree and
give the identity. Bounds are composed from the spec's bounds of what a law composes: if X^ = X + E
with |E| <= B entrywise, then |X^ Y^ - X Y| <= B |Y^| + (|X^| + B) B_Y (``product_error``); products
of the target's float outputs are formed exactly. No hand-set tolerances."""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import get
from cgconform.spec import transforms as S

from .accuracy import call as _call  # shared helpers
from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import accuracy_law, as_mp, nan_law, rejects_law
from .law import OutOfDomain, dtype_of, law
from .strategies import case, cast, vectors
from .transforms import (bound_or_zero, bounds_grid, compare, embed, exact_rows, invertible, mabs, madd, mmul, rigid,
                         rotations3, singular)

V = vectors


# --- inverses -------------------------------------------------------------------------------------

accuracy_law("transform.invert", lambda dtype: case(M=invertible(dtype)))
nan_law("transform.invert", lambda dtype: case(M=invertible(dtype)))
rejects_law("transform.invert", lambda dtype: case(M=singular(dtype)), "M", S.INVERT_RULE)


@law("inverse", "transform.invert", lambda dtype: case(M=invertible(dtype)),
     "M M^-1 = I, formed exactly from the target's M^-1: |M X^ - I| <= |M| B (B the inverse's bound)")
def _inverse_law(target, c):
    dt = dtype_of(c)
    Mf = exact_rows(c["M"])
    if not get("transform.invert").domain_for(dt)(M=Mf):
        raise OutOfDomain("singular to working precision")
    B = bounds_grid("transform.invert", target, dt, (4, 4), M=Mf)
    X = _call(target, "transform.invert", **c)
    _finite(X)
    return compare(S.matmul(Mf, exact_rows(X)), S.identity(), mmul(mabs(Mf), B), "M X - I")


def _matches_general(fid, cases):
    @law("matches_general", (fid, "transform.invert"), cases,
         "the closed form agrees with the general inverse, within both bounds plus the exact "
         "difference of the two formulas at this M (0 unless M's rotation is orthonormal only to "
         "within rounding)")
    def check(target, c):
        dt = dtype_of(c)
        Mf = exact_rows(c["M"])
        f = get(fid)
        if not f.domain_for(dt)(M=Mf) or not get("transform.invert").domain_for(dt)(M=Mf):
            raise OutOfDomain("outside the closed form's or the inverse's domain")
        Bc = bound_or_zero(fid, target, dt, (4, 4), M=Mf)
        Bg = bounds_grid("transform.invert", target, dt, (4, 4), M=Mf)
        Xc = _call(target, fid, **c)
        Xg = _call(target, "transform.invert", **c)
        _finite(Xc, Xg)
        gap = [[abs(as_mp(a) - as_mp(b)) for a, b in zip(r1, r2)] for r1, r2 in zip(f.oracle(M=Mf), S.inverse(Mf))]
        return compare(exact_rows(Xc), exact_rows(Xg), madd(madd(Bc, Bg), gap), f"{fid} vs transform.invert")

    return check


def _translations(dtype):
    return st.builds(lambda t: embed(np.eye(3, dtype=dtype), t), V(dtype))


def _scales(dtype):
    return st.builds(lambda s: np.diag(np.append(s.astype(np.float64), 1.0)).astype(dtype),
                     V(dtype).filter(lambda s: np.all(s != 0)))


def _rotations4(dtype):
    return st.builds(lambda R: embed(R, np.zeros(3)), rotations3(dtype))


def _spoilt(dtype, base, what):
    """Matrices of the wrong structure: one entry of a good one changed."""
    def spoil(M, i, j, x):
        M = M.copy()
        if what == "block":  # somewhere in the upper-left 3x3 block or the last row
            i, j = (i % 3, j % 3) if x > 0 else (3, j % 3)
        elif what == "offdiag":
            i, j = i % 3, (i + 1 + j % 2) % 3
        M[i, j] = M[i, j] + (x if x != 0 else 0.5)
        return M

    return case(M=st.builds(spoil, base(dtype), st.integers(0, 2), st.integers(0, 3),
                            st.sampled_from([0.25, -0.5, 1.0, 1e-3, -3.0])))


def _not_orthonormal(dtype):
    """Rotations scaled by 1 + 2^-k (k well above the rule's tolerance), sheared, or zeroed."""
    p = 24 if np.dtype(dtype) == np.float32 else 53

    def spoil(M, k, kind):
        M = M.astype(np.float64).copy()
        if kind == 0:
            M[:3, :3] *= 1 + 2.0 ** -k
        elif kind == 1:
            M[0, 1] += 2.0 ** -k
        else:
            M[:3, :3] = 0
        return cast(dtype, M)

    return st.builds(spoil, rigid(dtype), st.integers(1, p - 12), st.integers(0, 2))


for _fid, _cases in (("transform.translation_inverse", _translations), ("transform.scale_inverse", _scales),
                     ("transform.rotation_inverse", _rotations4), ("transform.rigid_inverse", rigid)):
    accuracy_law(_fid, lambda dtype, _c=_cases: case(M=_c(dtype)))
    _matches_general(_fid, lambda dtype, _c=_cases: case(M=_c(dtype)))

nan_law("transform.scale_inverse", lambda dtype: case(M=_scales(dtype)))
nan_law("transform.translation_inverse", lambda dtype: case(M=_translations(dtype)))
nan_law("transform.rotation_inverse", lambda dtype: case(M=_rotations4(dtype)))
nan_law("transform.rigid_inverse", lambda dtype: case(M=rigid(dtype)))
rejects_law("transform.translation_inverse", lambda dtype: _spoilt(dtype, _translations, "block"), "M",
            S.TRANSLATION_RULE)
rejects_law("transform.scale_inverse", lambda dtype: st.one_of(
    _spoilt(dtype, _scales, "offdiag"),
    case(M=st.builds(lambda M, i: _zero_diag(M, i), _scales(dtype), st.integers(0, 2)))), "M", S.SCALE_RULE)
rejects_law("transform.rotation_inverse", lambda dtype: case(M=_not_orthonormal(dtype).map(_drop_t)), "M",
            S.ROTATION_RULE)
rejects_law("transform.rigid_inverse", lambda dtype: case(M=_not_orthonormal(dtype)), "M", S.RIGID_RULE)


def _zero_diag(M, i):
    M = M.copy()
    M[i, i] = 0
    return M


def _drop_t(M):
    M = M.copy()
    M[:3, 3] = 0
    return M
