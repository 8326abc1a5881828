"""Snakemake job: one stability sweep on the cylinder cell (porescale.sweeps), one run per
value of the parameter named by the wildcard, errors against the converged FEM
permeability."""

from porescale import io, jobs
from porescale.config import regular_cell
from porescale.sweeps import cell_sweep

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
p = smk.params
cylinder = regular_cell(p.geometry, "cylinder")
record = cell_sweep(smk.wildcards.parameter, p.values, p.stability, p.seed, cylinder, p.fluid,
                    p.sph, p.body_force, io.read_json(smk.input.fem), log, steady=p.steady)
io.write_json(smk.output[0], {**record, "threads": threads})
