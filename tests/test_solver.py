
import numpy as np
import pytest

from porescale import validation
from sphcore import neighbours, scenes
from sphcore.boundaries import ghost_velocity, lennard_jones
from sphcore.neighbours import IMAGE_BOTTOM, IMAGE_TOP, image_y
from sphcore.simulation import Control, Scheme, SimulationDiverged, Solver, jit_warmup
from sphcore.steady import SteadyDetector, fit_relaxation
from porescale.config import deep_merge, scheme as scheme_config
from conftest import rates, study_scheme

FLUID = {"density": 1000.0, "kinematic_viscosity": 1.0e-6}


_scheme = study_scheme


def _rates(solver):
    return rates(solver)[:2]


def test_jit_warmup_runs(config):
    # the schema's default scheme in the channel (the paper's terms), the study's in the
    # cell: variants that other tests compile too
    assert jit_warmup(scenes=("channel",)) > 0.0
    assert jit_warmup(_scheme(config), scenes=("cell",)) > 0.0
    with pytest.raises(ValueError, match="scene kind 'box' is not allowed"):
        jit_warmup(scenes=("box",))


def test_ghost_velocity_fixed_and_moving_walls():
    assert ghost_velocity(0.3, 0.1, IMAGE_BOTTOM, 0.0, 0.0) == (-0.3, -0.1)
    assert ghost_velocity(0.3, 0.1, IMAGE_TOP, 0.0, 2.0) == (2.0 * 2.0 - 0.3, -0.1)
    assert ghost_velocity(0.3, 0.1, 0, 5.0, 5.0) == (0.3, 0.1)
    # the ghost mirrors the particle's position about the wall, so the average of particle and
    # ghost sits on the wall with the wall's velocity: no slip, no penetration
    y, ly = 0.2, 1.0
    assert 0.5 * (y + image_y(y, IMAGE_BOTTOM, ly)) == 0.0
    assert 0.5 * (y + image_y(y, IMAGE_TOP, ly)) == ly
    u_g, v_g = ghost_velocity(0.3, 0.1, IMAGE_TOP, 0.0, 2.0)
    assert (0.5 * (0.3 + u_g), 0.5 * (0.1 + v_g)) == (2.0, 0.0)


def test_lennard_jones_repels_inside_cutoff_only():
    assert lennard_jones(0.6, 1.0, 0.5, 12.0, 4.0) == 0.0
    assert lennard_jones(0.5, 1.0, 0.5, 12.0, 4.0) == 0.0
    assert lennard_jones(0.4, 1.0, 0.5, 12.0, 4.0) > 0.0


@pytest.mark.parametrize("u_wall", [0.0, 2.5e-3])
def test_uniform_flow_between_walls_moving_with_it_is_force_free(config, u_wall):
    # walls and fluid moving together: the mirror ghosts carry the same velocity, so no
    # shear and no acceleration anywhere (up to round-off of the pressure-free state)
    scene = scenes.couette_channel(20, 1e-3, 2.5e-3)
    scene.u_wall_bottom = scene.u_wall_top = u_wall
    scene.velocities[:, 0] = u_wall
    solver = Solver(scene, _scheme(config), Control(stop="steps", steps=1))
    acc, drho = _rates(solver)
    assert np.abs(acc).max() < 1e-12
    assert np.abs(drho).max() < 1e-9


def test_moving_wall_drags_the_first_row(config):
    scene = scenes.couette_channel(20, 1e-3, 2.5e-3)
    solver = Solver(scene, _scheme(config), Control(stop="steps", steps=1))
    acc, _ = _rates(solver)
    top_row = scene.positions[:, 1] > 1e-3 - 0.05e-3
    assert np.all(acc[top_row, 0] > 0)
    assert np.abs(acc[~top_row & (scene.positions[:, 1] < 0.8e-3), 0]).max() < 1e-3 * acc[top_row, 0].min()


