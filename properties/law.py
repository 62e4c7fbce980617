"""Laws: what every implementation of a spec ID must obey, written against a Target.

A law draws cases (dicts of numpy arrays, named as the spec's inputs) from a Hypothesis
strategy, plus deterministic edge cases, and checks each on the target. ``check`` returns the
case's error in units of its bound (or None for a yes/no law) and raises ``Violation`` when the
law fails. ``OutOfDomain`` drops a case the law does not speak about."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np


# How wrong a case is, from least to worst: a law reports its worst case over everything it ran by
# this order first and the ratio second, and shrinks its counterexample without leaving the class.
SEVERITIES = (
    "within the bound",
    "up to 10x",  # the error in units of the spec's bound
    "up to 1e3x",
    "beyond 1e3x",  # also any violation of a yes/no law (an identity, a symmetry: its bound is 0)
    "wrong answer",  # an error >= WRONG, absolute for values up to 1, relative above
    "NaN or inf",  # a non-finite answer where the exact one is finite
    "raised",  # the target raised on an input inside the domain
    "crashed",  # the target's process died or hung (crosscheck.check)
)
WRONG = 1e-3


def severity_rank(severity: str | None) -> int:
    return SEVERITIES.index(severity) if severity in SEVERITIES else 0


def worse_key(severity: str | None, ratio) -> tuple:
    """Orders findings worst last: by severity class, then by ratio (a yes/no law's has none)."""
    return severity_rank(severity), -1.0 if ratio is None else float(ratio)


def severity_of(ratio, error=None, magnitude=None) -> str:
    """The class of an error of ``ratio`` bounds (None: a yes/no law's violation). ``error``, in
    the spec's metric, and ``magnitude``, the exact value's size where known, tell a wrong answer."""
    if ratio is None:
        return SEVERITIES[3]
    ratio = float(ratio)
    if ratio <= 1:
        return SEVERITIES[0]
    if error is not None and float(error) >= WRONG * max(1.0, float(magnitude or 0.0)):
        return SEVERITIES[4]
    if ratio == math.inf and error is None:  # an answer no error measures (a wrong exact output, a dtype)
        return SEVERITIES[4]
    return SEVERITIES[1] if ratio <= 10 else SEVERITIES[2] if ratio <= 1e3 else SEVERITIES[3]


class Violation(AssertionError):
    """A law's verdict on one case. ``severity`` (one of SEVERITIES) defaults to the class of
    ``ratio`` (and of its error, where the ratio is a Measured)."""

    def __init__(self, message: str, ratio: float | None = None, severity: str | None = None):
        super().__init__(message)
        self.ratio = ratio
        if severity is None:
            severity = severity_of(ratio, getattr(ratio, "error", None), getattr(ratio, "magnitude", None))
            if severity == SEVERITIES[0]:  # a law that raises at or below its bound still failed
                severity = SEVERITIES[1]
        elif severity not in SEVERITIES:
            raise ValueError(f"severity {severity!r} is not one of {SEVERITIES}")
        self.severity = severity


class Measured(float):
    """An error in units of its bound (the float), carrying the error and the bound themselves in
    the spec's metric (absolute error per component, or radians of geodesic angle, ...) and, where
    known, the size of the exact value at that component (``magnitude``)."""

    def __new__(cls, ratio, error=None, bound=None, metric="absolute error per component", magnitude=None):
        x = super().__new__(cls, ratio)
        x.error, x.bound, x.metric, x.magnitude = error, bound, metric, magnitude
        return x


# What a target did with bad input, counted per law run (the runner resets it): "raises
# ValueError", "NaN", "silently wrong". Reported as behaviour; only the last is a violation.
BEHAVIOUR: dict = {}


def note_behaviour(what: str) -> None:
    BEHAVIOUR[what] = BEHAVIOUR.get(what, 0) + 1


class OutOfDomain(Exception):
    """The case lies outside what this law speaks about; it is not counted."""


class NotJudged(OutOfDomain):
    """The target's own answer puts the case outside the law (its value is another member of the
    answer set, or wrong, which another law judges): not counted, and a law that judges no case
    because of it is skipped, not an error of its strategy."""


@dataclass(frozen=True)
class Law:
    name: str  # "<spec ID>:<law>", e.g. "affine.midpoint:accuracy"
    ids: tuple  # spec IDs the law checks; a target must implement all of them
    strategy: Callable  # dtype -> Hypothesis strategy of one case
    check: Callable  # (target, case) -> ratio | None; raises Violation
    doc: str
    fixed: Callable | None = None  # dtype -> list of cases run before the random ones
    dtypes: tuple = ("float32", "float64")
    needs: str | None = None  # a target capability the law uses (e.g. "vjp"); skipped without it
    cost: int = 1  # examples run = the profile's count / cost (an example costs ~cost others)
    bad: tuple = ()  # a rejects law's (argument, rule): the bad-input class it draws
    # target -> why the law does not apply to it (skipped, not run), or None where it does
    applies: Callable | None = None

    @property
    def primary(self) -> str:
        return self.ids[0]


LAWS: dict[str, Law] = {}


def law(name: str, ids, strategy, doc: str, fixed=None, dtypes=("float32", "float64"), needs=None, cost=1, bad=(),
        applies=None):
    """Register the decorated check as a law."""
    ids = (ids,) if isinstance(ids, str) else tuple(ids)

    def deco(check):
        full = name if ":" in name else f"{ids[0]}:{name}"
        if full in LAWS:
            raise ValueError(f"duplicate law {full}")
        LAWS[full] = Law(full, ids, strategy, check, doc, fixed, dtypes, needs, cost, bad, applies)
        return check

    return deco


def dtype_of(case: dict) -> np.dtype:
    for v in case.values():
        if isinstance(v, np.ndarray) and v.dtype.kind == "f":
            return v.dtype
    return np.dtype(np.float64)
