"""The `cgconform` command."""
from __future__ import annotations

import argparse
import json
import sys
import textwrap
import threading
import time
from pathlib import Path

from .check import EXIT_OK, EXIT_USAGE, EXIT_VIOLATION
from .cli_vectors import (cmd_diff, cmd_record, cmd_vectors_check, cmd_vectors_export,  # noqa: F401
                          cmd_vectors_tightness, default_vectors_dir)
from .console import (GATE_EXITS, err, json_alone_on_stdout, law_progress, names_known, print_summary, print_table,
                      progress, show, target_by_name, verdict, write_json)


# --- spec -------------------------------------------------------------------------------------

def cmd_spec_list(args) -> int:
    from cgconform.spec import CHAPTERS, all_formulas

    chapter = None
    for f in all_formulas():
        if f.chapter != chapter:
            chapter = f.chapter
            print(f"\nChapter {chapter}: {CHAPTERS.get(chapter, '')}")
        print(f"  {f.id:28} {f.title}")
    return EXIT_OK


def _wrap(text: str, indent: str = "    ") -> str:
    return textwrap.fill(text, width=100, initial_indent=indent, subsequent_indent=indent)


def _law_files(laws) -> list[str]:
    """Where the laws' checks are written, as paths in the repository (properties/rotvec.py, ...)."""
    import inspect

    files = []
    for law_ in laws:
        module = inspect.getmodule(law_.check)
        name = module.__name__.removeprefix("cgconform.").replace(".", "/") + ".py" if module else "?"
        if name not in files:
            files.append(name)
    return files


def cmd_spec_show(args) -> int:
    from cgconform.impl import IMPLS
    from cgconform.properties import all_laws
    from cgconform.spec import get

    try:
        f = get(args.id)
    except KeyError as e:
        err(str(e.args[0]))
        return EXIT_USAGE
    out = [f"{f.id}: {f.title}", f"  chapter {f.chapter}, seed section: {f.section}", "",
           "  statement:", f"    {f.statement}", "", "  inputs:"]
    for a in f.inputs:
        shape = "(..., " + ", ".join(map(str, a.shape)) + ")" if a.shape else "(...)"
        out.append(f"    {a.name:10} {a.kind:12} {shape:14} {a.domain}")
    out += [f"  output: {f.output.name} ({f.output.kind})", "", "  conventions:"]
    out += [f"    - {c}" for c in f.conventions]
    out.append("")
    if f.tolerance:
        t = f.tolerance
        out += ["  accuracy: |computed - exact| <= c (u scale + eta) per component",
                f"    c = {t.c}", _wrap(f"condition: {t.condition}"), _wrap(f"why c: {t.why}")]
    else:
        out.append("  accuracy: exact (the oracle's answer; None where either answer is right)")
    out.append(f"  NaN input: {'NaN output' if f.nan_policy == 'propagate' else 'DomainError'}")
    if f.bad_input:
        out.append("  bad input (DomainError):")
        out += [f"    {arg}: {rule}" for arg, rule in f.bad_input]
    if f.examples:
        out.append("  worked examples:")
        out += [_wrap(f"{e.inputs} -> {e.expected}   [{e.source}]") for e in f.examples]
    if f.errata:
        out.append("  errata (where the seed is wrong or uses another convention):")
        for e in f.errata:
            out += [f"    [{e.key}]", _wrap(f"seed says: {e.seed_says}", "      "),
                    _wrap(f"right: {e.correct}", "      "), _wrap(f"why: {e.why}", "      ")]
            if e.literal:
                out.append(f"      the seed's version, planted: cgconform.properties.planted ({e.literal})")
    if f.notes:
        out += ["  notes:", _wrap(f.notes)]
    impl = IMPLS.get(f.id)
    where = getattr(impl, "__module__", None) or (impl[0].__module__ if isinstance(impl, tuple) else "?")
    out += ["", f"  impl: {where}.{getattr(impl, '__name__', 'Point/Vector')}" if impl else "  impl: none",
            "  laws:"]
    laws = [l for l in all_laws() if f.id in l.ids]
    out += [f"    {l.name:50} {l.doc}" for l in laws]
    out.append(f"  the laws' code: {', '.join(_law_files(laws))}")
    print("\n".join(out))
    return EXIT_OK


