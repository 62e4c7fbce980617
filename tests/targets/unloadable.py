"""Targets that cannot be loaded, for the exit codes of `check` and `vectors check` (2: nothing was
checked) and the wording of why: an Adapter whose library is installed but raises on import
(``fakelib``, a fake distribution that ``fake_site`` writes, for PYTHONPATH), one whose library is
absent, and (tests/targets/fakedep_user.py) a user's module whose own top-level import reaches an
installed library that raises (``fakedep``, as kornia does without torch)."""
from __future__ import annotations

import os

import numpy as np

from cgconform.crosscheck.adapters import Adapter


def _norm(P):
    return np.sqrt(np.sum(np.asarray(P) ** 2, axis=-1))


class FakeLib(Adapter):
    name = "fakelib"
    library = "fakelib"
    distribution = "fakelib"

    def ops(self):
        return {"euclid.norm": _norm}


class Absent(Adapter):
    name = "absent"
    library = "no_such_library_cgconform.sub"
    distribution = "no-such-library-cgconform"

    def ops(self):
        return {"euclid.norm": _norm}


def fake_site(tmp_path) -> dict:
    """An environment (for a subprocess) with two fake installed distributions on PYTHONPATH:
    ``fakelib`` 1.0, whose import raises as an old release does against a newer numpy, and
    ``fakedep`` 2.0, which imports a module that is not installed."""
    site = tmp_path / "site"
    for name, version, init in [("fakelib", "1.0", "raise ImportError(\"No module named 'numpy.lib.arraysetops'\")\n"),
                                ("fakedep", "2.0", "import no_such_dependency_cgconform  # noqa: F401\n")]:
        (site / name).mkdir(parents=True)
        (site / name / "__init__.py").write_text(init)
        info = site / f"{name}-{version}.dist-info"
        info.mkdir()
        (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: {version}\n")
    path = os.pathsep.join(p for p in (str(site), os.environ.get("PYTHONPATH")) if p)
    return dict(os.environ, PYTHONPATH=path)
