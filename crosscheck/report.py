"""Summaries of law results: ID x target x dtype, pass or worst error in units of the bound."""
from __future__ import annotations

import math
from collections import defaultdict


def merge_into(cell: list, status: str, worst) -> None:
    """One law run into a cell [status, worst ratio]: FAIL if a run failed or errored, else known
    if one is a known deviation, else pass if one passed, else skip; the worst is the largest."""
    if status in ("fail", "error"):
        cell[0] = "FAIL"
    elif status == "known" and cell[0] in ("skip", "pass"):
        cell[0] = "known"
    elif status == "pass" and cell[0] == "skip":
        cell[0] = "pass"
    if worst is not None:
        cell[1] = worst if cell[1] is None else max(cell[1], worst)


def _cells(results, merge=False):
    """(id, target, dtype) -> (status, worst ratio over its accuracy-type laws); with ``merge``,
    both dtypes in one cell (dtype None)."""
    cells = defaultdict(lambda: ["skip", None])
    for r in results:
        merge_into(cells[(r.ids[0], r.target, None if merge else r.dtype)], r.status, r.worst)
    return cells


def _fmt(cell) -> str:
    status, worst = cell
    if status == "skip":
        return "-"
    w = "" if worst is None else (" inf" if not math.isfinite(worst) else f" {worst:.2g}")
    return {"pass": "pass", "known": "known"}.get(status, "FAIL") + w


def _grid(results, targets, merge=False):
    cells = _cells(results, merge)
    ids = sorted({r.ids[0] for r in results if r.status != "skip"} or {r.ids[0] for r in results})
    cols = ([(t.name, None) for t in targets] if merge
            else [(t.name, d) for t in targets for d in ("float32", "float64")])
    return ids, cols, cells


def _label(n, d):
    return n.replace("impl-", "") + ("" if d is None else " " + d.replace("float", "f"))


def summary_parts(results, targets, merge=False, list_failures=True):
    """(column labels, rows [spec ID, cell, ...], the lines under the table): what summary_table lays
    out as text and a terminal draws as a table (crosscheck.console.print_summary)."""
    ids, cols, cells = _grid(results, targets, merge)
    labels = [_label(n, d) for n, d in cols]
    rows = [[i] + [_fmt(cells[(i, n, d)]) for n, d in cols] for i in ids]
    fails = [r for r in results if r.status in ("fail", "error")]
    lines = ["", "cells: pass/FAIL and the worst error seen, in units of the spec's bound (<= 1 passes)"
             + ("; both dtypes in one cell" if merge else "")]
    if fails and not list_failures:
        per = defaultdict(int)
        for r in fails:
            per[r.target] += 1
        lines += ["", f"{len(fails)} failing law runs: " + ", ".join(f"{t} {n}" for t, n in per.items())]
    elif fails:
        lines += ["", f"{len(fails)} failing:"]
        for r in fails:
            lines.append(f"  {r.law} on {r.target} {r.dtype}" + (f" ({r.severity})" if r.severity else "")
                         + f": {r.message}")
            if r.replay:
                lines.append(f"    replay: {r.replay}")
    else:
        n = sum(r.status == "pass" for r in results)
        lines += ["", f"all {n} law runs pass" if n else "nothing judged: every law run skipped"]
    return labels, rows, lines


def summary_table(results, targets, merge=False, list_failures=True) -> str:
    """The table as text: spec ID x target (x dtype unless ``merge``)."""
    labels, rows, notes = summary_parts(results, targets, merge, list_failures)
    w = max([14] + [len(l) + 2 for l in labels])
    head = f"{'spec ID':28}" + "".join(f"{l:>{w}}" for l in labels)
    lines = [head, "-" * len(head)] + [f"{r[0]:28}" + "".join(f"{c:>{w}}" for c in r[1:]) for r in rows]
    return "\n".join(lines + notes)


def summary_markdown(results, targets, report, merge=False) -> str:
    ids, cols, cells = _grid(results, targets, merge)
    out = ["# cgconform run", "",
           f"profile `{report['profile']}`, seed {report['seed'] if report['seed'] is not None else 'derandomised'}, "
           f"{report['seconds']} s", "",
           "Targets: " + ", ".join(f"{t.name} {t.version}" + (" (flushes subnormals)" if t.flushes_subnormals else "")
                                   for t in targets), "",
           "| spec ID | " + " | ".join(_label(n, d) for n, d in cols) + " |",
           "|---|" + "---|" * len(cols)]
    for i in ids:
        out.append(f"| `{i}` | " + " | ".join(_fmt(cells[(i, n, d)]) for n, d in cols) + " |")
    fails = [r for r in results if r.status in ("fail", "error")]
    out += ["", "Cells: pass/FAIL and the worst error seen in units of the spec's bound (<= 1 passes).", ""]
    if fails:
        out.append("## Failures")
        for r in fails:
            out += [f"- `{r.law}` on {r.target} {r.dtype}" + (f" ({r.severity})" if r.severity else "")
                    + f": {r.message}"
                    + (f" (documented: {r.documented})" if getattr(r, "documented", "") else ""),
                    f"  - replay: `{r.replay}`"]
    return "\n".join(out) + "\n"
