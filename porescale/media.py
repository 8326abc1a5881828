"""Porous media for both solvers: the Berea model from micro-CT sections and a random
cylinder medium, each ending as a binary ``ImageCell`` on the SPH lattice.

Berea (paper section 3.2, figures 4 and 5). The shared data are segmented micro-CT sections
at ~20% porosity, which do not percolate in 2D. The paper binarised a low-resolution NMR
image instead; we emulate that imaging step explicitly:
  1. read a section (legacy VTK STRUCTURED_POINTS, 1 = grain, 0 = pore),
  2. cut a square window (origin and size in pixels of the section),
  3. smooth the grain indicator with a periodic Gaussian of standard deviation
     ``smoothing_sigma`` [m] (the imaging blur; the window is treated as periodic so the
     blurred field wraps like the flow cell does),
  4. resample the smoothed field (bilinear, periodic) onto the pixel centres of the target
     lattice, ``resolution`` pixels across the cell of side ``cell_size`` [m],
  5. threshold it at the level that gives the target porosity (a quantile, so the porosity
     is exact to one pixel),
  6. check that the pore space percolates in x and that its narrowest throat spans enough
     lattice spacings.
The cell is then ``cell_size`` wide regardless of the voxel size: a window of
cell_size / voxel_size pixels is what step 2 cuts.

Random medium (figure 6): equal circular grains, periodic, non-overlapping, placed by random
sequential addition with a fixed seed, each at least ``min_gap`` [m] from the others, so no
throat is narrower than that. The target diameter is derived from the Berea model: 4/pi
times its mean solid chord length (the mean chord of a disc of diameter d is pi d / 4), so
the grains are "of the same scale"; the disc count that best fits the porosity sets the
exact diameter (``random_cylinders``).
(Percolation and throats: porescale.pore_space.)
"""

import math
import numpy as np

from .geometry import Circle, ImageCell, PeriodicCell, narrowest_gap
from .pore_space import MediumError, mean_chord, percolates_x, throat_width


def check_medium(solid, name, resolution, min_throat_spacings,
                 key="media.min_throat_spacings"):
    """Raise MediumError if the pore space does not percolate in x or its narrowest throat
    is below ``min_throat_spacings`` lattice spacings; return the throat width [pixels]."""
    pore = ~solid
    if not percolates_x(pore):
        raise MediumError(f"{name}: the pore space does not percolate in x at resolution "
                          f"{resolution} (porosity {pore.mean():.4f}); no steady flow "
                          f"exists. Choose another window, more smoothing, or a higher "
                          f"porosity")
    throat = throat_width(pore)
    if throat < min_throat_spacings:
        raise MediumError(f"{name}: the narrowest throat is {throat:.2f} lattice spacings at "
                          f"resolution {resolution}; allowed: at least "
                          f"{key} = {min_throat_spacings}. Raise the "
                          f"resolution, or widen the throats (media.berea.smoothing_sigma, "
                          f"media.random.min_gap_spacings, another seed or window)")
    return throat


def berea_entry(image, voxel_size, window_origin, cell_size, smoothing_sigma, porosity,
                name="berea", defaults=None):
    """The Berea model as a sample entry (porescale.samples): the cell-size window of the
    section's grain label (1; pores 0), taken as periodic, smoothed, and thresholded at the
    target porosity on each lattice."""
    n_window = int(round(cell_size / voxel_size))
    entry = dict(defaults or {})
    entry.update(name=name, image=str(image), format="vtk", pixel_size=voxel_size,
                 window={"origin": [int(v) for v in window_origin], "size": [n_window] * 2},
                 labels={"solid": 1, "pore": 0}, porosity=porosity,
                 smoothing_sigma=smoothing_sigma, periodicity="wrap", flow_direction="x",
                 edge_mismatch_limit=math.inf, solid="bright", config_key="media.berea")
    return entry


def berea_model(image, voxel_size, window_origin, cell_size, smoothing_sigma, porosity,
                resolution, min_throat_spacings, name="berea"):
    """The Berea model cell and its intermediate images: :func:`berea_entry` made into a
    cell by the sample pipeline (porescale.samples, steps 1-7).

    image: path of the section; voxel_size [m]; window_origin (column, row) [pixels];
    cell_size [m]; smoothing_sigma [m]; porosity target; resolution: pixels (= SPH
    particles) across the cell. Returns (ImageCell, stages dict of arrays and numbers).
    """
    from .samples import SampleError, image_raster, prepare_image

    entry = berea_entry(image, voxel_size, window_origin, cell_size, smoothing_sigma,
                        porosity, name)
    try:
        smooth, pixel, level, record = prepare_image(entry, root=".")
    except SampleError as err:
        raise MediumError(str(err)) from err
    raster, level = image_raster(smooth, pixel, level, entry, resolution,
                                 record["threshold_porosity"])
    # the window (cell_size / voxel_size rounded to whole pixels) stretched to cell_size
    cell = ImageCell(raster.solid, cell_size / resolution, name=name, close_diagonals=False)
    cell.closed = raster.closed
    throat = check_medium(cell.solid, name, resolution, min_throat_spacings)
    stages = {"section": record["stages"]["image"] == 1,
              "window": record["stages"]["window"] == 1, "smoothed": smooth,
              "binary": cell.solid, "threshold": level,
              "window_pixels": record["window_shape"][1],
              "section_porosity": record["image_porosity_labels"],
              "window_porosity": record["window_porosity"],
              "porosity": cell.porosity, "throat_spacings": throat,
              "mean_chord": mean_chord(cell.solid) * cell.pixel_size,
              "diagonals_closed": cell.closed}
    return cell, stages


