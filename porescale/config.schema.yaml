$schema: "https://json-schema.org/draft/2020-12/schema"
description: configuration of the SPH-vs-FEM pore-scale study (SI units)
# Every leaf property carries its default (the value in config/config.yaml, which the tests
# check key for key), its unit and a one-line description of what it is. unit "1":
# dimensionless; unit "-": a choice, switch, name, seed or path; for a list, the unit of its
# items. A few optional overrides have no default: unset, the value named in their
# description applies.
type: object
additionalProperties: false
required: [fluid, sph, run_control, schemes, study_scheme, validation, benchmark, cells, fem,
           stability, media, targets, cluster]

$defs:
  positive: {type: number, exclusiveMinimum: 0}
  nonnegative: {type: number, minimum: 0}
  fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
  switch: {type: boolean}
  # fluid, sph_overrides, sph and run_control: the solver's own definitions, with their
  # defaults, units and descriptions, from sphcore/parameters.schema.yaml (merged in by
  # porescale.config.load_schema)

properties:
  fluid: {$ref: "#/$defs/fluid", description: "the fluid (the solver's parameters)"}
  sph: {$ref: "#/$defs/sph", description: "the base SPH scheme (the solver's parameters)"}
  run_control: {$ref: "#/$defs/run_control",
                description: "when an SPH run stops and how it is sampled (the solver's parameters)"}
  schemes:
    description: "named partial overrides of sph (deep-merged over it)"
    type: object
    additionalProperties: {$ref: "#/$defs/sph_overrides"}
  study_scheme: {type: string, default: corrected, unit: "-",
                 description: "name of the scheme (a key of schemes) every SPH job of the study uses"}
  channel_overrides: {$ref: "#/$defs/sph_overrides",
                      description: "overrides of the study scheme in the straight channels (terms a laminar channel does not need, switched off; the channels' own sound speed)"}
  validation:
    description: "channel validation: Poiseuille and Couette start-up flows against their series solutions"
    type: object
    additionalProperties: false
    required: [width, resolution, convergence_resolutions, output_times, series_terms,
               poiseuille, couette]
    properties:
      width: {$ref: "#/$defs/positive", default: 1.0e-3, unit: "m",
              description: "channel width L, also its periodic length"}
      resolution: {type: integer, minimum: 8, maximum: 1000, default: 40, unit: "particles",
                   description: "particles across the channel in the runs reported and plotted"}
      convergence_resolutions:
        type: array
        minItems: 2
        items: {type: integer, minimum: 8, maximum: 1000}
        default: [20, 40, 80]
        unit: "particles"
        description: "particles across the channel of each run of the convergence study"
      output_times:
        type: array
        items: {$ref: "#/$defs/positive"}
        default: [0.01, 0.1]
        unit: "s"
        description: "times at which the profiles are compared with the series solution; each a whole multiple of run_control.sample_interval"
      series_terms: {type: integer, minimum: 10, default: 400, unit: "terms",
                     description: "terms summed in the series solutions of the start-up flows"}
      poiseuille:
        description: "the Poiseuille channel (body-force driven)"
        type: object
        additionalProperties: false
        required: [body_force]
        properties:
          body_force: {$ref: "#/$defs/positive", default: 0.02, unit: "N/kg",
                       description: "body force b in x driving the Poiseuille channel (also in the benchmark and the channel stability study)"}
      couette:
        description: "the Couette channel (driven by the upper plate)"
        type: object
        additionalProperties: false
        required: [wall_velocity]
        properties:
          wall_velocity: {type: number, not: {const: 0}, default: 2.5e-3, unit: "m/s",
                          description: "velocity V0 of the upper plate"}
  benchmark:
    description: "speed of the SPH solver on the Poiseuille channel"
    type: object
    additionalProperties: false
    required: [resolutions, threads, steps, paper_steps, previous_study]
    properties:
      previous_study:
        description: "a previous study's run-time-against-error table, drawn beside this study's SPH points"
        type: object
        additionalProperties: false
        required: [table, label]
        properties:
          table: {type: string, default: "workflow/report/previous_study/runtime_vs_error.csv", unit: "-",
                  description: "path, from the project root, of that study's results/benchmark/runtime_vs_error.csv; empty for none"}
          label: {type: string, default: "code of 6698506, before implicit viscosity (1,561 steps/s at 40 x 40)", unit: "-",
                  description: "what that study was (its code version and speed-benchmark reading), in the legend"}
      steps: {type: integer, minimum: 10, default: 2000, unit: "steps",
              description: "fixed number of steps of each timed run"}
      paper_steps: {type: integer, minimum: 1, default: 6000, unit: "steps",
                    description: "steps of the channel runs with the paper's own settings (paper scheme, fixed time step)"}
      resolutions:
        type: array
        items: {type: integer, minimum: 8, maximum: 1000}
        default: [40, 80]
        unit: "particles"
        description: "particles across the Poiseuille channel of each timed case"
      threads:
        type: array
        items: {type: integer, minimum: 1}
        default: [1, 2]
        unit: "threads"
        description: "thread counts each case is timed on"
      peers:
        description: "comparison with PySPH's Poiseuille example on the same channel (snakemake benchmark_peers, not in the default run)"
        type: object
        additionalProperties: false
        required: [pysph_version, resolution, threads, steps, repeats, end_time,
                   sample_interval, error_thresholds]
        properties:
          pysph_version: {type: string, default: "1.0b2", unit: "-",
                          description: "PySPH version installed from PyPI into its own environment (.peers/)"}
          resolution: {type: integer, minimum: 8, maximum: 400, default: 40, unit: "particles",
                       description: "particles across the channel"}
          threads:
            type: array
            minItems: 1
            items: {type: integer, minimum: 1}
            default: [1, 2]
            unit: "threads"
            description: "thread counts of the throughput runs (the largest also runs the accuracy-against-time runs)"
          steps: {type: integer, minimum: 10, default: 2000, unit: "steps",
                  description: "steps of each timed throughput run"}
          repeats: {type: integer, minimum: 1, default: 3, unit: "runs",
                    description: "timed runs per code and thread count, the fastest one kept"}
          end_time: {$ref: "#/$defs/positive", default: 1.0, unit: "s",
                     description: "simulated time of the accuracy-against-time runs"}
          sample_interval: {$ref: "#/$defs/positive", default: 0.01, unit: "s",
                            description: "simulated time between saved velocity fields of those runs"}
          error_thresholds:
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, maximum: 1}
            default: [0.01, 0.006, 0.003]
            unit: "1"
            description: "steady-profile errors ||u - u_exact|| / (sqrt(N) max u_exact) whose wall time to reach is measured"
  cells:
    description: "regular periodic cells: one centred obstacle (square or cylinder)"
    type: object
    additionalProperties: false
    required: [size, body_force, porosity_tolerance, profile_points, sph, square_array_sph,
               lattice_fem, square, cylinder]
    properties:
      size: {$ref: "#/$defs/positive", default: 1.0e-3, unit: "m",
             description: "side L of the square periodic cell"}
      body_force: {$ref: "#/$defs/positive", default: 0.2, unit: "N/kg",
                   description: "body force b in x driving the cell flows"}
      porosity_tolerance: {$ref: "#/$defs/fraction", default: 0.005, unit: "1",
                           description: "allowed |computed - nominal| / nominal of a cell's porosity"}
      profile_points: {type: integer, minimum: 3, default: 201, unit: "samples",
                       description: "samples of the profile u_x(y) on each of the lines x = L/2 and x = L"}
      sph:
        description: "the SPH runs on the cells"
        type: object
        additionalProperties: false
        required: [resolutions, resolution, min_throat_spacings, run_control, average_time,
                   min_average_time, average_tolerance, profile_snapshots]
        properties:
          min_throat_spacings: {$ref: "#/$defs/positive", default: 4.0, unit: "spacings",
                                description: "a run whose narrowest gap is fewer lattice spacings is refused"}
          resolutions:
            type: array
            minItems: 1
            items: {type: integer, minimum: 8, maximum: 1024}
            default: [32, 64, 128]
            unit: "particles"
            description: "particles across the cell of each run of the resolution ladder"
          resolution: {type: integer, minimum: 8, maximum: 1024, default: 64, unit: "particles",
                       description: "the resolution (one of resolutions) reported as the SPH result in results/summary.json"}
          run_control:
            description: "partial override of the top-level run_control for the cell runs"
            type: object
            additionalProperties: false
            properties:
              steady_tolerance: {$ref: "#/$defs/fraction", default: 3.0e-3, unit: "1",
                                 description: "estimated remaining relative change of the mean velocity at steady state"}
              max_time: {$ref: "#/$defs/positive", default: 2.0, unit: "s",
                         description: "a cell run not steady by then fails"}
              steady_window: {type: integer, minimum: 4, default: 10, unit: "samples",
                              description: "samples in the exponential-relaxation fit of the steady test"}
              sample_interval: {$ref: "#/$defs/positive", unit: "s",
                                description: "simulated time between mean-velocity samples; unset: run_control.sample_interval"}
          average_time: {$ref: "#/$defs/positive", default: 0.2, unit: "s",
                         description: "longest time averaging after steady state"}
          min_average_time: {$ref: "#/$defs/positive", default: 0.1, unit: "s",
                             description: "shortest time averaging after steady state (with average_tolerance > 0); at most average_time"}
          average_tolerance: {$ref: "#/$defs/nonnegative", default: 3.0e-4, unit: "1",
                              description: "relative standard error of the mean velocity at which the averaging stops; 0: always average_time"}
          profile_snapshots: {type: integer, minimum: 1, maximum: 100, default: 5, unit: "snapshots",
                              description: "fields averaged for the profiles over min_average_time (and at the same interval after it)"}
          smoothing_check:
            description: "the same SPH runs at a larger smoothing length ratio h / dx"
            type: object
            additionalProperties: false
            required: [cells, smoothing_length_ratio, resolutions]
            properties:
              cells:
                type: array
                items: {enum: [square, cylinder]}
                default: [cylinder]
                unit: "-"
                description: "cells run at the larger smoothing length"
              smoothing_length_ratio: {type: number, minimum: 0.8, maximum: 2.0, default: 1.3,
                                       unit: "1", description: "smoothing length h / particle spacing dx of those runs"}
              resolutions:
                type: array
                items: {type: integer, minimum: 8, maximum: 1024}
                default: [32, 64, 128]
                unit: "particles"
                description: "particles across the cell of those runs (values of cells.sph.resolutions)"
      square_array_sph:
        description: "SPH on the square cylinder arrays of fem.square_array, against FEM with and without inertia at cells.body_force"
        type: object
        additionalProperties: false
        required: [solid_fractions, resolutions, sweep_resolutions]
        properties:
          solid_fractions:
            type: array
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.785}
            minItems: 1
            default: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
            unit: "1"
            description: "solid area fractions of the points (values of fem.square_array.solid_fractions)"
          resolutions:
            type: array
            items: {type: integer, minimum: 8, maximum: 1024}
            default: [32, 64]
            unit: "particles"
            description: "particles across the cell of the default run's rungs (values of sweep_resolutions)"
          sweep_resolutions:
            type: array
            items: {type: integer, minimum: 8, maximum: 1024}
            minItems: 1
            default: [32, 64, 128]
            unit: "particles"
            description: "particles across the cell of the rungs of `snakemake sph_sweep`"
      lattice_fem:
        description: "FEM on the obstacle as the SPH lattice sees it (its lattice points inside the solid, as pixels), at each SPH resolution"
        type: object
        additionalProperties: false
        required: [max_size, size_spacings, surface_spacings, corner_spacings,
                   surface_distance]
        properties:
          max_size: {$ref: "#/$defs/positive", default: 1.33e-5, unit: "m",
                     description: "upper bound of the global element size"}
          size_spacings: {$ref: "#/$defs/positive", default: 1.33, unit: "spacings",
                          description: "global element size, in lattice spacings (at most max_size)"}
          surface_spacings: {$ref: "#/$defs/positive", default: 0.33, unit: "spacings",
                             description: "element size at solid surfaces, in lattice spacings"}
          corner_spacings: {$ref: "#/$defs/positive", default: 0.067, unit: "spacings",
                            description: "element size at pixel corners, in lattice spacings"}
          surface_distance: {$ref: "#/$defs/positive", default: 5.0e-5, unit: "m",
                             description: "distance from the solid over which the surface element size grows to the global one"}
      square:
        description: "the cell with a centred square obstacle"
        type: object
        additionalProperties: false
        required: [side, porosity]
        properties:
          side: {$ref: "#/$defs/positive", default: 0.5e-3, unit: "m",
                 description: "side of the square obstacle; smaller than cells.size"}
          porosity: {$ref: "#/$defs/fraction", default: 0.75, unit: "1",
                     description: "nominal porosity, checked against the geometry"}
      cylinder:
        description: "the cell with a centred circular cylinder"
        type: object
        additionalProperties: false
        required: [diameter, porosity]
        properties:
          diameter: {$ref: "#/$defs/positive", default: 0.564e-3, unit: "m",
                     description: "diameter of the cylinder; smaller than cells.size"}
          porosity: {$ref: "#/$defs/fraction", default: 0.75, unit: "1",
                     description: "nominal porosity, checked against the geometry"}
  fem:
    description: "the FEM reference (Taylor-Hood Stokes) on the regular cells: mesh-convergence ladder and checks"
    type: object
    additionalProperties: false
    required: [order, mesh, levels, refinement, accept_rel_error, navier_stokes, square_array]
    properties:
      order: {enum: [1, 2], default: 2, unit: "-",
              description: "mesh geometry order: 1 straight triangles, 2 curved quadratic triangles (edge nodes on the exact boundary)"}
      mesh:
        description: "element sizes of the coarsest level of the ladder"
        type: object
        additionalProperties: false
        required: [base_size, surface_ratio, surface_distance, corner_ratio]
        properties:
          base_size: {$ref: "#/$defs/positive", default: 2.0e-4, unit: "m",
                      description: "global element size of the coarsest level"}
          surface_ratio: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.25, unit: "1",
                          description: "element size at solid surfaces / global element size"}
          surface_distance: {$ref: "#/$defs/positive", default: 1.5e-4, unit: "m",
                             description: "distance from the solid over which the surface element size grows to the global one"}
          corner_ratio: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.1, unit: "1",
                         description: "element size at rectangle corners / surface element size"}
      levels: {type: integer, minimum: 3, maximum: 8, default: 4, unit: "levels",
               description: "mesh levels of the convergence ladder, each refined by refinement"}
      refinement: {type: number, exclusiveMinimum: 1, default: 2.0, unit: "1",
                   description: "element-size ratio between successive levels of the ladder"}
      accept_rel_error: {$ref: "#/$defs/fraction", default: 1.0e-3, unit: "1",
                         description: "the coarsest level with k within this of the extrapolated k and profiles within it of the finest is used"}
      navier_stokes:
        description: "the steady Navier-Stokes check at the chosen level (fixed-point iteration on the Stokes operator, then Newton)"
        type: object
        additionalProperties: false
        required: [picard_tolerance, max_iterations]
        properties:
          picard_tolerance: {$ref: "#/$defs/fraction", default: 1.0e-10, unit: "1",
                             description: "relative velocity change between iterations at convergence"}
          max_iterations: {type: integer, minimum: 1, default: 50, unit: "iterations",
                           description: "most iterations"}
      square_array:
        description: "porosity sweep of square arrays of cylinders against Sangani & Acrivos (1982), Table 1"
        type: object
        additionalProperties: false
        required: [level, solid_fractions, reference_drag]
        properties:
          level: {type: integer, minimum: 0, default: 2, unit: "-",
                  description: "ladder level (0: the coarsest) used for each point"}
          solid_fractions:
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.785}
            default: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
            unit: "1"
            description: "solid area fractions of the arrays"
          reference_drag:
            type: array
            items: {$ref: "#/$defs/positive"}
            default: [15.56, 24.83, 51.53, 102.9, 217.89, 532.55, 1763.0]
            unit: "1"
            description: "Sangani & Acrivos's drag F / (mu U) per unit length (U superficial) at each solid fraction"
  stability:
    description: "stability study of the SPH scheme on the Poiseuille channel (and the cylinder cell): each parameter varied alone"
    type: object
    additionalProperties: false
    required: [resolution, end_time, error_bound, seed, sweeps, cylinder, required_margin,
               measured_region, viscous_check]
    properties:
      resolution: {type: integer, minimum: 8, maximum: 200, default: 20, unit: "particles",
                   description: "particles across the channel"}
      end_time: {$ref: "#/$defs/positive", default: 1.0, unit: "s",
                 description: "simulated time of each channel run"}
      error_bound: {$ref: "#/$defs/positive", default: 0.05, unit: "1",
                    description: "steady relative L2 error above which a run counts as inaccurate (unstable)"}
      seed: {type: integer, minimum: 0, default: 0, unit: "-",
             description: "seed of the initial random disorder (channel and cylinder runs)"}
      required_margin: {type: number, minimum: 1, default: 1.5, unit: "1",
                        description: "factor by which every default scene must sit inside the measured stable region in each dimensionless number"}
      viscous_check:
        description: "the time-step sweep on a finer channel, where the viscous limit sets the time step"
        type: object
        additionalProperties: false
        required: [resolution, end_time, time_step_factor]
        properties:
          resolution: {type: integer, minimum: 8, maximum: 400, default: 80, unit: "particles",
                       description: "particles across the channel"}
          end_time: {$ref: "#/$defs/positive", default: 0.2, unit: "s",
                     description: "simulated time of each run"}
          time_step_factor:
            type: array
            minItems: 1
            items: {$ref: "#/$defs/positive"}
            default: [1.0, 1.6, 2.0, 2.5]
            unit: "1"
            description: "fixed time steps run, as multiples of the automatic one"
      measured_region:
        description: "the stable region as the last full study measured it, per scene kind, in the dimensionless numbers of porescale.stability.stability_numbers"
        type: object
        additionalProperties: false
        required: [channel, porous]
        properties:
          channel:
            description: "scenes without solid particles (the validation channels), measured on the Poiseuille channel"
            type: object
            additionalProperties: false
            required: [courant, fourier, compressibility]
            properties: {courant: {$ref: "#/$defs/positive", default: 1.431, unit: "1",
                        description: "Courant number (c_s + V) dt / h up to which the scheme was measured stable"},
              fourier: {$ref: "#/$defs/positive", default: 0.2397, unit: "1",
                        description: "Fourier number nu dt / h^2 up to which the explicit viscous step was measured stable"},
              force_number: {$ref: "#/$defs/positive", unit: "1",
                             description: "body-force number dt sqrt(|b| / h) up to which the scheme was measured stable; unset: not recorded"},
              compressibility: {$ref: "#/$defs/positive", default: 0.288, unit: "1",
                                description: "compressibility number (imposed relative density variation) up to which the scheme was measured stable"}}
          porous:
            description: "scenes with solid particles (cells, media, samples), measured on the cylinder cell and the viscous check's square-array cell"
            type: object
            additionalProperties: false
            required: [courant, fourier, compressibility]
            properties: {courant: {$ref: "#/$defs/positive", default: 1.621, unit: "1",
                        description: "Courant number (c_s + V) dt / h up to which the scheme was measured stable"},
              fourier: {$ref: "#/$defs/positive", default: 0.1277, unit: "1",
                        description: "Fourier number nu dt / h^2 up to which the explicit viscous step was measured stable"},
              force_number: {$ref: "#/$defs/positive", unit: "1",
                             description: "body-force number dt sqrt(|b| / h) up to which the scheme was measured stable; unset: not recorded"},
              compressibility: {$ref: "#/$defs/positive", default: 0.0327, unit: "1",
                                description: "compressibility number (imposed relative density variation) up to which the scheme was measured stable"}}
      sweeps:
        description: "the values of each channel sweep (one parameter varied alone per sweep)"
        type: object
        additionalProperties: false
        properties:
          time_step_factor: {type: array, items: {$ref: "#/$defs/positive"},
                             default: [0.25, 0.5, 1.0, 1.6, 2.0, 2.5, 3.0], unit: "1",
                             description: "fixed time steps run, as multiples of the automatic one"}
          mach: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1},
                 default: [0.01, 0.03, 0.1, 0.2, 0.3, 0.5], unit: "1",
                 description: "Mach numbers V / c_s run (sound speed c_s = V / Mach, V the peak velocity)"}
          reynolds: {type: array, items: {$ref: "#/$defs/positive"},
                     default: [1, 3, 10, 30, 100], unit: "1",
                     description: "Reynolds numbers u_peak L / nu run (body force b = 8 Re nu^2 / L^3)"}
          h_over_dx: {type: array, items: {type: number, minimum: 0.8, maximum: 2.0},
                      default: [1.0, 1.1, 1.2, 1.3, 1.45, 1.6], unit: "1",
                      description: "smoothing length ratios h / dx run"}
          disorder: {type: array, items: {type: number, minimum: 0, maximum: 0.5},
                     default: [0.02, 0.05, 0.1, 0.2], unit: "spacings",
                     description: "initial random displacements run: uniform in a disc of this radius"}
          artificial_stress: {type: array, items: {enum: [0, 1]}, default: [1], unit: "-",
                              description: "artificial stress settings run (0 off, 1 on), against the channel scheme's"}
          xsph: {type: array, items: {enum: [0, 1]}, default: [1], unit: "-",
                 description: "XSPH settings run (0 off, 1 on), against the channel scheme's"}
          wall_repulsion: {type: array, items: {enum: [0, 1]}, default: [1], unit: "-",
                           description: "wall repulsion settings run (0 off, 1 on), against the channel scheme's"}
          transport_velocity: {type: array, items: {enum: [0, 1]}, default: [1], unit: "-",
                               description: "transport velocity settings run (0 off, 1 on), against the channel scheme's"}
          long_run: {type: array, items: {type: number, minimum: 1}, default: [10], unit: "1",
                     description: "run lengths with the default settings, as multiples of end_time"}
      cylinder:
        description: "the same sweeps on the cylinder cell (cells.cylinder), errors in k against the FEM"
        type: object
        additionalProperties: false
        required: [resolution, end_time, error_bound, sweeps, viscous_check]
        properties:
          resolution: {type: integer, minimum: 8, maximum: 200, default: 32, unit: "particles",
                       description: "particles across the cell"}
          viscous_check:
            description: "the time-step sweep, viscous term explicit, on a square-array cell where the viscous limit sets the time step"
            type: object
            additionalProperties: false
            required: [solid_fraction, resolution, end_time, time_step_factor]
            properties:
              solid_fraction: {type: number, exclusiveMinimum: 0, maximum: 0.785, default: 0.5, unit: "1",
                               description: "solid area fraction of the cell, a value of fem.square_array.solid_fractions"}
              resolution: {type: integer, minimum: 8, maximum: 400, default: 64, unit: "particles",
                           description: "particles across the cell"}
              end_time: {$ref: "#/$defs/positive", default: 0.1, unit: "s",
                         description: "simulated time of each run (k averaged over its last 40%)"}
              time_step_factor:
                type: array
                minItems: 1
                items: {$ref: "#/$defs/positive"}
                default: [1.0, 1.25, 1.5, 1.6, 1.75, 1.9]
                unit: "1"
                description: "fixed time steps run, as multiples of the automatic one"
          end_time: {$ref: "#/$defs/positive", default: 0.5, unit: "s",
                     description: "simulated time of each cell run (k averaged over its last 40%)"}
          error_bound: {$ref: "#/$defs/positive", default: 0.1, unit: "1",
                        description: "|k_SPH / k_FEM - 1| above which a run counts as inaccurate (unstable)"}
          sweeps:
            description: "the values of each cylinder-cell sweep (one parameter varied alone per sweep)"
            type: object
            additionalProperties: false
            properties:
              time_step_factor: {type: array, items: {$ref: "#/$defs/positive"},
                                 default: [0.5, 1.0, 2.0, 2.5, 3.0, 4.0], unit: "1",
                                 description: "fixed time steps run, as multiples of the automatic one"}
              mach: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1},
                     default: [0.01, 0.03, 0.045, 0.06, 0.08, 0.1, 0.3], unit: "1",
                     description: "Mach numbers V / c_s run (sound speed c_s = V / Mach, V the scene's velocity scale)"}
              reynolds: {type: array, items: {$ref: "#/$defs/positive"},
                         default: [1, 3, 10, 30], unit: "1",
                         description: "pore Reynolds numbers run (the body force scaled from the FEM's Reynolds number)"}
              h_over_dx: {type: array, items: {type: number, minimum: 0.8, maximum: 2.0},
                          default: [1.0, 1.1, 1.3, 1.6], unit: "1",
                          description: "smoothing length ratios h / dx run"}
              disorder: {type: array, items: {type: number, minimum: 0, maximum: 0.5},
                         default: [0.05, 0.1, 0.2], unit: "spacings",
                         description: "initial random displacements run: uniform in a disc of this radius"}
              artificial_stress: {type: array, items: {enum: [0, 1]}, default: [1], unit: "-",
                                  description: "artificial stress settings run (0 off, 1 on), against the study scheme's"}
              xsph: {type: array, items: {enum: [0, 1]}, default: [0], unit: "-",
                     description: "XSPH settings run (0 off, 1 on), against the study scheme's"}
              wall_repulsion: {type: array, items: {enum: [0, 1]}, default: [0], unit: "-",
                               description: "wall repulsion settings run (0 off, 1 on), against the study scheme's"}
              transport_velocity: {type: array, items: {enum: [0, 1]}, default: [0], unit: "-",
                                   description: "transport velocity settings run (0 off, 1 on), against the study scheme's"}
              long_run: {type: array, items: {type: number, minimum: 1}, default: [10], unit: "1",
                         description: "run lengths with the default settings, as multiples of end_time"}
  media:
    description: "porous media (Berea model, random cylinders) and their Darcy sweep"
    type: object
    additionalProperties: false
    required: [cell_size, porosity, resolution, body_forces, min_throat_spacings, berea,
               random, run_control, average_time, min_average_time, average_tolerance, fem,
               check_resolutions]
    properties:
      check_resolutions:
        type: array
        items: {type: integer, minimum: 8, maximum: 1024}
        default: [128]
        unit: "particles"
        description: "finer SPH lattices each medium also runs on at the first body force (each one of berea.fem_rasters)"
      cell_size: {$ref: "#/$defs/positive", default: 1.0e-3, unit: "m",
                  description: "side of the square periodic cell of both media"}
      porosity: {$ref: "#/$defs/fraction", default: 0.577, unit: "1",
                 description: "target porosity of both media"}
      resolution: {type: integer, minimum: 8, maximum: 1024, default: 64, unit: "particles",
                   description: "SPH particles (and Berea pixels) across the cell"}
      body_forces:
        type: array
        minItems: 2
        items: {$ref: "#/$defs/positive"}
        default: [0.2, 0.4, 0.6, 0.8]
        unit: "N/kg"
        description: "body forces in x of the Darcy sweep"
      min_throat_spacings: {$ref: "#/$defs/positive", default: 4.0, unit: "spacings",
                            description: "narrowest throat allowed, in lattice spacings"}
      berea:
        description: "the Berea model: a window of a micro-CT section, smoothed and binarised"
        type: object
        additionalProperties: false
        required: [image, voxel_size, window_origin, smoothing_sigma, fem_rasters]
        properties:
          image: {type: string, minLength: 1, default: ../shared/data/berea/berea_400x400x1.vtk,
                  unit: "-", description: "path of the micro-CT section (VTK image), relative to the project root"}
          voxel_size: {$ref: "#/$defs/positive", default: 5.345e-6, unit: "m",
                       description: "voxel size of the image"}
          window_origin:
            type: array
            minItems: 2
            maxItems: 2
            items: {type: integer, minimum: 0}
            default: [159, 0]
            unit: "pixels"
            description: "(column, row) of the origin of the cell-size window in the section"
          smoothing_sigma: {$ref: "#/$defs/nonnegative", default: 6.0e-5, unit: "m",
                            description: "standard deviation of the Gaussian blur of the window (emulates a low-resolution image)"}
          fem_rasters:
            type: array
            items: {type: integer, minimum: 8, maximum: 1024}
            default: [128, 256]
            unit: "pixels"
            description: "finer rasters (pixels across) of the smoothed field on which the FEM also solves, to extrapolate k to the smooth iso-line; exactly 2 and 4 times media.resolution"
      random:
        description: "the random medium of equal, non-overlapping circular cylinders"
        type: object
        additionalProperties: false
        required: [diameter, seed, min_gap_spacings]
        properties:
          diameter:
            oneOf:
              - {const: from_berea}
              - {type: number, exclusiveMinimum: 0}
            default: from_berea
            unit: "m"
            description: "target disc diameter, or from_berea: 4/pi x the Berea model's mean solid chord"
          seed: {type: integer, minimum: 0, default: 0, unit: "-",
                 description: "seed of the random placement of the discs"}
          min_gap_spacings: {$ref: "#/$defs/nonnegative", default: 4.0, unit: "spacings",
                             description: "narrowest gap between discs, in lattice spacings"}
      run_control:
        description: "partial override of the top-level run_control for the media runs"
        type: object
        additionalProperties: false
        properties:
          steady_tolerance: {$ref: "#/$defs/fraction", default: 1.0e-2, unit: "1",
                             description: "estimated remaining relative change of the mean velocity at steady state"}
          max_time: {$ref: "#/$defs/positive", default: 2.0, unit: "s",
                     description: "a media run not steady by then fails"}
          steady_window: {type: integer, minimum: 4, default: 10, unit: "samples",
                          description: "samples in the exponential-relaxation fit of the steady test"}
          sample_interval: {$ref: "#/$defs/positive", unit: "s",
                            description: "simulated time between mean-velocity samples; unset: run_control.sample_interval"}
      average_time: {$ref: "#/$defs/positive", default: 0.3, unit: "s",
                     description: "longest time averaging after steady state"}
      min_average_time: {$ref: "#/$defs/positive", default: 0.1, unit: "s",
                         description: "shortest time averaging after steady state (with average_tolerance > 0); at most average_time"}
      average_tolerance: {$ref: "#/$defs/nonnegative", default: 1.0e-3, unit: "1",
                          description: "relative standard error of the mean velocity at which the averaging stops; 0: always average_time"}
      fem:
        description: "the FEM mesh of each medium (exact discs: two levels; Berea: each raster)"
        type: object
        additionalProperties: false
        required: [size, surface_size, surface_distance, corner_size, refinement]
        properties:
          size: {$ref: "#/$defs/positive", default: 2.0e-5, unit: "m",
                 description: "global element size (of the first level; at most 2 pixels of an image)"}
          surface_size: {$ref: "#/$defs/positive", default: 1.0e-5, unit: "m",
                         description: "element size at solid surfaces (at most 1/2 pixel of an image)"}
          surface_distance: {$ref: "#/$defs/positive", default: 5.0e-5, unit: "m",
                             description: "distance from the solid over which the surface element size grows to the global one"}
          corner_size: {$ref: "#/$defs/positive", default: 2.0e-6, unit: "m",
                        description: "element size at pixel corners of the image medium (at most 1/10 pixel)"}
          refinement: {type: number, exclusiveMinimum: 1, default: 1.5, unit: "1",
                       description: "element-size ratio of the second level of the disc medium (its k is reported)"}
  samples:
    type: array
    default: []
    unit: "-"
    description: "the user's own samples (porescale.samples): named image or shapes entries, each compared SPH against FEM; see the comment above samples in config.yaml"
    items:
      description: "one sample: an image or a list of shapes, with any sample_defaults key for this entry only"
      type: object
      additionalProperties: false
      required: [name]
      dependentRequired: {image: [pixel_size], shapes: [cell]}
      properties:
          name: {type: string, pattern: "^[a-z][a-z0-9_]*$", unit: "-",
                 description: "the sample's name: lower-case letters, digits and _, starting with a letter; used once"}
          image: {type: string, minLength: 1, unit: "-",
                  description: "path of the image, relative to the project root (.png, .tif, .tiff, .vtk, .npy, .raw)"}
          format: {enum: [auto, png, tiff, vtk, npy, raw], unit: "-",
                   description: "image format; auto: from the suffix"}
          raw:
            description: "layout of a raw image"
            type: object
            additionalProperties: false
            required: [shape]
            properties:
              shape: {type: array, minItems: 2, maxItems: 2, items: {type: integer, minimum: 4},
                      unit: "pixels", description: "rows and columns"}
              dtype: {enum: [uint8, uint16, int16, int32, float32, float64], unit: "-",
                      description: "value type; unset: uint8"}
          pixel_size: {$ref: "#/$defs/positive", unit: "m", description: "side of one image pixel"}
          labels:
            description: "values of a segmented image's two phases"
            type: object
            additionalProperties: false
            required: [solid, pore]
            properties:
              solid: {type: number, unit: "-", description: "value of the solid pixels"}
              pore: {type: number, unit: "-", description: "value of the pore pixels"}
          threshold: {type: number, unit: "-", description: "gray value that separates solid from pore"}
          porosity: {$ref: "#/$defs/fraction", unit: "1", description: "pore fraction the image is thresholded at"}
          window:
            description: "the part of the image that is the sample"
            type: object
            additionalProperties: false
            required: [origin]
            properties:
              origin: {type: array, minItems: 2, maxItems: 2, items: {type: integer, minimum: 0},
                       unit: "pixels", description: "(column, row) of the window's first pixel, row 0 at y = 0"}
              size: {type: array, minItems: 2, maxItems: 2, items: {type: integer, minimum: 4},
                     unit: "pixels", description: "(columns, rows); unset: to the image's end"}
          cell: {type: array, minItems: 2, maxItems: 2, items: {$ref: "#/$defs/positive"},
                 unit: "m", description: "(lx, ly) of a shapes entry's periodic cell"}
          shapes:
            type: array
            minItems: 1
            unit: "m"
            description: "solids of a shapes entry: circle [cx, cy, r] or rectangle [x0, y0, x1, y1]"
            items:
              oneOf:
                - type: object
                  additionalProperties: false
                  required: [circle]
                  properties:
                    circle: {type: array, minItems: 3, maxItems: 3, items: {type: number}}
                - type: object
                  additionalProperties: false
                  required: [rectangle]
                  properties:
                    rectangle: {type: array, minItems: 4, maxItems: 4, items: {type: number}}
          flow_direction: {$ref: "#/properties/sample_defaults/properties/flow_direction"}
          body_forces: {$ref: "#/properties/sample_defaults/properties/body_forces"}
          sph_resolutions: {$ref: "#/properties/sample_defaults/properties/sph_resolutions"}
          fem_rasters: {$ref: "#/properties/sample_defaults/properties/fem_rasters"}
          min_throat_spacings: {$ref: "#/properties/sample_defaults/properties/min_throat_spacings"}
          periodicity: {$ref: "#/properties/sample_defaults/properties/periodicity"}
          edge_mismatch_limit: {$ref: "#/properties/sample_defaults/properties/edge_mismatch_limit"}
          smoothing_sigma: {$ref: "#/properties/sample_defaults/properties/smoothing_sigma"}
          interpretation_sigma: {$ref: "#/properties/sample_defaults/properties/interpretation_sigma"}
          solid: {$ref: "#/properties/sample_defaults/properties/solid"}
          reynolds_warning: {$ref: "#/properties/sample_defaults/properties/reynolds_warning"}
          reynolds_limit: {$ref: "#/properties/sample_defaults/properties/reynolds_limit"}
          memory: {$ref: "#/properties/sample_defaults/properties/memory"}
  sample_defaults:
    description: "settings of every sample entry that does not give its own"
    type: object
    additionalProperties: false
    required: [flow_direction, body_forces, sph_resolutions, fem_rasters, min_throat_spacings,
               periodicity, edge_mismatch_limit, smoothing_sigma, interpretation_sigma, solid,
               reynolds_warning,
               reynolds_limit, memory]
    properties:
      flow_direction: {enum: [x, y], default: x, unit: "-",
                       description: "direction of the body force and of the permeability"}
      body_forces:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/positive"}
        default: [0.2, 0.4]
        unit: "N/kg"
        description: "body forces of the SPH Darcy sweep"
      sph_resolutions:
        type: array
        minItems: 1
        items: {type: integer, minimum: 8, maximum: 1024}
        default: [64]
        unit: "particles"
        description: "SPH particles across the cell in the flow direction; the first runs the Darcy sweep, the others the first body force"
      fem_rasters: {type: integer, minimum: 2, maximum: 4, default: 2, unit: "levels",
                    description: "finer FEM levels beyond the first (an image's rasters, each twice as fine; shapes: mesh levels media.fem.refinement apart)"}
      min_throat_spacings: {$ref: "#/$defs/positive", default: 4.0, unit: "spacings",
                            description: "narrowest throat allowed at every SPH resolution, in lattice spacings"}
      periodicity: {enum: [mirror, periodic, wrap], default: mirror, unit: "-",
                    description: "mirror: append the mirror image in x and y; periodic: refuse edges that differ more than edge_mismatch_limit; wrap: take the image as periodic"}
      edge_mismatch_limit: {$ref: "#/$defs/positive", default: 2.0, unit: "1",
                            description: "largest difference of opposite edges over the mean difference of neighbouring columns (rows) of a periodic image"}
      smoothing_sigma: {$ref: "#/$defs/nonnegative", default: 0.0, unit: "m",
                        description: "standard deviation of the periodic Gaussian blur before thresholding"}
      interpretation_sigma: {$ref: "#/$defs/positive", default: 1.0, unit: "pixels",
                             description: "standard deviation of the blur that makes the smooth interpretation of a segmented image (the FEM's reference beside its staircase), thresholded at the image's porosity"}
      solid: {enum: [bright, dark], default: bright, unit: "-",
              description: "which phase of an image is solid: the bright (larger) or the dark values"}
      reynolds_warning: {$ref: "#/$defs/positive", default: 1.0, unit: "1",
                         description: "pore Reynolds number u_intrinsic w / nu (w the narrowest throat) above which the log warns"}
      reynolds_limit: {$ref: "#/$defs/positive", default: 10.0, unit: "1",
                       description: "pore Reynolds number above which a body force is refused"}
      memory:
        description: "linear model of a sample job's peak memory, fitted to the study's benchmark files"
        type: object
        additionalProperties: false
        required: [base_mb, sph_mb_per_point_image, sph_mb_per_point_shapes,
                   fem_mb_per_surface_cell, limit_fraction, fem_dofs_per_surface_cell,
                   max_fem_dofs]
        properties:
          base_mb: {$ref: "#/$defs/nonnegative", default: 250.0, unit: "MB",
                    description: "memory of a job before its arrays"}
          sph_mb_per_point_image: {$ref: "#/$defs/nonnegative", default: 0.075, unit: "MB",
                                   description: "per SPH lattice point of an image sample"}
          sph_mb_per_point_shapes: {$ref: "#/$defs/nonnegative", default: 0.005, unit: "MB",
                                    description: "per SPH lattice point of a shapes sample"}
          fem_mb_per_surface_cell: {$ref: "#/$defs/nonnegative", default: 0.009, unit: "MB",
                                    description: "per unit of cell area over the square of the finest surface element size"}
          limit_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.8,
                           unit: "1", description: "largest share of this machine's memory a sample job may need"}
          fem_dofs_per_surface_cell: {$ref: "#/$defs/positive", default: 4.2, unit: "DOFs",
                                      description: "FEM degrees of freedom per unit of cell area over the square of the finest surface element size"}
          max_fem_dofs: {$ref: "#/$defs/positive", default: 1.2e+6, unit: "DOFs",
                         description: "largest FEM system of a sample: a little above the largest the direct solver was measured to factor"}
  targets:
    description: "what the study counts as met: the report's first screen marks each claim of the paper and each SPH-FEM difference against these"
    type: object
    additionalProperties: false
    required: [paper_channel_error, channel_error, cell_difference, media_difference, darcy_r2,
               paper_k_factor, sweep_difference, sweep_min_gap_spacings, study_wall_time]
    properties:
      paper_channel_error: {$ref: "#/$defs/fraction", default: 1.0e-2, unit: "1",
                            description: "the paper's claim for its channel profiles: largest max-norm error of the paper's scheme at every output time and steady"}
      channel_error: {$ref: "#/$defs/fraction", default: 3.0e-3, unit: "1",
                      description: "largest L2 error (summary norm) of the study scheme's channel profiles at every output time and steady"}
      cell_difference: {$ref: "#/$defs/fraction", default: 3.0e-2, unit: "1",
                        description: "largest |k_SPH / k_FEM - 1| and profile L2 difference of each regular cell at cells.sph.resolution"}
      media_difference: {$ref: "#/$defs/fraction", default: 5.0e-2, unit: "1",
                         description: "largest |k_SPH / k_FEM - 1| of each porous medium at media.resolution"}
      darcy_r2: {$ref: "#/$defs/fraction", default: 0.999, unit: "1",
                 description: "least R^2 of the mean velocity against the body force (tested with at least 3 body forces)"}
      paper_k_factor: {type: number, minimum: 1, default: 10.0, unit: "1",
                       description: "largest ratio between a medium's k and the paper's, either way (an order of magnitude: the geometries differ)"}
      sweep_difference: {$ref: "#/$defs/fraction", default: 1.0e-2, unit: "1",
                         description: "largest |k_SPH / k_FEM - 1| against the FEM with inertia on the square-array sweep at cells.sph.resolution, at the points whose narrowest gap is at least sweep_min_gap_spacings there"}
      sweep_min_gap_spacings: {$ref: "#/$defs/positive", default: 8.0, unit: "spacings",
                               description: "narrowest gap in lattice spacings from which a sweep point counts for sweep_difference"}
      study_wall_time: {$ref: "#/$defs/positive", default: 600.0, unit: "s",
                        description: "wall time of the whole study, first job start to last job end"}
  cluster:
    description: "what a job's resource request must cover of its measured use (porescale.resources)"
    type: object
    additionalProperties: false
    required: [request_margins]
    properties:
      request_margins:
        description: "margins of a job's request (its rule's threads and resources) over the use measured in a run's benchmark files"
        type: object
        additionalProperties: false
        required: [memory_factor, memory_overhead_mb, runtime_factor]
        properties:
          memory_factor: {type: number, minimum: 1, default: 1.5, unit: "1",
                          description: "mem_mb covers this factor times the job's measured peak memory"}
          memory_overhead_mb: {$ref: "#/$defs/nonnegative", default: 300.0, unit: "MiB",
                               description: "plus this: the Snakemake job step that a cluster job runs the rule in"}
          runtime_factor: {type: number, minimum: 1, default: 3.0, unit: "1",
                           description: "runtime covers this factor times the job's measured wall time (a slower node or hour)"}
