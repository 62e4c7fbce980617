"""What every impl function shares: the registry of implemented IDs, the array namespace, and
the bad-input rules (docs/design.md: raise ``DomainError`` naming the argument and the rule; inside
jit/tracing, where raising is impossible, answer NaN instead)."""
from __future__ import annotations

import contextlib
import contextvars
import functools
import inspect
import math
from typing import Callable, NamedTuple

import array_api_compat
import numpy as np

from cgconform.spec import crmath
from cgconform.spec.errors import DomainError

IMPLS: dict[str, Callable] = {}


def implements(formula_id: str):
    """Mark a function (or class) as the reference implementation of a spec ID. Functions are
    wrapped so that inputs whose batch dimensions do not broadcast get a DomainError naming the
    argument (the spec's Arg records say which trailing dimensions are the core)."""

    def mark(obj):
        if formula_id in IMPLS:
            raise ValueError(f"{formula_id!r} is implemented twice")
        if callable(obj) and not isinstance(obj, type):
            obj = _batch_checked(formula_id, obj)
        IMPLS[formula_id] = obj
        try:
            obj.__cgconform_id__ = formula_id
        except AttributeError:  # a tuple of classes, say
            pass
        return obj

    return mark


def _batch_checked(formula_id: str, fn: Callable) -> Callable:
    sig = inspect.signature(fn)

    @functools.wraps(fn)
    def checked(*args, **kwargs):
        from cgconform.spec import get

        bound = sig.bind(*args, **kwargs).arguments
        batch, first = (), None
        for arg in get(formula_id).inputs:
            if arg.name not in bound or isinstance(bound[arg.name], str):
                continue
            x = bound[arg.name]
            shape = tuple(x.shape) if hasattr(x, "shape") else np.shape(x)
            if len(shape) < len(arg.shape):
                continue  # need_shape names it
            b = shape[:len(shape) - len(arg.shape)]
            try:
                batch = np.broadcast_shapes(batch, b)
            except ValueError:
                raise DomainError(arg.name, f"batch shape {b} does not broadcast with {batch} of {first}") from None
            first = first or arg.name
        if _compilable(sig, bound):
            return _compiled_call(formula_id, fn, bound)
        return _finite_inputs(formula_id, bound, fn(*args, **kwargs))

    return checked


# --- jax: compiled once per shape, for an eager caller ----------------------------------------------
#
# Eager jax dispatches every primitive on its own (tens of microseconds each, a few hundred per
# call), so on jax a function is compiled with jax.jit once per formula, input shapes and dtypes and
# string arguments, and its bad-input checks are deferred: traced, reject and refuse record the
# mask (deferred_checks) and the call raises the first DomainError the eager function would have.
# Compiled and eager must give the same bits, and XLA contracts a * b + c into an FMA where the CPU
# has one: so this is done only where a probe shows that it does not (XLA_FLAGS with
# --xla_cpu_max_isa=AVX, which the suite's harness sets, properties.target.backend_module).

_COMPILED: dict = {}  # key -> (jitted function, [(argument, rule)] of its deferred checks)
_EAGER_ONLY: set = set()  # formulas whose code reads values in Python (cannot be traced)
_JIT_EXACT: list = []  # [bool]: the probe's answer, once per process


def _compilable(sig, bound) -> bool:
    if not bound or any(p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD) for p in sig.parameters.values()):
        return False
    arrays = [v for v in bound.values() if not isinstance(v, str)]
    if not arrays or not all(array_api_compat.is_jax_array(v) and not is_traced(v) for v in arrays):
        return False  # numpy, torch, Python numbers, or inside the caller's own jit/grad
    return not _EAGER.get() and jit_matches_eager()


_EAGER = contextvars.ContextVar("cgconform_eager_jax", default=False)


@contextlib.contextmanager
def eager_jax():
    """Within the block, impl on jax runs eagerly, primitive by primitive (what it compiles must
    give the same bits: tests/test_backends.py)."""
    token = _EAGER.set(True)
    try:
        yield
    finally:
        _EAGER.reset(token)