def cmd_spec_coverage(args) -> int:
    from .coverage import coverage, uncaught_laws

    ids = set(args.id) if args.id else None

    not_run: dict = {}
    with progress(None, "spec coverage", "planted bugs", quiet=args.quiet or args.declared) as bar:
        rows = coverage(ids, run_planted=not args.declared, not_run=not_run,
                        progress=lambda i, n, name: bar.update(done=i, total=n, at=name))
        bar.update(done=bar.total, at=None)
    lone = uncaught_laws(rows) if not args.declared else []
    write_json(args.json, rows)
    cells = [[r["id"], "yes" if r["impl"] else "NO", str(len(r["properties"])), str(len(r["planted"])),
              ", ".join(r["errata"])] for r in rows]
    print_table(["id", "impl", "laws", "planted caught", "errata"], cells, "\n".join(
        [f"{'id':28} {'impl':5} {'laws':>4} {'planted caught':>14}  errata"]
        + [f"{c[0]:28} {c[1]:5} {c[2]:>4} {c[3]:>14}  {c[4]}" for c in cells]),
        right=(2, 3), style=lambda c: "bold red" if c == "NO" else None)
    missing = [r["id"] for r in rows if not (r["impl"] and r["properties"] and r["planted"])]
    if missing:
        print("\nincomplete (no impl, no law or no caught planted bug): " + ", ".join(missing))
    if lone:
        print("\nlaws no planted bug was shown to catch: " + ", ".join(lone))
    if not_run:
        print(f"\nplanted bugs not run, so their laws are not shown to fail ({len(not_run)}): "
              + "; ".join(sorted({why.split(" (")[0] for why in not_run.values()})) + ": "
              + ", ".join(sorted(not_run)))
    # every law must be shown to fail: over the whole suite, a law no planted bug caught is a gap
    # (with --id, a law of several IDs may be caught by another ID's bug, which is not run)
    bad = any(not (r["impl"] and r["properties"] and r["planted"]) for r in rows) or bool(not_run) or (
        bool(lone) and ids is None)
    return EXIT_VIOLATION if bad else EXIT_OK


# --- run, replay, targets ------------------------------------------------------------------

def _describe_all(names):
    """Each named target described by its own worker process (a library that crashes while it
    loads, or sets global state, cannot touch the others), or skipped with the reason."""
    from concurrent.futures import ThreadPoolExecutor

    from .check import describe_target

    with ThreadPoolExecutor(max_workers=2) as pool:
        return list(pool.map(describe_target, names))


def cmd_targets(args) -> int:
    from .targets import target_names

    rows = _describe_all(target_names())
    # each API variant (name[variant], Target.variants) is a target of its own: described by its
    # own process too, listed after its base
    variants = [f"{r['name']}[{v}]" for r in rows if r["status"] == "available" for v in r.get("variants", {})]
    described = dict(zip(variants, _describe_all(variants)))
    rows = [x for r in rows for x in [r] + [described[f"{r['name']}[{v}]"] for v in
                                            (r.get("variants", {}) if r["status"] == "available" else {})]]
    write_json(args.json, rows)
    for r in rows:
        if r["status"] != "available":
            print(f"{r['name']:17} {r['status']}: {r['reason']}")
            continue
        extra = [", ".join(r["dtypes"])] + (["autodiff"] if r["autodiff"] else []) + (
            ["flushes subnormals to zero"] if r["flushes_subnormals"] else [])
        print(f"{r['name']:17} {r['version']:12} {len(r['ids']):3} spec IDs ({'; '.join(extra)})")
        if r.get("variant_of"):
            print(f"{'':17} API variant of {r['variant_of']}, judged as a target of its own: {', '.join(r['ids'])}")
            continue
        print(f"{'':17} {r['conventions']}")
        if r.get("variants"):
            print(f"{'':17} API variants: " + ", ".join(f"{r['name']}[{v}] ({len(ids)} spec IDs)"
                                                      for v, ids in r["variants"].items()))
    return EXIT_OK


