"""The public strategies (properties/edge_cases.py): each draws what its doc says, and the examples
in docs/strategies.md run as they are written."""
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings

from cgconform.properties import edge_cases as ec

DOC = Path(__file__).resolve().parent.parent / "docs" / "strategies.md"


def _draws(strategy, n=60):
    out = []

    @settings(derandomize=True, max_examples=n, deadline=None, database=None)
    @given(strategy)
    def collect(x):
        out.append(x)

    collect()
    return out


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_quaternions_are_unit_and_reach_half_turns_and_the_identity(dtype):
    qs = [np.asarray(q, np.float64) for q in _draws(ec.unit_quaternions(dtype), 200)]
    assert all(q.dtype == np.float64 and q.shape == (4,) for q in qs)
    assert all(abs(np.linalg.norm(q) - 1) < 8 * np.finfo(dtype).eps for q in qs)
    assert any(abs(q[0]) < 1e-3 for q in qs) and any(abs(abs(q[0]) - 1) < 1e-6 for q in qs)


def test_rotation_matrices_are_rotations_and_reach_half_turns():
    Rs = _draws(ec.rotation_matrices(np.float64), 200)
    assert all(np.abs(R @ R.T - np.eye(3)).max() < 1e-12 and np.linalg.det(R) > 0 for R in Rs)
    assert any(np.trace(R) < -1 + 1e-6 for R in Rs)  # a half-turn


def test_direction_pairs_reach_nearly_antiparallel():
    pairs = _draws(ec.direction_pairs(np.float64), 200)
    assert all(abs(np.linalg.norm(a) - 1) < 1e-15 and abs(np.linalg.norm(b) - 1) < 1e-15 for a, b in pairs)
    assert any(-1 < float(np.dot(a, b)) < -1 + 1e-9 for a, b in pairs)


def test_euler_angles_reach_the_lock_of_their_sequence():
    cases = _draws(ec.euler_angles(np.float64), 200)
    assert {len(c["seq"]) for c in cases} == {3}
    near = [c for c in cases if c["seq"][0].lower() != c["seq"][2].lower()
            and abs(abs(float(c["angles"][1])) - np.pi / 2) < 1e-9]
    assert near


def test_every_public_strategy_draws_in_the_dtype_asked_for():
    for name in ec.__all__:
        for dtype in (np.float32, np.float64):
            for x in _draws(getattr(ec, name)(dtype), 10):
                values = x.values() if isinstance(x, dict) else x if isinstance(x, tuple) else [x]
                for v in values:
                    if isinstance(v, str):
                        continue
                    a = np.asarray(v, dtype=np.float64)
                    assert np.array_equal(a.astype(dtype).astype(np.float64), a, equal_nan=True), (name, dtype, v)


def test_the_docs_examples_run():
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(), re.S)
    assert len(blocks) == 2
    for code in blocks:
        ns = {}
        exec(compile(code, str(DOC), "exec"), ns)
        tests = [f for k, f in ns.items() if k.startswith("test_")]
        assert tests
        for t in tests:
            t()
