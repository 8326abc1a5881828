"""The report (porescale.report) and the summary's study record (porescale.summary).

Fast: the report built from a stored summary of a config/test.yaml run
(tests/data/summary_test_yaml.json), the met / missed logic, the stage times from benchmark
files and logs, and every figure caption rendered as Snakemake renders it with no docutils
message at WARNING or above. Slow (``-m slow``): the config/test.yaml workflow in a scratch
directory, its report's first section, and ``snakemake --report`` with no warning."""

import copy
import datetime
import html
import io
import json
import os
import re
import types

import pytest
import yaml
from docutils.core import publish_parts
from jinja2 import Environment, StrictUndefined

from conftest import ROOT
from summary_contract import assert_summary_contract
from porescale import config as study_config
from porescale import readme, report, summary

STORED_SUMMARY = ROOT / "tests" / "data" / "summary_test_yaml.json"
STAGES = ("validation", "fem", "cells", "media", "benchmark", "stability")


def _test_config(config):
    with open(ROOT / "config" / "test.yaml") as f:
        return study_config.validate(study_config.deep_merge(config, yaml.safe_load(f)))


def _first_section(page):
    m = re.search(r'<section id="answer">(.*?)</section>', page, re.S)
    assert m, "no first section"
    return m.group(1)


def _tables(section):
    """[(caption, header cells, rows of cells)] of the HTML tables in a section."""
    out = []
    for t in re.findall(r"<table>(.*?)</table>", section, re.S):
        cap = re.search(r"<caption>(.*?)</caption>", t, re.S)
        head = re.findall(r"<th(?:\s[^>]*)?>(.*?)</th>", t, re.S)
        rows = [re.findall(r"<td(?:\s[^>]*)?>(.*?)</td>", r, re.S)
                for r in re.findall(r"<tr>(.*?)</tr>", t.split("</thead>")[-1], re.S)]
        out.append((cap.group(1) if cap else "", head, rows))
    return out


def _text(cell):
    return html.unescape(re.sub(r"<[^>]+>", "", cell))


def check_first_section(page, summary_data):
    """The first section opens with the answer: the claims table with met / missed marks,
    SPH against FEM on every geometry, the stage times, the machine and the commit, then
    links to every section below."""
    first = _first_section(page)
    assert page.index('<section id="answer">') < page.index("<section id=", page.index(
        '<section id="answer">') + 1)
    tables = _tables(first)
    claims, geometries, stages = tables[0], tables[1], tables[2]
    assert claims[1][:4] == ["claim of the paper", "paper", "ours", "target"]
    marks = [_text(r[4]) for r in claims[2]]
    assert len(marks) >= 5 and set(marks) <= {report.MET, report.MISSED, report.UNTESTED}
    assert report.MET in marks or report.MISSED in marks
    claim_text = " ".join(_text(r[0]) for r in claims[2])
    for words in ("Channel flows", "regular cells", "linear in the body force",
                  "Berea model", "random medium"):
        assert words in claim_text, words
    # every table states its norm and units once, in its caption
    for caption, _, _ in tables:
        assert caption.strip(), "a table without its caption"
    assert "m&sup2;" in claims[0] and "(SPH - FEM) / FEM" in claims[0]
    names = [_text(r[0]) for r in geometries[2]]
    cells = summary.regular_cells(summary_data)
    assert names == (list(cells) + [readme.LABELS["media"][m] for m in summary_data["media"]]
                     + list(summary_data.get("samples", {})))
    for row, (name, cell) in zip(geometries[2], cells.items()):
        assert _text(row[6]) == f"{100 * cell['k_rel_diff']:+.2f}%"
        assert _text(row[9]) in (report.MET, report.MISSED)
    # the stage times: every stage of the study, with its job seconds from the summary
    study = summary_data["study"]
    stage_rows = {r[0]: r for r in stages[2]}
    for stage in STAGES:
        assert stage in stage_rows, stage
        assert stage_rows[stage][3] == f"{study['stages'][stage]:.0f}"
    assert f"Study wall time: {study['wall_s']:.0f} s" in first
    assert study["commit"][:12] in first
    assert f"{summary_data['machine']['cpus']} CPUs" in first
    links = re.findall(r'<a href="#([a-z]+)">', first.split("<nav>")[1])
    assert {"validation", "cells", "media", "stability", "jobs"} <= set(links)
    for link in links:
        assert f'<section id="{link}">' in page, link


# --- the report from a stored summary -----------------------------------------------------