def cmd_run(args) -> int:
    """impl on every backend and every installed adapter, each in its own process (two at a time:
    the machine's cores), a table of target x spec ID, and report/run.md and run.json."""
    from concurrent.futures import ThreadPoolExecutor

    from cgconform.properties import DTYPES, LawResult, all_laws

    from .check import check_with_variants
    from .report import summary_markdown
    from .targets import target_names

    names = args.target or target_names()
    if args.backend:  # impl on these backends (and the --target ones)
        names = (args.target or []) + [f"impl-{b}" for b in args.backend]
    laws = [l for l in all_laws() if not args.id or any(i in args.id for i in l.ids)]
    t0 = time.time()
    lock = threading.Lock()

    def one(name):
        t1 = time.time()
        # the target, then each of its API variants as a target of its own, "name[variant]"; a bar
        # of its own under the run's while it runs
        with overall.task(name, unit="law runs") as bar:
            reps = check_with_variants(name, laws, DTYPES, args.profile, args.seed, None, law_progress(bar),
                                       variants=not args.no_variants)
        with lock:
            if not args.quiet:
                for _, rep in reps:
                    if rep.status != "checked":
                        err(f"{rep.name:17} {rep.status}: {rep.reason}")
                    else:
                        bad = sum(r["status"] in ("fail", "error") for r in rep.results)
                        err(f"{rep.name:17} {rep.version:12} {len(rep.results):4} law runs, {bad:3} failing, "
                             f"{time.time() - t1:6.1f}s")
            overall.advance(1)
        return reps

    # the longest first (jax's eager dispatch makes its targets the slowest), so that the two
    # workers finish together; the report keeps the order of the names
    slow = ["impl-jax", "jax-scipy", "impl-torch", "impl-numpy"]
    order = sorted(names, key=lambda n: slow.index(n) if n in slow else len(slow))
    with progress(len(order), "run", "targets", quiet=args.quiet) as overall, \
            ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        done = dict(zip(order, pool.map(one, order)))
    reports = [rep for n in names for _, rep in done[n]]
    checked = [r for r in reports if r.status == "checked"]
    results = [LawResult.from_json(r) for rep in checked for r in rep.results]

    class _T:  # what the tables need of a target
        def __init__(self, rep):
            self.name, self.version, self.flushes_subnormals = rep.name, rep.version, False

    cols = [_T(r) for r in checked]
    print_summary(results, cols, merge=True, list_failures=False)
    report = {"profile": args.profile, "seed": args.seed, "seconds": round(time.time() - t0, 1),
              "targets": [r.to_json() for r in reports]}
    out = Path(args.report)
    out.mkdir(parents=True, exist_ok=True)
    (out / "run.json").write_text(json.dumps(report, indent=1))
    (out / "run.md").write_text(summary_markdown(results, cols, report, merge=True))
    err(f"report: {out / 'run.md'}, {out / 'run.json'} ({report['seconds']} s)")
    from .html_report import write_run_report

    write_run_report(report, out)  # index.html and its plots (crosscheck/html_report.py)
    impl_bad = any(r.status in ("fail", "error") for r in results if r.target.startswith("impl-"))
    suite_bad = any(r.status == "error" and r.message.startswith("the law raised") for r in results)
    # the run is a survey: other libraries' findings are its output, not its failure; impl failing
    # any law, a law's own code failing on any target, or a target that cannot run at all, is
    return EXIT_VIOLATION if impl_bad or suite_bad or any(r.status == "error" for r in reports) else EXIT_OK


def cmd_report(args) -> int:
    """index.html and PNG plots of results JSON files (crosscheck/html_report.py)."""
    from .html_report import NothingToReport, load, write_report

    if not args.results:
        err("cgconform report: no results file given (the JSON of `cgconform check --json` or `cgconform run`)")
        return EXIT_USAGE
    docs = load(args.results)  # a file that is not results JSON: InputFileError, exit 2 (main)
    try:
        path = write_report(docs, args.out)
    except NothingToReport as e:
        err(f"cgconform report: {e}")
        return EXIT_USAGE
    err(f"report: {path}")
    return EXIT_OK


