"""Targets: anything the laws can be run against. A target takes and returns numpy arrays at its
edge (it converts to its own library, and to its own conventions, inside ``call``)."""
from __future__ import annotations

import importlib
import importlib.util
import os
import platform
import shlex
from typing import Callable

import numpy as np

from cgconform.spec.errors import AffineTypeError, DomainError

BACKENDS = ("numpy", "jax", "torch")
DTYPES = ("float32", "float64")


class Unsupported(Exception):
    """The target does not implement this spec ID."""


class TargetError(Exception):
    """The target raised something other than the spec's DomainError: a crash on an input is a
    finding (the law fails), unlike an exception in a law's own code (an error of the suite)."""

    def __init__(self, original: BaseException):
        super().__init__(f"{type(original).__name__}: {original}")
        self.original = original


class Target:
    """Base class. Subclasses set ``name`` and ``version`` and implement ``ops``: a dict from spec
    ID to a callable taking the spec's inputs as numpy arrays (keyword arguments named as in the
    spec) and returning a numpy array (or, for kind outputs, a string)."""

    name = "target"
    version = ""
    flushes_subnormals = False  # FTZ/DAZ arithmetic; see properties.accuracy.flushes
    # cgconform's own impl must reject bad input with a DomainError naming the argument; another
    # library's own exceptions count as rejecting (reported as behaviour)
    strict_errors = False
    conventions = "cgconform canonical (spec/conventions.py)"
    dtypes = DTYPES  # the dtypes the target computes in; laws are not run in the others
    # what the target documents doing with bad input instead of rejecting it: {input kind ("quaternion", "rotation
    # matrix"), spec ID, or (spec ID, argument): "normalises" (q / |q|) | "projects" (the orthogonal polar factor)
    # | "other"}; None: nothing declared (impl rejects). The policy laws (properties/policies.py) judge it
    bad_input_policy: dict | None = None
    # an autodiff target defines ``vjp(formula_id, weights, **inputs) -> {input name: gradient}``,
    # d/dx of sum(weights * f(x)) by its own autodiff; the gradient laws run only where it exists
    vjp = None
    vjp_ids = None  # the IDs vjp has, where it lacks some ops' (None: all of them)

    def can(self, capability: str, formula_id: str) -> bool:
        """Whether the target has ``capability`` (an attribute such as vjp) for this ID."""
        if getattr(self, capability, None) is None:
            return False
        ids = getattr(self, f"{capability}_ids", None)
        return ids is None or formula_id in ids

    def ops(self) -> dict[str, Callable]:
        raise NotImplementedError

    def variants(self) -> dict[str, dict[str, Callable]]:
        """Other APIs of the same library for some of its ops (a batched function beside the scalar
        one, a single-item path beside a stack): variant name -> {spec ID: op}, each op as in
        ``ops``. Each variant is a target judged on its own, ``VariantTarget(self, name)``, called
        ``name[variant]`` (``make_target("pytransform3d[batch]")``). None by default."""
        return {}

    def variant_vjp(self, variant: str):
        """The variant's own vector-Jacobian product (as ``vjp``, for the variant's ops), or None:
        the base's gradients are not a variant's, so a variant has none unless it gives one."""
        return None

    def _variants(self) -> dict[str, dict[str, Callable]]:
        cache = getattr(self, "_variants_cache", None)
        if cache is None:
            cache = self._variants_cache = {k: dict(v) for k, v in self.variants().items()}
        return cache

    def supports(self, formula_id: str) -> bool:
        return formula_id in self._ops()

    def _ops(self):
        cache = getattr(self, "_ops_cache", None)
        if cache is None:
            cache = self._ops_cache = dict(self.ops())
        return cache

    def call(self, formula_id: str, **inputs):
        try:
            fn = self._ops()[formula_id]
        except KeyError:
            raise Unsupported(f"{self.name} does not implement {formula_id}") from None
        try:
            return fn(**inputs)
        except (DomainError, Unsupported):  # Unsupported from an op: it lacks this choice (a sequence)
            raise
        except Exception as e:
            raise TargetError(e) from e

    def __repr__(self):
        return f"<target {self.name}>"


