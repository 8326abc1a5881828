# Every physical and numerical parameter of the study. SI units: m, s, kg, Pa, N/kg.
# Validated against workflow/schemas/config.schema.yaml before any job runs.
# Defaults are the paper's values (../shared/PAPER.md) unless a comment says otherwise.

fluid:
  density: 1000.0                # rho0 [kg/m^3], water
  kinematic_viscosity: 1.0e-6    # nu [m^2/s]

sph:
  smoothing_length_ratio: 1.1    # h / dx (paper: 1.1, fixed)
  skin_ratio: 0.2                # Verlet-list skin / h; list rebuilt after skin/2 of motion
  # put the fluid particles back in lattice order (x-major over cells of side dx) at each
  # list rebuild, for memory locality: the flow round an obstacle mixes the particles, and
  # without it a cell run slows as it goes (cylinder 128: 301 steps/s at the start, 179
  # at the end). Off in the channels (channel_overrides), whose particles keep their rows
  sort_by_cell: true
  viscosity_softening: 0.01      # eta^2 / h^2 in the Morris viscous term (paper: 0.01)
  density: continuity            # continuity (paper) | summation (rho = sum m W)
  equation_of_state:
    gamma: 7.0
    sound_speed: auto            # [m/s], or "auto": Morris criteria for the scene
    density_variation: 0.01      # delta, the allowed relative density variation (auto c_s)
    background_pressure: 0.0     # added to every pressure, in units of P0 (paper: none)
  artificial_stress:
    enabled: true
    eps1: 0.2                    # negative-pressure coefficient
    eps2: 0.05                   # both-positive-pressure coefficient
    exponent: 3                  # n in f_ij^n
  xsph:
    enabled: true
    eps: 0.3
  transport_velocity:            # Adami et al. (2013) particle transport (paper: none)
    enabled: false
    background_pressure: 1.0     # p_b in units of rho0 c_s^2, acts on positions only
  wall_repulsion:
    enabled: true
    strength: 1.0                # D in units of the scene's velocity scale squared
    cutoff_ratio: 0.5            # r0 / dx (the first particle row sits at dx/2 from a wall)
    p1: 12
    p2: 4
  # no-slip at solid skeletons: adami (Adami et al. 2012: a solid particle takes minus the
  # Shepard average of its fluid neighbours' velocity, the surface half-way) or quadratic
  # (the neighbours' velocities fitted by a n + c n^2 in their distance n from the surface,
  # extrapolated to the particle's depth; where the neighbours' distances spread over less
  # than min_distance, as for the deepest layers, the average extrapolated linearly through
  # zero at the true surface)
  no_slip:
    mode: adami
    # cap of the extrapolation ratio d_solid / d_fluid: on a flat face the three solid
    # layers have 0.89, 3.0 and 5.0 (the deeper ones see only the first fluid rows, at the
    # kernel's edge); round the cylinder some of the deepest reach the cap
    max_ratio: 6.0
    min_distance: 0.25           # fluid distances to the surface below this x dx count as it
  time_step:
    mode: auto                   # auto: min of the criteria below; fixed: use `fixed`
    fixed: 1.0e-4                # [s] (paper: 1e-4)
    max_factor: 2.0              # a fixed dt above this x the automatic dt is refused
                                 # (stability study: stable at 2x, unstable at 3x)
    allow_unstable: false        # true: run a fixed dt beyond max_factor anyway
    # cfl and viscous sit at stability.required_margin (1.5x) inside the stable region the
    # study measured (Courant <= 0.49, Fourier <= 0.249): 0.3 and 0.15, up from Morris's
    # 0.25 and 0.125, take 1.2x fewer steps to the same steady state
    cfl: 0.3                     # dt <= cfl h / (c_s + V)
    viscous: 0.15                # dt <= viscous h^2 / nu
    force: 0.25                  # dt <= force sqrt(h / |b|)
  guard:
    check_every: 10              # steps between divergence checks
    max_density_deviation: 0.05  # |rho/rho0 - 1| above this stops the run
    max_mach: 0.5                # |v| / c_s above this stops the run

