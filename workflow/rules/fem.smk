# FEM reference (femref): mesh-convergence ladder and chosen-level solution per regular cell,
# Navier-Stokes check, channel exactness check, and the square-array porosity sweep.

CELLS = ["square", "cylinder"]
FEM_CODE = source_fingerprint(Path(workflow.basedir) / "femref")


wildcard_constraints:
    cell="|".join(CELLS),


rule fem_cell:
    input:
        script=workflow.source_path("../scripts/fem_cell.py"),
    output:
        record="results/fem/{cell}/fem.json",
        convergence="results/fem/{cell}/convergence.csv",
        profiles="results/fem/{cell}/profiles.csv",
        mesh="results/fem/{cell}/mesh.msh",
        vtu="results/fem/{cell}/solution.vtu",
    log:
        "results/logs/fem/{cell}.log",
    benchmark:
        "results/benchmarks/fem/{cell}.tsv"
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=20,
    params:
        geometry=lambda w: job_params.cell_geometry(config, w.cell),
        body_force=config["cells"]["body_force"],
        profile_points=config["cells"]["profile_points"],
        fem=job_params.fem_settings(config),
        fluid=config["fluid"],
        code=FEM_CODE,
    script:
        "../scripts/fem_cell.py"


rule fem_channel_check:
    input:
        script=workflow.source_path("../scripts/fem_channel_check.py"),
    output:
        "results/fem/channel_check.json",
    log:
        "results/logs/fem/channel_check.log",
    benchmark:
        "results/benchmarks/fem/channel_check.tsv"
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        width=VAL["width"],
        fluid=config["fluid"],
        poiseuille=VAL["poiseuille"],
        couette=VAL["couette"],
        code=FEM_CODE,
    script:
        "../scripts/fem_channel_check.py"


rule fem_square_array:
    input:
        script=workflow.source_path("../scripts/fem_square_array.py"),
    output:
        table="results/fem/square_array.csv",
        record="results/fem/square_array.json",
    log:
        "results/logs/fem/square_array.log",
    benchmark:
        "results/benchmarks/fem/square_array.tsv"
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=20,
    params:
        sweep=config["fem"]["square_array"],
        fem=job_params.fem_settings(config),
        fluid=config["fluid"],
        cell_size=config["cells"]["size"],
        body_force=config["cells"]["body_force"],
        code=FEM_CODE,
    script:
        "../scripts/fem_square_array.py"


rule fem_figures:
    input:
        script=workflow.source_path("../scripts/fem_figures.py"),
        sweep="results/fem/square_array.csv",
        convergence=expand("results/fem/{cell}/convergence.csv", cell=CELLS),
        profiles=expand("results/fem/{cell}/profiles.csv", cell=CELLS),
    output:
        sweep=report(
            "results/figures/fem_square_array.png",
            caption="../report/fem_square_array.rst",
            category="FEM reference",
        ),
        sweep_svg="results/figures/fem_square_array.svg",
        convergence=report(
            "results/figures/fem_convergence.png",
            caption="../report/fem_convergence.rst",
            category="FEM reference",
        ),
        convergence_svg="results/figures/fem_convergence.svg",
        profiles=report(
            "results/figures/fem_profiles.png",
            caption="../report/fem_profiles.rst",
            category="FEM reference",
        ),
        profiles_svg="results/figures/fem_profiles.svg",
    log:
        "results/logs/fem/figures.log",
    conda:
        "../envs/study.yaml"
    params:
        cells=CELLS,
    script:
        "../scripts/fem_figures.py"


rule cells:
    # the regular cells (paper section 3.1): FEM, SPH at every resolution, comparison
    input:
        expand("results/cells/{cell}.json", cell=CELLS),
        "results/cells/square_array_sph.json",
        rules.fem_figures.output.profiles,
        "results/figures/cells_profiles.png",


rule fem:
    input:
        expand("results/fem/{cell}/fem.json", cell=CELLS),
        "results/fem/channel_check.json",
        "results/fem/square_array.json",
        rules.fem_figures.output,
