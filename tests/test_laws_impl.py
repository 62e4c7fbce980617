"""Every law holds for impl on every backend and dtype (impl vs the oracle included)."""
import pytest

from cgconform.properties import BACKENDS, DTYPES, ImplTarget, all_laws, run_law

from .conftest import PROFILE

_targets = {}


def _profile(backend):
    """The suite's profile; jax and torch run the same source as numpy, and run the quick profile
    (15 examples plus every law's fixed edge cases) when the suite runs the default one, to keep
    `make test` within its 10 minutes: jax's eager dispatch makes each case several times dearer,
    and torch's 40 examples cost 45 s. numpy runs the default's 40; torch and numpy also pass all
    19,102 conformance vectors here (tests/test_vectors.py). `cgconform run` (make run) runs jax and
    torch at the default profile, and `make thorough` at 1000."""
    return "quick" if backend in ("jax", "torch") and PROFILE == "default" else PROFILE


def _target(backend):
    if backend not in _targets:
        try:
            _targets[backend] = ImplTarget(backend)
        except ImportError as e:
            _targets[backend] = e
    t = _targets[backend]
    if isinstance(t, Exception):
        pytest.skip(f"{backend} not installed: {t}")
    return t


# the gradient laws need autodiff: they run on jax and torch, not numpy
CASES = [(law, b, d) for law in all_laws() for b in BACKENDS for d in DTYPES if not (law.needs and b == "numpy")]


@pytest.mark.parametrize("law,backend,dtype", CASES, ids=[f"{l.name}-{b}-{d}" for l, b, d in CASES])
def test_law_holds_on_impl(law, backend, dtype):
    r = run_law(law, _target(backend), dtype, _profile(backend))
    if r.status == "skip":
        pytest.skip(r.message)
    assert r.status == "pass", f"{r.message}\nreplay: {r.replay}"
    assert r.worst is None or r.worst <= 1
