"""The pytest plugin (entry point ``pytest11``): a library runs the suite inside its own pytest run.

    pytest --cgconform-target mylib.adapter:Adapter [--cgconform-profile quick]
           [--cgconform-id quat.to_matrix ...] [--cgconform-known known.json]

collects every law that applies to the target, per dtype, as a test item named as `check` names
its results (``quat.to_matrix:accuracy[float64]``), and runs each through the suite's runner (the
same derandomised cases as `cgconform check`). A failure shows the worst case, its severity, the
shrunk counterexample and the replay command; a law the target lacks an operation for, or that
does not apply to it, is a skip with the reason. A failure that the known-deviations file covers
(the format of `check --known`) is ``xfail(strict=True)``: it fails once the library is fixed, so
the file shrinks as the library improves.

Without ``--cgconform-target`` the plugin adds nothing (and imports nothing of the suite). The
target runs in pytest's own process: unlike `check`, a target that crashes the interpreter takes
the pytest run with it (`cgconform check` records such a crash as a finding with its input)."""
from __future__ import annotations

import pytest

_TARGET_KEY = pytest.StashKey[object]()


def pytest_addoption(parser):
    group = parser.getgroup("cgconform", "the cgconform suite's laws on a target")
    group.addoption("--cgconform-target", metavar="TARGET",
                    help="run the suite's laws on this target: a built-in name (`cgconform targets`), a "
                         "registered one, or module.path:Adapter")
    group.addoption("--cgconform-profile", default="quick", choices=("quick", "default", "thorough"),
                    help="examples per law (as `cgconform check --profile`; default quick)")
    group.addoption("--cgconform-id", action="append", metavar="ID", help="only this spec ID (repeatable)")
    group.addoption("--cgconform-known", metavar="FILE",
                    help="a known-deviations file (as `cgconform check --known`): the failures it covers "
                         "are xfail(strict=True)")


class CgconformFailure(Exception):
    """A law that failed on the target: its LawResult."""

    def __init__(self, result):
        super().__init__(result.message)
        self.result = result


class CgconformError(Exception):
    """A law the suite could not judge (its own code or strategy failed): not a CgconformFailure,
    so never the known deviation an xfail accepts (``raises`` covers failures only)."""

    def __init__(self, result):
        super().__init__(result.message)
        self.result = result


class LawItem(pytest.Item):
    """One law on the target in one dtype."""

    def __init__(self, *, law, dtype, **kw):
        super().__init__(**kw)
        self.law, self.dtype = law, dtype

    def runtest(self):
        from cgconform.properties import run_law

        target = self.config.stash[_TARGET_KEY]
        result = run_law(self.law, target, self.dtype, self.config.getoption("cgconform_profile"))
        if result.status == "skip":
            pytest.skip(result.message)
        if result.status == "error":
            raise CgconformError(result)
        if result.status == "fail":
            raise CgconformFailure(result)

    def repr_failure(self, excinfo, style=None):
        if not isinstance(excinfo.value, (CgconformFailure, CgconformError)):
            return super().repr_failure(excinfo)
        r = excinfo.value.result
        if isinstance(excinfo.value, CgconformError):
            lines = [f"{r.law} [{r.dtype}] could not be judged (an error of the suite or of its strategy): "
                     f"{r.message}"]
        else:
            ratio = f", {float(r.worst):.3g} x the bound" if r.worst is not None else ""
            lines = [f"{r.law} [{r.dtype}] on {r.target}: {r.severity}{ratio}; {r.failures} of {r.examples} "
                     "cases fail", f"worst case: {r.worst_case['message']}" if r.worst_case else r.message]
            if r.worst_case and r.worst_case.get("inputs") != r.counterexample:
                lines.append(f"shrunk within its class to: {r.counterexample}")
        if r.replay:
            lines.append(f"replay: {r.replay}")
        return "\n".join(lines)

    def reportinfo(self):
        return self.path, None, f"{self.law.name}[{self.dtype}]"


class LawCollector(pytest.Collector):
    """The suite's laws on the target, as items."""

    def __init__(self, *, target, ids, known, **kw):
        super().__init__(**kw)
        self.target, self.ids, self.known = target, ids, known

    def collect(self):
        from cgconform.properties import all_laws

        from . import known as K

        names = {self.target.name, self.config.getoption("cgconform_target")}
        for law in all_laws():
            if self.ids and law.primary not in self.ids:
                continue
            if not all(self.target.supports(i) for i in law.ids):
                continue
            for dtype in law.dtypes:
                item = LawItem.from_parent(self, name=f"{law.name}[{dtype}]", law=law, dtype=dtype)
                dev = K.covering(self.known, law.name, dtype, names)
                if dev is not None:
                    reason = dev["reason"] + (f" ({dev['url']})" if dev.get("url") else "")
                    item.add_marker(pytest.mark.xfail(strict=True, raises=CgconformFailure, reason=reason))
                yield item


@pytest.hookimpl(tryfirst=True)  # before -k and -m deselect
def pytest_collection_modifyitems(session, config, items):
    name = config.getoption("cgconform_target")
    if not name:
        return
    from . import known as K
    from .targets import make_target

    try:
        target = make_target(name)
    except Exception as e:  # a target that does not load: no law can run, which is no pass
        why = e.args[0] if isinstance(e, KeyError) and e.args else e  # UnknownTarget is a KeyError
        raise pytest.UsageError(f"--cgconform-target {name}: {why}") from None
    known = None
    if config.getoption("cgconform_known"):
        try:
            known = K.load(config.getoption("cgconform_known"))
        except K.KnownFileError as e:
            raise pytest.UsageError(str(e)) from None
    ids = config.getoption("cgconform_id")
    if ids:
        from cgconform.spec import get

        for i in ids:
            try:
                get(i)
            except KeyError as e:
                raise pytest.UsageError(f"--cgconform-id: {e.args[0]}") from None
    config.stash[_TARGET_KEY] = target
    suite = LawCollector.from_parent(session, name=f"cgconform[{target.name}]", nodeid=f"cgconform[{target.name}]",
                                     target=target, ids=ids, known=known)
    laws = list(suite.collect())
    if not laws:
        raise pytest.UsageError(f"--cgconform-target {name}: no law applies"
                                + (f" to the IDs {', '.join(ids)}" if ids else ""))
    items.extend(laws)
