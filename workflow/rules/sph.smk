# Numba compilation of the SPH kernels, once, before any SPH job: the kernels are cached
# on disk (njit cache=True, next to the sources), so every later job only loads them, and
# this job's benchmark file is the study's JIT compile time, apart from every run time.


rule sph_jit:
    input:
        script=workflow.source_path("../scripts/sph_jit.py"),
    output:
        "results/sph/jit.json",
    log:
        "results/logs/sph/jit.log",
    benchmark:
        "results/benchmarks/sph/jit.tsv"
    # first of all jobs: it needs both cores, and every SPH job waits for it; started after
    # the one-thread FEM jobs it would wait for the longest of them with one core idle
    priority: 100
    conda:
        "../envs/study.yaml"
    # the variants compile side by side, one process each (sphcore.jitcache locks the cache)
    threads: 2
    resources:
        mem_mb=1500,
        runtime=10,
    params:
        # the variants the study's jobs run, the longest compile first: the study scheme in
        # the cells and media, every scheme in the channels (validation); the one variant
        # the stability sweeps' switched terms share compiles in rule stability_switched_jit
        schemes=[(f"{STUDY_SCHEME}_cell", sph_scheme(STUDY_SCHEME), "cell")]
        + [
            (f"{name}_channel", sph_scheme(name, "channel"), "channel")
            for name in SCHEMES
        ],
        fluid=config["fluid"],
        code=SPH_CORE,
    script:
        "../scripts/sph_jit.py"


SPH_JIT = "results/sph/jit.json"
