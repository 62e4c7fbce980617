"""Two releases of one library, for `cgconform record` and `cgconform diff`: the scipy adapter as
release 1.0, then as release 2.0 with a regression planted (slerp the long way when q1 . q2 < 0),
as release 2.1, whose quat.to_matrix is still within the bound but an ulp off on the
diagonal (an error grown by more than diff's factor where 1.0 was exact), and as release 3.0,
which has dropped slerp."""
from __future__ import annotations

import numpy as np

from cgconform.crosscheck.adapters.scipy_rotation import ScipyRotation

from .planted_adapters import LongPathSlerp


class Release1(ScipyRotation):
    name = "lib"

    def library_version(self) -> str:
        return "1.0"


class Release2(LongPathSlerp):
    name = "lib"

    def library_version(self) -> str:
        return "2.0"


class Release21(ScipyRotation):
    name = "lib"

    def library_version(self) -> str:
        return "2.1"

    def ops(self):
        ops = super().ops()
        right = ops["quat.to_matrix"]

        def worse(q):
            # the diagonal one ulp towards 0: within the bound (c = 3, scale_ii >= 1, so at least 3 u
            # against an error of at most 1.5 u), but up from ~0 where the old answer was exact
            R = np.asarray(right(q=q))
            d = np.eye(3, dtype=bool)
            return np.where(d, np.nextafter(R, np.zeros_like(R)), R).astype(R.dtype)

        ops["quat.to_matrix"] = worse
        return ops


class Release3(ScipyRotation):
    name = "lib"

    def library_version(self) -> str:
        return "3.0"

    def ops(self):
        ops = super().ops()
        del ops["quat.slerp"]
        return ops