def jit_matches_eager() -> bool:
    """Does jax.jit give eager jax's bits here: no a * b + c fused into an FMA, no 0.5 a + 0.5 b
    factored? (Compared on values where the rewritten and the plain results differ, in a vector
    long enough for SIMD.)"""
    if not _JIT_EXACT:
        import jax
        import jax.numpy as jnp

        a = jnp.asarray([1.0 + 2.0 ** -12] * 16, dtype=jnp.float32)  # a * a has a 2^-24 the product drops
        c = -(a * a)
        fused = jax.jit(lambda a, c: a * a + c)(a, c)
        # the algebraic simplifier's (a + b) 0.5 for 0.5 a + 0.5 b overflows at the largest float
        big = jnp.full((16,), jnp.finfo(jnp.float32).max, dtype=jnp.float32)
        halves = jax.jit(lambda a, b: 0.5 * a + 0.5 * b)(big, big)
        _JIT_EXACT.append(bool(jnp.all(fused == a * a + c)) and bool(jnp.all(halves == 0.5 * big + 0.5 * big)))
    return _JIT_EXACT[0]


_FOLDS: dict = {}


def folds_strings(formula_id: str, fold: Callable) -> None:
    """Register, for impl on jax compiled, how an ID's string arguments become traced arrays:
    fold(strings) -> (static key, {name: numpy array}, make), where make(traced arrays) gives the
    string arguments' stand-ins inside the compiled call; or None (no folding for these strings).
    The calls whose strings share a static key then share one compilation."""
    _FOLDS[formula_id] = fold


def _compiled_call(formula_id: str, fn, bound: dict):
    import jax

    if formula_id in _EAGER_ONLY:
        return _finite_inputs(formula_id, bound, fn(**bound))
    strings = tuple((k, v) for k, v in bound.items() if isinstance(v, str))
    arrays = {k: v for k, v in bound.items() if not isinstance(v, str)}
    fold = _FOLDS[formula_id](dict(strings)) if formula_id in _FOLDS else None
    if fold is not None:
        static, folded, make = fold
        strings = (("folded", static),)  # the key's; the values come as arrays
        arrays = {**arrays, **{"folded " + k: jax.numpy.asarray(v) for k, v in folded.items()}}
    key = (formula_id, strings, tuple((k, v.shape, v.dtype, v.weak_type) for k, v in arrays.items()))
    entry = _COMPILED.get(key)
    if entry is None:
        checks: list = []

        def run(arrays):
            if fold is not None:
                plain = {k: v for k, v in arrays.items() if not k.startswith("folded ")}
                named = {**plain, **make({k[len("folded "):]: v for k, v in arrays.items() if k.startswith("folded ")})}
            else:
                named = {**arrays, **dict(strings)}
            with deferred_checks() as sink:
                result = _finite_inputs(formula_id, named, fn(**named))
            checks[:] = [(name, rule) for _, name, rule in sink]
            # the flags as one array, stacked in the compiled program (stacking them after the call
            # was an eager jax operation per flag on every call)
            return result, (jax.numpy.stack([bad for bad, _, _ in sink]) if sink else None)

        jitted = jax.jit(run)
        try:
            out = jitted(arrays)
        except jax.errors.JAXTypeError:  # a value read in Python: this formula stays eager
            _EAGER_ONLY.add(formula_id)
            return _finite_inputs(formula_id, bound, fn(**bound))
        except DomainError:
            # raised while tracing (a shape, a sequence), where eager code may first have raised a
            # check that is only recorded here: eager says which
            return _finite_inputs(formula_id, bound, fn(**bound))
        _COMPILED[key] = entry = (jitted, checks)
    else:
        out = entry[0](arrays)
    result, flags = out
    if flags is not None:
        for bad, (name, rule) in zip(np.asarray(flags), entry[1]):
            if bad:
                raise DomainError(name, rule)
    return result


def _finite_inputs(formula_id: str, bound: dict, result):
    """Where the spec's record has conventions.FINITE_RULE for an argument: +-inf in it is a
    DomainError naming it (NaN under tracing). Checked after the call, so that the function's own
    rules (shapes first) are the ones named when both are broken."""
    from cgconform.spec import get
    from cgconform.spec.conventions import FINITE_RULE

    formula = get(formula_id)
    names = [name for name, rule in formula.bad_input if rule == FINITE_RULE]
    if not names or not _is_array(result):
        return result
    xp = namespace(result)
    for arg in formula.inputs:
        if arg.name not in names or arg.name not in bound:
            continue
        x = bound[arg.name]
        x = x if _is_array(x) else xp.asarray(np.asarray(x, dtype=np.float64).tolist())
        inf = xp.isinf(x)
        if not (is_traced(inf) or is_traced(result)) and not bool(xp.any(inf)):
            continue  # eager and all finite: one reduction, not one per element
        if len(arg.shape):
            inf = xp.any(inf, axis=tuple(range(-len(arg.shape), 0)))
        result = reject(xp, inf, result, arg.name, FINITE_RULE)
    return result