def test_momentum_conserved_in_periodic_box(config):
    scene = scenes.periodic_box(16, 1e-3)
    rng = np.random.default_rng(3)
    scene.velocities[:] = rng.normal(0, 1e-3, scene.velocities.shape)
    scene.velocity_scale = 3e-3
    # every pair term on (the variant of the direct-sum test below), the viscous term
    # explicit: the implicit step's Jacobi sweep scales each particle's correction by its own
    # diagonal, which conserves momentum only as far as the solve converges (docs/method.md);
    # a thin skin, so that the particles' motion relative to each other (the random field
    # decays into a common drift, which does not count) rebuilds the lists within the run
    solver = Solver(scene, _scheme(config, xsph=True, artificial_stress=True,
                                   density="continuity", implicit_viscosity=False,
                                   skin_ratio=0.05),
                    Control(stop="steps", steps=200, sample_interval=1e-3))
    p_start = scene.velocities.sum(axis=0)
    result = solver.run()
    p_end = result.velocities.sum(axis=0)
    scale = np.abs(scene.velocities).sum()
    assert np.abs(p_end - p_start).max() < 1e-12 * scale
    assert result.list_rebuilds > 0   # the run exercised Verlet-list rebuilds


def test_pair_loop_equals_a_direct_sum_over_all_pairs(config):
    # the loop evaluates each fluid pair once and gives the partner its share; against the
    # formulas summed directly over every ordered pair (numpy, O(N^2)) on a disordered
    # periodic box with every term on and the continuity density
    from conftest import dw_quintic
    from sphcore.kernel import w_quintic

    scene = scenes.periodic_box(10, 1e-3)
    rng = np.random.default_rng(5)
    dx = scene.spacing
    scene.positions[:] = np.mod(scene.positions + rng.uniform(-0.2, 0.2, scene.positions.shape)
                                * dx, 1e-3)
    scene.velocities[:] = rng.normal(0, 1e-3, scene.velocities.shape)
    scene.velocity_scale = 3e-3
    scheme = _scheme(config, xsph=True, artificial_stress=True, transport_velocity=True,
                     density="continuity")
    solver = Solver(scene, scheme, Control(stop="steps", steps=1, sample_interval=1e-3))
    n = scene.n_fluid
    solver.particles.density[:] = 1000.0 * (1.0 + rng.uniform(-0.01, 0.01, n))
    acc, drho, drift = (a.copy() for a in rates(solver))
    f, terms, p = solver.fluid, solver.terms, solver.particles
    mass, h, nu, eta2 = f.mass, f.smoothing_length, f.viscosity, f.viscosity_softening
    bx, by, stress = f.body_force_x, f.body_force_y, terms.artificial_stress
    xsph_eps, tcoef = terms.xsph, terms.transport_velocity
    pos, vel, rho, prs = p.position, p.velocity, p.density, p.pressure_terms
    d = pos[:, None, :] - pos[None, :, :]
    d -= 1e-3 * np.round(d / 1e-3)
    r = np.hypot(d[..., 0], d[..., 1])
    np.fill_diagonal(r, np.inf)
    w = np.vectorize(lambda q: w_quintic(q, h) if np.isfinite(q) else 0.0)(r)
    dw = np.vectorize(lambda q: dw_quintic(q, h) if np.isfinite(q) else 0.0)(r)
    grad = dw[..., None] * d / np.where(np.isfinite(r), r, 1.0)[..., None]
    v = vel[:, None, :] - vel[None, :, :]
    p, p_rho2, rcoef = prs[:, 0], prs[:, 1], prs[:, 2]
    pterm = p_rho2[:, None] + p_rho2[None, :]
    both = (p[:, None] > 0) & (p[None, :] > 0)
    rij = np.where(both, stress.eps2 * pterm, rcoef[:, None] + rcoef[None, :])
    pterm = pterm + rij * (w * stress.inverse_reference_weight) ** stress.exponent
    finite_r = np.where(np.isfinite(r), r, 0.0)
    visc = mass * nu * (1 / rho[:, None] + 1 / rho[None, :]) * finite_r * dw / (finite_r**2
                                                                                + eta2)
    want_acc = (-mass * (pterm[..., None] * grad).sum(1) + (visc[..., None] * v).sum(1)
                + [bx, by])
    want_drho = mass * (v * grad).sum(2).sum(1)
    fac = xsph_eps * mass * w / (0.5 * (rho[:, None] + rho[None, :]))
    inv2 = 1 / rho**2
    want_drift = (-(fac[..., None] * v).sum(1)
                  - tcoef * mass * ((inv2[:, None] + inv2[None, :])[..., None] * grad).sum(1))
    for got, want in ((acc, want_acc), (drho, want_drho), (drift, want_drift)):
        assert np.abs(got[:n] - want).max() < 1e-9 * np.abs(want).max()


