"""Snakemake job: a user's sample made into the cells both solvers see, with the checks that
come before any solve (porescale.samples.build), and its geometry figure."""

import matplotlib

matplotlib.use("Agg")

from porescale import io, jobs, samples  # noqa: E402
from porescale.media_jobs import exit_on_medium_error  # noqa: E402
from porescale.plots import sample_geometry_figure, save_figure  # noqa: E402

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
entry = smk.params.entry
with exit_on_medium_error(log):
    cells, record = samples.build(entry, smk.params.fem, root=smk.params.root)
log.info("%s (%s): porosity %.4f, lattice %s; narrowest throat %s spacings; estimated peak "
         "memory SPH %.0f MB, FEM %.0f MB (limit %.0f MB)", entry["name"], record["kind"],
         record["porosity"], record["cell_size"], record["throat_spacings"],
         record["memory_estimate_mb"]["sph_mb"], record["memory_estimate_mb"]["fem_mb"],
         record["memory_limit_mb"])
first = entry["sph_resolutions"][0]
save_figure(sample_geometry_figure(cells[first], record, first), smk.output.figure,
            smk.output.figure_svg, dpi=120)
samples.save_cells(smk.output.cells, cells)
io.write_json(smk.output.record, record)
