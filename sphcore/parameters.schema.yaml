# Parameters of the SPH solver: the `fluid`, `sph` and `run_control` sections of a study
# configuration, each key with its default, unit and a one-line description. This file is
# the one source of those defaults: sphcore.simulation.Scheme and Control take theirs from
# it, and the study's schema (porescale/config.schema.yaml) includes these definitions.
# unit "1": dimensionless; unit "-": a choice or a switch.
$defs:
  fluid:
    type: object
    additionalProperties: false
    required: [density, kinematic_viscosity]
    properties:
      density: {type: number, exclusiveMinimum: 0, default: 1000.0, unit: kg/m^3,
                description: "rest density rho0 of the fluid (water)"}
      kinematic_viscosity: {type: number, exclusiveMinimum: 0, default: 1.0e-6, unit: m^2/s,
                            description: "kinematic viscosity nu"}

  sph_overrides:
    # every key optional: a named scheme (schemes.*) or channel_overrides changes some of
    # them; `sph` below requires them all
    type: object
    additionalProperties: false
    properties:
      smoothing_length_ratio: {type: number, minimum: 0.8, maximum: 2.0, default: 1.1,
                               unit: "1", description: "smoothing length h / particle spacing dx"}
      skin_ratio: {type: number, minimum: 0, maximum: 1.0, default: 0.2, unit: "1",
                   description: "Verlet-list skin / h; the lists are rebuilt once a pair's distance may have changed by the skin"}
      sort_by_cell: {type: boolean, default: true, unit: "-",
                     description: "put the fluid particles back in lattice order at each list rebuild (memory locality)"}
      viscosity_softening: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.01,
                            unit: "1", description: "eta^2 / h^2 of the Morris viscous term"}
      compiled_terms: {enum: [used, all], default: used, unit: "-",
                       description: "the optional terms the pair loops are compiled with: used (the terms that are off compiled out) or all (the terms that are off at zero strength, the same results to round-off: runs that switch terms on and off then share one compiled variant; porescale's stability sweeps that switch a term always take it)"}
      density: {enum: [continuity, summation], default: continuity, unit: "-",
                description: "density from the continuity equation or by summation rho = sum m W"}
      equation_of_state:
        type: object
        additionalProperties: false
        properties:
          gamma: {type: number, minimum: 1, default: 7.0, unit: "1",
                  description: "exponent of the Tait equation of state"}
          sound_speed:
            oneOf:
              - {const: auto}
              - {type: number, exclusiveMinimum: 0}
            default: auto
            unit: m/s
            description: "artificial sound speed c_s, or auto: the Morris criteria for the scene"
          density_variation: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.01,
                              unit: "1", description: "allowed relative density variation delta (auto sound speed)"}
          background_pressure: {type: number, minimum: 0, maximum: 10, default: 0.0,
                                unit: "P0", description: "constant added to every pressure, in units of the Tait P0"}
      artificial_stress:
        type: object
        additionalProperties: false
        properties:
          enabled: {type: boolean, default: true, unit: "-",
                    description: "Monaghan's artificial stress against the tensile instability"}
          eps1: {type: number, minimum: 0, default: 0.2, unit: "1",
                 description: "coefficient of the artificial stress at negative pressure"}
          eps2: {type: number, minimum: 0, default: 0.05, unit: "1",
                 description: "coefficient of the artificial stress where both pressures are positive"}
          exponent: {type: integer, minimum: 1, maximum: 8, default: 3, unit: "1",
                     description: "exponent n of f_ij^n = (W(r) / W(dx))^n"}
      xsph:
        type: object
        additionalProperties: false
        properties:
          enabled: {type: boolean, default: true, unit: "-",
                    description: "XSPH velocity smoothing of the particle motion"}
          eps: {type: number, minimum: 0, maximum: 1, default: 0.3, unit: "1",
                description: "XSPH coefficient"}
      implicit_viscosity:
        type: object
        additionalProperties: false
        properties:
          enabled: {type: boolean, default: false, unit: "-",
                    description: "the viscous term at the new velocity (Crank-Nicolson, Jacobi sweeps): lifts the viscous time-step limit"}
          sweeps: {type: integer, minimum: 1, maximum: 50, default: 1, unit: sweeps,
                   description: "Jacobi sweeps of the implicit viscous solve per step"}
          min_step_ratio: {type: number, minimum: 1, maximum: 100, default: 1.3, unit: "1",
                           description: "taken only where its time step is at least this many times the explicit one (an implicit step costs 1.2-1.3 explicit ones)"}
      transport_velocity:
        type: object
        additionalProperties: false
        properties:
          enabled: {type: boolean, default: false, unit: "-",
                    description: "Adami et al. (2013) transport velocity: a background pressure that moves the particles only"}
          background_pressure: {type: number, exclusiveMinimum: 0, maximum: 100, default: 1.0,
                                unit: "rho0 c_s^2", description: "background pressure p_b of the transport velocity"}
          courant: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.3, unit: "1",
                    description: "Courant number C of the drift's time scale dt_a = C h / (c_s + V) in its coefficient (dt_a / 2) p_b: a model constant, apart from the time step's cfl"}
      wall_repulsion:
        type: object
        additionalProperties: false
        properties:
          enabled: {type: boolean, default: true, unit: "-",
                    description: "Lennard-Jones repulsion from walls and solid particles"}
          strength: {type: number, minimum: 0, default: 1.0, unit: "V^2",
                     description: "repulsion strength D in units of the scene's velocity scale squared"}
          cutoff_ratio: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.5,
                         unit: "1", description: "repulsion cutoff r0 / dx"}
          p1: {type: number, exclusiveMinimum: 0, default: 12, unit: "1",
               description: "repulsive exponent of the Lennard-Jones force; greater than p2"}
          p2: {type: number, exclusiveMinimum: 0, default: 4, unit: "1",
               description: "attractive exponent of the Lennard-Jones force (below p1)"}
      no_slip:
        type: object
        additionalProperties: false
        properties:
          mode: {enum: [adami, quadratic], default: adami, unit: "-",
                 description: "no-slip at solids: Adami's mirror of the Shepard mean, or a fit extrapolated to the true surface"}
          max_ratio: {type: number, minimum: 1, maximum: 10, default: 6.0, unit: "1",
                      description: "cap of the linear extrapolation ratio d_solid / d_fluid"}
          min_distance: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.05,
                         unit: dx, description: "fluid distances to the surface below this count as it"}
          min_spread: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.25, unit: dx,
                       description: "least spread of the fluid neighbours' surface distances for the quadratic fit (else the linear extrapolation)"}
      time_step:
        type: object
        additionalProperties: false
        properties:
          mode: {enum: [auto, fixed], default: auto, unit: "-",
                 description: "auto: the minimum of the criteria below; fixed: time_step.fixed"}
          fixed: {type: number, exclusiveMinimum: 0, default: 1.0e-4, unit: s,
                  description: "time step of mode fixed; run_control.sample_interval must be a whole multiple of it"}
          max_factor: {type: number, minimum: 1, default: 2.0, unit: "1",
                       description: "a fixed time step above this times the automatic one is refused"}
          allow_unstable: {type: boolean, default: false, unit: "-",
                           description: "run a fixed time step beyond max_factor anyway"}
          cfl: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5, unit: "1",
                description: "acoustic criterion dt <= cfl h / (c_s + V)"}
          viscous: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.15, unit: "1",
                    description: "viscous criterion dt <= viscous h^2 / nu"}
          viscous_solid: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.08, unit: "1",
                          description: "in its place in a scene with solid particles under the no-slip extrapolated to the surface, whose extrapolation stiffens the fluid's coupling to the solid"}
          viscous_implicit: {type: number, exclusiveMinimum: 0, maximum: 2, default: 0.5, unit: "1",
                             description: "with implicit_viscosity, the criterion dt <= viscous_implicit h^2 / nu in place of viscous: the bound of its solve's fixed number of Jacobi sweeps"}
          force: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.25, unit: "1",
                  description: "body-force criterion dt <= force sqrt(h / |b|)"}
      guard:
        type: object
        additionalProperties: false
        properties:
          check_every: {type: integer, minimum: 1, default: 10, unit: steps,
                        description: "steps between divergence checks"}
          max_density_deviation: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.05,
                                  unit: "1", description: "|rho / rho0 - 1| above this stops the run"}
          max_mach: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5, unit: "1",
                     description: "|v| / c_s above this stops the run"}

  sph:
    allOf:
      - {$ref: "#/$defs/sph_overrides"}
      - required: [smoothing_length_ratio, skin_ratio, sort_by_cell, viscosity_softening,
                   compiled_terms, density,
                   equation_of_state, artificial_stress, xsph, implicit_viscosity, transport_velocity,
                   wall_repulsion, no_slip, time_step, guard]
        properties:
          equation_of_state: {required: [gamma, sound_speed, density_variation,
                                         background_pressure]}
          artificial_stress: {required: [enabled, eps1, eps2, exponent]}
          xsph: {required: [enabled, eps]}
          implicit_viscosity: {required: [enabled, sweeps, min_step_ratio]}
          transport_velocity: {required: [enabled, background_pressure, courant]}
          wall_repulsion: {required: [enabled, strength, cutoff_ratio, p1, p2]}
          no_slip: {required: [mode, max_ratio, min_distance, min_spread]}
          time_step: {required: [mode, fixed, max_factor, allow_unstable, cfl, viscous,
                                 viscous_solid, viscous_implicit, force]}
          guard: {required: [check_every, max_density_deviation, max_mach]}

  run_control:
    type: object
    additionalProperties: false
    required: [stop, end_time, steps, max_time, sample_interval, steady_tolerance,
               steady_consecutive, steady_window, progress_interval]
    properties:
      stop: {enum: [steady, time, steps], default: steady, unit: "-",
             description: "stop at steady state, at end_time, or after steps"}
      end_time: {type: number, exclusiveMinimum: 0, default: 1.0, unit: s,
                 description: "simulated time of a run with stop time"}
      steps: {type: integer, minimum: 1, default: 6000, unit: steps,
              description: "steps of a run with stop steps"}
      max_time: {type: number, exclusiveMinimum: 0, default: 5.0, unit: s,
                 description: "a run with stop steady that is not steady by then fails"}
      sample_interval: {type: number, exclusiveMinimum: 0, default: 0.01, unit: s,
                        description: "simulated time between mean-velocity samples and outputs"}
      steady_tolerance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
                         default: 1.0e-4, unit: "1",
                         description: "estimated remaining relative change of the mean velocity at steady state"}
      steady_consecutive: {type: integer, minimum: 1, default: 3, unit: samples,
                           description: "samples in a row below the steady tolerance"}
      # the relaxation fit has three parameters (sphcore.steady.SteadyDetector)
      steady_window: {type: integer, minimum: 4, default: 20, unit: samples,
                      description: "samples in the exponential-relaxation fit of the steady test"}
      progress_interval: {type: number, exclusiveMinimum: 0, default: 5.0, unit: s (wall),
                          description: "wall-clock seconds between progress lines in the logs"}
