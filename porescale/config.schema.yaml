$schema: "https://json-schema.org/draft/2020-12/schema"
description: configuration of the SPH-vs-FEM pore-scale study (SI units)
type: object
additionalProperties: false
required: [fluid, sph, run_control, schemes, study_scheme, validation, benchmark, cells, fem,
           stability, media]

$defs:
  positive: {type: number, exclusiveMinimum: 0}
  nonnegative: {type: number, minimum: 0}
  fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
  switch: {type: boolean}
  sph_common:
    # shared by `sph` (all required) and `schemes.*` (partial overrides)
    type: object
    additionalProperties: false
    properties:
      smoothing_length_ratio: {type: number, minimum: 0.8, maximum: 2.0}
      skin_ratio: {type: number, minimum: 0, maximum: 1.0}
      sort_by_cell: {type: boolean}
      viscosity_softening: {type: number, exclusiveMinimum: 0, maximum: 1.0}
      density: {enum: [continuity, summation]}
      equation_of_state:
        type: object
        additionalProperties: false
        properties:
          gamma: {type: number, minimum: 1}
          sound_speed:
            oneOf:
              - {const: auto}
              - {type: number, exclusiveMinimum: 0}
          density_variation: {type: number, exclusiveMinimum: 0, maximum: 0.1}
          background_pressure: {type: number, minimum: 0, maximum: 10}
      artificial_stress:
        type: object
        additionalProperties: false
        properties:
          enabled: {$ref: "#/$defs/switch"}
          eps1: {$ref: "#/$defs/nonnegative"}
          eps2: {$ref: "#/$defs/nonnegative"}
          exponent: {type: integer, minimum: 1, maximum: 8}
      xsph:
        type: object
        additionalProperties: false
        properties:
          enabled: {$ref: "#/$defs/switch"}
          eps: {type: number, minimum: 0, maximum: 1}
      transport_velocity:
        type: object
        additionalProperties: false
        properties:
          enabled: {$ref: "#/$defs/switch"}
          background_pressure: {type: number, exclusiveMinimum: 0, maximum: 100}
      wall_repulsion:
        type: object
        additionalProperties: false
        properties:
          enabled: {$ref: "#/$defs/switch"}
          strength: {$ref: "#/$defs/nonnegative"}
          cutoff_ratio: {type: number, exclusiveMinimum: 0, maximum: 1.0}
          p1: {type: number, exclusiveMinimum: 0}
          p2: {type: number, exclusiveMinimum: 0}
      no_slip:
        type: object
        additionalProperties: false
        properties:
          mode: {enum: [adami, quadratic]}
          max_ratio: {type: number, minimum: 1, maximum: 10}
          min_distance: {type: number, exclusiveMinimum: 0, maximum: 1}
      time_step:
        type: object
        additionalProperties: false
        properties:
          mode: {enum: [auto, fixed]}
          fixed: {$ref: "#/$defs/positive"}
          max_factor: {type: number, minimum: 1}
          allow_unstable: {$ref: "#/$defs/switch"}
          cfl: {type: number, exclusiveMinimum: 0, maximum: 1}
          viscous: {type: number, exclusiveMinimum: 0, maximum: 1}
          force: {type: number, exclusiveMinimum: 0, maximum: 1}
      guard:
        type: object
        additionalProperties: false
        properties:
          check_every: {type: integer, minimum: 1}
          max_density_deviation: {type: number, exclusiveMinimum: 0, maximum: 1}
          max_mach: {type: number, exclusiveMinimum: 0, maximum: 1}

