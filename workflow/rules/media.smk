# Porous media of paper section 3.2: the Berea model and the random cylinder medium, FEM on
# each, the SPH Darcy sweep over body forces, the fits and figures (paper figures 4-7).

MEDIA = ["berea", "random"]
MED = config["media"]
PROJECT_ROOT = Path(workflow.basedir)


wildcard_constraints:
    medium="|".join(MEDIA),
    force=r"[0-9.]+",


rule medium_berea:
    input:
        script=workflow.source_path("../scripts/medium_berea.py"),
        image=str((PROJECT_ROOT / MED["berea"]["image"]).resolve()),
    output:
        geometry="results/media/berea/geometry.npz",
        fine=expand(
            "results/media/berea/geometry_n{raster}.npz",
            raster=MED["berea"]["fem_rasters"],
        ),
        record="results/media/berea/geometry.json",
        figure=report(
            "results/figures/media_berea.png",
            caption="../report/media_berea.rst",
            category="Porous media",
        ),
        figure_svg="results/figures/media_berea.svg",
    log:
        "results/logs/media/berea_geometry.log",
    benchmark:
        "results/benchmarks/media/berea_geometry.tsv"
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        berea=MED["berea"],
        cell_size=MED["cell_size"],
        porosity=MED["porosity"],
        resolution=MED["resolution"],
        min_throat_spacings=MED["min_throat_spacings"],
        # the image pipeline the model is built by
        code=SAMPLE_CODE,
    script:
        "../scripts/medium_berea.py"


rule medium_random:
    input:
        script=workflow.source_path("../scripts/medium_random.py"),
        berea="results/media/berea/geometry.json",
    output:
        geometry="results/media/random/geometry.npz",
        record="results/media/random/geometry.json",
        figure=report(
            "results/figures/media_random.png",
            caption="../report/media_random.rst",
            category="Porous media",
        ),
        figure_svg="results/figures/media_random.svg",
    log:
        "results/logs/media/random_geometry.log",
    benchmark:
        "results/benchmarks/media/random_geometry.tsv"
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        random=MED["random"],
        cell_size=MED["cell_size"],
        porosity=MED["porosity"],
        resolution=MED["resolution"],
        min_throat_spacings=MED["min_throat_spacings"],
        code=SAMPLE_CODE,
    script:
        "../scripts/medium_random.py"


rule fem_medium:
    input:
        script=workflow.source_path("../scripts/fem_medium.py"),
        geometry="results/media/{medium}/geometry.npz",
        fine=lambda w: (
            expand(
                "results/media/berea/geometry_n{raster}.npz",
                raster=MED["berea"]["fem_rasters"],
            )
            if w.medium == "berea"
            else []
        ),
    output:
        record="results/media/{medium}/fem.json",
    log:
        "results/logs/media/{medium}_fem.log",
    benchmark:
        "results/benchmarks/media/{medium}_fem.tsv"
    conda:
        "../envs/study.yaml"
    threads: 1
    resources:
        mem_mb=5000,
        runtime=20,
    params:
        fem=MED["fem"],
        order=config["fem"]["order"],
        fluid=config["fluid"],
        # FEM with inertia at each body force of the SPH sweep
        body_forces=MED["body_forces"],
        navier_stokes=config["fem"]["navier_stokes"],
        code=FEM_CODE,
    script:
        "../scripts/fem_medium.py"


rule sph_medium:
    input:
        script=workflow.source_path("../scripts/sph_medium.py"),
        jit=SPH_JIT,
        geometry=sph_medium_geometry,
    output:
        record="results/media/{medium}/sph_b{force}.json",
        history="results/media/{medium}/sph_b{force}_history.csv",
        particles="results/media/{medium}/sph_b{force}_particles.npz",
    log:
        "results/logs/media/{medium}_sph_b{force}.log",
    benchmark:
        "results/benchmarks/media/{medium}_sph_b{force}.tsv"
    conda:
        "../envs/study.yaml"
    threads: 2
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        resolution=MED["resolution"],
        fluid=config["fluid"],
        sph=sph_scheme(STUDY_SCHEME),
        scheme_name=STUDY_SCHEME,
        run_control=job_params.run_control_with(config, MED["run_control"]),
        averaging=job_params.averaging(MED),
        code=SPH_CODE,
    script:
        "../scripts/sph_medium.py"


use rule sph_medium as sph_medium_resolution with:
    # the same medium at a finer SPH lattice, at the first body force
    output:
        record="results/media/{medium}/sph_n{resolution}_b{force}.json",
        history="results/media/{medium}/sph_n{resolution}_b{force}_history.csv",
        particles="results/media/{medium}/sph_n{resolution}_b{force}_particles.npz",
    log:
        "results/logs/media/{medium}_sph_n{resolution}_b{force}.log",
    benchmark:
        "results/benchmarks/media/{medium}_sph_n{resolution}_b{force}.tsv"
    resources:
        mem_mb=3000,
        runtime=60,
    params:
        resolution=lambda w: int(w.resolution),


rule darcy_fit:
    input:
        script=workflow.source_path("../scripts/darcy_fit.py"),
        geometry="results/media/{medium}/geometry.json",
        fem="results/media/{medium}/fem.json",
        sph=expand(
            "results/media/{{medium}}/sph_b{force}.json", force=MED["body_forces"]
        ),
        finer=expand(
            "results/media/{{medium}}/sph_n{resolution}_b{force}.json",
            resolution=MED["check_resolutions"],
            force=MED["body_forces"][0],
        ),
    output:
        record="results/media/{medium}.json",
        table="results/media/{medium}_darcy.csv",
    log:
        "results/logs/media/{medium}_darcy.log",
    conda:
        "../envs/study.yaml"
    params:
        k_paper=lambda w: {"berea": 2.74e-11, "random": 4.64e-10}[w.medium],
        fluid=config["fluid"],
    script:
        "../scripts/darcy_fit.py"


rule media_figure:
    input:
        script=workflow.source_path("../scripts/media_figure.py"),
        records=expand("results/media/{medium}.json", medium=MEDIA),
        particles=expand(
            "results/media/{medium}/sph_b{force}_particles.npz",
            medium=MEDIA,
            force=MED["body_forces"][0],
        ),
    output:
        darcy=report(
            "results/figures/media_darcy.png",
            caption="../report/media_darcy.rst",
            category="Porous media",
        ),
        darcy_svg="results/figures/media_darcy.svg",
        particles=report(
            "results/figures/media_particles.png",
            caption="../report/media_particles.rst",
            category="Porous media",
        ),
        particles_svg="results/figures/media_particles.svg",
    log:
        "results/logs/media/figure.log",
    conda:
        "../envs/study.yaml"
    params:
        media=MEDIA,
    script:
        "../scripts/media_figure.py"


rule media:
    input:
        expand("results/media/{medium}.json", medium=MEDIA),
        rules.media_figure.output,
        rules.medium_berea.output.figure,
        rules.medium_random.output.figure,
