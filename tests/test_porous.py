"""SPH in porous cells: transport velocity, solid-particle terms, SPH against FEM."""

import numpy as np
import pytest

from porescale.geometry import cylinder_cell, square_cell
from conftest import rates, study_scheme
from porescale.averaging import porous_flow
from sphcore import scenes
from sphcore.porous import porous_cell
from sphcore.simulation import Control, Solver


_scheme, _rates = study_scheme, rates


def test_study_scheme_uses_the_transport_velocity(config):
    assert _scheme(config).transport_velocity


def test_transport_velocity_is_zero_on_a_lattice_and_restores_a_displaced_particle(config):
    scene = scenes.periodic_box(16, 1e-3)
    dx = scene.spacing
    # the study scheme as it is (the variant of the disordered-box test below): XSPH adds
    # no drift to particles at rest
    scheme = _scheme(config, equation_of_state_sound_speed=0.05)
    solver = Solver(scene, scheme, Control(stop="steps", steps=1, sample_interval=1e-3))
    _, _, drift = _rates(solver)
    uniform = np.abs(drift).max()
    scene.positions[0, 0] += 0.1 * dx        # towards its +x neighbour
    solver = Solver(scene, scheme, Control(stop="steps", steps=1, sample_interval=1e-3))
    _, _, drift = _rates(solver)
    # back towards its lattice site, and much larger than the lattice round-off
    assert drift[0, 0] < 0.0 and abs(drift[0, 0]) > 1e6 * uniform
    assert abs(drift[0, 1]) < 1e-9 * abs(drift[0, 0])
    # off: no drift at all (XSPH's is zero at rest)
    scheme.transport_velocity = False
    solver = Solver(scene, scheme, Control(stop="steps", steps=1, sample_interval=1e-3))
    _, _, drift = _rates(solver)
    assert np.abs(drift).max() == 0.0


def test_continuity_sees_solid_particles_at_rest(config):
    # the mirrored velocity of a skeleton particle is for the no-slip viscous term only: a
    # fluid at rest beside a solid has zero density rate whatever the solid's stored velocity
    scene = porous_cell(cylinder_cell(0.5e-3), 24, 0.2, 1e-6, 1.1)
    solver = Solver(scene, _scheme(config, density="continuity"),
                    Control(stop="steps", steps=1, sample_interval=1e-3))
    from compiled_entries import fluid_rates

    n = scene.n_fluid
    solver.start()
    p = solver.particles
    p.velocity_predicted[n:] = np.random.default_rng(1).normal(size=(solver.n_total - n, 2))
    t = solver.terms
    fluid_rates(p, solver.fluid, solver.domain, solver.lists, t.continuity,
                t.artificial_stress, t.xsph, t.wall_repulsion, t.transport_velocity,
                t.mirror_walls, t.implicit_viscosity)
    assert np.abs(p.density_rate[:n]).max() == 0.0


CELLS = {"square": lambda: square_cell(0.5e-3), "cylinder": lambda: cylinder_cell(0.564e-3)}


def _fem(config, geometry):
    """(k_darcy [m^2], profiles on 51 points) from femref at a mid-ladder mesh."""
    from femref.cells import level_sizes, profiles, solve_level

    fem = config["fem"]
    sizes = level_sizes(fem["mesh"], fem["levels"], fem["refinement"])[1]
    measures, sol = solve_level(geometry, sizes, fem["mesh"], config["fluid"], 0.2,
                                fem["order"])
    return measures["k_darcy"], profiles(sol, geometry, 51)


