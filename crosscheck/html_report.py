"""`cgconform report`: a static HTML report (one index.html and PNG plots, no script, no network) of
the results JSON that `cgconform check --json` and `cgconform run` (report/run.json) write.

Every number in the page is read from the JSON: a cell's worst ratio is the largest ``ratio`` of
its law runs (as in run.md, crosscheck.report), the profiles plot the (distance, ratio, ulps) points
the runner sampled (LawResult.accuracy_profile, properties/singular.py), and the failures are the
results' own messages, counterexamples and replay commands. Nothing is judged again here."""
from __future__ import annotations

import html
import json
import math
import re
from pathlib import Path

from .inputs import InputFileError, read_json, schema_error, validator

STATUSES = ("pass", "fail", "error", "known", "skip")
_RATIO = {"anyOf": [{"type": "number"}, {"type": "null"}, {"enum": ["inf", "-inf", "nan"]}]}
SCHEMA = {
    "type": "object", "required": ["targets"],
    "properties": {"targets": {"type": "array", "items": {
        "type": "object", "required": ["name", "status"],
        "properties": {
            "name": {"type": "string"}, "version": {"type": "string"},
            "status": {"enum": ["checked", "skipped", "error"]}, "reason": {"type": ["string", "null"]},
            "results": {"type": "array", "items": {
                "type": "object", "required": ["law", "ids", "dtype", "status"],
                "properties": {
                    "law": {"type": "string"}, "ids": {"type": "array", "items": {"type": "string"}, "minItems": 1},
                    "dtype": {"type": "string"}, "status": {"enum": list(STATUSES)}, "ratio": _RATIO,
                    "message": {"type": "string"}, "replay": {"type": "string"}, "severity": {"type": "string"},
                    "documented": {"type": "string"}, "failures": {"type": "integer"}, "examples": {"type": "integer"},
                    "worst_case": {"type": ["object", "null"], "properties": {"replay": {"type": "string"},
                                                                              "message": {"type": "string"}}},
                    "accuracy_profile": {"type": ["object", "null"], "required": ["distance", "cases", "points"],
                                         "properties": {"distance": {"type": "string"},
                                                        "cases": {"type": "integer"},
                                                        "points": {"type": "array", "items": {
                                                            "type": "array", "minItems": 4, "maxItems": 4,
                                                            "items": _RATIO}}}}}}}}}}},
}
_CHECK = None


class NothingToReport(ValueError):
    """The results hold no checked target with a law run: there is nothing to draw."""


def load(paths) -> list[tuple[str, dict]]:
    """(file name, results) for each file; InputFileError (exit 2) for one that is not results JSON."""
    global _CHECK
    _CHECK = _CHECK or validator(SCHEMA)
    docs = []
    for path in paths:
        doc = read_json(path, "results file")
        why = schema_error(_CHECK, doc)
        if why is not None:
            raise InputFileError(f"results file {path}: not the JSON of `cgconform check --json` or `cgconform run` "
                                 f"(report/run.json): {why}")
        docs.append((str(path), doc))
    return docs


def _f(x):
    """A JSON ratio or distance as a float (inf for "inf"), or None."""
    return None if x is None else float(x)


def _g(x) -> str:
    x = _f(x)
    return "-" if x is None else "inf" if x == math.inf else f"{x:.3g}"


def e(s) -> str:
    return html.escape(str(s), quote=True)


def grid(results) -> dict:
    """(spec ID, column label) -> [status, worst ratio] over both dtypes, by run.md's rule
    (crosscheck.report): FAIL if a law run failed or errored, else known if one is a known
    deviation, else pass if one passed, else skip; the worst is the largest ratio of them all."""
    from .report import merge_into

    cells: dict = {}
    for label, r in results:
        merge_into(cells.setdefault((r["ids"][0], label), ["skip", None]), r["status"], _f(r.get("ratio")))
    return cells


def columns(docs) -> list[tuple[str, dict, dict]]:
    """(column label, target report, its file's document) for every checked target; a name given by
    two files is told apart by the file's name."""
    seen, out = {}, []
    for src, doc in docs:
        for t in doc["targets"]:
            if t["status"] == "checked":
                seen.setdefault(t["name"], []).append(src)
    for src, doc in docs:
        for t in doc["targets"]:
            if t["status"] != "checked":
                continue
            label = t["name"] if len(seen[t["name"]]) == 1 else f"{t['name']} ({Path(src).name})"
            while label in {c[0] for c in out}:
                label += "'"
            out.append((label, t, doc))
    return out


def _slug(s: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]", "_", s)


