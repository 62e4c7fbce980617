"""`cgconform check`: every applicable law on a target, each target in its own process.

A target that crashes (a segfault in a C extension) or hangs on an input must not take the run
down: the parent gives each law a timeout, and when the process dies or the time runs out it
records an error with the input the target was last called on (the worker writes it before each
call), starts a new process, and goes on with the next law."""
from __future__ import annotations

import json
import os
import queue
import shlex
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field

from .worker import MARK

EXIT_OK, EXIT_VIOLATION, EXIT_USAGE = 0, 1, 2  # every command's exit codes (exit_code, below, and cli)

DEFAULT_TIMEOUT = 300.0  # seconds per law and dtype; a thorough run is given 10 times as long


@dataclass
class TargetReport:
    name: str
    version: str = ""
    conventions: str = ""
    status: str = "checked"  # checked | skipped | error
    reason: str = ""
    kind: str = ""  # why skipped: not-installed | import-error
    results: list = field(default_factory=list)  # LawResult.to_json() dicts, plus "id"
    # API variants (Target.variants): the base's {variant: spec IDs}; a variant's report, named
    # "base[variant]", names its base
    variants: dict = field(default_factory=dict)
    variant_of: str = ""

    def to_json(self) -> dict:
        return dict(self.__dict__)


class _Worker:
    def __init__(self, target: str, profile: str, seed, case_file: str):
        cmd = [sys.executable, "-m", "cgconform.crosscheck.worker", "--target", target, "--profile", profile,
               "--case-file", case_file] + (["--seed", str(seed)] if seed is not None else [])
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                     text=True, bufsize=1, env=dict(os.environ, PYTHONUNBUFFERED="1"))
        self.lines: queue.Queue = queue.Queue()
        threading.Thread(target=self._pump, daemon=True).start()

    def _pump(self):
        for line in self.proc.stdout:
            if line.startswith(MARK):
                self.lines.put(json.loads(line[len(MARK):]))
        self.lines.put(None)  # EOF: the process ended

    def receive(self, timeout: float):
        """The next message; None when the process died; TimeoutError when it took too long."""
        try:
            return self.lines.get(timeout=timeout)
        except queue.Empty:
            raise TimeoutError from None

    def send(self, obj) -> bool:
        try:
            self.proc.stdin.write(json.dumps(obj) + "\n")
            self.proc.stdin.flush()
            return True
        except (BrokenPipeError, OSError):
            return False

    def stop(self, kill=False):
        if self.proc.poll() is None:
            if kill:
                self.proc.kill()
            else:
                try:
                    self.proc.stdin.close()
                    self.proc.wait(timeout=10)
                except (OSError, subprocess.TimeoutExpired):
                    self.proc.kill()
        self.proc.wait()


def _last_case(path: str):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _error(law, dtype, target, message, case):
    inputs = case["inputs"] if case else None
    replay = (f"cgconform replay {law.name} --target {shlex.quote(target)} --case '{json.dumps(inputs)}'"
              if inputs is not None else "")
    return {"law": law.name, "ids": list(law.ids), "id": law.primary, "target": target, "dtype": dtype,
            "status": "error", "severity": "crashed", "worst": None, "bound": None, "ratio": None, "examples": 0,
            "counterexample": inputs,
            "message": message + (f" (last call: {case['id']})" if case else ""), "replay": replay}


class _Session:
    """A target's worker process for one run: asked one request at a time, and started anew after
    it died or hung (the case file then says what the target was last called on)."""

    def __init__(self, name: str, profile: str, seed, timeout: float):
        self.name, self.profile, self.seed, self.timeout = name, profile, seed, timeout
        fd, self.case_file = tempfile.mkstemp(prefix="cgconform-case-", suffix=".json")
        os.close(fd)
        self.worker = _Worker(name, profile, seed, self.case_file)
        self.head = _header(self.worker)
        if "name" not in self.head:
            self.worker.stop(kill=True)
            self.worker = None

    def report(self) -> TargetReport:
        """The target's report from its header: checked (results to come), skipped or error."""
        h = self.head
        if "name" in h:
            return TargetReport(h["name"], h["version"], h["conventions"], variants=h.get("variants") or {},
                                variant_of=h.get("variant_of", ""))
        return TargetReport(self.name, status="skipped" if "skip" in h else "error",
                            reason=h.get("skip") or h.get("error"),
                            kind=h.get("kind", ""))

    def ask(self, request: dict):
        """(answer, None), or (None, incident) when the process died, hung, or could not be
        restarted: {"message", "case" (the last call's, or None), "hung"}."""
        if self.worker is None:
            self.worker = _Worker(self.name, self.profile, self.seed, self.case_file)
            if not _ready(self.worker):
                self.worker.stop(kill=True)
                self.worker = None
                return None, {"message": "the target process could not be restarted", "case": None, "hung": False}
        open(self.case_file, "w").close()
        t0 = time.time()
        msg = None
        if self.worker.send(request):
            try:
                msg = self.worker.receive(self.timeout)
            except TimeoutError:
                self.worker.stop(kill=True)
                self.worker = None
                return None, {"message": f"timed out after {self.timeout:.0f} s", "case": _last_case(self.case_file),
                              "hung": True}
        if msg is None:
            code = self.worker.proc.wait()
            self.worker = None
            return None, {"message": f"the target process died (exit {code}) after {time.time() - t0:.1f} s",
                          "case": _last_case(self.case_file), "hung": False}
        return msg, None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.worker is not None:
            self.worker.stop()
        try:
            os.unlink(self.case_file)
        except OSError:
            pass


