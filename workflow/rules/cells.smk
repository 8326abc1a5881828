# SPH on the regular cells (paper section 3.1) and its comparison with the FEM reference.

CELL_SPH = config["cells"]["sph"]


wildcard_constraints:
    ratio=r"[0-9.]+",


rule sph_cell:
    input:
        script=workflow.source_path("../scripts/sph_cell.py"),
        jit=SPH_JIT,
    output:
        record="results/sph/cells/{cell}_n{resolution}.json",
        profiles="results/sph/cells/{cell}_n{resolution}_profiles.csv",
        history="results/sph/cells/{cell}_n{resolution}_history.csv",
        particles="results/sph/cells/{cell}_n{resolution}_particles.npz",
    log:
        "results/logs/sph/cells/{cell}_n{resolution}.log",
    benchmark:
        "results/benchmarks/sph/cells/{cell}_n{resolution}.tsv"
    conda:
        "../envs/study.yaml"
    threads: 2
    resources:
        mem_mb=2000,
        runtime=lambda w: 10 + int(w.resolution) ** 3 // 60000,
    params:
        geometry=lambda w: job_params.cell_geometry(config, w.cell),
        body_force=config["cells"]["body_force"],
        profile_points=config["cells"]["profile_points"],
        fluid=config["fluid"],
        sph=sph_scheme(STUDY_SCHEME),
        scheme_name=STUDY_SCHEME,
        run_control=job_params.run_control_with(config, CELL_SPH["run_control"]),
        averaging=job_params.averaging(CELL_SPH),
        profile_snapshots=CELL_SPH["profile_snapshots"],
        min_throat_spacings=CELL_SPH["min_throat_spacings"],
        code=SPH_CODE,
    script:
        "../scripts/sph_cell.py"


use rule sph_cell as sph_cell_smoothing with:
    # the same run at cells.sph.smoothing_check.smoothing_length_ratio
    output:
        record="results/sph/cells/{cell}_n{resolution}_h{ratio}.json",
        profiles="results/sph/cells/{cell}_n{resolution}_h{ratio}_profiles.csv",
        history="results/sph/cells/{cell}_n{resolution}_h{ratio}_history.csv",
        particles="results/sph/cells/{cell}_n{resolution}_h{ratio}_particles.npz",
    log:
        "results/logs/sph/cells/{cell}_n{resolution}_h{ratio}.log",
    benchmark:
        "results/benchmarks/sph/cells/{cell}_n{resolution}_h{ratio}.tsv"
    params:
        sph=lambda w: dict(
            sph_scheme(STUDY_SCHEME), smoothing_length_ratio=float(w.ratio)
        ),


rule fem_cell_lattice:
    input:
        script=workflow.source_path("../scripts/fem_cell_lattice.py"),
    output:
        record="results/fem/{cell}/lattice_n{resolution}.json",
    log:
        "results/logs/fem/{cell}_lattice_n{resolution}.log",
    benchmark:
        "results/benchmarks/fem/{cell}_lattice_n{resolution}.tsv"
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=20,
    params:
        geometry=lambda w: job_params.cell_geometry(config, w.cell),
        body_force=config["cells"]["body_force"],
        mesh=config["cells"]["lattice_fem"],
        order=config["fem"]["order"],
        fluid=config["fluid"],
        code=FEM_CODE,
    script:
        "../scripts/fem_cell_lattice.py"


rule compare_cell:
    input:
        script=workflow.source_path("../scripts/compare_cell.py"),
        fem="results/fem/{cell}/fem.json",
        fem_profiles="results/fem/{cell}/profiles.csv",
        sph=expand(
            "results/sph/cells/{{cell}}_n{resolution}.json",
            resolution=CELL_SPH["resolutions"],
        ),
        sph_profiles=expand(
            "results/sph/cells/{{cell}}_n{resolution}_profiles.csv",
            resolution=CELL_SPH["resolutions"],
        ),
        fem_lattice=expand(
            "results/fem/{{cell}}/lattice_n{resolution}.json",
            resolution=CELL_SPH["resolutions"],
        ),
        smoothing_check=lambda w: smoothing_check_runs(w.cell),
    output:
        record="results/cells/{cell}.json",
        table="results/cells/{cell}.csv",
    log:
        "results/logs/cells/{cell}_compare.log",
    conda:
        "../envs/study.yaml"
    params:
        resolution=CELL_SPH["resolution"],
        code=source_fingerprint(
            Path(workflow.basedir) / "porescale", only=("ladder.py",)
        ),
    script:
        "../scripts/compare_cell.py"


