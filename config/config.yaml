# Every physical and numerical parameter of the study. SI units: m, s, kg, Pa, N/kg.
# Validated before any job runs against porescale/config.schema.yaml, which includes the
# solver's sphcore/parameters.schema.yaml (fluid, sph, run_control); both give each key's
# default, unit and description. Each comment below: what the key is [unit], allowed range;
# "dx" is the initial particle spacing, "h" the smoothing length. The reasons for a value
# are in docs/decisions.md (D<n>). Defaults are the paper's values (../shared/PAPER.md)
# unless a comment says otherwise.

fluid:
  density: 1000.0                # rest density rho0 [kg/m^3], > 0 (water)
  kinematic_viscosity: 1.0e-6    # nu [m^2/s], > 0

# The base SPH scheme: the paper's. `schemes` below override parts of it.
sph:
  smoothing_length_ratio: 1.1    # h / dx [1], 0.8-2.0 (paper: 1.1, fixed)
  skin_ratio: 0.2                # Verlet-list skin / h [1], 0-1; lists rebuilt once a pair's
                                 # distance may have changed by the skin; see D22, D59
  sort_by_cell: true             # fluid particles back in lattice order at each list rebuild
                                 # [switch]; see D27
  viscosity_softening: 0.01      # eta^2 / h^2 of the Morris viscous term [1], (0, 1]; D10
  compiled_terms: used           # used: the pair loops compiled without the terms that are off;
                                 # all: with them at zero strength (the same results to
                                 # round-off, one compiled variant for runs that switch terms;
                                 # the stability sweeps that switch a term always take it)
                                 # [-]; see D66
  density: continuity            # continuity (paper) | summation (rho = sum m W); see D11
  equation_of_state:
    gamma: 7.0                   # Tait exponent [1], >= 1
    sound_speed: auto            # c_s [m/s], > 0, or auto: the Morris criteria; see D16
    density_variation: 0.01      # delta, relative density variation the auto c_s allows
                                 # [1], (0, 0.1]
    background_pressure: 0.0     # added to every pressure [units of P0], 0-10 (paper: none)
  artificial_stress:             # Monaghan (2000) against the tensile instability; see D13
    enabled: true                # [switch]
    eps1: 0.2                    # coefficient at negative pressure [1], >= 0
    eps2: 0.05                   # coefficient where both pressures are positive [1], >= 0
    exponent: 3                  # n in f_ij^n [1], integer 1-8
  xsph:                          # XSPH smoothing of the particle motion
    enabled: true                # [switch]
    eps: 0.3                     # XSPH coefficient [1], 0-1
  implicit_viscosity:            # the viscous term at the new velocity (Crank-Nicolson)
    enabled: false               # [switch]; on, the viscous time-step limit does not apply
    sweeps: 1                    # Jacobi sweeps of its solve per step [sweeps], 1-50
    min_step_ratio: 1.3          # taken only where its dt is at least this x the explicit dt
                                 # (an implicit step costs 1.2-1.3 explicit ones) [1], >= 1
  transport_velocity:            # Adami et al. (2013) particle transport (paper: none); D12
    enabled: false               # [switch]
    background_pressure: 1.0     # p_b [units of rho0 c_s^2], (0, 100]; moves particles only
    courant: 0.3                 # C of the drift coefficient (dt_a / 2) p_b, dt_a = C h / (c_s + V)
                                 # [1], (0, 1]: a model constant, apart from time_step.cfl
  wall_repulsion:                # Lennard-Jones repulsion from walls and solid particles
    enabled: true                # [switch]
    strength: 1.0                # D [units of the scene's velocity scale squared], >= 0
    cutoff_ratio: 0.5            # r0 / dx [1], (0, 1]
    p1: 12                       # repulsive exponent [1], > 0 and > p2
    p2: 4                        # attractive exponent [1], > 0
  no_slip:                       # no-slip at solid skeletons; see D14
    mode: adami                  # adami (minus the fluid's Shepard mean) | quadratic (fit
                                 # extrapolated to the true surface)
    max_ratio: 6.0               # cap of the extrapolation ratio d_solid / d_fluid [1], 1-10
    min_distance: 0.05           # fluid distances to the surface below this count as it
                                 # [dx], (0, 1]; see D55
    min_spread: 0.25             # least spread of a solid particle's fluid neighbours'
                                 # surface distances for the quadratic fit [dx], (0, 1]
  time_step:                     # see D16
    mode: auto                   # auto: the least of the criteria below | fixed: `fixed`
    fixed: 1.0e-4                # dt of mode fixed [s], > 0, a divisor of
                                 # run_control.sample_interval (paper: 1e-4)
    max_factor: 2.0              # a fixed dt above this x the automatic one is refused
                                 # [1], >= 1
    allow_unstable: false        # true: run a fixed dt beyond max_factor anyway [switch]
    cfl: 0.5                     # dt <= cfl h / (c_s + V) [1], (0, 1]; see D49
    viscous: 0.15                # dt <= viscous h^2 / nu [1], (0, 1]
    viscous_solid: 0.08          # in its place in scenes with solid particles under the
                                 # quadratic no-slip, whose extrapolation stiffens the
                                 # coupling [1], (0, 1]; see D55
    viscous_implicit: 0.5        # in its place with implicit_viscosity: the bound of the
                                 # solve's Jacobi sweeps [1], (0, 2]; see D48
    force: 0.25                  # dt <= force sqrt(h / |b|) [1], (0, 1]
  guard:                         # divergence guard; see D19
    check_every: 10              # steps between checks [steps], >= 1
    max_density_deviation: 0.05  # |rho/rho0 - 1| above this stops the run [1], (0, 1]
    max_mach: 0.5                # |v| / c_s above this stops the run [1], (0, 1]

