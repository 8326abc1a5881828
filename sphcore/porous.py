"""Porous scenes: fluid and skeleton particles on one lattice, from a shared geometry.

The geometry is any object with ``lx``, ``ly``, ``porosity``, ``name`` and a vectorised
``solid_mask(x, y)`` (``porescale.geometry.PeriodicCell`` or ``ImageCell``). Lattice points
((i + 1/2) dx, (j + 1/2) dx), or the pixel centres (i dx, j dx) of an image cell, outside
the solid are fluid; those inside are solid particles if
a fluid lattice point lies within the kernel support (3h), deeper ones are dropped. The depth
is measured by a periodic Euclidean distance transform on the lattice, so shapes and images
are treated alike. A fully periodic cell has no wall ghosts.
"""

import math

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from .kernel import SUPPORT, w_quintic
from .scenes import Scene, lattice


def _solid_lattice(geometry, resolution):
    dx = geometry.lx / resolution
    ny = int(round(geometry.ly / dx))
    if abs(ny * dx - geometry.ly) > 1e-9 * geometry.ly:
        raise ValueError(f"{geometry.name}: cell {geometry.lx} x {geometry.ly} m is not a whole "
                         f"number of spacings dx = {dx} m at resolution {resolution}")
    offset = 0.5
    pixel = getattr(geometry, "pixel_size", None)
    if pixel is not None:
        # an image is its pixels: the particles sit on the pixel centres, one per pixel
        if abs(pixel - dx) > 1e-9 * dx:
            raise ValueError(f"{geometry.name}: image pixel size {pixel:g} m differs from the "
                             f"SPH spacing {dx:g} m at resolution {resolution}; allowed: "
                             f"resolution = {geometry.nx} (resample the image to the lattice)")
        offset = 0.0
    pos = lattice(resolution, ny, dx, offset)
    solid = np.asarray(geometry.solid_mask(pos[:, 0], pos[:, 1]), dtype=bool)
    return pos, solid.reshape(resolution, ny), dx, ny


def skeleton_depth(solid):
    """Distance [lattice spacings] from each solid lattice point to the nearest fluid one,
    periodic (the lattice is tiled 3 x 3 before the transform)."""
    nx, ny = solid.shape
    tiled = np.tile(solid, (3, 3))
    depth = ndimage.distance_transform_edt(tiled)
    return depth[nx:2 * nx, ny:2 * ny]


def guard_raster(geometry, spacing, depth):
    """True where a raster cell of side `spacing` [m] lies deeper than `depth` [m] inside the
    solid: its centre, corners and edge midpoints, each shifted by `depth` in eight
    directions, are all solid. The divergence guard's in-solid test: a fluid particle in such
    a cell has crossed the surface by more than `depth` (fluid particles passing within a
    fraction of a spacing of a curved lattice surface are normal, so `depth` is dx / 2, the
    depth of the first solid layer under a flat wall)."""
    nx = int(math.ceil(geometry.lx / spacing))
    ny = int(math.ceil(geometry.ly / spacing))
    inside = np.ones((ny, nx), dtype=bool)
    shifts = [(0.0, 0.0)] + [(depth * math.cos(a), depth * math.sin(a))
                             for a in np.arange(8) * math.pi / 4]
    for fx in (0.0, 0.5, 1.0):
        for fy in (0.0, 0.5, 1.0):
            X, Y = np.meshgrid((np.arange(nx) + fx) * spacing, (np.arange(ny) + fy) * spacing)
            for sx, sy in shifts:
                inside &= np.asarray(geometry.solid_mask((X + sx) % geometry.lx,
                                                         (Y + sy) % geometry.ly))
    return inside


