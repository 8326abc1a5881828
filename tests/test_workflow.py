import subprocess
import sys

from conftest import ROOT


def _snakemake(*args):
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)


def test_full_study_dag_dry_run():
    out = _snakemake("-n", "--cores", "2", "--forceall")
    assert out.returncode == 0, out.stderr + out.stdout
    for rule in ("sph_channel", "validation_convergence", "validation_figure", "summary",
                 "report", "benchmark_sph_channel"):
        assert rule in out.stdout


def test_quick_study_has_no_128_across_run():
    out = _snakemake("-n", "--cores", "2", "--forceall", "--configfile", "config/quick.yaml")
    assert out.returncode == 0, out.stderr + out.stdout
    for run in ("cells/square_n128", "cells/cylinder_n128", "sph_n128"):
        assert run not in out.stdout, run
    assert "cells/cylinder_n64_h1.3" in out.stdout
    assert "sph_cell" in out.stdout and "report" in out.stdout


def test_invalid_config_fails_before_any_job(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("fluid:\n  kinematic_viscosity: -1.0\n")
    out = _snakemake("-n", "--cores", "1", "--configfile", str(bad))
    assert out.returncode != 0
    assert "fluid.kinematic_viscosity = -1.0" in out.stderr + out.stdout


def test_lint_and_format():
    out = _snakemake("--lint")
    assert out.returncode == 0 and "good condition" in out.stdout + out.stderr
    fmt = subprocess.run([sys.executable, "-m", "snakefmt", "--check", "Snakefile",
                          "workflow/rules"], cwd=ROOT, capture_output=True, text=True)
    assert fmt.returncode == 0, fmt.stderr


def test_cell_geometry_params_hold_only_the_cells_keys(config):
    from porescale import params
    from porescale.config import regular_cell

    geometry = params.cell_geometry(config, "cylinder")
    assert set(geometry["cells"]) == {"size", "cylinder", "porosity_tolerance"}
    assert regular_cell(geometry, "cylinder").porosity == regular_cell(config,
                                                                       "cylinder").porosity


def test_run_control_overrides_and_averaging(config):
    from porescale import params

    cells = config["cells"]["sph"]
    rc = params.run_control_with(config, cells["run_control"])
    assert rc == {**config["run_control"], **cells["run_control"]}
    assert set(params.averaging(cells)) == {"average_time", "min_average_time",
                                            "average_tolerance"}


def test_report_words_come_from_the_config(config):
    # the report's text of the FEM acceptance and the Berea staircase, from config and data
    from porescale.report import berea_fem_words, time_step_words

    assert "dt = 0.0001 s" in time_step_words({"time_step": {"mode": "fixed", "fixed": 1e-4}})
    media = {"berea": {"fem": {"rasters": [32, 64, 128], "k_pixels": 0.9, "k_darcy": 1.0}}}
    words = berea_fem_words(media, 32)
    assert "2x and 4x finer" in words and "-10% at 32 pixels" in words