# When an SPH run stops and how it is sampled; cells.sph and media override parts. See D17.
run_control:
  stop: steady                   # steady | time (at end_time) | steps (after `steps`)
  end_time: 1.0                  # simulated time of stop: time [s], > 0
  steps: 6000                    # steps of stop: steps [steps], >= 1
  max_time: 5.0                  # a steady run not steady by then fails [s], > 0
  sample_interval: 0.01          # simulated time between mean-velocity samples and outputs
                                 # [s], > 0
  steady_tolerance: 1.0e-4       # estimated remaining relative change of the mean velocity
                                 # at steady state [1], (0, 1)
  steady_consecutive: 3          # samples in a row below the tolerance [samples], >= 1
  steady_window: 20              # samples in the exponential-relaxation fit [samples], >= 4
  progress_interval: 5.0         # wall seconds between progress lines in the logs [s], > 0

# Named partial overrides of `sph` (deep-merged over it). `study_scheme` is the one every
# SPH job of the study uses; the validation also runs `paper` beside it.
schemes:
  paper:
    time_step: {mode: fixed}     # the paper's fixed 1e-4 s
  corrected:                     # the changes from the paper's scheme:
    viscosity_softening: 1.0e-4  # see D10
    density: summation           # see D11
    transport_velocity: {enabled: true}   # see D12
    artificial_stress: {enabled: false}   # see D13
    no_slip: {mode: quadratic}   # see D14
    implicit_viscosity: {enabled: true}   # where the viscous limit would set dt; see D48
study_scheme: corrected          # a key of `schemes`
# The study scheme in the straight channels (validation, benchmark, peer comparison,
# channel stability study): the terms a laminar channel between mirror walls does not need,
# off and so compiled out (D15), and the channel kind's own sound speed.
channel_overrides:
  # the channel kind's compressibility edge is 0.288 (stability.measured_region): 0.02 keeps
  # a margin of 14 and lets the implicit viscous bound set dt from 40 across; see D62
  equation_of_state: {density_variation: 0.02}
  sort_by_cell: false
  artificial_stress: {enabled: false}
  xsph: {enabled: false}
  wall_repulsion: {enabled: false}
  transport_velocity: {enabled: false}