def cmd_check(args) -> int:
    """Every applicable law on each target, each target in its own process (check.py)."""
    from cgconform.properties import DTYPES, all_laws

    from .check import check_with_variants, default_workers, junit_xml

    if not names_known("check", args.target):
        return EXIT_USAGE
    from . import known as K

    known = K.load(args.known) if args.known else None  # a malformed file: InputFileError, exit 2 (main)
    if args.workers is None:
        args.workers = default_workers()
    elif args.workers < 1:
        err("cgconform check: --workers must be at least 1")
        return EXIT_USAGE
    laws = [l for l in all_laws() if not args.id or any(i in args.id for i in l.ids)]
    if args.law:
        unknown = sorted(set(args.law) - {l.name for l in all_laws()})
        if unknown:
            err(f"cgconform check: --law {unknown[0]}: no law has that name "
                "(`cgconform spec show ID` lists an ID's laws)")
            return EXIT_USAGE
        laws = [l for l in laws if l.name in args.law]  # with --id, the laws of those IDs among them
    reports, stale = [], []
    for name in args.target:
        # the target, then (--variants) each of its API variants as a target of its own, "name[variant]";
        # the bar's last line says how long it took
        with progress(None, name, "law runs", quiet=args.quiet) as bar:
            reps = check_with_variants(name, laws, args.dtype or DTYPES, args.profile, args.seed, args.timeout,
                                       law_progress(bar), variants=args.variants, workers=args.workers)
        for given, rep in reps:
            reports.append(rep)
            st, note = K.apply(rep.results, known, (given, rep.name), vectors=False)
            stale += [dict(d, targetName=rep.name) for d in st]
            if note:
                err(f"{given}: {note}")
            if rep.status == "checked" and not args.quiet:
                n_bad = sum(r["status"] in ("fail", "error") for r in rep.results)
                err(f"{rep.name} {rep.version}: {len(rep.results)} law runs, {n_bad} failing")
    show(reports, stale, args.known, "law runs")
    data = {"profile": args.profile, "seed": args.seed, "targets": [r.to_json() for r in reports]}
    if args.known:
        data["staleDeviations"] = stale
    write_json(args.json, data)
    if args.junit:
        Path(args.junit).write_text(junit_xml(reports))
    return verdict("check", reports, "law runs")


def cmd_replay(args) -> int:
    from cgconform.properties import OutOfDomain, Violation, get_law
    from cgconform.properties.runner import case_from_json, run_once

    try:
        law = get_law(args.law)
        target = target_by_name(args.target)
        case = case_from_json(json.loads(args.case))
    except (KeyError, ValueError) as e:
        err(f"cgconform replay: {e}")
        return EXIT_USAGE
    try:
        r = run_once(law, target, case)  # as the runner judges each case (the flush check first)
    except OutOfDomain as e:
        print(f"out of the law's domain: {e}")
        return EXIT_OK
    except Violation as v:
        print(f"FAIL {law.name} on {target.name}: {v}")
        return EXIT_VIOLATION
    except Exception as e:  # the target crashed on this input: that is the finding
        print(f"FAIL {law.name} on {target.name}: {type(e).__name__}: {e}")
        return EXIT_VIOLATION
    print(f"pass {law.name} on {target.name}" + (f": {r:.3g} x bound" if r is not None else ""))
    return EXIT_OK


def cmd_laws(args) -> int:
    from cgconform.properties import all_laws

    for l in all_laws():
        print(f"{l.name:50} {l.doc}")
    return EXIT_OK


