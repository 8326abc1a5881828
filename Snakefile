# SPH vs FEM pore-scale flow study. Run: snakemake --cores 2  (README.md for more).
from pathlib import Path

from porescale import config as study_config


# relative to this file, so that --directory elsewhere still finds the study's defaults
configfile: str(Path(workflow.basedir) / "config" / "config.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/sph.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/fem.smk"
include: "workflow/rules/cells.smk"
include: "workflow/rules/media.smk"
include: "workflow/rules/benchmark.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        "results/summary.json",
        "results/report/index.html",