# Channel validation (paper section 2): Poiseuille and Couette start-up flows against their
# series solutions.
validation:
  width: 1.0e-3                  # L, channel width and periodic length [m], > 0
  resolution: 40                 # particles across the channel reported [particles], 8-1000
                                 # (paper: 40)
  convergence_resolutions: [20, 40, 80]   # resolution ladder [particles], >= 2 values,
                                          # 8-1000 each; see D37
  output_times: [0.01, 0.1]      # profiles compared with the series solution [s], > 0,
                                 # multiples of run_control.sample_interval
  series_terms: 400              # terms of the series solutions [terms], >= 10
  poiseuille:
    body_force: 0.02             # b in x [N/kg], > 0 (also the benchmark's and the channel
                                 # stability study's)
  couette:
    wall_velocity: 2.5e-3        # V0 of the upper plate [m/s], nonzero

# Speed of the SPH solver on the Poiseuille channel (porescale.benchmark); see D42.
benchmark:
  resolutions: [40, 80]          # particles across of each timed case [particles], 8-1000
  threads: [1, 2]                # thread counts each case is timed on [threads], >= 1
  steps: 2000                    # steps of each timed run [steps], >= 10
  paper_steps: 6000              # steps of the paper's own settings run (paper scheme, fixed
                                 # dt) [steps], >= 1
  # a previous study's results/benchmark/runtime_vs_error.csv, drawn in grey beside this
  # study's SPH points in the run-time-against-error figure: table [-], a path from the
  # project root ("" for none); label [-], what that study was, in the legend
  previous_study:
    table: workflow/report/previous_study/runtime_vs_error.csv
    label: "code of 6698506, before implicit viscosity (1,561 steps/s at 40 x 40)"
  # `snakemake benchmark_peers` (not in the default run): PySPH's Poiseuille example (TVF)
  # on the same channel, installed from PyPI into its own environment (.peers/); see D41
  peers:
    pysph_version: "1.0b2"       # PySPH version installed [-]
    resolution: 40               # particles across the channel [particles], 8-400
    threads: [1, 2]              # thread counts of the throughput runs [threads], >= 1
    steps: 2000                  # steps per timed throughput run [steps], >= 10
    repeats: 3                   # timed runs per case, the fastest kept [runs], >= 1
    end_time: 1.0                # simulated time of the accuracy-against-time runs [s], > 0
    sample_interval: 0.01        # simulated time between saved velocity fields [s], > 0
    error_thresholds: [0.01, 0.006, 0.003]   # steady-profile errors (SUMMARY.md norm) whose
                                             # wall time to reach is measured [1], (0, 1]

# Regular periodic cells (paper section 3.1): one centred obstacle, porosity 0.75.
cells:
  size: 1.0e-3                   # side L of the square periodic cell [m], > 0
  body_force: 0.2                # b in x [N/kg], > 0 (paper)
  porosity_tolerance: 0.005      # allowed |computed - nominal| / nominal porosity [1], (0, 1)
  profile_points: 201            # samples of u_x(y) on x = L/2 and x = L [samples], >= 3
  sph:
    resolutions: [32, 64, 128]   # particles across of the resolution ladder [particles],
                                 # 8-1024 each (paper: 64); see D38
    resolution: 64               # the rung reported as `sph` in results/summary.json
                                 # [particles], one of resolutions
    min_throat_spacings: 4.0     # a run whose narrowest gap is fewer spacings is refused
                                 # [spacings], > 0
    # partial override of run_control: steady_tolerance [1], (0, 1); max_time [s], > 0;
    # steady_window [samples], >= 4 (sample_interval may be set too). See D17
    run_control: {steady_tolerance: 3.0e-3, max_time: 2.0, steady_window: 10}
    # time averaging after steady state, which the reported velocities are; see D18
    average_time: 0.2            # longest averaging [s], > 0
    min_average_time: 0.1        # shortest averaging [s], > 0 and <= average_time
    average_tolerance: 3.0e-4    # relative standard error of the mean velocity at which the
                                 # averaging stops [1], >= 0; 0: always average_time
    profile_snapshots: 5         # fields averaged for the profiles, spread over
                                 # min_average_time and at the same interval after it
                                 # [snapshots], 1-100
    # the same runs at a larger smoothing length; see D43
    smoothing_check:
      cells: [cylinder]          # cells run again [-], square and/or cylinder
      smoothing_length_ratio: 1.3   # h / dx of those runs [1], 0.8-2.0
      resolutions: [32, 64, 128]    # [particles], values of cells.sph.resolutions
  # SPH on the square cylinder arrays of fem.square_array, against FEM with and without
  # inertia at cells.body_force; run control, averaging and throat check of cells.sph. The
  # sound speed takes the Stokes FEM's peak speed of each point as the velocity scale. See D50
  square_array_sph:
    solid_fractions: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]   # [1], values of
                                                            # fem.square_array.solid_fractions
    resolutions: [32, 64]        # rungs of the default run [particles], values of
                                 # sweep_resolutions
    sweep_resolutions: [32, 64, 128]   # rungs of `snakemake sph_sweep` [particles], 8-1024
  # FEM on the solid as the SPH lattice sees it (its lattice points inside the obstacle, as
  # pixels), at each SPH resolution; see D32
  lattice_fem:
    max_size: 1.33e-5            # upper bound of the global element size [m], > 0
    size_spacings: 1.33          # global element size [lattice spacings], > 0
    surface_spacings: 0.33       # element size at solid surfaces [lattice spacings], > 0
    corner_spacings: 0.067       # element size at pixel corners [lattice spacings], > 0
    surface_distance: 5.0e-5     # distance over which the surface size grows to the global
                                 # one [m], > 0
  square:
    side: 0.5e-3                 # side of the square obstacle [m], > 0 and < cells.size
    porosity: 0.75               # nominal porosity, checked against the geometry [1], (0, 1)
  cylinder:
    diameter: 0.564e-3           # diameter of the cylinder [m], > 0 and < cells.size
    porosity: 0.75               # nominal porosity [1], (0, 1)