def namespace(*arrays):
    xp = array_api_compat.array_namespace(*arrays)
    if _CORRECTLY_ROUNDED.get() and array_api_compat.is_numpy_namespace(xp):
        return _CR_NUMPY
    return xp


# --- numpy with correctly rounded elementary functions ------------------------------------------
#
# impl on numpy takes sin, cos, tan, atan2 and linalg.inv from numpy, whose results differ in the
# last bit from one CPU to another (SIMD code paths, LAPACK kernels); +, -, *, /, sqrt and the
# reductions impl uses are IEEE operations in a fixed order and do not. Under
# ``correctly_rounded()`` those few come from spec.crmath instead, and impl on numpy gives the
# same bits on every machine. The vectors export runs the seed's literal versions (planted bugs,
# partly built from impl) so, to decide which tests carry the Erratum flag.

_CORRECTLY_ROUNDED = contextvars.ContextVar("cgconform_correctly_rounded", default=False)


def _numpy_namespace():
    return array_api_compat.array_namespace(np.empty(0))


class _CRLinalg:
    def __getattr__(self, name):
        return getattr(_numpy_namespace().linalg, name)

    inv = staticmethod(crmath.inv)


class _CRNumpy:
    """array_api_compat's numpy namespace, but for the elementary functions (spec.crmath)."""

    linalg = _CRLinalg()

    def __getattr__(self, name):
        return getattr(_numpy_namespace(), name)


def _elementary(fn):
    return staticmethod(lambda *args: np.asarray(fn(*args), dtype=np.result_type(*args)))


for _name in ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "log"):
    setattr(_CRNumpy, _name, _elementary(getattr(crmath, _name)))

_CR_NUMPY = _CRNumpy()


@contextlib.contextmanager
def correctly_rounded():
    """impl on numpy, within the block, with correctly rounded elementary functions: the same bits
    on every machine (slower: each element goes through mpmath)."""
    token = _CORRECTLY_ROUNDED.set(True)
    try:
        yield
    finally:
        _CORRECTLY_ROUNDED.reset(token)


def asarrays(**named):
    """Accept arrays of any supported backend, and Python numbers or nested lists (read in the
    arrays' namespace, with their floating dtype; numpy float64 when nothing is an array).
    Returns (xp, list of floating arrays) with one common floating dtype."""
    given = {k: x for k, x in named.items() if _is_array(x)}
    xp = namespace(*given.values()) if given else namespace(np.empty(0))
    floats = [x.dtype for x in given.values() if xp.isdtype(x.dtype, "real floating")]
    default = xp.result_type(*floats) if floats else xp.float64
    out = []
    for name, x in named.items():
        if name not in given:
            try:
                x = xp.asarray(np.asarray(x, dtype=np.float64).tolist(), dtype=default)
            except (TypeError, ValueError):
                raise DomainError(name, f"must be an array of real numbers, got {type(x).__name__}") from None
        if xp.isdtype(x.dtype, "bool") or xp.isdtype(x.dtype, "complex floating"):
            raise DomainError(name, f"must be real numbers, got dtype {x.dtype}")
        if not xp.isdtype(x.dtype, "real floating"):
            x = xp.astype(x, default)
        out.append(x)
    dtype = xp.result_type(*out) if len(out) > 1 else out[0].dtype
    return xp, [xp.astype(x, dtype) if x.dtype != dtype else x for x in out]


def _is_array(x) -> bool:
    try:
        array_api_compat.array_namespace(x)
        return True
    except TypeError:
        return False


def need_shape(name: str, x, core: tuple) -> None:
    """Check the trailing (core) shape; ``None`` in ``core`` matches any length."""
    shape = tuple(x.shape)
    want = "(..., " + ", ".join("n" if c is None else str(c) for c in core) + ")" if core else "(...)"
    if len(shape) < len(core) or any(c is not None and s != c for s, c in zip(shape[len(shape) - len(core):], core)):
        raise DomainError(name, f"must have shape {want}, got {shape}")


def is_traced(x) -> bool:
    """True inside jax.jit / vmap / grad tracing, where values are unknown and cannot raise."""
    cls = type(x)
    if cls.__module__.startswith("jax"):
        import jax

        return isinstance(x, jax.core.Tracer)
    return False


