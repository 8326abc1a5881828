"""Snakemake job: the Berea model cell from a micro-CT section (paper figures 4 and 5) and
the same smoothed field on the finer rasters of the FEM ladder."""

import matplotlib

matplotlib.use("Agg")

from porescale import io, jobs, media  # noqa: E402
from porescale.media_jobs import berea_medium, exit_on_medium_error  # noqa: E402
from porescale.plots import berea_figure, save_figure  # noqa: E402

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p = smk.params
with exit_on_medium_error(log):
    cell, stats, finer, record = berea_medium(smk.input.image, p.berea, p.cell_size,
                                              p.porosity, p.resolution, p.min_throat_spacings,
                                              log)
save_figure(berea_figure(stats, cell, p.berea, p.cell_size, p.resolution), smk.output.figure,
            smk.output.figure_svg, dpi=120)
media.save_medium(smk.output.geometry, cell)
for fine, path in zip(finer, smk.output.fine):
    media.save_medium(path, fine)
io.write_json(smk.output.record, record)