run_control:
  stop: steady                   # steady | time | steps
  end_time: 1.0                  # [s] for stop: time
  steps: 6000                    # for stop: steps
  max_time: 5.0                  # [s] a steady run not steady by then fails
  sample_interval: 0.01          # [s] between mean-velocity samples and outputs
  steady_tolerance: 1.0e-4       # estimated remaining relative change of the mean velocity
  steady_consecutive: 3          # samples in a row below the tolerance
  steady_window: 20              # samples in the exponential-relaxation fit
  progress_interval: 5.0         # wall seconds between progress lines in the logs

# Named overrides of `sph` (deep-merged). `study_scheme` is the one every SPH job of the
# study uses; the validation also runs `paper` for comparison with the paper's figures.
schemes:
  paper:
    time_step: {mode: fixed}
  corrected:
    # 0.01 h^2 makes the lattice viscosity ~0.8% too low at h = 1.1 dx (Poiseuille ~0.6%
    # too fast at every resolution); 1e-4 h^2 removes that bias and keeps r = 0 safe.
    viscosity_softening: 1.0e-4
    # the stability study found the continuity density unstable after ~2e4 steps (a 10x
    # long Poiseuille run, Re >= 30, initial disorder >= 0.02 dx); summation density, which
    # depends on positions only, is stable in all of them
    density: summation
    # without it the lattice around an obstacle shears into clumps and voids and the square
    # and cylinder cells stop on the density guard within 0.05-0.25 s at 64 x 64; with it
    # both run to steady state and their permeability is within 1.3% of the FEM. In the
    # channels it changes nothing (Poiseuille 40 x 40: 0.1160% -> 0.1155%)
    transport_velocity: {enabled: true}
    # the transport velocity does the artificial stress's job (no clumping, no tensile
    # instability: the cells and media run stable without it, dt to 3x, Mach to 0.08), and
    # the artificial stress adds a drag that does not vanish with resolution: k against
    # FEM without / with it, cylinder cell +1.24 / +0.09% (32), +0.45 / -0.41% (64),
    # -0.20 / -1.08% (128); random medium +7.3 / +5.7% (64), +1.6 / -0.2% (128); Berea
    # +6.4 / +4.6% (64), +1.6 / +0.2% (128). With it the ladders converge to ~1-2% below FEM
    artificial_stress: {enabled: false}
    # the no-slip extrapolated to the true surface (linearly: the cylinder cell's k
    # against FEM went -1.73% -> +0.44% at 32 across, -0.91% -> -0.26% at 64), and fitted
    # by a parabola in the wall distance (quadratic): the linear extrapolation under-drags a
    # parabolic throat profile at second order (fluid band between solid slabs, 64 across:
    # k +11.1 / +3.5 / +1.16% at 5 / 9 / 16 dx wide, linear; +3.9 / +1.25 / +0.43%,
    # quadratic). Studies of bca3a7a, linear -> quadratic (that config change alone), k against
    # FEM at 32 / 64 / 128: square +5.19 / +2.23 / +0.86% -> +3.61 / +1.64 / +0.63%;
    # cylinder +1.18 / +0.44 / -0.19% -> -0.26 / +0.20 / -0.26%; random medium (b = 0.2) at
    # 64 +7.3 -> +3.6%, at 128 +1.59 -> +0.97%; Berea +6.4 -> +1.2%, +1.62 -> +0.49%. Same
    # stable region (dt to 3x, Mach to 0.08). The fit's departure from the linear value is
    # bounded by half of it: unbounded it stopped the cylinder at 128 on the density guard
    no_slip: {mode: quadratic}
study_scheme: corrected
# The study scheme in the channels (validation, benchmark, peer comparison, channel stability
# study) with the terms a straight laminar channel does not need switched off, and so
# compiled out of its pair loops (1.3-1.4x more steps/s at 40 x 40). Particles there stay
# on their rows between mirror walls: no obstacle to shear the lattice into clumps and
# voids (what the transport velocity and the artificial stress are for), no solid to keep
# fluid out of, no disorder for XSPH to smooth. Measured, Poiseuille 40 x 40: steady L2
# 0.1117% with them, 0.1118% without; the channel stability study runs this scheme and
# switches each term back on to show that none of them changes the result.
channel_overrides:
  sort_by_cell: false
  artificial_stress: {enabled: false}
  xsph: {enabled: false}
  wall_repulsion: {enabled: false}
  transport_velocity: {enabled: false}

