"""The `cgconform vectors` commands: export, check, tightness, record and diff (`record` and `diff`
also at the top level, their old spellings)."""
from __future__ import annotations

import json
import time
from pathlib import Path

from .check import EXIT_OK, EXIT_USAGE, EXIT_VIOLATION
from .console import err, law_progress, names_known, progress, show, verdict, write_json

# --- vectors, record, diff -------------------------------------------------------------------------

def default_vectors_dir() -> Path:
    """The committed conformance vectors, package data of cgconform (cgconform.vectors: the checkout's
    vectors/ in an editable install, site-packages/cgconform/vectors in a wheel's)."""
    from importlib.resources import files

    return Path(str(files("cgconform.vectors")))


def _docs(args, every_id=True):
    """(folder, docs): the vectors asked for; VectorsError (exit 2, main) when there are none or a
    file is malformed."""
    from . import vectors as V

    folder = Path(args.vectors) if args.vectors else default_vectors_dir()
    return folder, V.load(folder, args.id, every_id)


def cmd_vectors_export(args) -> int:
    from . import vectors as V

    out = Path(args.out) if args.out else default_vectors_dir()
    t0 = time.time()
    from .lint import LintError

    failed = None
    with progress(None, "vectors export", "IDs", quiet=args.quiet) as bar:
        try:
            paths = V.export(out, args.id, lambda i, n, fid: bar.update(done=i, total=n, at=fid), memo_dir=args.memo)
        except LintError as e:  # raised once every file is written
            failed = e
        bar.update(done=bar.total, at=None)
    if failed:
        err(f"error: {failed}\n(the files are written, to be read; the export failed)")
        return EXIT_VIOLATION
    n = sum(json.loads(p.read_text())["numberOfTests"] for p in paths)
    print(f"wrote {len(paths)} vectors files ({n} tests) and schema.json to {out} in {time.time() - t0:.0f}s")
    if V.LINT_KNOWN:
        ids = sorted({p.split(" ", 1)[0] for p in V.LINT_KNOWN})
        tests = {p.split(":", 1)[0] for p in V.LINT_KNOWN}  # "ID tcId N (dtype)"
        print(f"tolerance lint: {len(tests)} tests of {len(ids)} IDs still accept a wrong answer ({len(V.LINT_KNOWN)} "
              "wrong answers accepted), known and "
              f"listed in crosscheck/lint.py KNOWN ({', '.join(ids)})")
    return EXIT_OK


def cmd_vectors_check(args) -> int:
    """Targets against the vectors, each in its own process (check.check_vectors), reported as
    `cgconform check` reports (table, JSON, JUnit, exit code)."""
    from . import known as K
    from . import vectors as V
    from .check import check_vectors, junit_xml

    folder, docs = _docs(args)
    known = K.load(args.known) if args.known else None
    if not names_known("vectors check", args.target):
        return EXIT_USAGE
    reports, stale = [], []
    for name in args.target:
        t0 = time.time()
        with progress(None, name, "groups", quiet=args.quiet) as bar:
            rep = check_vectors(name, docs, args.dtype or V.DTYPES, set(args.tc) if args.tc else None, args.timeout,
                                progress=law_progress(bar))
        reports.append(rep)
        if rep.status != "checked":
            continue
        st, note = K.apply(rep.results, known, (name, rep.name), vectors=True)
        stale += [dict(d, targetName=rep.name) for d in st]
        if note:
            err(f"{name}: {note}")
        if not args.quiet:
            n_bad = sum(r["status"] in ("fail", "error") for r in rep.results)
            n = sum(r["examples"] for r in rep.results)
            err(f"{rep.name} {rep.version}: {n} tests in {len(rep.results)} groups, {n_bad} groups failing, "
                 f"{time.time() - t0:.1f}s")
    show(reports, stale, args.known, "groups")
    data = {"profile": "vectors", "vectors": str(folder), "targets": [r.to_json() for r in reports],
            "staleDeviations": stale}
    write_json(args.json, data)
    if args.junit:
        Path(args.junit).write_text(junit_xml(reports))
    return verdict("vectors check", reports, "groups")


