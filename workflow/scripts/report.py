"""Snakemake job: the self-contained HTML report (porescale.report) from results/summary.json,
the figure files and the effective configuration."""

from porescale import io, jobs
from porescale.report import page


def main(smk):
    log = jobs.setup_logging(smk.log[0])
    text = page(io.read_json(smk.input.summary), dict(smk.params.config), smk.input.figures)
    io.write_text(smk.output[0], text)
    log.info("wrote %s (%d bytes)", smk.output[0], len(text))


if __name__ == "__main__":   # as a Snakemake job
    main(snakemake)  # noqa: F821
