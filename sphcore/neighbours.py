"""Neighbour search: a cell-linked list feeding a Verlet list with a skin.

The Verlet list of particle i holds every particle j (and every mirror image of j across a
wall) closer than the list radius ``r_list = 3h + skin``; each fluid pair is listed once, so
that the pair loops evaluate it once and update both particles (see
:func:`build_verlet_list`). Distances are recomputed each step
from the current positions with the minimum-image convention, so particles may wrap across a
periodic edge between rebuilds. The list is rebuilt once a pair's distance may have changed
by the skin since the last build (:func:`pair_distance_change_bound`): until then no pair
that was outside ``r_list`` can have come closer than 3h, and the list stays exact.

Image codes: 0 the particle itself, 1 its mirror about the wall y = 0, 2 its mirror about the
wall y = ly. Mirror images are the wall ghosts of the paper: they are never stored as
particles, their properties are taken from their source particle whenever a pair is evaluated,
so they are regenerated every step by construction.
"""

import math

import numpy as np
from numba import njit, prange

from .jitcache import compiled_only

IMAGE_REAL = 0
IMAGE_BOTTOM = 1
IMAGE_TOP = 2


@njit(cache=True, inline="always")
def min_image(d, length, periodic):
    """Shortest periodic representative of a coordinate difference d [m].

    Positions are kept inside [0, length), so |d| < length and one correction suffices; a
    comparison is cheaper than the floor of a division in the innermost loop.
    """
    if periodic:
        if d > 0.5 * length:
            d -= length
        elif d < -0.5 * length:
            d += length
    return d


@njit(cache=True, inline="always")
def image_y(y, image, ly):
    """y [m] of a particle's image: itself, mirrored about y = 0, or about y = ly."""
    if image == IMAGE_BOTTOM:
        return -y
    if image == IMAGE_TOP:
        return 2.0 * ly - y
    return y


@compiled_only()
def bin_particles(position, domain, lists):
    """Counting sort of all particles into the lists' cells_x x cells_y grid over the domain.

    Fills lists.cell_start (cells + 1) and lists.cell_particles (N) so that the particles of
    cell c are cell_particles[cell_start[c]:cell_start[c+1]]; lists.cell_of is scratch.
    """
    ncx, ncy = lists.cells_x, lists.cells_y
    cell_start, cell_particles, cell_of = lists.cell_start, lists.cell_particles, lists.cell_of
    n = position.shape[0]
    ncell = ncx * ncy
    for c in range(ncell + 1):
        cell_start[c] = 0
    for i in range(n):
        cx = min(max(int(position[i, 0] / domain.lx * ncx), 0), ncx - 1)
        cy = min(max(int(position[i, 1] / domain.ly * ncy), 0), ncy - 1)
        c = cx * ncy + cy
        cell_of[i] = c
        cell_start[c + 1] += 1
    for c in range(ncell):
        cell_start[c + 1] += cell_start[c]
    # cell_start[c] is used as a moving cursor, then restored
    for i in range(n):
        c = cell_of[i]
        cell_particles[cell_start[c]] = i
        cell_start[c] += 1
    for c in range(ncell, 0, -1):
        cell_start[c] = cell_start[c - 1]
    cell_start[0] = 0


@njit(cache=True, inline="always")
def _cell_range(c, nc, periodic):
    """Cells to visit around cell index c in one direction: (first, count)."""
    if periodic:
        if nc >= 3:
            return c - 1, 3
        return 0, nc
    return max(c - 1, 0), min(c + 1, nc - 1) - max(c - 1, 0) + 1


