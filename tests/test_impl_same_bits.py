"""impl's numpy fast paths (impl.core: blockwise, branches, guard, to_binade_parts, pow2) give the bits
of the plain array-API route, where every branch runs on every element and where selects, on the
inputs where the two could part: the series' switch, half-turns, huge and tiny and subnormal vectors,
NaN, +-inf, unit and nearly unit quaternions, batches over several blocks, broadcasting.

The plain route is what jax and torch run (and what numpy ran before the fast paths); here it runs on
numpy, with the fast paths turned off, so any difference is the fast paths' own. The accuracy of either
is the other tests' business (the oracle)."""
import math

import numpy as np
import pytest

from cgconform.impl import IMPLS
from cgconform.impl import core
from cgconform.spec.errors import DomainError

IDS = ["rotvec.to_matrix", "rotvec.to_quat", "quat.rotate", "quat.to_matrix"]

SPECIAL = [0.0, -0.0, 5e-324, 1e-310, 2.2250738585072014e-308, 1e-300, 1e-160, 1e-20, 1e-8, 1e-4, 1.2e-4,
           0.1, 1.0, math.pi / 2, math.pi, 3 * math.pi, 63.9, 64.0, 1e8, 1e16, 1e38, 3.4e38, 1e39, 1e150, 1e300,
           1.7976931348623157e308, math.nan]


def _directions(rng, n):
    x = rng.normal(size=(n, 3))
    return x / np.sqrt((x * x).sum(-1))[:, None]


def _rotvecs(rng, dtype, n):
    u = float(np.finfo(dtype).eps) / 2
    t_switch = math.sqrt(math.sqrt(u)) * (1 + rng.uniform(-1e-2, 1e-2, n) * rng.choice([1, 1e-4, 1e-8], n))
    t_turns = rng.choice([0.5, 1, 1.5, 3, 99.5], n) * math.pi + rng.uniform(-1e-3, 1e-3, n) * rng.choice([1, 1e-9], n)
    S = np.array(SPECIAL)
    with np.errstate(all="ignore"):
        r = np.concatenate([
            _directions(rng, n) * 10.0 ** rng.uniform(-320, 308, n)[:, None],
            rng.normal(size=(n, 3)) * 10.0 ** rng.uniform(-300, 300, (n, 3)),
            rng.normal(size=(n, 3)),
            _directions(rng, n) * t_switch[:, None],
            _directions(rng, n) * t_turns[:, None],
            S[rng.integers(0, len(S), (n, 3))] * rng.choice([1.0, -1.0], (n, 3)),
        ]).astype(dtype)
    return r[rng.permutation(len(r))]


