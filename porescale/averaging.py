"""Time averaging of porous-cell runs: the permeability of a periodic cell from its mean
velocity, with the standard error of a correlated series, and velocity profiles."""

import math

import numpy as np
from scipy.spatial import cKDTree

from sphcore.kernel import SUPPORT, w_quintic
from sphcore.porous import porous_cell
from sphcore.simulation import Control, Scheme, Solver, jit_warmup


def interpolate_velocity(positions, velocities, points, geometry, h, lx, ly):
    """Shepard kernel interpolation of u_x [m/s] from fluid particles onto points (n, 2) [m];
    points inside the solid get 0 (the no-slip value), points with no fluid within 3h get 0."""
    tree = cKDTree(np.mod(positions, [lx, ly]), boxsize=[lx, ly])
    pts = np.mod(points, [lx, ly])
    out = np.zeros(len(points))
    solid = np.asarray(geometry.solid_mask(points[:, 0], points[:, 1]), dtype=bool)
    for k, neighbours in enumerate(tree.query_ball_point(pts, SUPPORT * h)):
        if solid[k] or not neighbours:
            continue
        d = pts[k] - np.mod(positions[neighbours], [lx, ly])
        d -= np.array([lx, ly]) * np.round(d / [lx, ly])
        w = np.array([w_quintic(r, h) for r in np.hypot(d[:, 0], d[:, 1])])
        if w.sum() > 0:
            out[k] = float(w @ velocities[neighbours, 0] / w.sum())
    return out


def mean_standard_error(samples):
    """Standard error of the mean of a correlated series (same units as the samples).

    The samples are interval averages of a stationary but correlated signal (particle
    rearrangement). Their lag-1 autocorrelation rho is taken as that of an AR(1) process,
    which has n (1 - rho) / (1 + rho) effectively independent samples; a slow drift shows as
    rho -> 1 and so as a large error. The sample rho of a short series is biased low by
    about (1 + 4 rho) / n (Marriott and Pope 1954), which is added back: on synthetic AR(1)
    series with rho = 0.5 the median estimate is then 0.82 / 0.92 / 0.97 of the true error
    at n = 10 / 20 / 40 (0.66 / 0.79 / 0.89 without). Fewer than three samples: inf.
    """
    x = np.asarray(samples, dtype=float)
    n = x.size
    if n < 3:
        return math.inf
    d = x - x.mean()
    ss = float(d @ d)
    if ss == 0.0:
        return 0.0
    rho = float(d[:-1] @ d[1:]) / ss
    rho = min(max(rho + (1.0 + 4.0 * rho) / n, 0.0), 0.99)
    n_effective = n * (1.0 - rho) / (1.0 + rho)
    return math.sqrt(ss / (n - 1) / n_effective)


