"""Adapters: other libraries as cgconform targets.

An adapter wraps one library. It declares which spec IDs it implements (``ops``), the library's
conventions (quaternion order, active or passive, row or column vectors, Euler naming, units) and
converts to the spec's canonical ones at its edge, inside each op: nothing in impl or the laws
knows about any library. Each op takes the spec's inputs as numpy arrays (keyword arguments
named as in ``cgconform spec show ID``; batch dimensions first) and returns a numpy array.

The base class finds the library (a TargetUnavailable, an ImportError, when it is not installed
or its import raises: `run` skips the target with that reason, `check` exits 2) and its version,
and offers the edge helpers every adapter needs: quaternion reordering, per-item loops for
libraries that take one rotation at a time, name look-ups across library versions, dtype
handling. ``TensorAdapter`` is for autodiff libraries
(torch, jax): ops written once on tensors give both the numpy ops and the vector-Jacobian
products the gradient laws use."""
from __future__ import annotations

import importlib.metadata
import inspect
from typing import Callable

import numpy as np

from cgconform.properties import Target
from cgconform.properties.target import backend_module, backend_vjp, from_backend, to_backend


class Adapter(Target):
    library = ""  # the module to import, e.g. "scipy.spatial.transform"
    distribution = ""  # the installed distribution whose version is reported, e.g. "scipy"
    docs = ""  # the library's documentation (what its conventions are taken from)
    # quaternion order, active/passive, vectors, euler naming, units, bad-input policy as documented
    conventions: dict = {}
    # the dtypes the library computes in; a float64-only library is not run in float32 (its
    # answers would be float64 ones rounded at the edge, which says nothing of float32 arithmetic)
    dtypes = ("float32", "float64")
    # law name -> URL: a failure of this law is the library's documented, deliberate behaviour
    # (a non-unit quaternion normalised, a non-orthogonal matrix projected, ...). Still reported.
    documented: dict = {}

    def __init__(self):
        from cgconform.crosscheck.targets import import_library

        # TargetUnavailable: not installed, or installed but its import raised (with the reason)
        self.module = import_library(self.library, self.distribution)
        self.version = self.library_version()

    def library_version(self) -> str:
        try:
            return importlib.metadata.version(self.distribution or self.library.split(".")[0])
        except importlib.metadata.PackageNotFoundError:
            return getattr(self.module, "__version__", "")

    def describe_conventions(self) -> str:
        c = self.conventions
        return "; ".join(f"{k}: {v}" for k, v in c.items()) if isinstance(c, dict) else str(c)


def keywords(fn) -> frozenset:
    """The parameter names of ``fn``'s signature: how an adapter tells a library's versions apart
    (an option added, renamed or with a new default) and passes each option explicitly; empty for
    a function without a signature (a cython method), where the adapter does the work itself."""
    try:
        return frozenset(inspect.signature(fn).parameters)
    except (TypeError, ValueError):
        return frozenset()


def lookup(obj, *names, required=False):
    """The first of ``names`` (dotted paths allowed) that ``obj`` has: libraries rename functions
    across versions (scipy's as_dcm became as_matrix, kornia's angle_axis became axis_angle), so
    adapters look names up instead of assuming one. None when there is none (that op is left
    out), or AttributeError naming all of them when ``required``."""
    for name in names:
        cur = obj
        for part in name.split("."):
            cur = getattr(cur, part, None)
            if cur is None:
                break
        if cur is not None:
            return cur
    if required:
        raise AttributeError(f"{getattr(obj, '__name__', obj)!r} has none of {', '.join(names)}")
    return None


# --- quaternion order at the edge: the spec's is [w, x, y, z] ------------------------------------

def _concat_last(parts, like):
    """Concatenate along the last axis in ``like``'s array namespace (torch, jax or numpy), so the
    reordering keeps the autodiff graph of a tensor input."""
    mod = type(like).__module__
    if mod.startswith("torch"):
        import torch

        return torch.cat(parts, dim=-1)
    if mod.startswith("jax"):  # jax arrays and tracers
        import jax.numpy as jnp

        return jnp.concatenate(parts, axis=-1)
    return np.concatenate(parts, axis=-1)


def _as_array(q):
    mod = type(q).__module__
    return q if mod.startswith(("torch", "jax")) else np.asarray(q)


def wxyz_to_xyzw(q):
    """The spec's [w, x, y, z] -> scalar last [x, y, z, w]; numpy, jax or torch in, the same out."""
    q = _as_array(q)
    return _concat_last([q[..., 1:], q[..., :1]], q)


def xyzw_to_wxyz(q):
    """Scalar last [x, y, z, w] -> the spec's [w, x, y, z]; numpy, jax or torch in, the same out."""
    q = _as_array(q)
    return _concat_last([q[..., 3:], q[..., :3]], q)


# --- axis-angle at the edge: the spec's is [theta, ax, ay, az] ---------------------------------

def theta_axis(theta, axis) -> np.ndarray:
    """The spec's axis-angle layout [theta, ax, ay, az] from a library's (theta, axis) answer
    (batch dims allowed; theta's shape is the axis' without its last dim)."""
    axis = np.asarray(axis)
    theta = np.asarray(theta)
    theta = np.broadcast_to(theta[..., None], axis.shape[:-1] + (1,))
    return np.concatenate([theta, axis], axis=-1)