def _unit_quats(rng, dtype, n):
    from cgconform.spec import quaternions as SQ

    u = float(np.finfo(dtype).eps) / 2
    q = rng.normal(size=(n, 4))
    q = q / np.sqrt((q * q).sum(-1))[:, None]
    q = q * (1 + rng.uniform(-1, 1, n) * 8 * u)[:, None]
    q[: n // 8, 1:] *= 10.0 ** rng.uniform(-300, -3, (n // 8, 1))  # tiny rotations
    q[: n // 8, 0] = np.sqrt(1 - (q[: n // 8, 1:] ** 2).sum(-1))
    q[n // 8: n // 8 + 8] = np.concatenate([np.eye(4), -np.eye(4)])  # half-turns and the identity, +-
    q = q.astype(dtype)
    q[-3:] = [[np.nan, 0, 0, 0], [1, np.nan, 0, 0], [np.nan] * 4]
    d = np.abs((((q[:, 0] * q[:, 0] + q[:, 1] * q[:, 1]) + q[:, 2] * q[:, 2]) + q[:, 3] * q[:, 3]) - 1)
    return q[~(d > SQ.QUAT_UNIT_CHECK * u)]  # those the check passes: the others raise for the whole batch


def _cases(id, dtype, rng):
    """(label, kwargs): batches, broadcasting, single vectors, +-inf and bad quaternions."""
    out = []
    if id.startswith("rotvec"):
        r = _rotvecs(rng, dtype, 2000)
        out += [("batch", {"r": r}), ("2-d", {"r": r[:600].reshape(20, 30, 3)}), ("strided", {"r": r[:3000:3]}),
                ("blocks", {"r": np.tile(r, (6, 1))[: (1 << 16) + 123]}), ("empty", {"r": r[:0]})]
        out += [(f"one {i}", {"r": r[i]}) for i in range(0, 2000, 97)]
        out += [("inf", {"r": np.array([[1, 2, 3], [np.inf, 0, 1]], dtype=dtype)}), ("list", {"r": [0.1, 0.2, 0.3]})]
        # batches whose every component is 0 or within the band where rotvec.to_quat skips the exact
        # scaling (2^+-200, 2^+-30 in float32), up to its edges, and the same just past an edge
        k = 200 if dtype == np.float64 else 30
        m = rng.choice([1.0, -1.0], (3000, 3)) * 2.0 ** rng.uniform(-k + 0.5, k - 0.5, (3000, 3))
        m[:40] = rng.choice([0.0, 2.0 ** -k, -(2.0 ** k), 2.0 ** (k - 1) * 1.5, 1.0], (40, 3))
        m[40:80, rng.integers(0, 3, 40)] = 0.0
        m[80:100] = 2.0 ** k * rng.uniform(0.999, 1, (20, 3))
        m[100:120] = 2.0 ** -k * rng.uniform(1, 1.001, (20, 3))
        m = m.astype(dtype)
        edges = [("within the band", None), ("one past the top", 2.0 ** k * 2), ("one below", 2.0 ** -k / 2)]
        for label, edge in edges:
            b = m.copy()
            if edge is not None:
                b[-1, 0] = edge
            out.append((label, {"r": b}))
        # and a whole batch of tiny vectors (the series' branch: their squares are subnormal unscaled)
        out.append(("all tiny", {"r": (rng.normal(size=(500, 3)) * 2.0 ** (-520 if k == 200 else -70)).astype(dtype)}))
        return out
    q = _unit_quats(rng, dtype, 2000)
    if id == "quat.to_matrix":
        out += [("batch", {"q": q}), ("2-d", {"q": q[:600].reshape(20, 30, 4)}),
                ("blocks", {"q": np.tile(q, (12, 1))[: (1 << 14) * 2 + 5]}), ("empty", {"q": q[:0]})]
        out += [(f"one {i}", {"q": q[i]}) for i in range(0, len(q), 97)]
        out += [("not unit", {"q": np.array([[1, 0, 0, 0], [1, 1e-3, 0, 0]], dtype=dtype)}),
                ("nan inf", {"q": np.array([np.nan, np.inf, 0, 0], dtype=dtype)})]
        return out
    v = _rotvecs(rng, dtype, len(q) // 6 + 1)[: len(q)]
    v = np.where(np.isinf(v), 1.0, v).astype(dtype)
    n = min(len(q), len(v))
    big = (1 << 16) + 77  # over one block
    out += [("batch", {"q": q[:n], "v": v[:n]}), ("broadcast", {"q": q[:40, None], "v": v[:50]}),
            ("blocks", {"q": np.tile(q[:n], (40, 1))[:big], "v": np.tile(v[:n], (40, 1))[:big]}),
            ("mixed dtypes", {"q": q[:50].astype(np.float64), "v": v[:50].astype(np.float32)}),
            ("v list overflows", {"q": q[0], "v": [1e300, 0.0, 0.0]}),
            ("inf", {"q": q[:2], "v": np.array([[1, 2, 3], [np.inf, 0, 1]], dtype=dtype)})]
    out += [(f"one {i}", {"q": q[i], "v": v[i]}) for i in range(0, n, 97)]
    return out


def _outcome(fn, kw):
    try:
        with np.errstate(all="ignore"):
            a = np.asarray(fn(**kw))
    except DomainError as e:
        return ("raises", e.args)
    a = np.where(np.isnan(a), np.asarray(np.nan, dtype=a.dtype), a)  # a NaN's sign and payload are open
    return (a.dtype, a.shape, a.tobytes())


def _fast_and_plain(id, dtype, monkeypatch):
    """(labels where the fast paths and the plain route part, the fast outcomes, the band test's answers)."""
    rng = np.random.default_rng([IDS.index(id), np.dtype(dtype).itemsize])
    cases = _cases(id, dtype, rng)
    seen = []  # the band test's answers: the unscaled route must be taken, and refused
    within = core._within_binades
    with monkeypatch.context() as m:
        m.setattr(core, "_within_binades", lambda a, k: seen.append(within(a, k)) or seen[-1])
        fast = [_outcome(IMPLS[id], kw) for _, kw in cases]
        m.setattr(core, "_NUMPY_TYPES", ())  # numpy arrays now take the route of jax and torch
        plain = [_outcome(IMPLS[id], kw) for _, kw in cases]
    return [label for (label, _), f, p in zip(cases, fast, plain) if f != p], fast, seen


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("id", IDS)
def test_numpy_fast_paths_give_the_plain_routes_bits(id, dtype, monkeypatch):
    differ, fast, seen = _fast_and_plain(id, dtype, monkeypatch)
    assert not differ
    if id == "rotvec.to_quat":
        assert True in seen and False in seen
    assert sum(f[0] == "raises" for f in fast) >= 1 and sum(f[0] != "raises" for f in fast) >= 10


def test_the_same_bits_tests_catch_their_planted_bugs(monkeypatch):
    """Planted: rotvec.to_quat's unscaled band too wide (2^+-1000, where the unscaled squares
    overflow), and an exponent that reads a subnormal's bits as if it were normal."""
    from cgconform.impl import axis_angle

    with monkeypatch.context() as m:
        m.setattr(axis_angle, "_QUAT_EQUIVARIANT", {np.dtype(np.float64): 1000, np.dtype(np.float32): 120})
        assert _fast_and_plain("rotvec.to_quat", np.float64, monkeypatch)[0]
    with monkeypatch.context() as m:
        def no_subnormals(a, fmt):  # the bits route with its subnormal fallback taken out
            b = np.asarray(a).view(np.int64) >> fmt[1]
            return (b - fmt[2]) * ((b - 1).view(np.uint64) < 2 * fmt[2])

        m.setattr(core, "_normal_exponent", no_subnormals)
        assert _exponent_mismatch("numpy", np.float64) is not None


def test_branches_take_the_first_true_mask_elementwise():
    import array_api_compat

    xp = array_api_compat.array_namespace(np.empty(0))
    x = np.linspace(-3, 3, 61)
    a, b = x < -1, np.abs(x) < 2  # overlapping: the first wins
    cases = [(lambda x: (x * 10, x > 0), (x,)), (lambda x: (x * 100, x > 1), (x,)), (lambda x: (-x, x < 0), (x,))]
    got = core.branches(xp, [a, b], cases)
    want = (np.where(a, x * 10, np.where(b, x * 100, -x)), np.where(a, x > 0, np.where(b, x > 1, x < 0)))
    for g, w in zip(got, want):
        assert g.dtype == w.dtype and np.array_equal(g, w)
    for shape in [(), (0,), (2, 3)]:  # 0-d, empty, several dimensions; a mask broadcast against its case
        y = np.full(shape, 2.0)
        (g,) = core.branches(xp, [np.asarray(True)], [(lambda y: (y + 1,), (y,)), (lambda y: (y - 1,), (y,))])
        assert g.shape == shape and np.all(g == 3.0)


def test_blockwise_writes_every_block_in_the_layout_assemble_gives():
    import array_api_compat

    xp = array_api_compat.array_namespace(np.empty(0))
    x = np.random.default_rng(0).normal(size=1000)

    def fn(x):
        return core.Entries([x, 2 * x, 3 * x], (3,)), core.Entries([x + k for k in range(9)], (3, 3)), x > 0

    whole = core.blockwise(xp, fn, x, block=10 ** 6)
    blocks = core.blockwise(xp, fn, x, block=64)
    for w, b in zip(whole, blocks):
        assert w.shape == b.shape and w.strides == b.strides and np.array_equal(w, b)
    assert blocks[0].flags["C_CONTIGUOUS"]


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_to_binade_parts_is_to_binade(dtype):
    import array_api_compat

    xp = array_api_compat.array_namespace(np.empty(0))
    fi = np.finfo(dtype)
    S = np.array([0.0, -0.0, float(fi.smallest_subnormal), float(fi.smallest_normal), 1e-30, 0.75, 1.0, 1.5, 3.0,
                  float(fi.max), np.inf, -np.inf, np.nan], dtype=dtype)
    rng = np.random.default_rng(1)
    P = np.concatenate([S[rng.integers(0, len(S), (3000, 3))] * rng.choice([1, -1], (3000, 3)).astype(dtype),
                        (rng.normal(size=(3000, 3)) * 10.0 ** rng.uniform(-40, 38, (3000, 3))).astype(dtype)])
    with np.errstate(all="ignore"):
        s, inv = core.to_binade(xp, P)
        parts, inv2 = core.to_binade_parts(xp, [P[:, 0], P[:, 1], P[:, 2]])
        normal = P[np.all(np.abs(P) >= fi.smallest_normal, axis=-1) | np.isnan(P).any(-1)]  # the bit-built route
        s_n, inv_n = core.to_binade(xp, normal)
        parts_n, inv2_n = core.to_binade_parts(xp, [normal[:, 0], normal[:, 1], normal[:, 2]])
    for a, b in [(s, np.stack(parts, axis=-1)), (inv, inv2), (s_n, np.stack(parts_n, axis=-1)), (inv_n, inv2_n)]:
        assert a.dtype == b.dtype and np.array_equal(a, b, equal_nan=True)
        assert np.array_equal(np.signbit(a), np.signbit(b))


@pytest.mark.parametrize("fn", [np.sin, np.cos, np.sqrt, np.frexp])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_numpy_gives_an_element_the_same_bits_wherever_it_sits(fn, dtype):
    """The premise of the fast paths: an elementwise function's answer for an element does not depend on
    its place in the array (SIMD lanes and the tail of an array alike)."""
    def outputs(y):
        out = fn(y)
        return out if isinstance(out, tuple) else (out,)

    rng = np.random.default_rng(2)
    x = (np.abs(rng.normal(size=5000)) * 10.0 ** rng.uniform(-10, 10, 5000)).astype(dtype)
    full = outputs(x)
    idx = np.flatnonzero(rng.random(5000) < 0.3)
    for where, part in [(slice(1, 4999), outputs(x[1:4999])), (slice(3, 20), outputs(x[3:20])),
                        (slice(7, 8), outputs(x[7:8])), (idx, outputs(np.take(x, idx)))]:
        for a, b in zip(full, part):
            assert np.array_equal(a[where], b)


def _special_floats(dtype):
    fi = np.finfo(dtype)
    tiny, sub = float(fi.smallest_normal), float(fi.smallest_subnormal)
    S = [0.0, -0.0, sub, 3 * sub, tiny / 2, tiny - sub, tiny, tiny * 1.5, 0.5, 1.0, 1.5, 2.0 - float(fi.eps),
         2.0, 3.0, float(fi.max) / 2, float(fi.max), np.inf, -np.inf, np.nan, -np.nan]
    rng = np.random.default_rng(3)
    lo, hi = np.log2(sub), np.log2(float(fi.max))
    R = np.exp2(rng.uniform(lo, hi, 4000)) * rng.choice([1, -1], 4000)
    with np.errstate(over="ignore"):
        return np.concatenate([np.array(S), -np.array(S), R]).astype(dtype)


@pytest.mark.parametrize("backend", ["numpy", "jax", "torch"])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_exponent_and_pow2_from_the_bits_are_frexp_and_ldexp(backend, dtype):
    """core.exponent and core.pow2 read and build floats' bits (to_binade, times_pow2 and the
    projections' splits rest on them): the exponent is the frexp route's, e - 1 where x != 0 and is
    finite, else 0, as the library evaluates it (on the CPU jax treats a subnormal as 0), on every
    float; and pow2 is ldexp(1, k) on every k of the normal range, bit for bit."""
    from cgconform.properties.target import backend_module, from_backend, to_backend

    try:
        xp = array_api_compat_namespace(backend_module(backend))
    except ImportError as e:
        pytest.skip(f"{backend}: {e}")
    assert _exponent_mismatch(backend, dtype) is None
    fi = np.finfo(dtype)
    emin, emax = int(np.frexp(float(fi.smallest_normal))[1]) - 1, int(np.frexp(float(fi.max))[1]) - 1
    k = np.arange(emin, emax + 1)
    like = to_backend(backend, np.ones(len(k), dtype=dtype))
    p = np.asarray(from_backend(core.pow2(xp, to_backend(backend, k), like)))
    assert p.dtype == dtype and np.array_equal(p, np.ldexp(np.ones(len(k), dtype=dtype), k))


def _exponent_mismatch(backend, dtype):
    """None where core.exponent is the frexp route's on every special and random float, else some of
    the floats where it is not."""
    from cgconform.properties.target import backend_module, from_backend, to_backend

    xp = array_api_compat_namespace(backend_module(backend))
    x = _special_floats(dtype)
    xb = to_backend(backend, x)
    _, e = core.native_library(xb).frexp(xb)
    want = np.asarray(from_backend(xp.where((xb != 0) & xp.isfinite(xb), e - 1, xp.zeros_like(e))))
    got = np.asarray(from_backend(core.exponent(xp, xb)))
    return None if np.array_equal(got, want) else x[got != want][:5]


def array_api_compat_namespace(module):
    import array_api_compat

    return array_api_compat.array_namespace(module.asarray(np.zeros(1)))