def backend_module(backend: str):
    """Import a backend (jax with float64 enabled), or raise ImportError with the reason."""
    if backend == "numpy":
        return np
    if backend == "jax":
        set_suite_xla_flags()
        import jax

        jax.config.update("jax_enable_x64", True)  # float64 is asked for; float32 stays float32
        _compilation_cache(jax)
        import jax.numpy as jnp

        return jnp
    if backend == "torch":
        return importlib.import_module("torch")
    raise ValueError(f"unknown backend {backend!r}; one of {BACKENDS}")


# XLA as the suite runs it, so that jax.jit gives eager jax's bits and impl compiles its functions
# on jax (impl.core, _compiled_call; tests/test_backends.py compares): on x86-64 at the AVX level,
# with no FMA to contract a * b + c into (and no result depending on AVX2 or AVX-512); without the
# algebraic simplifier, which rewrites 0.5 A + 0.5 B as (A + B) 0.5 (overflowing where eager does
# not), and without excess precision. The suite's calls are on a few elements, where compiling is
# nearly all the cost: LLVM's optimiser is turned down (which halves it; without fast-math it
# changes no result), and the fusions are emitted by XLA's older, plainer emitters (a compilation
# then takes about 40% less time here; IEEE operations in the same order either way).
SUITE_XLA_FLAGS = ("--xla_cpu_max_isa=AVX", "--xla_disable_hlo_passes=algsimp", "--xla_allow_excess_precision=false",
                   "--xla_backend_optimization_level=0", "--xla_llvm_disable_expensive_passes=true",
                   "--xla_cpu_use_fusion_emitters=false")


def _compilation_cache(jax) -> None:
    """jax's persistent compilation cache, shared by the processes of a run and kept for the next:
    impl compiles each call once per shape on jax, and compiling is most of what is left of its
    time. CGCONFORM_JAX_CACHE names the folder (empty: none); by default ~/.cache/cgconform/jax.
    The cache is keyed by the program, jaxlib's version and the XLA flags, so a hit is the same
    binary a compilation would give."""
    if jax.config.jax_compilation_cache_dir is not None:
        return  # the caller's own
    folder = os.environ.get("CGCONFORM_JAX_CACHE")
    if folder is None:
        folder = os.path.join(os.path.expanduser("~"), ".cache", "cgconform", "jax")
    if folder:
        jax.config.update("jax_compilation_cache_dir", folder)
        jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
        if importlib.util.find_spec("filelock") is not None:
            # a size limit makes jax lock the folder on every read and write: the processes of a
            # run write it at once (without one a reader may see a half-written entry, which jax
            # only warns of and compiles again)
            jax.config.update("jax_compilation_cache_max_size", 2 ** 30)


def set_suite_xla_flags() -> None:
    """SUITE_XLA_FLAGS added to XLA_FLAGS (before jax's first computation in the process; later
    they have no effect), but for those the environment sets itself."""
    x86 = platform.machine().lower() in ("x86_64", "amd64")
    flags = os.environ.get("XLA_FLAGS", "")
    extra = [f for f in SUITE_XLA_FLAGS if f.split("=")[0] not in flags and (x86 or "max_isa" not in f)]
    if extra:
        os.environ["XLA_FLAGS"] = " ".join([flags, *extra]).strip()


def backend_version(backend: str) -> str:
    mod = backend_module(backend)
    if backend == "jax":
        import jax

        return jax.__version__
    return mod.__version__


def to_backend(backend: str, x: np.ndarray):
    x = np.asarray(x)
    if backend == "numpy":
        return x.copy()
    if backend == "jax":
        return backend_module("jax").asarray(x)
    torch = backend_module("torch")
    return torch.from_numpy(np.array(x, copy=True))