@njit(cache=True, inline="always")
def _visited_cells(xi, yi, domain, lists):
    """(first column, columns, first row, rows) of the cells round the point (xi, yi) [m]."""
    cx = int(math.floor(xi / (domain.lx / lists.cells_x)))
    cy = int(math.floor(yi / (domain.ly / lists.cells_y)))
    x0, nxv = _cell_range(min(max(cx, 0), lists.cells_x - 1), lists.cells_x, domain.periodic_x)
    if domain.periodic_y:
        y0, nyv = _cell_range(min(max(cy, 0), lists.cells_y - 1), lists.cells_y, True)
    else:
        # the image of i may lie outside the grid; visit the rows within one cell
        y0 = max(cy - 1, 0)
        nyv = min(cy + 1, lists.cells_y - 1) - y0 + 1
    return x0, nxv, y0, nyv


@njit(cache=True, inline="always")
def _skip_pair(image, fluid_i, fluid_j, i, j):
    """A fluid pair is listed once, with its smaller index; solid pairs are not listed."""
    if image != IMAGE_REAL:
        return False
    return (fluid_i and fluid_j and j <= i) or (not fluid_i and not fluid_j)


@compiled_only()
def _particle_lists(i, position, n_fluid, domain, lists):
    """Particle i's rows of the Verlet lists (see :func:`build_verlet_list`)."""
    nbr, side, side_image = lists.pairs, lists.side, lists.side_image
    pair_count, side_count = lists.pair_count, lists.side_count
    cell_start, cell_particles = lists.cell_start, lists.cell_particles
    max_nbr, max_side = nbr.shape[1], side.shape[1]
    r2 = lists.radius * lists.radius
    count = count_side = 0
    fluid_i = i < n_fluid
    xi = position[i, 0]
    for image in range(3):
        if image == IMAGE_BOTTOM and not (domain.wall_bottom and position[i, 1] < lists.radius):
            continue
        if image == IMAGE_TOP and not (domain.wall_top
                                       and domain.ly - position[i, 1] < lists.radius):
            continue
        # mirroring is an isometry: image j' is near i iff j is near the image of i
        yi = image_y(position[i, 1], image, domain.ly)
        x0, nxv, y0, nyv = _visited_cells(xi, yi, domain, lists)
        for a in range(nxv):
            for b in range(nyv):
                c = ((x0 + a) % lists.cells_x) * lists.cells_y + (y0 + b) % lists.cells_y
                for k in range(cell_start[c], cell_start[c + 1]):
                    j = cell_particles[k]
                    fluid_j = j < n_fluid
                    if _skip_pair(image, fluid_i, fluid_j, i, j):
                        continue
                    dx = min_image(xi - position[j, 0], domain.lx, domain.periodic_x)
                    dy = min_image(yi - position[j, 1], domain.ly, domain.periodic_y)
                    if dx * dx + dy * dy < r2:
                        if image == IMAGE_REAL and (fluid_j or not fluid_i):
                            if count < max_nbr:
                                nbr[i, count] = j
                            count += 1
                        else:
                            if count_side < max_side:
                                side[i, count_side] = j
                                side_image[i, count_side] = image
                            count_side += 1
    pair_count[i] = count
    if fluid_i:
        side_count[i] = count_side   # side lists have rows for fluid particles only


@compiled_only(parallel=True)
def build_verlet_list(position, n_fluid, domain, lists):
    """Fill the Verlet lists of all particles; return the largest count.

    Fluid particle i (i < n_fluid) gets two lists: ``pairs[i, :pair_count[i]]`` the fluid
    particles j > i (each fluid pair once, for the pair loops that update both sides), and
    ``side[i, :side_count[i]]`` with image codes ``side_image`` the neighbours whose pair
    updates i only: solid particles, and mirror images of fluid particles (i's own
    included). Solid particle w (w >= n_fluid) gets its fluid neighbours in ``pairs`` (its
    boundary values gather from them) and no side list.

    A list whose count exceeds its width keeps counting without writing, so the caller sees
    the overflow in the return value and can refuse the list.
    """
    # a loop body of one call: the parallel loop's compile grows with its body (D64); the
    # signed index gives the callee one signature
    for i in prange(position.shape[0]):
        _particle_lists(np.int64(i), position, n_fluid, domain, lists)
    largest = 0
    for i in range(position.shape[0]):
        largest = max(largest, lists.pair_count[i])
    for i in range(n_fluid):
        largest = max(largest, lists.side_count[i])
    return largest


