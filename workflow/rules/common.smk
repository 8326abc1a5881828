import os
import sys
from pathlib import Path

from porescale import params as job_params
from porescale.config import STEADY_KEYS, SWITCHED_TERMS

# Validate the configuration once, before any job is scheduled.
study_config.validate(config)

SCHEMES = list(config["schemes"])
STUDY_SCHEME = config["study_scheme"]
FLOWS = ["poiseuille", "couette"]


wildcard_constraints:
    flow="|".join(FLOWS),
    scheme="|".join(SCHEMES),
    resolution=r"\d+",


def sph_scheme(name, scene="cell"):
    """The sph section of scheme `name` as a scene runs it (see porescale.config.scheme)."""
    return study_config.scheme(config, name, scene)


def validation_record(flow, scheme, resolution):
    return f"results/validation/{flow}_{scheme}_n{resolution}.json"


# shell rules call the interpreter that runs Snakemake, i.e. the project's environment
PYTHON = sys.executable

# code versions: a job's params include the fingerprint of the package it runs, so editing
# solver code reruns the jobs that use it (Snakemake itself tracks only the job's script)
from porescale.jobs import source_fingerprint

# the solver; the study drivers (porescale modules) are added only to the jobs that run
# them, so editing the stability study does not rerun the validation
SPH_CORE = source_fingerprint(Path(workflow.basedir) / "sphcore")


def sph_code(*drivers):
    """Code version of an SPH job: the solver's and its study drivers' (porescale files)."""
    if not drivers:
        return SPH_CORE
    return SPH_CORE + source_fingerprint(
        Path(workflow.basedir) / "porescale", only=drivers
    )


SPH_CODE = sph_code("averaging.py")


SMOOTHING_CHECK = job_params.smoothing_check(config)


def smoothing_check_runs(cell):
    """The records of a cell's runs at the larger smoothing length (none for other cells)."""
    if cell not in SMOOTHING_CHECK["cells"]:
        return []
    return [
        f"results/sph/cells/{cell}_n{n}_h{SMOOTHING_CHECK['smoothing_length_ratio']:g}.json"
        for n in SMOOTHING_CHECK["resolutions"]
    ]


def sph_medium_geometry(wildcards):
    """The medium an SPH run is on: the SPH raster's, or at a finer lattice (the resolution
    check) for the Berea model the smoothed field thresholded on that raster (the FEM
    reference is the smooth iso-line either way), for the random medium the same discs.
    """
    if wildcards.medium == "berea" and "resolution" in wildcards.keys():
        return f"results/media/berea/geometry_n{wildcards.resolution}.npz"
    return f"results/media/{wildcards.medium}/geometry.npz"


ARRAY_SPH = config["cells"]["square_array_sph"]


def array_records(resolutions):
    """The SPH records of every sweep point at these resolutions."""
    return expand(
        "results/sph/square_array/c{fraction}_n{resolution}.json",
        fraction=[f"{c:g}" for c in ARRAY_SPH["solid_fractions"]],
        resolution=resolutions,
    )


# the user's samples (config samples:, workflow/rules/samples.smk), each entry with the
# sample_defaults it does not set itself
from porescale import samples as sample_setup

SAMPLES = {
    e["name"]: sample_setup.entry_settings(e, config["sample_defaults"])
    for e in config["samples"]
}
SAMPLE_CODE = source_fingerprint(
    Path(workflow.basedir) / "porescale",
    only=("samples.py", "pore_space.py", "media.py", "media_jobs.py", "geometry.py"),
)


def sample_sph_records(name):
    """The SPH records of a sample: the Darcy sweep at its first resolution, the other
    resolutions at its first body force."""
    entry = SAMPLES[name]
    first, *others = entry["sph_resolutions"]
    forces = [f"{b:g}" for b in entry["body_forces"]]
    runs = [(first, b) for b in forces] + [(n, forces[0]) for n in others]
    return [f"results/samples/{name}/sph_n{n}_b{b}.json" for n, b in runs]


def sample_outputs(name):
    """Everything a sample's target builds."""
    return [
        f"results/samples/{name}.json",
        f"results/samples/{name}/report.html",
        f"results/figures/sample_{name}.png",
        f"results/figures/sample_{name}_geometry.png",
    ]
