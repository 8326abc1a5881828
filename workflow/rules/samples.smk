# The user's own samples (config samples:, porescale.samples): geometry and its checks, the
# FEM ladder with inertia beside it, the SPH Darcy sweep and resolution check, the
# comparison, its figures and a report page per sample. Target `samples` builds all of
# them, `sample_NAME` one.


wildcard_constraints:
    sample="|".join(SAMPLES) if SAMPLES else r"[a-z][a-z0-9_]*",


rule sample_geometry:
    input:
        script=workflow.source_path("../scripts/sample_geometry.py"),
        image=lambda w: (
            str((PROJECT_ROOT / SAMPLES[w.sample]["image"]).resolve())
            if "image" in SAMPLES[w.sample]
            else []
        ),
    output:
        record="results/samples/{sample}/geometry.json",
        cells="results/samples/{sample}/cells.npz",
        figure=report(
            "results/figures/sample_{sample}_geometry.png",
            caption="../report/sample_geometry.rst",
            category="Your samples",
        ),
        figure_svg="results/figures/sample_{sample}_geometry.svg",
    log:
        "results/logs/samples/{sample}_geometry.log",
    benchmark:
        "results/benchmarks/samples/{sample}_geometry.tsv"
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        entry=lambda w: SAMPLES[w.sample],
        fem=MED["fem"],
        root=str(PROJECT_ROOT),
        code=SAMPLE_CODE,
    script:
        "../scripts/sample_geometry.py"


rule fem_sample:
    input:
        script=workflow.source_path("../scripts/fem_sample.py"),
        geometry="results/samples/{sample}/geometry.json",
        cells="results/samples/{sample}/cells.npz",
    output:
        record="results/samples/{sample}/fem.json",
    log:
        "results/logs/samples/{sample}_fem.log",
    benchmark:
        "results/benchmarks/samples/{sample}_fem.tsv"
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        # the estimate of the geometry check (porescale.samples.memory_estimate) decides
        # whether the sample runs at all; this is the request of a typical one
        mem_mb=5000,
        runtime=60,
    params:
        entry=lambda w: SAMPLES[w.sample],
        fem=MED["fem"],
        order=config["fem"]["order"],
        fluid=config["fluid"],
        navier_stokes=config["fem"]["navier_stokes"],
        code=FEM_CODE + SAMPLE_CODE,
    script:
        "../scripts/fem_sample.py"


rule sph_sample:
    input:
        script=workflow.source_path("../scripts/sph_sample.py"),
        jit=SPH_JIT,
        cells="results/samples/{sample}/cells.npz",
        # the Reynolds check of the body forces comes with the Stokes FEM
        fem="results/samples/{sample}/fem.json",
    output:
        record="results/samples/{sample}/sph_n{resolution}_b{force}.json",
        history="results/samples/{sample}/sph_n{resolution}_b{force}_history.csv",
        particles="results/samples/{sample}/sph_n{resolution}_b{force}_particles.npz",
    log:
        "results/logs/samples/{sample}_sph_n{resolution}_b{force}.log",
    benchmark:
        "results/benchmarks/samples/{sample}_sph_n{resolution}_b{force}.tsv"
    conda:
        "../envs/study.yaml"
    threads: 2
    resources:
        mem_mb=3000,
        runtime=120,
    params:
        fluid=config["fluid"],
        sph=sph_scheme(STUDY_SCHEME),
        scheme_name=STUDY_SCHEME,
        run_control=job_params.run_control_with(config, MED["run_control"]),
        averaging=job_params.averaging(MED),
        code=SPH_CODE,
    script:
        "../scripts/sph_sample.py"


rule sample_compare:
    input:
        script=workflow.source_path("../scripts/sample_compare.py"),
        geometry="results/samples/{sample}/geometry.json",
        fem="results/samples/{sample}/fem.json",
        sph=lambda w: sample_sph_records(w.sample),
    output:
        record="results/samples/{sample}.json",
        table="results/samples/{sample}_darcy.csv",
    log:
        "results/logs/samples/{sample}_compare.log",
    conda:
        "../envs/study.yaml"
    params:
        fluid=config["fluid"],
        code=SAMPLE_CODE,
    script:
        "../scripts/sample_compare.py"


rule sample_figure:
    input:
        script=workflow.source_path("../scripts/sample_figure.py"),
        record="results/samples/{sample}.json",
        particles=lambda w: sample_sph_records(w.sample)[0].replace(
            ".json", "_particles.npz"
        ),
    output:
        figure=report(
            "results/figures/sample_{sample}.png",
            caption="../report/sample.rst",
            category="Your samples",
        ),
        figure_svg="results/figures/sample_{sample}.svg",
    log:
        "results/logs/samples/{sample}_figure.log",
    conda:
        "../envs/study.yaml"
    script:
        "../scripts/sample_figure.py"


rule sample_report:
    input:
        script=workflow.source_path("../scripts/sample_report.py"),
        record="results/samples/{sample}.json",
        geometry="results/samples/{sample}/geometry.json",
        figures=[
            "results/figures/sample_{sample}_geometry.png",
            "results/figures/sample_{sample}.png",
        ],
    output:
        "results/samples/{sample}/report.html",
    log:
        "results/logs/samples/{sample}_report.log",
    conda:
        "../envs/study.yaml"
    params:
        code=source_fingerprint(
            Path(workflow.basedir) / "porescale", only=("report.py",)
        ),
    script:
        "../scripts/sample_report.py"


rule samples:
    input:
        [path for name in SAMPLES for path in sample_outputs(name)],


for _name in SAMPLES:

    rule:
        name:
            f"sample_{_name}"
        input:
            sample_outputs(_name),
