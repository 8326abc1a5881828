"""Snakemake job: one channel stability sweep (porescale.stability), one run per value of the
parameter named by the wildcard; `viscous_check` is the time-step sweep at the finer
resolution."""

from porescale import io, jobs
from sphcore.simulation import Scheme, jit_warmup
from porescale.stability import describe, run_case

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
p = smk.params
st = p.stability
parameter = smk.wildcards.parameter
# the unperturbed scheme; a sweep that switches a term compiles its own variant
compile_s = jit_warmup(Scheme.from_config(p.fluid, p.sph), scenes=("channel",))
log.info("JIT compile / cache load: %.2f s; %d threads", compile_s, threads)
entries = []
if parameter == "viscous_check":
    # the time-step sweep once more where the viscous limit sets dt (the finer channel), so
    # that the Fourier number rises while the Courant number stays low
    vc = p.values
    for value in vc["time_step_factor"]:
        e = run_case("time_step_factor", value, vc["resolution"], p.width, p.fluid, p.sph,
                     vc["end_time"], st["error_bound"], st["seed"], p.body_force,
                     case=f"poiseuille_n{vc['resolution']}")
        entries.append(e)
        log.info("viscous check, %d across: %s", vc["resolution"], describe(e, "L2 error"))
else:
    for value in p.values:
        e = run_case(parameter, value, st["resolution"], p.width, p.fluid, p.sph,
                     st["end_time"], st["error_bound"], st["seed"], p.body_force)
        entries.append(e)
        log.info("%s", describe(e, "L2 error"))
io.write_json(smk.output[0], {"parameter": parameter, "entries": entries,
                              "compile_s": compile_s, "threads": threads})
