"""Snakemake job: one channel stability sweep (porescale.sweeps), one run per value of the
parameter named by the wildcard; `viscous_check` is the time-step sweep at the finer
resolution."""

from porescale import io, jobs
from porescale.sweeps import channel_sweep

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
p = smk.params
record = channel_sweep(smk.wildcards.parameter, p.values, p.stability, p.fluid, p.sph,
                       p.width, p.body_force, log, steady=p.steady)
io.write_json(smk.output[0], {**record, "threads": threads})