def _canvas(w, h):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(w, h), dpi=100)
    FigureCanvasAgg(fig)  # the Agg backend, explicitly: no display, no pyplot state
    return fig


def _save(fig, path: Path) -> None:
    import matplotlib

    with matplotlib.rc_context({"svg.hashsalt": "cgconform", "pdf.compression": 6}):
        fig.savefig(path, format="png", metadata={"Software": None}, bbox_inches="tight")  # no version, no date


GLYPH = {"pass": "\u2713", "FAIL": "\u2717", "known": "K"}


def heatmap(ids, labels, cells, path: Path) -> None:
    """Spec ID x target: colour the worst ratio on a log scale (1 = the bound, white), a glyph per
    cell (pass, FAIL, known), hatched where the law runs have no ratio (yes/no laws, raises), blank
    where every law run was skipped."""
    import numpy as np
    from matplotlib import colormaps
    from matplotlib.colors import TwoSlopeNorm
    from matplotlib.patches import Rectangle

    data = np.full((len(ids), len(labels)), np.nan)
    for r, i in enumerate(ids):
        for c, n in enumerate(labels):
            status, worst = cells[(i, n)]
            if status != "skip" and worst is not None:
                data[r, c] = -3.0 if worst <= 0 else min(3.0, max(-3.0, math.log10(worst)))
    fig = _canvas(2.2 + 0.75 * len(labels), 1.3 + 0.24 * len(ids))
    ax = fig.add_subplot()
    cmap = colormaps["RdBu_r"].with_extremes(bad="white")
    im = ax.imshow(data, cmap=cmap, norm=TwoSlopeNorm(vmin=-3, vcenter=0, vmax=3), aspect="auto",
                   interpolation="nearest")
    for r, i in enumerate(ids):
        for c, n in enumerate(labels):
            status, worst = cells[(i, n)]
            if status == "skip":
                continue
            if worst is None:
                ax.add_patch(Rectangle((c - 0.5, r - 0.5), 1, 1, facecolor="#d9d9d9" if status != "FAIL" else "#7f7f7f",
                                       hatch="///", edgecolor="white", linewidth=0))
            if status == "FAIL":
                ax.add_patch(Rectangle((c - 0.45, r - 0.42), 0.9, 0.84, fill=False, edgecolor="#b2182b",
                                       linewidth=1.5))
            dark = worst is None and status == "FAIL" or (worst is not None and abs(data[r, c]) > 2)
            ax.text(c, r, GLYPH[status] + ("" if worst is None else " " + _g(worst)), ha="center", va="center",
                    fontsize=7, color="white" if dark else "black", fontweight="bold" if status == "FAIL" else None)
    ax.set_xticks(range(len(labels)), labels, rotation=35, ha="left", rotation_mode="anchor", fontsize=8)
    ax.set_yticks(range(len(ids)), ids, fontsize=8)
    ax.set_xticks(np.arange(-0.5, len(labels)), minor=True)
    ax.set_yticks(np.arange(-0.5, len(ids)), minor=True)
    ax.grid(which="minor", color="#bbbbbb", linewidth=0.5)
    ax.tick_params(which="minor", length=0)
    ax.xaxis.tick_top()
    bar = fig.colorbar(im, ax=ax, extend="both", shrink=max(0.2, min(1.0, 8 / max(len(ids), 1))), pad=0.02)
    bar.set_ticks(range(-3, 4), labels=[f"1e{k}" if k else "1 (bound)" for k in range(-3, 4)])
    bar.set_label("worst error / bound (log; both dtypes)", fontsize=8)
    bar.ax.tick_params(labelsize=7)
    _save(fig, path)


BIG = 1e250  # plotted above this: off scale (a log axis to 1e306 would flatten every other point)
LEAST = (1e-6, 1e-3)  # ratios below 1e-6 of the bound, errors below 1e-3 ulp: drawn on the axis' floor


def _floor(vals, default, least=0.0):
    """The decade below the smallest positive value (at least ``least``): where zeros (and values
    below ``least``) are drawn."""
    pos = [v for v in vals if v is not None and 0 < v < math.inf]
    return max(least, 10.0 ** (math.floor(math.log10(min(pos))) - 1) if pos else default)


def _log_ticks(axis, lo, hi, zero, zero_label="0"):
    """Decade ticks from lo to hi (at most about 8), the lowest at ``zero`` read ``zero_label``
    when it stands for the zeros (a log axis has no 0)."""
    from matplotlib.ticker import FixedLocator, FuncFormatter

    a, b = math.ceil(math.log10(lo) - 1e-9), math.floor(math.log10(hi) + 1e-9)
    step = max(1, math.ceil((b - a + 1) / 8))
    axis.set_major_locator(FixedLocator([10.0 ** d for d in range(a, b + 1) if (d - a) % step == 0]))
    axis.set_major_formatter(FuncFormatter(
        lambda v, _: zero_label if zero is not None and v <= zero * 1.001 else f"$10^{{{round(math.log10(v))}}}$"))


