"""impl on numpy, jax and torch: batched over leading dimensions, jit-able, differentiable, and
accurate under jit too."""
import numpy as np
import pytest

from cgconform.impl import IMPLS
from cgconform.properties import BACKENDS, ImplTarget
from cgconform.properties.accuracy import flat, measure
from cgconform.properties.target import backend_module
from cgconform.spec import all_formulas
from cgconform.spec import exact as X

from .samples import sample

ARRAY_IDS = [f for f in all_formulas() if not (f.output.kind == "kind")]
DIFF_IDS = [f for f in ARRAY_IDS if f.differentiable]
# IDs with array inputs: an answer built from choices alone (transform.symmetry) has no batch to
# keep and no dtype to preserve (it is float64 unless given ``like``)
BATCHED_IDS = [f for f in ARRAY_IDS if any(a.kind != "choice" for a in f.inputs)]


def _backend(name):
    try:
        return backend_module(name)
    except ImportError as e:
        pytest.skip(f"{name} not installed: {e}")


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("formula", BATCHED_IDS, ids=lambda f: f.id)
def test_batched_equals_one_by_one(formula, backend):
    """A (2, 3)-batch gives, element by element, what each case alone gives: the same answer within
    the spec's bound (exactly, for exact outputs).

    Not bit for bit: no backend promises that. numpy's, torch's and XLA's elementwise kernels run
    in SIMD lanes with a different path for the tail of a batch, chosen by batch size and by the
    CPU's vector width (torch's answer for one element differed from the batch's by 1 ulp on a CPU
    without AVX-512, quat.bezier_controls). What a batch must not do is mix up or lose elements:
    each element's answer, batched and alone, is held to the oracle's bound at that element."""
    _backend(backend)
    t = ImplTarget(backend)
    rng = np.random.default_rng(7)
    batch = sample(formula, rng, (2, 3))
    out = np.asarray(t.call(formula.id, **batch))
    assert out.shape[:2] == (2, 3)
    for i in range(2):
        for j in range(3):
            case = {k: v if isinstance(v, str) else v[i, j] for k, v in batch.items()}
            one = np.asarray(t.call(formula.id, **case))
            assert out[i, j].shape == one.shape and out[i, j].dtype == one.dtype
            if not np.array_equal(out[i, j], one, equal_nan=True):
                # measure raises Violation past the bound (or on any difference, for exact outputs)
                assert (measure(formula, case, out[i, j]) or 0) <= 1
                assert (measure(formula, case, one) or 0) <= 1


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("formula", BATCHED_IDS, ids=lambda f: f.id)
def test_dtype_preserved(formula, backend, dtype):
    _backend(backend)
    rng = np.random.default_rng(1)
    case = {k: v if isinstance(v, str) else v.astype(dtype) for k, v in sample(formula, rng).items()}
    out = ImplTarget(backend).call(formula.id, **case)
    if formula.output.kind != "bool":
        assert out.dtype == dtype


def _exact_gradient(formula, case, weights):
    """d/dx of sum(w * f(x)) by central differences on the exact oracle: rational steps h = 1e-25
    keep polynomial oracles exact and the others at 60 digits, so the difference quotient is
    right to about 30 digits."""
    from fractions import Fraction

    h = Fraction(1, 10 ** 25)
    grads = {}
    for name, v in case.items():
        if isinstance(v, str):
            continue
        g = np.zeros(v.shape)
        for idx in np.ndindex(v.shape):
            vals = []
            for sgn in (1, -1):
                ex = {k: val if isinstance(val, str) else X.fractions_of(val) for k, val in case.items()}
                cell = ex[name]
                for i in idx[:-1]:
                    cell = cell[i]
                if v.ndim == 0:
                    ex[name] = ex[name] + sgn * h
                else:
                    cell[idx[-1]] = cell[idx[-1]] + sgn * h
                out = formula.oracle(**ex)
                vals.append(sum(X.to_mp(w) * X.to_mp(o) for w, o in zip(weights, flat(out))))
            g[idx] = float((vals[0] - vals[1]) / (2 * h))
        grads[name] = g
    return grads


