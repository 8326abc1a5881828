"""Initial particle layouts. A scene carries particles, domain, boundaries and forcing.

Particles start on a square lattice at ((i + 1/2) dx, (j + 1/2) dx), at rest, at the rest
density; walls lie half a spacing outside the outermost rows, where their mirror ghosts put
the no-slip condition.
"""

from dataclasses import dataclass, field

import numpy as np

from .analytic import poiseuille_peak


@dataclass
class Scene:
    """Everything the solver needs to know about a flow problem (SI units)."""

    name: str
    positions: np.ndarray          # (N, 2) [m]
    velocities: np.ndarray         # (N, 2) [m/s]
    spacing: float                 # initial particle spacing dx [m]
    lx: float                      # domain size in x [m]
    ly: float                      # domain size in y [m]
    periodic_x: bool
    periodic_y: bool
    wall_bottom: bool              # a wall at y = 0
    wall_top: bool                 # a wall at y = ly
    body_force: tuple = (0.0, 0.0)  # b [N/kg]
    u_wall_bottom: float = 0.0     # wall speeds in x [m/s]
    u_wall_top: float = 0.0
    velocity_scale: float = 0.0    # expected peak speed V [m/s] (sound speed, CFL)
    length_scale: float = 0.0      # flow length scale L [m] (sound speed)
    extra: dict = field(default_factory=dict)
    # fixed skeleton particles (porous scenes), and the in-solid guard raster: True where a
    # raster cell of side raster_spacing [m] is wholly inside a solid
    solid_positions: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    solid_raster: np.ndarray = field(default_factory=lambda: np.zeros((1, 1), dtype=bool))
    raster_spacing: float = 1.0
    # signed distance [m] to the true solid surface (negative inside), sampled at the points
    # ((i + 1/2) s, (j + 1/2) s) of spacing surface_spacing [m], rows j: what the
    # no-slip fitted to the true surface interpolates (sph.no_slip.mode = quadratic)
    surface_distance: np.ndarray = field(default_factory=lambda: np.zeros((1, 1)))
    surface_spacing: float = 1.0

    @property
    def n_fluid(self):
        return self.positions.shape[0]

    @property
    def n_solid(self):
        return self.solid_positions.shape[0]


def lattice(nx, ny, spacing, offset=0.5):
    """(nx*ny, 2) lattice positions ((i + offset) dx, (j + offset) dx) [m], x-major order;
    offset 1/2 centres the particles in the cells of a grid with its lines on the domain's
    sides, offset 0 puts them on the pixel centres of an image (``ImageCell``)."""
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    return np.column_stack([(i.ravel() + offset) * spacing, (j.ravel() + offset) * spacing])


def poiseuille_channel(resolution, width, body_force, viscosity):
    """Plates at y = 0 and y = width, periodic in x, square cell of resolution^2 particles."""
    dx = width / resolution
    pos = lattice(resolution, resolution, dx)
    return Scene(
        name="poiseuille", positions=pos, velocities=np.zeros_like(pos), spacing=dx,
        lx=width, ly=width, periodic_x=True, periodic_y=False, wall_bottom=True, wall_top=True,
        body_force=(body_force, 0.0),
        velocity_scale=poiseuille_peak(body_force, viscosity, width), length_scale=width,
    )


def couette_channel(resolution, width, wall_velocity):
    """Lower plate fixed, upper plate moving at wall_velocity [m/s] in x, periodic in x."""
    dx = width / resolution
    pos = lattice(resolution, resolution, dx)
    return Scene(
        name="couette", positions=pos, velocities=np.zeros_like(pos), spacing=dx,
        lx=width, ly=width, periodic_x=True, periodic_y=False, wall_bottom=True, wall_top=True,
        u_wall_top=wall_velocity, velocity_scale=abs(wall_velocity), length_scale=width,
    )


def periodic_box(resolution, size):
    """Fully periodic square box of fluid, no walls, no forcing (conservation tests)."""
    dx = size / resolution
    pos = lattice(resolution, resolution, dx)
    return Scene(
        name="periodic_box", positions=pos, velocities=np.zeros_like(pos), spacing=dx,
        lx=size, ly=size, periodic_x=True, periodic_y=True, wall_bottom=False, wall_top=False,
        length_scale=size,
    )
