# SPH vs FEM pore-scale flow study. Run: snakemake --cores 2  (README.md for more).
from pathlib import Path

from porescale import config as study_config


# relative to this file, so that --directory elsewhere still finds the study's defaults
configfile: str(Path(workflow.basedir) / "config" / "config.yaml")


# the user's own samples, written by `bash workflow/run.sh sample` (README: Your own sample)
if (Path(workflow.basedir) / "config" / "samples.yaml").exists():

    configfile: str(Path(workflow.basedir) / "config" / "samples.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/sph.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/fem.smk"
include: "workflow/rules/cells.smk"
include: "workflow/rules/media.smk"
include: "workflow/rules/samples.smk"
include: "workflow/rules/benchmark.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/report.smk"


# Comparisons, fits, figures, the summary and the report take seconds each: on a cluster they
# run on the submitting host; every solve and geometry job is submitted with its request.
localrules:
    compare_cell,
    cells_figure,
    compare_square_array_sph,
    compare_square_array_sph_full,
    fem_figures,
    darcy_fit,
    media_figure,
    sample_compare,
    sample_figure,
    sample_report,
    validation_convergence,
    validation_figure,
    convergence_figure,
    runtime_vs_error,
    peers_figure,
    stability_channel,
    stability_cell,
    stability_figure,
    stability_cell_figure,
    stability_long_run,
    summary,
    report,


rule all:
    default_target: True
    input:
        "results/summary.json",
        "results/report/index.html",