# The FEM reference (Taylor-Hood Stokes) on the regular cells; see D29-D31.
fem:
  order: 2                       # mesh geometry order [-]: 1 straight, 2 curved quadratic
  mesh:                          # element sizes of the coarsest level
    base_size: 2.0e-4            # global element size [m], > 0
    surface_ratio: 0.25          # element size at solid surfaces / global size [1], (0, 1]
    surface_distance: 1.5e-4     # distance over which the surface size grows to the global
                                 # one [m], > 0
    corner_ratio: 0.1            # element size at rectangle corners / surface size [1], (0, 1]
  levels: 4                      # levels of the mesh-convergence ladder [levels], 3-8
  refinement: 2.0                # element-size ratio between levels [1], > 1
  accept_rel_error: 1.0e-3       # workflow level: the coarsest with k and profiles within
                                 # this of the reference [1], (0, 1)
  navier_stokes:                 # the steady Navier-Stokes check (fixed-point on the Stokes
                                 # operator, then Newton; see D66)
    picard_tolerance: 1.0e-10    # relative velocity change at convergence [1], (0, 1)
    max_iterations: 50           # most iterations [iterations], >= 1
  square_array:                  # porosity sweep against Sangani & Acrivos (1982), Table 1
    level: 2                     # ladder level of each point [-], 0 (coarsest) to levels - 1
    solid_fractions: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]   # solid area fractions [1],
                                                            # (0, 0.785)
    # drag F / (mu U) per unit length, U the superficial velocity [1], > 0, one per solid
    # fraction: Sangani & Acrivos (1982) Table 1 (square arrays), as quoted in Basilisk's
    # cylinders test
    reference_drag: [15.56, 24.83, 51.53, 102.9, 217.89, 532.55, 1763.0]

