import numpy as np
import pytest

import compiled_entries as entries
from sphcore import neighbours as nb
from sphcore.state import Domain, allocate_lists


def _lists(pos, n_fluid, domain, radius):
    """Verlet lists of all particles in ``pos`` (the first n_fluid fluid), rows of 200."""
    ncx, ncy = nb.grid_shape(domain.lx, domain.ly, radius)
    lists = allocate_lists(radius, ncx, ncy, n_fluid, pos.shape[0], 200)
    entries.bin_particles(pos, domain, lists)
    largest = entries.build_verlet_list(pos, n_fluid, domain, lists)
    assert largest <= 200
    return lists


def _verlet_pairs(pos, lx, ly, px, py, wb, wt, radius):
    n = pos.shape[0]
    lists = _lists(pos, n, Domain(lx, ly, px, py, wb, wt), radius)
    nbr, cnt, img, side_cnt = lists.pairs, lists.pair_count, lists.side_image, lists.side_count
    # each fluid pair once, from its smaller index; the side lists hold images only here
    assert all(nbr[i, k] > i for i in range(n) for k in range(cnt[i]))
    assert all(img[i, k] != nb.IMAGE_REAL for i in range(n) for k in range(side_cnt[i]))
    pairs = nb.full_pairs(n, lists)
    assert len(pairs) == 2 * cnt.sum() + side_cnt.sum(), "a pair was listed twice"
    return pairs


@pytest.mark.parametrize("px,py,wb,wt", [(True, True, False, False), (True, False, True, True),
                                         (False, False, True, False)])
def test_verlet_list_equals_brute_force(px, py, wb, wt):
    rng = np.random.default_rng(1)
    lx, ly = 1.0, 0.8
    pos = rng.uniform([0, 0], [lx, ly], size=(300, 2))
    # put particles right at the edges so that pairs across periodic edges and walls exist
    pos[:10, 0] = rng.uniform(0, 0.01, 10)
    pos[10:20, 0] = lx - rng.uniform(0, 0.01, 10)
    pos[20:30, 1] = rng.uniform(0, 0.01, 10)
    radius = 0.13
    got = _verlet_pairs(pos, lx, ly, px, py, wb, wt, radius)
    want = nb.brute_force_pairs(pos, len(pos), lx, ly, px, py, wb, wt, radius)
    assert got == want
    if px:
        assert any(abs(pos[i, 0] - pos[j, 0]) > 0.5 for i, j, m in got if m == 0)
    if wb:
        assert any(m == nb.IMAGE_BOTTOM for _, _, m in got)


def test_small_periodic_grid_has_no_duplicate_pairs():
    # fewer than three cells per direction: the cell loop must not visit a cell twice
    rng = np.random.default_rng(2)
    pos = rng.uniform(0, 1.0, size=(80, 2))
    got = _verlet_pairs(pos, 1.0, 1.0, True, True, False, False, 0.45)
    assert got == nb.brute_force_pairs(pos, 80, 1.0, 1.0, True, True, False, False, 0.45)


def test_verlet_lists_with_solid_particles():
    # fluid-solid pairs go to the fluid particle's side list (they update it only), a solid
    # particle lists its fluid neighbours, and solid-solid pairs are not listed
    rng = np.random.default_rng(3)
    n, n_fluid, radius = 300, 200, 0.13
    pos = rng.uniform(0, 1.0, size=(n, 2))
    lists = _lists(pos, n_fluid, Domain(1.0, 1.0, True, True, False, False), radius)
    nbr, cnt, side, side_cnt = lists.pairs, lists.pair_count, lists.side, lists.side_count
    assert all(side[i, k] >= n_fluid for i in range(n_fluid) for k in range(side_cnt[i]))
    assert all(nbr[w, k] < n_fluid for w in range(n_fluid, n) for k in range(cnt[w]))
    want = {(i, j, m) for i, j, m in nb.brute_force_pairs(pos, n, 1.0, 1.0, True, True, False,
                                                           False, radius)
            if i < n_fluid or j < n_fluid}
    assert nb.full_pairs(n_fluid, lists) == want


def test_min_image_and_mirror():
    assert nb.min_image(0.9, 1.0, True) == pytest.approx(-0.1)
    assert nb.min_image(-0.9, 1.0, True) == pytest.approx(0.1)
    assert nb.min_image(0.9, 1.0, False) == 0.9
    assert nb.image_y(0.1, nb.IMAGE_BOTTOM, 1.0) == -0.1
    assert nb.image_y(0.9, nb.IMAGE_TOP, 1.0) == pytest.approx(1.1)
    assert nb.image_y(0.3, nb.IMAGE_REAL, 1.0) == 0.3


def _moved(displacements, fixed=False, walls=False):
    from collections import namedtuple

    n = displacements.shape[0]
    # half the particles just below the periodic edge x = 1, so that a displacement
    # along +x wraps them round to x near 0 (the bound reads min-image displacements)
    at_build = np.full((n, 2), 0.5)
    at_build[::2, 0] = 1.0 - 1e-3
    # the two fields of sphcore.state.Particles the bound reads
    moved = namedtuple("Moved", "position position_at_build")
    particles = moved(np.mod(at_build + displacements, 1.0), at_build)
    domain = Domain(1.0, 1.0, True, not walls, walls, walls)
    return entries.pair_distance_change_bound(particles, n, domain, fixed)


def test_a_common_drift_does_not_count_towards_a_list_rebuild():
    drift = np.tile([3e-3, 1e-3], (50, 1))
    assert _moved(drift) == pytest.approx(0.0, abs=1e-15)
    # a fixed solid partner sees the whole drift, once: |d - 0|, not 2 |d|
    assert _moved(drift, fixed=True) == pytest.approx(np.hypot(3e-3, 1e-3))
    # a wall image moves by (d_x, -d_y): its distance to its particle changes by 2 d_y
    assert _moved(drift, walls=True) == pytest.approx(2e-3)


def test_the_bound_covers_every_pair_with_solid_partners_and_wall_images():
    rng = np.random.default_rng(4)
    for walls, fixed in ((False, False), (True, False), (False, True)):
        for spread in ((1e-3, 1e-3), (4e-3, 2e-4)):
            d = rng.normal([2e-3, 0.0], spread, size=(40, 2))
            partners = [d]
            if walls:
                partners.append(d * [1.0, -1.0])
            if fixed:
                partners.append(np.zeros((1, 2)))
            others = np.vstack(partners)
            largest = np.linalg.norm(d[:, None, :] - others[None, :, :], axis=2).max()
            bound = _moved(d, fixed, walls)
            assert largest <= bound * (1 + 1e-12)
            # never above the old criterion's bound, twice the largest displacement
            assert bound <= 2.0 * np.linalg.norm(d, axis=1).max() * (1 + 1e-12)