validation:
  width: 1.0e-3                  # L [m], channel width and periodic length
  resolution: 40                 # particles across the channel (paper: 40)
  convergence_resolutions: [20, 40, 80]
  output_times: [0.01, 0.1]      # [s] profiles compared with the series solution
  series_terms: 400
  poiseuille:
    body_force: 0.02             # b [N/kg]
  couette:
    wall_velocity: 2.5e-3        # V0 [m/s] of the upper plate

benchmark:                        # porescale.benchmark: Poiseuille channel speed
  resolutions: [40, 80]          # Poiseuille channel, particles across
  threads: [1, 2]
  steps: 2000                    # fixed step count per timed run
  paper_steps: 6000              # the paper's own run length at dt = 1e-4 s (paper scheme)
  # `snakemake benchmark_peers` (not in the default run): PySPH's Poiseuille example (TVF)
  # on the same channel, fluid, body force, resolution, h/dx, sound speed and dt as ours,
  # installed from PyPI into its own environment (.peers/), run side by side in one job
  peers:
    pysph_version: "1.0b2"
    resolution: 40               # particles across the channel
    threads: [1, 2]
    steps: 2000                  # per timed throughput run
    repeats: 3                   # best of
    end_time: 1.0                # [s] of the accuracy-against-time runs
    sample_interval: 0.01        # [s] between saved velocity fields
    error_thresholds: [0.01, 0.006, 0.003]   # steady-profile errors to time (SUMMARY norm)

# Regular periodic cells (paper section 3.1): one centred obstacle, porosity 0.75.
cells:
  size: 1.0e-3                   # L [m], square periodic cell
  body_force: 0.2                # b [N/kg] in x (paper)
  porosity_tolerance: 0.005      # |computed - nominal| / nominal allowed
  profile_points: 201            # samples of u_x(y) on x = L/2 and x = L
  sph:
    resolutions: [32, 64, 128]   # particles across the cell (paper: 64)
    resolution: 64               # the one reported as `sph` in results/summary.json
    min_throat_spacings: 4.0     # a run whose narrowest gap is fewer spacings is refused
    # the particle flow around an obstacle keeps rearranging, so the mean velocity
    # scatters by 0.03-0.25% about its steady value: the steady test cannot go below that, and
    # the reported velocities are time averages after it passed: for at least
    # `min_average_time`, then until the standard error of the mean velocity (AR(1)
    # estimate, porescale.averaging.mean_standard_error) is at most `average_tolerance` of it,
    # for at most `average_time`. Replayed on the histories of the a728215 study, which all
    # averaged 0.2 s: five of the six 64- and 128-across runs stop at 0.10-0.14 s with means
    # within 0.021% of the 0.2 s ones; the 32-across ones (scatter 0.13-0.22%) keep
    # 0.14-0.2 s. A 0.05 s minimum was too short to see the slow part of the noise (means
    # off by up to 0.31%). In the study of 5182b66 five of the nine runs stopped early
    # (0.10-0.19 s), moving k by at most 0.03 points against 0.2 s of averaging
    # a 10-sample window (0.1 s): the cells' slowest mode decays by e in ~0.027 s (mean
    # velocity 20% / 3.5% / 0.5% short of steady at 0.05 / 0.10 / 0.15 s from rest), so 0.1 s
    # spans ~3.7 of its decay times, enough to fit it; the channels' mode (0.1 s) needs 20.
    # Measured against the 20-sample window (same code, cold starts): steady at 0.18-0.20 s
    # instead of 0.22 at 32 / 64 across, 0.19 at 128 (cylinder), k within 0.12% (the runs'
    # standard errors are 0.03-0.25%)
    run_control: {steady_tolerance: 3.0e-3, max_time: 2.0, steady_window: 10}
    average_time: 0.2            # [s], longest averaging after steady state
    min_average_time: 0.1        # [s]
    average_tolerance: 3.0e-4    # relative standard error of the mean; 0: always average_time
    profile_snapshots: 5         # fields averaged for the profiles, spread over
                                 # min_average_time and at the same interval after it
    # the same runs at a larger smoothing length (h / dx): whether the ladder's limit
    # depends on h / dx (at fixed h / dx the SPH operators keep an error as dx -> 0).
    # Measured: cylinder +2.37 / +0.74 / -0.007% at 1.3 dx against +1.18 / +0.44 / -0.19%
    smoothing_check:
      cells: [cylinder]
      smoothing_length_ratio: 1.3
      resolutions: [32, 64, 128]
  # FEM on the solid as the SPH lattice sees it (its lattice points inside the obstacle, as
  # pixels), at each SPH resolution: separates the staircase error of the particle
  # representation from the error of the SPH scheme. Element sizes in lattice spacings.
  lattice_fem:
    max_size: 1.33e-5            # [m] global element size at most
    size_spacings: 1.33
    surface_spacings: 0.33
    corner_spacings: 0.067
    surface_distance: 5.0e-5     # [m]
  square:
    side: 0.5e-3                 # [m]
    porosity: 0.75               # nominal, checked against the geometry
  cylinder:
    diameter: 0.564e-3           # [m]
    porosity: 0.75