def from_backend(x) -> np.ndarray:
    if hasattr(x, "detach"):
        return x.detach().cpu().numpy()
    return np.asarray(x)


def backend_vjp(backend: str, fn: Callable, inputs: dict, weights) -> dict:
    """d/dx of sum(weights * fn(x)) for each array input x of ``fn`` (a function of backend
    tensors), by the backend's autodiff: jax.vjp or torch's backward."""
    names = [k for k, v in inputs.items() if not isinstance(v, str)]
    fixed = {k: v for k, v in inputs.items() if isinstance(v, str)}
    if backend == "jax":
        mod = backend_module("jax")
        args = [mod.asarray(np.asarray(inputs[n])) for n in names]
        grads = _jax_vjp(fn, names, fixed, args)(args, np.asarray(weights, dtype=np.float64))
        return {n: np.asarray(g) for n, g in zip(names, grads)}
    if backend == "torch":
        torch = backend_module("torch")
        args = {n: torch.tensor(np.array(inputs[n], copy=True), requires_grad=True) for n in names}
        out = fn(**args, **fixed)
        out.backward(torch.tensor(np.asarray(weights), dtype=out.dtype).reshape(out.shape))
        return {n: (a.grad.numpy() if a.grad is not None else np.zeros(a.shape, a.detach().numpy().dtype))
                for n, a in args.items()}
    raise ValueError(f"{backend} has no autodiff")


_VJPS: dict = {}


def _jax_vjp(fn, names, fixed, args):
    """(args, weights) -> the vjp of fn at args, compiled once per function, shapes and string
    arguments where jax.jit gives eager jax's bits (impl.core.jit_matches_eager): eager, jax.vjp
    traces every primitive of impl anew on each call, about a second a call."""
    import jax

    from cgconform.impl.core import jit_matches_eager

    def pulled(args, weights):
        out, pull = jax.vjp(lambda *a: fn(**dict(zip(names, a)), **fixed), *args)
        # the output's dtype, which may differ from the inputs' (jaxlie's apply is float64 on float32)
        return pull(weights.astype(out.dtype).reshape(out.shape))

    def eager(args, weights):
        return pulled(args, jax.numpy.asarray(weights))

    if not jit_matches_eager():
        return eager
    key = (fn, tuple(names), tuple(sorted(fixed.items())), tuple((a.shape, a.dtype) for a in args))
    if key not in _VJPS:
        _VJPS[key] = jax.jit(pulled)
    jitted = _VJPS[key]

    def compiled(args, weights):
        try:
            return jitted(args, weights)
        except jax.errors.JAXTypeError:  # a library's op that reads a value in Python: eager vjp
            _VJPS[key] = eager
            return eager(args, weights)

    return compiled


def probe_flush(backend: str) -> bool:
    """True when the backend's arithmetic flushes subnormals to zero (XLA on CPU does)."""
    tiny = np.array([np.finfo(np.float64).smallest_subnormal * 4], dtype=np.float64)
    return bool(from_backend(to_backend(backend, tiny) * 1.0)[0] == 0)


class ImplTarget(Target):
    """cgconform's own impl, on one backend."""

    strict_errors = True

    def __init__(self, backend: str = "numpy"):
        if backend not in BACKENDS:
            raise ValueError(f"unknown backend {backend!r}; one of {BACKENDS}")
        self.backend = backend
        self.name = f"impl-{backend}"
        backend_module(backend)  # ImportError here if the backend is not installed
        self.version = backend_version(backend)
        self.flushes_subnormals = probe_flush(backend)
        if backend == "numpy":
            self.vjp = None  # no autodiff: the gradient laws skip it

    def ops(self):
        from cgconform.impl import IMPLS

        return {fid: self._wrap(fid, fn) for fid, fn in IMPLS.items()}

    def _wrap(self, fid, fn):
        if isinstance(fn, tuple):  # the typed layer: (Point, Vector) classes
            return lambda **kw: typed_probe(fn, self.backend, **kw)

        def call(**inputs):
            args = {k: v if isinstance(v, str) else to_backend(self.backend, v) for k, v in inputs.items()}
            return from_backend(fn(**args))

        return call

    def vjp(self, formula_id: str, weights, **inputs) -> dict:
        if self.backend == "numpy":
            raise Unsupported("numpy has no autodiff")
        from cgconform.impl import IMPLS

        return backend_vjp(self.backend, IMPLS[formula_id], inputs, weights)