@pytest.fixture(scope="module")
def stored():
    from porescale import io as pio

    return pio.read_json(STORED_SUMMARY)


def test_report_opens_with_the_answer(stored, config):
    page = report.page(stored, _test_config(config), [])
    check_first_section(page, stored)
    # the sections below keep their tables (the e2e test checks their numbers)
    for section in ("validation", "fem", "cells", "media", "samples", "stability", "region",
                    "jobs", "software", "configuration"):
        assert f'<section id="{section}">' in page, section


def test_a_sample_has_its_row_and_its_own_page(stored):
    """The samples section and a sample's page (target sample_NAME) show its SPH and FEM k,
    their differences against both FEM readings, and its resolution check."""
    name, record = next(iter(stored["samples"].items()))
    section = report.samples_section(stored, {})
    main, check = _tables(section)
    row = main[2][0]
    assert _text(row[0]) == name and _text(row[6]) == report.num(record["sph"]["k_darcy"], 5)
    assert _text(row[8]) == report.num(record["fem"]["k_darcy"], 5)
    assert _text(row[10]) == (f"{record['fem']['observed_order']:.2f}"
                              if record["fem"]["asymptotic"] else "not asymptotic: finest level")
    assert _text(row[11]) == report.pct(record["k_rel_diff"], 2, "+")
    assert _text(row[13]) == report.pct(record["k_rel_diff_pixels"], 2, "+")
    assert [int(r[1]) for r in check[2]] == [c["resolution"] for c in record["resolution_check"]]
    page = report.sample_page(name, record, [])
    assert page.startswith("<!DOCTYPE html>") and f"Sample {name}" in page
    assert _tables(page)[0][2][0] == row


def test_claims_are_marked_against_the_config_targets(stored, config):
    cfg = _test_config(config)
    rows = {r["claim"].split(" (")[0]: r for r in report.claims(stored, cfg)}
    channel = rows["The same with the study scheme"]
    worst = max(e for name in ("poiseuille", "couette")
                for e in stored["validation"][name]["l2_rel_error"])
    assert channel["met"] is (worst <= cfg["targets"]["channel_error"])
    # tighter and looser targets flip the marks
    tight = copy.deepcopy(cfg)
    tight["targets"].update(channel_error=1e-9, cell_difference=1e-9, media_difference=1e-9,
                            paper_k_factor=1.0, paper_channel_error=1e-9)
    assert all(r["met"] is not True for r in report.claims(stored, tight))
    assert not any(g["met"] for g in report.geometries(stored, tight))
    loose = copy.deepcopy(cfg)
    loose["targets"].update(channel_error=0.99, cell_difference=0.99, media_difference=0.99,
                            paper_k_factor=1e6, paper_channel_error=0.99)
    assert all(g["met"] for g in report.geometries(stored, loose))
    # two body forces draw a line through two points: linearity is not tested
    darcy = [r for r in report.claims(stored, loose) if "linear" in r["claim"]][0]
    forces = min(len(m["body_forces"]) for m in stored["media"].values())
    assert darcy["met"] is (None if forces < 3 else True)


def test_study_wall_time_mark_follows_its_target(stored, config):
    cfg = _test_config(config)
    for target, word in ((1.0, report.MISSED), (1e6, report.MET)):
        cfg["targets"]["study_wall_time"] = target
        first = _first_section(report.page(stored, cfg, []))
        line = first.split("Study wall time")[1].split("</p>")[0]
        assert f'class="{word.split()[0]}"' in line or word in line


def test_report_script_is_thin():
    text = (ROOT / "workflow" / "scripts" / "report.py").read_text()
    assert len(text.splitlines()) < 40 and "def main" in text
    assert "porescale.report" in text


# --- the study's record: stage times from benchmark files and logs -------------------------

def _stamp(epoch):
    return datetime.datetime.fromtimestamp(epoch).strftime("%Y-%m-%d %H:%M:%S,%f")[:-3]


