"""What the commands print: progress (a rich bar on a terminal, rate-limited plain lines in a log)
and tables (rich on a terminal, today's plain text otherwise), crosscheck/console.py."""
import io
import json
import math
import os
import re
import subprocess
import sys

import pytest

from cgconform.crosscheck import console as C
from cgconform.crosscheck.report import summary_parts, summary_table
from cgconform.properties import LawResult

ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")


class Clock:
    """A clock the test moves: the plain lines' rate limit without sleeping."""

    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


@pytest.fixture
def env(monkeypatch):
    """No terminal forced, a terminal that is not dumb, colours allowed, whatever the test's runner has."""
    for k in ("CGCONFORM_FORCE_TERMINAL", "NO_COLOR", "FORCE_COLOR", "TTY_COMPATIBLE"):
        monkeypatch.delenv(k, raising=False)
    monkeypatch.setenv("TERM", "xterm-256color")
    monkeypatch.setenv("COLUMNS", "160")
    return monkeypatch


# --- plain lines (not a terminal) -----------------------------------------------------------------

def test_plain_progress_is_rate_limited_and_its_last_line_says_what_was_done(env):
    out, clock = io.StringIO(), Clock()
    with C.progress(20, "impl-numpy", "law runs", stream=out, every=5.0, clock=clock) as bar:
        for i in range(20):
            clock.t += 1.0
            bar.advance(1, failing=i // 10, at=f"law{i} float64")
    text = out.getvalue()
    assert "\x1b" not in text and "\r" not in text  # a log reads line by line
    lines = text.splitlines()
    # 20 advances over 20 s, a line at most every 5 s: at 5, 10, 15 and 20 s, then the last
    assert lines[:-1] == ["impl-numpy: 5/20 law runs, 5s (failing 0, at law4 float64)",
                          "impl-numpy: 10/20 law runs, 10s (failing 0, at law9 float64)",
                          "impl-numpy: 15/20 law runs, 15s (failing 1, at law14 float64)",
                          "impl-numpy: 20/20 law runs, 20s (failing 1, at law19 float64)"]
    assert lines[-1] == "impl-numpy: 20/20 law runs in 20.0s (failing 1, at law19 float64)"


def test_plain_progress_of_a_short_command_is_its_last_line_alone(env):
    out, clock = io.StringIO(), Clock()
    with C.progress(None, "vectors export", "IDs", stream=out, every=5.0, clock=clock) as bar:
        for i in range(3):
            clock.t += 1.0
            bar.update(done=i, total=3, at=f"id{i}")
        bar.update(done=3, at=None)
    assert out.getvalue() == "vectors export: 3/3 IDs in 3.0s\n"


def test_plain_progress_says_where_it_stopped(env):
    out, clock = io.StringIO(), Clock()
    with pytest.raises(KeyboardInterrupt), C.progress(10, "spec coverage", "planted bugs", stream=out,
                                                      clock=clock) as bar:
        clock.t += 2.0
        bar.advance(4, at="bug4")
        raise KeyboardInterrupt
    assert out.getvalue() == "spec coverage: stopped at 4/10 planted bugs after 2.0s (at bug4)\n"


def test_plain_progress_lines_name_the_tasks_running_beside_each_other(env):
    out, clock = io.StringIO(), Clock()
    with C.progress(2, "run", "targets", stream=out, every=5.0, clock=clock) as top:
        with top.task("impl-jax", unit="law runs") as a, top.task("scipy", unit="law runs") as b:
            a.update(done=3, total=10)
            clock.t += 6.0
            b.update(done=1, total=4, at="quat.norm float32")
        top.advance(2)
    lines = out.getvalue().splitlines()
    assert lines == ["run: 0/2 targets, 6s; impl-jax 3/10 law runs; scipy 1/4 law runs (at quat.norm float32)",
                     "run: 2/2 targets in 6.0s"]


def test_quiet_progress_prints_nothing(env):
    out = io.StringIO()
    with C.progress(3, "impl-numpy", "law runs", quiet=True, stream=out, terminal=True, every=0) as bar:
        bar.advance(3, at="x")
    assert out.getvalue() == ""


# --- the bar (a terminal) ----------------------------------------------------------------------

def _bar_output(**kw):
    out = io.StringIO()
    with C.progress(10, "impl-numpy", "law runs", stream=out, **kw) as bar:
        bar.advance(3, failing=1, at="quat.to_matrix:orthogonal float64")
    return out.getvalue()


def test_terminal_progress_draws_a_bar_with_the_count_and_the_status(env):
    text = _bar_output(terminal=True)
    plain = ANSI.sub("", text)
    assert "\x1b[" in text  # drawn: escape codes, redrawn in place
    assert "━" in plain  # the bar
    assert "3/10 law runs" in plain
    assert "failing 1, at quat.to_matrix:orthogonal float64" in plain
    assert re.search(r"\d:\d\d:\d\d", plain)  # the time elapsed


def test_terminal_is_forced_by_the_environment_and_a_dumb_terminal_gets_plain_lines(env):
    env.setenv("CGCONFORM_FORCE_TERMINAL", "1")
    assert "\x1b[" in _bar_output()
    env.setenv("CGCONFORM_FORCE_TERMINAL", "0")
    assert re.fullmatch(r"impl-numpy: 3/10 law runs in [0-9.]+s \(failing 1, at quat.to_matrix:orthogonal float64\)\n",
                        _bar_output())
    env.delenv("CGCONFORM_FORCE_TERMINAL")

    class Tty(io.StringIO):
        def isatty(self):
            return True

    assert C.is_terminal(Tty()) and not C.is_terminal(io.StringIO())
    env.setenv("TERM", "dumb")
    assert not C.is_terminal(Tty())
    env.setenv("CGCONFORM_FORCE_TERMINAL", "1")
    assert C.is_terminal(io.StringIO())


def test_no_color_draws_the_bar_without_colour(env):
    coloured = _bar_output(terminal=True)
    env.setenv("NO_COLOR", "1")
    bare = _bar_output(terminal=True)
    colour = re.compile(r"\x1b\[[0-9;]*(3[0-9]|9[0-7]|38;[0-9;]+)m")
    assert colour.search(coloured) and not colour.search(bare)
    assert "3/10 law runs" in ANSI.sub("", bare)


def test_law_progress_counts_on_over_the_variants_and_keeps_the_worst(env):
    out, clock = io.StringIO(), Clock()
    with C.progress(None, "scipy", "law runs", stream=out, clock=clock) as bar:
        cb = C.law_progress(bar)
        # check_with_variants: the base's 3 law runs, then its variant's 2, each counted from 0
        for total, results in ((3, [("pass", 0.5), ("fail", 2.0), ("pass", None)]),
                               (2, [("error", None), ("pass", "inf")])):
            for i, (status, ratio) in enumerate(results):
                cb(i, total, f"law{i}", "float64")
                assert bar.status["at"] == f"law{i} float64"
                cb(i + 1, total, f"law{i}", "float64", {"status": status, "ratio": ratio})
    assert (bar.done, bar.total) == (5, 5)
    assert bar.status == {"failing": 2, "worst": "infx bound"} and "at" not in bar.status
    assert out.getvalue() == "scipy: 5/5 law runs in 0.0s (failing 2, worst infx bound)\n"


# --- tables --------------------------------------------------------------------------------------

class _T:
    def __init__(self, name):
        self.name, self.version, self.flushes_subnormals = name, "1.0", False


RESULTS = [LawResult("quat.norm:unit", ("quat.norm",), "impl-numpy", "float64", "pass", worst=0.25),
           LawResult("quat.norm:unit", ("quat.norm",), "impl-numpy", "float32", "fail", worst=math.inf,
                     message="far off", replay="cgconform replay quat.norm:unit"),
           LawResult("quat.mul:assoc", ("quat.mul",), "scipy[single]", "float64", "known", worst=0.5),
           LawResult("quat.mul:assoc", ("quat.mul",), "impl-numpy", "float64", "pass", worst=0.031)]
TARGETS = [_T("impl-numpy"), _T("scipy[single]")]


@pytest.mark.parametrize("merge", [False, True])
def test_summary_off_a_terminal_is_the_plain_table_exactly(env, merge):
    out = io.StringIO()
    C.print_summary(RESULTS, TARGETS, merge=merge, stream=out)
    assert out.getvalue() == summary_table(RESULTS, TARGETS, merge=merge) + "\n"


@pytest.mark.parametrize("merge", [False, True])
def test_summary_on_a_terminal_holds_every_cell_of_the_plain_table(env, merge):
    env.setenv("CGCONFORM_FORCE_TERMINAL", "1")
    out = io.StringIO()
    C.print_summary(RESULTS, TARGETS, merge=merge, stream=out)
    text = out.getvalue()
    drawn = ANSI.sub("", text)
    assert "\x1b[" in text and drawn != summary_table(RESULTS, TARGETS, merge=merge) + "\n"
    labels, rows, after = summary_parts(RESULTS, TARGETS, merge)
    lines = drawn.splitlines()
    header = next(l for l in lines if "spec ID" in l)
    assert re.search(r"\s+".join(map(re.escape, labels)), header), header  # every label, in order
    for row in rows:  # each row on its line, its cells in order ("scipy[single]": no markup read)
        line = next(l for l in lines if l.split() and l.split()[0] == row[0])
        assert re.search(r"\s+".join(map(re.escape, row)), line), (row, line)
    assert "FAIL inf" in drawn and "known 0.5" in drawn
    for note in after:  # the legend and the failures, as they are
        assert note in lines


def test_a_table_on_a_terminal_draws_its_cells_and_off_one_prints_the_plain_text(env):
    rows = [["quat.norm", "yes", "3", "2", ""], ["euclid.dot", "NO", "1", "0", "seed-dot"]]
    out = io.StringIO()
    C.print_table(["id", "impl", "laws", "planted caught", "errata"], rows, "the plain text", stream=out)
    assert out.getvalue() == "the plain text\n"
    env.setenv("CGCONFORM_FORCE_TERMINAL", "1")
    out = io.StringIO()
    C.print_table(["id", "impl", "laws", "planted caught", "errata"], rows, "the plain text", stream=out,
                  right=(2, 3), style=lambda c: "bold red" if c == "NO" else None)
    drawn = ANSI.sub("", out.getvalue())
    assert "the plain text" not in drawn
    assert re.search(r"id\s+impl\s+laws\s+planted caught\s+errata", drawn)
    assert re.search(r"euclid\.dot\s+NO\s+1\s+0\s+seed-dot", drawn) and re.search(r"quat\.norm\s+yes\s+3\s+2", drawn)
    assert "\x1b[1;31mNO " in out.getvalue()  # styled, and aligned left as asked


# --- the command, in a log and on a terminal -------------------------------------------------------

def _cg(*args, **env):
    e = {k: v for k, v in os.environ.items() if k not in ("CGCONFORM_FORCE_TERMINAL", "NO_COLOR")}
    return subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", *args], capture_output=True, text=True,
                          env=dict(e, COLUMNS="160", TERM="xterm", **env))


