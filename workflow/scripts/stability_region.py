"""Snakemake job: the stable region measured by the sweeps, in dimensionless numbers, and
where every default scene of the study sits inside it."""

from porescale import io, jobs
from porescale.region import check_defaults, stable_region

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p = smk.params
entries = [e for path in (smk.input.channel, smk.input.cylinder)
           for e in io.read_json(path)["entries"]]
ts = p.config["sph"]["time_step"]
region = stable_region(entries, {"courant": ts["cfl"], "fourier": ts["viscous"],
                                 "force_number": ts["force"]})
margin = p.config["stability"]["required_margin"]
recorded = p.config["stability"]["measured_region"]
config = dict(p.config)
# the Berea image as the rule resolved it (the configured path is relative to the project)
config["media"] = dict(config["media"], berea=dict(config["media"]["berea"],
                                                   image=smk.input.image))
defaults = check_defaults(config, region, margin)
for d in defaults:
    log.info("%s: %s", d["scene"], ", ".join(
        f"{k} {v:.3g} (margin {d['margins'].get(k, float('nan')):.2f})"
        for k, v in d["numbers"].items()))
# the configured region (what the tests check the defaults against) must not claim more
# than this study measured
confirmed = {k: region[k]["stable_up_to"] is not None and v <= region[k]["stable_up_to"]
             * (1 + 1e-9) for k, v in recorded.items()}
for k, ok in confirmed.items():
    if not ok:
        log.warning("stability.measured_region.%s = %g is not confirmed by these sweeps "
                    "(stable up to %s)", k, recorded[k], region[k]["stable_up_to"])
io.write_json(smk.output[0], {"region": region, "required_margin": margin,
                              "recorded_region": recorded,
                              "recorded_region_confirmed": confirmed,
                              "defaults": defaults,
                              "all_defaults_inside": all(d["inside"] for d in defaults),
                              "all_margins_met": all(d["margin_met"] for d in defaults)})