def _cell_against_fem(config, name, resolution, average_time, profile_snapshots):
    """SPH on a regular cell to steady state and averaged, against femref: (k_SPH / k_FEM -
    1, {line: relative L2 of u_x(y)}, record, scene, scheme, final state, history)."""
    geometry = CELLS[name]()
    k_fem, fem_profiles = _fem(config, geometry)
    scheme = _scheme(config)
    scene = porous_cell(geometry, resolution, 0.2, scheme.viscosity,
                        scheme.smoothing_length_ratio)
    control = Control(stop="steady", steady_tolerance=3e-3, max_time=1.0, sample_interval=0.01)
    record, profiles, final, history = porous_flow(scene, geometry, scheme, control,
                                                   average_time, 51,
                                                   profile_snapshots=profile_snapshots)
    errors = {line: np.linalg.norm(profiles[line] - fem_profiles[line])
              / np.linalg.norm(fem_profiles[line]) for line in ("mid", "outlet")}
    return record["k_darcy"] / k_fem - 1.0, errors, record, scene, scheme, final, history


# the fast check of the 32/64/128 study (results/cells/*.json), at 24 across, averaged 0.2 s
# over 5 profile snapshots as the study's runs are (with 0.1 s and 2 snapshots the profile
# errors scattered by a factor 2-3 between runs: the cylinder's outlet 0.5-2.1%). Measured
# with the study scheme at time_step.cfl 0.3 / 0.5: square k +4.76 / +4.88%, profile L2
# 7.12 / 7.29% (x = L/2) and 4.30 / 4.33% (x = L); cylinder k -0.24 / -0.31%, 8.52 / 8.81%
# and 1.31 / 1.16%. The bounds leave about 1.2x room, 2% in k for the ~1% run-to-run spread
# (the steady stop moves with the noise), and the cylinder's small outlet difference 2%
BOUNDS = {"square": ((0.0, 0.059), {"mid": 0.088, "outlet": 0.052}),
          "cylinder": ((-0.025, 0.02), {"mid": 0.106, "outlet": 0.02})}
SCATTER_BOUND = 7.5e-3


@pytest.mark.parametrize("name", ["square", "cylinder"])
def test_coarse_cell_permeability_and_profiles_close_to_fem(config, name):
    k_error, errors, record, scene, scheme, final, history = _cell_against_fem(
        config, name, 24, 0.2, 5)
    (k_lo, k_hi), bound = BOUNDS[name]
    assert k_lo < k_error < k_hi
    for line in ("mid", "outlet"):
        assert errors[line] < bound[line]
    assert record["u_superficial"] == pytest.approx(
        scene.extra["lattice_porosity"] * record["u_intrinsic"], rel=1e-12)
    assert record["scatter"] < SCATTER_BOUND
    assert record["max_density_deviation"] < scheme.guard_max_density_deviation
    # every fluid particle stayed out of the solid (the guard would have stopped the run)
    assert not CELLS[name]().solid_mask(final.positions[:, 0], final.positions[:, 1]).any()
    assert len(history["time"]) == len(history["mean_u"]) > 10


def test_mean_standard_error_of_white_and_correlated_noise():
    # ensembles of synthetic series against the spread of their own means
    from porescale.averaging import mean_standard_error

    rng = np.random.default_rng(0)
    for rho, n, lo, hi in ((0.0, 40, 0.9, 1.15), (0.5, 40, 0.85, 1.1), (0.5, 10, 0.7, 1.0)):
        noise = rng.standard_normal((2000, n + 100))
        x = np.zeros_like(noise)
        for k in range(1, x.shape[1]):
            x[:, k] = rho * x[:, k - 1] + np.sqrt(1.0 - rho**2) * noise[:, k]
        x = x[:, 100:]
        estimates = np.array([mean_standard_error(series) for series in x])
        assert lo < np.median(estimates) / x.mean(axis=1).std() < hi, (rho, n)
    assert mean_standard_error([2.0, 2.0, 2.0, 2.0]) == 0.0
    assert mean_standard_error([1.0, 2.0]) == np.inf
    # a drift is not a well-known mean: its error is far above the white-noise formula
    ramp = np.linspace(0.0, 1.0, 20)
    assert mean_standard_error(ramp) > 5.0 * ramp.std() / np.sqrt(ramp.size)