@pytest.mark.parametrize("scene_kind", ["cell", "channel"])
def test_summation_density_equals_a_direct_sum_over_all_particles(config, scene_kind):
    # each fluid pair is listed once and its W scattered to the partner after the gather
    # loop; against rho_i = m sum_j W_ij summed directly (numpy) over every particle, the
    # solid ones and, in the channel, the mirror images of all of them across both walls,
    # on disordered particles
    from sphcore.kernel import w_quintic
    from sphcore.porous import porous_cell
    from porescale.geometry import cylinder_cell

    rng = np.random.default_rng(11)
    if scene_kind == "cell":
        scene = porous_cell(cylinder_cell(0.5e-3), 24, 0.2, 1e-6, 1.1)
    else:
        scene = scenes.poiseuille_channel(16, 1e-3, 0.02, 1e-6)
    dx = scene.spacing
    # within 0.2 dx of the lattice: the channel's first rows (0.5 dx) stay off the walls
    scene.positions[:] = scene.positions + rng.uniform(-0.2, 0.2, scene.positions.shape) * dx
    scene.positions[:, 0] %= scene.lx
    if scene_kind == "cell":
        scene.positions[:, 1] %= scene.ly
    solver = Solver(scene, _scheme(config, density="summation"),
                    Control(stop="steps", steps=1, sample_interval=1e-3))
    rates(solver)
    n = scene.n_fluid
    h, mass = solver.smoothing_length, solver.fluid.mass
    pos = solver.particles.position
    sources = [pos]
    if scene_kind == "channel":
        sources += [pos * [1, -1], pos * [1, -1] + [0, 2 * scene.ly]]
    want = np.zeros(n)
    for src in sources:
        d = pos[:n, None, :] - src[None, :, :]
        d[..., 0] -= scene.lx * np.round(d[..., 0] / scene.lx)
        if scene.periodic_y:
            d[..., 1] -= scene.ly * np.round(d[..., 1] / scene.ly)
        r = np.hypot(d[..., 0], d[..., 1])
        want += mass * np.vectorize(lambda q: w_quintic(q, h))(r).sum(axis=1)
    got = solver.particles.density[:n]
    assert scene.n_solid > 0 if scene_kind == "cell" else scene.n_solid == 0
    assert np.abs(got - want).max() < 1e-12 * want.max()


def test_early_poiseuille_profile_matches_series(config):
    sph = scheme_config(config, config["study_scheme"])
    rc = dict(config["run_control"], stop="time", end_time=0.1)
    rec, profiles, _ = validation.run_channel("poiseuille", 20, 1e-3, config["fluid"], sph, rc,
                                             {"body_force": 0.02}, output_times=(0.01, 0.1))
    # rec["times"] = [0.01, 0.1, "steady"]; the last entry is the final state at t = 0.1 s
    # compared with the steady profile, so only the first two are checked here
    assert rec["times"][:2] == [0.01, 0.1]
    assert rec["l2_rel_error"][0] < 3e-3 and rec["l2_rel_error"][1] < 3e-3
    assert rec["max_rel_error"][1] < 5e-3


def test_steady_poiseuille_coarse_bias_smaller_with_corrected_softening(config):
    # fast version of the 40 x 40 validation: at 20 across the corrected softening gives
    # ~0.4% steady L2 and the paper's 0.01 h^2 about twice that
    errors = {}
    for name in ("corrected", "paper"):
        rec, _, _ = validation.run_channel("poiseuille", 20, 1e-3, config["fluid"],
                                           scheme_config(config, name, "channel"),
                                           config["run_control"],
                                           {"body_force": 0.02})
        assert rec["steady_time"] is not None
        errors[name] = rec["l2_rel_error"][-1]
    assert errors["corrected"] < 5e-3
    assert errors["paper"] < 1e-2
    assert errors["corrected"] < 0.6 * errors["paper"]


def test_channel_scheme_without_the_unneeded_terms_gives_the_same_channel_flow(config):
    # the study scheme in a channel runs without artificial stress, XSPH, repulsion and
    # transport velocity (channel_overrides); with them the steady Poiseuille flow at 20
    # across is the same to within 1% of its error. Both at the channels' sound speed, so
    # that only the switched-off terms differ
    channel_sound_speed = {"equation_of_state": config["channel_overrides"]["equation_of_state"]}
    errors = {}
    for scene in ("cell", "channel"):
        sph = deep_merge(scheme_config(config, config["study_scheme"], scene),
                         channel_sound_speed)
        rec, _, _ = validation.run_channel("poiseuille", 20, 1e-3, config["fluid"], sph,
                                           config["run_control"], {"body_force": 0.02})
        errors[scene] = rec["l2_rel_error"][-1]
    assert errors["channel"] < 5e-3
    assert abs(errors["channel"] - errors["cell"]) < 0.01 * errors["cell"]


