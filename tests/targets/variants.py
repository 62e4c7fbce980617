"""Targets with API variants (Target.variants), for tests/test_variants.py: a library whose scalar
op is right (cgconform's impl on numpy) and whose batched API is wrong for batches only, the way a
library's second code path goes wrong while its first one is fine."""
from __future__ import annotations

import numpy as np

from cgconform.properties import ImplTarget, Target


def _impl(fid):
    return ImplTarget("numpy")._ops()[fid]


def transposed_for_batches(fid):
    """impl's op, but for an input with batch dimensions (a quaternion of shape (..., n, 4), n >= 1)
    the passive matrix R^T for the active R: right for one item, wrong for a batch (of one too)."""
    right = _impl(fid)

    def op(q):
        out = np.asarray(right(q=q))
        return np.swapaxes(out, -1, -2).copy() if np.ndim(q) > 1 else out

    return op


class BatchedAPI(Target):
    """quat.to_matrix twice: the scalar API (impl: right) and the API variant ``batched`` (the same
    for one item, transposed for batches). The base passes; ``planted-variants[batched]`` fails."""

    name = "planted-variants"
    version = "0.1"
    conventions = "cgconform canonical"
    dtypes = ("float64",)
    strict_errors = True
    bad_input_policy = {"rotation matrix": "other"}  # carried to the variants (none of its IDs takes one)

    def ops(self):
        return {"quat.to_matrix": _impl("quat.to_matrix"), "euclid.norm": _impl("euclid.norm")}

    def variants(self):
        return {"batched": {"quat.to_matrix": transposed_for_batches("quat.to_matrix")},
                "right": {"quat.to_matrix": _impl("quat.to_matrix")}}


class RightVariant(BatchedAPI):
    """The same target, but with a batched API that is right: every target and variant passes."""

    name = "right-variants"

    def variants(self):
        return {"batched": {"quat.to_matrix": _impl("quat.to_matrix")}}