fem:
  order: 2                       # geometry order: 2 = curved quadratic triangles
  mesh:
    base_size: 2.0e-4            # [m] global element size of the coarsest level
    surface_ratio: 0.25          # element size at solid surfaces / global size
    surface_distance: 1.5e-4     # [m] distance over which the surface size grows to global
    corner_ratio: 0.1            # element size at rectangle corners / surface size
  levels: 4                      # mesh-convergence ladder, each refined by `refinement`
  refinement: 2.0
  accept_rel_error: 1.0e-3       # workflow level: k and profiles within this of the reference
  navier_stokes:
    picard_tolerance: 1.0e-10    # relative velocity change between Picard iterations
    max_iterations: 50
  square_array:                  # porosity sweep against Sangani & Acrivos (1982), Table 1
    level: 2                     # ladder level used for each point
    solid_fractions: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    # dimensionless drag F / (mu U) per unit length, U the superficial velocity, as tabulated
    # from Sangani & Acrivos (1982) Table 1 (square arrays) in Basilisk's cylinders test
    reference_drag: [15.56, 24.83, 51.53, 102.9, 217.89, 532.55, 1763.0]

# Stability study (porescale.stability) on the Poiseuille channel: each parameter varied alone.
stability:
  resolution: 20                 # particles across
  end_time: 1.0                  # [s], about the time to steady state
  error_bound: 0.05              # steady L2 error above this: "inaccurate" (unstable)
  seed: 0                        # of the initial disorder
  # A default scene must sit inside the measured stable region by this factor in each
  # dimensionless number (porescale.stability.stability_numbers): courant, fourier,
  # force_number, compressibility.
  required_margin: 1.5
  # The region as measured by the last full study (rule stability_region recomputes it
  # from the sweeps and records whether it still holds), at cfl 0.3 / viscous 0.15 and the
  # distance-aware no-slip: courant from the Poiseuille channel at 20 across (stable at 2x
  # dt, 0.59; unstable at 2.5x, 0.74), fourier from the viscous-limited channel at 80
  # (stable at 1.6x, 0.240; unstable at 2x, 0.30), compressibility from the cylinder cell
  # (stable at Mach 0.08, 0.0328; unstable at 0.1, 0.051)
  measured_region: {courant: 0.592, fourier: 0.2397, compressibility: 0.0327}
  sweeps:
    # x the automatic dt; 1.6x puts a point at the Courant number of the recorded bound
    time_step_factor: [0.25, 0.5, 1.0, 1.6, 2.0, 2.5, 3.0]
    mach: [0.01, 0.03, 0.1, 0.2, 0.3, 0.5]
    reynolds: [1, 3, 10, 30, 100]
    h_over_dx: [1.0, 1.1, 1.2, 1.3, 1.45, 1.6]
    disorder: [0.02, 0.05, 0.1, 0.2]
    # the channel runs without these (channel_overrides): each switched back on alone
    artificial_stress: [1]
    xsph: [1]
    wall_repulsion: [1]
    transport_velocity: [1]
    long_run: [10]
  # the time-step sweep on the channel at 80 across, where the viscous limit sets dt: the
  # Fourier number rises while the Courant number stays below 0.25 (at 20 across and in the
  # cylinder cell both rise together, and a failure cannot tell which one it was)
  viscous_check:
    resolution: 80
    end_time: 0.2                # [s]
    time_step_factor: [1.0, 1.6, 2.0, 2.5]
  cylinder:                      # the same sweeps on the cylinder cell (cells.cylinder)
    resolution: 32               # particles across the cell
    end_time: 0.5                # [s], steady from ~0.22 s; k averaged over the last 40%
    error_bound: 0.1             # |k_SPH / k_FEM - 1| above this: "inaccurate" (unstable)
    sweeps:
      time_step_factor: [0.5, 1.0, 2.0, 2.5, 3.0, 4.0]
      mach: [0.01, 0.03, 0.045, 0.06, 0.08, 0.1, 0.3]
      reynolds: [1, 3, 10, 30]
      h_over_dx: [1.0, 1.1, 1.3, 1.6]
      disorder: [0.05, 0.1, 0.2]
      artificial_stress: [1]       # switched back on alone (the study scheme runs without)
      xsph: [0]
      wall_repulsion: [0]
      transport_velocity: [0]
      long_run: [10]

