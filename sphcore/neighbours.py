"""Neighbour search: a cell-linked list feeding a Verlet list with a skin.

The Verlet list of particle i holds every particle j (and every mirror image of j across a
wall) closer than the list radius ``r_list = 3h + skin``. Distances are recomputed each step
from the current positions with the minimum-image convention, so particles may wrap across a
periodic edge between rebuilds. The list is rebuilt when the largest displacement since the
last build exceeds skin / 2: then no pair that was outside ``r_list`` can have come closer
than 3h, and the list stays exact.

Image codes: 0 the particle itself, 1 its mirror about the wall y = 0, 2 its mirror about the
wall y = ly. Mirror images are the wall ghosts of the paper: they are never stored as
particles, their properties are taken from their source particle whenever a pair is evaluated,
so they are regenerated every step by construction.
"""

import math

import numpy as np
from numba import njit, prange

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


@njit(cache=True)
def bin_particles(pos, lx, ly, ncx, ncy, cell_start, cell_particles, cell_of):
    """Counting sort of particles into an ncx x ncy grid over [0, lx) x [0, ly).

    Fills cell_start (ncx*ncy + 1) and cell_particles (N) so that the particles of cell c are
    cell_particles[cell_start[c]:cell_start[c+1]]; cell_of is scratch of length N.
    """
    n = pos.shape[0]
    ncell = ncx * ncy
    for c in range(ncell + 1):
        cell_start[c] = 0
    for i in range(n):
        cx = int(pos[i, 0] / lx * ncx)
        cy = int(pos[i, 1] / ly * ncy)
        cx = min(max(cx, 0), ncx - 1)
        cy = min(max(cy, 0), ncy - 1)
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
    """Cells to visit around cell index c in one direction: (first, count, wrap)."""
    if periodic:
        if nc >= 3:
            return c - 1, 3
        return 0, nc
    return max(c - 1, 0), min(c + 1, nc - 1) - max(c - 1, 0) + 1


@njit(cache=True, parallel=True)
def build_verlet_list(
    pos, n_targets, lx, ly, periodic_x, periodic_y, wall_bottom, wall_top,
    r_list, ncx, ncy, cell_start, cell_particles, nbr, nbr_image, nbr_count,
):
    """Fill the Verlet list of the first n_targets particles; return the largest count.

    A particle whose count exceeds nbr.shape[1] keeps counting without writing, so the caller
    sees the overflow in the return value and can refuse the list.
    """
    max_nbr = nbr.shape[1]
    r2 = r_list * r_list
    csx = lx / ncx
    csy = ly / ncy
    for i in prange(n_targets):
        count = 0
        xi = pos[i, 0]
        for image in range(3):
            if image == IMAGE_BOTTOM and not (wall_bottom and pos[i, 1] < r_list):
                continue
            if image == IMAGE_TOP and not (wall_top and ly - pos[i, 1] < r_list):
                continue
            # mirroring is an isometry: image j' is near i iff j is near the image of i
            yi = image_y(pos[i, 1], image, ly)
            cx = int(math.floor(xi / csx))
            cy = int(math.floor(yi / csy))
            x0, nxv = _cell_range(min(max(cx, 0), ncx - 1), ncx, periodic_x)
            if periodic_y:
                y0, nyv = _cell_range(min(max(cy, 0), ncy - 1), ncy, True)
            else:
                # the image of i may lie outside the grid; visit the rows within one cell
                y0 = max(cy - 1, 0)
                nyv = min(cy + 1, ncy - 1) - y0 + 1
            for a in range(nxv):
                gx = (x0 + a) % ncx
                for b in range(nyv):
                    gy = (y0 + b) % ncy
                    c = gx * ncy + gy
                    for k in range(cell_start[c], cell_start[c + 1]):
                        j = cell_particles[k]
                        if image == IMAGE_REAL and j == i:
                            continue
                        dx = min_image(xi - pos[j, 0], lx, periodic_x)
                        dy = min_image(yi - pos[j, 1], ly, periodic_y)
                        if dx * dx + dy * dy < r2:
                            if count < max_nbr:
                                nbr[i, count] = j
                                nbr_image[i, count] = image
                            count += 1
        nbr_count[i] = count
    largest = 0
    for i in range(n_targets):
        largest = max(largest, nbr_count[i])
    return largest


@njit(cache=True)
def max_displacement(pos, pos_at_build, n, lx, ly, periodic_x, periodic_y):
    """Largest displacement [m] of the first n particles since the last list build."""
    largest2 = 0.0
    for i in range(n):
        dx = min_image(pos[i, 0] - pos_at_build[i, 0], lx, periodic_x)
        dy = min_image(pos[i, 1] - pos_at_build[i, 1], ly, periodic_y)
        largest2 = max(largest2, dx * dx + dy * dy)
    return math.sqrt(largest2)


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
                yj = pos[j, 1] if image == 0 else (-pos[j, 1] if image == 1 else 2 * ly - pos[j, 1])
                dx = pos[i, 0] - pos[j, 0]
                dy = pos[i, 1] - yj
                if periodic_x:
                    dx -= lx * np.floor(dx / lx + 0.5)
                if periodic_y:
                    dy -= ly * np.floor(dy / ly + 0.5)
                if dx * dx + dy * dy < radius * radius:
                    pairs.add((i, j, image))
    return pairs
