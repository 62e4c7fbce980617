"""Which spec IDs have an impl, which laws check them, and which planted bugs those laws catch.

The planted bugs are the suite's self-check and ship with it (cgconform.properties.planted); each
one is run live against the laws it names."""
from __future__ import annotations

from cgconform.impl import IMPLS
from cgconform.properties import all_laws, get_law, planted, run_law
from cgconform.spec import all_formulas


def planted_checks(ids=None, profile="default", progress=None, not_run=None):
    """Run every planted bug (of ``ids``, or all) against the laws it names; yields
    (planted, law name, dtype, caught: bool, LawResult). A bug whose backend is not installed (the
    gradient bugs need torch) is not run: it is added to ``not_run`` (a dict name -> why), if given."""
    bugs = [p for p in planted.all_planted() if ids is None or p.id in ids]
    for i, p in enumerate(bugs):
        if progress:
            progress(i, len(bugs), p.name)
        try:
            target = planted.planted_target(p)
        except ImportError as e:
            if not_run is not None:
                not_run[p.name] = f"{p.backend} is not installed ({e})"
            continue
        for name in p.catches:
            for dtype in p.dtypes:
                # a fresh target per run, as ever (a bug may keep state); the first is the one built above
                r = run_law(get_law(name), target or planted.planted_target(p), dtype, profile, shrink=False)
                target = None
                yield p, name, dtype, r.status == "fail", r


def coverage(ids=None, run_planted=True, profile="default", progress=None, not_run=None) -> list[dict]:
    laws = all_laws()
    formulas = [f for f in all_formulas() if ids is None or f.id in ids]
    caught: dict[str, dict[str, set]] = {f.id: {} for f in formulas}  # id -> planted -> laws
    declared: dict[str, set] = {f.id: set() for f in formulas}
    if run_planted:
        for p, law_name, dtype, ok, _ in planted_checks({f.id for f in formulas}, profile, progress, not_run):
            if ok:
                caught[p.id].setdefault(p.name, set()).add(law_name)
    else:
        for p in planted.all_planted():
            if p.id in declared:
                declared[p.id].add(p.name)
    rows = []
    for f in formulas:
        props = sorted(l.name for l in laws if f.id in l.ids)
        row = {
            "id": f.id,
            "chapter": f.chapter,
            "title": f.title,
            "impl": f.id in IMPLS,
            "properties": props,
            "planted": sorted(caught[f.id]) if run_planted else sorted(declared[f.id]),
            "planted_caught_by": {k: sorted(v) for k, v in sorted(caught[f.id].items())},
            "errata": [e.key for e in f.errata],
            "planted_checked": run_planted,
        }
        rows.append(row)
    return rows


def uncaught_laws(rows) -> list[str]:
    """Laws that no planted bug was shown to catch (each law must be able to fail)."""
    caught = {law for r in rows for laws in r["planted_caught_by"].values() for law in laws}
    names = {p for r in rows for p in r["properties"]}
    return sorted(names - caught)