def test_divergence_guard_stops_blow_up(config):
    scene = scenes.poiseuille_channel(16, 1e-3, 0.02, 1e-6)
    s = _scheme(config, time_step_mode="fixed", time_step_fixed=5e-3,
                time_step_allow_unstable=True)
    solver = Solver(scene, s, Control(stop="steps", steps=2000, sample_interval=1e-2))
    with pytest.raises(SimulationDiverged) as err:
        solver.run()
    assert err.value.step <= 200
    msg = str(err.value)
    assert "diverged at step" in msg and "remedy" in msg


def _relaxation(t, noise=0.0, seed=0):
    rate, amp = 9.87, 0.5   # the channel's slowest mode, pi^2 nu / L^2 for L = 1 mm
    clean = 1.0 - amp * np.exp(-rate * t)
    return clean + np.random.default_rng(seed).normal(0.0, noise, t.size), amp * np.exp(-rate * t)


def test_relaxation_fit_recovers_rate_and_amplitude():
    t = 0.005 + 0.01 * np.arange(20)
    u, deficit = _relaxation(t)
    u_inf, amp, rate, rms = fit_relaxation(t, u, t[-1])
    assert rate == pytest.approx(9.87, rel=1e-3)
    assert u_inf == pytest.approx(1.0, abs=1e-6)
    assert amp == pytest.approx(deficit[-1], rel=1e-3)


@pytest.mark.parametrize("noise", [0.0, 1e-5])
def test_steady_detector_stops_when_the_remaining_change_is_below_tolerance(noise):
    tol, interval = 1e-4, 0.01
    det = SteadyDetector(tol, 3, window=20)
    t = interval * np.arange(1, 400)
    u, deficit = _relaxation(t, noise)
    for k in range(t.size):
        if det.add(u[k], t[k], t[k]):
            break
    else:
        pytest.fail("never steady")
    first_below = int(np.argmax(deficit < tol))
    # exact data: steady exactly when the third sample below the tolerance arrives; with
    # noise of 1e-5 (the level seen in 40 x 40 runs) at most a few samples either way, and
    # the true remaining change at the stop within twice the tolerance
    if noise == 0.0:
        assert k == first_below + 2
    else:
        assert abs(k - (first_below + 2)) <= 5
    assert deficit[k] < 2 * tol


def test_steady_detector_rejects_noise_above_the_tolerance():
    # a mean velocity scattering by 1% (as in a disordered porous run) is not steady at 1e-4,
    # however flat its fitted trend
    det = SteadyDetector(1e-4, 3, window=20)
    t = 0.005 * np.arange(1, 300)
    u = 1.0 + np.random.default_rng(5).normal(0.0, 1e-2, t.size)
    assert not any(det.add(uk, tk, tk) for uk, tk in zip(u, t))


def test_steady_detector_rejects_drift():
    det = SteadyDetector(1e-3, 2, window=10)
    t = 0.01 * np.arange(1, 200)
    assert not any(det.add(1.0 + 0.05 * tk, tk, tk) for tk in t)


@pytest.mark.parametrize("window", [3, 2.5])
def test_steady_detector_refuses_a_window_the_fit_cannot_use(window):
    with pytest.raises(ValueError, match=r"run_control.steady_window = .* allowed: an integer >= 4"):
        SteadyDetector(1e-3, 3, window=window)


def test_fixed_dt_must_divide_the_sample_interval(config):
    scene = scenes.poiseuille_channel(16, 1e-3, 0.02, 1e-6)
    s = _scheme(config, time_step_mode="fixed", time_step_fixed=3e-4)
    with pytest.raises(ValueError, match="sph.time_step.fixed"):
        Solver(scene, s, Control(sample_interval=1e-2))