properties:
  fluid:
    type: object
    additionalProperties: false
    required: [density, kinematic_viscosity]
    properties:
      density: {$ref: "#/$defs/positive"}
      kinematic_viscosity: {$ref: "#/$defs/positive"}
  sph:
    allOf:
      - {$ref: "#/$defs/sph_common"}
      - required: [smoothing_length_ratio, skin_ratio, sort_by_cell, viscosity_softening, density,
                   equation_of_state,
                   artificial_stress, xsph, transport_velocity, wall_repulsion, no_slip,
                   time_step, guard]
        properties:
          equation_of_state: {required: [gamma, sound_speed, density_variation,
                                         background_pressure]}
          artificial_stress: {required: [enabled, eps1, eps2, exponent]}
          xsph: {required: [enabled, eps]}
          transport_velocity: {required: [enabled, background_pressure]}
          wall_repulsion: {required: [enabled, strength, cutoff_ratio, p1, p2]}
          no_slip: {required: [mode, max_ratio, min_distance]}
          time_step: {required: [mode, fixed, max_factor, allow_unstable, cfl, viscous, force]}
          guard: {required: [check_every, max_density_deviation, max_mach]}
  run_control:
    type: object
    additionalProperties: false
    required: [stop, end_time, steps, max_time, sample_interval, steady_tolerance,
               steady_consecutive, steady_window, progress_interval]
    properties:
      stop: {enum: [steady, time, steps]}
      end_time: {$ref: "#/$defs/positive"}
      steps: {type: integer, minimum: 1}
      max_time: {$ref: "#/$defs/positive"}
      sample_interval: {$ref: "#/$defs/positive"}
      steady_tolerance: {$ref: "#/$defs/fraction"}
      steady_consecutive: {type: integer, minimum: 1}
      # the relaxation fit has three parameters (sphcore.simulation.SteadyDetector)
      steady_window: {type: integer, minimum: 4}
      progress_interval: {$ref: "#/$defs/positive"}
  schemes:
    type: object
    additionalProperties: {$ref: "#/$defs/sph_common"}
  study_scheme: {type: string}
  channel_overrides: {$ref: "#/$defs/sph_common"}
  validation:
    type: object
    additionalProperties: false
    required: [width, resolution, convergence_resolutions, output_times, series_terms,
               poiseuille, couette]
    properties:
      width: {$ref: "#/$defs/positive"}
      resolution: {type: integer, minimum: 8, maximum: 1000}
      convergence_resolutions:
        type: array
        minItems: 2
        items: {type: integer, minimum: 8, maximum: 1000}
      output_times:
        type: array
        items: {$ref: "#/$defs/positive"}
      series_terms: {type: integer, minimum: 10}
      poiseuille:
        type: object
        additionalProperties: false
        required: [body_force]
        properties:
          body_force: {$ref: "#/$defs/positive"}
      couette:
        type: object
        additionalProperties: false
        required: [wall_velocity]
        properties:
          wall_velocity: {type: number, not: {const: 0}}
  benchmark:
    type: object
    additionalProperties: false
    required: [resolutions, threads, steps, paper_steps]
    properties:
      steps: {type: integer, minimum: 10}
      paper_steps: {type: integer, minimum: 1}
      resolutions:
        type: array
        items: {type: integer, minimum: 8, maximum: 1000}
      threads:
        type: array
        items: {type: integer, minimum: 1}
      peers:
        type: object
        additionalProperties: false
        required: [pysph_version, resolution, threads, steps, repeats, end_time,
                   sample_interval, error_thresholds]
        properties:
          pysph_version: {type: string}
          resolution: {type: integer, minimum: 8, maximum: 400}
          threads:
            type: array
            minItems: 1
            items: {type: integer, minimum: 1}
          steps: {type: integer, minimum: 10}
          repeats: {type: integer, minimum: 1}
          end_time: {$ref: "#/$defs/positive"}
          sample_interval: {$ref: "#/$defs/positive"}
          error_thresholds:
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, maximum: 1}
  cells:
    type: object
    additionalProperties: false
    required: [size, body_force, porosity_tolerance, profile_points, sph, lattice_fem, square,
               cylinder]
    properties:
      size: {$ref: "#/$defs/positive"}
      body_force: {$ref: "#/$defs/positive"}
      porosity_tolerance: {$ref: "#/$defs/fraction"}
      profile_points: {type: integer, minimum: 3}
      sph:
        type: object
        additionalProperties: false
        required: [resolutions, resolution, min_throat_spacings, run_control, average_time,
                   min_average_time, average_tolerance, profile_snapshots]
        properties:
          min_throat_spacings: {$ref: "#/$defs/positive"}
          resolutions:
            type: array
            minItems: 1
            items: {type: integer, minimum: 8, maximum: 1024}
          resolution: {type: integer, minimum: 8, maximum: 1024}
          run_control:
            # partial override of the top-level run_control for the cell runs
            type: object
            additionalProperties: false
            properties:
              steady_tolerance: {$ref: "#/$defs/fraction"}
              max_time: {$ref: "#/$defs/positive"}
              steady_window: {type: integer, minimum: 4}
              sample_interval: {$ref: "#/$defs/positive"}
          average_time: {$ref: "#/$defs/positive"}
          min_average_time: {$ref: "#/$defs/positive"}
          average_tolerance: {$ref: "#/$defs/nonnegative"}
          profile_snapshots: {type: integer, minimum: 1, maximum: 100}
          smoothing_check:
            type: object
            additionalProperties: false
            required: [cells, smoothing_length_ratio, resolutions]
            properties:
              cells:
                type: array
                items: {enum: [square, cylinder]}
              smoothing_length_ratio: {type: number, minimum: 0.8, maximum: 2.0}
              resolutions:
                type: array
                items: {type: integer, minimum: 8, maximum: 1024}
      lattice_fem:
        type: object
        additionalProperties: false
        required: [max_size, size_spacings, surface_spacings, corner_spacings,
                   surface_distance]
        properties:
          max_size: {$ref: "#/$defs/positive"}
          size_spacings: {$ref: "#/$defs/positive"}
          surface_spacings: {$ref: "#/$defs/positive"}
          corner_spacings: {$ref: "#/$defs/positive"}
          surface_distance: {$ref: "#/$defs/positive"}
      square:
        type: object
        additionalProperties: false
        required: [side, porosity]
        properties:
          side: {$ref: "#/$defs/positive"}
          porosity: {$ref: "#/$defs/fraction"}
      cylinder:
        type: object
        additionalProperties: false
        required: [diameter, porosity]
        properties:
          diameter: {$ref: "#/$defs/positive"}
          porosity: {$ref: "#/$defs/fraction"}
  fem:
    type: object
    additionalProperties: false
    required: [order, mesh, levels, refinement, accept_rel_error, navier_stokes, square_array]
    properties:
      order: {enum: [1, 2]}
      mesh:
        type: object
        additionalProperties: false
        required: [base_size, surface_ratio, surface_distance, corner_ratio]
        properties:
          base_size: {$ref: "#/$defs/positive"}
          surface_ratio: {type: number, exclusiveMinimum: 0, maximum: 1}
          surface_distance: {$ref: "#/$defs/positive"}
          corner_ratio: {type: number, exclusiveMinimum: 0, maximum: 1}
      levels: {type: integer, minimum: 3, maximum: 8}
      refinement: {type: number, exclusiveMinimum: 1}
      accept_rel_error: {$ref: "#/$defs/fraction"}
      navier_stokes:
        type: object
        additionalProperties: false
        required: [picard_tolerance, max_iterations]
        properties:
          picard_tolerance: {$ref: "#/$defs/fraction"}
          max_iterations: {type: integer, minimum: 1}
      square_array:
        type: object
        additionalProperties: false
        required: [level, solid_fractions, reference_drag]
        properties:
          level: {type: integer, minimum: 0}
          solid_fractions:
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.785}
          reference_drag:
            type: array
            items: {$ref: "#/$defs/positive"}
  stability:
    type: object
    additionalProperties: false
    required: [resolution, end_time, error_bound, seed, sweeps, cylinder, required_margin,
               measured_region, viscous_check]
    properties:
      resolution: {type: integer, minimum: 8, maximum: 200}
      end_time: {$ref: "#/$defs/positive"}
      error_bound: {$ref: "#/$defs/positive"}
      seed: {type: integer, minimum: 0}
      required_margin: {type: number, minimum: 1}
      viscous_check:
        type: object
        additionalProperties: false
        required: [resolution, end_time, time_step_factor]
        properties:
          resolution: {type: integer, minimum: 8, maximum: 400}
          end_time: {$ref: "#/$defs/positive"}
          time_step_factor:
            type: array
            minItems: 1
            items: {$ref: "#/$defs/positive"}
      measured_region:
        type: object
        additionalProperties: false
        required: [courant, fourier, compressibility]
        properties:
          courant: {$ref: "#/$defs/positive"}
          fourier: {$ref: "#/$defs/positive"}
          force_number: {$ref: "#/$defs/positive"}
          compressibility: {$ref: "#/$defs/positive"}
      sweeps:
        type: object
        additionalProperties: false
        properties:
          time_step_factor: {type: array, items: {$ref: "#/$defs/positive"}}
          mach: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1}}
          reynolds: {type: array, items: {$ref: "#/$defs/positive"}}
          h_over_dx: {type: array, items: {type: number, minimum: 0.8, maximum: 2.0}}
          disorder: {type: array, items: {type: number, minimum: 0, maximum: 0.5}}
          artificial_stress: {type: array, items: {enum: [0, 1]}}
          xsph: {type: array, items: {enum: [0, 1]}}
          wall_repulsion: {type: array, items: {enum: [0, 1]}}
          transport_velocity: {type: array, items: {enum: [0, 1]}}
          long_run: {type: array, items: {type: number, minimum: 1}}
      cylinder:
        type: object
        additionalProperties: false
        required: [resolution, end_time, error_bound, sweeps]
        properties:
          resolution: {type: integer, minimum: 8, maximum: 200}
          end_time: {$ref: "#/$defs/positive"}
          error_bound: {$ref: "#/$defs/positive"}
          sweeps:
            type: object
            additionalProperties: false
            properties:
              time_step_factor: {type: array, items: {$ref: "#/$defs/positive"}}
              mach: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1}}
              reynolds: {type: array, items: {$ref: "#/$defs/positive"}}
              h_over_dx: {type: array, items: {type: number, minimum: 0.8, maximum: 2.0}}
              disorder: {type: array, items: {type: number, minimum: 0, maximum: 0.5}}
              artificial_stress: {type: array, items: {enum: [0, 1]}}
              xsph: {type: array, items: {enum: [0, 1]}}
              wall_repulsion: {type: array, items: {enum: [0, 1]}}
              transport_velocity: {type: array, items: {enum: [0, 1]}}
              long_run: {type: array, items: {type: number, minimum: 1}}
  media:
    type: object
    additionalProperties: false
    required: [cell_size, porosity, resolution, body_forces, min_throat_spacings, berea,
               random, run_control, average_time, min_average_time, average_tolerance, fem,
               check_resolutions]
    properties:
      check_resolutions:
        type: array
        items: {type: integer, minimum: 8, maximum: 1024}
      cell_size: {$ref: "#/$defs/positive"}
      porosity: {$ref: "#/$defs/fraction"}
      resolution: {type: integer, minimum: 8, maximum: 1024}
      body_forces:
        type: array
        minItems: 2
        items: {$ref: "#/$defs/positive"}
      min_throat_spacings: {$ref: "#/$defs/positive"}
      berea:
        type: object
        additionalProperties: false
        required: [image, voxel_size, window_origin, smoothing_sigma, fem_rasters]
        properties:
          image: {type: string, minLength: 1}
          voxel_size: {$ref: "#/$defs/positive"}
          window_origin:
            type: array
            minItems: 2
            maxItems: 2
            items: {type: integer, minimum: 0}
          smoothing_sigma: {$ref: "#/$defs/nonnegative"}
          fem_rasters:
            type: array
            items: {type: integer, minimum: 8, maximum: 1024}
      random:
        type: object
        additionalProperties: false
        required: [diameter, seed, min_gap_spacings]
        properties:
          diameter:
            oneOf:
              - {const: from_berea}
              - {type: number, exclusiveMinimum: 0}
          seed: {type: integer, minimum: 0}
          min_gap_spacings: {$ref: "#/$defs/nonnegative"}
      run_control:
        type: object
        additionalProperties: false
        properties:
          steady_tolerance: {$ref: "#/$defs/fraction"}
          max_time: {$ref: "#/$defs/positive"}
          steady_window: {type: integer, minimum: 4}
          sample_interval: {$ref: "#/$defs/positive"}
      average_time: {$ref: "#/$defs/positive"}
      min_average_time: {$ref: "#/$defs/positive"}
      average_tolerance: {$ref: "#/$defs/nonnegative"}
      fem:
        type: object
        additionalProperties: false
        required: [size, surface_size, surface_distance, corner_size, refinement]
        properties:
          size: {$ref: "#/$defs/positive"}
          surface_size: {$ref: "#/$defs/positive"}
          surface_distance: {$ref: "#/$defs/positive"}
          corner_size: {$ref: "#/$defs/positive"}
          refinement: {type: number, exclusiveMinimum: 1}
