"""jax.scipy.spatial.transform (JAX's port of scipy's Rotation and Slerp) as a cgconform target,
with jax's autodiff for the gradient laws. The op table is scipy's (scipy_rotation.RotationAPI):
the same API on jax arrays. What jax lacks: align_vectors (so no rotation.align), scalar_first in
from_quat (reordered at the edge); Slerp is built with Slerp.init. No quat.conjugate (as scipy:
the API has none, and inv() acts on q / |q|)."""
from __future__ import annotations

from cgconform.properties.target import probe_flush

from . import TensorAdapter
from .scipy_rotation import NORMALISES_Q, RotationAPI

_JAX_DOCS = "https://docs.jax.dev/en/latest/_autosummary/jax.scipy.spatial.transform.Rotation.html"


class JaxRotation(RotationAPI, TensorAdapter):
    name = "jax-scipy"
    backend = "jax"
    library = "jax.scipy.spatial.transform"
    distribution = "jax"
    docs = _JAX_DOCS
    conventions = {
        "quaternion": "Hamilton, scalar last [x, y, z, w] (as scipy; as_quat has scalar_first, "
                      "from_quat does not); sign as stored",
        "rotations": "active (apply(v) = R v), column vectors; p * q = apply q then p",
        "euler": "'XYZ' upper case intrinsic, 'xyz' lower case extrinsic, all 24; lock detected at "
                 "|middle - lock| <= 1e-7 (any dtype), third angle 0 there; every angle wrapped "
                 "to [-pi, pi)",
        "units": "radians (degrees=True optional)",
        "bad input": "no checks (jit-friendly): from_quat divides by |q| (zero: NaN), from_matrix "
                     "takes any matrix (no orthogonalisation), Slerp extrapolates outside its times",
        "dtype": "float32 and float64 kept (jax_enable_x64 set by the backend loader)",
    }
    # jax's page defers to scipy's (its methods' docstrings are scipy's): the same normalisation
    # (so the gradients of mul and inv are those of q / |q| too); that jax never orthogonalises a
    # matrix is not documented: a finding, not marked. Cited: jax's own page.
    # the policy laws: from_quat's docstring is scipy's ("Each quaternion will be normalized to unit norm");
    # no orthogonalisation of a matrix is documented as scipy's is, so none is declared
    bad_input_policy = {"quaternion": "normalises"}
    documented = {
        **{law: _JAX_DOCS for law in NORMALISES_Q + ("quat.mul:gradient", "quat.inverse:gradient")},
    }

    def __init__(self):
        super().__init__()
        import jax.numpy as jnp

        self.xp = jnp
        # XLA on CPU flushes subnormals (the laws then allow for it, as for impl-jax)
        self.flushes_subnormals = probe_flush(self.backend)

    def tensor_ops(self):
        # Slerp under jax.jit: its vmap over Slerp.init/__call__ is dozens of small eager ops per
        # call (measured: quat.slerp laws 6 s CPU jitted vs 23 s eager). The others stay eager:
        # jit's compile per shape, sequence and dtype cost more than it saved (euler.from_quat
        # laws 49 s jitted vs 24 s eager, quat.to_matrix 28 s vs 16 s)
        import jax

        ops = self.rotation_ops()
        ops["quat.slerp"] = jax.jit(ops["quat.slerp"])
        return ops

    def _pairs(self, fn, out_core, **arrays):
        # one Slerp per pair of keys: jax's own batching (vmap) over the flattened batch, so the
        # gradient flows through it
        import jax

        names = list(arrays)
        return self._flat(lambda **flat: jax.vmap(lambda *items: fn(**dict(zip(names, items))))(
            *(flat[n] for n in names)), out_core, **arrays)