def test_solid_skeleton_slab_channel_matches_poiseuille(config):
    # the skeleton's no-slip treatment (Adami et al. 2012) on flat walls: a fluid band 0.5 mm
    # wide between periodic solid slabs, 20 particles across the band, steady at t = 0.3 s
    # (W^2/nu = 0.25 s). Measured 0.44% L2 (the mirror-ghost channel at 20 across: 0.39%).
    from porescale.geometry import PeriodicCell, Rectangle
    from sphcore import analytic
    from sphcore.porous import porous_cell

    width = 0.5e-3
    slab = PeriodicCell(1e-3, 1e-3, (Rectangle(-0.1e-3, width, 1.1e-3, 1e-3),), name="slab",
                        check_shapes=False)
    scene = porous_cell(slab, 40, 0.02, 1e-6, config["sph"]["smoothing_length_ratio"])
    # skeleton particles only to the kernel's depth: solid row k lies (k + 1) dx from the
    # first fluid row, so a support of 3.3 dx needs 3 rows on each face of the 20-row slab
    assert scene.n_solid == 2 * 3 * 40 and scene.extra["solid_particles_dropped"] == 14 * 40
    result = Solver(scene, _scheme(config), Control(stop="time", end_time=0.3,
                                                   sample_interval=0.01)).run()
    exact = analytic.poiseuille(result.positions[:, 1], 0.3, 0.02, 1e-6, width)
    peak = analytic.poiseuille_peak(0.02, 1e-6, width)
    l2 = np.sqrt(np.mean((result.velocities[:, 0] - exact) ** 2)) / peak
    assert l2 < 6e-3
    assert result.max_density_deviation < 1e-3


def test_fluid_inside_solid_is_an_error(config):
    from porescale.geometry import cylinder_cell
    from sphcore.porous import porous_cell

    scene = porous_cell(cylinder_cell(0.5e-3), 24, 0.2, 1e-6, 1.1)
    scene.positions[0] = [0.5e-3, 0.5e-3]        # put a fluid particle in the cylinder centre
    with pytest.raises(SimulationDiverged, match="inside a solid"):
        Solver(scene, _scheme(config), Control(stop="steps", steps=20,
                                               sample_interval=1e-3)).run()


def test_background_pressure_and_summation_density_leave_a_lattice_at_rest(config):
    # a uniform lattice has zero net pressure force for any constant pressure, and its
    # summation density is uniform: a fluid at rest stays at rest
    scene = scenes.periodic_box(16, 1e-3)
    with pytest.raises(ValueError, match="sound_speed"):
        Solver(scene, _scheme(config), Control(stop="steps", steps=5, sample_interval=1e-3))
    s = _scheme(config, equation_of_state_background_pressure=1.0, density="summation",
                equation_of_state_sound_speed=0.05)
    solver = Solver(scene, s, Control(stop="steps", steps=5, sample_interval=1e-3))
    result = solver.run()
    assert np.abs(result.velocities).max() < 1e-15
    assert np.ptp(result.densities) < 1e-9 * result.densities.mean()


def test_summation_density_channel_matches_series(config):
    # with mirror images completing the support at the walls, the summation-density scheme
    # reproduces the early Poiseuille profile as well as the continuity one
    sph = dict(scheme_config(config, config["study_scheme"]), density="summation")
    rc = dict(config["run_control"], stop="time", end_time=0.1)
    rec, _, _ = validation.run_channel("poiseuille", 20, 1e-3, config["fluid"], sph, rc,
                                       {"body_force": 0.02}, output_times=(0.01, 0.1))
    assert rec["l2_rel_error"][0] < 3e-3 and rec["l2_rel_error"][1] < 3e-3


def _pairs_within(pos, n_fluid, domain, radius):
    """Every (i, j, image) closer than ``radius`` [m] that the lists must hold (numpy)."""
    images = [(neighbours.IMAGE_REAL, pos[:, 1])]
    if domain.wall_bottom:
        images.append((neighbours.IMAGE_BOTTOM, -pos[:, 1]))
    if domain.wall_top:
        images.append((neighbours.IMAGE_TOP, 2.0 * domain.ly - pos[:, 1]))
    pairs = set()
    for image, y_partner in images:
        dx = pos[:, None, 0] - pos[None, :, 0]
        dy = pos[:, None, 1] - y_partner[None, :]
        if domain.periodic_x:
            dx -= domain.lx * np.floor(dx / domain.lx + 0.5)
        if domain.periodic_y:
            dy -= domain.ly * np.floor(dy / domain.ly + 0.5)
        close = dx**2 + dy**2 < radius**2
        if image == neighbours.IMAGE_REAL:
            np.fill_diagonal(close, False)
        i, j = np.nonzero(close)
        keep = (i < n_fluid) | (j < n_fluid)       # solid-solid pairs are not listed
        pairs |= {(a, b, image) for a, b in zip(i[keep].tolist(), j[keep].tolist())}
    return pairs


