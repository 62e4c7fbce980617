"""Planted bugs: deliberately wrong variants of spec IDs, each with the laws that must catch it.

A planted bug replaces one operation of the numpy impl target (numpy arrays in and out, as at
any target's edge). They are the suite's self-check and ship with it: ``cgconform spec coverage``
runs each against the laws it names and reports which caught it (every ID and every law must have
a caught planted bug), and the vectors export flags as ``Erratum`` the cases where the seed's
literal versions fail. ``tests/test_planted.py`` requires each to fail the laws it names."""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Callable

CHAPTERS = ("affine", "euclid", "planes", "transforms", "projections", "euler", "axis_angle", "quaternions",
            "interpolation", "conversions", "gradients", "batches", "policies")


@dataclass(frozen=True)
class Planted:
    name: str
    id: str  # the spec ID it breaks
    fn: Callable  # the wrong operation, numpy in and out
    catches: tuple  # law names that must catch it
    doc: str
    dtypes: tuple = ("float64",)  # where it is shown to be caught
    erratum: str = ""  # the seed erratum it transcribes literally, if any
    factory: bool = False  # fn() makes a fresh operation (for bugs that keep state)
    backend: str = "numpy"  # "torch": fn takes and returns torch tensors (a wrong gradient, for the gradient laws)
    policy: tuple = ()  # (key, policy) pairs: the target's declared bad_input_policy (properties/policies.py)

    def op(self) -> Callable:
        return self.fn() if self.factory else self.fn


def all_planted() -> list[Planted]:
    out = []
    for ch in CHAPTERS:
        mod = importlib.import_module(f"{__name__}.{ch}")
        out.extend(mod.PLANTED)
    names = [p.name for p in out]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ValueError(f"duplicate planted bug names {sorted(dup)}")
    return out


def planted_target(p: Planted):
    from cgconform.properties.target import ImplTarget, OverrideTarget

    if p.backend != "numpy":
        return _tensor_override()(ImplTarget(p.backend), p.id, p.op(), name=f"planted:{p.name}")
    target = OverrideTarget(ImplTarget("numpy"), {p.id: p.op()}, name=f"planted:{p.name}")
    if p.policy:
        target.bad_input_policy = dict(p.policy)
    return target


def _tensor_override():
    from cgconform.properties.target import OverrideTarget, backend_vjp, from_backend, to_backend

    class TensorOverride(OverrideTarget):
        """impl on an autodiff backend with one operation replaced by a tensor function: its values
        and its gradient (by the backend's autodiff) are the planted bug's."""

        def __init__(self, base, fid, fn, name):
            self.fid, self.fn = fid, fn

            def op(**kw):
                args = {k: v if isinstance(v, str) else to_backend(base.backend, v) for k, v in kw.items()}
                return from_backend(fn(**args))

            super().__init__(base, {fid: op}, name)
            self.vjp, self.vjp_ids = self._vjp, None  # the override's own gradient, by autodiff

        def _vjp(self, formula_id, weights, **inputs):
            if formula_id == self.fid:
                return backend_vjp(self.base.backend, self.fn, inputs, weights)
            return self.base.vjp(formula_id, weights, **inputs)

    return TensorOverride
