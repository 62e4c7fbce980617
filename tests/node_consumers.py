"""What the tests of the vectors' JavaScript consumers share (tests/test_glmatrix.py,
tests/test_threejs.py): finding node and the consumer's installed package, running its check.mjs
on the committed vectors, and reading its JSON."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


class Consumer:
    """crosscheck/<folder>/check.mjs, which needs node and node_modules/<package> (`make setup`):
    without them its tests fail, never skip."""

    def __init__(self, folder: str, package: str):
        self.here = ROOT / "crosscheck" / folder
        self.check = self.here / "check.mjs"
        self.folder, self.package = folder, package

    def node(self) -> str:
        node = shutil.which("node")
        if node is None:
            pytest.fail(f"node is not on PATH: install Node.js 20 and run `make setup` "
                        f"(it installs crosscheck/{self.folder})")
        if not (self.here / "node_modules" / self.package / "package.json").is_file():
            pytest.fail(f"crosscheck/{self.folder}/node_modules is missing: run `make setup` "
                        f"(npm ci in crosscheck/{self.folder})")
        return node

    def run(self, *args, env=None):
        return subprocess.run([self.node(), str(self.check), *map(str, args)], capture_output=True, text=True,
                              timeout=300, env={**os.environ, **(env or {})})

    def check_vectors(self, tmp_path, *args, env=None, name="out.json"):
        """(the process, its --json document or None) for a run on the committed vectors."""
        vec = vectors()
        if not vec.is_dir():
            pytest.fail(f"no vectors folder at {vec} (cgconform vectors export writes it)")
        out = tmp_path / name
        p = self.run("--vectors", vec, "--json", out, *args, env=env)
        return p, (json.loads(out.read_text()) if out.exists() else None)


def vectors() -> Path:
    return ROOT / "vectors"


def group(doc, law, dtype):
    return next(r for r in doc["results"] if r["law"] == law and r["dtype"] == dtype)
