"""Snakemake job: the FEM reference of a user's sample: the Stokes ladder extrapolated, the
Reynolds check of its body forces, and k with inertia at each (porescale.samples)."""

from porescale import io, jobs, samples
from porescale.media_jobs import exit_on_medium_error

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p = smk.params
record = io.read_json(smk.input.geometry)
cells = samples.fem_cells(smk.input.cells, record, p.entry)
with exit_on_medium_error(log):
    fem = samples.fem_reference(cells, record, p.entry, p.fem, p.fluid, p.order,
                                p.navier_stokes, log=log)
io.write_json(smk.output.record, fem)
