"""Snakemake job: SPH on a porous medium at one body force, to steady state and averaged."""

from porescale import jobs, media
from porescale.media_jobs import run_sph

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
run_sph(media.load_medium(smk.input.geometry), smk.params.resolution,
        float(smk.wildcards.force), smk.params, threads, smk.output, log)
