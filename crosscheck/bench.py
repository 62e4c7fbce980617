"""Benchmark: impl's batched rotation conversions against scipy's Rotation, in the same run.

Speed is a ratio, never a time: the machine is shared and noisy, so each operation is timed
against scipy on the same inputs, interleaved, and the best of several repeats is kept. The
table is impl (numpy) / scipy and impl (jax.jit) / scipy: below 1 is faster than scipy.

Inputs are prepared in both conventions before the clock starts (scipy's quaternions are scalar
last), so neither side pays for the other's convention. impl checks its inputs (unit
quaternions, orthonormal matrices, +-inf) as part of every call; scipy normalises instead. That
check is part of what impl costs and is timed."""
from __future__ import annotations

import functools
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class Case:
    id: str
    inputs: Callable  # rng, n -> dict of float64 arrays, the spec's inputs
    scipy: Callable  # the inputs dict -> a thunk calling scipy on them (conversion done up front)
    static: dict = None  # string arguments (an Euler sequence)


def _unit_quats(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _rotations(rng, n):
    from cgconform.impl import quat_to_matrix

    return np.asarray(quat_to_matrix(_unit_quats(rng, n)))


def _xyzw(q):
    return np.ascontiguousarray(np.concatenate([q[..., 1:], q[..., :1]], axis=-1))


def _cases():
    from scipy.spatial.transform import Rotation as Rot

    cases = [
        Case("quat.to_matrix", lambda rng, n: {"q": _unit_quats(rng, n)},
             lambda kw: functools.partial(lambda q: Rot.from_quat(q).as_matrix(), _xyzw(kw["q"]))),
        Case("quat.from_matrix", lambda rng, n: {"R": _rotations(rng, n)},
             lambda kw: functools.partial(lambda R: Rot.from_matrix(R).as_quat(), kw["R"])),
        Case("quat.mul", lambda rng, n: {"p": _unit_quats(rng, n), "q": _unit_quats(rng, n)},
             lambda kw: functools.partial(lambda p, q: (Rot.from_quat(p) * Rot.from_quat(q)).as_quat(),
                                          _xyzw(kw["p"]), _xyzw(kw["q"]))),
        Case("quat.rotate", lambda rng, n: {"q": _unit_quats(rng, n), "v": rng.normal(size=(n, 3))},
             lambda kw: functools.partial(lambda q, v: Rot.from_quat(q).apply(v), _xyzw(kw["q"]), kw["v"])),
        Case("rotvec.to_matrix", lambda rng, n: {"r": rng.normal(size=(n, 3))},
             lambda kw: functools.partial(lambda r: Rot.from_rotvec(r).as_matrix(), kw["r"])),
        Case("rotvec.from_matrix", lambda rng, n: {"R": _rotations(rng, n)},
             lambda kw: functools.partial(lambda R: Rot.from_matrix(R).as_rotvec(), kw["R"])),
        Case("rotvec.to_quat", lambda rng, n: {"r": rng.normal(size=(n, 3))},
             lambda kw: functools.partial(lambda r: Rot.from_rotvec(r).as_quat(), kw["r"])),
        Case("rotvec.from_quat", lambda rng, n: {"q": _unit_quats(rng, n)},
             lambda kw: functools.partial(lambda q: Rot.from_quat(q).as_rotvec(), _xyzw(kw["q"]))),
    ]
    for seq in ("xyz", "ZXZ"):
        cases += [
            Case("euler.to_matrix", lambda rng, n: {"angles": rng.uniform(-np.pi, np.pi, (n, 3))},
                 lambda kw, seq=seq: functools.partial(lambda a: Rot.from_euler(seq, a).as_matrix(), kw["angles"]),
                 {"seq": seq}),
            Case("euler.from_matrix", lambda rng, n: {"R": _rotations(rng, n)},
                 lambda kw, seq=seq: functools.partial(lambda R: Rot.from_matrix(R).as_euler(seq), kw["R"]),
                 {"seq": seq}),
        ]
    return cases


def _seconds(thunk):
    t0 = time.perf_counter()
    thunk()
    return time.perf_counter() - t0


def _jax_thunk(fn, static, kw):
    import jax

    jax.config.update("jax_enable_x64", True)
    names = sorted(kw)
    jitted = jax.jit(lambda *a: fn(**dict(zip(names, a)), **static))
    args = [jax.numpy.asarray(kw[k]) for k in names]
    jitted(*args).block_until_ready()  # compile outside the clock
    return lambda: jitted(*args).block_until_ready()


def run(n: int = 10**6, repeats: int = 5, seed: int = 0, backends=("numpy", "jax"), progress=None) -> list[dict]:
    """One row per case: seconds for scipy and each impl backend (best of ``repeats``), and ratios."""
    from cgconform.impl import IMPLS

    rows = []
    for case in _cases():
        if case.id not in IMPLS:
            continue
        rng = np.random.default_rng(seed)
        kw = case.inputs(rng, n)
        static = case.static or {}
        fn = IMPLS[case.id]
        thunks = {"scipy": case.scipy(kw), "numpy": functools.partial(fn, **kw, **static)}
        if "jax" in backends:
            try:
                thunks["jax.jit"] = _jax_thunk(fn, static, kw)
            except ImportError:
                pass
        for t in thunks.values():  # warm caches once
            t()
        times = {k: float("inf") for k in thunks}
        for _ in range(repeats):  # interleaved, so a burst of load hits every side alike
            for k, t in thunks.items():
                times[k] = min(times[k], _seconds(t))
        label = case.id + (f" {static['seq']}" if static else "")
        row = {"id": case.id, "label": label, "n": n, "seconds": times,
               "ratios": {k: times[k] / times["scipy"] for k in times if k != "scipy"}}
        rows.append(row)
        if progress:
            progress(row)
    return rows


def markdown(rows) -> str:
    cols = [k for k in ("numpy", "jax.jit") if any(k in r["ratios"] for r in rows)]
    out = ["| operation | n | scipy (s) | " + " | ".join(f"impl {c} / scipy" for c in cols) + " |",
           "|---|---|---|" + "---|" * len(cols)]
    for r in rows:
        out.append(f"| {r['label']} | {r['n']:.0e} | {r['seconds']['scipy']:.3f} | "
                   + " | ".join(f"{r['ratios'][c]:.2f}" if c in r["ratios"] else "-" for c in cols) + " |")
    return "\n".join(out)


# --- accuracy per regime: impl against scipy on the inputs where scipy was found ahead ------------
#
# Each regime draws a fixed, seeded set of float64 inputs with IEEE operations only (uniform draws,
# products, sqrt, ldexp; no sin, pow or BLAS), so the inputs are the same bits on every CPU. Every
# answer (impl on each backend, scipy) is judged against the spec's exact oracle, never against
# another answer, in units of the spec's bound divided by its c: |got_i - exact_i| / (u scale_i +
# eta eta_scale_i), the worst component, where u scale_i is the unit roundoff times the magnitude the
# spec's error analysis makes rounding errors proportional to (for euclid.norm, u |P|: relative error
# in units of u; one ulp is 2u |P| at the bottom of a binade and u |P| at the top).

@dataclass(frozen=True)
class Regime:
    name: str
    id: str
    inputs: Callable  # rng, n -> dict of float64 arrays, the spec's inputs, batched
    scipy: Callable  # that dict -> scipy's answers (numpy array, batched)
    what: str


def _directions(rng, n):
    """n unit vectors, uniform on the sphere: points of the cube kept inside the unit ball (and off
    its centre), divided by their norm (written out: np.linalg.norm may take a SIMD path)."""
    out = np.empty((0, 3))
    while len(out) < n:
        x = rng.uniform(-1, 1, (2 * n, 3))
        nn = x[:, 0] * x[:, 0] + x[:, 1] * x[:, 1] + x[:, 2] * x[:, 2]
        out = np.concatenate([out, x[(nn <= 1) & (nn > 1e-4)]])
    out = out[:n]
    return out / np.sqrt(out[:, 0] * out[:, 0] + out[:, 1] * out[:, 1] + out[:, 2] * out[:, 2])[:, None]


def _near_pi(rng, n):
    return {"r": _directions(rng, n) * (np.pi + rng.uniform(-1e-3, 1e-3, n))[:, None]}


def _tiny_components(rng, n):
    """Components m 2^k, m uniform in [1, 2), k from -681 to -650 (about 1e-205 to 3e-196) drawn per
    component (vectors with components 2^30 apart among them), random signs."""
    k = rng.integers(-681, -650, (n, 3))
    return {"P": np.ldexp(rng.uniform(1, 2, (n, 3)), k) * rng.choice([-1.0, 1.0], (n, 3))}


def _tiny_rotations(rng, n):
    """R of r = t a, t = m 2^k (m in [1, 2), k from -997 to -14: 7.5e-301 to 1.2e-4, uniform in the
    exponent), a uniform on the sphere: R = I + A [r]_x + B [r]_x^2 with the series A = 1 - t^2/6 +
    t^4/120, B = 1/2 - t^2/24 + t^4/720 (exact to far below u there), written out here so that the
    inputs are IEEE arithmetic only (the same bits everywhere) and do not depend on the impl judged."""
    r = _directions(rng, n) * np.ldexp(rng.uniform(1, 2, n), rng.integers(-997, -13, n))[:, None]
    x, y, z = r[:, 0], r[:, 1], r[:, 2]
    t2 = (x * x + y * y) + z * z
    A = 1 - t2 / 6 + t2 * t2 / 120
    B = 0.5 - t2 / 24 + t2 * t2 / 720
    R = np.empty((n, 3, 3))
    R[:, 0] = np.stack([1 - B * (y * y + z * z), B * (x * y) - A * z, B * (x * z) + A * y], axis=-1)
    R[:, 1] = np.stack([B * (x * y) + A * z, 1 - B * (x * x + z * z), B * (y * z) - A * x], axis=-1)
    R[:, 2] = np.stack([B * (x * z) - A * y, B * (y * z) + A * x, 1 - B * (x * x + y * y)], axis=-1)
    return {"R": R}


def _scipy_norm(P):
    import scipy.linalg

    # one vector per call: scipy.linalg.norm calls BLAS nrm2 on 1-D input (and numpy's
    # sqrt(sum of squares), which underflows to 0 here, on batches)
    return np.array([scipy.linalg.norm(p) for p in P])


def _regimes():
    from scipy.spatial.transform import Rotation as Rot

    return [
        Regime("angle within 1e-3 of pi", "rotvec.to_matrix", _near_pi,
               lambda kw: Rot.from_rotvec(kw["r"]).as_matrix(),
               "r = t a, a uniform on the sphere, t uniform in pi +- 1e-3; scipy: Rotation.from_rotvec(r).as_matrix()"),
        Regime("components ~1e-200", "euclid.norm", _tiny_components, lambda kw: _scipy_norm(kw["P"]),
               "P_i = +-m 2^k, m in [1, 2), k in [-681, -651] per component; scipy: scipy.linalg.norm(P) (BLAS nrm2)"),
        Regime("angle 1e-300..1e-4", "rotvec.from_matrix", _tiny_rotations,
               lambda kw: Rot.from_matrix(kw["R"]).as_rotvec(),
               "R = R(t a), t = m 2^k, m in [1, 2), k in [-997, -14]; scipy: Rotation.from_matrix(R).as_rotvec()"),
    ]


def _judge(formula, case):
    """(exact answer, per-component u scale + eta) of one case, both flat mpf lists."""
    from cgconform.properties.accuracy import component_bounds, exact_inputs, flat, oracle_of

    ex = exact_inputs(formula, case)
    want = flat(oracle_of(formula, np.float64, ex))
    units = [b / formula.tolerance.c for b in component_bounds(formula, ex, np.float64)]
    return want, units


def _error(got, want, units) -> float:
    import math

    from cgconform.spec import exact as X

    worst = 0.0
    for h, w, b in zip(np.asarray(got, dtype=np.float64).reshape(-1).tolist(), want, units):
        if not math.isfinite(h):
            return math.inf
        worst = max(worst, float(abs(X.to_mp(X.to_fraction(h)) - X.to_mp(w)) / b))
    return worst


def _impl_answers(fn, kw, backend):
    if backend == "numpy":
        return np.asarray(fn(**kw))
    if backend == "jax":
        import jax

        jax.config.update("jax_enable_x64", True)
        return np.asarray(fn(**{k: jax.numpy.asarray(v) for k, v in kw.items()}))
    import torch

    return fn(**{k: torch.asarray(v) for k, v in kw.items()}).numpy()


def regimes(n: int = 2000, seed: int = 0, backends=("numpy", "jax", "torch"), progress=None,
            sizes: dict | None = None) -> list[dict]:
    """One row per regime: the worst and median error (units of u scale, see above) of impl on each
    backend and of scipy, on the same ``n`` seeded inputs (``sizes``: ID -> n, for some regimes)."""
    from cgconform.impl import IMPLS
    from cgconform.spec import get

    rows = []
    for k, reg in enumerate(_regimes()):
        n = (sizes or {}).get(reg.id, n)
        rng = np.random.default_rng([seed, k])
        kw = reg.inputs(rng, n)
        formula = get(reg.id)
        answers = {"scipy": np.asarray(reg.scipy(kw))}
        for b in backends:
            try:
                answers[f"impl-{b}"] = _impl_answers(IMPLS[reg.id], kw, b)
            except ImportError:
                continue
        errors = {name: [] for name in answers}
        for i in range(n):
            want, units = _judge(formula, {name: v[i] for name, v in kw.items()})
            for name, a in answers.items():
                errors[name].append(_error(a[i], want, units))
        row = {"regime": reg.name, "id": reg.id, "n": n, "seed": seed, "inputs": reg.what,
               "worst": {k_: max(v) for k_, v in errors.items()},
               "median": {k_: float(np.median(v)) for k_, v in errors.items()}}
        rows.append(row)
        if progress:
            progress(row)
    return rows


def regimes_markdown(rows) -> str:
    others = [k for k in ("impl-jax", "impl-torch") if any(k in r["worst"] for r in rows)]
    out = ["| regime | ID | n | impl numpy worst | impl numpy median | scipy worst | scipy median |"
           + "".join(f" {k} worst |" for k in others),
           "|---|---|---|---|---|---|---|" + "---|" * len(others)]
    for r in rows:
        w, m = r["worst"], r["median"]
        out.append(f"| {r['regime']} | `{r['id']}` | {r['n']} | {w['impl-numpy']:.3g} | {m['impl-numpy']:.3g} | "
                   f"{w['scipy']:.3g} | {m['scipy']:.3g} |"
                   + "".join(f" {w[k]:.3g} |" if k in w else " - |" for k in others))
    out.append("\nErrors against the spec's exact oracle, worst component, in units of u scale (the spec's "
               "bound over its c; u = 2^-53).")
    return "\n".join(out)