# Porous media of paper section 3.2 (Berea model, random cylinders) and the Darcy sweep.
media:
  cell_size: 1.0e-3              # [m], square periodic cell
  porosity: 0.577                # target of both media (paper)
  resolution: 64                 # SPH particles (and Berea pixels) across the cell (paper: 64)
  body_forces: [0.2, 0.4, 0.6, 0.8]   # [N/kg] in x (paper)
  # SPH also on these finer lattices (particles across) at the first body force, against
  # the same FEM k; for the Berea model each must be one of berea.fem_rasters
  check_resolutions: [128]
  min_throat_spacings: 4.0       # narrowest throat allowed, in lattice spacings
  berea:
    image: ../shared/data/berea/berea_400x400x1.vtk   # relative to the project root
    voxel_size: 5.345e-6         # [m] (Imperial College Berea image)
    window_origin: [159, 0]      # (column, row) [pixels] of the 1 mm window in the section
    # imaging blur that emulates the paper's low-resolution NMR image: a Gaussian of this
    # standard deviation [m]; 60 um leaves a narrowest throat of 9 spacings at 64 across
    # (20 um: 1-3 spacings, throats SPH cannot resolve)
    smoothing_sigma: 6.0e-5
    # the binarised image is a pixel staircase of the smoothed field's iso-line; FEM also
    # solves the same field thresholded on these finer rasters and extrapolates k to the
    # smooth iso-line (the geometry the SPH lattice samples, as with the cylinder)
    fem_rasters: [128, 256]
  random:
    diameter: from_berea         # [m], or from_berea: 4/pi x the Berea mean solid chord
    seed: 0
    min_gap_spacings: 4.0        # narrowest gap between discs, in lattice spacings
  # the mean velocity of the media scatters by 0.3-0.5% (particles rearranging in 5-9 dx
  # throats), so the steady test cannot go below ~1%; the averaging that follows it is what
  # the reported velocities are. The media relax in 0.02-0.03 s (pore-scale modes), so the
  # 20-sample window alone made them wait to 0.22 s; with 10 samples (measured, cold
  # starts, same code): steady at 0.12-0.19 s at 64 across, 0.14 / 0.16 s at 128 (Berea /
  # random: 25 / 23% fewer steps), k within 0.13% of the 20-sample runs
  run_control: {steady_tolerance: 1.0e-2, max_time: 2.0, steady_window: 10}
  # averaging as in cells.sph; the media's scatter (0.12-0.56%) is larger and their
  # differences from FEM too (1.6-6.5%): replayed on the a728215 histories (all 0.3 s), the
  # random medium at 128 across stops at 0.10 s (mean within 0.049%), the Berea model keeps
  # 0.3 s, and three of the eight 64-across runs stop at 0.10-0.25 s (within 0.086%). In
  # the study of 5182b66 the Berea model at 128 stopped at 0.10 s, the random medium kept
  # 0.3 s, two 64-across runs stopped at 0.14 / 0.18 s (k moved +0.23 / +0.12%)
  average_time: 0.3              # [s], longest averaging after steady state
  min_average_time: 0.1          # [s]
  average_tolerance: 1.0e-3      # relative standard error of the mean; 0: always average_time
  fem:                           # Taylor-Hood mesh of each medium, two levels
    size: 2.0e-5                 # [m] global element size of the first level
    surface_size: 1.0e-5         # [m] at solid surfaces
    surface_distance: 5.0e-5     # [m]
    corner_size: 2.0e-6          # [m] at pixel corners of the image medium
    refinement: 1.5              # size ratio of the second level (its k is reported)
