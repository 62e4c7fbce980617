"""The spec: every formula of the seed as data, with an exact oracle (``Formula``)."""
from .errors import AffineTypeError, DomainError  # noqa: F401
from .formula import CHAPTERS, Arg, Erratum, Example, Formula, Output, Tolerance, all_formulas, get  # noqa: F401
