# Channel validation (paper section 2): Poiseuille and Couette start-up vs series solutions.

VAL = config["validation"]


rule sph_channel:
    input:
        script=workflow.source_path("../scripts/sph_channel.py"),
        jit=SPH_JIT,
    output:
        record="results/validation/{flow}_{scheme}_n{resolution}.json",
        profiles="results/validation/{flow}_{scheme}_n{resolution}_profiles.csv",
        history="results/validation/{flow}_{scheme}_n{resolution}_history.csv",
    log:
        "results/logs/validation/{flow}_{scheme}_n{resolution}.log",
    benchmark:
        "results/benchmarks/validation/{flow}_{scheme}_n{resolution}.tsv"
    conda:
        "../envs/study.yaml"
    threads: 2
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        fluid=config["fluid"],
        sph=lambda w: sph_scheme(w.scheme, "channel"),
        scheme_differences=lambda w: study_config.scheme_differences(
            config, w.scheme, "channel"
        ),
        run_control=config["run_control"],
        flow_params=lambda w: VAL[w.flow],
        width=VAL["width"],
        output_times=VAL["output_times"],
        series_terms=VAL["series_terms"],
        code=sph_code("validation.py"),
    script:
        "../scripts/sph_channel.py"


rule validation_convergence:
    input:
        script=workflow.source_path("../scripts/validation_convergence.py"),
        records=expand(
            "results/validation/{{flow}}_{scheme}_n{resolution}.json",
            scheme=STUDY_SCHEME,
            resolution=VAL["convergence_resolutions"],
        ),
    output:
        "results/validation/{flow}_convergence.json",
    log:
        "results/logs/validation/{flow}_convergence.log",
    conda:
        "../envs/study.yaml"
    script:
        "../scripts/validation_convergence.py"


rule validation_figure:
    input:
        script=workflow.source_path("../scripts/validation_figure.py"),
        profiles=expand(
            "results/validation/{{flow}}_{scheme}_n{resolution}_profiles.csv",
            scheme=[STUDY_SCHEME, "paper"],
            resolution=VAL["resolution"],
        ),
        records=expand(
            "results/validation/{{flow}}_{scheme}_n{resolution}.json",
            scheme=[STUDY_SCHEME, "paper"],
            resolution=VAL["resolution"],
        ),
    output:
        png=report(
            "results/figures/{flow}_profiles.png",
            caption="../report/validation_profiles.rst",
            category="Channel validation",
        ),
        svg="results/figures/{flow}_profiles.svg",
    log:
        "results/logs/validation/{flow}_figure.log",
    conda:
        "../envs/study.yaml"
    params:
        schemes=[STUDY_SCHEME, "paper"],
    script:
        "../scripts/validation_figure.py"


rule convergence_figure:
    input:
        script=workflow.source_path("../scripts/convergence_figure.py"),
        convergence=expand("results/validation/{flow}_convergence.json", flow=FLOWS),
    output:
        png=report(
            "results/figures/channel_convergence.png",
            caption="../report/channel_convergence.rst",
            category="Channel validation",
        ),
        svg="results/figures/channel_convergence.svg",
    log:
        "results/logs/validation/convergence_figure.log",
    conda:
        "../envs/study.yaml"
    script:
        "../scripts/convergence_figure.py"


rule validation:
    input:
        expand("results/figures/{flow}_profiles.png", flow=FLOWS),
        "results/figures/channel_convergence.png",