def test_stage_times_from_benchmark_files_and_logs(tmp_path):
    t0 = 1.8e9
    results = tmp_path / "results"

    def job(name, start, end, benchmark_s=None):
        log = results / "logs" / f"{name}.log"
        log.parent.mkdir(parents=True, exist_ok=True)
        log.write_text(f"{_stamp(t0 + start + 1.0)} workflow INFO started\n"
                       f"{_stamp(t0 + end)} workflow INFO done\n")
        os.utime(log, (t0 + end, t0 + end))
        if benchmark_s is not None:
            bench = results / "benchmarks" / f"{name}.tsv"
            bench.parent.mkdir(parents=True, exist_ok=True)
            bench.write_text("s\th:m:s\tmax_rss\tcpu_time\n"
                             f"{benchmark_s}\t0:00:10\t150.5\t8.0\n")
            os.utime(bench, (t0 + end, t0 + end))

    job("validation/poiseuille_corrected_n12", 0.0, 10.0, benchmark_s=10.0)
    job("validation/couette_corrected_n12", 2.0, 14.0, benchmark_s=12.0)
    job("validation/poiseuille_figure", 20.0, 23.0)            # log only
    job("validation/couette_figure", 21.0, 24.0)               # recorded by Snakemake
    meta = tmp_path / ".snakemake" / "metadata"
    meta.mkdir(parents=True)
    for k, out in enumerate(("couette_profiles.png", "couette_profiles.svg")):
        (meta / f"record{k}").write_text(json.dumps({
            "rule": "validation_figure", "log": ["results/logs/validation/couette_figure.log"],
            "starttime": t0 + 18.0, "endtime": t0 + 24.0 + k, "incomplete": False}))
    job("fem/square", 14.0, 30.0, benchmark_s=16.0)
    job("stale/other", 0.0, 5.0)                               # no rule matches it
    rules = [
        {"rule": "sph_channel", "stage": "validation",
         "log": r"results/logs/validation/(?P<flow>poiseuille|couette)_(?P<scheme>corrected)"
                r"_n(?P<resolution>\d+)\.log$",
         "benchmark": "results/benchmarks/validation/{flow,poiseuille|couette}_"
                      "{scheme,corrected}_n{resolution,\\d+}.tsv"},
        {"rule": "validation_figure", "stage": "validation",
         "log": r"results/logs/validation/(?P<flow>poiseuille|couette)_figure\.log$",
         "benchmark": None},
        {"rule": "fem_cell", "stage": "fem", "log": r"results/logs/fem/(?P<cell>square)\.log$",
         "benchmark": "results/benchmarks/fem/{cell}.tsv"},
    ]
    records = summary.job_records(rules, tmp_path)
    assert [r["job"] for r in records] == [
        "validation/poiseuille_corrected_n12", "validation/couette_corrected_n12",
        "fem/square", "validation/couette_figure", "validation/poiseuille_figure"]
    by_job = {r["job"]: r for r in records}
    assert by_job["fem/square"]["timed_by"] == "benchmark"
    assert by_job["fem/square"]["cpu_s"] == 8.0 and by_job["fem/square"]["max_rss_mb"] == 150.5
    figure = by_job["validation/poiseuille_figure"]
    assert figure["timed_by"] == "log" and figure["wall_s"] == pytest.approx(2.0, abs=1e-3)
    recorded = by_job["validation/couette_figure"]        # the job's first start, last end
    assert recorded["timed_by"] == "snakemake" and recorded["wall_s"] == pytest.approx(7.0)
    study = summary.study(records, {"runs": [{"resolution": 40, "threads": 2,
                                              "steps_per_s": 2500.0},
                                             {"resolution": 40, "threads": 1,
                                              "steps_per_s": 1500.0}]},
                          {"commit": "abc", "dirty": False}, stages=["validation", "fem"])
    assert study["commit"] == "abc"
    assert study["wall_s"] == pytest.approx(30.0, abs=1e-3)    # first start to last end
    assert list(study["stages"]) == ["validation", "fem"]
    assert study["stages"]["validation"] == pytest.approx(10.0 + 12.0 + 2.0 + 7.0, abs=1e-3)
    assert study["stages"]["fem"] == pytest.approx(16.0)
    assert study["idle_s"] == pytest.approx(0.0, abs=1e-3)     # always a job running
    assert study["speed_benchmark_steps_per_s"] == 2500.0
    assert [j["start_s"] for j in study["jobs"]][:2] == pytest.approx([0.0, 2.0], abs=1e-3)
    # the speed key is absent when the configuration does not time that run
    assert "speed_benchmark_steps_per_s" not in summary.study(records, {"runs": []})


def test_commit_of_this_checkout():
    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout: the study records no commit")
    c = summary.commit()
    assert re.fullmatch(r"[0-9a-f]{40}", c["commit"]) and isinstance(c["dirty"], bool)
    assert summary.commit("/") == {}


# --- the figure captions, rendered as snakemake --report renders them ----------------------

