# Stability study of the SPH scheme: the same one-parameter sweeps on the Poiseuille channel
# and on the cylinder cell.


STAB = config["stability"]
# one job per swept parameter, each on one thread: the scenes are small (20-32 particles
# across), where two 1-thread runs side by side do more than one on two threads, and a job
# fits beside a 1-thread FEM job; each kind's explicit time-step sweep where the viscous
# limit sets dt (the channel at 80 across, a square-array cell) is its own job
CHANNEL_SWEEPS = list(STAB["sweeps"]) + ["viscous_check"]
CYLINDER_SWEEPS = list(STAB["cylinder"]["sweeps"]) + ["viscous_check"]


rule stability_switched_jit:
    # one compile per scene kind, on one thread beside the other one-thread jobs: side by
    # side, the switched sweeps would each compile it; after the study's variants are
    # cached, it compiles only what the switched terms add
    input:
        script=workflow.source_path("../scripts/sph_jit.py"),
        jit=SPH_JIT,
    output:
        "results/stability/{kind}_switched_jit.json",
    log:
        "results/logs/stability/{kind}_switched_jit.log",
    benchmark:
        "results/benchmarks/stability/{kind}_switched_jit.tsv"
    wildcard_constraints:
        kind="channel|cylinder",
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    params:
        schemes=lambda w: [
            (
                f"{STUDY_SCHEME}_{w.kind}_switched",
                {
                    **sph_scheme(
                        STUDY_SCHEME, "channel" if w.kind == "channel" else "cell"
                    ),
                    "compiled_terms": "all",
                },
                "channel" if w.kind == "channel" else "cell",
            )
        ],
        fluid=config["fluid"],
        code=SPH_CORE,
    script:
        "../scripts/sph_jit.py"


rule stability_channel_sweep:
    input:
        script=workflow.source_path("../scripts/stability_channel.py"),
        jit=SPH_JIT,
        # the sweeps that switch a term share one compiled variant (rule
        # stability_switched_jit: every term in, those off at zero strength)
        switched_jit=lambda w: (
            ["results/stability/channel_switched_jit.json"]
            if w.parameter in SWITCHED_TERMS
            else []
        ),
    output:
        "results/stability/channel/{parameter}.json",
    log:
        "results/logs/stability/channel/{parameter}.log",
    benchmark:
        "results/benchmarks/stability/channel/{parameter}.tsv"
    wildcard_constraints:
        parameter="|".join(CHANNEL_SWEEPS),
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    params:
        # only what this sweep runs: editing another sweep's values reruns that one alone
        stability={
            k: STAB[k] for k in ("resolution", "end_time", "error_bound", "seed")
        },
        values=lambda w: (
            STAB[w.parameter]
            if w.parameter == "viscous_check"
            else STAB["sweeps"][w.parameter]
        ),
        fluid=config["fluid"],
        # the viscous check measures the explicit step's viscous bound, which the scenes
        # that run explicitly (those whose step another limit sets) rely on
        sph=lambda w: (
            study_config.with_explicit_viscosity(sph_scheme(STUDY_SCHEME, "channel"))
            if w.parameter == "viscous_check"
            else sph_scheme(STUDY_SCHEME, "channel")
        ),
        # the steady test that ends a run once its verdict is known
        steady={k: config["run_control"][k] for k in STEADY_KEYS},
        width=VAL["width"],
        body_force=VAL["poiseuille"]["body_force"],
        code=sph_code("stability.py", "sweeps.py"),
    script:
        "../scripts/stability_channel.py"


rule stability_channel:
    input:
        script=workflow.source_path("../scripts/stability_collect.py"),
        sweeps=expand(
            "results/stability/channel/{parameter}.json", parameter=CHANNEL_SWEEPS
        ),
    output:
        record="results/stability/channel.json",
        table="results/stability/channel.csv",
    log:
        "results/logs/stability/channel.log",
    conda:
        "../envs/study.yaml"
    params:
        settings={k: v for k, v in STAB.items() if k != "cylinder"},
    script:
        "../scripts/stability_collect.py"


rule stability_figure:
    input:
        script=workflow.source_path("../scripts/stability_figure.py"),
        table="results/stability/channel.csv",
    output:
        png=report(
            "results/figures/stability_channel.png",
            caption="../report/stability_channel.rst",
            category="Stability",
        ),
        svg="results/figures/stability_channel.svg",
    log:
        "results/logs/stability/figure.log",
    conda:
        "../envs/study.yaml"
    script:
        "../scripts/stability_figure.py"


