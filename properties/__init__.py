"""Laws every implementation must obey, written against a Target, with the strategies that
reach the inputs where geometry code breaks."""
from .law import LAWS, Law, OutOfDomain, Violation, law  # noqa: F401
from .runner import PROFILES, LawResult, run_law  # noqa: F401
from .target import BACKENDS, DTYPES, ImplTarget, OverrideTarget, Target  # noqa: F401


# The chapter modules register their laws on import (law.law); they import properties.law, never
# this package, so loading them here makes no import cycle.
def all_laws() -> list[Law]:
    from . import (affine, axis_angle, bezier, conversions, directions, euclid, euler, euler_from,  # noqa: F401
                   instancing, interpolation, inverses, lines, planes, polygons, projections, quaternions,
                   rotations, rotvec, spherical_bezier, transforms, views)  # registration on import
    from . import policies  # noqa: F401  (after the chapters: it reads their answer sets)
    from . import gradients

    gradients.register()  # after the chapters: a gradient law draws its ID's accuracy cases
    from . import batches

    batches.register()  # likewise, and runs its accuracy law's check

    return sorted(LAWS.values(), key=lambda law_: law_.name)


def get_law(name: str) -> Law:
    all_laws()
    try:
        return LAWS[name]
    except KeyError:
        raise KeyError(f"no law {name!r}") from None
