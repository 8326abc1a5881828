# Speed of the SPH channel solver (issue 2's benchmark command, run as a job). threads: 2
# takes the whole 2-core machine, so no other job runs beside it and disturbs the timing.


rule benchmark_sph_channel:
    input:
        script=workflow.source_path("../scripts/benchmark_sph_channel.py"),
        jit=SPH_JIT,
    output:
        "results/benchmark/sph_channel.json",
    log:
        "results/logs/benchmark/sph_channel.log",
    benchmark:
        "results/benchmarks/benchmark/sph_channel.tsv"
    conda:
        "../envs/study.yaml"
    threads: 2
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        bench=config["benchmark"],
        width=VAL["width"],
        fluid=config["fluid"],
        # the explicit viscous step: a machine-speed reading comparable across versions
        sph=study_config.with_explicit_viscosity(sph_scheme(STUDY_SCHEME, "channel")),
        body_force=VAL["poiseuille"]["body_force"],
        code=sph_code("benchmark.py"),
    script:
        "../scripts/benchmark_sph_channel.py"


use rule sph_channel as sph_channel_fixed_steps with:
    # the paper's own settings: fixed dt (paper scheme) and a fixed number of steps
    output:
        record="results/benchmark/{flow}_{scheme}_n{resolution}_fixed_steps.json",
        profiles="results/benchmark/{flow}_{scheme}_n{resolution}_fixed_steps_profiles.csv",
        history="results/benchmark/{flow}_{scheme}_n{resolution}_fixed_steps_history.csv",
    log:
        "results/logs/benchmark/{flow}_{scheme}_n{resolution}_fixed_steps.log",
    benchmark:
        "results/benchmarks/benchmark/{flow}_{scheme}_n{resolution}_fixed_steps.tsv"
    params:
        run_control=dict(
            config["run_control"],
            stop="steps",
            steps=config["benchmark"]["paper_steps"],
        ),


# a previous study's table, drawn beside this study's points (none: no input)
PREVIOUS_STUDY = (
    [str(Path(workflow.basedir) / config["benchmark"]["previous_study"]["table"])]
    if config["benchmark"]["previous_study"]["table"]
    else []
)


rule runtime_vs_error:
    input:
        script=workflow.source_path("../scripts/runtime_vs_error.py"),
        convergence=expand("results/validation/{flow}_convergence.json", flow=FLOWS),
        fixed_steps=expand(
            "results/benchmark/{flow}_paper_n{resolution}_fixed_steps.json",
            flow=FLOWS,
            resolution=VAL["resolution"],
        ),
        fem_channel="results/fem/channel_check.json",
        fem_ladders=expand("results/fem/{cell}/convergence.csv", cell=CELLS),
        sph_cells=expand("results/cells/{cell}.csv", cell=CELLS),
        previous=PREVIOUS_STUDY,
    output:
        table="results/benchmark/runtime_vs_error.csv",
        png=report(
            "results/figures/runtime_vs_error.png",
            caption="../report/runtime_vs_error.rst",
            category="Run time against error",
        ),
        svg="results/figures/runtime_vs_error.svg",
    log:
        "results/logs/benchmark/runtime_vs_error.log",
    conda:
        "../envs/study.yaml"
    params:
        flows=FLOWS,
        cells=CELLS,
        previous_label=config["benchmark"]["previous_study"]["label"],
    script:
        "../scripts/runtime_vs_error.py"


rule benchmark:
    input:
        "results/benchmark/sph_channel.json",
        "results/benchmark/runtime_vs_error.csv",
        "results/figures/runtime_vs_error.png",


# Peer comparison (not part of the default target or of CI): PySPH from PyPI in its own
# environment, then both codes on the same channel in one job.
rule peer_env_pysph:
    output:
        ".peers/pysph-{version}/ready.json",
    log:
        "results/logs/peers/pysph_env_{version}.log",
    conda:
        "../envs/pysph.yaml"
    threads: 2
    resources:
        mem_mb=2000,
        runtime=20,
    shell:
        "(python3 -m venv .peers/pysph-{wildcards.version} && "
        ".peers/pysph-{wildcards.version}/bin/pip install --upgrade pip && "
        ".peers/pysph-{wildcards.version}/bin/pip install 'pysph=={wildcards.version}' && "
        ".peers/pysph-{wildcards.version}/bin/python -c "
        "'import json, sys, numpy, pysph; json.dump(dict(pysph=pysph.__version__, "
        'numpy=numpy.__version__, python=sys.version.split()[0]), open(sys.argv[1], "w"))\' '
        "{output}) > {log} 2>&1"


rule benchmark_peers_pysph:
    input:
        script=workflow.source_path("../scripts/benchmark_peers.py"),
        driver=workflow.source_path("../scripts/peers/pysph_poiseuille.py"),
        env=".peers/pysph-{0}/ready.json".format(
            config["benchmark"]["peers"]["pysph_version"]
        ),
    output:
        record="results/peers/pysph_poiseuille.json",
    log:
        "results/logs/peers/pysph_poiseuille.log",
    benchmark:
        "results/benchmarks/peers/pysph_poiseuille.tsv"
    conda:
        "../envs/study.yaml"
    threads: 2
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        peer=config["benchmark"]["peers"],
        width=VAL["width"],
        fluid=config["fluid"],
        sph=sph_scheme(STUDY_SCHEME, "channel"),
        body_force=VAL["poiseuille"]["body_force"],
        code=sph_code("benchmark.py"),
    script:
        "../scripts/benchmark_peers.py"


rule peers_figure:
    input:
        script=workflow.source_path("../scripts/peers_figure.py"),
        record="results/peers/pysph_poiseuille.json",
    output:
        png=report(
            "results/figures/peers_pysph.png",
            caption="../report/peers_pysph.rst",
            category="Benchmark",
        ),
        svg="results/figures/peers_pysph.svg",
    log:
        "results/logs/peers/figure.log",
    conda:
        "../envs/study.yaml"
    script:
        "../scripts/peers_figure.py"


rule benchmark_peers:
    input:
        rules.peers_figure.output,
