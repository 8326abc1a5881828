# results/summary.json (../shared/SUMMARY.md) and the self-contained HTML report.

VALIDATION_ENTRIES = {
    "poiseuille": ("poiseuille", STUDY_SCHEME),
    "couette": ("couette", STUDY_SCHEME),
    "poiseuille_paper": ("poiseuille", "paper"),
    "couette_paper": ("couette", "paper"),
}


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
        media=expand("results/media/{medium}.json", medium=MEDIA),
        fem_channel="results/fem/channel_check.json",
        fem_square_array="results/fem/square_array.json",
        runtime_vs_error="results/benchmark/runtime_vs_error.csv",
        stability="results/stability/channel.json",
        stability_cylinder="results/stability/cylinder.json",
        stability_region="results/stability/region.json",
        sph_jit=SPH_JIT,
    output:
        "results/summary.json",
    log:
        "results/logs/summary.log",
    conda:
        "../envs/study.yaml"
    params:
        entries=list(VALIDATION_ENTRIES),
        media=MEDIA,
    script:
        "../scripts/summary.py"


rule report:
    input:
        script=workflow.source_path("../scripts/report.py"),
        summary="results/summary.json",
        figures=[
            *rules.validation.input,
            *rules.fem_figures.output,
            *rules.cells_figure.output,
            *rules.media_figure.output,
            rules.medium_berea.output.figure,
            rules.medium_random.output.figure,
            *rules.runtime_vs_error.output,
            *rules.stability_figure.output,
            *rules.stability_cell_figure.output,
            *rules.stability_long_run.output,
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
    script:
        "../scripts/report.py"
