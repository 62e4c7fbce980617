"""Coverage: every spec ID has an impl, at least one law, and a planted bug that a law catches;
every law is shown to catch at least one planted bug (test_planted runs them all)."""
import json
import subprocess
import sys

from cgconform.impl import IMPLS
from cgconform.properties import all_laws
from cgconform.spec import all_formulas

from cgconform.properties.planted import all_planted


def test_every_id_has_impl_law_and_planted_bug():
    laws = all_laws()
    planted = all_planted()
    for f in all_formulas():
        assert f.id in IMPLS, f"{f.id} has no impl"
        mine = [l.name for l in laws if f.id in l.ids]
        assert mine, f"{f.id} has no law"
        assert any(p.id == f.id and set(p.catches) & set(mine) for p in planted), f"{f.id} has no planted bug"


def test_every_law_has_a_planted_bug():
    named = {law for p in all_planted() for law in p.catches}
    lonely = [l.name for l in all_laws() if l.name not in named]
    assert not lonely, f"laws with no planted bug to show they can fail: {lonely}"


def test_every_impl_is_in_the_spec():
    ids = {f.id for f in all_formulas()}
    assert set(IMPLS) <= ids, set(IMPLS) - ids


def test_every_chapter_is_covered():
    from cgconform.spec import CHAPTERS

    assert {f.chapter for f in all_formulas()} == set(CHAPTERS) == set(range(1, 10))


def test_best_representation_table_names_real_laws_and_ids():
    """The seed's closing table, as the spec records it, cites laws and IDs that exist."""
    import re

    from cgconform.properties import LAWS
    from cgconform.spec import get
    from cgconform.spec.conventions import BEST_REPRESENTATION

    all_laws()
    assert set(BEST_REPRESENTATION) == {"input", "interpolation", "composing rotations", "drawing"}
    for rep, why in BEST_REPRESENTATION.values():
        for name in re.findall(r"\(([a-z_.]+:[a-z_]+)\)", why):
            assert name in LAWS, name
        for fid in re.findall(r"\(([a-z_]+\.[a-z_]+)[,)]", why):
            get(fid)


def test_coverage_command_json():
    """The CLI runs the planted bugs live; one ID keeps this quick. `--json -`: the JSON alone on
    standard output (the table goes to standard error)."""
    out = subprocess.run([sys.executable, "-m", "cgconform.crosscheck.cli", "spec", "coverage", "--json",
                          "-", "--quiet", "--id", "euclid.cross"], capture_output=True, text=True, check=True)
    rows = json.loads(out.stdout)
    assert [r["id"] for r in rows] == ["euclid.cross"]
    row = rows[0]
    for key in ("id", "chapter", "impl", "properties", "planted"):
        assert key in row
    assert row["impl"] is True and row["chapter"] == 2
    assert "euclid.cross:right_handed" in row["properties"]
    assert "cross_reversed" in row["planted"]
    assert "euclid.cross:right_handed" in row["planted_caught_by"]["cross_reversed"]


def test_coverage_without_a_planted_bugs_backend_is_incomplete(monkeypatch, capsys):
    """A planted bug whose backend is not installed (the gradient bugs run on torch) is not run, said
    so, and the self-check is incomplete (exit 1), not passed and not a crash."""
    from cgconform.crosscheck import cli
    from cgconform.properties import planted

    real = planted.planted_target

    def no_torch(p):
        if p.backend == "torch":
            raise ImportError("No module named 'torch'")
        return real(p)

    monkeypatch.setattr(planted, "planted_target", no_torch)
    fid = next(p.id for p in planted.all_planted() if p.backend == "torch")
    assert cli.main(["spec", "coverage", "--quiet", "--id", fid]) == 1
    out = capsys.readouterr().out
    assert "planted bugs not run" in out and "torch is not installed" in out
