"""Python entries for the compiled-only solver functions that unit tests call directly.

sphcore builds these functions without a Python entry (``sphcore.jitcache.compiled_only``):
the run reaches them from compiled code only, and an entry for each would be compiled in
every study. A test calls them through the functions here, which only the tests compile.
Each takes the arguments of the function of the same name and returns what it returns.
"""

from numba import njit

from sphcore import boundaries, integrator, neighbours, rates


@njit(cache=True)
def fluid_rates(particles, fluid, domain, lists, continuity, stress, xsph_eps, repulsion,
                transport_coef, mirror_walls, implicit):
    """``sphcore.rates.fluid_rates``."""
    rates.fluid_rates(particles, fluid, domain, lists, continuity, stress, xsph_eps,
                      repulsion, transport_coef, mirror_walls, implicit)


@njit(cache=True)
def sort_by_lattice_cell(particles, n, domain, spacing):
    """``sphcore.integrator.sort_by_lattice_cell``."""
    integrator.sort_by_lattice_cell(particles, n, domain, spacing)


@njit(cache=True)
def shepard_sums(particles, w, n_fluid, fluid, domain, lists, surface, inv_h, norm):
    """``sphcore.boundaries.shepard_sums``."""
    return boundaries.shepard_sums(particles, w, n_fluid, fluid, domain, lists, surface,
                                   inv_h, norm)


@njit(cache=True)
def fluid_surface_distances(position, side_count, surface):
    """``sphcore.boundaries.fluid_surface_distances``."""
    boundaries.fluid_surface_distances(position, side_count, surface)


@njit(cache=True)
def bin_particles(position, domain, lists):
    """``sphcore.neighbours.bin_particles``."""
    neighbours.bin_particles(position, domain, lists)


@njit(cache=True)
def build_verlet_list(position, n_fluid, domain, lists):
    """``sphcore.neighbours.build_verlet_list``."""
    return neighbours.build_verlet_list(position, n_fluid, domain, lists)


@njit(cache=True)
def pair_distance_change_bound(particles, n, domain, fixed_partners):
    """``sphcore.neighbours.pair_distance_change_bound``."""
    return neighbours.pair_distance_change_bound(particles, n, domain, fixed_partners)
