"""The batch law: a target agrees with itself across shapes.

Every op takes batch dimensions first (properties.target), and libraries often take another code
path for them: a scalar API beside a batched one, a special case for a batch of one (torch's
``matrix_exp``), a vector loop with a remainder, a copy for a non-contiguous array. The law runs
each case of the ID's accuracy law as one item and then in each of these shapes:

- a batch of one, ``x[None]``;
- a batch of five copies, the last item judged (a vector loop's remainder);
- a broadcast: the first array input with batch (2, 1), the others (3,), item [1, 2] judged;
- strided: every array input a view with every other element skipped (non-contiguous);
- transposed: every input of two or more core dimensions in Fortran order (same values).

A shape that gives the item's answer bit for bit agrees with it, and costs no oracle. Where the
bits differ (or one of the two raises), the item and the shape are judged by the accuracy law
itself (the same oracle, bound and answer set): the shape must be within the bound, or, where
the single item fails that law, no worse than the item (a worse severity class fails)."""
from __future__ import annotations

import numpy as np

from cgconform.spec import all_formulas, get

from .law import LAWS, NotJudged, OutOfDomain, Violation, law, severity_rank
from .target import Target, TargetError

ARRAY_KINDS_EXCLUDED = ("choice", "op", "kind")


def _arrays(formula, case: dict) -> list[str]:
    """The case's array inputs (numbers, not choices), in the spec's order."""
    return [a.name for a in formula.inputs
            if a.kind not in ARRAY_KINDS_EXCLUDED and isinstance(case.get(a.name), np.ndarray)]


def _strided(x):
    if x.ndim == 0:
        return x
    return np.stack([x, np.zeros_like(x)], axis=-1)[..., 0]  # every other element of a buffer


def _fortran(x):
    return np.asfortranarray(x) if x.ndim >= 2 else x


def shaped(variant: str, formula, case: dict):
    """(the case's inputs in the variant's shape, a function picking the item from the answer), or
    None where the variant does not apply (no array input it would change)."""
    names = _arrays(formula, case)
    if not names:
        return None
    out = dict(case)
    if variant == "batch of one":
        for n in names:
            out[n] = case[n][None]
        return out, lambda a: a[0]
    if variant == "batch of five":
        for n in names:
            out[n] = np.stack([case[n]] * 5)
        return out, lambda a: a[4]
    if variant == "broadcast":
        for i, n in enumerate(names):
            x = case[n]
            out[n] = np.ascontiguousarray(np.broadcast_to(x, ((2, 1) if i == 0 else (3,)) + x.shape))
        return out, (lambda a: a[1, 2]) if len(names) > 1 else (lambda a: a[1, 0])
    if variant == "strided":
        if all(case[n].ndim == 0 for n in names):
            return None
        for n in names:
            out[n] = _strided(case[n])
        return out, lambda a: a
    if variant == "transposed":
        if not any(case[n].ndim >= 2 for n in names):
            return None
        for n in names:
            out[n] = _fortran(case[n])
        return out, lambda a: a
    raise ValueError(f"unknown variant {variant!r}")


VARIANTS = ("batch of one", "batch of five", "broadcast", "strided", "transposed")


class Reshaped(Target):
    """The target with one ID's inputs given in another shape and the item's answer picked out;
    every other ID, and everything else about the target, is the target's own."""

    def __init__(self, base, formula_id: str, variant: str):
        self.base, self.fid, self.variant = base, formula_id, variant
        self.name = base.name
        for attr in ("flushes_subnormals", "strict_errors", "dtypes", "version", "conventions"):
            setattr(self, attr, getattr(base, attr, getattr(Target, attr, None)))

    def supports(self, formula_id: str) -> bool:
        return self.base.supports(formula_id)

    def call(self, formula_id: str, **inputs):
        if formula_id != self.fid:
            return self.base.call(formula_id, **inputs)
        made = shaped(self.variant, get(formula_id), inputs)
        if made is None:
            return self.base.call(formula_id, **inputs)
        kw, pick = made
        got = self.base.call(formula_id, **kw)
        if isinstance(got, str):
            return got
        try:
            return np.asarray(pick(np.asarray(got)))
        except IndexError:
            raise Violation(f"{self.variant}: an answer of shape {np.shape(got)} for inputs of shapes "
                            f"{ {k: np.shape(v) for k, v in kw.items() if isinstance(v, np.ndarray)} }",
                            severity="wrong answer") from None


def _answer(target, formula_id: str, case: dict):
    """The target's answer on the case, or None where it raises (the judge then says what that is)."""
    try:
        got = target.call(formula_id, **case)
    except Exception:  # noqa: BLE001 - judged by the accuracy law's own check, which calls again
        return None
    return got if isinstance(got, str) else np.asarray(got)


def _same(a, b) -> bool:
    """The same answer bit for bit (a signed zero is not the other zero), in the same dtype and shape."""
    if a is None or b is None or isinstance(a, str) or isinstance(b, str):
        return a is not None and a == b
    return (a.dtype == b.dtype and a.shape == b.shape
            and np.ascontiguousarray(a).tobytes() == np.ascontiguousarray(b).tobytes())


def batch_law(formula_id: str) -> None:
    acc = LAWS[f"{formula_id}:accuracy"]
    formula = get(formula_id)

    cores = [len(a.shape) for a in formula.inputs if a.kind not in ARRAY_KINDS_EXCLUDED]
    variants = [v for v in VARIANTS if (v != "strided" or max(cores) >= 1) and (v != "transposed" or max(cores) >= 2)]

    def check(target, case):
        same_as = _answer(target, formula_id, case)

        def agrees(v):
            return same_as is not None and _same(_answer(Reshaped(target, formula_id, v), formula_id, case), same_as)

        differ = [v for v in variants if shaped(v, formula, case) is not None and not agrees(v)]
        if not differ:
            return None  # every shape gives the item's answer bit for bit: they agree, whatever its accuracy
        item = None  # the single item's own failure: a shape is judged only if it does worse
        try:
            worst = acc.check(target, case)
        except Violation as v:
            item, worst = v, None
        for variant in differ:
            try:
                r = acc.check(Reshaped(target, formula_id, variant), case)
            except (NotJudged, OutOfDomain):  # another member of the answer set (the accuracy law's business)
                continue
            except Violation as v:
                if item is None or severity_rank(v.severity) > severity_rank(item.severity):
                    raise Violation(f"{variant}: {v}" + (f" (the single item: {item.severity})" if item else ""),
                                    v.ratio, v.severity) from None
                continue
            except TargetError as e:
                raise Violation(f"{variant}: the target raised {e} where the single item did not",
                                severity="raised") from None
            if r is not None and (worst is None or r > worst):
                worst = r
        if item is not None:
            raise NotJudged("the single item fails its accuracy law (which judges it), and no shape does worse")
        return worst

    law("batches", formula_id, acc.strategy,
        "the same answer, within the accuracy law's bound, as one item, a batch of one, the last of a batch of "
        "five, a broadcast, a strided and a transposed array", fixed=None, dtypes=acc.dtypes, cost=2)(check)


def register() -> None:
    for f in all_formulas():
        if (f"{f.id}:accuracy" in LAWS and f"{f.id}:batches" not in LAWS and f.output.kind != "kind"
                and LAWS[f"{f.id}:accuracy"].strategy is not None
                and any(a.kind not in ARRAY_KINDS_EXCLUDED for a in f.inputs)):
            batch_law(f.id)
