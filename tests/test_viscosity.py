"""The implicit viscous step (sphcore.viscosity): Crank-Nicolson in time, stable beyond the
explicit viscous limit, and the same start-up flow as the explicit step."""

import pytest

from porescale import validation
from porescale.config import deep_merge, scheme as scheme_config
from sphcore.simulation import SimulationDiverged

FLOW = {"body_force": 0.02}
WIDTH = 1.0e-3


def _channel_scheme(config, **sph):
    return deep_merge(scheme_config(config, config["study_scheme"], "channel"), sph)


# the sound speed of density_variation 0.01 (the cells'), where a channel's acoustic limit
# at 20 across allows an implicit step only 1.28x the explicit one (below min_step_ratio, so
# the step stays explicit) and at 40 across lies 2.5x above the explicit viscous limit (the
# study's channels allow 0.02, where the implicit bound sets dt from 40 across)
CELLS_SOUND_SPEED = {"equation_of_state": {"density_variation": 0.01}}


def _startup(config, sph, resolution=40, end_time=0.1):
    rc = dict(config["run_control"], stop="time", end_time=end_time)
    record, _, _ = validation.run_channel("poiseuille", resolution, WIDTH, config["fluid"], sph,
                                          rc, FLOW, output_times=(0.01, 0.1)[:2 if end_time >= 0.1 else 1])
    return record


def test_a_scene_whose_step_another_limit_sets_runs_explicitly(config):
    # at 20 across the acoustic limit sets dt, so the implicit step would only cost more
    record = _startup(config, _channel_scheme(config, implicit_viscosity={"enabled": True},
                                              **CELLS_SOUND_SPEED),
                      resolution=20, end_time=0.01)
    assert not record["implicit_viscosity"]
    assert record["dt"] <= min(record["dt_limits"].values())


def test_implicit_step_beyond_the_explicit_limit_gives_the_explicit_start_up_flow(config):
    # at 40 across the explicit step is viscous-limited (1.12e-4 s); the implicit one runs at
    # its own bound viscous_implicit h^2 / nu (3.70e-4 s). Measured L2 errors against the
    # series, both: 2.93e-4 at 0.01 s, 5.44e-4 at 0.1 s (the spatial error); the time error
    # is far below them
    explicit = _startup(config, _channel_scheme(config, implicit_viscosity={"enabled": False}))
    implicit = _startup(config, _channel_scheme(config, implicit_viscosity={"enabled": True}))
    assert not explicit["implicit_viscosity"] and implicit["implicit_viscosity"]
    assert explicit["dt"] <= explicit["dt_limits"]["viscous"]
    assert implicit["dt"] > 1.5 * explicit["dt"]
    assert implicit["steps"] < 0.67 * explicit["steps"]
    for k in (0, 1):
        assert implicit["l2_rel_error"][k] < 1e-3
        assert implicit["l2_rel_error"][k] == pytest.approx(explicit["l2_rel_error"][k],
                                                            rel=0.02)


@pytest.mark.parametrize("sweeps", [1, 3])
def test_implicit_step_is_stable_where_the_explicit_one_diverges(config, sweeps):
    # a fixed dt of 3 x the explicit viscous limit at 40 across (sound speed lowered so that
    # the acoustic limit is not the one crossed): explicit diverges within a few steps,
    # implicit follows the series
    limit = config["sph"]["time_step"]["viscous"] * (1.1 * WIDTH / 40) ** 2 / 1.0e-6
    dt = 0.01 / round(0.01 / (3.0 * limit))
    override = {"time_step": {"mode": "fixed", "fixed": dt, "allow_unstable": True},
                "equation_of_state": {"sound_speed": 0.02}}
    with pytest.raises(SimulationDiverged):
        _startup(config, _channel_scheme(config, implicit_viscosity={"enabled": False},
                                         **override), end_time=0.02)
    record = _startup(config, _channel_scheme(
        config, implicit_viscosity={"enabled": True, "sweeps": sweeps}, **override))
    assert record["dt"] == pytest.approx(dt) and record["implicit_viscosity"]
    assert max(record["l2_rel_error"][:2]) < 3e-3


