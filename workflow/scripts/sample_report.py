"""Snakemake job: a user's sample's own HTML page (porescale.report.sample_page)."""

from porescale import io, jobs
from porescale.report import sample_page

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
text = sample_page(smk.wildcards.sample, io.read_json(smk.input.record), smk.input.figures)
io.write_text(smk.output[0], text)
log.info("wrote %s (%d bytes)", smk.output[0], len(text))