# Stability study (porescale.stability) on the Poiseuille channel and the cylinder cell:
# each parameter varied alone from the study scheme's defaults. See D36.
stability:
  resolution: 20                 # particles across the channel [particles], 8-200
  end_time: 1.0                  # simulated time of each channel run [s], > 0
  error_bound: 0.05              # steady L2 error above which a run counts as unstable
                                 # [1], > 0
  seed: 0                        # seed of the initial disorder [-], >= 0
  # factor by which every default scene must sit inside the measured stable region in each
  # dimensionless number (courant, fourier, force_number, compressibility) [1], >= 1
  required_margin: 1.5
  # the stable region the last full study measured, in those numbers [1], > 0 each
  # (force_number may be added), per scene kind: channel (no solid particles, measured on
  # the Poiseuille channel) and porous (solid particles: cells, media, samples; measured on
  # the cylinder cell and the square-array cell of cylinder.viscous_check); rule
  # stability_region records whether it still holds
  measured_region:
    channel: {courant: 1.431, fourier: 0.2397, compressibility: 0.288}
    porous: {courant: 1.621, fourier: 0.1277, compressibility: 0.0327}
  sweeps:                        # the values each channel sweep runs
    time_step_factor: [0.25, 0.5, 1.0, 1.6, 2.0, 2.5, 3.0]   # x the automatic dt [1], > 0
    mach: [0.01, 0.03, 0.1, 0.2, 0.3, 0.5]   # V / c_s, V the peak velocity [1], (0, 1]
    reynolds: [1, 3, 10, 30, 100]            # u_peak L / nu [1], > 0
    h_over_dx: [1.0, 1.1, 1.2, 1.3, 1.45, 1.6]   # [1], 0.8-2.0
    disorder: [0.02, 0.05, 0.1, 0.2]         # initial random displacement [dx], 0-0.5
    # switched back on alone (0 off, 1 on) against the channel scheme, which runs without
    artificial_stress: [1]
    xsph: [1]
    wall_repulsion: [1]
    transport_velocity: [1]
    long_run: [10]                           # run lengths, x end_time [1], >= 1
  # the time-step sweep on a finer channel, where the viscous limit sets dt
  viscous_check:
    resolution: 80               # particles across [particles], 8-400
    end_time: 0.2                # simulated time of each run [s], > 0
    time_step_factor: [1.0, 1.6, 2.0, 2.5]   # x the automatic dt [1], > 0
  cylinder:                      # the same sweeps on the cylinder cell (cells.cylinder)
    resolution: 32               # particles across the cell [particles], 8-200
    end_time: 0.5                # simulated time of each run, k averaged over its last 40%
                                 # [s], > 0
    error_bound: 0.1             # |k_SPH / k_FEM - 1| above which a run counts as unstable
                                 # [1], > 0
    sweeps:                      # as in stability.sweeps; mach: V the cell's velocity scale,
                                 # reynolds: the FEM's pore Reynolds number
      time_step_factor: [0.5, 1.0, 2.0, 2.5, 3.0, 4.0]
      mach: [0.01, 0.03, 0.045, 0.06, 0.08, 0.1, 0.3]
      reynolds: [1, 3, 10, 30]
      h_over_dx: [1.0, 1.1, 1.3, 1.6]
      disorder: [0.05, 0.1, 0.2]
      # each switched (0 off, 1 on) against the study scheme's setting
      artificial_stress: [1]
      xsph: [0]
      wall_repulsion: [0]
      transport_velocity: [0]
      long_run: [10]
    # the time-step sweep, viscous term explicit, on a square-array cell where the viscous
    # limit sets dt (at 64 across; at 32 the Courant limit does); see D58
    viscous_check:
      solid_fraction: 0.5        # a value of fem.square_array.solid_fractions [1]
      resolution: 64             # particles across [particles], 8-400
      end_time: 0.1              # simulated time of each run, k averaged over its last 40%
                                 # [s], > 0
      time_step_factor: [1.0, 1.25, 1.5, 1.6, 1.75, 1.9]   # x the automatic dt [1], > 0