def full_pairs(n_fluid, lists):
    """Set of (i, j, image) of every pair in the lists of :func:`build_verlet_list`, each
    fluid pair from both sides (what a search from each particle would find; tests)."""
    pairs = set()
    for i in range(lists.pair_count.shape[0]):
        for k in range(lists.pair_count[i]):
            j = int(lists.pairs[i, k])
            pairs.add((i, j, IMAGE_REAL))
            if i < n_fluid:
                pairs.add((j, i, IMAGE_REAL))
    for i in range(n_fluid):
        for k in range(lists.side_count[i]):
            pairs.add((i, int(lists.side[i, k]), int(lists.side_image[i, k])))
    return pairs


@compiled_only()
def pair_distance_change_bound(particles, n, domain, fixed_partners):
    """Bound [m] on how far any pair's distance has changed since the last list build.

    A pair's distance changes by at most |d_i - d_j|, d the displacements of the first n
    particles (min-image), a fixed solid partner's (``fixed_partners``) being zero and a
    wall image's the mirror (d_x, -d_y) of its particle's. Both 2 max |d| and the diagonal
    of the bounding box of those displacements bound |d_i - d_j|; the smaller is returned.
    Where the displacements span [0, D] (solid partners at rest, or fluid at rest beside a
    wall) the box's diagonal is about D against 2 D, so a list of skin s is rebuilt once the
    fastest particle has moved about s rather than s / 2. A common drift drops out only
    where no partner is fixed and, with walls, only along x.
    """
    pos, pos_at_build = particles.position, particles.position_at_build
    largest2 = 0.0
    x_low = y_low = math.inf
    x_high = y_high = -math.inf
    if fixed_partners:
        x_low = x_high = y_low = y_high = 0.0
    for i in range(n):
        dx = min_image(pos[i, 0] - pos_at_build[i, 0], domain.lx, domain.periodic_x)
        dy = min_image(pos[i, 1] - pos_at_build[i, 1], domain.ly, domain.periodic_y)
        largest2 = max(largest2, dx * dx + dy * dy)
        x_low, x_high = min(x_low, dx), max(x_high, dx)
        y_low, y_high = min(y_low, dy), max(y_high, dy)
    if n == 0:
        return 0.0
    if domain.wall_bottom or domain.wall_top:
        # the images' displacements (d_x, -d_y) join the box
        y_high = max(y_high, -y_low)
        y_low = -y_high
    diagonal = math.sqrt((x_high - x_low) ** 2 + (y_high - y_low) ** 2)
    return min(2.0 * math.sqrt(largest2), diagonal)


def grid_shape(lx, ly, r_list):
    """Cells per direction so that each cell is at least r_list wide."""
    return max(1, int(lx // r_list)), max(1, int(ly // r_list))


def brute_force_pairs(pos, n_targets, lx, ly, periodic_x, periodic_y, wall_bottom, wall_top,
                      radius):
    """Reference O(N^2) search: set of (i, j, image) with distance below radius (tests)."""
    pairs = set()
    n = pos.shape[0]
    for i in range(n_targets):
        for image in (IMAGE_REAL, IMAGE_BOTTOM, IMAGE_TOP):
            if image == IMAGE_BOTTOM and not wall_bottom:
                continue
            if image == IMAGE_TOP and not wall_top:
                continue
            for j in range(n):
                if image == IMAGE_REAL and i == j:
                    continue
                yj = image_y(pos[j, 1], image, ly)
                dx = pos[i, 0] - pos[j, 0]
                dy = pos[i, 1] - yj
                if periodic_x:
                    dx -= lx * np.floor(dx / lx + 0.5)
                if periodic_y:
                    dy -= ly * np.floor(dy / ly + 0.5)
                if dx * dx + dy * dy < radius * radius:
                    pairs.add((i, j, image))
    return pairs
