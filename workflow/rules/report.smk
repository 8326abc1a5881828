# results/summary.json (../shared/SUMMARY.md) and the self-contained HTML report.

VALIDATION_ENTRIES = {
    "poiseuille": ("poiseuille", STUDY_SCHEME),
    "couette": ("couette", STUDY_SCHEME),
    "poiseuille_paper": ("poiseuille", "paper"),
    "couette_paper": ("couette", "paper"),
}

# The study's jobs, timed in results/summary.json (study) from their logs and benchmark
# files (porescale.summary.job_records): every rule with a log, its stage the rules file
# that defines it (workflow/rules/<stage>.smk; sph.smk's one job is the JIT compile). The
# summary and the report run after the stages; the peer comparison (target benchmark_peers)
# is not part of the default run.
STAGE_NAMES = {"sph": "jit"}
NOT_TIMED = {
    "summary",
    "report",
    "peer_env_pysph",
    "benchmark_peers_pysph",
    "peers_figure",
}
# every figure of the report; the summary waits for them too, so that every job it times
# has finished
FIGURES = [
    *rules.validation.input,
    *rules.fem_figures.output,
    *rules.cells_figure.output,
    rules.compare_square_array_sph.output.figure,
    rules.compare_square_array_sph.output.figure_svg,
    *rules.media_figure.output,
    rules.medium_berea.output.figure,
    rules.medium_random.output.figure,
    *rules.runtime_vs_error.output,
    *rules.stability_figure.output,
    *rules.stability_cell_figure.output,
    *rules.stability_long_run.output,
    *[
        f"results/figures/sample_{name}{kind}.{ext}"
        for name in SAMPLES
        for kind in ("", "_geometry")
        for ext in ("png", "svg")
    ],
]
STUDY_JOBS = [
    {
        "rule": r.name,
        "stage": STAGE_NAMES.get(Path(r.snakefile).stem, Path(r.snakefile).stem),
        "log": r.log[0].regex().pattern,
        "benchmark": str(r.benchmark) if r.benchmark else None,
    }
    for r in workflow.rules
    if r.log and r.name not in NOT_TIMED
]


rule summary:
    input:
        script=workflow.source_path("../scripts/summary.py"),
        validation=[
            validation_record(flow, scheme, VAL["resolution"])
            for flow, scheme in VALIDATION_ENTRIES.values()
        ],
        convergence=expand("results/validation/{flow}_convergence.json", flow=FLOWS),
        sph_benchmark="results/benchmark/sph_channel.json",
        cells=expand("results/cells/{cell}.json", cell=CELLS),
        square_array_sph="results/cells/square_array_sph.json",
        # every rung, once target sph_sweep has built it
        square_array_sph_full=lambda w: [
            p
            for p in ["results/cells/square_array_sph_full.json"]
            if os.path.exists(p)
        ],
        media=expand("results/media/{medium}.json", medium=MEDIA),
        samples=expand("results/samples/{sample}.json", sample=SAMPLES),
        fem_channel="results/fem/channel_check.json",
        fem_square_array="results/fem/square_array.json",
        runtime_vs_error="results/benchmark/runtime_vs_error.csv",
        stability="results/stability/channel.json",
        stability_cylinder="results/stability/cylinder.json",
        stability_region="results/stability/region.json",
        sph_jit=SPH_JIT,
        figures=FIGURES,
    output:
        "results/summary.json",
    log:
        "results/logs/summary.log",
    conda:
        "../envs/study.yaml"
    params:
        entries=list(VALIDATION_ENTRIES),
        media=MEDIA,
        samples=list(SAMPLES),
        jobs=STUDY_JOBS,
        # the code that builds the summary, so that editing it rebuilds the summary
        code=source_fingerprint(
            Path(workflow.basedir) / "porescale",
            only=("summary.py", "io.py", "jobs.py"),
        ),
    script:
        "../scripts/summary.py"


rule report:
    input:
        script=workflow.source_path("../scripts/report.py"),
        summary="results/summary.json",
        figures=FIGURES,
        # the sweep at every rung, once target sph_sweep has built it
        figures_full=lambda w: [
            p
            for p in ["results/figures/square_array_sph_full.png"]
            if os.path.exists(p)
        ],
    output:
        "results/report/index.html",
    log:
        "results/logs/report.log",
    conda:
        "../envs/study.yaml"
    params:
        # the effective configuration (defaults merged with any --configfile), shown in full
        config=config,
        # the code that writes the page, so that editing it rebuilds the report
        code=source_fingerprint(
            Path(workflow.basedir) / "porescale", only=("report.py", "config.py")
        ),
    script:
        "../scripts/report.py"