# Porous media of paper section 3.2 (Berea model, random cylinders) and the Darcy sweep.
media:
  cell_size: 1.0e-3              # side of the square periodic cell [m], > 0
  porosity: 0.577                # target porosity of both media [1], (0, 1) (paper)
  resolution: 64                 # SPH particles (and Berea pixels) across the cell
                                 # [particles], 8-1024 (paper: 64)
  body_forces: [0.2, 0.4, 0.6, 0.8]   # b in x of the Darcy sweep [N/kg], >= 2 values, > 0
                                      # (paper)
  # finer SPH lattices each medium also runs on at the first body force, against the same
  # FEM k [particles], values of berea.fem_rasters; see D38
  check_resolutions: [128]
  min_throat_spacings: 4.0       # narrowest throat allowed [lattice spacings], > 0
  berea:                         # see D34
    image: ../shared/data/berea/berea_400x400x1.vtk   # micro-CT section (VTK image),
                                                      # relative to the project root
    voxel_size: 5.345e-6         # voxel size of the image [m], > 0
    window_origin: [159, 0]      # (column, row) of the cell-size window [pixels], >= 0
    smoothing_sigma: 6.0e-5      # standard deviation of the Gaussian blur that emulates a
                                 # low-resolution image [m], >= 0
    # finer rasters of the smoothed field the FEM also solves on, to extrapolate k to the
    # smooth iso-line [pixels]: 2 and 4 x media.resolution; see D33
    fem_rasters: [128, 256]
  random:                        # see D35
    diameter: from_berea         # disc diameter [m], > 0, or from_berea: 4/pi x the Berea
                                 # model's mean solid chord
    seed: 0                      # seed of the random placement [-], >= 0
    min_gap_spacings: 4.0        # narrowest gap between discs [lattice spacings], >= 0
  # partial override of run_control, as in cells.sph; see D17
  run_control: {steady_tolerance: 1.0e-2, max_time: 2.0, steady_window: 10}
  # time averaging as in cells.sph; see D18
  average_time: 0.3              # longest averaging [s], > 0
  min_average_time: 0.1          # shortest averaging [s], > 0 and <= average_time
  average_tolerance: 1.0e-3      # relative standard error at which it stops [1], >= 0;
                                 # 0: always average_time
  fem:                           # Taylor-Hood mesh of each medium (discs: two levels;
                                 # Berea: each raster)
    size: 2.0e-5                 # global element size of the first level [m], > 0 (at most
                                 # 2 pixels of an image)
    surface_size: 1.0e-5         # element size at solid surfaces [m], > 0 (at most 1/2 pixel)
    surface_distance: 5.0e-5     # distance over which the surface size grows to the global
                                 # one [m], > 0
    corner_size: 2.0e-6          # element size at pixel corners [m], > 0 (at most 1/10 pixel)
    refinement: 1.5              # element-size ratio of the disc medium's second level, whose
                                 # k is reported [1], > 1

# Your own samples (porescale.samples; README "Your own sample"): a list of named entries,
# each an image or a list of shapes, run through the FEM ladder and the SPH Darcy sweep and
# compared. `snakemake samples` builds all, `snakemake sample_NAME` one. Keys of an entry:
#   name            [a-z][a-z0-9_]*, used once
#   image           path of the image (relative to the project root): .png, .tif/.tiff,
#                   .vtk (legacy STRUCTURED_POINTS), .npy, or .raw with raw: {shape:
#                   [rows, columns], dtype: uint8}; format: png|tiff|vtk|npy|raw overrides
#                   the suffix
#     pixel_size    side of one image pixel [m], > 0
#     labels        {solid: value, pore: value} of a segmented image with exactly these
#                   values; a two-valued image needs none (solid: bright or dark says which)
#     threshold     gray value separating solid and pore of a grayscale image, or
#     porosity      pore fraction the image is thresholded at [1], (0, 1)
#     solid         bright (default) or dark: which phase is solid
#     window        {origin: [column, row], size: [columns, rows]} [pixels], row 0 at y = 0
#     smoothing_sigma  periodic Gaussian blur before thresholding [m], >= 0
#   shapes          [{circle: [cx, cy, r]}, {rectangle: [x0, y0, x1, y1]}] [m], with
#     cell          [lx, ly], the periodic cell [m]
#   and any key of sample_defaults below, for this entry only.
samples: []
sample_defaults:
  flow_direction: x              # direction of the body force and of k: x or y
  body_forces: [0.2, 0.4]        # b of the Darcy sweep [N/kg], > 0, at least 1
  # SPH particles across the cell in the flow direction [particles], 8-1024; the first runs
  # the Darcy sweep, the others the first body force. An image is resampled to each.
  sph_resolutions: [64]
  # finer FEM levels beyond the first [levels], 2-4: an image's rasters 2x, 4x, ... the
  # first SPH resolution (the smoothed field thresholded on each); shapes: mesh levels
  # media.fem.refinement apart. Extrapolated (Richardson) from the last three
  fem_rasters: 2
  min_throat_spacings: 4.0       # narrowest throat allowed [lattice spacings], > 0
  periodicity: mirror            # mirror: append the mirror image in x and y; periodic:
                                 # refuse opposite edges that differ more than
                                 # edge_mismatch_limit; wrap: take the image as periodic
  edge_mismatch_limit: 2.0       # largest edge difference of a periodic image, over the
                                 # mean difference of neighbouring columns (rows) [1], > 0
  smoothing_sigma: 0.0           # [m], >= 0
  # blur [pixels] of a segmented image's smooth interpretation, the FEM's reference beside
  # its staircase: the indicator blurred, thresholded at the image's porosity; > 0 (D53)
  interpretation_sigma: 1.0
  solid: bright                  # bright or dark
  reynolds_warning: 1.0          # pore Reynolds number u_intrinsic w / nu (w the narrowest
                                 # throat) above which the log warns [1], > 0
  reynolds_limit: 10.0           # pore Reynolds number above which a body force is refused
                                 # [1], > 0
  memory:                        # linear model of a job's peak memory, fitted to the
                                 # study's benchmark files (D53)
    base_mb: 250.0               # [MB], >= 0
    sph_mb_per_point_image: 0.075    # per SPH lattice point of an image [MB], >= 0
    sph_mb_per_point_shapes: 0.005   # per SPH lattice point of a shapes cell [MB], >= 0
    fem_mb_per_surface_cell: 0.009   # per (cell area / finest surface element size^2)
                                     # [MB], >= 0
    limit_fraction: 0.8          # largest share of this machine's memory a job may need [1],
                                 # (0, 1]
    fem_dofs_per_surface_cell: 4.2   # FEM DOFs per (cell area / finest surface element
                                     # size^2) [DOFs], > 0
    max_fem_dofs: 1.2e+6         # largest FEM system of a sample [DOFs], > 0: a little above
                                 # the largest the direct solver was measured to factor (D53)

