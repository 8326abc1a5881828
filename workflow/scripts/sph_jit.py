"""Snakemake job: compile (or load from the on-disk cache) the SPH kernels of every scheme
and scene kind the study runs, the variants side by side on the job's threads, and record
how long it took."""

from porescale import io, jobs
from sphcore.simulation import Scheme, jit_warmup, jit_warmup_side_by_side

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
variants = {name: (Scheme.from_config(smk.params.fluid, sph), kind)
            for name, sph, kind in smk.params.schemes}
wall, seconds = jit_warmup_side_by_side(variants, processes=threads)
for name, spent in seconds.items():
    log.info("%s: JIT compile / cache load %.2f s in its process", name, spent)
again = sum(jit_warmup(scheme, scenes=(kind,)) for scheme, kind in variants.values())
log.info("all: %.2f s wall on %d processes (%.2f s summed over variants), %.2f s to load "
         "them again from the cache", wall, threads, sum(seconds.values()), again)
io.write_json(smk.output[0], {"compile_s": wall, "per_scheme_s": seconds,
                              "compile_summed_s": sum(seconds.values()),
                              "cache_load_s": again, "threads": threads})
