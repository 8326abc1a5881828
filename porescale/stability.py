"""Stability study of the SPH scheme on the Poiseuille channel: one parameter varied at a time.

A run is classified **unstable** when the divergence guard stops it (NaN/Inf, density
deviation, a particle through a wall, Mach limit, neighbour-list overflow: the guard's
criterion is the reason), or when it ends but its steady error against the series solution
exceeds ``error_bound`` ("inaccurate": kinetic energy growth or loss of the steady state shows
up there). Otherwise it is **stable**, and its error is recorded.

Parameters (each relative to the default scene):
  time_step_factor  dt = factor x the automatic (Morris) time step, fixed
  mach              sound speed c_s = V / Mach, V the peak velocity
  reynolds          body force b = 8 Re nu^2 / L^3 (Re = u_peak L / nu)
  h_over_dx         smoothing length ratio
  disorder          initial random displacement, uniform in a disc of radius value x dx
  artificial_stress / xsph / wall_repulsion / transport_velocity
                    0 = switched off, 1 = switched on (against the scheme given)
  long_run          default settings run for value x end_time

Each entry also records the dimensionless numbers of its run (:func:`stability_numbers`), so
that the region found in one scene can be stated for any other (``porescale.region``).
"""

import math

import numpy as np

from sphcore import analytic, scenes
from sphcore.porous import porous_cell
from sphcore.simulation import (Control, NotSteady, Scheme, SimulationDiverged, Solver,
                                choose_sound_speed, choose_time_step,
                                implicit_viscosity_used)

from .config import STEADY_KEYS, SWITCHED_TERMS


def describe(entry, error_name="error"):
    """One line on a stability entry: value, verdict and why, steps, error, density."""
    error = f"{entry['error']:.4g}" if "error" in entry else "-"
    dev = entry.get("max_density_deviation", math.nan)
    return (f"{entry['parameter']} = {entry['value']:g}: "
            f"{'stable' if entry['stable'] else 'UNSTABLE'} ({entry['reason']}) after "
            f"{entry['steps']} steps, {error_name} {error}, max density deviation {dev:.3g}")


def stability_numbers(smoothing_length, dt, sound_speed, velocity_scale, length_scale,
                      viscosity, body_force):
    """The dimensionless numbers that bound an explicit weakly compressible SPH run.

    courant          (c_s + V) dt / h    acoustic CFL number
    fourier          nu dt / h^2         viscous diffusion number
    force_number     dt sqrt(|b| / h)    body-force number
    compressibility  max(V^2, nu V / L, |b| L) / c_s^2, the relative density variation the
                     flow imposes (Morris et al. 1997; the automatic sound speed makes it
                     equal to sph.equation_of_state.density_variation)
    Inputs in SI units: h [m], dt [s], c_s and V [m/s], L [m], nu [m^2/s], b [N/kg].
    """
    h, b = smoothing_length, abs(body_force)
    return {
        "courant": (sound_speed + velocity_scale) * dt / h,
        "fourier": viscosity * dt / h**2,
        "force_number": dt * math.sqrt(b / h),
        "compressibility": max(velocity_scale**2, viscosity * velocity_scale / length_scale,
                               b * length_scale) / sound_speed**2,
    }


def scene_numbers(scene, scheme, sample_interval):
    """:func:`stability_numbers` of ``scene`` run with ``scheme`` (the time step and sound
    speed the solver would choose, or the fixed ones). Without the Fourier number where
    the run takes the viscous term implicitly (``implicit_viscosity_used``): the explicit
    step's stable region says nothing about that step, whose bound is the time-step
    criterion ``time_step.viscous_implicit`` (docs/decisions.md, D48)."""
    c = choose_sound_speed(scene, scheme)
    dt, limits = choose_time_step(scene, scheme, c, sample_interval)
    numbers = stability_numbers(scheme.smoothing_length_ratio * scene.spacing, dt, c,
                                scene.velocity_scale, scene.length_scale, scheme.viscosity,
                                math.hypot(*scene.body_force))
    if implicit_viscosity_used(scheme, dt, limits):
        del numbers["fourier"]
    return numbers