def reject(xp, bad, result, name: str, rule: str):
    """Bad input, element-wise: raise (eager) or give NaN (traced). ``bad`` is a boolean array
    broadcastable against ``result``'s batch shape (one trailing axis of ``result`` added if
    needed)."""
    if _DEFERRED.get() is None and (is_traced(bad) or is_traced(result)):
        while bad.ndim < result.ndim:
            bad = bad[..., None]
        return xp.where(bad, xp.asarray(float("nan"), dtype=result.dtype), result)
    refuse(xp, bad, name, rule)
    return result


def refuse(xp, bad, name: str, rule: str) -> None:
    """DomainError(name, rule) if any of ``bad``: at once when eager; after the call when compiled
    for an eager caller (_compiled_call records it); never under tracing, where the caller answers
    NaN (or False) instead."""
    sink = _DEFERRED.get()
    if sink is not None:
        sink.append((xp.any(bad), name, rule))
    elif not is_traced(bad) and bool(xp.any(bad)):
        raise DomainError(name, rule)


# the checks of a function being compiled for an eager caller: (any bad, argument, rule), in the
# order the eager function would raise them (_compiled_call)
_DEFERRED: contextvars.ContextVar = contextvars.ContextVar("cgconform_deferred_checks", default=None)


def deferring() -> bool:
    """True while a function is being compiled for an eager caller (deferred_checks)."""
    return _DEFERRED.get() is not None


@contextlib.contextmanager
def deferred_checks():
    """Within the block, reject and refuse record their checks in the list yielded instead of
    raising or giving NaN."""
    sink: list = []
    token = _DEFERRED.set(sink)
    try:
        yield sink
    finally:
        _DEFERRED.reset(token)


def unit_roundoff(xp, dtype) -> float:
    return float(xp.finfo(dtype).eps) / 2


def assemble(xp, entries, batch: tuple, core: tuple):
    """Arrays of shape ``batch`` (same dtype), row-major, as one array of shape batch + core.
    Only speed differs by backend, never values: numpy and torch write a stack along a new first
    axis contiguously (interleaving along the last axis is several times slower), viewed back as
    (..., core); XLA fuses a stack along the last axis into the computation and would copy the
    transposed view."""
    if array_api_compat.is_jax_namespace(xp):
        return xp.reshape(xp.stack(entries, axis=-1), tuple(batch) + tuple(core))
    return xp.reshape(xp.moveaxis(xp.stack(entries, axis=0), 0, -1), tuple(batch) + tuple(core))


def lastdot(xp, a, b):
    """Sum over the last axis of a * b: the plain dot product, batched. Up to 4 terms it is
    written out, summed left to right (the order numpy's reduction uses there, so the bits are
    the same), which is several times faster than reducing along a short last axis."""
    n = a.shape[-1] if a.shape[-1] == b.shape[-1] else 0
    if 1 <= n <= 4:
        s = a[..., 0] * b[..., 0]
        for i in range(1, n):
            s = s + a[..., i] * b[..., i]
        return s
    return xp.sum(a * b, axis=-1)


def native_library(x):
    """The array's own library where it has frexp/ldexp (numpy, jax.numpy, torch), else None."""
    if array_api_compat.is_torch_array(x):
        import torch

        return torch
    if array_api_compat.is_jax_array(x):
        import jax.numpy as jnp

        return jnp
    if array_api_compat.is_numpy_array(x):
        return np
    return None


def constant(x):
    """x, with no gradient through it (jax's stop_gradient, torch's detach; numpy has none): for a
    correction term of the size of u whose autodiff would go through error-free transformations,
    where the reverse pass of Veltkamp's split, f g - (f g - g), is not exact and errs by 2^-26."""
    if array_api_compat.is_torch_array(x):
        return x.detach()
    if array_api_compat.is_jax_array(x):
        import jax

        return jax.lax.stop_gradient(x)
    return x


def frexp(xp, x):
    """(f, e) with x = f 2^e, f in [0.5, 1) (0, inf and NaN as the library gives them)."""
    lib = native_library(x)
    if lib is None:
        raise TypeError(f"no frexp for {type(x).__name__}")
    return lib.frexp(x)


