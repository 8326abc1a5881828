"""Snakemake job: compile (or load from the on-disk cache) the SPH kernels of every scheme
and scene kind the study runs, and record how long it took."""

from porescale import io, jobs
from sphcore.simulation import Scheme, jit_warmup

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
seconds, again = {}, 0.0
for name, sph, kind in smk.params.schemes:
    seconds[name] = jit_warmup(Scheme.from_config(smk.params.fluid, sph), scenes=(kind,))
    log.info("%s: JIT compile / cache load %.2f s", name, seconds[name])
for name, sph, kind in smk.params.schemes:
    again += jit_warmup(Scheme.from_config(smk.params.fluid, sph), scenes=(kind,))
log.info("all: %.2f s compiling, %.2f s to load them again from the cache",
         sum(seconds.values()), again)
io.write_json(smk.output[0], {"compile_s": sum(seconds.values()), "per_scheme_s": seconds,
                              "cache_load_s": again, "threads": threads})