def _scene(resolution, width, body_force, viscosity, disorder, seed):
    scene = scenes.poiseuille_channel(resolution, width, body_force, viscosity)
    if disorder > 0.0:
        rng = np.random.default_rng(seed)
        r = disorder * scene.spacing * np.sqrt(rng.uniform(size=scene.n_fluid))
        a = rng.uniform(0.0, 2.0 * math.pi, scene.n_fluid)
        scene.positions[:, 0] = np.mod(scene.positions[:, 0] + r * np.cos(a), width)
        # keep particles inside the walls (a displacement cannot push one through)
        scene.positions[:, 1] = np.clip(scene.positions[:, 1] + r * np.sin(a),
                                        0.05 * scene.spacing, width - 0.05 * scene.spacing)
    return scene


# the sweeps that run to their end time: the long run is there for late growth, and the
# time-step and Mach sweeps measure the stable region, whose edge a slow growth that
# passes the steady test first would move outwards
RUN_TO_THE_END = ("long_run", "time_step_factor", "mach")


def verdict_known(average_fraction=0.0):
    """``Solver.run``'s ``until`` for a stability run: True once the run's steady test
    (the run's Control: its tolerance, window and samples in a row) holds and, with
    ``average_fraction`` > 0, the last ``average_fraction`` of the run lies after the point
    where it first held, so that the tail the error is taken from is steady flow. A run
    whose verdict is known needs no more steps: a guard stops a diverging run by itself,
    and late growth is what the long-run sweep is for. The sweeps in
    :data:`RUN_TO_THE_END` never stop early."""
    steady_at = []

    def known(history):
        steady_now = history["steady"][-1]
        if steady_now and not steady_at:
            steady_at.append(history["time"][-1])
        return steady_now and history["time"][-1] * (1.0 - average_fraction) >= steady_at[0]

    return known


def _stopped_early(result, end_time):
    """True when a run ended before ``end_time`` [s] without a guard stop: at its verdict
    (on a sample, many steps early; a full run ends within half a step of it or after)."""
    return bool(result.time < end_time - 1.5 * result.dt)


def _guarded_run(scene, scheme, control, entry, until=None):
    """Run; on a guard stop (or a refused set-up) record why in ``entry`` and return None."""
    try:
        return Solver(scene, scheme, control).run(until=until)
    except SimulationDiverged as err:
        dev = err.max_density_deviation
        entry.update(stable=False, reason=err.criterion, steps=int(err.step),
                     time=float(err.time),
                     max_density_deviation=math.nan if dev is None else float(dev),
                     message=str(err))
    except (NotSteady, ValueError) as err:
        entry.update(stable=False, reason=type(err).__name__, steps=0,
                     max_density_deviation=math.nan, message=str(err))
    return None


def apply_sweep_value(parameter, value, scheme, end_time, reynolds_force):
    """Apply one sweep value to a copy-free ``scheme`` (changed in place); return
    (body force [N/kg] or None to keep the scene's, initial disorder [dx], end time [s]).
    ``reynolds_force(value)`` is the body force of pore Reynolds number ``value``. The time
    step and Mach sweeps need the scene: :func:`scene_control` applies them."""
    body_force, disorder = None, 0.0
    if parameter == "reynolds":
        body_force = reynolds_force(value)
    elif parameter == "h_over_dx":
        scheme.smoothing_length_ratio = value
    elif parameter == "disorder":
        disorder = value
    elif parameter in SWITCHED_TERMS:
        setattr(scheme, parameter, bool(value))
        # every switched run of a scene kind shares one compiled variant (rule
        # stability_switched_jit compiles it)
        scheme.compiled_terms = "all"
    elif parameter == "long_run":
        end_time = end_time * value
    elif parameter not in ("time_step_factor", "mach"):
        raise ValueError(f"stability parameter {parameter!r} is not allowed; allowed: "
                         f"time_step_factor, mach, reynolds, h_over_dx, disorder, long_run, "
                         f"{', '.join(SWITCHED_TERMS)}")
    return body_force, disorder, end_time


