"""Installed, the folders are one namespace, cgconform.*; nothing named spec or impl lands in
site-packages; and the installed package carries everything its commands use."""
import importlib
import importlib.metadata as md
import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest


def test_namespace_packages():
    for name in ("spec", "impl", "properties", "crosscheck"):
        mod = importlib.import_module(f"cgconform.{name}")
        assert mod.__name__ == f"cgconform.{name}"


ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel a user would install, built from a copy of the checkout (which gets no build/ folder)."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(".venv", ".git", "build", "report", "*.egg-info",
                                                             "__pycache__", "node_modules", ".hypothesis"))
    out = tmp / "dist"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
                    "-w", str(out), str(src)], check=True, capture_output=True)
    (whl,) = out.glob("cgconform-*.whl")
    return whl


def test_wheel_holds_only_the_cgconform_namespace(wheel):
    """Every module is under cgconform/, and with them the package data its commands use: every
    vectors file and the schema, and the planted bugs (the suite's self-check); no tests."""
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert tops == {"cgconform", next(t for t in tops if t.endswith(".dist-info"))}, tops
    for sub in ("spec", "impl", "properties", "crosscheck", "properties/planted"):
        assert f"cgconform/{sub}/__init__.py" in names
    assert not any(n.startswith("cgconform/tests") for n in names)
    committed = sorted(f"cgconform/vectors/{p.name}" for p in (ROOT / "vectors").glob("*.json"))
    assert "cgconform/vectors/schema.json" in committed and len(committed) > 90
    assert sorted(n for n in names if n.startswith("cgconform/vectors/") and n.endswith(".json")) == committed


def test_the_installed_wheel_runs_its_commands(wheel, tmp_path):
    """Installed with the pinned constraints into a fresh venv (its own dependencies only) and run
    outside the checkout, the package has what its commands use: `spec coverage` declares every law
    and planted bug the checkout does, and runs two IDs' planted bugs (complete),
    `vectors check` finds the vectors (its own, in site-packages), `check` runs a law; nothing
    imports the checkout or its tests."""
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, capture_output=True)
    py, cli = venv / "bin" / "python", venv / "bin" / "cgconform"
    p = subprocess.run([py, "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                        "-c", str(ROOT / ".ci" / "constraints.txt"), str(wheel)],
                       capture_output=True, text=True, timeout=1200)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    away = tmp_path / "elsewhere"
    away.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}

    def run(*args, timeout=900):
        return subprocess.run([str(a) for a in args], capture_output=True, text=True, cwd=away, env=env,
                              timeout=timeout)

    where = run(py, "-c", "import sys, cgconform.spec, cgconform.crosscheck.cli as c; "
                          "print(cgconform.spec.__file__); print(c.default_vectors_dir()); "
                          "print(any(m == 'tests' or m.startswith('tests.') for m in sys.modules))")
    assert where.returncode == 0, where.stderr
    spec_file, vectors_dir, imported_tests = where.stdout.split()
    site = str(venv)
    assert spec_file.startswith(site) and vectors_dir.startswith(site) and imported_tests == "False", where.stdout
    # every law and every planted bug is there: the installed package declares what the checkout does
    # (test_planted.py runs them all from the checkout) ...
    from cgconform.crosscheck.coverage import coverage

    declared = run(cli, "spec", "coverage", "--declared", "--json", away / "declared.json")
    assert declared.returncode == 0, declared.stdout[-3000:] + declared.stderr[-3000:]
    assert json.loads((away / "declared.json").read_text()) == json.loads(json.dumps(coverage(None, run_planted=False)))
    # ... and runs them (two IDs whose planted bugs run on numpy; torch, for the gradient laws', is an
    # extra) and finds each caught
    cov = run(cli, "spec", "coverage", "--id", "euclid.norm", "--id", "view.look_at")
    assert cov.returncode == 0 and "incomplete" not in cov.stdout, cov.stdout[-3000:] + cov.stderr[-3000:]
    assert "planted bugs not run" not in cov.stdout, cov.stdout[-3000:]
    vc = run(cli, "vectors", "check", "--target", "impl-numpy", "--id", "quat.to_matrix", "--json", away / "v.json")
    assert vc.returncode == 0, vc.stdout[-3000:] + vc.stderr[-3000:]
    judged = json.loads((away / "v.json").read_text())
    assert judged["targets"][0]["results"], judged
    ck = run(cli, "check", "--target", "impl-numpy", "--profile", "quick", "--law", "quat.to_matrix:accuracy")
    assert ck.returncode == 0, ck.stdout[-3000:] + ck.stderr[-3000:]


def test_console_script_declared():
    eps = md.entry_points(group="console_scripts")
    assert any(e.name == "cgconform" and e.value == "cgconform.crosscheck.cli:main" for e in eps)