def test_averaging_stops_once_the_mean_is_known_well_enough(config):
    geometry = square_cell(0.5e-3)
    scheme = _scheme(config)
    control = Control(stop="steady", steady_tolerance=2e-2, max_time=1.0, sample_interval=0.01)
    records = {}
    for tolerance in (0.5, 1e-9):
        scene = porous_cell(geometry, 16, 0.2, scheme.viscosity, scheme.smoothing_length_ratio)
        record, profiles, final, _ = porous_flow(
            scene, geometry, scheme, control, 0.08, 3, profile_snapshots=2,
            average_tolerance=tolerance, min_average_time=0.04)
        records[tolerance] = record, len(final.snapshots)
    # loose: at the minimum, profile fields every 0.02 s; impossible: the longest averaging
    assert records[0.5][0]["average_time"] == pytest.approx(0.04)
    assert records[0.5][1] == 2 and records[0.5][0]["standard_error"] <= 0.5
    assert records[1e-9][0]["average_time"] == pytest.approx(0.08)
    assert records[1e-9][1] == 4 and records[1e-9][0]["standard_error"] > 1e-9
    with pytest.raises(ValueError, match="until is not allowed with stop = 'steady'"):
        Solver(porous_cell(geometry, 16, 0.2, scheme.viscosity, 1.1), scheme,
               control).run(until=lambda history: True)
    with pytest.raises(ValueError, match="min_average_time = 0.1 s is not allowed"):
        porous_flow(porous_cell(geometry, 16, 0.2, scheme.viscosity, 1.1), geometry, scheme,
                    control, 0.05, 3, average_tolerance=1e-3, min_average_time=0.1)


def test_mean_velocity_is_linear_in_the_body_force(config):
    # the fast check of the Darcy sweep (results/media/*.json): doubling b doubles the mean
    # velocity, less the inertia of Re ~ 1.7 -> 3.5 (FEM Navier-Stokes: k -0.22% at b = 0.2,
    # so about -0.9% at 0.4: ratio ~1.986), within the particle noise (~0.5% at 24 across).
    # Measured 1.971
    geometry = square_cell(0.5e-3)
    scheme = _scheme(config)
    control = Control(stop="steady", steady_tolerance=1e-2, max_time=1.0, sample_interval=0.01)
    u = []
    for b in (0.2, 0.4):
        scene = porous_cell(geometry, 24, b, scheme.viscosity, scheme.smoothing_length_ratio)
        record, _, _, _ = porous_flow(scene, geometry, scheme, control, 0.1, 3, 1)
        u.append(record["u_superficial"])
    assert 1.95 < u[1] / u[0] < 2.005


@pytest.mark.slow
@pytest.mark.parametrize("name", ["square", "cylinder"])
def test_cells_at_64_within_the_three_percent_target(config, name):
    # issue 5's target at the paper's resolution: k and both profiles within 3% of FEM
    k_error, errors = _cell_against_fem(config, name, 64, 0.2, 5)[:2]
    assert abs(k_error) < 0.03
    assert errors["mid"] < 0.03 and errors["outlet"] < 0.03


@pytest.mark.slow
def test_random_medium_at_64_close_to_fem(config):
    # measured: SPH k +6.0% against FEM on the exact discs (throats of 5 spacings) with
    # Adami's no-slip, +5.7% with the distance-aware one (the workflow's medium, b = 0.2),
    # +7.3% with it and without the artificial stress (whose drag had hidden part of the
    # lattice's error), +3.6% with the quadratic no-slip (the study scheme now; the study
    # run). Bound: the target of 5%
    from femref.cells import solve_level
    from porescale import media

    cell, _ = media.random_cylinders(3.268e-4, 0.577, 1e-3, 4e-3 / 64, 0, 64, 4)
    fem, _ = solve_level(cell, {"size": 2e-5, "surface_size": 1e-5, "corner_size": 2e-6},
                         {"surface_distance": 5e-5}, config["fluid"], 0.2)
    scheme = _scheme(config)
    scene = porous_cell(cell, 64, 0.2, scheme.viscosity, scheme.smoothing_length_ratio)
    control = Control(stop="steady", steady_tolerance=1e-2, max_time=2.0, sample_interval=0.01)
    record, _, _, _ = porous_flow(scene, cell, scheme, control, 0.3, 3, 1)
    assert abs(record["k_darcy"] / fem["k_darcy"] - 1.0) < 0.05