@pytest.mark.parametrize("scene_name", ["channel", "cylinder_cell"])
def test_the_lists_hold_every_pair_within_the_kernel_support_at_every_step(config,
                                                                          scene_name):
    # step by step, the lists between rebuilds must hold every pair closer than 3 h (the
    # kernel's support): in a sheared channel with wall images, and in a cell whose fluid
    # drifts as a whole past its fixed solid particles (a drift that counts there); a thin
    # skin, so that the lists are rebuilt every few steps
    from porescale.geometry import cylinder_cell
    from sphcore.porous import porous_cell

    s = _scheme(config, skin_ratio=0.02, sort_by_cell=False)
    if scene_name == "channel":
        scene = scenes.poiseuille_channel(16, 1e-3, 0.02, 1e-6)
        y = scene.positions[:, 1]
        scene.velocities[:, 0] = 2.5e-4 * 4.0 * y * (1e-3 - y) / 1e-6   # a parabola
    else:
        scene = porous_cell(cylinder_cell(0.5e-3), 16, 0.2, 1e-6, s.smoothing_length_ratio)
        scene.velocities[:, 0] = 2e-3
    solver = Solver(scene, s, Control(stop="steps", steps=150, sample_interval=0.01))
    solver.start()
    radius = 3.0 * solver.smoothing_length
    rebuilds = 0
    for _ in range(150):
        rebuilds += solver.advance(1).rebuilds
        pos = solver.particles.position
        missing = (_pairs_within(pos, scene.n_fluid, solver.domain, radius)
                   - neighbours.full_pairs(scene.n_fluid, solver.lists))
        assert not missing, sorted(missing)[:5]
    assert 5 < rebuilds < 150


@pytest.mark.parametrize("scene_name", ["channel", "cylinder_cell"])
def test_verlet_list_run_equals_cell_list_every_step(config, scene_name):
    # skin 0 rebuilds the list from the cell list every step (the plain cell-list gather);
    # the default skin reuses it for many steps, until a pair's distance may have changed
    # by the skin (the flow's spread of displacements, with the walls' images or the solid
    # particles). Same physics, so the same result to round-off (only the summation order
    # of the neighbours differs); particles compared index by index, so not re-sorted
    from porescale.geometry import cylinder_cell
    from sphcore.porous import porous_cell

    results = {}
    for skin in (0.0, 0.2):
        if scene_name == "channel":
            scene = scenes.poiseuille_channel(16, 1e-3, 0.02, 1e-6)
            s = _scheme(config, skin_ratio=skin, sort_by_cell=False)
        else:
            s = _scheme(config, skin_ratio=skin, sort_by_cell=False)
            scene = porous_cell(cylinder_cell(0.5e-3), 16, 0.2, 1e-6, s.smoothing_length_ratio)
        results[skin] = Solver(scene, s, Control(stop="time", end_time=0.1,
                                                 sample_interval=0.01)).run()
    every, verlet = results[0.0], results[0.2]
    assert every.list_rebuilds >= every.steps - 1 and 0 < verlet.list_rebuilds < verlet.steps / 5
    scale = np.abs(every.velocities).max()
    assert np.abs(every.velocities - verlet.velocities).max() < 1e-10 * scale
    assert np.abs(every.positions - verlet.positions).max() < 1e-12 * 1e-3


@pytest.mark.parametrize("scene_name", ["channel", "cylinder_cell"])
def test_sorting_particles_by_cell_changes_only_their_order(config, scene_name):
    # sph.sort_by_cell permutes every per-particle array alike at each list rebuild: the
    # same particles (matched by position) with the same velocities and densities, also
    # with a solid skeleton (which keeps its order) and the cell scheme's every term
    from porescale.geometry import cylinder_cell
    from sphcore.porous import porous_cell

    results = {}
    for sort in (False, True):
        if scene_name == "channel":
            scene, end = scenes.poiseuille_channel(16, 1e-3, 0.02, 1e-6), 0.1
        else:
            scene, end = porous_cell(cylinder_cell(0.564e-3), 16, 0.2, 1e-6, 1.1), 0.05
        results[sort] = Solver(scene, _scheme(config, sort_by_cell=sort),
                               Control(stop="time", end_time=end, sample_interval=0.01)).run()
    plain, moved = results[False], results[True]
    assert plain.list_rebuilds > 0
    assert not np.array_equal(plain.positions, moved.positions)   # order did change

    def ordered(r):
        key = np.lexsort((np.round(r.positions[:, 0] / 1e-9), np.round(r.positions[:, 1] / 1e-9)))
        return r.positions[key], r.velocities[key], r.densities[key]

    (pa, va, ra), (pb, vb, rb) = ordered(plain), ordered(moved)
    assert np.abs(pa - pb).max() < 1e-12 * 1e-3
    assert np.abs(va - vb).max() < 1e-10 * np.abs(va).max()
    assert np.abs(ra - rb).max() < 1e-10 * ra.max()


