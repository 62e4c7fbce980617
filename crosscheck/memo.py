"""A memo of exact results on disk, shared by processes: what the exact oracle answered once for
some inputs, it answers again without being asked.

Only for values that are exact functions of their key: computed from exact inputs by mpmath and
Fractions alone (the oracle's answers, bounds and domains; a vectors test's expected values,
tolerances and flags), which are the same bits on every machine. Floating-point work (a strategy's
draws, a target's answers, the seed's literal versions) is never memoised, so a run with the memo
still does, on its own CPU, everything a CPU could change. Keys carry a digest of the source code
that computes the values (cgconform's spec, properties and the vectors export) and of the
versions of mpmath and numpy: any change to them starts a new memo, so an entry can never be
stale. One SQLite file in a folder; several processes may read and write it at once."""
from __future__ import annotations

import hashlib
import json
import sqlite3
from pathlib import Path

_CODE_DIGEST = None


def code_digest() -> str:
    """A digest of what computes the memoised values: the source of cgconform.spec,
    cgconform.properties and the vectors export, and the mpmath and numpy versions."""
    global _CODE_DIGEST
    if _CODE_DIGEST is None:
        import importlib.metadata

        import cgconform.properties
        import cgconform.spec

        h = hashlib.sha256()
        here = Path(__file__).resolve().parent
        files = [*sorted(Path(cgconform.spec.__file__).parent.glob("*.py")),
                 *sorted(Path(cgconform.properties.__file__).parent.glob("*.py")),
                 *sorted(here.glob("vectors*.py")), here / "lint.py", here / "memo.py"]
        for p in files:
            h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
        for dist in ("mpmath", "numpy"):
            h.update(f"{dist} {importlib.metadata.version(dist)}\0".encode())
        _CODE_DIGEST = h.hexdigest()[:24]
    return _CODE_DIGEST


class Memo:
    """get(kind, key) / put(kind, key, value) for JSON values; keys are JSON-able too."""

    FLUSH_EVERY = 500  # writes are batched: one transaction per this many entries

    def __init__(self, folder):
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        self.path = folder / "memo.sqlite"
        self._db = sqlite3.connect(self.path, timeout=120, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("CREATE TABLE IF NOT EXISTS memo (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        self._pending: dict = {}
        self.hits = self.misses = 0

    def _key(self, kind: str, key) -> str:
        blob = json.dumps([code_digest(), kind, key], separators=(",", ":"), allow_nan=False)
        return hashlib.sha256(blob.encode()).hexdigest()

    def get(self, kind: str, key):
        k = self._key(kind, key)
        if k in self._pending:
            self.hits += 1
            return json.loads(self._pending[k])
        row = self._db.execute("SELECT value FROM memo WHERE key = ?", (k,)).fetchone()
        if row is None:
            self.misses += 1
            return None
        self.hits += 1
        return json.loads(row[0])

    def put(self, kind: str, key, value) -> None:
        self._pending[self._key(kind, key)] = json.dumps(value, separators=(",", ":"), allow_nan=False)
        if len(self._pending) >= self.FLUSH_EVERY:
            self.flush()

    def flush(self) -> None:
        if not self._pending:
            return
        with self._db:
            self._db.execute("BEGIN IMMEDIATE")
            self._db.executemany("INSERT OR IGNORE INTO memo (key, value) VALUES (?, ?)", self._pending.items())
        self._pending.clear()

    def close(self) -> None:
        self.flush()
        self._db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