def test_surface_distance_of_an_image_matches_its_pixel_boundary():
    # an image cell is the union of its pixels: a 6 x 4 block of solid pixels is the
    # rectangle of their edges; the distance-transform path must find that boundary
    from porescale.geometry import ImageCell, Rectangle
    from sphcore.porous import surface_distance

    n, p = 16, 1e-3 / 16
    solid = np.zeros((n, n), dtype=bool)
    solid[5:9, 4:10] = True                       # rows j = 5..8, columns i = 4..9
    cell = ImageCell(solid, p)
    spacing = 0.25 * p
    d = surface_distance(cell, spacing)
    rect = Rectangle(3.5 * p, 4.5 * p, 9.5 * p, 8.5 * p)
    X, Y = np.meshgrid((np.arange(d.shape[1]) + 0.5) * spacing,
                       (np.arange(d.shape[0]) + 0.5) * spacing)
    exact = rect.signed_distance(X, Y)
    near = np.abs(exact) < 3 * p                  # where the no-slip reads it
    # accurate to about the fine sample (spacing / 8), and the sign right everywhere
    assert np.abs(d - exact)[near].max() < 0.2 * spacing
    assert np.array_equal(d < 0, exact < 0)


def test_surface_distance_wrapped_by_its_reach_equals_the_tiled_one_within_it():
    # the transforms on the mask wrapped round by the reach give the 3 x 3 tiles' distances
    # wherever they are within the reach, and the reach elsewhere; grains that wrap
    # across the edges, a pore wider than twice the reach
    from porescale.geometry import ImageCell
    from sphcore.porous import surface_distance

    n, p = 32, 1e-3 / 32
    solid = np.zeros((n, n), dtype=bool)
    solid[:6, :5] = solid[-4:, -3:] = solid[12:20, 3:7] = True
    cell = ImageCell(solid, p)
    tiled = surface_distance(cell, 0.25 * p)
    reach = 3.0 * p
    wrapped = surface_distance(cell, 0.25 * p, reach=reach)
    within = np.abs(tiled) < reach
    assert within.mean() < 0.8                    # the clip is exercised
    assert np.array_equal(wrapped[within], tiled[within])
    assert np.array_equal(wrapped[~within], np.sign(tiled[~within]) * reach)


def _solid_values(config, scene, mode):
    """u_x of the solid particles from the fluid's velocities, no-slip ``mode`` (adami,
    quadratic, or linear: the linear extrapolation to the true surface alone, the value
    the quadratic fit starts from)."""
    from compiled_entries import shepard_sums
    from sphcore import boundaries
    from sphcore.kernel import norm_2d

    no_slip = "adami" if mode == "adami" else "quadratic"
    solver = Solver(scene, _scheme(config, no_slip_mode=no_slip),
                    Control(stop="steps", steps=1, sample_interval=1e-3))
    solver.start()
    p, n = solver.particles, scene.n_fluid
    if mode != "linear":
        return p.velocity[n:, 0].copy()
    surface, h = solver.terms.surface_no_slip, solver.smoothing_length
    return np.array([boundaries.linear_no_slip(
        shepard_sums(p, w, n, solver.fluid, solver.domain, solver.lists, surface, 1.0 / h,
                     norm_2d(h)), w - n, surface)[0]
        for w in range(n, solver.n_total)])