@pytest.mark.parametrize("offset", [0.5, 0.0])
def test_lattice_cell_sort_restores_the_lattice_order(offset):
    # shuffled lattice points (cell centres, offset 1/2, or pixel centres on the grid lines,
    # offset 0, as image media place them) come back in the lattice's own x-major order,
    # and every per-particle array moves with its particle
    from compiled_entries import sort_by_lattice_cell
    from sphcore.state import Domain, Particles

    n, dx = 12, 1e-3 / 12
    points = scenes.lattice(n, n, dx, offset)
    order = np.random.default_rng(0).permutation(n * n)
    index = np.arange(n * n, dtype=float)

    def vectors(scale):
        return np.ascontiguousarray(points[order] * scale)

    # every array filled with a function of its particle's lattice index
    vector_scales = {"position": 1.0, "velocity": 2.0, "acceleration": 3.0, "drift": 4.0,
                     "velocity_predicted": 5.0, "acceleration_old": 6.0,
                     "position_at_build": 7.0}
    scalar_scales = {"density": 1.0, "density_rate": -1.0, "density_predicted": 2.0,
                     "density_rate_old": 3.0}
    particles = Particles(
        **{name: vectors(scale) for name, scale in vector_scales.items()},
        **{name: scale * index[order] for name, scale in scalar_scales.items()},
        pressure_terms=np.repeat(index[order, None], 5, axis=1))
    sort_by_lattice_cell(particles, n * n, Domain(1e-3, 1e-3, True, True, False, False), dx)
    for name, scale in vector_scales.items():
        assert np.array_equal(getattr(particles, name), points * scale), name
    for name, scale in scalar_scales.items():
        assert np.array_equal(getattr(particles, name), index * scale), name
    assert np.array_equal(particles.pressure_terms, np.repeat(index[:, None], 5, axis=1))


def test_stability_run_classifies_stable_and_unstable(config):
    from porescale.stability import run_case

    sph = scheme_config(config, config["study_scheme"])
    ok = run_case("time_step_factor", 1.0, 16, 1e-3, config["fluid"], sph, 0.05, 0.05)
    assert ok["stable"] and ok["reason"] == "ok" and ok["error"] < 0.05
    # with the implicit viscous step the acoustic limit is the one crossed, and the
    # instability needs ~35 steps to show
    bad = run_case("time_step_factor", 8.0, 16, 1e-3, config["fluid"], sph, 0.5, 0.05)
    assert not bad["stable"] and bad["steps"] < 200
    assert bad["reason"] in ("Mach limit", "non-finite state", "density deviation",
                             "particle left the fluid domain", "particle clumping")
    assert bad["max_density_deviation"] >= 0.0 or bad["reason"] == "non-finite state"


def test_a_clumped_initial_state_is_refused_before_any_step(config):
    # the lists hold a fixed number of neighbours (60% above a lattice's); particles piled
    # into one spot overflow them at the first build, which must stop the run with the
    # diagnosis instead of letting the pair loops read past the rows
    scene = scenes.poiseuille_channel(16, 1e-3, 0.02, 1e-6)
    scene.positions[:] = 0.5e-3 + 1e-6 * np.random.default_rng(3).uniform(
        -1, 1, scene.positions.shape)
    solver = Solver(scene, _scheme(config), Control(stop="steps", steps=10,
                                                    sample_interval=1e-3))
    with pytest.raises(SimulationDiverged, match="particle clumping") as err:
        solver.run()
    assert err.value.step == 0