@pytest.mark.parametrize("backend", ["jax", "torch"])
@pytest.mark.parametrize("formula", DIFF_IDS, ids=lambda f: f.id)
def test_gradient_matches_oracle(formula, backend):
    """Autodiff gradients (float64) agree with the oracle's derivative at generic points.

    Tolerance: autodiff of an expression of k rounded operations is within about k u of the
    exact derivative, relative to the gradient's size; k <= 64 for every formula here."""
    mod = _backend(backend)
    rng = np.random.default_rng(3)
    case = sample(formula, rng)
    fn = IMPLS[formula.id]
    out_shape = np.asarray(fn(**case)).shape
    w = rng.uniform(0.5, 1.5, out_shape)
    exact = _exact_gradient(formula, case, w.reshape(-1).tolist())
    names = [n for n in case if not isinstance(case[n], str)]
    fixed = {n: v for n, v in case.items() if isinstance(v, str)}  # choices: not differentiated
    if backend == "jax":
        import jax

        def f(*args):
            return (mod.asarray(w) * fn(**dict(zip(names, args)), **fixed)).sum()

        got = jax.grad(f, argnums=tuple(range(len(names))))(*[mod.asarray(case[n]) for n in names])
        got = {n: np.asarray(g) for n, g in zip(names, got)}
    else:
        torch = mod
        args = {n: torch.tensor(case[n], requires_grad=True) for n in names}
        (torch.tensor(w) * fn(**args, **fixed)).sum().backward()
        got = {n: args[n].grad.numpy() for n in names}
    u = 2.0 ** -53
    for n in names:
        assert np.all(np.isfinite(got[n])), (n, got[n])
        scale = max(1.0, float(np.max(np.abs(exact[n]))))
        np.testing.assert_allclose(got[n], exact[n], rtol=0, atol=64 * u * scale, err_msg=n)


@pytest.mark.parametrize("formula", ARRAY_IDS, ids=lambda f: f.id)
def test_jit_is_accurate(formula):
    """Under jax.jit (where XLA may fuse and contract) the answer still meets the spec's bound."""
    jnp = _backend("jax")
    import jax

    rng = np.random.default_rng(5)
    case = sample(formula, rng)
    fn = IMPLS[formula.id]
    names = [n for n in case if not isinstance(case[n], str)]
    fixed = {n: v for n, v in case.items() if isinstance(v, str)}  # static arguments
    jitted = jax.jit(lambda *a: fn(**dict(zip(names, a)), **fixed))
    got = np.asarray(jitted(*[jnp.asarray(case[n]) for n in names]))
    assert (measure(formula, case, got) or 0) <= 1  # measure raises Violation past the bound


@pytest.mark.parametrize("backend", ["jax", "torch"])
@pytest.mark.parametrize("magnitude", [1e-300, 1.0, 1e300])
def test_norm_gradient_at_any_magnitude(backend, magnitude):
    """d|P|/dP = P/|P| for tiny and huge vectors too (the exact power-of-two rescaling must not
    cut the gradient: torch 2.13's ldexp has a zero gradient for negative exponents)."""
    mod = _backend(backend)
    from cgconform.impl import norm

    P = np.array([3.0, 4.0, 0.0]) * magnitude
    want = np.array([0.6, 0.8, 0.0])
    if backend == "jax":
        import jax

        got = np.asarray(jax.grad(norm)(mod.asarray(P)))
    else:
        x = mod.tensor(P, requires_grad=True)
        norm(x).backward()
        got = x.grad.numpy()
    np.testing.assert_allclose(got, want, rtol=8 * 2.0 ** -53, atol=0)


