"""Every law holds for impl on every backend and dtype (impl vs the oracle included)."""
import pytest

from cgconform.properties import BACKENDS, DTYPES, ImplTarget, all_laws, run_law

from .conftest import PROFILE

_targets = {}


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


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("law", all_laws(), ids=lambda l: l.name)
def test_law_holds_on_impl(law, backend, dtype):
    r = run_law(law, _target(backend), dtype, PROFILE)
    if r.status == "skip":
        pytest.skip(r.message)
    assert r.status == "pass", f"{r.message}\nreplay: {r.replay}"
    assert r.worst is None or r.worst <= 1