rule stability_cell_sweep:
    input:
        script=workflow.source_path("../scripts/stability_cell.py"),
        jit=SPH_JIT,
        # the sweeps that switch a term share one compiled variant (rule
        # stability_switched_jit: every term in, those off at zero strength)
        switched_jit=lambda w: (
            ["results/stability/cylinder_switched_jit.json"]
            if w.parameter in SWITCHED_TERMS
            else []
        ),
        # the sweeps compare with the cylinder cell's FEM; the viscous check's cell is a
        # point of the FEM's square-array sweep
        fem=lambda w: (
            [] if w.parameter == "viscous_check" else ["results/fem/cylinder/fem.json"]
        ),
        array_fem=lambda w: (
            ["results/fem/square_array.json"] if w.parameter == "viscous_check" else []
        ),
    output:
        "results/stability/cylinder/{parameter}.json",
    log:
        "results/logs/stability/cylinder/{parameter}.log",
    benchmark:
        "results/benchmarks/stability/cylinder/{parameter}.tsv"
    wildcard_constraints:
        parameter="|".join(CYLINDER_SWEEPS),
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    params:
        stability={
            k: v
            for k, v in STAB["cylinder"].items()
            if k not in ("sweeps", "viscous_check")
        },
        values=lambda w: (
            STAB["cylinder"]["viscous_check"]
            if w.parameter == "viscous_check"
            else STAB["cylinder"]["sweeps"][w.parameter]
        ),
        seed=STAB["seed"],
        geometry=job_params.cell_geometry(config, "cylinder"),
        body_force=config["cells"]["body_force"],
        fluid=config["fluid"],
        # the viscous check measures the explicit step's viscous bound beside solid
        # particles (sph.time_step.viscous_solid), which the explicit porous runs rely on
        sph=lambda w: (
            study_config.with_explicit_viscosity(sph_scheme(STUDY_SCHEME))
            if w.parameter == "viscous_check"
            else sph_scheme(STUDY_SCHEME)
        ),
        # the cells' steady test, which ends a run once its verdict is known
        steady={
            k: {**config["run_control"], **config["cells"]["sph"]["run_control"]}[k]
            for k in STEADY_KEYS
        },
        code=sph_code("stability.py", "sweeps.py", "array_sweep.py", "geometry.py"),
    script:
        "../scripts/stability_cell.py"


rule stability_cell:
    input:
        script=workflow.source_path("../scripts/stability_collect.py"),
        fem="results/fem/cylinder/fem.json",
        sweeps=expand(
            "results/stability/cylinder/{parameter}.json", parameter=CYLINDER_SWEEPS
        ),
    output:
        record="results/stability/cylinder.json",
        table="results/stability/cylinder.csv",
    log:
        "results/logs/stability/cylinder.log",
    conda:
        "../envs/study.yaml"
    params:
        settings=STAB["cylinder"],
    script:
        "../scripts/stability_collect.py"


rule stability_cell_figure:
    input:
        script=workflow.source_path("../scripts/stability_figure.py"),
        table="results/stability/cylinder.csv",
    output:
        png=report(
            "results/figures/stability_cylinder.png",
            caption="../report/stability_cylinder.rst",
            category="Stability",
        ),
        svg="results/figures/stability_cylinder.svg",
    log:
        "results/logs/stability/cylinder_figure.log",
    conda:
        "../envs/study.yaml"
    params:
        title="Stability of the SPH scheme, cylinder cell (each parameter varied alone)",
        ylabel="|k_SPH / k_FEM - 1| [-]",
    script:
        "../scripts/stability_figure.py"


rule stability_long_run:
    input:
        script=workflow.source_path("../scripts/stability_long_run.py"),
        channel="results/stability/channel.json",
        cylinder="results/stability/cylinder.json",
    output:
        png=report(
            "results/figures/stability_long_run.png",
            caption="../report/stability_long_run.rst",
            category="Stability",
        ),
        svg="results/figures/stability_long_run.svg",
    log:
        "results/logs/stability/long_run_figure.log",
    conda:
        "../envs/study.yaml"
    script:
        "../scripts/stability_long_run.py"


rule stability_region:
    input:
        script=workflow.source_path("../scripts/stability_region.py"),
        channel="results/stability/channel.json",
        cylinder="results/stability/cylinder.json",
        image=str((PROJECT_ROOT / MED["berea"]["image"]).resolve()),
        # the square-array sweep's points take their velocity scale from this FEM
        array_fem="results/fem/square_array.json",
    output:
        "results/stability/region.json",
    log:
        "results/logs/stability/region.log",
    benchmark:
        "results/benchmarks/stability/region.tsv"
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=5,
    params:
        # the default scenes are every stage's: their settings are what is checked
        config={
            k: config[k]
            for k in (
                "fluid",
                "sph",
                "schemes",
                "study_scheme",
                "channel_overrides",
                "run_control",
                "validation",
                "cells",
                "media",
                "stability",
            )
        },
        code=sph_code(
            "stability.py",
            "region.py",
            "geometry.py",
            "pore_space.py",
            "media.py",
            "config.py",
        ),
    script:
        "../scripts/stability_region.py"


rule stability:
    input:
        "results/stability/region.json",
        "results/figures/stability_long_run.png",
        "results/stability/channel.json",
        "results/figures/stability_channel.png",
        "results/stability/cylinder.json",
        "results/figures/stability_cylinder.png",
