"""What every command prints and how: messages to standard error; progress to standard error too
(standard output is the results', and with `--json -` the JSON's alone): a bar on a terminal, a
plain line every few seconds and a last one saying what was done otherwise (a CI log); tables on
standard output, drawn by rich on a terminal and as plain text otherwise; JSON to a file or to
standard output alone (`--json -`); the table of a gate's targets and its verdict (the exit code,
after saying why for each target it checked nothing on).

A stream is a terminal when it is a tty and TERM is not dumb; CGCONFORM_FORCE_TERMINAL=1 (or 0)
says so (or not) whatever it is. NO_COLOR: a terminal's bars and tables without colour. rich is
imported only when a terminal is drawn on (its import costs about 90 ms: `--help`, and every
command in a log, go without it)."""
from __future__ import annotations

import contextlib
import json
import os
import sys
import threading
import time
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

    checked = [r for r in reports if r.status == "checked"]

    class _T:  # what the table needs of a target
        def __init__(self, rep):
            self.name, self.version, self.flushes_subnormals = rep.name, rep.version, False

    if checked:
        print_summary([LawResult.from_json(r) for rep in checked for r in rep.results], [_T(r) for r in checked])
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


# --- terminal or not ---------------------------------------------------------------------------

PLAIN_EVERY = 5.0  # seconds between progress lines in a log (not a terminal)


def is_terminal(stream=None) -> bool:
    """Whether ``stream`` (standard error by default) is drawn on: a tty, TERM not dumb (a dumb
    terminal cannot move the cursor back over a bar), unless CGCONFORM_FORCE_TERMINAL is 1 or 0."""
    force = os.environ.get("CGCONFORM_FORCE_TERMINAL", "")
    if force in ("0", "1"):
        return force == "1"
    if os.environ.get("TERM", "").lower() in ("dumb", "unknown"):
        return False
    try:
        return (sys.stderr if stream is None else stream).isatty()
    except (AttributeError, ValueError):  # no isatty, or closed
        return False


def rich_console(stream):
    """A rich Console drawing on ``stream``, which is_terminal has said is a terminal (forced, so that
    CGCONFORM_FORCE_TERMINAL=1 draws on a pipe too)."""
    from rich.console import Console

    return Console(file=stream, force_terminal=True, no_color=os.environ.get("NO_COLOR", "") != "",
                   highlight=False)


# --- progress ----------------------------------------------------------------------------------

class Bar:
    """What progress() yields: ``done`` of ``total`` (None: not known yet) ``unit`` of ``what``, and a
    status, key value pairs shown after the count (the failures so far, what runs now)."""

    def __init__(self, display, what: str, total, unit: str):
        self.what, self.total, self.unit, self.done = what, total, unit, 0
        self.status: dict = {}
        self.started = display.clock()
        self._display = display
        self._task = None  # the rich task drawing it, on a terminal

    def advance(self, n: int = 1, **status) -> None:
        """``n`` more done (0: only the status changes); a status value None removes its key."""
        with self._display.lock:
            self.update(done=self.done + n, **status)

    def update(self, *, done=None, total=None, **status) -> None:
        """As advance, with the count (and the total) given, not added to."""
        with self._display.lock:
            if done is not None:
                self.done = done
            if total is not None:
                self.total = total
            for k, v in status.items():
                self.status.pop(k, None)  # the keys given last, in their order: a status reads the same each time
                if v is not None:
                    self.status[k] = v
            self._display.changed(self)

    @contextlib.contextmanager
    def task(self, what: str, total=None, unit: str | None = None):
        """A bar of its own, under this one, for work that runs beside other work (`run` checks two
        targets at once); it goes when the work ends, the command then saying what it found."""
        bar = Bar(self._display, what, total, self.unit if unit is None else unit)
        self._display.add(bar)
        try:
            yield bar
        finally:
            self._display.remove(bar)

    def count(self) -> str:
        n = f"{self.done}/{self.total}" if self.total is not None else f"{self.done}"
        return f"{n} {self.unit}" if self.unit else n

    def status_text(self) -> str:
        return ", ".join(f"{k} {v}" for k, v in self.status.items())


def _paren(text: str) -> str:
    return f" ({text})" if text else ""


