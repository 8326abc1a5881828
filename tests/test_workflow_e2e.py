"""End to end: the whole workflow on the small test configuration, in a scratch directory.

About four minutes on two cores (77 jobs, the SPH kernels compiled from a cold cache), so
it is marked slow and runs with ``pytest -m slow``; the default run covers its parts with
the dry-run DAG tests and the params and report tests of test_workflow.py."""

import base64
import html
import re
import subprocess
import sys

import pytest

from conftest import ROOT
from porescale import io


pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    work = tmp_path_factory.mktemp("study")
    out = subprocess.run(
        [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
         "--directory", str(work), "--configfile", str(ROOT / "config" / "test.yaml"),
         "--cores", "2"], capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-4000:]
    return work


def test_summary_follows_the_contract(study):
    s = io.read_json(study / "results" / "summary.json")
    for key in ("software", "machine", "validation", "benchmark", "cells", "media"):
        assert key in s
    for name in ("poiseuille", "couette", "poiseuille_paper", "couette_paper"):
        entry = s["validation"][name]
        assert entry["times"] == [0.01, 0.1, "steady"]
        for key in ("resolution", "l2_rel_error", "max_rel_error", "steps", "dt", "sound_speed",
                    "steady_time", "wall_s", "compile_s", "scheme"):
            assert key in entry, (name, key)
    for cell in ("square", "cylinder"):
        fem = s["cells"][cell]["fem"]
        for key in ("dofs", "h_min", "u_superficial", "u_intrinsic", "k_darcy",
                    "k_extrapolated", "k_navier_stokes", "wall_s"):
            assert key in fem, (cell, key)
        c = s["cells"][cell]
        for key in ("resolution", "u_superficial", "u_intrinsic", "k_darcy", "steps",
                    "wall_s"):
            assert key in c["sph"], (cell, key)
        assert c["k_rel_diff"] == pytest.approx(c["sph"]["k_darcy"] / fem["k_darcy"] - 1)
        assert set(c["profile_l2_rel_error"]) == {"mid", "outlet"}
    for name, k_paper in (("berea", 2.74e-11), ("random", 4.64e-10)):
        m = s["media"][name]
        assert m["percolates"] and m["k_paper"] == k_paper
        assert len(m["sph"]["u_superficial"]) == len(m["body_forces"]) >= 2
        for key in ("slope", "intercept", "r2", "k_darcy", "k_eq11", "wall_s"):
            assert key in m["sph"], (name, key)
        assert m["k_rel_diff"] == pytest.approx(m["sph"]["k_darcy"] / m["fem"]["k_darcy"] - 1)
    assert s["media"]["random"]["cylinder_diameter"] > 0
    for name in ("berea", "random"):
        check = s["media"][name]["resolution_check"]
        assert [c["resolution"] for c in check] == [64]
        assert check[0]["k_rel_diff"] == pytest.approx(
            check[0]["k_darcy"] / s["media"][name]["fem"]["k_darcy"] - 1)
    # the stable region and where every default scene sits in it
    region = s["stability_region"]
    assert set(region["region"]) == {"courant", "fourier", "force_number", "compressibility"}
    labels = [d["scene"] for d in region["defaults"]]
    assert any(lbl.startswith("cylinder cell") for lbl in labels)
    assert any(lbl.startswith("media") for lbl in labels)
    for d in region["defaults"]:
        assert set(d["numbers"]) == set(region["region"])
    # the one JIT compile, apart from the runs; the cells' averaging and its precision
    assert s["sph_jit"]["compile_s"] > 0.0 and set(s["sph_jit"]["per_scheme_s"])
    for cell in ("square", "cylinder"):
        for run in s["cells"][cell]["resolutions"]:
            assert 0.0 < run["average_time"] and run["standard_error"] >= 0.0
    # the stability sweeps, one job each, collected in the configured order
    assert [e["parameter"] for e in s["stability"]][:1] == ["time_step_factor"]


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