def porous_flow(scene, geometry, scheme, control, average_time, profile_points,
                profile_snapshots=5, log=None, average_tolerance=0.0, min_average_time=None):
    """Run a porous scene to steady state, then average for at most ``average_time`` [s].

    With ``average_tolerance`` > 0 the averaging stops once it has lasted
    ``min_average_time`` [s] and the standard error of the mean velocity
    (:func:`mean_standard_error`) is at most that fraction of it: a fine lattice, whose mean
    velocity hardly scatters, is not averaged as long as a coarse one. With 0 it always
    lasts ``average_time``.

    Returns (record, profiles, final RunResult, history of the mean u_x [m/s] over both
    phases). The record holds SI numbers; the profiles are u_x(y) [m/s] on x = L/2 ("mid") and
    x = 0 = L ("outlet"), each Shepard-interpolated from fields taken ``profile_snapshots``
    times over the shortest averaging time (``min_average_time`` if the tolerance is set,
    else ``average_time``) and at the same interval after it, and averaged. Mean velocities
    are time averages of the per-sample particle means over the averaging time:
      u_intrinsic   = <u_x> over the fluid particles (pore average),
      u_superficial = u_intrinsic * (fluid particles * dx^2) / cell area (Darcy velocity),
      k_darcy       = nu * u_superficial / |b|.
    ``scatter`` is the standard deviation of the samples over that time relative to their
    mean: the particle rearrangement noise that bounds how well k is known;
    ``standard_error`` the relative standard error of their mean.
    """
    if not average_tolerance >= 0.0:
        raise ValueError(f"average_tolerance = {average_tolerance} is not allowed; allowed: "
                         f">= 0 (0: average for average_time)")
    if min_average_time is None or average_tolerance == 0.0:
        min_average_time = average_time
    if not 0.0 < min_average_time <= average_time:
        raise ValueError(f"min_average_time = {min_average_time} s is not allowed; allowed: "
                         f"0 < min_average_time <= average_time = {average_time} s")
    solver = Solver(scene, scheme, control)
    settle = solver.run()
    interval = control.sample_interval
    n_samples = max(1, int(round(average_time / interval)))
    n_min = max(1, int(round(min_average_time / interval)))
    every = max(1, n_min // profile_snapshots)
    count = n_samples // every if average_tolerance > 0.0 else min(profile_snapshots, n_samples)
    times = [(k + 1) * every * interval for k in range(count)]

    def known_well_enough(history):
        samples = history["mean_u"][1:]
        if len(samples) < n_min:
            return False
        mean = abs(float(np.mean(samples)))
        return mean > 0.0 and mean_standard_error(samples) <= average_tolerance * mean

    solver.control = Control(stop="time", end_time=n_samples * interval,
                             sample_interval=interval, output_times=tuple(times),
                             progress_interval=control.progress_interval)
    average = solver.run(until=known_well_enough if average_tolerance > 0.0 else None)
    samples = np.asarray(average.history["mean_u"][1:])
    u_intrinsic = float(samples.mean())
    lattice_fluid_fraction = scene.n_fluid * scene.spacing**2 / (scene.lx * scene.ly)
    u_superficial = u_intrinsic * lattice_fluid_fraction
    body_force = math.hypot(*scene.body_force)
    h = scheme.smoothing_length_ratio * scene.spacing
    y = np.linspace(0.0, geometry.ly, profile_points)
    profiles = {}
    for name, x in (("mid", 0.5 * geometry.lx), ("outlet", 0.0)):
        pts = np.column_stack([np.full_like(y, x), y])
        profiles[name] = np.mean([interpolate_velocity(snap["positions"], snap["velocities"],
                                                       pts, geometry, h, scene.lx, scene.ly)
                                  for snap in average.snapshots.values()], axis=0)
    record = {
        "resolution": int(round(scene.lx / scene.spacing)),
        "particles": int(scene.n_fluid), "solid_particles": int(scene.n_solid),
        "u_intrinsic": u_intrinsic, "u_superficial": u_superficial,
        "k_darcy": scheme.viscosity * u_superficial / body_force,
        "scatter": float(samples.std() / abs(u_intrinsic)) if u_intrinsic else math.nan,
        "standard_error": float(mean_standard_error(samples) / abs(u_intrinsic))
        if u_intrinsic else math.nan,
        "lattice_porosity": float(lattice_fluid_fraction),
        "steps": int(settle.steps + average.steps), "dt": float(settle.dt),
        "implicit_viscosity": bool(settle.implicit_viscosity),
        "steady_time": float(settle.steady_time), "average_time": float(average.time),
        "steady_remaining": float(settle.steady_remaining),
        "sound_speed": float(settle.sound_speed),
        "max_speed": float(np.hypot(*average.velocities.T).max()),
        "max_density_deviation": float(max(settle.max_density_deviation,
                                           average.max_density_deviation)),
        "wall_s": float(settle.wall_s + average.wall_s),
        "particle_steps_per_s": float(scene.n_fluid * (settle.steps + average.steps)
                                      / (settle.wall_s + average.wall_s)),
    }
    if log:
        log.info("%s at %d: steady at %.3f s, averaged %.3f s: u_intrinsic %.6g m/s, "
                 "k = %.6g m^2 (scatter %.2g, standard error %.2g, %d profile fields)",
                 scene.name, record["resolution"], record["steady_time"],
                 record["average_time"], u_intrinsic, record["k_darcy"], record["scatter"],
                 record["standard_error"], len(average.snapshots))
    history = {"time": settle.history["time"]
               + [settle.time + t for t in average.history["time"][1:]],
               "mean_u": settle.history["mean_u"] + average.history["mean_u"][1:]}
    return record, {"y": y, **profiles}, average, history


def run_cell(cell, resolution, fluid, sph, body_force, run_control, averaging, profile_points,
             profile_snapshots, log, velocity_scale=None):
    """SPH on one periodic cell at ``resolution`` particles across, to steady state and
    averaged (:func:`porescale.averaging.porous_flow`); ``velocity_scale`` [m/s] sets the
    sound speed and the CFL step (default: the cell's geometric estimate, see
    :func:`sphcore.porous.porous_cell`). Returns (record, profiles, final state, history,
    scene, JIT seconds)."""
    scheme = Scheme.from_config(fluid, sph)
    compile_s = jit_warmup(scheme, scenes=("cell",))
    log.info("JIT compile / cache load: %.2f s", compile_s)
    scene = porous_cell(cell, resolution, body_force, scheme.viscosity,
                        scheme.smoothing_length_ratio, velocity_scale=velocity_scale)
    log.info("%s: %d fluid + %d solid particles (%d deep solid dropped), lattice porosity %.5f "
             "(geometry %.5f), velocity scale %.4g m/s", cell.name, scene.n_fluid,
             scene.n_solid, scene.extra["solid_particles_dropped"],
             scene.extra["lattice_porosity"], cell.porosity, scene.velocity_scale)
    record, profiles, final, history = porous_flow(
        scene, cell, scheme, Control.from_config(run_control), profile_points=profile_points,
        profile_snapshots=profile_snapshots, log=log, **averaging)
    record.update(cell=cell.name, porosity=cell.porosity, body_force=body_force,
                  smoothing_length_ratio=scheme.smoothing_length_ratio, compile_s=compile_s)
    return record, profiles, final, history, scene, compile_s
