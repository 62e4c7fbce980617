"""The spec: every formula of the seed as data, with an exact oracle (``Formula``)."""
from .errors import AffineTypeError, DomainError  # noqa: F401
from .formula import CHAPTERS, FORMULAS, Arg, Erratum, Example, Formula, Output, Tolerance  # noqa: F401


def _load() -> None:
    # The chapter modules register their formulas on import (formula.register); they import
    # spec.formula, never this package, so loading them here makes no import cycle.
    from . import (affine, axis_angle, euclid, euler, interpolation, planes, projections,  # noqa: F401
                   quaternions, transforms)


def get(formula_id: str) -> Formula:
    _load()
    try:
        return FORMULAS[formula_id]
    except KeyError:
        raise KeyError(f"no spec ID {formula_id!r}; `cgconform spec list` lists them") from None


def all_formulas() -> list[Formula]:
    _load()
    return sorted(FORMULAS.values(), key=lambda f: (f.chapter, f.id))