def lattice_raster(cell, resolution):
    """Solid mask [row j, column i] of a cell at the SPH lattice points ((i + 1/2) dx,
    (j + 1/2) dx): what the particles of ``sphcore.porous.porous_cell`` see."""
    dx = cell.lx / resolution
    coords = (np.arange(resolution) + 0.5) * dx
    X, Y = np.meshgrid(coords, coords, indexing="xy")
    return np.asarray(cell.solid_mask(X, Y), dtype=bool)


def random_cylinders(target_diameter, porosity, cell_size, min_gap, seed, resolution,
                     min_throat_spacings, max_attempts=200000, patience=2000,
                     name="random"):
    """Random periodic medium of equal, non-overlapping circular cylinders.

    The number of discs is the one whose discs of ``target_diameter`` [m] come closest to
    the target porosity; the diameter is then set so that this number of discs gives the
    porosity exactly (it stays within a few percent of the target). Centres are drawn
    uniformly (numpy Generator with ``seed``) by random sequential addition, a candidate
    closer than ``min_gap`` [m] (surface to surface, periodic) to a placed disc is
    rejected, so no throat is narrower than min_gap; after ``patience`` rejections in a row
    the placement starts again. Both solvers get the exact circles
    (FEM meshes them, SPH classifies its lattice points with them), as in the regular
    cylinder cell. Returns (PeriodicCell, info dict).
    """
    if not 0.0 < porosity < 1.0:
        raise MediumError(f"{name}: porosity = {porosity} is not allowed; allowed: (0, 1)")
    if not target_diameter > 0.0:
        raise MediumError(f"{name}: diameter = {target_diameter} m is not allowed; allowed: "
                          f"> 0")
    solid_area = (1.0 - porosity) * cell_size**2
    n_discs = max(1, int(round(solid_area / (math.pi * target_diameter**2 / 4.0))))
    diameter = math.sqrt(4.0 * solid_area / (math.pi * n_discs))
    if diameter + min_gap >= cell_size:
        raise MediumError(f"{name}: discs of diameter {diameter:.4g} m with min_gap "
                          f"{min_gap:.4g} m do not fit a {cell_size} m cell")
    rng = np.random.default_rng(seed)
    centres, attempts, restarts, since_placed = [], 0, 0, 0
    while len(centres) < n_discs:
        attempts += 1
        since_placed += 1
        if since_placed > patience:
            # jammed: the placed discs leave no room for the next one; start again (the
            # generator runs on, so the result still depends on the seed alone)
            centres, since_placed, restarts = [], 0, restarts + 1
        if attempts > max_attempts:
            raise MediumError(f"{name}: could not place {n_discs} discs of diameter "
                              f"{diameter:.4g} m at least min_gap = {min_gap:.4g} m apart in "
                              f"{max_attempts} attempts; lower min_gap or the porosity")
        c = rng.uniform(0.0, cell_size, size=2)
        ok = True
        for other in centres:
            d = np.abs(c - other)
            d = np.minimum(d, cell_size - d)
            if math.hypot(*d) - diameter < min_gap:
                ok = False
                break
        if ok:
            centres.append(c)
            since_placed = 0
    cell = PeriodicCell(cell_size, cell_size,
                        tuple(Circle(float(x), float(y), 0.5 * diameter) for x, y in centres),
                        name=name)
    raster = lattice_raster(cell, resolution)
    throat = check_medium(raster, name, resolution, min_throat_spacings)
    return cell, {"centres": np.array(centres), "discs": n_discs, "attempts": attempts,
                  "restarts": restarts,
                  "porosity": cell.porosity, "lattice_porosity": float(1.0 - raster.mean()),
                  "throat_spacings": throat, "diameter": diameter,
                  "target_diameter": target_diameter, "seed": seed, "raster": raster,
                  "narrowest_gap": narrowest_gap(cell)}


def grain_diameter_from_chord(mean_chord_length):
    """Disc diameter [m] with the given mean chord length [m]: d = 4 l / pi."""
    return 4.0 * mean_chord_length / math.pi


def save_medium(path, cell):
    """Write a medium (``ImageCell`` or ``PeriodicCell`` of circles) to an .npz file,
    atomically."""
    import os

    tmp = f"{path}.part.npz"
    if isinstance(cell, ImageCell):
        np.savez_compressed(tmp, kind="image", solid=cell.solid, pixel_size=cell.pixel_size,
                            name=cell.name)
    else:
        if not all(isinstance(s, Circle) for s in cell.solids):
            raise MediumError(f"{cell.name}: only circle media can be saved")
        np.savez_compressed(tmp, kind="circles", lx=cell.lx, ly=cell.ly, name=cell.name,
                            circles=np.array([[s.cx, s.cy, s.radius] for s in cell.solids]))
    os.replace(tmp, path)


def load_medium(path):
    """The medium written by :func:`save_medium`."""
    data = np.load(path)
    kind, name = str(data["kind"]), str(data["name"])
    if kind == "image":
        return ImageCell(data["solid"], float(data["pixel_size"]), name=name,
                         close_diagonals=False)
    return PeriodicCell(float(data["lx"]), float(data["ly"]),
                        tuple(Circle(*map(float, c)) for c in data["circles"]), name=name)