def profile_plot(fid, series, path: Path) -> bool:
    """The accuracy profile of one ID: the error (in units of the bound, and in ulps where the
    metric has them) against the distance to the ID's singular point, one series per target and
    dtype. Zeros sit on a floor marked 0; off-scale points (inf, a failure without a ratio) on top."""
    from matplotlib import colormaps

    has_ulps = any(p[2] is not None for s in series for p in s["points"])
    fig = _canvas(11 if has_ulps else 6.5, 4.2)
    axes = fig.subplots(1, 2 if has_ulps else 1, squeeze=False)[0]
    colours = colormaps["tab10"].colors
    xs = [_f(p[0]) for s in series for p in s["points"]]
    x0 = _floor(xs, 1e-3)
    x1 = max([x for x in xs if x is not None and x <= BIG] + [x0 * 10]) * 3
    for k, ax in enumerate(axes):
        col = 1 if k == 0 else 2
        ys = [_f(p[col]) for s in series for p in s["points"]] + ([1.0] if k == 0 else [])
        ys += [_f(p[3]) for s in series for p in s["points"]] if k == 1 else []
        y0 = _floor(ys, 1e-3, LEAST[k])
        top = max([y for y in ys if y is not None and y <= BIG] + [1.0]) * 30
        off = False
        for s in series:
            colour = colours[s["colour"] % len(colours)]
            hollow = s["dtype"] == "float32"
            pts = [(x0 if _f(p[0]) == 0 else _f(p[0]), _f(p[col]), _f(p[3])) for p in s["points"]
                   if k == 0 or p[2] is not None]
            on = [(x, max(y, y0)) for x, y, _ in pts if y is not None and y <= BIG]
            up = [x for x, y, _ in pts if y is None or y > BIG]
            off = off or bool(up)
            ax.scatter([x for x, _ in on], [y for _, y in on], s=22, marker="s" if hollow else "o",
                       facecolors="none" if hollow else colour, edgecolors=colour, linewidths=1, label=s["label"],
                       zorder=3)
            if up:
                ax.scatter(up, [top] * len(up), s=40, marker="^", color=colour, zorder=3)
            if k == 1:
                b = [(x, y) for x, _, y in pts if y is not None and 0 < y <= BIG]
                ax.scatter([x for x, _ in b], [y for _, y in b], s=60, marker="_", color=colour, alpha=0.6,
                           linewidths=1.2, zorder=2)
        if k == 0:
            ax.axhline(1.0, color="black", linestyle="--", linewidth=1, label="the bound (ratio 1)", zorder=2.5)
        else:
            ax.scatter([], [], s=60, marker="_", color="#555555", label="the bound in ulps at each case")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(x0 / 2, x1)
        ax.set_ylim(y0 / 2, top * 3)
        x_zero = any(x == 0 for x in xs)
        low = [_f(p[col]) for s in series for p in s["points"] if p[col] is not None and _f(p[col]) < y0]
        y_zero = bool(low)
        _log_ticks(ax.xaxis, x0, x1, x0 if x_zero else None)
        _log_ticks(ax.yaxis, y0, top * 3, y0 if y_zero else None,
                   "0" if not any(low) else f"$\\leq 10^{{{round(math.log10(y0))}}}$")
        if x_zero:
            ax.axvline(x0 * 3, color="#999999", linestyle=":", linewidth=0.8)
        if y_zero:
            ax.axhline(y0 * 3, color="#999999", linestyle=":", linewidth=0.8)
        if off:
            ax.set_title("\u25b2 at the top: off scale (above 1e250, inf, or a failure without a ratio)",
                         loc="right", fontsize=7)
        ax.set_xlabel(series[0]["distance"], fontsize=8)
        ax.set_ylabel("error / bound (<= 1 passes)" if k == 0 else "error in ulps of the exact value (worst component)",
                      fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="major", color="#e5e5e5", linewidth=0.6)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, frameon=False)
    fig.suptitle(f"{fid}: accuracy against the distance to its singular point", fontsize=10)
    _save(fig, path)
    return has_ulps


