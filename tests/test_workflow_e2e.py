"""End to end: the whole workflow on the small test configuration, in a scratch directory.

About four minutes on two cores (77 jobs, the SPH kernels compiled from a cold cache), so
it is marked slow and runs with ``pytest -m slow``; the default run covers its parts with
the dry-run DAG tests and the params and report tests of test_workflow.py."""

import base64
import html
import re

import pytest

from conftest import ROOT
from porescale import io
from summary_contract import assert_summary_contract


pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("test_yaml_workflow")]


@pytest.fixture(scope="module")
def study(test_yaml_study):
    return test_yaml_study[0]


def test_summary_follows_the_contract(study):
    assert_summary_contract(io.read_json(study / "results" / "summary.json"))


def test_report_is_self_contained_and_shows_the_summary_numbers(study):
    page = (study / "results" / "report" / "index.html").read_text()
    assert "http://" not in page and "https://" not in page     # no external assets
    images = re.findall(r'src="data:image/png;base64,([^"]+)"', page)
    # every figure the workflow made is embedded, and nothing else is referenced
    assert len(images) == len(list((study / "results" / "figures").glob("*.png")))
    for data in images:
        assert base64.b64decode(data)[:8] == b"\x89PNG\r\n\x1a\n"
    assert "<img" in page and page.count("<img") == len(images)
    s = io.read_json(study / "results" / "summary.json")
    cells = [html.unescape(c) for c in re.findall(r"<td>(.*?)</td>", page)]
    for name in ("poiseuille", "couette", "poiseuille_paper", "couette_paper"):
        for value in s["validation"][name]["l2_rel_error"]:
            assert f"{100 * value:.3f}%" in cells
    for cell in ("square", "cylinder"):
        assert f"{s['cells'][cell]['fem']['k_darcy']:.6g}" in cells
    for point in s["fem_checks"]["square_array"]["points"]:
        assert f"{point['drag']:.6g}" in cells
    for cell in ("square", "cylinder"):
        assert f"{s['cells'][cell]['sph']['k_darcy']:.6g}" in cells
        assert f"{100 * s['cells'][cell]['k_rel_diff']:+.2f}%" in cells
    for name in ("berea", "random"):
        assert f"{s['media'][name]['sph']['k_darcy']:.5g}" in cells
        assert f"{100 * s['media'][name]['k_rel_diff']:+.2f}%" in cells
    for name in ("berea", "random"):
        for c in s["media"][name]["resolution_check"]:
            assert f"{100 * c['k_rel_diff']:+.2f}%" in cells
    for d in s["stability_region"]["defaults"]:
        assert html.unescape(html.escape(d["scene"])) in cells
        assert f"{d['numbers']['courant']:.3g}" in " ".join(cells)


def test_every_figure_has_a_vector_copy(study):
    figures = study / "results" / "figures"
    pngs = sorted(p.stem for p in figures.glob("*.png"))
    assert pngs and pngs == sorted(p.stem for p in figures.glob("*.svg"))