def _captions():
    """{caption file name: [wildcard names of the outputs it captions]} from the rules."""
    out = {}
    for smk in (ROOT / "workflow" / "rules").glob("*.smk"):
        for path, caption in re.findall(r'report\(\s*"([^"]+)",\s*caption="\.\./report/'
                                        r'([^"]+)"', smk.read_text()):
            out.setdefault(caption, []).extend(re.findall(r"\{(\w+)", path))
    return out


# as snakemake.report appends them to every caption (javascript links to each result)
RST_LINKS = """

.. _Workflow: javascript:show_panel('workflow')
.. _Statistics: javascript:show_panel('statistics')
{% for res in files %}
.. _{{ res }}: javascript:app.showResultInfo('{{ res }}')
{% endfor %}
"""
WILDCARD_VALUES = {"flow": "poiseuille", "sample": "discs"}


@pytest.mark.parametrize("which", ["config.yaml", "test.yaml"])
def test_every_caption_renders_without_warnings(config, which):
    cfg = copy.deepcopy(config) if which == "config.yaml" else _test_config(config)
    captions = _captions()
    files = sorted({p.name for p in (ROOT / "workflow" / "report").glob("*.rst")})
    assert set(captions) == set(files), "a caption file no rule uses, or a missing one"
    results = sorted(re.sub(r"\.rst$", ".png", name) for name in files)
    env = Environment(trim_blocks=True, lstrip_blocks=True, undefined=StrictUndefined)
    problems = []
    for name, wildcards in sorted(captions.items()):
        source = (ROOT / "workflow" / "report" / name).read_text() + RST_LINKS
        snakemake = types.SimpleNamespace(
            config=cfg, wildcards=types.SimpleNamespace(**{w: WILDCARD_VALUES[w]
                                                           for w in wildcards}))
        text = env.from_string(source).render(snakemake=snakemake, files=results,
                                              categories={})
        stream = io.StringIO()
        parts = publish_parts(text, writer="html", settings_overrides={
            "warning_stream": stream, "report_level": 2, "halt_level": 5})
        if stream.getvalue():
            problems.append(f"{name}: {stream.getvalue().strip()}")
        if "problematic" in parts["body"] or "system-message" in parts["body"]:
            problems.append(f"{name}: a docutils message in the HTML")
    assert not problems, "\n".join(problems)


def test_a_substitution_in_a_caption_is_caught():
    # what the check above fails on: the |k_SPH - k_FEM| that snakemake --report printed
    stream = io.StringIO()
    publish_parts("the difference |k_SPH - k_FEM| / k_FEM", writer="html",
                  settings_overrides={"warning_stream": stream, "report_level": 2,
                                      "halt_level": 5})
    assert "Undefined substitution" in stream.getvalue()


# --- the real thing: the config/test.yaml workflow -----------------------------------------

@pytest.mark.slow
@pytest.mark.xdist_group("test_yaml_workflow")
def test_report_of_the_test_workflow_opens_with_the_answer(test_yaml_study):
    from porescale import io as pio

    work, _ = test_yaml_study
    data = pio.read_json(work / "results" / "summary.json")
    assert set(STAGES) <= set(data["study"]["stages"])
    assert data["study"]["wall_s"] >= max(data["study"]["stages"].values())
    check_first_section((work / "results" / "report" / "index.html").read_text(), data)


@pytest.mark.slow
@pytest.mark.xdist_group("test_yaml_workflow")
def test_snakemake_report_builds_without_warnings(test_yaml_study):
    work, rep = test_yaml_study
    assert rep.returncode == 0, rep.stderr[-4000:]
    log = rep.stdout + rep.stderr
    for word in ("(ERROR/", "(WARNING/", "(SEVERE/", "WARNING", "Missing metadata"):
        assert word not in log, [line for line in log.splitlines() if word in line]
    assert (work / "snakemake_report.html").stat().st_size > 0


def test_stored_test_yaml_summary_follows_the_contract(stored):
    """The fast stand-in of the end-to-end contract test: the same checks on the summary a
    config/test.yaml run wrote (tests/data), so a change of the contract's checks or of the
    stored file is caught without the four-minute run."""
    assert_summary_contract(stored)


def test_region_table_marks_a_scene_with_implicit_viscosity(stored):
    # a scene whose viscous term is implicit has no Fourier number (its bound is
    # sph.time_step.viscous_implicit): the table says so instead of failing
    summary = copy.deepcopy(stored)
    scene = summary["stability_region"]["defaults"][0]
    scene["numbers"].pop("fourier", None)
    scene["margins"].pop("fourier", None)
    table = report.region_section(summary)
    assert "implicit" in table and html.escape(scene["scene"]) in table