def _recorded(cmd, args, docs, judged=True):
    """(report, record) of the target on every test of ``docs``, in its own process (the path
    `vectors check` takes); (report, None) after saying why when it did not load, or (``judged``)
    judged nothing."""
    from . import vectors as V
    from .check import check_vectors, unchecked

    outcomes: dict = {}
    with progress(None, args.target, "groups", quiet=getattr(args, "quiet", False)) as bar:
        rep = check_vectors(args.target, docs, V.DTYPES, None, args.timeout, outcomes, law_progress(bar))
    problems = unchecked([rep], "groups") if judged or rep.status != "checked" else []
    for why in problems:
        err(f"cgconform {cmd}: {why}")
    return rep, None if problems else V.record_of(rep.name, rep.version, docs, outcomes)


def cmd_vectors_tightness(args) -> int:
    """tolerance / error per ID, from a record (``--record``) or a fresh one of ``--target``."""
    from . import lint as L
    from . import vectors as V

    if bool(args.record) == bool(args.target):
        err("cgconform vectors tightness: give --record FILE or --target NAME (one of them)")
        return EXIT_USAGE
    rec = V.load_record(args.record) if args.record else _record_now("vectors tightness", args)[1]
    if rec is None:
        return EXIT_USAGE
    rows = L.tightness(rec)
    if not rows:
        err("cgconform vectors tightness: the record holds no test judged against a tolerance")
        return EXIT_USAGE
    print(L.tightness_table(rows))
    write_json(args.json, {"target": rec["target"], "version": rec["version"], "ids": rows})
    return EXIT_OK


def _record_now(cmd, args):
    """(report, record) of ``args.target`` on the vectors now; (None, None) after saying why not."""
    _, docs = _docs(args)
    if not names_known(cmd, [args.target]):
        return None, None
    return _recorded(cmd, args, docs)


def cmd_record(args) -> int:
    rep, rec = _record_now("record", args)
    if rec is None:
        return EXIT_USAGE
    Path(args.out).write_text(json.dumps(rec, indent=0, allow_nan=False) + "\n")
    counts = {}
    for c in rec["cases"].values():
        counts[c["status"]] = counts.get(c["status"], 0) + 1
    print(f"recorded {rep.name} {rep.version} on {len(rec['cases'])} tests ("
          + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) + f") to {args.out}")
    return EXIT_OK


def cmd_diff(args) -> int:
    """The target now against its record: exit 1 on a regression; 2 when the record is malformed or
    holds nothing judged, or the target does not load."""
    from . import vectors as V

    before = V.load_record(args.record)
    if not any(c["status"] in ("pass", "fail") for c in before["cases"].values()):
        err(f"cgconform vectors diff: {args.record} holds no test that passed or failed: nothing to compare")
        return EXIT_USAGE
    # every ID asked for must have vectors; of the record's own, those still there are compared
    every_id = bool(args.id)
    args.id = args.id or sorted(before["vectors"])
    folder, docs = _docs(args, every_id)
    if not names_known("diff", [args.target]):
        return EXIT_USAGE
    rep, after = _recorded("diff", args, docs, judged=False)  # judging nothing now: what passed is no longer run
    if after is None:
        return EXIT_USAGE
    d = V.diff(before, after, args.factor)
    print(f"{before.get('target')} {d['versions']['before']} (recorded) -> {rep.name} {d['versions']['after']} (now)")
    labels = {"newlyFailing": "newly failing", "noLongerRun": "no longer run (unsupported now)",
              "errorGrew": f"error grown more than {args.factor:g}x (passing) or a worse class (failing)",
              "newlyPassing": "newly passing",
              "errorShrank": f"error shrunk more than {args.factor:g}x (passing) or a better class (failing)",
              "added": "tests added", "removed": "tests removed"}
    for k, label in labels.items():
        rows = d[k]
        print(f"  {label}: {len(rows)}")
        for row in rows[:args.show]:
            if "before" in row:
                print(f"    {row['case']} {row['law']} [{row['dtype']}]: " + " -> ".join(
                    f"{e['status']} {e['ratio']}" + (f" ({e['severity']})" if e.get("severity") else "")
                    for e in (row["before"], row["after"])))
            else:
                print(f"    {row['case']} {row['law']} [{row['dtype']}]")
    if d["specChanged"]:
        print("  vectors changed since the record (spec or oracle): " + ", ".join(d["specChanged"]))
    print(f"{d['regressions']} regressions")
    write_json(args.json, d)
    return EXIT_VIOLATION if d["regressions"] else EXIT_OK


