"""Snakemake job: the stable region measured by the sweeps, in dimensionless numbers, per
scene kind (channel: the channel sweeps; porous: the cylinder-cell sweeps and the
square-array viscous check), and where every default scene of the study (the square-array
sweep's points included) sits inside the region of its kind."""

from porescale import io, jobs
from porescale.config import scheme
from porescale.region import check_defaults, criteria_of_kind, stable_region

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p = smk.params
# each kind's time-step factors from the scheme its scenes run (a channel's overrides apply)
regions = {kind: stable_region(io.read_json(path)["entries"],
                               criteria_of_kind(kind, scheme(p.config, p.config["study_scheme"],
                                                             scene)))
           for kind, scene, path in (("channel", "channel", smk.input.channel),
                                     ("porous", "cell", smk.input.cylinder))}
margin = p.config["stability"]["required_margin"]
recorded = p.config["stability"]["measured_region"]
config = dict(p.config)
# the Berea image as the rule resolved it (the configured path is relative to the project)
config["media"] = dict(config["media"], berea=dict(config["media"]["berea"],
                                                   image=smk.input.image))
# the square-array sweep's points run with the Stokes FEM's peak speed as velocity scale
defaults = check_defaults(config, regions, margin, io.read_json(smk.input.array_fem))
for d in defaults:
    log.info("%s (%s): %s", d["scene"], d["kind"], ", ".join(
        f"{k} {v:.3g} (margin {d['margins'].get(k, float('nan')):.2f})"
        for k, v in d["numbers"].items()))
# the configured region (what the tests check the defaults against) must not claim more
# than this study measured
confirmed = {kind: {k: regions[kind][k]["stable_up_to"] is not None
                    and v <= regions[kind][k]["stable_up_to"] * (1 + 1e-9)
                    for k, v in numbers.items()}
             for kind, numbers in recorded.items()}
for kind, numbers in confirmed.items():
    for k, ok in numbers.items():
        if not ok:
            log.warning("stability.measured_region.%s.%s = %g is not confirmed by these "
                        "sweeps (stable up to %s)", kind, k, recorded[kind][k],
                        regions[kind][k]["stable_up_to"])
io.write_json(smk.output[0], {"regions": regions, "required_margin": margin,
                              "recorded_region": recorded,
                              "recorded_region_confirmed": confirmed,
                              "defaults": defaults,
                              "all_defaults_inside": all(d["inside"] for d in defaults),
                              "all_margins_met": all(d["margin_met"] for d in defaults)})