def times_pow2(xp, x, E):
    """x 2^E for an integer array E (|E| up to three times the exponent range), by three factors
    that are each normal powers of two (2^clip(E, emin, emax), then the same of the rest, and so
    on), so the partial products move monotonically towards the result: none overflows where the
    result does not. Exact unless the result underflows: scaling up never loses a bit (a subnormal
    x included), and scaling down rounds only where the product is subnormal (eta / 2 a step).
    Multiplying rather than ldexp(x, E): torch 2.13's ldexp has a zero gradient for E < 0."""
    fi = xp.finfo(x.dtype)
    emin = int(np.frexp(float(fi.smallest_normal))[1]) - 1  # -1022, -126
    emax = int(np.frexp(float(fi.max))[1]) - 1  # 1023, 127 (log2 of the maximum rounds up to 1024)
    for _ in range(3):  # |E| beyond three exponent ranges: 0 or inf, as the exact result rounds
        step = xp.clip(E, emin, emax)
        x = x * pow2(xp, step, x)
        E = E - step
    return x


def exponent(xp, x, nonnegative=False):
    """floor(log2 |x|) for finite nonzero x, subnormals included (0 elsewhere), exactly: frexp's
    e - 1, read from the bits where the library can reinterpret them (numpy, jax, torch: a shift
    and a few selects, where jax's frexp is some twenty operations), else from frexp."""
    fmt = _FORMATS.get(str(x.dtype).split(".")[-1])
    if fmt is None or native_library(x) is None:
        _, e = frexp(xp, x)
        ok = (x != 0) & xp.isfinite(x)
        return xp.where(ok, e - 1, xp.zeros_like(e))
    width, mant, bias = fmt
    if isinstance(x, _NUMPY_TYPES):
        E = _normal_exponent(x if nonnegative else np.abs(x), fmt)
        if E is not None:
            return E
    a = xp.abs(constant(x))  # integers come out: no gradient to carry
    sub = a < float(xp.finfo(x.dtype).smallest_normal)  # 0 and subnormals: scaled up by 2^mant+1, exactly
    a = xp.where(sub, a * float(2.0 ** (mant + 1)), a)
    biased = _bits_as(a, "int") >> mant  # the sign bit is clear
    E = biased - xp.where(sub, bias + mant + 1, bias)
    ok = (x != 0) & xp.isfinite(x)
    return xp.where(ok, E, xp.zeros_like(E))


def _normal_exponent(a, fmt):
    """exponent of a numpy array of magnitudes with no subnormal in it, from the bits alone (None
    where there is a subnormal)."""
    width, mant, bias = fmt
    b = np.asarray(a).view(_INT[width]) >> mant  # the biased exponent
    zero_or_sub = b == 0
    if np.any(zero_or_sub) and np.any(a[zero_or_sub] > 0):
        return None
    return (b - bias) * ((b - 1).view(_UINT[width]) < 2 * bias)  # 0 where b is 0 or all ones


def _from_biased(b, dtype):
    """numpy: the powers of two of the biased exponents b (each in [1, 2 bias]) in dtype."""
    width, mant, _ = _FORMATS[str(dtype)]
    b = np.asarray(b).astype(_INT[width], copy=False)
    b <<= mant  # b is a new array: k + bias
    return b.view(dtype)


def pow2(xp, k, like):
    """2^k in like's dtype, exactly, for an integer array k with 2^k a normal number of that dtype:
    built from its bits (numpy, jax, torch; several times faster than ldexp), else ldexp(1, k)."""
    fmt = _FORMATS.get(str(like.dtype).split(".")[-1])
    if fmt is None or native_library(like) is None:
        return native_library(like).ldexp(xp.ones_like(like), k)
    width, mant, bias = fmt
    if isinstance(like, _NUMPY_TYPES):
        return _from_biased(k + bias, like.dtype)
    b = _as_int(xp, k + bias, width) << mant
    return _bits_as(b, str(like.dtype).split(".")[-1])


def binade_factors(xp, E, like):
    """(2^-h, 2^(h - E)) for h = E // 2: two normal powers of two whose product is 2^-E, for any E
    that exponent gives (subnormals' included), so that x 2^-E is x * f * g exactly, no factor
    leaving the range. Multiplying rather than ldexp(x, -E): torch 2.13's ldexp has a zero
    gradient for negative exponents."""
    h = E >> 1  # E // 2 (an arithmetic shift: one operation where floor division is several on jax)
    return pow2(xp, -h, like), pow2(xp, h - E, like)


def power_of_two(xp, E, like):
    """2^E for any E that exponent gives, as the product 2^h 2^(E - h) of two normal powers (2^E
    itself may be subnormal)."""
    h = E >> 1
    return pow2(xp, h, like) * pow2(xp, E - h, like)