def scene_control(parameter, value, scene, scheme, end_time, sample=0.01, steady=None):
    """The run's :class:`Control` and step cap (None unless the time step is swept), after
    the scene-dependent sweeps: ``mach`` sets c_s = V / value, ``time_step_factor`` a fixed
    dt = value x the automatic one (allowed beyond the stable region: the study goes there
    on purpose), run for a whole number of steps, sampled at whole steps near ``sample``.
    ``steady``: the scene's run_control (its steady_tolerance, _consecutive and _window
    are taken; the defaults where None)."""
    if parameter == "mach":
        scheme.equation_of_state_sound_speed = scene.velocity_scale / value
    settings = {k: v for k, v in (steady or {}).items() if k in STEADY_KEYS}
    control = Control(stop="time", end_time=end_time, sample_interval=sample,
                      progress_interval=1e9, **settings)
    if parameter != "time_step_factor":
        return control, None
    dt_auto, _ = choose_time_step(scene, scheme, choose_sound_speed(scene, scheme), sample)
    scheme.time_step_mode = "fixed"
    scheme.time_step_fixed = value * dt_auto
    scheme.time_step_allow_unstable = True
    control.sample_interval = scheme.time_step_fixed * max(
        1, round(sample / scheme.time_step_fixed))
    steps_cap = int(math.ceil(end_time / scheme.time_step_fixed))
    control.stop, control.steps = "steps", steps_cap
    return control, steps_cap


def run_case(parameter, value, resolution, width, fluid, sph, end_time, error_bound,
             seed=0, body_force=0.02, case="poiseuille", steady=None):
    """One stability run; returns the ``stability`` entry of SUMMARY.md (plus details);
    ``case`` names it (e.g. a second resolution as its own case). The run stops at
    ``end_time`` or once steady (:func:`verdict_known`; ``steady``: the channel's
    run_control), except in the long-run sweep."""
    nu = fluid["kinematic_viscosity"]
    scheme = Scheme.from_config(fluid, sph)
    forced, disorder, end_time = apply_sweep_value(
        parameter, value, scheme, end_time, lambda re: 8.0 * re * nu**2 / width**3)
    body_force = body_force if forced is None else forced
    scene = _scene(resolution, width, body_force, nu, disorder, seed)
    peak = analytic.poiseuille_peak(body_force, nu, width)
    control, steps_cap = scene_control(parameter, value, scene, scheme, end_time,
                                       steady=steady)
    entry = {"case": case, "parameter": parameter, "value": float(value),
             "resolution": int(resolution), "body_force": body_force,
             "numbers": scene_numbers(scene, scheme, control.sample_interval)}
    until = None if parameter in RUN_TO_THE_END else verdict_known()
    result = _guarded_run(scene, scheme, control, entry, until)
    if result is None:
        return entry
    exact = analytic.poiseuille(result.positions[:, 1], result.time, body_force, nu, width)
    error = float(np.sqrt(np.mean((result.velocities[:, 0] - exact) ** 2)) / peak)
    kinetic = float(np.mean(result.velocities**2))
    kinetic_exact = float(np.mean(exact**2))
    stable = error <= error_bound and kinetic <= 2.0 * kinetic_exact
    reason = "ok" if stable else (
        "kinetic energy growth" if kinetic > 2.0 * kinetic_exact else
        f"inaccurate (L2 error {error:.3g} > {error_bound:g})")
    entry.update(stable=bool(stable), reason=reason, steps=int(result.steps),
                 time=float(result.time), max_density_deviation=result.max_density_deviation,
                 error=error, dt=result.dt, sound_speed=result.sound_speed,
                 wall_s=result.wall_s, steps_cap=steps_cap,
                 stopped_at_verdict=_stopped_early(result, end_time))
    if parameter == "long_run":
        entry["history"] = _history(result)
        entry["mean_u_exact"] = float(analytic.poiseuille_peak(body_force, nu, width) * 2 / 3)
    return entry


def _history(result):
    """Mean u_x [m/s] against simulated time [s] of a run (the long-run figure)."""
    return {"time": [float(t) for t in result.history["time"]],
            "mean_u": [float(u) for u in result.history["mean_u"]]}


