"""Snakemake job: the random cylinder medium (paper figure 6), grains of the Berea scale."""

import matplotlib

matplotlib.use("Agg")

from porescale import io, jobs, media  # noqa: E402
from porescale.media_jobs import exit_on_medium_error, random_medium  # noqa: E402
from porescale.plots import random_medium_figure, save_figure  # noqa: E402

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p = smk.params
with exit_on_medium_error(log):
    cell, info, record = random_medium(io.read_json(smk.input.berea), p.random, p.cell_size,
                                       p.porosity, p.resolution, p.min_throat_spacings, log)
save_figure(random_medium_figure(cell, info, p.cell_size, p.resolution), smk.output.figure,
            smk.output.figure_svg, dpi=120)
media.save_medium(smk.output.geometry, cell)
io.write_json(smk.output.record, record)
