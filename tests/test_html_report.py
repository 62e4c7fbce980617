"""`cgconform report` (crosscheck/html_report.py): the HTML report of results JSON, from a real quick
check of impl-numpy and a planted adapter (scipy's with [w, x, y, z] not converted, so that
quat.to_matrix fails); every image it cites is a PNG on disk, its numbers are the JSON's, its
strings are escaped, its exit codes are the usage errors', and `cgconform run` writes it. The
distances the runner samples for the profiles (properties/singular.py) are checked against
rotations of known angle."""
import json
import math
import subprocess
import sys
from collections import defaultdict
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

from cgconform.crosscheck import cli

ROOT = Path(__file__).resolve().parent.parent
PLANTED = "tests.targets.planted_adapters:XyzwSwap"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """Real checks, one ID, float64, quick: impl-numpy and the planted target, each its own `check
    --json` at the same time (about 10 s each on an idle core); the report reads both files."""
    where = tmp_path_factory.mktemp("check")
    runs = []
    for k, target in enumerate(("impl-numpy", PLANTED)):
        path = where / f"results-{k}.json"
        runs.append((path, subprocess.Popen(
            [sys.executable, "-m", "cgconform.crosscheck.cli", "check", "--target", target, "--id", "quat.to_matrix",
             "--profile", "quick", "--dtype", "float64", "--json", str(path), "--quiet"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)))
    for (path, proc), code in zip(runs, (0, 1)):  # impl passes, the planted bug fails
        out, errs = proc.communicate(timeout=600)
        assert proc.returncode == code, out + errs
    paths = [path for path, _ in runs]
    docs = [json.loads(path.read_text()) for path in paths]
    return paths, {"profile": "quick", "seed": None, "targets": [t for d in docs for t in d["targets"]]}


class Page(HTMLParser):
    """What the tests read of index.html: images, cells, failure headings, replay lines, tags."""

    def __init__(self, text):
        super().__init__()
        self.imgs, self.cells, self.heads, self.profiles, self.tags = [], {}, {}, [], set()
        self.pre = defaultdict(list)
        self._in, self._text, self._row = None, [], None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.add(tag)
        if tag == "img":
            self.imgs.append(a["src"])
        elif tag == "td" and "data-id" in a:
            self.cells[(a["data-id"], a["data-target"])] = a
        elif tag == "h3" and "data-failing" in a:
            self.heads[a["data-target"]] = int(a["data-failing"])
        elif tag == "tr" and "data-profile" in a:
            self._row = {"id": a["data-profile"], "tds": []}
            self.profiles.append(self._row)
        elif tag == "td" and self._row is not None:
            self._row["tds"].append(a)
        if tag in ("pre", "td", "h3"):
            self._in, self._text = (tag, a.get("class")), []

    def handle_data(self, data):
        if self._in:
            self._text.append(data)

    def handle_endtag(self, tag):
        if self._in and tag == self._in[0]:
            text = "".join(self._text)
            if tag == "pre":
                self.pre[self._in[1]].append(text)
            elif tag == "td" and self._row is not None:
                self._row["tds"][-1]["text"] = text
            self._in = None
        if tag == "tr":
            self._row = None


def report(tmp_path, *files, name="out"):
    out = tmp_path / name
    code = cli.main(["report", *map(str, files), "--out", str(out)])
    return code, out


@pytest.fixture(scope="module")
def page(results, tmp_path_factory):
    paths, _ = results
    code, out = report(tmp_path_factory.mktemp("report"), *paths)
    assert code == 0
    return out, Page((out / "index.html").read_text(encoding="utf-8"))


def _ratio(x):
    return None if x is None else float(x)


def test_every_image_cited_is_a_png_on_disk(page):
    out, p = page
    assert "heatmap.png" in p.imgs and "profile-quat.to_matrix.png" in p.imgs
    for src in p.imgs:
        data = (out / src).read_bytes()
        assert data.startswith(PNG) and len(data) > 1000, src
    assert not {"script", "link", "iframe"} & p.tags  # static: no script, no stylesheet fetched


def test_the_cells_are_the_worst_ratio_and_verdict_of_the_json(results, page):
    _, doc = results
    _, p = page
    want = {}
    for t in doc["targets"]:
        for r in t["results"]:
            if r["status"] == "skip":
                continue
            key = (r["ids"][0], t["name"])
            status, worst = want.get(key, ("pass", None))
            if r["status"] in ("fail", "error"):
                status = "FAIL"
            ratio = _ratio(r["ratio"])
            if ratio is not None:
                worst = ratio if worst is None else max(worst, ratio)
            want[key] = (status, worst)
    judged = {k: v for k, v in p.cells.items() if v["data-status"] != "skip"}
    assert set(judged) == set(want)
    for key, (status, worst) in want.items():
        cell = p.cells[key]
        assert cell["data-status"] == status, key
        assert (None if "data-ratio" not in cell else float(cell["data-ratio"])) == worst, key
    assert p.cells[("quat.to_matrix", "planted-xyzw-swap")]["data-status"] == "FAIL"
    assert p.cells[("quat.to_matrix", "impl-numpy")]["data-status"] == "pass"


def test_failures_per_target_are_counted_with_their_replay_commands(results, page):
    _, doc = results
    _, p = page
    replays = set()
    for t in doc["targets"]:
        bad = [r for r in t["results"] if r["status"] in ("fail", "error")]
        assert p.heads[t["name"]] == len(bad)
        replays |= {r["replay"] for r in bad if r.get("replay")}
    assert p.heads["planted-xyzw-swap"] > 0 and p.heads["impl-numpy"] == 0
    assert set(p.pre["replay"]) == replays and len(p.pre["replay"]) == len(replays)
    assert any("quat.to_matrix:accuracy" in r for r in replays)
    cases = {json.dumps(r["counterexample"]) for t in doc["targets"] for r in t["results"]
             if r["status"] in ("fail", "error") and r.get("counterexample") is not None}
    assert set(p.pre["case"]) == cases


def test_the_profiles_are_the_sampled_points_of_the_accuracy_laws(results, page):
    _, doc = results
    _, p = page
    runs = [(t["name"], r) for t in doc["targets"] for r in t["results"] if r.get("accuracy_profile")]
    assert {n for n, _ in runs} == {"impl-numpy", "planted-xyzw-swap"}
    rows = {(row["id"], row["tds"][0]["text"]): row for row in p.profiles}
    assert len(rows) == len(p.profiles) == len(runs)
    for name, r in runs:
        prof, row = r["accuracy_profile"], rows[(r["ids"][0], name)]
        assert row["tds"][2]["text"] == r["status"]
        assert float(row["tds"][3]["data-ratio"]) == _ratio(r["ratio"])
        assert row["tds"][4]["text"] == f"{len(prof['points'])} of {prof['cases']}"
        assert 0 < len(prof["points"]) <= min(prof["cases"], 48) and prof["cases"] <= r["examples"]
        ratios = [_ratio(x[1]) for x in prof["points"] if x[1] is not None]
        # the sample keeps the worst case: its ratio (4 digits) is the law run's worst
        assert max(ratios) == pytest.approx(_ratio(r["ratio"]), rel=1e-3)


def test_the_report_is_the_same_bytes_twice(results, tmp_path, page):
    out, _ = page
    code, again = report(tmp_path, *results[0])
    assert code == 0
    for f in sorted(out.iterdir()):
        assert (again / f.name).read_bytes() == f.read_bytes(), f.name


def test_every_string_is_escaped(results, tmp_path):
    _, doc = results
    doc = json.loads(json.dumps(doc))
    evil = "<script>alert('x')</script>&"
    planted = doc["targets"][1]
    planted["name"] = "planted <blink>x</blink>"
    bad = next(r for r in planted["results"] if r["status"] == "fail")
    bad["message"] += evil
    bad["replay"] += evil
    (tmp_path / "evil.json").write_text(json.dumps(doc))
    code, out = report(tmp_path, tmp_path / "evil.json")
    assert code == 0
    text = (out / "index.html").read_text(encoding="utf-8")
    p = Page(text)
    assert not {"script", "blink"} & p.tags and "<script" not in text and "<blink" not in text
    assert bad["replay"] in p.pre["replay"]  # unescaped by the parser: the text as given
    assert "planted <blink>x</blink>" in p.heads


def test_not_results_json_and_no_files_are_usage_errors(tmp_path, results, capsys):
    (tmp_path / "other.json").write_text(json.dumps({"target": "x", "deviations": []}))
    (tmp_path / "text.json").write_text("not json")
    (tmp_path / "bad-status.json").write_text(json.dumps(
        {"targets": [{"name": "t", "status": "checked", "results": [{"law": "a:b", "ids": ["a"], "dtype": "float64",
                                                                     "status": "maybe"}]}]}))
    for f in ("other.json", "text.json", "bad-status.json", "missing.json"):
        code, out = report(tmp_path, *results[0], tmp_path / f)
        assert code == 2, f
        assert f in capsys.readouterr().err
        assert not (out / "index.html").exists()
    assert cli.main(["report", "--out", str(tmp_path / "none")]) == 2
    assert "no results file" in capsys.readouterr().err


def test_nothing_to_report_is_a_usage_error(tmp_path, capsys):
    (tmp_path / "empty.json").write_text(json.dumps(
        {"profile": "quick", "seed": None, "targets": [{"name": "pytorch3d", "status": "skipped",
                                                        "reason": "not installed", "results": []}]}))
    code, out = report(tmp_path, tmp_path / "empty.json")
    assert code == 2 and "nothing to report" in capsys.readouterr().err
    assert not (out / "index.html").exists()


def test_run_writes_index_html_into_its_report_folder(results, tmp_path, monkeypatch):
    """cmd_run on the check's reports (its checks replaced: they are what the fixture ran)."""
    from cgconform.crosscheck import check

    _, doc = results
    reps = {t["name"]: check.TargetReport(**t) for t in doc["targets"]}
    by_given = {"impl-numpy": "impl-numpy", PLANTED: "planted-xyzw-swap"}
    monkeypatch.setattr(check, "check_with_variants",
                        lambda name, *a, **k: [(name, reps[by_given[name]])])
    code = cli.main(["run", "--target", "impl-numpy", "--target", PLANTED, "--id", "quat.to_matrix", "--quiet",
                     "--report", str(tmp_path)])
    assert code == 0  # the planted target's failures are the survey's findings, not the run's failure
    p = Page((tmp_path / "index.html").read_text(encoding="utf-8"))
    run = json.loads((tmp_path / "run.json").read_text())
    assert [t["name"] for t in run["targets"]] == list(p.heads)
    assert p.heads["planted-xyzw-swap"] == sum(r["status"] in ("fail", "error")
                                              for r in run["targets"][1]["results"])
    assert all((tmp_path / src).read_bytes().startswith(PNG) for src in p.imgs) and p.imgs


# --- the sampled distances (properties/singular.py) -------------------------------------------

def test_the_distances_are_those_of_rotations_of_known_angle():
    from cgconform.impl import IMPLS
    from cgconform.properties.singular import DISTANCES
    from cgconform.spec.euler import SEQUENCES

    for theta in (1e-9, 0.3, 2.0, math.pi - 1e-7):
        q = np.array([math.cos(theta / 2), 0.0, math.sin(theta / 2), 0.0])
        R = np.asarray(IMPLS["quat.to_matrix"](q=q))
        want = min(theta, math.pi - theta)
        for fid, case in (("quat.to_matrix", {"q": q}), ("quat.to_matrix", {"q": -q}), ("quat.from_matrix", {"R": R}),
                          ("rotvec.to_matrix", {"r": np.array([0.0, theta + 2 * math.pi, 0.0])})):
            assert DISTANCES[fid][1](case) == pytest.approx(want, rel=1e-6, abs=1e-15), (fid, theta)
    for seq in SEQUENCES:
        tait = seq[0].lower() != seq[2].lower()
        for b in ((1.0, math.pi / 2 - 1e-6) if tait else (1.0, 1e-6)):
            angles = np.array([0.4, b, -0.9])
            R = np.asarray(IMPLS["euler.to_matrix"](angles=angles, seq=seq))
            want = abs(math.cos(b)) if tait else abs(math.sin(b))
            for fid, case in (("euler.from_matrix", {"R": R, "seq": seq}),
                              ("euler.to_matrix", {"angles": angles, "seq": seq})):
                assert DISTANCES[fid][1](case) == pytest.approx(want, rel=1e-6), (fid, seq, b)
    q1 = np.array([1.0, 0.0, 0.0, 0.0])
    assert DISTANCES["quat.slerp"][1]({"q1": q1, "q2": -q1}) == 0.0


def test_the_sample_is_small_sorted_and_keeps_the_worst():
    from cgconform.properties.law import Measured
    from cgconform.properties.singular import CAP, Sampler

    s = Sampler("quat.to_matrix", "float64")
    for k in range(200):
        theta = 3.0 * k / 200
        q = np.array([math.cos(theta / 2), math.sin(theta / 2), 0.0, 0.0])
        s.add({"q": q}, Measured(0.5 if k != 137 else 7.0, 1e-16, 2e-16, magnitude=0.5))
    s.add({"nothing": 1}, 0.1)  # a case without the ID's inputs: no point, no error
    d = s.to_json()
    assert d["cases"] == 200 and len(d["points"]) <= CAP
    xs = [x[0] for x in d["points"]]
    assert xs == sorted(xs) and max(x[1] for x in d["points"]) == 7.0
    assert d["points"][0][2] == pytest.approx(1e-16 / np.spacing(0.5), rel=1e-3)