CSS = """body{font-family:sans-serif;margin:1.5em;max-width:1400px;color:#222}
table{border-collapse:collapse;margin:.5em 0 1em}td,th{border:1px solid #ccc;padding:2px 6px;font-size:13px;
vertical-align:top}th{background:#f2f2f2}td.pass{background:#e8f5e9}td.FAIL{background:#fdecea;font-weight:bold}
td.known{background:#fff8e1}td.skip{color:#999}pre{background:#f7f7f7;padding:4px;white-space:pre-wrap;
word-break:break-all;font-size:12px;margin:2px 0}img{max-width:100%;border:1px solid #ddd}.note{color:#555}"""


def _table(head, rows) -> list[str]:
    out = ["<table>", "<tr>" + "".join(f"<th>{e(h)}</th>" for h in head) + "</tr>"]
    out += rows + ["</table>"]
    return out


def _cells_html(ids, labels, cells) -> list[str]:
    rows = []
    for i in ids:
        tds = []
        for n in labels:
            status, worst = cells[(i, n)]
            text = "-" if status == "skip" else status + ("" if worst is None else " " + _g(worst))
            ratio = "" if worst is None else f' data-ratio="{e(repr(worst))}"'
            tds.append(f'<td class="{e(status)}" data-id="{e(i)}" data-target="{e(n)}" data-status="{e(status)}"'
                       f"{ratio}>{e(text)}</td>")
        rows.append(f"<tr><th>{e(i)}</th>" + "".join(tds) + "</tr>")
    return _table(["spec ID"] + labels, rows)


def _profiles(cols, out: Path) -> list[str]:
    """Per ID with sampled points: its plot and a table of the law runs drawn."""
    by_id: dict = {}
    for c, (label, t, _) in enumerate(cols):
        for r in t.get("results", []):
            p = r.get("accuracy_profile")
            if p and p["points"]:
                by_id.setdefault(r["ids"][0], []).append((c, label, r, p))
    if not by_id:
        return ["<p class='note'>No per-case data in these results: the accuracy profiles need results written "
                "by a cgconform that samples them (LawResult.accuracy_profile), for IDs with a singular point "
                "(properties/singular.py).</p>"]
    html_ = []
    for fid in sorted(by_id):
        runs = by_id[fid]
        series = [{"colour": c, "dtype": r["dtype"], "distance": p["distance"], "points": p["points"],
                   "label": f"{label} {r['dtype'].replace('float', 'f')}: {r['status']}"} for c, label, r, p in runs]
        name = f"profile-{_slug(fid)}.png"
        ulps = profile_plot(fid, series, out / name)
        dist = "; ".join(sorted({p["distance"] for *_, p in runs}))
        html_ += [f'<h3 id="profile-{e(_slug(fid))}">{e(fid)}</h3>',
                  f'<p class="note">x: {e(dist)}. Left: the error in units of the spec\'s bound (the verdict: '
                  "1 is the bound, dashed)" + ("; right: the same error in ulps of the exact value at the worst "
                                                "component, with the bound in ulps at each case (dashes)"
                                                if ulps else "; no ulps: this law's metric is not per component")
                  + ". Filled circles float64, hollow squares float32.</p>",
                  f'<img src="{e(name)}" alt="{e(fid)} accuracy profile">']
        rows = [f'<tr data-profile="{e(fid)}"><td>{e(label)}</td><td>{e(r["dtype"])}</td><td>{e(r["status"])}</td>'
                + ("<td>" if r.get("ratio") is None else f'<td data-ratio="{e(repr(_f(r["ratio"])))}">')
                + f'{e(_g(r.get("ratio")))}</td>'
                f'<td>{len(p["points"])} of {e(p["cases"])}</td></tr>' for _, label, r, p in runs]
        html_ += _table(["target", "dtype", "law run", "worst ratio (all cases)", "cases drawn"], rows)
    return html_