_FORMATS = {"float64": (64, 52, 1023), "float32": (32, 23, 127)}  # width, mantissa bits, bias
_INT = {64: np.int64, 32: np.int32}
_UINT = {64: np.uint64, 32: np.uint32}


def _binade_steps(bits: int):
    # powers of two whose greedy sums reach every exponent of the format (2^k stays normal)
    return (512, 512, 256, 128, 64, 32, 16, 8, 4, 2, 1) if bits == 53 else (64, 64, 32, 16, 8, 4, 2, 1)


def _as_int(xp, k, width):
    return xp.astype(k, xp.int64 if width == 64 else xp.int32)


def _bits_as(x, to: str):
    """x's bits reinterpreted: a float as the signed integer of its width ("int"), or an integer as
    the float dtype named."""
    width = x.dtype.itemsize * 8  # numpy's, jax's and torch's dtypes all have it
    if array_api_compat.is_torch_array(x):
        import torch

        dtype = {64: torch.int64, 32: torch.int32}[width] if to == "int" else getattr(torch, to)
        return x.view(dtype)
    if array_api_compat.is_jax_array(x):  # tracers too
        import jax
        import jax.numpy as jnp

        dtype = {64: jnp.int64, 32: jnp.int32}[width] if to == "int" else getattr(jnp, to)
        return jax.lax.bitcast_convert_type(x, dtype)
    dtype = {64: np.int64, 32: np.int32}[width] if to == "int" else np.dtype(to)
    return np.asarray(x).view(dtype)


_JITTED: dict = {}


def exact_jit(xp, name: str, fn: Callable, *arrays):
    """fn(*arrays), compiled with jax.jit on jax (once per shape and dtype), where eager jax would
    compile each of frexp's and ldexp's many primitives separately (seconds on first use of each
    shape). Only for functions of exact operations: under jit XLA contracts products and sums
    into FMAs, differently for different batch shapes, and a batch would no longer give bit for
    bit what each element alone gives."""
    if array_api_compat.is_jax_namespace(xp):
        f = _JITTED.get(name)
        if f is None:
            import jax

            f = _JITTED[name] = jax.jit(fn)
        return f(*arrays)
    return fn(*arrays)


def to_binade(xp, P):
    """(P * 2^-E, 2^E) per row (last axis), E chosen so that max|P_i| 2^-E lies in [1, 2),
    compiled once per shape on jax (exact_jit)."""
    return exact_jit(xp, "to_binade", lambda x: _to_binade(xp, x), P)


def _to_binade(xp, P):
    """(P * 2^-E, 2^E) per row (last axis), E chosen so that max|P_i| 2^-E lies in [1, 2).

    Exact: only powers of two multiply (frexp/ldexp where the library has them, else a binary
    search on the exponent), never a division (XLA divides through a reciprocal that flushes to
    zero near the top of the range). A component underflows only where its share of the row,
    P_i / max|P_j|, is itself below the smallest normal. Rows that are 0 or not finite are left
    as they are (2^E = 1)."""
    A = xp.abs(P)
    if 1 <= A.shape[-1] <= 4:  # written out: reducing along a short last axis is several times slower
        m = A[..., :1]
        for i in range(1, A.shape[-1]):
            m = xp.maximum(m, A[..., i:i + 1])
    else:
        m = xp.max(A, axis=-1, keepdims=True)
    if native_library(P) is not None:
        # m = f 2^E, f in [1, 2) (E = 0 for 0, inf and NaN)
        E = exponent(xp, m)
        f, g = binade_factors(xp, E, m)
        return P * f * g, power_of_two(xp, E, m)[..., 0]
    bits = 53 if float(xp.finfo(P.dtype).eps) == 2.0 ** -52 else 24
    one = xp.ones_like(m)
    inv = one
    for k in _binade_steps(bits):
        down = m >= 2.0 ** k
        up = (m < 2.0 ** (1 - k)) & (m > 0)
        f = xp.where(down, 2.0 ** -k * one, xp.where(up, 2.0 ** k * one, one))
        g = xp.where(down, 2.0 ** k * one, xp.where(up, 2.0 ** -k * one, one))
        P, m, inv = P * f, m * f, inv * g
    return P, inv[..., 0]