def test_fixed_time_step_beyond_the_stable_region_is_refused(config):
    scene = scenes.poiseuille_channel(16, 1e-3, 0.02, 1e-6)
    s = _scheme(config, time_step_mode="fixed", time_step_fixed=2e-3)   # ~5x automatic
    with pytest.raises(ValueError, match="sph.time_step.fixed = 0.002 s is not allowed"):
        Solver(scene, s, Control(sample_interval=1e-2))
    s.time_step_allow_unstable = True
    Solver(scene, s, Control(sample_interval=1e-2))        # forced: prepared, not refused


def test_shepard_line_interpolation_is_exact_for_uniform_flow():
    from porescale.geometry import cylinder_cell
    from porescale.averaging import interpolate_velocity
    from sphcore.porous import porous_cell

    geom = cylinder_cell(0.5e-3)
    scene = porous_cell(geom, 24, 0.2, 1e-6, 1.1)
    vel = np.zeros_like(scene.positions)
    vel[:, 0] = 3e-3
    y = np.linspace(0, 1e-3, 41)
    pts = np.column_stack([np.full_like(y, 0.5e-3), y])
    u = interpolate_velocity(scene.positions, vel, pts, geom, 1.1 * scene.spacing, 1e-3, 1e-3)
    inside = geom.solid_mask(pts[:, 0], pts[:, 1])
    assert inside.any() and np.all(u[inside] == 0.0)
    assert np.allclose(u[~inside], 3e-3, rtol=1e-12)


def test_a_scheme_value_outside_its_choices_is_refused(config):
    # the config's schema refuses these before any job; a scheme built in code is checked too
    with pytest.raises(ValueError, match="no_slip_mode = 'distance' is not allowed; allowed: "
                                         "'adami', 'quadratic'"):
        _scheme(config, no_slip_mode="distance")
    with pytest.raises(ValueError, match="density = 'sum' is not allowed"):
        _scheme(config, density="sum")
    with pytest.raises(ValueError, match="fields \\['cfl'\\] are not allowed"):
        _scheme(config, cfl=0.3)


def test_solid_particles_beside_walls_are_refused(config):
    # the lists hold no mirror images of solid particles: such a scene would be wrong
    scene = scenes.poiseuille_channel(16, 1e-3, 0.02, 1e-6)
    scene.solid_positions = scene.positions[:4].copy()
    with pytest.raises(ValueError, match="solid particles in a scene with walls are not "
                                         "allowed"):
        Solver(scene, _scheme(config), Control(stop="steps", steps=1, sample_interval=1e-3))


def test_terms_compiled_in_at_zero_strength_run_as_compiled_out(config):
    # sph.compiled_terms = all puts the terms that are off into the pair loops at zero
    # strength, so that the stability sweeps' switched runs share one compiled variant
    # (D66); their contributions are exact zeros, so a run must be the one with those terms
    # compiled out to round-off (the two variants' code may fuse a multiply-add
    # differently: measured 4e-16 of the velocities after 100 steps, where an XSPH of 1e-9
    # instead of 0 moves the positions by 3e-12 of their largest): the study scheme's
    # channel, which runs with all four off (the mirror images' side lists, the walls'
    # repulsion), from disorder
    channel = scheme_config(config, config["study_scheme"], "channel")
    off = ("artificial_stress", "xsph", "wall_repulsion", "transport_velocity")
    assert not any(channel[term]["enabled"] for term in off)
    finals = []
    for compiled in ("used", "all"):
        scene = scenes.poiseuille_channel(16, 1e-3, 0.02, 1e-6)
        rng = np.random.default_rng(3)
        scene.positions[:] += rng.uniform(-0.05, 0.05, scene.positions.shape) * scene.spacing
        scene.positions[:, 0] %= scene.lx
        scheme = Scheme.from_config(config["fluid"], {**channel, "compiled_terms": compiled})
        solver = Solver(scene, scheme, Control(stop="steps", steps=100, sample_interval=1e-3))
        if compiled == "all":
            t = solver.terms
            assert t.artificial_stress.eps2 == 0.0 and t.xsph == 0.0
            assert t.wall_repulsion.strength == 0.0 and t.transport_velocity == 0.0
        result = solver.run()
        finals.append((result.positions, result.velocities))
    (pos_used, vel_used), (pos_all, vel_all) = finals
    assert np.abs(pos_all - pos_used).max() <= 1e-12 * np.abs(pos_used).max()
    assert np.abs(vel_all - vel_used).max() <= 1e-12 * np.abs(vel_used).max()
    assert np.abs(vel_used).max() > 0.0