def test_vectors_check_in_a_log_and_on_a_terminal():
    args = ("vectors", "check", "--target", "impl-numpy", "--id", "euclid.dot")
    log = _cg(*args)
    assert log.returncode == 0, log.stderr
    assert "\x1b" not in log.stderr + log.stdout and "\r" not in log.stderr
    assert re.search(r"^impl-numpy: 6/6 groups in [0-9.]+s \(failing 0, worst [0-9.]+x bound\)$", log.stderr, re.M), \
        log.stderr
    assert log.stdout.startswith("spec ID                          numpy f32     numpy f64\n---")
    tty = _cg(*args, "--json", "-", CGCONFORM_FORCE_TERMINAL="1")
    assert tty.returncode == 0, tty.stderr
    json.loads(tty.stdout)  # standard output is the JSON's alone, bar and table or not
    drawn = ANSI.sub("", tty.stderr)
    assert "\x1b[" in tty.stderr and "6/6 groups" in drawn and "━" in drawn, tty.stderr
    assert re.search(r"euclid\.dot\s+pass [0-9.]+\s+pass [0-9.]+", drawn) and "-----" not in drawn, drawn
    quiet = _cg(*args, "--quiet", CGCONFORM_FORCE_TERMINAL="1")
    assert "groups in" not in quiet.stderr and "━" not in ANSI.sub("", quiet.stderr) and "6/6" not in quiet.stderr