# --- numpy fast paths with the same per-element bits ------------------------------------------------
#
# impl's arithmetic is elementwise: an element's answer is a function of that element's inputs
# alone, through IEEE operations and elementary functions that numpy evaluates the same way
# wherever the element sits in an array (checked: tests/test_impl_same_bits.py). So on numpy work
# that few elements need can be done for those alone, and a vector's components can be handled as
# separate arrays (numpy's (..., 3) x (..., 1) broadcasts run a short inner loop per row, several
# times slower). Under jax.jit shapes must be static, and torch's vectorised kernels may treat the
# tail of an array apart: there everything runs on every element, as before.

def to_binade_parts(xp, parts, equivariant_within=None):
    """to_binade for vectors given as their components (a list of arrays of one shape): the same
    scaled components and 2^E, bit for bit, without stacking them.

    equivariant_within: exponents {dtype: k} for a caller whose arithmetic on the parts gives
    results scaled exactly by 2^-E when its inputs are (IEEE operations commute with powers of two
    where nothing leaves the normal range), provided every nonzero component lies within
    [2^-k, 2^k], unscaled and so scaled (then within [2^-2k, 2)). On numpy a block whose
    components all do is returned unscaled, with 2^E = 1: the caller's bits, at less cost."""
    if equivariant_within is not None and all(isinstance(p, _NUMPY_TYPES) for p in parts):
        k = equivariant_within.get(np.dtype(parts[0].dtype))
        if k is not None and all(_within_binades(np.abs(p), k) for p in parts):
            return list(parts), np.ones_like(parts[0])
    m = xp.abs(parts[0])
    for p in parts[1:]:
        m = xp.maximum(m, xp.abs(p))
    fmt = _FORMATS.get(str(m.dtype))
    if isinstance(m, _NUMPY_TYPES) and fmt is not None:
        E = _normal_exponent(m, fmt)
        if E is not None:  # 2^E itself normal
            bias, h = fmt[2], E >> 1  # h = E // 2
            f, g = _from_biased(bias - h, m.dtype), _from_biased((h - E) + bias, m.dtype)
            return [p * f * g for p in parts], _from_biased(E + bias, m.dtype)
    if native_library(m) is None:
        s, inv = to_binade(xp, xp.stack(parts, axis=-1))
        return [s[..., i] for i in range(len(parts))], inv
    E = exponent(xp, m, nonnegative=True)
    f, g = binade_factors(xp, E, m)
    return [p * f * g for p in parts], power_of_two(xp, E, m)


def _within_binades(a, k):
    """Every element of a (magnitudes) 0 or within [2^-k, 2^k] (NaN is not): two reductions, and a
    pass only where a zero is present."""
    if a.size == 0:
        return True
    if not a.max() <= 2.0 ** k:
        return False
    return bool(a.min() >= 2.0 ** -k) or bool(np.all((a >= 2.0 ** -k) | (a == 0)))


def branches(xp, masks, cases):
    """Piecewise evaluation, elementwise. ``cases`` is a list of (fn, args), one more than ``masks``:
    where masks[k] is the first true mask, the outputs of fn_k(*args_k); where none is, those of the
    last case. Each fn maps arrays of one batch shape (its args, of the masks' shape) elementwise to
    a tuple of arrays of that shape.

    numpy: each fn runs only on its own elements (its args gathered by index, its outputs scattered
    back), so a costly branch costs only where it is taken; an element gets the bits it would get
    among all (see above). Elsewhere every fn runs on every element and where selects: there each
    fn must be safe on the elements it does not own (no error, and no NaN that a gradient would
    carry back through the where: guard)."""
    arrays = [*masks, *(a for _, args in cases for a in args)]
    if not (masks and all(isinstance(a, _NUMPY_TYPES) for a in arrays)):
        results = [fn(*args) for fn, args in cases]
        out = list(results[-1])
        for m, res in zip(reversed(masks), reversed(results[:-1])):
            out = [xp.where(m, r, o) for r, o in zip(res, out)]
        return tuple(out)
    shape = arrays[0].shape
    if any(a.shape != shape for a in arrays):
        shape = tuple(np.broadcast_shapes(*(a.shape for a in arrays)))
    size = int(np.prod(shape, dtype=np.int64))
    owned, taken = [], None  # each case's elements: its mask and no earlier one
    for m in masks:
        m = _flat(m, shape)
        owned.append(m if taken is None else m & ~taken)
        taken = m if taken is None else taken | m
    owned.append(~taken)
    counts = [int(np.count_nonzero(o)) for o in owned]
    out = None
    for (fn, args), mine, count in zip(cases, owned, counts):
        if count == size:  # one case for every element: no gather, no scatter
            return tuple(np.reshape(np.broadcast_to(r, (size,)), shape) for r in fn(*(_flat(a, shape) for a in args)))
        if count == 0:
            continue
        idx = np.flatnonzero(mine)
        res = fn(*(np.take(_flat(a, shape), idx) for a in args))
        if out is None:
            out = [np.empty(size, dtype=np.asarray(r).dtype) for r in res]
        for o, r in zip(out, res):
            o[idx] = r
    return tuple(np.reshape(o, shape) for o in out)