def _vector_cases(formula, per_group=8):
    """Up to ``per_group`` tests of each dtype's groups of the ID's committed vectors, spread
    evenly: the inputs at every regime the export chose (subnormal, the lock, half-turns, bad input)."""
    import json
    from importlib.resources import files

    from cgconform.crosscheck.vectors_judge import case_of

    path = files("cgconform.vectors") / f"{formula.id}.json"
    if not path.is_file():
        return []
    cases = []
    for group in json.loads(path.read_text())["testGroups"]:
        tests = group["tests"]
        step = max(1, len(tests) // per_group)
        cases += [case_of(formula, t, group["dtype"]) for t in tests[::step][:per_group]]
    return cases


def _outcome(fn, case):
    import jax.numpy as jnp

    from cgconform.spec.errors import DomainError

    args = {k: v if isinstance(v, str) or v is None else jnp.asarray(v) for k, v in case.items()}
    try:
        out = np.asarray(fn(**args))
    except DomainError as e:
        return ("raises", e.args)
    if out.dtype.kind == "f":  # a NaN's sign and payload are not the answer (IEEE leaves them open)
        out = np.where(np.isnan(out), np.asarray(np.nan, dtype=out.dtype), out)
    return (out.dtype, out.shape, out.tobytes())


def test_jit_gives_eager_bits_here():
    """On x86-64, under the suite's XLA flags (no FMA), compiled jax gives eager jax's bits: else
    impl on jax would silently fall back to eager (correct, but several times slower)."""
    import platform

    from cgconform.impl.core import jit_matches_eager

    _backend("jax")
    if platform.machine().lower() in ("x86_64", "amd64"):
        assert jit_matches_eager()


@pytest.mark.parametrize("formula", ARRAY_IDS, ids=lambda f: f.id)
def test_compiled_equals_eager_on_jax(formula):
    """impl on jax compiles each function once per shape (impl.core, _compiled_call) and defers its
    bad-input checks: on the vectors' inputs it gives eager jax's answer bit for bit, and raises the
    same DomainError (argument and rule) where eager raises."""
    from cgconform.impl.core import eager_jax, jit_matches_eager

    _backend("jax")
    if not jit_matches_eager():
        pytest.skip("jax.jit fuses into FMAs on this machine: impl on jax runs eagerly")
    fn = IMPLS[formula.id]
    cases = _vector_cases(formula)
    if not cases:
        pytest.skip(f"no vectors for {formula.id}")
    for case in cases:
        compiled = _outcome(fn, case)
        with eager_jax():
            eager = _outcome(fn, case)
        assert compiled == eager, (case, compiled, eager)


def _euler_fold_mismatches(ids):
    """The (ID, sequence) pairs where impl on jax compiled, the sequence folded into traced axes,
    parts from eager jax's bits, over all 24 sequences at and near the lock; and the number of
    compilations the IDs took."""
    from cgconform.impl import core
    from cgconform.impl.core import eager_jax
    from cgconform.spec import euler as SE

    rng = np.random.default_rng(9)
    angles = rng.uniform(-np.pi, np.pi, (6, 3))
    angles[:3, 1] = [np.pi / 2 + 1e-9, 0.0, np.pi - 1e-17]
    before = set(core._COMPILED)
    differ = []
    for seq in sorted(SE.SEQUENCES):
        inputs = {"euler.to_matrix": {"angles": angles}, "euler.to_quat": {"angles": angles},
                  "euler.from_matrix": {"R": IMPLS["euler.to_matrix"](angles, seq)},
                  "euler.from_quat": {"q": IMPLS["euler.to_quat"](angles, seq)}}
        for fid in ids:
            case = {**{k: np.asarray(v) for k, v in inputs[fid].items()}, "seq": seq}
            compiled = _outcome(IMPLS[fid], case)
            with eager_jax():
                eager = _outcome(IMPLS[fid], case)
            if compiled != eager:
                differ.append((fid, seq))
    return differ, len([k for k in core._COMPILED if k not in before])


def test_euler_sequences_share_compilations_with_eager_bits(monkeypatch):
    """The Euler IDs pass a sequence's axes to the compiled call as traced integers (impl.euler.
    FoldedSeq): every sequence gives eager jax's bits, and the 24 share four compilations per ID
    and shape (intrinsic or not, Tait-Bryan or proper). Planted: a fold that hands the compiled
    call the axes reversed."""
    from cgconform.impl import core
    from cgconform.impl.core import jit_matches_eager

    _backend("jax")
    if not jit_matches_eager():
        pytest.skip("jax.jit fuses into FMAs on this machine: impl on jax runs eagerly")
    ids = ["euler.to_matrix", "euler.to_quat", "euler.from_matrix", "euler.from_quat"]
    differ, compiled = _euler_fold_mismatches(ids)
    assert not differ
    assert compiled <= 4 * len(ids)  # unfolded: 24 per ID
    fold = core._FOLDS["euler.to_matrix"]

    def reversed_axes(strings):
        static, arrays, make = fold(strings)
        return static, {k: v[::-1].copy() for k, v in arrays.items()}, make

    monkeypatch.setitem(core._FOLDS, "euler.to_matrix", reversed_axes)
    monkeypatch.setattr(core, "_COMPILED", {})
    differ, _ = _euler_fold_mismatches(["euler.to_matrix"])
    assert ("euler.to_matrix", "XYZ") in differ