# What the study counts as met: the report's first screen marks each claim of the paper and
# each SPH-FEM difference against these (porescale.report.claims, .geometries). See D44.
targets:
  paper_channel_error: 1.0e-2    # the paper's claim for its channel profiles: largest max
                                 # error of the paper's scheme, every output time [1], (0, 1)
  channel_error: 3.0e-3          # largest L2 error of the study scheme's channel profiles,
                                 # every output time and steady [1], (0, 1)
  cell_difference: 3.0e-2        # largest |k_SPH / k_FEM - 1| and profile L2 difference of
                                 # each regular cell at cells.sph.resolution [1], (0, 1)
  media_difference: 5.0e-2       # largest |k_SPH / k_FEM - 1| of each medium at
                                 # media.resolution [1], (0, 1)
  darcy_r2: 0.999                # least R^2 of the mean velocity against the body force,
                                 # tested with at least 3 forces [1], (0, 1)
  paper_k_factor: 10.0           # largest ratio of a medium's k to the paper's, either way
                                 # (the geometries differ) [1], >= 1
  sweep_difference: 1.0e-2       # largest |k_SPH / k_FEM - 1| against the FEM with inertia
                                 # on the square-array sweep at cells.sph.resolution, at the
                                 # points whose narrowest gap is at least
                                 # sweep_min_gap_spacings there [1], (0, 1)
  sweep_min_gap_spacings: 8.0    # [spacings], > 0
  study_wall_time: 600.0         # the whole study, first job start to last job end [s], > 0

cluster:
  # what a job's request (its rule's threads and resources) must cover of its measured use,
  # checked by python -m porescale.resources and the tests against a run's benchmark files
  request_margins:
    memory_factor: 1.5           # mem_mb (MiB, as SLURM reads it) >= memory_factor x the
                                 # measured peak memory [1], >= 1
    memory_overhead_mb: 300.0    # plus the Snakemake job step that a cluster job runs the
                                 # rule in (128-141 MiB measured under SLURM) [MiB], >= 0
    runtime_factor: 3.0          # runtime >= runtime_factor x the measured wall time: a node
                                 # or an hour slower than the measuring run [1], >= 1