LAW_RUNS_PER_WORKER = 16  # fewer law runs than this per process: starting another costs more than it saves


def default_workers() -> int:
    """The worker processes a check may run per target: the cores this process may use (at most 8)."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    return max(1, min(8, cores))


def check_target(name: str, laws, dtypes, profile="default", seed=None, timeout=None, progress=None,
                 workers=1) -> TargetReport:
    """Run every law of ``laws`` that the target implements, for each dtype, in child processes:
    up to ``workers`` of them, each taking the next law run as it finishes one (one per
    LAW_RUNS_PER_WORKER law runs at most). A law run's verdict does not depend on the process it
    runs in (derandomised, or seeded per law); the results keep the order of the laws."""
    timeout = timeout or DEFAULT_TIMEOUT * (10 if profile == "thorough" else 1)
    with _Session(name, profile, seed, timeout) as session:
        report = session.report()
        if report.status != "checked":
            return report
        ids = set(session.head["ids"])
        todo = [(law, d) for law in laws if set(law.ids) <= ids for d in dtypes if d in law.dtypes]
        results: list = [None] * len(todo)
        lock = threading.Lock()
        state = {"next": 0, "done": 0}

        def take():
            with lock:
                i = state["next"]
                if i >= len(todo):
                    return None
                state["next"] += 1
                if progress:  # (done, total, what runs now), and after it the same with its result
                    progress(state["done"], len(todo), todo[i][0].name, todo[i][1])
                return i

        def serve(sess):
            while (i := take()) is not None:
                law, dtype = todo[i]
                msg, incident = sess.ask({"law": law.name, "dtype": dtype})
                if incident:
                    msg = _error(law, dtype, name, incident["message"], incident["case"])
                else:
                    msg["id"] = law.primary
                with lock:
                    results[i] = msg
                    state["done"] += 1
                    if progress:
                        progress(state["done"], len(todo), law.name, dtype, msg)

        failed: list = []  # an exception in another worker's thread, raised here: never a result left out

        def helper():
            # another process for the same target; one that does not start leaves the work to the others
            try:
                with _Session(name, profile, seed, timeout) as extra:
                    if extra.worker is not None:
                        serve(extra)
            except BaseException as e:  # noqa: BLE001 - re-raised in the caller's thread below
                failed.append(e)

        threads = [threading.Thread(target=helper, daemon=True)
                   for _ in range(min(max(1, workers), max(1, len(todo) // LAW_RUNS_PER_WORKER)) - 1)]
        for t in threads:
            t.start()
        serve(session)
        for t in threads:
            t.join()
        if failed:
            raise failed[0]
        report.results.extend(results)
        return report


def applies(law, ids, dtypes) -> bool:
    """Whether check_target runs ``law`` on a target with these spec IDs, in any of ``dtypes``."""
    return set(law.ids) <= set(ids) and any(d in law.dtypes for d in dtypes)


def check_with_variants(name: str, laws, dtypes, profile="default", seed=None, timeout=None, progress=None,
                        variants=True, workers=1) -> list[tuple[str, TargetReport]]:
    """check_target on the target ``name`` and then, with ``variants``, on each of its API variants
    (Target.variants) as a target of its own, ``name[variant]``, each in its own process: a list of
    (the name it was checked by, its report), the base's first, then the variants'. A variant that
    has none of the laws selected (an --id it lacks) is left out: it was not named, so it is not a
    target that judged nothing; one that has some is judged as any target is (a load error, or
    nothing judged, is the gate's exit 2)."""
    base = check_target(name, laws, dtypes, profile, seed, timeout, progress, workers)
    out = [(name, base)]
    if not variants or base.status != "checked":
        return out
    for variant, ids in base.variants.items():
        if any(applies(law, ids, dtypes) for law in laws):
            given = f"{name}[{variant}]"
            rep = check_target(given, laws, dtypes, profile, seed, timeout, progress, workers)
            if rep.status != "checked":  # it did not load: its report has the name it was given by
                rep.name, rep.variant_of = f"{base.name}[{variant}]", base.name
            out.append((given, rep))
    return out


MAX_INCIDENTS = 3  # crashes or hangs in one vectors group before its other tests are given up


def check_vectors(name: str, docs, dtypes, tc=None, timeout=None, outcomes=None, progress=None) -> TargetReport:
    """Every test group of ``docs`` in ``dtypes`` on the target, in a child process (as
    check_target): results as vectors.check's, plus "id". ``tc``: only these tcIds; ``outcomes``
    (a dict) collects each test's Outcome by (spec ID, tcId), for `record` and `diff`.

    A crash or a hang is an error of its group naming the tcId it happened on; the group's other
    tests are then run in a new process, until MAX_INCIDENTS in the group (a hang costs the whole
    timeout), after which the rest of the group is not run (recorded as not-checked)."""
    from . import vectors as V

    with _Session(name, "quick", None, timeout or DEFAULT_TIMEOUT) as session:
        report = session.report()
        if report.status != "checked":
            return report
        ids, own_dtypes = set(session.head["ids"]), tuple(session.head["dtypes"])
        todo = [(doc["specId"], g) for doc in docs for g in doc["testGroups"] if g["dtype"] in dtypes]
        for i, (fid, g) in enumerate(todo):
            if progress:
                progress(i, len(todo), g["law"], g["dtype"])
            why = V.skip_reason(report.name, fid in ids, own_dtypes, fid, g["dtype"])
            res = (V.skipped_group(report.name, fid, g, why, tc, outcomes).to_json() if why else
                   _group(session, report.name, fid, g, tc, outcomes))
            report.results.append(dict(res, id=fid))
            if progress:
                progress(i + 1, len(todo), g["law"], g["dtype"], report.results[-1])
        return report


def _group(session, target_name, fid, g, tc, outcomes) -> dict:
    """One group in the session's worker, the run going on after a crash or a hang (check_vectors)."""
    import math

    from cgconform.properties import LawResult

    from . import vectors as V

    todo = [t["tcId"] for t in g["tests"] if tc is None or t["tcId"] in tc]
    incidents, msg = [], None
    while True:
        msg, incident = session.ask({"vectors": {"specId": fid, "group": g}, "tc": todo,
                                     "outcomes": outcomes is not None})
        if incident is None:
            break
        at = (incident["case"] or {}).get("tcId")
        incidents.append((at, incident))
        todo = [t for t in todo if t != at]  # the tests before it are asked again: the dead process's answers are lost
        if at is None or len(incidents) >= MAX_INCIDENTS or not todo:
            break
    not_run = todo if incident is not None else []
    if outcomes is not None:
        for tc_, status, ratio, answer, message, severity in (msg or {}).pop("outcomes", []):
            outcomes[(fid, tc_)] = (g["law"], g["dtype"], V.Outcome(status, ratio, answer, message, severity))
        for at, inc in incidents:
            if at is not None:
                outcomes[(fid, at)] = (g["law"], g["dtype"], V.Outcome("fail", math.inf, inc["message"], inc["message"],
                                                                              "crashed"))
        for t in not_run:
            outcomes[(fid, t)] = (g["law"], g["dtype"], V.Outcome("not-checked", message="not run: the target "
                                                                  f"crashed or hung {len(incidents)} times "
                                                                  "in this group"))
    if not incidents:
        return msg
    # an error: the incidents first (each with its tcId), then what the other tests found
    where = f"{g['law']} [{g['dtype']}]"  # the law's name starts with the spec ID
    said = "; ".join(f"tcId {at}: {inc['message']}" if at is not None else f"{inc['message']} (no test reached)"
                     for at, inc in incidents)
    res = msg or LawResult(g["law"], (fid,), target_name, g["dtype"], "error").to_json()
    crashed = [at for at, _ in incidents if at is not None]
    rest = f"; {len(not_run)} other tests not run" if not_run else ""
    if msg and msg["status"] != "skip":
        rest += f"; the other tests: {msg['status']}" + (f" ({msg['message']})" if msg.get("message") else "")
    first = crashed[0] if crashed else None
    test = next((t for t in g["tests"] if t["tcId"] == first), None)
    res.update(status="error", severity="crashed", message=f"{where}: {said}{rest}",
               failing=sorted(set(res.get("failing", [])) | set(crashed)),
               counterexample={"tcId": first, "inputs": test["inputs"]} if test else None,
               replay=V.replay_command(shlex.quote(session.name), fid, first) if test else "")
    return res


def describe_target(name: str) -> dict:
    """The target's header (name, version, conventions, ids, dtypes, autodiff), from a worker
    process of its own; or {"name", "status": "skipped" | "error", "reason", "kind"}."""
    with _Session(name, "quick", None, DEFAULT_TIMEOUT) as session:
        head = session.head
    if "skip" in head or "error" in head:
        return {"name": name, "status": "skipped" if "skip" in head else "error",
                "reason": head.get("skip") or head.get("error"), "kind": head.get("kind", "")}
    return dict(head, status="available")


def _header(worker) -> dict:
    """The worker's first message: the target's header, or {"skip"|"error": reason}."""
    try:
        head = worker.receive(120.0)
    except TimeoutError:
        return {"error": "the target took over 120 s to load"}
    if head is None:
        return {"error": f"the target process died while loading (exit {worker.proc.wait()})"}
    return head


def _ready(worker) -> bool:
    try:
        head = worker.receive(120.0)
    except TimeoutError:
        return False
    return head is not None and "name" in head


def _judged(r: dict) -> bool:
    """Whether a result judged the target: a verdict on at least one case (a crash or a hang is
    one), not a skip."""
    return r["status"] in ("fail", "error", "known") or (r["status"] == "pass" and r.get("examples", 0) > 0)


def unchecked(reports, what: str = "law runs") -> list[str]:
    """Why the gate checked nothing on some target named: one line per target that did not load
    (not installed, installed but its import raised, its adapter failed to start) or judged
    nothing (no law or group applied, or all of them were skipped)."""
    from collections import Counter

    out = []
    for t in reports:
        if t.status != "checked":
            out.append(f"{t.name}: not checked: {t.reason}")
        elif not any(_judged(r) for r in t.results):
            if not t.results:
                why = f"no {what} apply (it has none of the spec IDs selected)"
            else:
                said = Counter(r.get("message") or r["status"] for r in t.results)
                why = f"all {len(t.results)} {what} skipped (" + "; ".join(
                    f"{m}: {k}" for m, k in said.most_common(2)) + ("; ..." if len(said) > 2 else "") + ")"
            out.append(f"{t.name}: nothing judged: {why}")
    return out


def exit_code(reports) -> int:
    """The verdict of `check` and `vectors check` on the targets named:

    2 when any of them was not checked: it did not load (not installed; installed, but its import
      raised; its adapter raised while starting; its process died or hung while loading), or it
      judged nothing (no law or group applied, e.g. an --id it lacks, or every one was skipped,
      e.g. --dtype float32 on a float64-only library, a --tc no group has). This comes first: the
      gate is broken and must be fixed, and a 0 or 1 would speak only for the other targets;
    1 otherwise when any check is violated (a law or group failed, the target crashed or hung);
    0 when every check holds (failures a known-deviations file covers hold)."""
    if unchecked(reports):
        return EXIT_USAGE
    bad = any(r["status"] in ("fail", "error") for t in reports for r in t.results)
    return EXIT_VIOLATION if bad else EXIT_OK


def _xml_text(text: str) -> str:
    """Text XML 1.0 can hold: a character it forbids (a control character in a library's message)
    becomes U+FFFD."""
    return "".join(c if c in "\t\n\r" or (" " <= c <= "\ud7ff") or ("\ue000" <= c <= "\ufffd")
                   or c >= "\U00010000" else "\ufffd" for c in text)


def junit_xml(reports) -> str:
    """The reports as JUnit XML (xml.etree.ElementTree): a testsuite per target, a testcase per law
    run or test group (`law[dtype]`); a target that was not checked is an error (the gate exits 2)."""
    import xml.etree.ElementTree as ET

    root = ET.Element("testsuites")
    for t in reports:
        res = t.results
        suite = ET.SubElement(root, "testsuite", {
            "name": _xml_text(t.name), "tests": str(max(len(res), 1)),
            "failures": str(sum(r["status"] == "fail" for r in res)),
            "errors": str(sum(r["status"] == "error" for r in res) + (t.status != "checked")),
            "skipped": str(sum(r["status"] == "skip" for r in res))})
        if t.status != "checked":  # an error, not a skip: the gate exits 2 on it
            case = ET.SubElement(suite, "testcase", {"classname": _xml_text(t.name), "name": "load"})
            ET.SubElement(case, "error", {"message": _xml_text(t.reason or "")})
        for r in res:
            case = ET.SubElement(suite, "testcase", {"classname": _xml_text(t.name),
                                                     "name": _xml_text(f"{r['law']}[{r['dtype']}]")})
            if r["status"] in ("fail", "error"):
                el = ET.SubElement(case, "failure" if r["status"] == "fail" else "error",
                                   {"message": _xml_text(r["message"][:200])})
                el.text = _xml_text(r["message"] + ("\nreplay: " + r["replay"] if r.get("replay") else ""))
            elif r["status"] == "skip":
                ET.SubElement(case, "skipped", {"message": _xml_text(r["message"])})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
