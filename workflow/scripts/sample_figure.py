"""Snakemake job: the figure of a user's sample, SPH against FEM (porescale.plots)."""

import matplotlib

matplotlib.use("Agg")

from porescale import io, jobs  # noqa: E402
from porescale.plots import sample_figure, save_figure  # noqa: E402

smk = snakemake  # noqa: F821
jobs.setup_logging(smk.log[0])
save_figure(sample_figure(io.read_json(smk.input.record), smk.input.particles,
                          smk.wildcards.sample), smk.output.figure, smk.output.figure_svg)
