# Small configuration that exercises every rule in about a minute (tests/test_workflow_e2e.py):
# coarse resolutions, a loose steady tolerance, a 3-level FEM ladder, two sweep points.
# Used as an override: snakemake --configfile config/test.yaml (merged over config.yaml).
validation:
  resolution: 12
  convergence_resolutions: [12, 16]
run_control:
  steady_tolerance: 1.0e-2
  steady_window: 10
  max_time: 2.0
  progress_interval: 60.0
benchmark:
  resolutions: [12]
  threads: [1]
  steps: 50
  paper_steps: 300
fem:
  levels: 3
  accept_rel_error: 0.05
  mesh:
    base_size: 4.0e-4
  square_array:
    level: 0
    solid_fractions: [0.1, 0.4]
    reference_drag: [24.83, 217.89]
stability:
  end_time: 0.1
  sweeps:
    time_step_factor: [1.0, 4.0]
    mach: [0.1]
    reynolds: [1]
    h_over_dx: [1.1]
    disorder: [0.02]
    artificial_stress: [0]
    xsph: [0]
    wall_repulsion: [0]
    long_run: [2]
  viscous_check: {resolution: 24, end_time: 0.02, time_step_factor: [1.0]}
  cylinder:                      # every key listed: unlisted ones would merge from the defaults
    resolution: 16
    end_time: 0.1
    sweeps:
      time_step_factor: [1.0, 4.0]
      mach: [0.03]
      reynolds: [1]
      h_over_dx: [1.1]
      disorder: [0.05]
      artificial_stress: [1]
      xsph: [0]
      wall_repulsion: [0]
      transport_velocity: [0]
      long_run: [2]
    viscous_check: {solid_fraction: 0.1, resolution: 16, end_time: 0.02, time_step_factor: [1.0]}
cells:
  sph:
    resolutions: [16, 24]
    resolution: 24
    run_control: {steady_tolerance: 2.0e-2, max_time: 1.0}
    average_time: 0.05
    min_average_time: 0.03
    profile_snapshots: 2
    smoothing_check: {cells: [cylinder], smoothing_length_ratio: 1.3, resolutions: [16, 24]}
  square_array_sph: {solid_fractions: [0.1, 0.4], resolutions: [16], sweep_resolutions: [16, 24]}
media:
  resolution: 32
  berea: {fem_rasters: [64, 128]}
  body_forces: [0.2, 0.4]
  check_resolutions: [64]
  min_throat_spacings: 3.0
  random: {min_gap_spacings: 3.0, seed: 3}   # seed 0 jams at 32 across with this gap
  run_control: {steady_tolerance: 2.0e-2, max_time: 1.0}
  average_time: 0.05
  min_average_time: 0.03
  fem: {size: 5.0e-5, surface_size: 2.5e-5, corner_size: 5.0e-6}
# one user sample (porescale.samples): a 32-pixel PNG of three discs of a periodic packing
samples:
  - name: discs
    image: tests/data/discs_32.png
    pixel_size: 3.125e-5
    periodicity: periodic
    sph_resolutions: [32]
