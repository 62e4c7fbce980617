"""Planted bugs for the batch law (properties/batches.py): right for one item and for any batch
but a batch of one, as torch's matrix_exp was."""
from __future__ import annotations

import numpy as np

from cgconform.properties.batches import ARRAY_KINDS_EXCLUDED
from cgconform.spec import all_formulas

from . import Planted
from .generic import numpy_op


def wrong_for_a_batch_of_one(formula) -> Planted:
    """impl, but for a batch of one (the first array input's batch shape (1,)) the answer moved by
    0.5 + |answer| / 4 (a flipped answer for yes/no outputs): wrong at any scale, in any answer set."""
    op = numpy_op(formula.id)
    first = next(a for a in formula.inputs if a.kind not in ARRAY_KINDS_EXCLUDED)

    def fn(**kw):
        out = op(**kw)
        x = np.asarray(kw[first.name])
        if x.ndim != len(first.shape) + 1 or x.shape[0] != 1:
            return out
        out = np.asarray(out)
        if out.dtype == bool:
            return ~out
        return (out + (0.5 + np.abs(out) / 4)).astype(out.dtype)

    return Planted(f"{formula.id}:wrong_for_a_batch_of_one", formula.id, fn, (f"{formula.id}:batches",),
                   "right for one item and for batches, wrong for a batch of one (torch's matrix_exp once was)",
                   ("float32", "float64"))


def _planted():
    from cgconform.properties import all_laws
    from cgconform.properties.law import LAWS

    all_laws()
    return [wrong_for_a_batch_of_one(f) for f in all_formulas() if f"{f.id}:batches" in LAWS]


PLANTED = _planted()