def typed_probe(classes, backend: str, op: str, left: str, right):
    """Apply ``op`` to values of kinds ``left`` and ``right`` (None for a unary op) built with the
    typed layer ``classes = (Point, Vector)``; return the result's kind, or 'error' when the
    layer raises AffineTypeError. Any other outcome is returned as it is, for the law to judge."""
    Point, Vector = classes

    def make(kind):
        coords = to_backend(backend, np.array([1.0, 2.0, 3.0]))
        if kind == "point":
            return Point(coords)
        if kind == "vector":
            return Vector(coords)
        return 2.0

    a = make(left)
    b = make(right) if right is not None else None
    try:
        if op == "+":
            r = a + b
        elif op == "-":
            r = a - b
        elif op == "*":
            r = a * b
        elif op == "neg":
            r = -a
        else:
            raise ValueError(op)
    except AffineTypeError:
        return "error"
    if isinstance(r, Point):
        return "point"
    if isinstance(r, Vector):
        return "vector"
    return f"untyped {type(r).__name__}"


class OverrideTarget(Target):
    """Another target with some operations replaced: how planted bugs are run."""

    def __init__(self, base: Target, overrides: dict[str, Callable], name: str):
        self.base = base
        self.overrides = overrides
        self.name = name
        self.version = base.version
        self.flushes_subnormals = base.flushes_subnormals
        self.strict_errors = base.strict_errors
        self.dtypes = base.dtypes
        self.vjp = base.vjp
        # the base's gradients are not the overrides' (TensorOverride, in tests, brings its own)
        base_ids = base.vjp_ids if base.vjp_ids is not None else base._ops()
        self.vjp_ids = None if base.vjp is None else tuple(i for i in base_ids if i not in overrides)

    def ops(self):
        ops = dict(self.base._ops())
        ops.update(self.overrides)
        return ops



class VariantTarget(Target):
    """One API variant of a target (``base.variants()[variant]``) as a target of its own, called
    ``base.name[variant]``: exactly the variant's ops, with the base's version, dtypes, conventions
    and error policy; no gradients unless the variant gives its own (``base.variant_vjp``) and no
    documented deviations (the base's are its own API's). KeyError, naming the variants there are,
    for a variant the base does not have."""

    def __init__(self, base: Target, variant: str):
        have = base._variants()
        if variant not in have:
            raise KeyError(f"{base.name} has no variant {variant!r}; its variants: "
                           + (", ".join(sorted(have)) or "none"))
        self.base, self.variant = base, variant
        self.name = f"{base.name}[{variant}]"
        self._variant_ops = have[variant]
        for attr in ("version", "flushes_subnormals", "strict_errors", "dtypes", "conventions", "docs"):
            setattr(self, attr, getattr(base, attr, getattr(Target, attr, "")))
        if hasattr(base, "bad_input_policy"):
            self.bad_input_policy = base.bad_input_policy
        self.vjp = base.variant_vjp(variant)
        self.vjp_ids = None
        # the name a replay command gives (the worker gives the name it was asked for): quoted, as
        # brackets are a shell glob
        self.replay_name = shlex.quote(self.name)

    def describe_conventions(self) -> str:
        describe = getattr(self.base, "describe_conventions", None)
        return describe() if describe is not None else self.conventions

    def ops(self):
        return dict(self._variant_ops)

    def variants(self):
        return {}