def run_cell_case(parameter, value, geometry, resolution, fluid, sph, body_force, end_time,
                  k_reference, reynolds_reference, error_bound, seed=0, average_fraction=0.4,
                  steady=None, velocity_scale=None, case=None):
    """One stability run on a porous cell (e.g. the cylinder cell); returns the
    ``stability`` entry of SUMMARY.md (case: ``case``, by default geometry.name + "_cell").

    The run goes for ``end_time`` [s], or until the steady test (``steady``: the cells'
    run_control) has held and the last ``average_fraction`` of the run is steady
    (:func:`verdict_known`; the long-run sweep always runs to its end); the permeability is
    k = nu U / b from the mean velocity averaged over the last ``average_fraction`` of it, and ``error`` = |k / k_ref - 1|
    against the converged FEM (Stokes) value. Unstable: a guard criterion fired, or the error
    exceeds ``error_bound`` ("inaccurate"). In the Reynolds sweep inertia lowers the true k
    below the Stokes value, so there the error is recorded but not used to classify.
    Parameters as in :func:`run_case`; ``reynolds`` scales the body force so that the FEM's
    pore Reynolds number (``reynolds_reference`` at ``body_force``) becomes ``value``, and
    ``transport_velocity`` = 0 switches the transport velocity off. ``velocity_scale``
    [m/s]: the scene's (sound speed, Courant limit), by default porous_cell's estimate.
    """
    nu = fluid["kinematic_viscosity"]
    scheme = Scheme.from_config(fluid, sph)
    forced, disorder, end_time = apply_sweep_value(
        parameter, value, scheme, end_time, lambda re: body_force * re / reynolds_reference)
    body_force = body_force if forced is None else forced
    scene = porous_cell(geometry, resolution, body_force, nu, scheme.smoothing_length_ratio,
                        velocity_scale=velocity_scale)
    if disorder > 0.0:
        rng = np.random.default_rng(seed)
        n = scene.n_fluid
        r = disorder * scene.spacing * np.sqrt(rng.uniform(size=n))
        a = rng.uniform(0.0, 2.0 * math.pi, n)
        moved = np.mod(scene.positions + np.column_stack([r * np.cos(a), r * np.sin(a)]),
                       [scene.lx, scene.ly])
        # a displacement may not put a particle into the solid: those stay on the lattice
        inside = np.asarray(geometry.solid_mask(moved[:, 0], moved[:, 1]), dtype=bool)
        scene.positions[~inside] = moved[~inside]
    control, steps_cap = scene_control(parameter, value, scene, scheme, end_time,
                                       steady=steady)
    entry = {"case": case or f"{geometry.name}_cell", "parameter": parameter,
             "value": float(value),
             "resolution": int(resolution), "body_force": float(body_force),
             "numbers": scene_numbers(scene, scheme, control.sample_interval)}
    until = None if parameter in RUN_TO_THE_END else verdict_known(average_fraction)
    result = _guarded_run(scene, scheme, control, entry, until)
    if result is None:
        return entry
    samples = np.asarray(result.history["mean_u"][1:])
    tail = samples[-max(1, int(round(average_fraction * samples.size))):]
    u_superficial = float(tail.mean()) * scene.n_fluid * scene.spacing**2 / (scene.lx
                                                                             * scene.ly)
    k = nu * u_superficial / body_force
    error = abs(k / k_reference - 1.0)
    stable = parameter == "reynolds" or error <= error_bound
    reason = "ok" if stable else f"inaccurate (k error {error:.3g} > {error_bound:g})"
    entry.update(stable=bool(stable), reason=reason, steps=int(result.steps),
                 time=float(result.time), max_density_deviation=result.max_density_deviation,
                 error=error, k_darcy=k, scatter=float(tail.std() / abs(tail.mean())),
                 dt=result.dt, sound_speed=result.sound_speed, wall_s=result.wall_s,
                 steps_cap=steps_cap, stopped_at_verdict=_stopped_early(result, end_time))
    if parameter == "long_run":
        entry["history"] = _history(result)
        # the FEM's intrinsic mean velocity: the steady value <u_x> of the fluid particles
        entry["mean_u_exact"] = float(k_reference * body_force / nu
                                      / (scene.n_fluid * scene.spacing**2
                                         / (scene.lx * scene.ly)))
    return entry
