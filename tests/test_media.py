"""Porous media: image reading, Berea processing, percolation, throats, random discs."""

import math
from pathlib import Path

import numpy as np
import pytest

from porescale import media, pore_space
from porescale.geometry import ImageCell

ROOT = Path(__file__).resolve().parents[1]
BEREA = ROOT / ".." / "shared" / "data" / "berea" / "berea_400x400x1.vtk"


def _vtk(path, dims, values, dataset="STRUCTURED_POINTS"):
    path.write_text("# vtk DataFile Version 3.0\nx\nASCII\n"
                    f"DATASET {dataset}\nDIMENSIONS {' '.join(map(str, dims))}\n"
                    "SPACING 1 1 1\nORIGIN 0 0 0\n"
                    f"POINT_DATA {math.prod(dims)}\nSCALARS s int\nLOOKUP_TABLE default\n"
                    + "\n".join(map(str, values)) + "\n")
    return path


def test_vtk_image_reads_x_fastest(tmp_path):
    img, _ = pore_space.read_vtk_image(_vtk(tmp_path / "a.vtk", (3, 2, 1), [0, 1, 2, 3, 4, 5]))
    assert img.tolist() == [[0, 1, 2], [3, 4, 5]]


@pytest.mark.parametrize("make, message", [
    (lambda p: p / "missing.vtk", "does not exist"),
    (lambda p: _vtk(p / "t.vtk", (3, 2, 1), [0, 1, 2]), "truncated or malformed"),
    (lambda p: _vtk(p / "g.vtk", (3, 2, 1), [0] * 6, dataset="POLYDATA"),
     "STRUCTURED_POINTS"),
    (lambda p: _vtk(p / "d.vtk", (3, 2, 2), [0] * 12), "not a 2D section"),
    (lambda p: _vtk(p / "n.vtk", (2, 2, 1), ["0", "x", "1", "0"]), "non-numeric"),
])
def test_bad_image_files_are_refused_with_the_reason(tmp_path, make, message):
    with pytest.raises(media.MediumError, match=message):
        pore_space.read_vtk_image(make(tmp_path))


def test_percolation_and_throat_of_a_channel():
    solid = np.ones((20, 20), bool)
    solid[8:13, :] = False                    # a straight channel 5 pixels wide along x
    assert pore_space.percolates_x(~solid)
    assert pore_space.throat_width(~solid) == pytest.approx(5.0)
    blocked = solid.copy()
    blocked[:, 10] = True                     # a wall across it
    assert not pore_space.percolates_x(~blocked)
    with pytest.raises(media.MediumError, match="does not percolate in x"):
        media.check_medium(blocked, "blocked", 20, 3)
    with pytest.raises(media.MediumError, match="narrowest throat is 5.00 lattice spacings"):
        media.check_medium(solid, "narrow", 20, 6)
    with pytest.raises(media.MediumError, match="at least cells.sph.min_throat_spacings = 6"):
        media.check_medium(solid, "narrow", 20, 6, key="cells.sph.min_throat_spacings")
    # a pore space that only percolates in y does not count
    assert not pore_space.percolates_x(~solid.T)


def test_mean_chord_of_stripes():
    solid = np.zeros((10, 12), bool)
    solid[:, 2:5] = True                      # 3-pixel stripes along y: chords 3 in x
    assert pore_space.mean_chord(solid) == pytest.approx((10 * 3 + 3 * 10) / (10 + 3))


@pytest.mark.skipif(not BEREA.is_file(), reason="shared Berea data not present")
@pytest.mark.parametrize("resolution", [32, 64])
def test_berea_model_hits_the_porosity_and_percolates(resolution):
    cell, st = media.berea_model(BEREA, 5.345e-6, (159, 0), 1e-3, 6e-5, 0.577, resolution, 3)
    assert isinstance(cell, ImageCell) and cell.nx == resolution
    assert abs(cell.porosity - 0.577) <= 1.5 / resolution**2 + st["diagonals_closed"] / \
        resolution**2
    assert pore_space.percolates_x(~cell.solid) and st["throat_spacings"] >= 3
    assert st["section_porosity"] == pytest.approx(0.2013, abs=1e-4)
    assert st["window_pixels"] == 187


@pytest.mark.skipif(not BEREA.is_file(), reason="shared Berea data not present")
def test_berea_window_outside_the_section_is_refused():
    with pytest.raises(media.MediumError, match="do not fit"):
        media.berea_model(BEREA, 5.345e-6, (300, 0), 1e-3, 6e-5, 0.577, 64, 3)


def test_random_cylinders_respect_gap_porosity_and_seed():
    cell, info = media.random_cylinders(3.27e-4, 0.577, 1e-3, 4 * 1e-3 / 64, 0, 64, 4)
    assert cell.porosity == pytest.approx(0.577, abs=1e-12)
    assert info["narrowest_gap"] >= 4 * 1e-3 / 64 - 1e-15
    assert info["discs"] == 5 and abs(info["diameter"] / 3.27e-4 - 1) < 0.05
    again, info2 = media.random_cylinders(3.27e-4, 0.577, 1e-3, 4 * 1e-3 / 64, 0, 64, 4)
    assert np.array_equal(info["centres"], info2["centres"])
    with pytest.raises(media.MediumError, match="could not place"):
        media.random_cylinders(3.27e-4, 0.3, 1e-3, 2e-4, 0, 64, 1, max_attempts=2000)


def test_medium_round_trip(tmp_path):
    cell, _ = media.random_cylinders(3.27e-4, 0.577, 1e-3, 6e-5, 0, 64, 4)
    media.save_medium(tmp_path / "r.npz", cell)
    back = media.load_medium(tmp_path / "r.npz")
    assert back.solids == cell.solids and back.porosity == cell.porosity
    img = ImageCell(np.eye(8, dtype=bool) | np.eye(8, k=1, dtype=bool), 1e-3 / 8)
    media.save_medium(tmp_path / "i.npz", img)
    assert np.array_equal(media.load_medium(tmp_path / "i.npz").solid, img.solid)


def test_image_particles_sit_on_pixel_centres():
    from sphcore.porous import porous_cell

    solid = np.zeros((16, 16), bool)
    solid[4:8, 6:12] = True
    img = ImageCell(solid, 1e-3 / 16)
    scene = porous_cell(img, 16, 0.2, 1e-6, 1.1)
    assert scene.n_fluid == int((~solid).sum())
    assert np.allclose(np.mod(scene.positions / img.pixel_size, 1.0), 0.0)
    with pytest.raises(ValueError, match="resample the image"):
        porous_cell(img, 32, 0.2, 1e-6, 1.1)
