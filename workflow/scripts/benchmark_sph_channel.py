"""Snakemake job: the SPH channel benchmark (porescale.benchmark) with the study's settings."""

from porescale import io, jobs
from porescale.benchmark import run_benchmark

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p = smk.params


class _LogLines:
    def write(self, text):
        if text.strip():
            log.info(text.rstrip())

    def flush(self):
        pass


out = run_benchmark(p.bench["resolutions"], p.bench["threads"], p.bench["steps"], p.width,
                    p.fluid, p.sph, p.body_force, out=_LogLines())
io.write_json(smk.output[0], out)