# --- Euler sequences a library has only some of ---------------------------------------------------

def only_sequences(mapping: dict, library: str) -> Callable:
    """``seq -> mapping[seq]`` for the Euler sequences a library has (the value is whatever the
    adapter needs to call it: an angle order, a library name); any other sequence raises
    Unsupported (the case is then not counted)."""
    from cgconform.properties.target import Unsupported

    def pick(seq):
        try:
            return mapping[seq]
        except (KeyError, TypeError):
            raise Unsupported(f"{library} has no Euler sequence {seq!r} (only {', '.join(mapping)})") from None

    return pick


def as_dtype_of(out, like) -> np.ndarray:
    """The library's answer as a numpy array in the input's dtype. A library that computes in a
    wider type is rounded once here; one that returns a narrower type is a finding the laws see
    (nothing is widened)."""
    out = np.asarray(out)
    like = np.asarray(like)
    if out.dtype.kind == "f" and like.dtype.kind == "f" and out.dtype.itemsize > like.dtype.itemsize:
        return out.astype(like.dtype)
    return out


def in_input_dtype(fn: Callable, convert: Callable = np.asarray, back: Callable = np.asarray) -> Callable:
    """An op at the dtype edge: array inputs converted with ``convert`` (strings such as an Euler
    sequence pass as they are), the answer brought back with ``back`` and returned in the dtype of
    the first float input (``as_dtype_of``: a library computing in float64 is rounded once here)."""

    def call(**inputs):
        like = next((v for v in inputs.values() if isinstance(v, np.ndarray) and v.dtype.kind == "f"), None)
        args = {k: v if isinstance(v, str) else convert(v) for k, v in inputs.items()}
        out = back(fn(**args))
        return as_dtype_of(out, like) if like is not None else out

    return call


def unit_only(fn: Callable, *names: str) -> Callable:
    """An op whose library has it for unit quaternions only (a composition of rotations standing for
    quat.mul, a rotation inverse for quat.inverse): inputs off unit by more than the spec's 8u raise
    Unsupported, so the laws judge it where it speaks and do not count the rest. (Traced values,
    inside a vjp, are not checked: the value was checked first.)"""
    from cgconform.properties.target import Unsupported

    def op(**kw):
        for n in names:
            try:
                a = np.asarray(kw[n])
            except Exception:  # a tracer
                continue
            if a.dtype.kind == "f":
                u = np.finfo(a.dtype).eps / 2
                if np.any(np.abs(np.sqrt(np.sum(a.astype(np.float64) ** 2, axis=-1)) - 1) > 8 * u):
                    raise Unsupported(f"{n} is not a unit quaternion: the library has this for rotations only")
        return fn(**kw)

    return op


def per_item(fn: Callable, cores: dict, out_core: tuple) -> Callable:
    """Batch a library function that takes one item at a time: ``cores`` maps each array argument
    to its core shape (e.g. {"q": (4,)}); the leading dimensions are broadcast and looped over, and
    each answer (core shape ``out_core``) is stacked back. Other keyword arguments pass through."""

    def batched(**kw):
        arrays = {k: np.asarray(v) for k, v in kw.items() if k in cores}
        rest = {k: v for k, v in kw.items() if k not in cores}
        batch = np.broadcast_shapes(*(a.shape[:a.ndim - len(cores[k])] for k, a in arrays.items()))
        dtype = np.result_type(*arrays.values())
        out = np.empty(batch + tuple(out_core), dtype=np.float64)
        for idx in np.ndindex(*batch):
            item = {k: np.broadcast_to(a, batch + a.shape[a.ndim - len(cores[k]):])[idx] for k, a in arrays.items()}
            out[idx] = np.asarray(fn(**item, **rest), dtype=np.float64).reshape(out_core)
        return out.astype(dtype) if dtype.kind == "f" else out

    return batched


class TensorAdapter(Adapter):
    """An adapter for a library on an autodiff backend (``backend`` "torch" or "jax"). Subclasses
    implement ``tensor_ops``: spec ID -> function of backend tensors (keyword arguments as in the
    spec; string choices as they are) returning a tensor in the spec's conventions. The numpy ops
    and the vector-Jacobian products are derived from them."""

    backend = "torch"

    def __init__(self):
        from cgconform.crosscheck.targets import unavailable

        try:
            backend_module(self.backend)
        except Exception as e:  # noqa: BLE001 - kornia without torch: kornia is installed, its import fails
            raise unavailable(e, self.library, self.distribution) from e
        super().__init__()

    def tensor_ops(self) -> dict[str, Callable]:
        raise NotImplementedError

    def _tensor_ops(self):
        cache = getattr(self, "_tensor_cache", None)
        if cache is None:
            cache = self._tensor_cache = dict(self.tensor_ops())
        return cache

    def ops(self):
        return {fid: self._numpy_op(fn) for fid, fn in self._tensor_ops().items()}

    def _numpy_op(self, fn):
        return in_input_dtype(fn, lambda v: to_backend(self.backend, v), from_backend)

    def vjp(self, formula_id: str, weights: np.ndarray, **inputs) -> dict:
        """d/dx of sum(weights * op(x)) for each array input x, by the library's own autodiff."""
        return backend_vjp(self.backend, self._tensor_ops()[formula_id], inputs, weights)