rule cells_figure:
    input:
        script=workflow.source_path("../scripts/cells_figure.py"),
        records=expand("results/cells/{cell}.json", cell=CELLS),
        fem_profiles=expand("results/fem/{cell}/profiles.csv", cell=CELLS),
        sph_profiles=expand(
            "results/sph/cells/{cell}_n{resolution}_profiles.csv",
            cell=CELLS,
            resolution=CELL_SPH["resolution"],
        ),
        particles=expand(
            "results/sph/cells/{cell}_n{resolution}_particles.npz",
            cell=CELLS,
            resolution=CELL_SPH["resolution"],
        ),
    output:
        profiles=report(
            "results/figures/cells_profiles.png",
            caption="../report/cells_profiles.rst",
            category="Regular cells",
        ),
        profiles_svg="results/figures/cells_profiles.svg",
        convergence=report(
            "results/figures/cells_convergence.png",
            caption="../report/cells_convergence.rst",
            category="Regular cells",
        ),
        convergence_svg="results/figures/cells_convergence.svg",
        particles=report(
            "results/figures/cells_particles.png",
            caption="../report/cells_particles.rst",
            category="Regular cells",
        ),
        particles_svg="results/figures/cells_particles.svg",
    log:
        "results/logs/cells/figure.log",
    conda:
        "../envs/study.yaml"
    params:
        cells=CELLS,
        resolution=CELL_SPH["resolution"],
        target=config["targets"]["cell_difference"],
    script:
        "../scripts/cells_figure.py"


# SPH on the square cylinder arrays of the FEM's Sangani-Acrivos sweep, against FEM with and
# without inertia (D50): the default run's rungs, and every rung in target sph_sweep


wildcard_constraints:
    fraction=r"[0-9.]+",


rule sph_array:
    input:
        script=workflow.source_path("../scripts/sph_array.py"),
        jit=SPH_JIT,
        fem="results/fem/square_array.json",
    output:
        record="results/sph/square_array/c{fraction}_n{resolution}.json",
    log:
        "results/logs/sph/square_array/c{fraction}_n{resolution}.log",
    benchmark:
        "results/benchmarks/sph/square_array/c{fraction}_n{resolution}.tsv"
    conda:
        "../envs/study.yaml"
    threads: 2
    resources:
        mem_mb=2000,
        runtime=lambda w: 10 + int(w.resolution) ** 3 // 20000,
    params:
        cell_size=config["cells"]["size"],
        body_force=config["cells"]["body_force"],
        profile_points=config["cells"]["profile_points"],
        fluid=config["fluid"],
        sph=sph_scheme(STUDY_SCHEME),
        scheme_name=STUDY_SCHEME,
        run_control=job_params.run_control_with(config, CELL_SPH["run_control"]),
        averaging=job_params.averaging(CELL_SPH),
        profile_snapshots=CELL_SPH["profile_snapshots"],
        min_throat_spacings=CELL_SPH["min_throat_spacings"],
        code=sph_code("averaging.py", "array_sweep.py", "media.py", "pore_space.py"),
    script:
        "../scripts/sph_array.py"


rule compare_square_array_sph:
    input:
        script=workflow.source_path("../scripts/compare_square_array_sph.py"),
        fem="results/fem/square_array.json",
        sph=array_records(ARRAY_SPH["resolutions"]),
    output:
        table="results/cells/square_array_sph.csv",
        record="results/cells/square_array_sph.json",
        figure=report(
            "results/figures/square_array_sph.png",
            caption="../report/square_array_sph.rst",
            category="Regular cells",
        ),
        figure_svg="results/figures/square_array_sph.svg",
    log:
        "results/logs/cells/square_array_sph.log",
    conda:
        "../envs/study.yaml"
    params:
        code=source_fingerprint(
            Path(workflow.basedir) / "porescale",
            only=("array_sweep.py", "ladder.py", "plots.py"),
        ),
    script:
        "../scripts/compare_square_array_sph.py"


use rule compare_square_array_sph as compare_square_array_sph_full with:
    # every rung of sweep_resolutions (target sph_sweep)
    input:
        script=workflow.source_path("../scripts/compare_square_array_sph.py"),
        fem="results/fem/square_array.json",
        sph=array_records(ARRAY_SPH["sweep_resolutions"]),
    output:
        table="results/cells/square_array_sph_full.csv",
        record="results/cells/square_array_sph_full.json",
        figure=report(
            "results/figures/square_array_sph_full.png",
            caption="../report/square_array_sph.rst",
            category="Regular cells",
        ),
        figure_svg="results/figures/square_array_sph_full.svg",
    log:
        "results/logs/cells/square_array_sph_full.log",


rule sph_sweep:
    # SPH on the square-array sweep at every resolution of sweep_resolutions
    input:
        "results/cells/square_array_sph_full.json",