def surface_distance(geometry, spacing, refine=8, reach=None):
    """Signed distance [m] to the solid surface, negative inside, at the points
    ((i + 1/2) spacing, (j + 1/2) spacing), as an array [j, i]; with ``reach`` [m] clipped
    to [-reach, reach] (the no-slip reads it within a few h of the surface only).

    Exact where the geometry has a signed distance (``distance_to_solid`` of a
    ``PeriodicCell``: circles, rectangles); otherwise (an image) from periodic Euclidean
    distance transforms of the solid mask sampled `refine` times finer, accurate to about
    spacing / refine. The transforms run on the mask wrapped round by ``reach`` (exact
    within it: the nearest sample of the other phase is no farther), or, without a reach, on
    3 x 3 tiles of it: 6x fewer samples at 64 across and 7x at 128, where the tiles took
    81.5 s to transform for the Berea scene.
    """
    nx = int(round(geometry.lx / spacing))
    ny = int(round(geometry.ly / spacing))
    limit = np.inf if reach is None else reach
    if hasattr(geometry, "distance_to_solid"):
        X, Y = np.meshgrid((np.arange(nx) + 0.5) * spacing, (np.arange(ny) + 0.5) * spacing)
        return np.clip(np.asarray(geometry.distance_to_solid(X, Y), dtype=float),
                       -limit, limit)
    fine = spacing / refine
    fx, fy = nx * refine, ny * refine
    X, Y = np.meshgrid((np.arange(fx) + 0.5) * fine, (np.arange(fy) + 0.5) * fine)
    solid = np.asarray(geometry.solid_mask(X, Y), dtype=bool)
    if reach is None:
        py, px = fy, fx
        padded = np.tile(solid, (3, 3))
    else:
        py = px = int(math.ceil(reach / fine)) + 2
        padded = np.pad(solid, ((py, py), (px, px)), mode="wrap")
    # distance from each sample to the nearest sample of the other phase, minus half a
    # sample: the surface lies between the two
    inside = ndimage.distance_transform_edt(padded)[py:py + fy, px:px + fx]
    outside = ndimage.distance_transform_edt(~padded)[py:py + fy, px:px + fx]
    signed = np.clip(np.where(solid, -(inside - 0.5), outside - 0.5) * fine, -limit, limit)
    # the sample of the fine raster nearest each coarse point
    return signed[refine // 2::refine, refine // 2::refine][:ny, :nx].copy()


def porous_cell(geometry, resolution, body_force, viscosity, smoothing_length_ratio,
                velocity_scale=None):
    """Scene of a doubly periodic porous cell at `resolution` particles across x.

    velocity_scale [m/s] sets the sound speed and CFL step; by default b (L/2)^2 / (8 nu),
    the peak of Poiseuille flow in a channel half the cell wide (the measured peak in the
    paper's 0.75-porosity cells is ~1.4 times that, still far below the sound speed).
    """
    pos, solid, dx, ny = _solid_lattice(geometry, resolution)
    h = smoothing_length_ratio * dx
    depth = skeleton_depth(solid) * dx
    keep = solid & (depth <= SUPPORT * h + 1e-12 * dx)
    fluid_pos = pos[~solid.ravel()]
    if fluid_pos.shape[0] == 0:
        raise ValueError(f"{geometry.name}: no fluid particle at resolution {resolution}")
    v = velocity_scale if velocity_scale else body_force * (0.5 * geometry.lx) ** 2 / (
        8.0 * viscosity)
    scene = Scene(
        name=geometry.name, positions=fluid_pos, velocities=np.zeros_like(fluid_pos),
        spacing=dx, lx=geometry.lx, ly=geometry.ly, periodic_x=True, periodic_y=True,
        wall_bottom=False, wall_top=False, body_force=(body_force, 0.0),
        velocity_scale=v, length_scale=geometry.lx,
    )
    scene.solid_positions = pos[keep.ravel()]
    scene.solid_raster = guard_raster(geometry, 0.5 * dx, 0.5 * dx)
    scene.raster_spacing = 0.5 * dx
    scene.surface_spacing = 0.25 * dx
    # read at solid particles (at most SUPPORT h deep) and at their fluid neighbours (within
    # SUPPORT h of them, so at most as far from the surface)
    scene.surface_distance = surface_distance(geometry, scene.surface_spacing,
                                              reach=2.0 * SUPPORT * h)
    scene.extra.update(lattice_porosity=float(1.0 - solid.mean()),
                       geometry_porosity=float(geometry.porosity),
                       solid_particles_dropped=int(solid.sum() - keep.sum()))
    return scene


def warm_start(scene, positions, velocities, velocity_factor):
    """Start ``scene`` from an earlier state of the same cell and resolution: particle
    positions [m] as they were, velocities [m/s] times ``velocity_factor``.

    For a Darcy sweep the factor is the ratio of the body forces: creeping flow is linear in
    the force, so the scaled steady state of one force is close to the steady state of the
    next, and only the small inertial and compressibility differences remain to relax.
    """
    positions = np.asarray(positions, dtype=float)
    if positions.shape != scene.positions.shape:
        raise ValueError(
            f"{scene.name}: warm start from {positions.shape[0]} particles, but this scene "
            f"has {scene.n_fluid}; a warm start needs the same medium and resolution")
    if not (np.isfinite(velocity_factor) and velocity_factor > 0.0):
        raise ValueError(f"{scene.name}: warm-start velocity factor {velocity_factor} is not "
                         f"allowed; allowed: a positive finite ratio of body forces")
    scene.positions = positions.copy()
    scene.velocities = np.asarray(velocities, dtype=float) * velocity_factor
    scene.extra["warm_start_factor"] = float(velocity_factor)
    return scene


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
    from .simulation import Control, Solver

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
