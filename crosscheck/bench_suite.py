"""`cgconform bench --suite`: how fast the suite judges cases on a target, and where the time goes.

Each target's laws run in this process as `check` runs them (the runner, derandomised, the
profile's examples), from a cold oracle cache, while a sampling thread reads the main thread's
stack every millisecond and files each sample, weighted by the time since the one before, under
one of four shares:

- the target: inside ``Target.call`` (the library's code and its adapter's conversions);
- the oracle: the exact arithmetic, wherever it is asked for (the oracles, the bounds, the laws'
  exact comparisons, the strategies' correctly rounded functions): a sample whose innermost
  Python frame is in mpmath, ``fractions`` or the spec package;
- the judge: the rest of a law's body (its numpy work, composing bounds, the runner);
- Hypothesis: the rest (drawing the cases: the engine and the strategies).

A sampler, not cProfile: profiling slows Python code several times more than C code, which would
skew the shares, and the run is timed as it is. In-process, unlike `check` (a worker process per
target): no pipe, no timeout watch. Figures with the machine named go in docs/speed.md; never in a
test (the machine is shared)."""
from __future__ import annotations

import os
import platform
import sys
import threading
import time

from cgconform.properties import all_laws, run_law
from cgconform.properties.accuracy import clear_cache

SHARES = ("oracle", "hypothesis", "target", "judge")
# "<string>": the methods mpmath generates at import
_ORACLE_FILES = (f"{os.sep}mpmath{os.sep}", f"{os.sep}fractions.py", "<string>")
_TARGET = (os.path.join("properties", "target.py"), "call")
_BODY = (os.path.join("properties", "runner.py"), "run_once")


def _spec_dir() -> str:
    import cgconform.spec

    return os.path.dirname(cgconform.spec.__file__) + os.sep


def _laws(target, ids):
    return [law for law in all_laws() if (not ids or law.primary in ids) and all(target.supports(i) for i in law.ids)]


def classify(frame, spec_dir: str) -> str:
    """The share a stack sample (its innermost frame) belongs to."""
    f = frame.f_code.co_filename
    oracle = f.startswith(spec_dir) or any(s in f for s in _ORACLE_FILES)
    in_body = False
    while frame is not None:
        code = frame.f_code
        if code.co_name == _TARGET[1] and code.co_filename.endswith(_TARGET[0]):
            return "target"
        if code.co_name == _BODY[1] and code.co_filename.endswith(_BODY[0]):
            in_body = True
        frame = frame.f_back
    return "oracle" if oracle else "judge" if in_body else "hypothesis"


class _Sampler(threading.Thread):
    def __init__(self, thread_id: int, interval: float = 0.001):
        super().__init__(daemon=True)
        self.thread_id, self.interval = thread_id, interval
        self.counts = dict.fromkeys(SHARES, 0.0)
        self.done = threading.Event()
        self.spec_dir = _spec_dir()

    def run(self):
        # Each sample counts the time since the one before: the sampler needs the GIL, so it wakes
        # every millisecond while the main thread waits outside Python (jax's dispatch, say) but
        # only every switch interval (5 ms) while it runs Python; counting samples alone would
        # overweight the first.
        last = time.perf_counter()
        while not self.done.wait(self.interval):
            frame = sys._current_frames().get(self.thread_id)
            now = time.perf_counter()
            if frame is not None:
                self.counts[classify(frame, self.spec_dir)] += now - last
            last = now


def _run(target, laws, profile: str) -> tuple[int, int, dict]:
    """(law runs judged, cases judged, the shares) over every law and dtype, from a cold cache."""
    clear_cache()
    sampler = _Sampler(threading.get_ident())
    sampler.start()
    runs = cases = 0
    try:
        for law in laws:
            for dtype in law.dtypes:
                r = run_law(law, target, dtype, profile)
                if r.status != "skip":
                    runs, cases = runs + 1, cases + r.examples
    finally:
        sampler.done.set()
        sampler.join()
    n = sum(sampler.counts.values())
    return runs, cases, {k: v / n if n else 0.0 for k, v in sampler.counts.items()}


def suite(targets, profile: str = "quick", ids=None, progress=None) -> list[dict]:
    """One row per target (Target objects): law runs, cases judged, seconds, cases per second and
    the four shares."""
    rows = []
    for target in targets:
        laws = _laws(target, ids)
        t0 = time.perf_counter()
        runs, cases, shares = _run(target, laws, profile)
        seconds = time.perf_counter() - t0
        row = {"target": target.name, "version": getattr(target, "version", ""), "profile": profile,
               "law_runs": runs, "cases": cases, "seconds": seconds,
               "cases_per_second": cases / seconds if seconds > 0 else 0.0, "shares": shares, "cpu": machine()}
        rows.append(row)
        if progress:
            progress(row)
    return rows


def machine() -> str:
    """The CPU's model name (what the figures are of), or the platform's processor string."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def markdown(rows) -> str:
    out = [f"cgconform bench --suite, {rows[0]['profile'] if rows else ''} profile, on {machine()}", "",
           "| target | law runs | cases judged | seconds | cases/s | oracle | Hypothesis | target | judge |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        s = r["shares"]
        out.append(f"| {r['target']} | {r['law_runs']} | {r['cases']} | {r['seconds']:.1f} | "
                   f"{r['cases_per_second']:.0f} | " + " | ".join(f"{100 * s[k]:.0f}%" for k in SHARES) + " |")
    return "\n".join(out)
