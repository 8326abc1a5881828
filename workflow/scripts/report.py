"""Snakemake job: the self-contained HTML report (porescale.report) from results/summary.json,
the figure files and the effective configuration."""

from porescale import io, jobs
from porescale.report import page


def main(smk):
    log = jobs.setup_logging(smk.log[0])
    # the sweep's figure at every rung replaces the default run's where it exists
    figures = [p for p in smk.input.figures
               if not (smk.input.figures_full and p.endswith("square_array_sph.png"))]
    text = page(io.read_json(smk.input.summary), dict(smk.params.config),
                figures + list(smk.input.figures_full))
    io.write_text(smk.output[0], text)
    log.info("wrote %s (%d bytes)", smk.output[0], len(text))


if __name__ == "__main__":   # as a Snakemake job
    main(snakemake)  # noqa: F821
