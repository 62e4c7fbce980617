"""Law combinators: the skeleton of a law that composes conversions, written once.

A round trip (A -> B -> A), a commuting diagram (two paths to one place) and a direct conversion
against one through the quaternion all do the same thing per conversion: take its input exactly,
drop the case where that input is outside the conversion's float domain (the case's own, or an
earlier conversion's answer that is not valid input here), call the target, drop the case where
the answer over- or underflowed on the way, and keep the answer with its exact value and the
spec's bound at the input it was given. That is a Step. What differs between the laws is only the
last line: how the steps' bounds compose (see each law's doc) and what the answer is compared with.

Raising on an input inside the domain, or an answer of the wrong shape, is a Violation
(``accuracy.call_in_domain``), as for every law."""
from __future__ import annotations

from functools import cached_property

import numpy as np

from cgconform.spec import get

from .accuracy import (call, component_bounds, exact_inputs, exact_of, finite_or_out_of_domain, flushes, grid, need,
                       spec_bounds)
from .law import OutOfDomain, dtype_of


class Step:
    """One conversion a law made: ``fid`` given the exact inputs ``given`` (floats ``floats``),
    answering ``got``; its exact value and the spec's bound there are computed when asked for."""

    def __init__(self, target, fid: str, dtype, floats: dict, given: dict, got: np.ndarray):
        self.target, self.fid, self.dtype = target, fid, dtype
        self.floats, self.given, self.got = floats, given, got

    @cached_property
    def exact(self) -> list:
        return exact_of(self.got)

    @cached_property
    def bound(self) -> list:
        """The spec's bound per output component at the exact input (flat)."""
        return spec_bounds(self.fid, self.target, self.dtype, **self.given)

    @cached_property
    def unranged_bound(self) -> list:
        """The bound without the range check of ``bound``: for the Euler angles' laws, where the
        scale is infinite at the lock and the bound of the angle a law compares is still finite."""
        return component_bounds(get(self.fid), self.given, self.dtype, flushes(self.target))

    @property
    def rows(self) -> list:
        """The bound of a 3 x 3 answer, as rows."""
        return grid(self.bound)


def step(target, fid: str, dtype=None, judged: bool = False, whole: bool = True, **floats) -> Step:
    """Calls ``fid`` on the float inputs ``floats`` (a case, or earlier answers): OutOfDomain where
    their exact values are outside its float domain or its answer is not finite (unless ``judged``:
    an answer the law compares as it is, where a NaN is an error of inf).

    ``whole``: the whole float domain (the formula's rule, and its exact answer and scale within
    the dtype's range) before the call; else the rule only, and the range when the bound is asked
    for. The rule only is for a conversion whose scale is infinite where the law still judges
    (Euler angles at the lock) and for an earlier answer, which the rule alone makes valid input."""
    f = get(fid)
    given = exact_inputs(f, floats)
    dtype = dtype_of(floats) if dtype is None else dtype
    if whole:
        need(fid, dtype, **given)
    elif f.domain_for(dtype) is not None and not f.domain_for(dtype)(**given):
        raise OutOfDomain(f"{fid}: outside its domain")
    got = call(target, fid, **floats)
    if not judged:
        finite_or_out_of_domain(got)
    return Step(target, fid, dtype, floats, given, got)


def _link(link, case: dict, previous: Step):
    """The float inputs of the next conversion: the previous answer as its one input the case does
    not have (or as the named one: ``(fid, arg)``), the case's values for the others (a sequence)."""
    fid, arg = (link, None) if isinstance(link, str) else link
    names = [a.name for a in get(fid).inputs]
    if arg is None:
        (arg,) = [n for n in names if n not in case]
    return fid, {n: previous.got if n == arg else case[n] for n in names}


def chain(target, case: dict, first: str, *links, judge_last: bool = False, whole: bool = True) -> list[Step]:
    """``first`` on the case (its ``whole`` domain checked, or its rule only), then each link on
    the answer before it (its rule): the steps, in order (the last one ``judged`` where the law
    says so)."""
    dt = dtype_of(case)
    steps = [step(target, first, dt, judge_last and not links, whole,
                  **{a.name: case[a.name] for a in get(first).inputs})]
    for k, link in enumerate(links):
        fid, floats = _link(link, case, steps[-1])
        steps.append(step(target, fid, dt, judge_last and k == len(links) - 1, False, **floats))
    return steps


def round_trip(target, case: dict, there: str, back, whole: bool = True) -> tuple[Step, Step]:
    """``there`` on the case, ``back`` on its answer: the law compares back's answer with the case."""
    s1, s2 = chain(target, case, there, back, whole=whole)
    return s1, s2


def commutes(target, case: dict, direct: str, first: str, *links, judge_last: bool = False,
             whole: bool = True) -> tuple[Step, list[Step]]:
    """The direct conversion on the case, and the path ``first``, ``links`` from the same case (a
    conversion through the quaternion, or through the matrix): the law compares the two ends."""
    d = chain(target, case, direct, whole=whole)[0]
    return d, chain(target, case, first, *links, judge_last=judge_last, whole=whole)