def _failures(cols) -> list[str]:
    out = []
    for label, t, _ in cols:
        bad = [r for r in t.get("results", []) if r["status"] in ("fail", "error")]
        known = [r for r in t.get("results", []) if r["status"] == "known"]
        out.append(f'<h3 id="failures-{e(_slug(label))}" data-target="{e(label)}" data-failing="{len(bad)}">'
                   f"{e(label)}: {len(bad)} failing law run{'s' if len(bad) != 1 else ''}</h3>")
        for r in bad:
            doc = r.get("documented") or ""
            link = (f' (the library documents it: <a href="{e(doc)}">{e(doc)}</a>)'
                    if doc.startswith(("https://", "http://")) else f" (documented: {e(doc)})" if doc else "")
            out += [f'<div class="failure" data-law="{e(r["law"])}" data-dtype="{e(r["dtype"])}">',
                    f"<p><b>{e(r['law'])}</b> [{e(r['dtype'])}] {e(r['status'])}"
                    + (f", {e(r['severity'])}" if r.get("severity") else "")
                    + f", worst ratio <span class='ratio'>{e(_g(r.get('ratio')))}</span>"
                    + (f", {e(r['failures'])} of {e(r['examples'])} cases" if r.get("failures") else "")
                    + f"{link}</p>", f"<p>{e(r.get('message', ''))}</p>"]
            if r.get("counterexample") is not None:
                out.append(f"<p>counterexample:</p><pre class='case'>{e(json.dumps(r['counterexample']))}</pre>")
            if r.get("replay"):
                out.append(f"<p>replay:</p><pre class='replay'>{e(r['replay'])}</pre>")
            worst = r.get("worst_case") or {}
            if worst.get("replay") and worst["replay"] != r.get("replay"):  # shrunk to a smaller case
                out.append(f"<p>the worst case as drawn ({e(worst.get('message', ''))}):</p>"
                           f"<pre class='replay-worst'>{e(worst['replay'])}</pre>")
            out.append("</div>")
        if known:
            out.append("<p>known deviations (listed in a known-deviations file, not failing): "
                       + ", ".join(f"{e(r['law'])} [{e(r['dtype'])}]" for r in known) + "</p>")
    return out


def write_report(docs, out) -> Path:
    """index.html and its PNGs in ``out`` for the results ``docs`` (load's (name, JSON) pairs)."""
    cols = columns(docs)
    if not any(t.get("results") for _, t, _ in cols):
        raise NothingToReport("nothing to report: no checked target with a law run in "
                              + (", ".join(src for src, _ in docs) or "no file"))
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    labels = [label for label, _, _ in cols]
    results = [(label, r) for label, t, _ in cols for r in t.get("results", [])]
    cells = grid(results)
    ids = sorted({r["ids"][0] for _, r in results if r["status"] != "skip"} or {r["ids"][0] for _, r in results})
    for i in ids:
        for n in labels:
            cells.setdefault((i, n), ["skip", None])
    heatmap(ids, labels, cells, out / "heatmap.png")
    counts = []
    for label, t, doc in cols:
        res = t.get("results", [])
        counts.append(f'<tr data-target="{e(label)}"><td>{e(label)}</td><td>{e(t.get("version", ""))}</td>'
                      f'<td>{e(doc.get("profile", ""))}</td><td>{len(res)}</td>'
                      + "".join(f'<td data-status="{s}">{sum(r["status"] == s for r in res)}</td>' for s in STATUSES)
                      + "</tr>")
    unchecked = [f"<li>{e(t['name'])}: {e(t['status'])}: {e(t.get('reason') or '')}</li>"
                 for _, doc in docs for t in doc["targets"] if t["status"] != "checked"]
    page = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">', "<title>cgconform report</title>",
            f"<style>{CSS}</style></head><body>", "<h1>cgconform report</h1>",
            "<p class='note'>From " + ", ".join(f"<code>{e(Path(src).name)}</code>" for src, _ in docs)
            + ". Errors are in units of the spec's bound: 1 is at the bound, a law run passes at or below it.</p>",
            "<h2>Targets</h2>"]
    page += _table(["target", "version", "profile", "law runs"] + list(STATUSES), counts)
    if unchecked:
        page += ["<p>not checked:</p><ul>"] + unchecked + ["</ul>"]
    page += ["<h2>Spec ID x target</h2>",
             "<p class='note'>Colour: the worst error of the ID's law runs on the target, both dtypes, in units "
             "of the bound on a log scale (blue below the bound, white at it, red above). \u2713 pass, \u2717 FAIL "
             "(a law failed or errored), K known deviation; hatched: no law run with a ratio (yes/no laws, "
             "raises); blank: every law run skipped.</p>",
             '<img src="heatmap.png" alt="spec ID x target heat map">']
    page += _cells_html(ids, labels, cells)
    page += ["<h2>Accuracy profiles</h2>"] + _profiles(cols, out)
    page += ["<h2>Failures per target</h2>"] + _failures(cols) + ["</body></html>"]
    path = out / "index.html"
    path.write_text("\n".join(page) + "\n", encoding="utf-8")
    return path


def write_run_report(report: dict, out) -> Path | None:
    """`cgconform run`'s index.html, next to its run.json: the path, or None (the reason on standard
    error) when there is nothing to draw or drawing failed; the run's verdict does not depend on it."""
    from .console import err

    try:
        path = write_report([(str(Path(out) / "run.json"), report)], out)
    except Exception as ex:  # noqa: BLE001 - a run of minutes keeps its run.json, run.md and exit code
        err(f"report: {Path(out) / 'index.html'} not written: {type(ex).__name__}: {ex}")
        return None
    err(f"report: {path}")
    return path
