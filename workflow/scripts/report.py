"""Snakemake job: the self-contained HTML report (porescale.report) from results/summary.json,
the figure files and the effective configuration."""

from pathlib import Path

from porescale import io, jobs
from porescale.report import berea_fem_words, page, time_step_words  # noqa: F401 (tests)


def main(smk):
    log = jobs.setup_logging(smk.log[0])
    text = page(io.read_json(smk.input.summary), dict(smk.params.config), smk.input.figures)
    out = Path(smk.output[0])
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".part")
    tmp.write_text(text)
    tmp.replace(out)
    log.info("wrote %s (%d bytes)", out, len(text))


if __name__ == "__main__":   # as a Snakemake job
    main(snakemake)  # noqa: F821