_NUMPY_TYPES = (np.ndarray, np.generic)


def _flat(a, shape):
    """a broadcast to shape, flattened (a view where it can be)."""
    if a.shape != shape:
        a = np.broadcast_to(a, shape)
    return a if a.ndim == 1 else np.reshape(a, (-1,))


def guard(xp, use, x, other=1):
    """where(use, x, other), other 1 or 0; on numpy x itself where use is all true (no pass over the
    data). A branch's guards: off numpy branches runs a branch on every element, and an unsafe value
    on one it does not own (0/0, say) would put NaN into gradients through the where; on numpy the
    branch sees its own elements alone and the guard costs nothing."""
    if isinstance(use, _NUMPY_TYPES) and bool(np.all(use)):
        return x
    return xp.where(use, x, xp.ones_like(x) if other == 1 else xp.zeros_like(x))


BLOCK = 1 << 14  # elements: a block's temporaries (a few dozen) stay within the caches


class Entries(NamedTuple):
    """An output of a blockwise fn: arrays of the batch shape, row-major, that come back as one
    array of shape batch + core: a vector's contiguous, a matrix's as assemble lays it out. A
    matrix's may come as an iterator, computed one at a time: on numpy each is then written into the
    output before the next is computed, so that few of a block's temporaries are alive at once."""
    arrays: tuple
    core: tuple


def _assembled(xp, e: Entries):
    arrays = xp.broadcast_arrays(*e.arrays)
    if len(e.core) == 1:
        return xp.stack(arrays, axis=-1)
    return assemble(xp, arrays, tuple(arrays[0].shape), e.core)


def blockwise(xp, fn, *args, block=BLOCK):
    """fn(*args), for fn mapping arrays of one batch shape (the args', broadcast) elementwise to a
    tuple of outputs: arrays whose leading dimensions are that shape, or Entries. numpy: ``block``
    elements of the flattened batch at a time, written into the outputs, so that a block's many
    temporaries stay in cache and none of them is as large as the batch (allocating and first
    touching fresh memory costs more than the arithmetic on it); the same bits per element.
    Elsewhere fn(*args) at once."""
    shape = None
    if all(isinstance(a, _NUMPY_TYPES) for a in args):
        shape = tuple(np.broadcast_shapes(*(a.shape for a in args)))
    size = None if shape is None else int(np.prod(shape, dtype=np.int64))
    if size is None or size <= block:
        return tuple(_assembled(xp, r) if isinstance(r, Entries) else r for r in fn(*args))
    flat = [_flat(a, shape) for a in args]
    outs = None
    for lo in range(0, size, block):
        hi = min(lo + block, size)
        # each block's arguments contiguous (components of a (..., k) array are strided)
        res = fn(*(np.ascontiguousarray(a[lo:hi]) for a in flat))
        outs = outs or [None] * len(res)
        for k, r in enumerate(res):
            if not isinstance(r, Entries):
                if outs[k] is None:  # laid out as the block's result
                    outs[k] = np.empty_like(r, shape=(size,) + tuple(r.shape[1:]))
                outs[k][lo:hi] = r
            elif len(r.core) == 1:  # a vector's entries side by side (C order)
                arrays = np.broadcast_arrays(*r.arrays)
                if outs[k] is None:
                    outs[k] = np.empty((size, len(arrays)), dtype=np.result_type(*arrays))
                np.stack(arrays, axis=-1, out=outs[k][lo:hi])
            else:  # a matrix's each in a row of its own: the batch-minor layout assemble gives
                for j, a in enumerate(r.arrays):
                    if outs[k] is None:
                        outs[k] = np.empty((math.prod(r.core), size), dtype=np.asarray(a).dtype)
                    outs[k][j, lo:hi] = a
    return tuple(np.reshape(o if len(r.core) == 1 else np.moveaxis(o, 0, -1), shape + tuple(r.core))
                 if isinstance(r, Entries) else np.reshape(o, shape + tuple(o.shape[1:])) for o, r in zip(outs, res))