def test_the_implicit_step_keeps_its_own_fourier_bound(config):
    # Couette at 80 across: acoustic limit 3.4e-4 s, explicit viscous 2.8e-5 s; the implicit
    # step's bound viscous_implicit h^2 / nu (9.5e-5 s) sets dt
    from sphcore.scenes import couette_channel
    from sphcore.simulation import Scheme, choose_sound_speed, choose_time_step

    scheme = Scheme.from_config(config["fluid"], _channel_scheme(config))
    scene = couette_channel(80, WIDTH, config["validation"]["couette"]["wall_velocity"])
    dt, limits = choose_time_step(scene, scheme, choose_sound_speed(scene, scheme), 0.01)
    h = scheme.smoothing_length_ratio * scene.spacing
    assert limits["viscous"] < dt <= scheme.time_step_viscous_implicit * h * h / 1.0e-6
    assert dt < limits["cfl"]


def test_the_implicit_step_is_taken_only_where_it_pays_for_its_cost(config):
    # Poiseuille at 40 across: explicit viscous limit 1.13e-4 s, acoustic 2.86e-4 s (2.5x):
    # implicit at the default min_step_ratio 1.3, explicit where the ratio asked is 3
    from sphcore.scenes import poiseuille_channel
    from sphcore.simulation import Scheme, choose_sound_speed, choose_time_step

    scene = poiseuille_channel(40, WIDTH, FLOW["body_force"], 1.0e-6)
    steps = {}
    for ratio in (1.3, 3.0):
        scheme = Scheme.from_config(config["fluid"], _channel_scheme(
            config, implicit_viscosity={"enabled": True, "min_step_ratio": ratio},
            **CELLS_SOUND_SPEED))
        steps[ratio], limits = choose_time_step(scene, scheme,
                                                choose_sound_speed(scene, scheme), 0.01)
    assert limits["viscous"] < steps[1.3] <= limits["cfl"]
    assert steps[3.0] <= limits["viscous"] and steps[1.3] > 2.4 * steps[3.0]


def test_the_transport_velocity_does_not_depend_on_the_time_steps_cfl(config):
    # its coefficient (dt_a / 2) p_b takes dt_a from its own Courant number
    from porescale.geometry import cylinder_cell
    from sphcore.porous import porous_cell
    from sphcore.simulation import Control, Scheme, Solver

    scene = porous_cell(cylinder_cell(0.5e-3), 16, 0.2, 1.0e-6, 1.0)
    sph = scheme_config(config, config["study_scheme"])
    control = Control(stop="steps", steps=1, sample_interval=1.0e-3)
    solvers = [Solver(scene, Scheme.from_config(config["fluid"], deep_merge(
        sph, {"time_step": {"cfl": cfl}})), control) for cfl in (0.3, 0.39)]
    assert solvers[1].dt > 1.2 * solvers[0].dt
    assert solvers[1].terms.transport_velocity == solvers[0].terms.transport_velocity > 0.0


def test_the_solve_takes_the_no_slip_of_solid_particles_implicitly(config):
    # the cylinder cell at 32 across with nu 30x and b 30x the study's (the same velocity
    # scale): its step is at the implicit bound, a Fourier number of 0.50 (Courant 0.45),
    # where cells at 128 across diverged with the study's fluid. Measured over 1,500 steps
    # from rest: largest density
    # deviation 0.94% with the no-slip map in the solve; with the solid velocities held
    # fixed in it (e_w = 0) the run diverged at step 40 (density guard)
    from porescale.config import regular_cell
    from porescale.params import cell_geometry
    from sphcore.porous import porous_cell
    from sphcore.simulation import Control, Scheme, Solver

    nu = 3.0e-5
    fluid = dict(config["fluid"], kinematic_viscosity=nu)
    scheme = Scheme.from_config(fluid, scheme_config(config, config["study_scheme"]))
    cell = regular_cell(cell_geometry(config, "cylinder"), "cylinder")
    scene = porous_cell(cell, 32, 0.2 * nu / 1.0e-6, nu, scheme.smoothing_length_ratio)
    solver = Solver(scene, scheme, Control(stop="steps", steps=1500, sample_interval=0.01))
    h = scheme.smoothing_length_ratio * scene.spacing
    assert solver.implicit_viscosity and nu * solver.dt / h**2 > 0.45
    result = solver.run()
    assert result.steps == 1500 and result.max_density_deviation < 0.015


