"""What every command prints and how: messages to standard error, progress lines on a terminal,
JSON to a file or to standard output alone (`--json -`), the table of a gate's targets and its
verdict (the exit code, after saying why for each target it checked nothing on)."""
from __future__ import annotations

import contextlib
import json
import sys
from pathlib import Path

GATE_EXITS = """exit codes:
  0  every check holds (failures that --known lists hold)
  1  a check is violated: a law or test group failed, the target crashed or hung
  2  the gate is broken: a target named was not checked (not installed; installed, but its
     import raised; its adapter failed to start) or judged no case (an --id it lacks, a --dtype
     it does not compute in, every law or group skipped); or a usage error or a malformed input
     file (vectors, known deviations). With several targets, 2 comes before 1."""


def err(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def target_by_name(name: str):
    from .targets import UnknownTarget, make_target

    try:
        return make_target(name)
    except UnknownTarget as e:
        raise KeyError(e.args[0]) from None


def show(reports, stale, known_file, what):
    """The table of the checked targets, the failures accepted as known, the stale deviations."""
    from cgconform.properties import LawResult

    from .report import summary_table

    checked = [r for r in reports if r.status == "checked"]

    class _T:  # what the table needs of a target
        def __init__(self, rep):
            self.name, self.version, self.flushes_subnormals = rep.name, rep.version, False

    if checked:
        print(summary_table([LawResult.from_json(r) for rep in checked for r in rep.results], [_T(r) for r in checked]))
    accepted = sum(r["status"] == "known" for rep in checked for r in rep.results)
    if accepted:
        print(f"\n{accepted} failing {what} accepted as known deviations ({known_file})")
    for d in stale:
        print(f"stale known deviation (nothing fails there now on {d['targetName']}): {d['law']}"
              + (f" [{d['dtype']}]" if d.get("dtype") else ""))


def names_known(cmd, names) -> bool:
    """False, after saying so, when a name is no target's: a usage error, before anything runs."""
    from .targets import UnknownTarget, make_target, target_names

    for name in names:
        if name in target_names():
            continue  # known; whether it loads is the worker's to report (in its own process)
        try:
            make_target(name)
        except UnknownTarget as e:
            err(f"cgconform {cmd}: {e.args[0]}")
            return False
        except Exception:  # noqa: BLE001 - not installed, or crashing while it loads: the worker reports it
            pass
    return True


def verdict(cmd, reports, what) -> int:
    """The exit code of a gate (check.exit_code), after saying why for each target it checked nothing on."""
    from .check import exit_code, unchecked

    for why in unchecked(reports, what):
        err(f"cgconform {cmd}: {why}")
    return exit_code(reports)


def progress(args, name):
    def progress(i, n, law, dtype):
        if not getattr(args, "quiet", False) and sys.stderr.isatty():
            print(f"\r{name}: {i + 1}/{n} {law} {dtype}"[:110].ljust(110), end="", file=sys.stderr, flush=True)

    return progress


def progress_done(args):
    if not getattr(args, "quiet", False) and sys.stderr.isatty():
        print("\r" + " " * 110 + "\r", end="", file=sys.stderr)


_STDOUT = sys.stdout  # where `--json -` writes (the text goes to standard error meanwhile)


@contextlib.contextmanager
def json_alone_on_stdout(dest):
    """While a command runs with ``--json -``, its text goes to standard error and write_json to the
    real standard output."""
    global _STDOUT
    _STDOUT = sys.stdout
    if dest != "-":
        yield
        return
    with contextlib.redirect_stdout(sys.stderr):
        yield


def write_json(dest: str | None, data) -> None:
    """The results as JSON to the file ``dest``, or to standard output when it is '-'."""
    if dest is None:
        return
    text = json.dumps(data, indent=1)
    if dest == "-":
        _STDOUT.write(text + "\n")
        _STDOUT.flush()
    else:
        Path(dest).write_text(text)
