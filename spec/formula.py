"""The spec's record of one formula, and the registry of all of them.

A ``Formula`` is data: where in the seed it comes from, what it states, what its inputs and
output are, the conventions it assumes, how accurate an implementation must be (a bound
``c * (u * scale + eta)`` per output component, see ``Tolerance``), what the seed gets wrong
(``Erratum``), and an exact ``oracle``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from . import conventions as _conv


@dataclass(frozen=True)
class Arg:
    """One input. ``shape`` is the core shape (batch dimensions lead and broadcast)."""

    name: str
    shape: tuple  # () scalar, (3,) vector, ("n", 3) a list of points, ...
    kind: str  # point | vector | unit_vector | scalar | weights | parameter | choice | matrix | ...
    domain: str = "any finite value"
    choices: tuple = ()  # kind "choice": the strings the argument may be


@dataclass(frozen=True)
class Output:
    name: str
    shape: tuple
    kind: str  # point | vector | scalar | angle | bool | kind


@dataclass(frozen=True)
class Tolerance:
    """Accuracy required of a float output, per component ``i``:

        |computed_i - exact_i| <= c * (u * scale_i + eta * eta_scale_i)

    ``u`` is the dtype's unit roundoff, ``eta`` its smallest subnormal (the absolute error an
    underflowing operation may add). ``scale_i`` is ``|exact_i| * kappa_i``: the magnitude that
    rounding errors are proportional to, so ``kappa = scale / |exact|`` is the condition number.
    Writing the bound with ``scale`` keeps it finite where the exact result is 0 (kappa = inf).
    ``c`` is a small constant from the formula's error analysis, written in ``why``.
    """

    c: float
    condition: str  # kappa in words/LaTeX, shown by `spec show`
    why: str  # where c comes from
    scale: Callable[..., Any]  # exact inputs -> scale per component (mpf or Fraction)
    # exact inputs -> factor on eta per component, where the algorithm multiplies an underflowed
    # intermediate by something large (None: 1, an underflow costs eta once)
    eta_scale: Callable[..., Any] | None = None
    # exact inputs -> per component (absolute_i, scale_i): a ceiling on the bound where the answer's
    # range does what the first-order condition cannot, |computed_i - exact_i| <= absolute_i +
    # c * (u * scale_i + eta * eta_scale_i); the bound is the smaller of the two (None: no ceiling)
    cap: Callable[..., Any] | None = None
    # the cap is called with the dtype's u and eta as keywords too (``u=``, ``eta=``): a ceiling with
    # parts of second order in u, or valid only while u times a condition stays small (it returns an
    # infinite absolute_i where it is not)
    cap_rounding: bool = False


def range_cap(exact):
    """Tolerance.cap for an output whose every component lies in [-1, 1] (a rotation's entries, a
    unit quaternion's): an answer in that range is off by at most 1 + |exact_i|, plus the rounding
    of terms of size 1. Where the first-order condition allows more (an angle so large that u |t|
    nears 1 moves sin and cos anywhere), the bound is the range's."""
    if isinstance(exact, (list, tuple)):
        return [range_cap(x) for x in exact]
    return [1 + abs(exact), 1]


def within_range(ceiling, exact):
    """A ceiling [absolute_i, scale_i] for a component in [-1, 1], or range_cap's where that one is
    lower: no ceiling need allow more than the range."""
    whole = range_cap(exact)
    return ceiling if ceiling[0] <= whole[0] else whole


@dataclass(frozen=True)
class Erratum:
    """A place where the seed is wrong, or uses another convention than the spec's."""

    key: str  # e.g. "seed-dist-parenthesis"
    seed_says: str
    correct: str
    why: str
    literal: str = ""  # name of the planted bug (properties/planted) that transcribes the seed literally


@dataclass(frozen=True)
class Example:
    """A worked example: inputs, the exact expected output, and where it comes from."""

    inputs: dict
    expected: Any
    source: str


@dataclass(frozen=True)
class Formula:
    id: str
    title: str
    chapter: int
    section: str  # the seed's heading this comes from
    statement: str  # LaTeX
    inputs: tuple
    output: Output
    oracle: Callable[..., Any]  # exact inputs (Fractions, nested lists) -> exact output
    tolerance: Tolerance | None = None  # None for exact outputs (bool, kind)
    conventions: tuple = (_conv.COLUMN_VECTORS,)
    errata: tuple = ()
    examples: tuple = ()
    bad_input: tuple = ()  # (argument, rule) pairs that raise DomainError
    nan_policy: str = "propagate"  # propagate: NaN in -> NaN out; raise: DomainError
    differentiable: bool = True
    notes: str = ""
    domain: Callable[..., bool] | None = None  # exact inputs -> in the formula's float domain?
    dtype_oracle: Callable[..., Any] | None = None  # dtype -> oracle, where the answer depends on it
    dtype_domain: Callable[..., Any] | None = None  # dtype -> domain, where the domain depends on u

    def domain_for(self, dtype) -> Callable[..., bool] | None:
        return self.dtype_domain(dtype) if self.dtype_domain is not None else self.domain

    def oracle_for(self, dtype) -> Callable[..., Any]:
        return self.dtype_oracle(dtype) if self.dtype_oracle is not None else self.oracle

    @property
    def exact_output(self) -> bool:
        return self.tolerance is None


FORMULAS: dict[str, Formula] = {}


def register(formula: Formula) -> Formula:
    if formula.id in FORMULAS:
        raise ValueError(f"duplicate spec ID {formula.id!r}")
    FORMULAS[formula.id] = formula
    return formula


def require_finite(chapter: int) -> None:
    """Add conventions.FINITE_RULE to the bad input of every float argument of ``chapter``'s
    formulas (impl.core.implements enforces it for every ID whose record has it)."""
    from dataclasses import replace

    for f in [f for f in FORMULAS.values() if f.chapter == chapter]:
        extra = tuple((a.name, _conv.FINITE_RULE) for a in f.inputs
                      if a.kind != "choice" and (a.name, _conv.FINITE_RULE) not in f.bad_input)
        FORMULAS[f.id] = replace(f, bad_input=f.bad_input + extra)


CHAPTERS = {
    1: "Points and vectors: the affine space",
    2: "The Euclidean space: dot, norm, angle, cross",
    3: "Lines and planes",
    4: "Transformations: homogeneous coordinates and 4x4 matrices",
    5: "Projections and the display pipeline",
    6: "Orientation: fixed angles and Euler angles (12 sequences, extrinsic and intrinsic)",
    7: "Axis-angle and the rotation vector: Rodrigues, the log map, the rotation between two directions",
    8: "Quaternions: Hamilton's algebra, rotations, conversion to and from matrices",
    9: "Interpolation: slerp, Euclidean and spherical Bezier curves",
}