def test_surface_distances_are_looked_up_at_every_fluid_neighbour_of_the_solid_only(config):
    # the no-slip reads the fluid's surface distances at the fluid neighbours of solid
    # particles: those get the raster value, and the fluid with no solid neighbour (most of
    # it) is skipped
    from compiled_entries import fluid_surface_distances
    from sphcore.boundaries import surface_distances

    scene = porous_cell(cylinder_cell(0.564e-3), 32, 0.2, 1e-6, 1.1)
    solver = Solver(scene, _scheme(config, no_slip_mode="quadratic"),
                    Control(stop="steps", steps=1, sample_interval=1e-3))
    n, pos = scene.n_fluid, solver.particles.position
    solver.start()
    surface, lists = solver.terms.surface_no_slip, solver.lists
    surface.fluid_distance[:] = np.nan
    fluid_surface_distances(pos, lists.side_count, surface)
    read = np.unique(np.concatenate([lists.pairs[w, :lists.pair_count[w]]
                                     for w in range(n, solver.n_total)]))
    assert read.size > 0 and read.max() < n
    expected = np.maximum(surface_distances(pos[read], surface.distance, surface.spacing),
                          surface.min_distance)
    np.testing.assert_array_equal(surface.fluid_distance[read], expected)
    skipped = np.isnan(surface.fluid_distance)
    assert skipped.mean() > 0.5
    assert not np.isin(np.flatnonzero(skipped), read).any()


def test_surface_no_slip_extrapolates_a_linear_wall_profile_exactly(config):
    # u_x = a d (d: distance from the nearest face of the square) is linear in the wall
    # distance near the middle of a face; the no-slip extrapolated to the true surface
    # (linearly, and by the quadratic fit) gives it at every solid particle there exactly,
    # Adami's value (minus the Shepard average) does not
    geometry = square_cell(0.5e-3)
    scene = porous_cell(geometry, 32, 0.2, 1e-6, 1.1)
    dx = scene.spacing
    a = 10.0                                      # [1/s]
    d_fluid = geometry.distance_to_solid(scene.positions[:, 0], scene.positions[:, 1])
    scene.velocities[:, 0] = a * d_fluid
    result = {mode: _solid_values(config, scene, mode)
              for mode in ("adami", "linear", "quadratic")}
    sx, sy = scene.solid_positions[:, 0], scene.solid_positions[:, 1]
    depth = -geometry.distance_to_solid(sx, sy)
    # solid particles under the middle third of the faces x = 0.25 mm and x = 0.75 mm, whose
    # fluid neighbours all lie beyond that one face
    face = (np.abs(sy - 0.5e-3) < 0.08e-3) & (np.abs(np.abs(sx - 0.5e-3) - 0.25e-3) < 3.3 * dx)
    assert face.sum() >= 12
    expected = -a * depth[face]
    assert np.abs(result["linear"][face] - expected).max() < 1e-9 * a * dx
    assert np.abs(result["quadratic"][face] - expected).max() < 1e-9 * a * dx
    # Adami's value is off by the difference between the particle's depth and the mean
    # fluid distance: a large error for the first layers
    assert np.abs(result["adami"][face] - expected).max() > 0.3 * a * dx