def _bench_suite(args) -> int:
    """The suite's own speed per target: cases judged per second and where the time goes."""
    from . import bench_suite
    from .targets import make_target

    targets = []
    for name in args.target or ["impl-numpy"]:
        try:
            targets.append(make_target(name))
        except Exception as e:  # a target that does not load measured nothing
            err(f"cgconform bench --suite: {name} did not load: {e}")
            return EXIT_USAGE
    rows = bench_suite.suite(targets, args.profile, args.id, progress=lambda r: err(
        f"  {r['target']}: {r['cases']} cases in {r['seconds']:.1f} s"))
    if not any(r["cases"] for r in rows):
        err("cgconform bench --suite: no case judged")
        return EXIT_USAGE
    print(bench_suite.markdown(rows))
    write_json(args.json, rows)
    return EXIT_OK


def cmd_bench(args) -> int:
    """Ratios of impl's batched conversions to scipy's Rotation on the same inputs."""
    if args.suite:
        return _bench_suite(args)
    try:
        from . import bench
        import scipy  # noqa: F401
    except ImportError as e:
        err(f"cgconform bench: scipy is needed as the reference: {e}")
        return EXIT_USAGE
    if args.regimes:  # accuracy, not speed: impl against scipy where scipy was found ahead
        rows = bench.regimes(n=args.regimes, backends=("numpy",) if args.no_jax else ("numpy", "jax", "torch"),
                             progress=lambda r: err(f"  {r['id']}: done"))
        print(bench.regimes_markdown(rows))
        write_json(args.json, rows)
        return EXIT_OK
    backends = ("numpy",) if args.no_jax else ("numpy", "jax")
    rows = bench.run(n=args.n, repeats=args.repeats, backends=backends,
                     progress=lambda r: err(f"  {r['label']}: " + ", ".join(
                         f"{k} {v:.2f}x" for k, v in r["ratios"].items()) + " of scipy"))
    print(bench.markdown(rows))
    write_json(args.json, rows)
    return EXIT_OK


def _parent(*names, **kw) -> argparse.ArgumentParser:
    """A parent parser of one option, shared by the commands that take it (one spelling, one help)."""
    parent = argparse.ArgumentParser(add_help=False)
    parent.add_argument(*names, **kw)
    return parent


TARGET_HELP = ("impl-numpy | impl-jax | impl-torch | a built-in adapter | a registered one (`cgconform targets`) | "
               "module.path:Adapter; name[variant] for one API variant of a target (repeatable)")