class _Quiet:
    """--quiet: nothing shown."""

    def __init__(self, clock):
        self.clock = clock
        self.lock = threading.RLock()  # run's threads advance their bars at once

    def add(self, bar): pass

    def changed(self, bar): pass

    def remove(self, bar): pass

    def close(self, root, stopped): pass


class _Lines(_Quiet):
    """Not a terminal (a CI log, a file, a pipe): a plain line at most every ``every`` seconds, the
    first only after that long (a short command prints just its last line), and a last line saying
    what was done. No escape code and no carriage return: a log is read line by line."""

    def __init__(self, stream, every, clock):
        super().__init__(clock)
        self.stream, self.every, self.bars = stream, every, []
        self.last = clock()

    def add(self, bar):
        with self.lock:
            self.bars.append(bar)

    def remove(self, bar):
        with self.lock:
            self.bars.remove(bar)

    def changed(self, bar):
        with self.lock:
            now = self.clock()
            if now - self.last < self.every or not self.bars:
                return
            self.last = now
            root, subs = self.bars[0], self.bars[1:]
            self._write(f"{root.what}: {root.count()}, {now - root.started:.0f}s{_paren(root.status_text())}"
                        + "".join(f"; {b.what} {b.count()}{_paren(b.status_text())}" for b in subs))

    def close(self, root, stopped):
        with self.lock:
            took = self.clock() - root.started
            said = f"stopped at {root.count()} after {took:.1f}s" if stopped else f"{root.count()} in {took:.1f}s"
            self._write(f"{root.what}: {said}{_paren(root.status_text())}")

    def _write(self, line):
        try:
            self.stream.write(line + "\n")
            self.stream.flush()
        except (OSError, ValueError):  # a closed pipe: progress is not worth an error
            pass


def _rich_columns():
    """The bar's columns: what, the bar, count/total and unit, rate, elapsed, status (rich is
    imported here: only a terminal needs it)."""
    from rich.progress import BarColumn, ProgressColumn, TextColumn, TimeElapsedColumn
    from rich.table import Column
    from rich.text import Text

    class Count(ProgressColumn):
        def render(self, task):
            n = f"{task.completed:.0f}/{task.total:.0f}" if task.total is not None else f"{task.completed:.0f}/?"
            unit = task.fields.get("unit")
            return Text(f"{n} {unit}" if unit else n, style="progress.download")

    class Rate(ProgressColumn):
        def render(self, task):
            v = task.speed
            return Text("" if v is None else f"{v:.1f}/s" if v < 10 else f"{v:.0f}/s", style="progress.data.speed")

    class Status(ProgressColumn):
        def render(self, task):  # one line, cut short with an ellipsis where the terminal is too narrow
            return Text(task.fields.get("status", ""), no_wrap=True, overflow="ellipsis")

    # The status is the only column a narrow terminal may narrow (the others do not wrap), so that a
    # bar stays one line and keeps its count. markup=False: a target's name may hold brackets
    # (name[variant]), which rich would read as markup
    fixed = dict(table_column=Column(no_wrap=True))
    return (TextColumn("{task.description}", markup=False, **fixed), BarColumn(bar_width=20, **fixed),
            Count(**fixed), Rate(**fixed), TimeElapsedColumn(**fixed), Status())


class _Bars(_Quiet):
    """A terminal: rich's bars, redrawn in place; a finished bar stays (the record of what was done),
    a task's goes; what is printed meanwhile goes above them (rich redirects sys.stdout and
    sys.stderr while it draws)."""

    def __init__(self, stream, clock):
        super().__init__(clock)
        from rich.progress import Progress

        self.progress = Progress(*_rich_columns(), console=rich_console(stream), get_time=clock)
        self.progress.start()

    def add(self, bar):
        with self.lock:
            indent = "  " if self.progress.tasks else ""  # a task, under its command's bar
            bar._task = self.progress.add_task(indent + bar.what, total=bar.total, completed=bar.done,
                                               unit=bar.unit, status=bar.status_text())

    def changed(self, bar):
        with self.lock:
            if bar._task is not None:
                self.progress.update(bar._task, completed=bar.done, total=bar.total, status=bar.status_text())

    def remove(self, bar):
        with self.lock:
            self.progress.remove_task(bar._task)
            bar._task = None

    def close(self, root, stopped):
        with self.lock:
            self.changed(root)
            if stopped:
                self.progress.update(root._task, description=f"{root.what} (stopped)")
            self.progress.stop()