def test_quadratic_no_slip_extrapolates_a_parabolic_wall_profile_exactly(config):
    # u_x = a d + c d^2 (d: distance from the nearest face of the square), the profile of
    # a force- or pressure-driven throat near its wall: the quadratic no-slip extrapolates
    # it exactly to the first solid layer under the middle of a face, the linear one leaves
    # an error of the order c d_w (<n^2> / <n> + d_w) that under-drags a narrow throat. The
    # deeper layers see essentially one fluid row (the spread of their neighbours'
    # distances is below min_spread): they keep the linear value
    geometry = square_cell(0.5e-3)
    scene = porous_cell(geometry, 32, 0.2, 1e-6, 1.1)
    dx = scene.spacing
    # [1/s], [1/(m s)]: c d / a = -0.08 at the deepest solid layer, inside the cap of
    # max_ratio |v~_w| (a 5 dx throat reaches -0.5 there; the slab check did not hit the cap)
    a, c = 10.0, -1.0e4
    d_fluid = geometry.distance_to_solid(scene.positions[:, 0], scene.positions[:, 1])
    scene.velocities[:, 0] = a * d_fluid + c * d_fluid**2
    sx, sy = scene.solid_positions[:, 0], scene.solid_positions[:, 1]
    depth = -geometry.distance_to_solid(sx, sy)
    face = (np.abs(sy - 0.5e-3) < 0.08e-3) & (np.abs(np.abs(sx - 0.5e-3) - 0.25e-3) < 3.3 * dx)
    assert face.sum() >= 12
    expected = -a * depth[face] + c * depth[face]**2
    quadratic = _solid_values(config, scene, "quadratic")[face]
    linear = _solid_values(config, scene, "linear")[face]
    first = depth[face] < dx
    assert first.sum() >= 6
    assert np.abs(quadratic - expected)[first].max() < 1e-9 * a * dx
    assert np.abs(linear - expected)[first].min() > 0.1 * abs(c) * dx**2
    assert np.abs(quadratic - linear)[~first].max() < 1e-9 * a * dx
    # a linear profile stays exact
    scene.velocities[:, 0] = a * d_fluid
    assert np.abs(_solid_values(config, scene, "quadratic")[face]
                  + a * depth[face]).max() < 1e-9 * a * dx


def _shear_wave_viscosity(config, positions, n, side, amplitude):
    """Effective viscosity [m^2/s] of the cell scheme from the decay of u_x = U sin(k y)
    in a doubly periodic box: the fitted decay rate of the mode over 0.01-0.04 s over
    k^2 (the first 0.005 s let the pressure adjust)."""
    scheme = study_scheme(config, sort_by_cell=False)
    k = 2.0 * np.pi / side
    velocities = np.zeros_like(positions)
    velocities[:, 0] = amplitude * np.sin(k * positions[:, 1])
    times = tuple(0.005 * i for i in range(1, 9))
    scene = scenes.Scene(name="shear wave", positions=positions, velocities=velocities,
                         spacing=side / n, lx=side, ly=side, periodic_x=True, periodic_y=True,
                         wall_bottom=False, wall_top=False, velocity_scale=amplitude,
                         length_scale=side)
    run = Solver(scene, scheme, Control(stop="time", end_time=times[-1], sample_interval=0.005,
                                        output_times=times)).run()
    amplitudes = []
    for t in times[1:]:
        y, u = run.snapshots[t]["positions"][:, 1], run.snapshots[t]["velocities"][:, 0]
        fit = np.linalg.lstsq(np.c_[np.sin(k * y), np.cos(k * y)], u, rcond=None)[0]
        amplitudes.append(np.hypot(*fit))
    rate = -np.polyfit(times[1:], np.log(amplitudes), 1)[0]
    return rate / k**2


def test_disordered_particles_do_not_raise_the_effective_viscosity(config):
    # The cells' flow turns the lattice into a disordered arrangement (cylinder 64 at steady
    # state: nearest-neighbour distance 0.83 +- 0.09 dx). Relaxed from random 0.3 dx
    # displacements, a periodic box reaches the same (0.85 +- 0.09 dx at 32 across), and a
    # shear wave decays there slightly *faster* than on the lattice: nu_eff / nu - 1 =
    # -0.84% against -0.62% at 32 across (seeds 1-3: -0.84 to -0.95%; at 64: -0.50%
    # against -0.20%). So disorder would raise the SPH permeability, not lower it: it is
    # not why the cylinder cell ended 1% below FEM at 128 across with the artificial stress
    # (that was the artificial stress's own drag, see README).
    from scipy.spatial import cKDTree

    n, side, nu = 32, 1e-3, config["fluid"]["kinematic_viscosity"]
    dx = side / n
    lattice = scenes.lattice(n, n, dx)
    rng = np.random.default_rng(1)
    shaken = np.mod(lattice + rng.uniform(-0.3, 0.3, lattice.shape) * dx, side)
    # the shaken start is violent
    loose = study_scheme(config, sort_by_cell=False, guard_max_density_deviation=0.5,
                         guard_max_mach=5.0)
    box = scenes.Scene(name="glass", positions=shaken, velocities=np.zeros_like(shaken),
                       spacing=dx, lx=side, ly=side, periodic_x=True, periodic_y=True,
                       wall_bottom=False, wall_top=False, velocity_scale=1e-3,
                       length_scale=side)
    glass = np.mod(Solver(box, loose, Control(stop="time", end_time=0.15,
                                              sample_interval=0.005)).run().positions, side)
    nearest = cKDTree(glass, boxsize=side).query(glass, 2)[0][:, 1] / dx
    assert nearest.std() > 0.06 and nearest.mean() < 0.9      # disordered, as in the cells
    on_lattice = _shear_wave_viscosity(config, lattice, n, side, 1e-3) / nu - 1.0
    disordered = _shear_wave_viscosity(config, glass, n, side, 1e-3) / nu - 1.0
    assert -0.008 < on_lattice < -0.004           # the kernel's smoothing error, O((k h)^2)
    assert on_lattice - 0.005 < disordered < on_lattice