def _array_solver(config, steps, **sph):
    # the square array of solid fraction 0.1 at 64 across: its lattice puts fluid particles
    # 0.1 dx below and above the cylinder, velocity scale the Stokes FEM's peak speed
    from porescale.geometry import cylinder_for_solid_fraction
    from sphcore.porous import porous_cell
    from sphcore.simulation import Control, Scheme, Solver

    scheme = Scheme.from_config(config["fluid"], deep_merge(
        scheme_config(config, config["study_scheme"]), sph))
    scene = porous_cell(cylinder_for_solid_fraction(0.1, config["cells"]["size"]), 64,
                        config["cells"]["body_force"], scheme.viscosity,
                        scheme.smoothing_length_ratio, velocity_scale=0.0172)
    return Solver(scene, scheme, Control(stop="steps", steps=steps, sample_interval=0.01))


def test_the_explicit_step_beside_solid_particles_keeps_the_stiffer_viscous_bound(config):
    # a solid particle takes up to no_slip.max_ratio times minus the velocity of the fluid
    # beside it, which stiffens that fluid's viscous coupling: measured on this cell, the
    # explicit step at 0.15 h^2 / nu (the channels' bound) diverged at step 100 from rest
    # (density guard, a particle 0.1 dx below the cylinder); at 0.12 and 0.10 it ran to its
    # steady state (k -0.326% against FEM both); the default viscous_solid is 0.12 over
    # stability.required_margin
    explicit_only = {"implicit_viscosity": {"min_step_ratio": 100.0}}
    solver = _array_solver(config, 300, time_step={"viscous_solid": 0.15}, **explicit_only)
    assert not solver.implicit_viscosity
    with pytest.raises(SimulationDiverged):
        solver.run()
    solver = _array_solver(config, 1500, **explicit_only)
    h = solver.smoothing_length
    assert not solver.implicit_viscosity
    assert solver.dt <= config["sph"]["time_step"]["viscous_solid"] * h * h / 1.0e-6
    assert solver.run().max_density_deviation < 0.02


def test_the_stiffer_viscous_bound_applies_to_scenes_with_the_surface_no_slip_only(config):
    from porescale.geometry import cylinder_cell
    from sphcore.porous import porous_cell
    from sphcore.scenes import poiseuille_channel
    from sphcore.simulation import Scheme, choose_sound_speed, choose_time_step

    ts = config["sph"]["time_step"]
    cell = porous_cell(cylinder_cell(0.5e-3), 32, 0.2, 1.0e-6, 1.1)
    channel = poiseuille_channel(40, WIDTH, FLOW["body_force"], 1.0e-6)
    cases = [(cell, "cell", {}, ts["viscous_solid"]),
             (cell, "cell", {"no_slip": {"mode": "adami"}}, ts["viscous"]),
             (channel, "channel", {}, ts["viscous"])]
    for scene, kind, sph, factor in cases:
        scheme = Scheme.from_config(config["fluid"], deep_merge(
            scheme_config(config, config["study_scheme"], kind), sph))
        _, limits = choose_time_step(scene, scheme, choose_sound_speed(scene, scheme), 0.01)
        h = scheme.smoothing_length_ratio * scene.spacing
        assert limits["viscous"] == pytest.approx(factor * h * h / 1.0e-6)
    assert ts["viscous_solid"] < ts["viscous"]


def test_an_active_solve_without_a_sweep_is_refused():
    # the last sweep applies the correction, so zero sweeps would leave the velocity at v*
    from sphcore.viscosity import allocate

    with pytest.raises(ValueError, match="implicit_viscosity.sweeps = 0"):
        allocate(True, 0, 1.0e-5, 10, 0, 8)
    assert allocate(False, 0, 1.0e-5, 10, 0, 8).sweeps == 0