@contextlib.contextmanager
def progress(total, what: str, unit: str = "", *, quiet=False, stream=None, terminal=None,
             every: float = PLAIN_EVERY, clock=time.monotonic):
    """The progress of a command that takes a while, on ``stream`` (standard error): yields a Bar,
    which the command advances. On a terminal, a rich bar: what, the bar, count/total and unit, the
    rate, the time elapsed and the status; otherwise plain lines (_Lines); nothing with ``quiet``.
    ``terminal``: whether to draw, None for is_terminal(stream). The bar is safe to advance from
    several threads. ``total`` None: not known yet (Bar.update(total=...) gives it)."""
    stream = sys.stderr if stream is None else stream
    if quiet:
        display = _Quiet(clock)
    elif is_terminal(stream) if terminal is None else terminal:
        display = _Bars(stream, clock)
    else:
        display = _Lines(stream, every, clock)
    bar = Bar(display, what, total, unit)
    display.add(bar)
    stopped = True
    try:
        yield bar
        stopped = False
    finally:
        display.close(bar, stopped)


def law_progress(bar: Bar):
    """The callback that check.check_target and check.check_vectors (so check_with_variants) report
    to, ``(done, total, law, dtype, result=None)``: before each law run or test group, and after it
    with its result (JSON), in the parent process, as the worker's answers come back. The targets
    of check_with_variants each count from 0: the bar counts on, its total grown by each one's. The
    status: the failures and the worst error (in units of the bound) so far, what runs now."""
    seen = {"base": 0, "done": 0, "total": 0, "failing": 0, "worst": None}

    def callback(done, total, law, dtype, result=None):
        if done < seen["done"]:  # the next target (an API variant) starts
            seen["base"] += seen["total"]
        seen["done"], seen["total"] = done, total
        if result is not None:
            seen["failing"] += result.get("status") in ("fail", "error")
            ratio = result.get("ratio")
            if ratio is not None and (seen["worst"] is None or float(ratio) > seen["worst"]):
                seen["worst"] = float(ratio)
        w = seen["worst"]
        bar.update(done=seen["base"] + done, total=seen["base"] + total, failing=seen["failing"],
                   worst=None if w is None else f"{w:.2g}x bound",
                   at=f"{law} {dtype}" if result is None else None)

    return callback


# --- tables ------------------------------------------------------------------------------------

def print_table(columns, rows, plain: str, *, after=(), right=None, style=None, stream=None) -> None:
    """``rows`` (lists of strings) under ``columns`` on ``stream`` (standard output): on a terminal a
    rich table, then the lines ``after`` it; otherwise ``plain``, exactly: the same table and lines
    as text (what a log, a pipe and the tests read). ``right``: the columns aligned right (all but
    the first by default); ``style``: a cell's text -> its rich style, or None."""
    stream = sys.stdout if stream is None else stream
    if not is_terminal(stream):
        print(plain, file=stream)
        return
    from rich import box
    from rich.table import Table
    from rich.text import Text

    right = set(range(1, len(columns))) if right is None else set(right)
    table = Table(box=box.SIMPLE_HEAD, header_style="bold", show_edge=False)
    for i, c in enumerate(columns):
        table.add_column(Text(c), justify="right" if i in right else "left", no_wrap=True)
    for row in rows:
        table.add_row(*(Text(str(c), style=(style(str(c)) if style else None) or "") for c in row))
    rich_console(stream).print(table)
    for line in after:  # as they are: the terminal wraps a long one, as it would in plain text
        print(line, file=stream)


def _cell_style(cell: str):
    return {"pass": "green", "FAIL": "bold red", "known": "yellow", "-": "dim"}.get(cell.split(" ")[0])


def print_summary(results, targets, merge=False, list_failures=True, stream=None) -> None:
    """report.summary_table (spec ID x target), drawn as a table on a terminal."""
    from .report import summary_parts, summary_table

    labels, rows, after = summary_parts(results, targets, merge, list_failures)
    print_table(["spec ID"] + labels, rows, summary_table(results, targets, merge, list_failures), after=after,
                style=_cell_style, stream=stream)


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
