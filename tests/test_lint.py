"""ruff on the whole repository (pyproject.toml [tool.ruff]: pyflakes, pycodestyle's errors and
warnings, lines of at most 120 characters): a finding fails `make test`."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_ruff_finds_nothing():
    p = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", str(ROOT)], capture_output=True,
                       text=True, cwd=ROOT)
    assert p.returncode == 0, p.stdout[-6000:] + p.stderr[-2000:]


def test_ruff_would_find_a_long_line(tmp_path):
    """The check can fail: a line of 121 characters is a finding under the project's settings."""
    bad = tmp_path / "long.py"
    bad.write_text("x = '" + "a" * 115 + "'\n")
    p = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "--config",
                        str(ROOT / "pyproject.toml"), str(bad)], capture_output=True, text=True)
    assert p.returncode == 1 and "E501" in p.stdout, p.stdout + p.stderr
