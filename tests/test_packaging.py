"""Installed, the folders are one namespace, cgconform.*; nothing named spec or impl lands in
site-packages."""
import importlib
import importlib.metadata as md
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path


def test_namespace_packages():
    for name in ("spec", "impl", "properties", "crosscheck"):
        mod = importlib.import_module(f"cgconform.{name}")
        assert mod.__name__ == f"cgconform.{name}"


def test_wheel_holds_only_the_cgconform_namespace(tmp_path):
    """Build the wheel a user would install and look inside: every module is under cgconform/."""
    root = Path(__file__).resolve().parent.parent
    src = tmp_path / "src"  # build from a copy: the checkout gets no build/ folder
    shutil.copytree(root, src, ignore=shutil.ignore_patterns(".venv", ".git", "build", "report", "*.egg-info",
                                                             "__pycache__"))
    out = tmp_path / "wheel"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
                    "-w", str(out), str(src)], check=True, capture_output=True)
    (wheel,) = out.glob("cgconform-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert tops == {"cgconform", next(t for t in tops if t.endswith(".dist-info"))}, tops
    for sub in ("spec", "impl", "properties", "crosscheck"):
        assert f"cgconform/{sub}/__init__.py" in names
    assert not any(n.startswith("cgconform/tests") for n in names)


def test_console_script_declared():
    eps = md.entry_points(group="console_scripts")
    assert any(e.name == "cgconform" and e.value == "cgconform.crosscheck.cli:main" for e in eps)

