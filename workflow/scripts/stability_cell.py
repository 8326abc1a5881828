"""Snakemake job: one stability sweep on the cylinder cell (porescale.sweeps), one run per
value of the parameter named by the wildcard, errors against the converged FEM
permeability; `viscous_check` is the explicit time-step sweep on a square-array cell."""

from porescale import io, jobs
from porescale.config import regular_cell
from porescale.sweeps import cell_sweep, porous_viscous_check

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
p = smk.params
if smk.wildcards.parameter == "viscous_check":
    record = porous_viscous_check(p.values, p.stability, p.seed, p.fluid, p.sph,
                                  p.geometry["cells"]["size"], p.body_force,
                                  io.read_json(smk.input.array_fem[0]), log, steady=p.steady)
else:
    record = cell_sweep(smk.wildcards.parameter, p.values, p.stability, p.seed,
                        regular_cell(p.geometry, "cylinder"), p.fluid, p.sph, p.body_force,
                        io.read_json(smk.input.fem[0]), log, steady=p.steady)
io.write_json(smk.output[0], {**record, "threads": threads})
