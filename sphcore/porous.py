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

from .kernel import SUPPORT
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
    # a row and a column of sample coordinates, broadcast by solid_mask: an image's mask
    # is then an indexing of its pixels, not a pixel lookup per sample
    x = ((np.arange(fx) + 0.5) * fine)[np.newaxis, :]
    y = ((np.arange(fy) + 0.5) * fine)[:, np.newaxis]
    solid = np.ascontiguousarray(np.broadcast_to(geometry.solid_mask(x, y), (fy, fx)),
                                 dtype=bool)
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