def _slab_error(config, resolution, gap_spacings, offset):
    """k / (H^3 / (12 L)) - 1 and its standard error for a plane channel of gap_spacings
    lattice spacings between solid-particle walls (a full-width slab in the periodic cell),
    both walls ``offset`` spacings above the lattice faces."""
    import logging

    from porescale import config as study_config
    from porescale import params as job_params
    from porescale.averaging import run_cell
    from porescale.geometry import PeriodicCell, Rectangle

    length = config["cells"]["size"]
    dx = length / resolution
    gap = gap_spacings * dx
    slab = Rectangle(0.0, gap + offset * dx, length, length + offset * dx)
    # a shape spanning the period is refused by default (the fluid would not connect across
    # y); here that is the point: the fluid is a channel in x
    cell = PeriodicCell(length, length, (slab,), name="slab", check_shapes=False)
    nu, body_force = config["fluid"]["kinematic_viscosity"], config["cells"]["body_force"]
    cells_sph = config["cells"]["sph"]
    record, *_ = run_cell(
        cell, resolution, config["fluid"],
        study_config.scheme(config, config["study_scheme"], "cell"), body_force,
        job_params.run_control_with(config, cells_sph["run_control"]),
        job_params.averaging(cells_sph), config["cells"]["profile_points"],
        cells_sph["profile_snapshots"], logging.getLogger("slab"),
        velocity_scale=body_force * gap ** 2 / (8 * nu))
    return record["k_darcy"] / (gap ** 3 / (12 * length)) - 1, record["standard_error"]


def test_a_channel_between_solid_walls_has_the_straight_wall_error_of_d52(config):
    """A full-width solid slab makes a plane channel with k = H^3 / (12 L): the solid
    particles' no-slip on a straight wall, with nothing else. D52 measured the error as
    1.0-1.26 / n^2 of k for a gap of n spacings (+1.88% at n = 8, standard error 0.03%)."""
    spacings = 8
    error, standard_error = _slab_error(config, 16, spacings, 0.0)
    allowance = 3 * standard_error
    assert 1.0 / spacings ** 2 - allowance <= error <= 1.26 / spacings ** 2 + allowance


def test_a_fluid_row_close_to_a_wall_does_not_under_drag_it(config):
    # the gap of 8 spacings with both walls 0.4 spacings above the lattice faces, so the
    # first fluid rows lie 0.9 and 0.1 spacings from their walls. Measured with
    # no_slip.min_distance = 0.05 (D55): +0.22% (standard error 0.22%), against +1.88% with
    # the walls on the faces; with the earlier floor 0.25, which made the row 0.1 dx from
    # the wall look 0.25 dx from it, +6.24%
    spacings = 8
    error, standard_error = _slab_error(config, 16, spacings, 0.4)
    allowance = 3 * standard_error
    assert -allowance <= error <= 1.26 / spacings ** 2 + allowance