def parser() -> argparse.ArgumentParser:
    targets = _parent("--target", action="append", required=True, help=TARGET_HELP)
    one_target = _parent("--target", required=True, help="as for `check`, one target")
    ids = _parent("--id", action="append", help="only this spec ID (repeatable)")
    as_json = _parent("--json", metavar="FILE",
                      help="write the results as JSON to FILE ('-': to standard output, the text to standard error)")
    junit = _parent("--junit", metavar="FILE", help="write JUnit XML to FILE")
    quiet = _parent("--quiet", action="store_true", help="no progress lines")
    known = _parent("--known", metavar="FILE",
                    help="a known-deviations file: the failures it lists do not fail the run")
    vectors = _parent("--vectors", metavar="DIR",
                      help="folder of vectors (default: the package's, the checkout's vectors/ in a checkout)")
    group_timeout = _parent("--timeout", type=float, default=None,
                            help="seconds per test group before the target counts as hung (default 300)")
    dtypes = _parent("--dtype", action="append", choices=["float32", "float64"], help="only this dtype (repeatable)")
    profile = argparse.ArgumentParser(add_help=False)
    profile.add_argument("--profile", choices=["quick", "default", "thorough"], default="default")
    profile.add_argument("--seed", type=int, default=None, help="random instead of derandomised, with this seed")

    p = argparse.ArgumentParser(prog="cgconform", description="Verification and fuzz suite for 3D graphics math.")
    sub = p.add_subparsers(dest="command", required=True)

    sp = sub.add_parser("spec", help="the spec: formulas, conventions, errata, coverage")
    ssub = sp.add_subparsers(dest="spec_command", required=True)
    ssub.add_parser("list", help="every spec ID by chapter").set_defaults(fn=cmd_spec_list)
    show = ssub.add_parser("show", help="one formula: statement, domain, bound, errata, laws")
    show.add_argument("id")
    show.set_defaults(fn=cmd_spec_show)
    cov = ssub.add_parser("coverage", parents=[ids, as_json, quiet],
                          help="impl, laws and caught planted bugs per ID (runs the planted bugs)")
    cov.add_argument("--declared", action="store_true", help="list declared planted bugs without running them")
    cov.set_defaults(fn=cmd_spec_coverage)

    run = sub.add_parser("run", parents=[profile, ids, quiet],
                         help="every law on impl on every backend and on every installed library; summary and report/")
    run.add_argument("--target", action="append", help="only this target (repeatable; default: every one known)")
    run.add_argument("--jobs", type=int, default=2, help="targets checked at once (default 2)")
    run.add_argument("--backend", action="append", choices=["numpy", "jax", "torch"])
    run.add_argument("--report", default="report", help="folder for run.md, run.json and the HTML report (index.html)")
    run.add_argument("--no-variants", action="store_true",
                     help="only the targets themselves, not their API variants (name[variant])")
    run.set_defaults(fn=cmd_run)

    rp = sub.add_parser("replay", parents=[one_target],
                        help="re-run one law on one case (the command a failure prints)")
    rp.add_argument("law")
    rp.add_argument("--case", required=True, help="the case as JSON")
    rp.set_defaults(fn=cmd_replay)

    ck = sub.add_parser("check", parents=[targets, profile, ids, dtypes, as_json, junit, known, quiet],
                        help="check targets (impl, another library's adapter, or yours) against every law",
                        epilog=GATE_EXITS, formatter_class=argparse.RawDescriptionHelpFormatter)
    ck.add_argument("--timeout", type=float, default=None,
                    help="seconds per law and dtype before the target counts as hung")
    ck.add_argument("--workers", type=int, default=None, metavar="N",
                    help="worker processes per target, each taking the next law run (default: one per core, "
                         "at most 8; one per 16 law runs at most); the results do not depend on it")
    ck.add_argument("--law", action="append", metavar="NAME",
                    help="only this law, ID:name as `spec show` and the results name it (repeatable)")
    ck.add_argument("--variants", action="store_true",
                    help="also each API variant of each target named, judged as a target of its own, name[variant] "
                         "(the targets named alone by default; name[variant] names one)")
    ck.set_defaults(fn=cmd_check)

    vp = sub.add_parser("vectors", help="the conformance vectors: export them, check a target against them, "
                                        "record a target's answers and diff two records")
    vsub = vp.add_subparsers(dest="vcmd", required=True)
    ve = vsub.add_parser("export", parents=[ids, quiet], help="write vectors/<ID>.json for every spec ID "
                                                             "(and schema.json)")
    ve.add_argument("--out", help="folder (default: the package's vectors, the checkout's vectors/ in a checkout)")
    ve.add_argument("--memo", help="a folder where the exact part of every test (expected values, tolerances, "
                                   "flags: mpmath's, the same on every machine) is kept for the next export, "
                                   "which then redoes only the floating-point work")
    ve.set_defaults(fn=cmd_vectors_export)
    vc = vsub.add_parser("check", parents=[targets, vectors, ids, dtypes, group_timeout, known, as_json, junit, quiet],
                         help="check targets against the vectors (exit codes and JSON as `check`)",
                         epilog=GATE_EXITS, formatter_class=argparse.RawDescriptionHelpFormatter)
    vc.add_argument("--tc", action="append", type=int, help="only this tcId (repeatable; with --id)")
    vc.set_defaults(fn=cmd_vectors_check)
    vt = vsub.add_parser("tightness", parents=[vectors, ids, group_timeout, as_json, quiet],
                         help="per ID, the median and largest tolerance / error of a target (how much room each "
                              "tolerance leaves it)")
    vt.add_argument("--record", help="a record written by `cgconform vectors record`")
    vt.add_argument("--target", help="record this target now (as `cgconform vectors record`)")
    vt.set_defaults(fn=cmd_vectors_tightness)
    record_exits = ("exit codes: 0 recorded; 2 the target did not load or judged no test, no vectors were found, or "
                    "an input file is malformed (nothing is written)")
    diff_exits = ("exit codes: 0 no regression; 1 a regression; 2 the target did not load, the record is malformed "
                  "or holds no judged test, or no vectors were found")
    # `vectors record` and `vectors diff`; `record` and `diff` at the top level are the old spellings, kept
    for where, prefix in ((vsub, ""), (sub, "the same as `vectors record`: ")):
        rc = where.add_parser("record", parents=[one_target, vectors, ids, group_timeout],
                              help=prefix + "a target's answers and errors on the vectors, for `diff` later",
                              epilog=record_exits)
        rc.add_argument("--out", required=True, help="the record's file")
        rc.set_defaults(fn=cmd_record)
    for where, prefix in ((vsub, ""), (sub, "the same as `vectors diff`: ")):
        df = where.add_parser("diff", parents=[one_target, vectors, group_timeout, as_json],
                              help=prefix + "what changed since a record: exit 1 on a regression", epilog=diff_exits)
        df.add_argument("record")
        df.add_argument("--id", action="append", help="only this spec ID (default: the record's)")
        df.add_argument("--factor", type=float, default=10.0,
                        help="an error (in units of the tolerance, at least 0.01) grown by more than this is a "
                             "regression")
        df.add_argument("--show", type=int, default=10, help="rows listed per kind of change")
        df.set_defaults(fn=cmd_diff)

    tg = sub.add_parser("targets", parents=[as_json], help="what can be checked: backends, versions")
    tg.set_defaults(fn=cmd_targets)

    sub.add_parser("laws", help="every law").set_defaults(fn=cmd_laws)

    hr = sub.add_parser("report", help="a static HTML report (index.html and PNG plots) of results JSON files",
                        epilog="exit codes: 0 written; 2 no file, a file that is not results JSON, or nothing to "
                               "report (no checked target with a law run)")
    hr.add_argument("results", nargs="*", metavar="RESULTS.json",
                    help="written by `cgconform check --json` or `cgconform run` (report/run.json)")
    hr.add_argument("--out", default="report", metavar="DIR",
                    help="folder for index.html and its plots (default report)")
    hr.set_defaults(fn=cmd_report)

    bn = sub.add_parser("bench", parents=[as_json],
                        help="speed of impl's batched conversions as ratios to scipy's Rotation")
    bn.add_argument("--n", type=int, default=10**6, help="inputs per batch")
    bn.add_argument("--repeats", type=int, default=5, help="best of this many, interleaved")
    bn.add_argument("--no-jax", action="store_true", help="numpy only")
    bn.add_argument("--regimes", type=int, nargs="?", const=2000, default=0, metavar="N",
                    help="instead: accuracy against the exact oracle, impl vs scipy, N seeded inputs per regime "
                         "(2000 by default; --no-jax: impl on numpy only)")
    bn.add_argument("--suite", action="store_true",
                    help="instead: the suite's own speed on each --target (default impl-numpy): cases judged per "
                         "second, and the shares of the time in the oracle, in Hypothesis, in the target and in the "
                         "judge (every law run twice in this process: plain, then profiled)")
    bn.add_argument("--target", action="append", help="with --suite: a target to measure (repeatable)")
    bn.add_argument("--profile", choices=("quick", "default", "thorough"), default="quick",
                    help="with --suite: the examples per law (as in check)")
    bn.add_argument("--id", action="append", help="with --suite: only this spec ID (repeatable)")
    bn.set_defaults(fn=cmd_bench)
    return p


def main(argv=None) -> int:
    from .inputs import InputFileError

    args = parser().parse_args(argv)
    try:
        with json_alone_on_stdout(getattr(args, "json", None)):  # `--json -`: standard output is the JSON's
            return args.fn(args)
    except InputFileError as e:  # a malformed or missing input file: its message names it, where, and why
        cmd = " ".join(x for x in (args.command, getattr(args, "vcmd", None), getattr(args, "spec_command", None)) if x)
        err(f"cgconform {cmd}: {e}")
        return EXIT_USAGE
    except KeyboardInterrupt:
        return EXIT_USAGE
    except BrokenPipeError:
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
