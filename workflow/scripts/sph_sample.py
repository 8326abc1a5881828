"""Snakemake job: SPH on a user's sample at one resolution and body force."""

from porescale import jobs, samples
from porescale.media_jobs import run_sph

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
resolution = int(smk.wildcards.resolution)
run_sph(samples.load_cell(smk.input.cells, resolution), resolution,
        float(smk.wildcards.force), smk.params, threads, smk.output, log)
