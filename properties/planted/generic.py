"""Planted bugs every float-valued ID gets: they show that the generic laws can fail."""
from __future__ import annotations

import numpy as np

from cgconform.properties.target import ImplTarget

from . import Planted


def numpy_op(fid):
    return ImplTarget("numpy")._ops()[fid]


def nan_swallowed(fid: str) -> Planted:
    """Sanitises its output (np.nan_to_num): a NaN input comes back as a finite answer."""
    op = numpy_op(fid)

    def fn(**kw):
        return np.nan_to_num(np.asarray(op(**kw)), nan=0.0)

    return Planted(f"{fid}:nan_to_num", fid, fn, (f"{fid}:nan",),
                   "replaces NaN in the output by 0 (np.nan_to_num), hiding bad input", ("float32", "float64"))


def float32_inside(fid: str, catches: tuple, name: str | None = None) -> Planted:
    """Computes in float32 whatever it is given: float64 results lose half their digits."""
    op = numpy_op(fid)

    def fn(**kw):
        kw32 = {k: (v.astype(np.float32) if isinstance(v, np.ndarray) and v.dtype == np.float64 else v)
                for k, v in kw.items()}
        out = np.asarray(op(**kw32))
        return out.astype(np.float64) if out.dtype == np.float32 else out

    return Planted(name or f"{fid}:float32_inside", fid, fn, catches,
                   "casts float64 inputs to float32 and computes there (a classic of GPU-minded code)")


# --- what the seed's literal versions compute with ---------------------------------------------------

def xp_of(*arrays):
    """The namespace impl uses for these arrays: numpy's, or, under impl.core.correctly_rounded()
    (the vectors export deciding its Erratum flags), numpy's with correctly rounded sin, cos,
    atan2, acos, ... The seed's literal versions take their elementary functions from it, so that
    the flags they decide are the same on every machine."""
    from cgconform.impl.core import namespace

    return namespace(*arrays)


def matmul(A, B):
    """A @ B over the last two axes, the products summed in a fixed order (spec.crmath.ieee_matmul):
    numpy's @ goes to BLAS, whose kernel (and so the last bits) depends on the CPU."""
    from cgconform.spec.crmath import ieee_matmul

    return ieee_matmul(A, B)
