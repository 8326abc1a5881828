"""Snakemake job: gather per-job results into results/summary.json (../shared/SUMMARY.md)."""

from porescale import io, jobs, summary

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
data = summary.build({name: getattr(smk.input, name) for name in smk.input.keys()},
                     smk.params.entries,
                     smk.params.media, smk.params.jobs,
                     samples=smk.params.samples)
io.write_json(smk.output[0], data)
study = data["study"]
log.info("wrote %s; study: %.0f s wall, %d jobs", smk.output[0], study.get("wall_s", 0.0),
         len(study.get("jobs", [])))
