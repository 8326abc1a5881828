"""A user's own sample: an image (segmented or grayscale) or a list of shapes, made into the
periodic cell both solvers see, with every check that comes before a solve.

An image entry goes through these steps, in this order (lengths in m, images in pixels):
  1. read the file (PNG, TIFF, raw with a shape and dtype, legacy VTK, NumPy ``.npy``);
     rows are stored bottom first (y up): PNG and TIFF rows are flipped, VTK, raw and NumPy
     arrays are taken as stored (row 0 at y = 0);
  2. cut the window (``window.origin`` (column, row), ``window.size`` (columns, rows));
  3. make the solid indicator: a two-valued image (or the two labels the entry names) gives
     1 for solid and 0 for pore; a grayscale image gives its values (negated where the solid
     is dark), thresholded at ``threshold`` or at the level of the target ``porosity``;
  4. make it periodic: ``mirror`` appends the mirror image along x and along y (the usual
     treatment of a sample cut from a larger body); ``periodic`` refuses a window whose
     opposite edges differ more than ``edge_mismatch_limit`` times as much as neighbouring
     columns (rows) inside it do; ``wrap`` takes it as it is (the Berea model's treatment);
  5. turn it so that the flow direction is x (the solvers drive the flow along x);
  6. smooth it with a periodic Gaussian of ``smoothing_sigma`` [m], if asked; a segmented
     image without smoothing is read as the smooth shape its pixels digitise: blurred by
     ``interpretation_sigma`` pixels and thresholded at its own porosity (its pixels are
     kept as the staircase the FEM also solves);
  7. resample it (bilinear, periodic) onto each lattice the solvers use, and threshold it
     there: at ``threshold``, or at the quantile of the porosity (the entry's, or a segmented
     image's own).
A shapes entry is a cell of size ``cell`` with circles and axis-aligned rectangles
(``porescale.geometry.PeriodicCell``): both solvers see the exact shapes.

The checks before any solve (:func:`check_geometry`): the pore space percolates in the flow
direction, its narrowest throat spans ``min_throat_spacings`` lattice spacings at every SPH
resolution (else the resolution that would resolve it is named), and the largest job's
memory, estimated from the study's own measurements, fits this machine.
"""

import math
import os
from pathlib import Path

import numpy as np
import yaml
from scipy import ndimage

from .darcy import darcy_line, with_inertia
from .geometry import (Circle, ImageCell, PeriodicCell, Rectangle, fem_geometry,
                       narrowest_gap)
from .pore_space import MediumError, mean_chord, percolates_x, read_vtk_image, throat_width

FORMATS = {".png": "png", ".tif": "tiff", ".tiff": "tiff", ".raw": "raw", ".vtk": "vtk",
           ".npy": "npy"}
PERIODICITY = ("mirror", "periodic", "wrap")


class SampleError(MediumError):
    """A sample entry cannot be made into a cell: the message names the key, the value and
    the remedy."""


def _key(entry):
    """The configuration key an entry's messages name (samples.NAME, or the section a study
    medium comes from)."""
    return entry.get("config_key", f"samples.{entry['name']}")


def entry_settings(entry, defaults):
    """The entry with every setting of ``sample_defaults`` it does not give itself."""
    merged = dict(defaults)
    merged.update(entry)
    return merged


def image_format(entry):
    """The entry's image format: ``format``, or from the file's suffix."""
    fmt = entry.get("format", "auto")
    if fmt != "auto":
        return fmt
    suffix = Path(entry["image"]).suffix.lower()
    if suffix not in FORMATS:
        raise SampleError(f"{_key(entry)}.image = {entry['image']!r}: the suffix "
                          f"{suffix!r} names no known format; allowed: "
                          f"{', '.join(sorted(FORMATS))}, or set {_key(entry)}.format")
    return FORMATS[suffix]


def read_image(entry, root="."):
    """The entry's image as a 2D array, row 0 at y = 0 (see the module's step 1)."""
    path = Path(root) / entry["image"]
    key = f"{_key(entry)}.image"
    if not path.is_file():
        raise SampleError(f"{key} = {entry['image']!r}: the file {str(path)!r} does not exist; "
                          f"give the path of the image, relative to the project root")
    fmt = image_format(entry)
    try:
        if fmt in ("png", "tiff"):
            from PIL import Image
            with Image.open(path) as img:
                if img.mode in ("RGB", "RGBA", "P", "LA", "CMYK"):
                    img = img.convert("L")   # luminance of a colour image
                values = np.flipud(np.asarray(img))
        elif fmt == "raw":
            raw = entry.get("raw")
            if not raw:
                raise SampleError(f"{_key(entry)}.raw is missing; a raw image needs "
                                  f"raw: {{shape: [rows, columns], dtype: uint8}}")
            rows, cols = raw["shape"]
            dtype = np.dtype(raw.get("dtype", "uint8"))
            values = np.fromfile(path, dtype=dtype)
            if values.size != rows * cols:
                raise SampleError(f"{key} = {entry['image']!r}: {values.size} values of dtype "
                                  f"{dtype} for {_key(entry)}.raw.shape = [{rows}, {cols}] "
                                  f"(expected {rows * cols}); fix the shape or the dtype")
            values = values.reshape(rows, cols)
        elif fmt == "vtk":
            values, _ = read_vtk_image(path)
        else:
            values = np.load(path, allow_pickle=False)
    except SampleError:
        raise
    except MediumError as err:
        raise SampleError(f"{key}: {err}") from err
    except Exception as err:  # noqa: BLE001  (any reader's failure is a bad file)
        raise SampleError(f"{key} = {entry['image']!r} does not parse as a {fmt} image: "
                          f"{err}") from err
    values = np.asarray(values)
    if values.ndim == 3 and 1 in values.shape:
        values = values.reshape([s for s in values.shape if s != 1])
    if values.ndim != 2 or min(values.shape) < 4:
        raise SampleError(f"{key} = {entry['image']!r}: an array of shape {values.shape}; "
                          f"allowed: a 2D image of at least 4 x 4 pixels")
    return values


def cut_window(values, entry):
    """The entry's window (``window.origin`` (column, row), ``window.size`` (columns,
    rows)) of the image; the whole image without one."""
    window = entry.get("window")
    if not window:
        return values
    rows, cols = values.shape
    c0, r0 = window["origin"]
    nc, nr = window.get("size", [cols - c0, rows - r0])
    if not (0 <= c0 and 0 <= r0 and c0 + nc <= cols and r0 + nr <= rows):
        raise SampleError(f"{_key(entry)}.window: origin ({c0}, {r0}) and size "
                          f"({nc}, {nr}) do not fit the {cols} x {rows} image; allowed: "
                          f"origin + size <= ({cols}, {rows})")
    return values[r0:r0 + nr, c0:c0 + nc]


def solid_field(values, entry):
    """(field, level, how): the solid indicator or grayscale field, larger = more solid, and
    the level it is thresholded at (None: at the quantile of ``porosity``)."""
    labels = entry.get("labels")
    porosity, threshold = entry.get("porosity"), entry.get("threshold")
    dark = entry.get("solid", "bright") == "dark"
    distinct = np.unique(values)
    if labels:
        if labels["solid"] == labels["pore"]:
            raise SampleError(f"{_key(entry)}.labels: solid = pore = {labels['solid']!r} is not "
                              f"allowed; allowed: two different values")
        missing = [k for k in ("solid", "pore") if labels[k] not in distinct]
        if missing:
            raise SampleError(
                f"{_key(entry)}.labels: {', '.join(f'{k} = {labels[k]!r}' for k in missing)} "
                f"not found in the image; its values are {_few(distinct)}")
        other = np.setdiff1d(distinct, [labels["solid"], labels["pore"]])
        if other.size:
            raise SampleError(f"{_key(entry)}.labels: the image also holds the values "
                              f"{_few(other)}, which are neither the solid ({labels['solid']}) "
                              f"nor the pore ({labels['pore']}) label; allowed: an image of "
                              f"those two labels only")
        field = (values == labels["solid"]).astype(float)
        return field, (None if porosity is not None else 0.5), "labels"
    if distinct.size == 2 and threshold is None:
        solid_value = distinct[0] if dark else distinct[1]
        field = (values == solid_value).astype(float)
        return field, (None if porosity is not None else 0.5), "two-phase"
    if distinct.size < 2:
        raise SampleError(f"{_key(entry)}.image: every pixel has the value {distinct[0]}; "
                          f"allowed: an image with both solid and pore")
    if threshold is None and porosity is None:
        raise SampleError(f"{_key(entry)}: a grayscale image ({distinct.size} distinct "
                          f"values, {_few(distinct)}) needs {_key(entry)}.threshold (the "
                          f"value that separates solid from pore) or {_key(entry)}.porosity "
                          f"(the pore fraction to threshold at)")
    field = values.astype(float)
    if dark:
        field = -field
    if porosity is not None:
        return field, None, "porosity"
    return field, (-threshold if dark else threshold), "threshold"


def _few(values, n=8):
    values = [v.item() if hasattr(v, "item") else v for v in values]
    return ", ".join(map(str, values[:n])) + (", ..." if len(values) > n else "")


def edge_mismatch(solid):
    """How much the opposite edges of a binary image differ, against neighbouring lines
    inside it: {"x": ratio, "y": ratio} of the fraction of differing pixels between the last
    and the first column (row) over the mean fraction between neighbouring columns (rows).
    A periodic image gives about 1."""
    out = {}
    for axis, key in ((1, "x"), (0, "y")):
        lines = np.moveaxis(solid, axis, 0)
        inside = np.mean(lines[1:] != lines[:-1], axis=1).mean()
        edge = np.mean(lines[-1] != lines[0])
        out[key] = float(edge / inside) if inside > 0 else (0.0 if edge == 0 else math.inf)
    return out


def mirrored(field):
    """The field with its mirror images appended along x and along y: periodic."""
    wide = np.concatenate([field, field[:, ::-1]], axis=1)
    return np.concatenate([wide, wide[::-1, :]], axis=0)


def resample_periodic(field, shape_out):
    """Bilinear periodic resampling of a field onto the pixel centres of ``shape_out``
    (rows, columns)."""
    coords = [(np.arange(n_out) + 0.5) * n_in / n_out - 0.5
              for n_in, n_out in zip(field.shape, shape_out)]
    yy, xx = np.meshgrid(coords[0], coords[1], indexing="ij")
    return ndimage.map_coordinates(field, [yy, xx], order=1, mode="grid-wrap")


def raster_shape(field_shape, resolution, entry):
    """(rows, columns) of the lattice with ``resolution`` pixels across x for a field of
    ``field_shape``; the rows must come out whole."""
    rows, cols = field_shape
    exact = rows * resolution / cols
    if abs(exact - round(exact)) > 1e-9:
        step = cols // math.gcd(rows, cols)
        raise SampleError(f"{_key(entry)}.sph_resolutions: resolution {resolution} gives "
                          f"{exact:g} lattice rows for a cell of {cols} x {rows} image pixels; "
                          f"allowed: multiples of {step}")
    return int(round(exact)), resolution


def prepare_image(entry, root="."):
    """Steps 1-6 of the module: (field on the image's pixels, flow along x; its pixel size
    [m]; the threshold level (None: at the quantile of ``record["threshold_porosity"]``);
    a record of what was done, whose ``staircase`` is a segmented image's own pixels)."""
    values = read_image(entry, root)
    window = cut_window(values, entry)
    field, level, how = solid_field(window, entry)
    binary = (field > level) if level is not None else _quantile_solid(field, entry["porosity"])
    mismatch = edge_mismatch(binary)
    limit = entry["edge_mismatch_limit"]
    periodicity = entry["periodicity"]
    if periodicity == "periodic" and max(mismatch.values()) > limit:
        raise SampleError(f"{_key(entry)}.periodicity = 'periodic': the opposite edges of the "
                          f"window differ {mismatch['x']:.2f} (x) and {mismatch['y']:.2f} (y) "
                          f"times as much as neighbouring columns and rows inside it; allowed: "
                          f"at most {_key(entry)}.edge_mismatch_limit = {limit}. Use "
                          f"periodicity: mirror for a sample that is not periodic")
    if periodicity == "mirror":
        field = mirrored(field)
    if entry["flow_direction"] == "y":
        field = field.T
    segmented = how in ("labels", "two-phase")
    sigma = entry.get("smoothing_sigma", 0.0) or 0.0
    if segmented and entry.get("porosity") is not None and sigma <= 0:
        raise SampleError(f"{_key(entry)}.porosity = {entry['porosity']} is not allowed on a "
                          f"segmented image without smoothing (its porosity is its own, "
                          f"{1.0 - binary.mean():.4f}); allowed: leave porosity unset, or "
                          f"give {_key(entry)}.smoothing_sigma > 0 to threshold the smoothed "
                          f"image at that porosity")
    record = {"image_shape": list(values.shape), "window_shape": list(window.shape),
              "segmentation": how, "edge_mismatch": mismatch, "periodicity": periodicity,
              "window_porosity": float(1.0 - binary.mean()),
              "threshold_porosity": entry.get("porosity"),
              # not written to the record file: the arrays of the steps, for figures
              "stages": {"image": values, "window": window}}
    if segmented and sigma <= 0:
        # a segmented image is read as the smooth shape its pixels digitise: the indicator
        # blurred by interpretation_sigma pixels, thresholded at the image's porosity; its
        # staircase is kept for the FEM's literal reading beside it (D53)
        record["staircase"] = field > 0.5
        record["geometry"] = "segmented, smooth interpretation"
        record["interpretation_sigma"] = entry["interpretation_sigma"]
        record["threshold_porosity"] = float(1.0 - record["staircase"].mean())
        field = ndimage.gaussian_filter(field, entry["interpretation_sigma"], mode="wrap")
        level = None
    else:
        record["geometry"] = "smooth field"
        if sigma > 0:
            field = ndimage.gaussian_filter(field, sigma / entry["pixel_size"], mode="wrap")
    if entry.get("labels"):
        record["image_porosity_labels"] = float(np.mean(values == entry["labels"]["pore"]))
    return field, entry["pixel_size"], level, record


def _quantile_solid(field, porosity):
    return field > np.quantile(field, porosity)


def image_raster(field, pixel_size, level, entry, resolution, porosity=None):
    """The image sample on the lattice of ``resolution`` pixels across (flow) x, as an
    ``ImageCell`` (the field resampled bilinearly, thresholded at ``level``, or where
    ``level`` is None at the quantile of ``porosity``), and the level used there."""
    shape = raster_shape(field.shape, resolution, entry)
    fine = resample_periodic(field, shape) if shape != field.shape else field
    if level is None:
        level = float(np.quantile(fine, porosity))
    cell_x = field.shape[1] * pixel_size
    try:
        cell = ImageCell(fine > level, cell_x / resolution, name=entry["name"])
    except ValueError as err:      # every pixel solid, or none
        key = "threshold" if entry.get("threshold") is not None else "porosity"
        raise SampleError(f"{_key(entry)}.{key}: at resolution {resolution} {err}; allowed: "
                          f"a {key} that leaves both solid and pore") from err
    return cell, float(level)


def shapes_cell(entry):
    """The shapes entry as a PeriodicCell, turned so that the flow is along x."""
    lx, ly = entry["cell"]
    solids = []
    for k, shape in enumerate(entry["shapes"]):
        if "circle" in shape:
            cx, cy, r = shape["circle"]
            solids.append(Circle(cx, cy, r) if entry["flow_direction"] == "x"
                          else Circle(cy, cx, r))
        else:
            x0, y0, x1, y1 = shape["rectangle"]
            solids.append(Rectangle(x0, y0, x1, y1) if entry["flow_direction"] == "x"
                          else Rectangle(y0, x0, y1, x1))
    if entry["flow_direction"] == "y":
        lx, ly = ly, lx
    for k, solid in enumerate(solids):
        x0, y0, x1, y1 = solid.bbox()
        tol = 1e-9 * max(lx, ly)
        # a solid whose edge just touches a cell side meets it in a point the mesher cannot
        # make periodic
        if isinstance(solid, Circle) and any(
                abs(v - side) < tol for v, side in ((x0, 0.0), (x1, lx), (y0, 0.0), (y1, ly))):
            raise SampleError(f"{_key(entry)}.shapes.{k}: {entry['shapes'][k]} "
                              f"touches a side of the cell in a single point; allowed: "
                              f"circles that cross a side or stay clear of it")
    try:
        return PeriodicCell(float(lx), float(ly), tuple(solids), name=entry["name"])
    except ValueError as err:
        raise SampleError(f"{_key(entry)}.shapes: {err}") from err


def lattice_solid(cell, resolution):
    """Solid mask [row, column] of a cell at the SPH lattice points of ``resolution``
    across x (what ``sphcore.porous.porous_cell`` classifies)."""
    if isinstance(cell, ImageCell):
        return cell.solid
    dx = cell.lx / resolution
    ny = int(round(cell.ly / dx))
    if abs(ny * dx - cell.ly) > 1e-9 * cell.ly:
        raise SampleError(f"samples.{cell.name}.sph_resolutions: resolution {resolution} "
                          f"gives {cell.ly / dx:g} lattice rows for a {cell.lx} x {cell.ly} m "
                          f"cell; allowed: resolutions with a whole number of rows")
    xs = (np.arange(resolution) + 0.5) * dx
    ys = (np.arange(ny) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys, indexing="xy")
    return np.asarray(cell.solid_mask(X, Y), dtype=bool)


def machine_memory_mb():
    """Physical memory of this machine [MB]."""
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 1e6


def memory_estimate(kind, sph_points, fem_surface_cells, model):
    """Peak memory [MB] of the sample's largest SPH and FEM jobs, from the linear model of
    ``sample_defaults.memory`` (fitted to the study's benchmark files, D53): SPH grows with
    its lattice points (on an image mostly through its surface-distance raster), FEM with
    the cell area over the square of its finest surface element size."""
    rate = model["sph_mb_per_point_image" if kind == "image" else "sph_mb_per_point_shapes"]
    return {"sph_mb": float(model["base_mb"] + rate * sph_points),
            "fem_mb": float(model["base_mb"] + model["fem_mb_per_surface_cell"]
                            * fem_surface_cells)}


def fem_surface_size(fem_cfg, entry, cell_lx, rasters=None, pixel=None):
    """Element size [m] at the solid surfaces of the finest level of the sample's FEM
    (femref.media's sizes): an image's finest raster (pixels across in ``rasters``), and
    the mesh ladder on exact shapes or on a segmented image's own pixels of size ``pixel``
    [m], whichever is finer."""
    from femref.media import medium_mesh_sizes

    sizes = []
    if rasters:
        sizes.append(medium_mesh_sizes(fem_cfg, cell_lx / max(rasters))["surface_size"])
    if pixel or not rasters:
        sizes.append(medium_mesh_sizes(fem_cfg, pixel, fem_cfg["refinement"]
                                       ** entry["fem_rasters"])["surface_size"])
    return min(sizes)


def check_geometry(cells, entry, fem_cfg, rasters=None, staircase_pixel=None,
                   memory_limit_mb=None):
    """The checks before any solve, on the SPH lattice of each resolution (``cells``:
    {resolution: cell}, the first the Darcy sweep's). Returns the geometry record's checks:
    porosity, percolates, throat_spacings per resolution, memory estimate."""
    resolutions = sorted(cells)
    first = entry["sph_resolutions"][0]
    solid = lattice_solid(cells[first], first)
    pore = ~solid
    if not percolates_x(pore):
        raise SampleError(f"{_key(entry)}: the pore space does not percolate in the flow "
                          f"direction {entry['flow_direction']} at resolution {first} "
                          f"(porosity {pore.mean():.4f}), so no steady flow exists; allowed: "
                          f"a sample connected across the cell. Choose another window, flow "
                          f"direction, threshold or porosity")
    throats = {}
    for n in resolutions:
        throats[n] = throat_width(~lattice_solid(cells[n], n))
        if throats[n] <= 0.0:
            raise SampleError(f"{_key(entry)}.sph_resolutions: at resolution {n} the pore space "
                              f"does not percolate in the flow direction "
                              f"{entry['flow_direction']} (it does at {first}); allowed: "
                              f"resolutions at which it percolates")
    minimum = entry["min_throat_spacings"]
    for n in resolutions:
        if throats[n] < minimum:
            need = math.ceil(n * minimum / max(throats[n], 1e-12))
            raise SampleError(f"{_key(entry)}.sph_resolutions: the narrowest throat is "
                              f"{throats[n]:.2f} lattice spacings at resolution {n}; allowed: "
                              f"at least {_key(entry)}.min_throat_spacings = {minimum}. A "
                              f"resolution of about {need} would resolve it")
    kind = "image" if "image" in entry else "shapes"
    finest = max(resolutions)
    rows, cols = lattice_solid(cells[finest], finest).shape
    surface = fem_surface_size(fem_cfg, entry, cells[first].lx, rasters, staircase_pixel)
    surface_cells = cells[first].lx * cells[first].ly / surface**2
    memory = memory_estimate(kind, rows * cols, surface_cells, entry["memory"])
    limit = memory_limit_mb or entry["memory"]["limit_fraction"] * machine_memory_mb()
    dofs = entry["memory"]["fem_dofs_per_surface_cell"] * surface_cells
    if dofs > entry["memory"]["max_fem_dofs"]:
        raise SampleError(f"{_key(entry)}: the FEM's finest level needs about {dofs:.3g} "
                          f"DOFs (surface elements of {surface:.3g} m), more than "
                          f"{_key(entry)}.memory.max_fem_dofs = "
                          f"{entry['memory']['max_fem_dofs']:.3g}, the limit set by what the "
                          f"direct solver was measured to factor; lower the first of "
                          f"{_key(entry)}.sph_resolutions"
                          + (f" or {_key(entry)}.fem_rasters" if entry["fem_rasters"] > 2
                             else "") + ", or cut a smaller window")
    for job, mb in memory.items():
        if mb > limit:
            what = ("the finest SPH resolution" if job == "sph_mb"
                    else f"the FEM's finest level (surface elements of {surface:.3g} m)")
            raise SampleError(f"{_key(entry)}: {what} needs about {mb:.0f} MB, more than the "
                              f"{limit:.0f} MB this machine allows ({_key(entry)}.memory."
                              f"limit_fraction = {entry['memory']['limit_fraction']} of "
                              f"{machine_memory_mb():.0f} MB); lower {_key(entry)}."
                              f"{'sph_resolutions' if job == 'sph_mb' else 'fem_rasters'} or "
                              f"cut a smaller window")
    cell = cells[first]
    pore_first = ~solid
    return {"porosity": float(cell.porosity), "lattice_porosity": float(pore_first.mean()),
            "percolates": True, "throat_spacings": {str(n): throats[n] for n in resolutions},
            "throat_width": throats[first] * cell.lx / first,
            "mean_pore_chord": mean_chord(pore_first) * cell.lx / first,
            "memory_estimate_mb": memory, "memory_limit_mb": float(limit),
            "fem_dofs_estimate": float(dofs)}


def build(entry, fem_cfg, root="."):
    """Every cell the sample's jobs need: {resolution: cell} for the SPH resolutions and (an
    image's) FEM rasters, the record of the geometry and its checks."""
    name = entry["name"]
    if "image" in entry:
        from femref.media import RASTER_REFINEMENT   # what raster_ladder extrapolates with

        field, pixel, level, record = prepare_image(entry, root)
        record.pop("stages")
        first = entry["sph_resolutions"][0]
        porosity = record["threshold_porosity"]
        rasters = [first * RASTER_REFINEMENT**k for k in range(entry["fem_rasters"] + 1)]
        cells, levels = {}, {}
        for n in sorted(set(entry["sph_resolutions"]) | set(rasters)):
            cells[n], levels[n] = image_raster(field, pixel, level, entry, n, porosity)
        staircase = record.pop("staircase", None)
        if staircase is not None:
            # the image's own pixels, for the FEM's literal reading
            cells[("pixels", staircase.shape[1])] = ImageCell(
                staircase, field.shape[1] * pixel / staircase.shape[1], name=entry["name"])
        record.update(kind="image", image=entry["image"], pixel_size=entry["pixel_size"],
                      cell_size=[cells[first].lx, cells[first].ly],
                      image_pixels_across=int(field.shape[1]),
                      threshold_levels={cell_tag(k): v for k, v in levels.items()},
                      diagonals_closed={cell_tag(k): c.closed for k, c in cells.items()},
                      fem_rasters=rasters)
    else:
        cell = shapes_cell(entry)
        cells = {n: cell for n in entry["sph_resolutions"]}
        record = {"kind": "shapes", "cell_size": [cell.lx, cell.ly],
                  "shapes": len(cell.solids), "narrowest_gap": narrowest_gap(cell)}
    sph = {n: cells[n] for n in entry["sph_resolutions"]}
    staircase = cells.get(("pixels", record.get("image_pixels_across")))
    record.update(check_geometry(sph, entry, fem_cfg, rasters=record.get("fem_rasters"),
                                 staircase_pixel=staircase.pixel_size if staircase else None))
    record.update(name=name, flow_direction=entry["flow_direction"],
                  sph_resolutions=list(entry["sph_resolutions"]),
                  body_forces=list(entry["body_forces"]))
    return cells, record


def cell_tag(key):
    """The name of a cell of :func:`build` in its file: n64 (an SPH lattice), smooth256 (a
    raster of a segmented image's smooth interpretation)."""
    return f"{key[0]}{key[1]}" if isinstance(key, tuple) else f"n{key}"


def save_cells(path, cells):
    """Write the cells of :func:`build` to one ``.npz``, atomically."""
    arrays = {}
    for key, cell in cells.items():
        n = cell_tag(key).removeprefix("n")
        if isinstance(cell, ImageCell):
            arrays[f"solid_n{n}"] = cell.solid
            arrays[f"pixel_n{n}"] = np.array(cell.pixel_size)
        else:
            arrays[f"cell_n{n}"] = np.array([cell.lx, cell.ly])
            arrays[f"circles_n{n}"] = np.array(
                [[c.cx, c.cy, c.radius] for c in cell.solids if isinstance(c, Circle)]
            ).reshape(-1, 3)
            arrays[f"rectangles_n{n}"] = np.array(
                [[r.x0, r.y0, r.x1, r.y1] for r in cell.solids if isinstance(r, Rectangle)]
            ).reshape(-1, 4)
        arrays["name"] = np.array(cell.name)
    tmp = str(path) + ".part.npz"
    np.savez_compressed(tmp, **arrays)
    os.replace(tmp, path)


def load_cell(path, key):
    """The cell of one key (an SPH resolution, or ("smooth", pixels across)) written by
    :func:`save_cells`."""
    data = np.load(path)
    name, n = str(data["name"]), cell_tag(key).removeprefix("n")
    if f"solid_n{n}" in data:
        return ImageCell(data[f"solid_n{n}"], float(data[f"pixel_n{n}"]), name=name,
                         close_diagonals=False)
    lx, ly = data[f"cell_n{n}"]
    solids = ([Circle(*map(float, c)) for c in data[f"circles_n{n}"]]
              + [Rectangle(*map(float, r)) for r in data[f"rectangles_n{n}"]])
    return PeriodicCell(float(lx), float(ly), tuple(solids), name=name)


def fem_cells(path, record, entry):
    """The cells the sample's FEM job solves, from the file of :func:`save_cells`: the first
    SPH lattice and (an image) the rasters of its ladder."""
    keys = {entry["sph_resolutions"][0]}
    if record["kind"] == "image":
        keys |= set(record["fem_rasters"])
        if record["geometry"].startswith("segmented"):
            keys.add(("pixels", record["image_pixels_across"]))
    return {k: load_cell(path, k) for k in keys}


def entry_problems(config, root="."):
    """What is wrong with the samples section, before anything runs: names, duplicates,
    the keys an image needs, and whether each image exists and parses."""
    problems, seen = [], set()
    defaults = config["sample_defaults"]
    for k, raw in enumerate(config.get("samples") or []):
        name = raw.get("name", f"#{k}")
        if name in seen:
            problems.append(f"samples.{k}.name = {name!r} is not allowed: another entry has "
                            f"that name; allowed: a name used once")
        seen.add(name)
        entry = entry_settings(raw, defaults)
        if ("image" in entry) == ("shapes" in entry):
            problems.append(f"{_key(entry)}: give exactly one of image or shapes")
            continue
        forces = entry["body_forces"]
        labels = [f"{b:g}" for b in forces]
        if len(set(labels)) < len(forces) or any(float(t) != b for t, b in zip(labels, forces)):
            problems.append(f"{_key(entry)}.body_forces = {forces} is not allowed; allowed: "
                            f"distinct values of at most 6 significant digits (they name the "
                            f"runs' files)")
        if len(set(entry["sph_resolutions"])) < len(entry["sph_resolutions"]):
            problems.append(f"{_key(entry)}.sph_resolutions = {entry['sph_resolutions']} is "
                            f"not allowed; allowed: distinct values")
        if "image" in entry:
            try:
                field, pixel, level, record = prepare_image(entry, root)
                for n in entry["sph_resolutions"]:
                    raster_shape(field.shape, n, entry)
                image_raster(field, pixel, level, entry, entry["sph_resolutions"][0],
                             record["threshold_porosity"])
            except SampleError as err:
                problems.append(str(err))
        else:
            if "cell" not in entry:
                problems.append(f"{_key(entry)}.cell is missing: a shapes entry needs the "
                                f"cell size [lx, ly] in m")
                continue
            try:
                shapes_cell(entry)
            except SampleError as err:
                problems.append(str(err))
    return problems


def reynolds_check(entry, k_stokes, porosity, throat, viscosity, log=None):
    """Pore Reynolds number u_intrinsic w / nu at each body force from the Stokes k (w the
    narrowest throat [m]); a warning above ``reynolds_warning``, a SampleError above
    ``reynolds_limit`` naming the largest body force that meets it."""
    name = entry["name"]
    per_force = k_stokes * throat / (viscosity**2 * porosity)
    numbers = [per_force * b for b in entry["body_forces"]]
    limit, warn = entry["reynolds_limit"], entry["reynolds_warning"]
    too_high = [b for b, re_ in zip(entry["body_forces"], numbers) if re_ > limit]
    if too_high:
        raise SampleError(f"{_key(entry)}.body_forces: {', '.join(f'{b:g}' for b in too_high)} "
                          f"N/kg give a pore Reynolds number up to {max(numbers):.3g}; allowed: "
                          f"at most {_key(entry)}.reynolds_limit = {limit}, i.e. body forces "
                          f"up to {limit / per_force:.3g} N/kg")
    if log:
        for b, re_ in zip(entry["body_forces"], numbers):
            if re_ > warn:
                log.warning("%s: b = %g N/kg gives a pore Reynolds number of %.3g, above %g: "
                            "inertia lowers k, compare SPH with the Navier-Stokes FEM",
                            name, b, re_, warn)
    return numbers


def fem_reference(cells, record, entry, fem_cfg, fluid, order, navier_stokes, log=None):
    """The sample's FEM: the Stokes ladder extrapolated (an image: its rasters, each twice
    as fine; shapes: mesh levels media.fem.refinement apart), the Reynolds check of its body
    forces, and k with inertia over k of Stokes at each body force on the SPH raster's (or
    the coarsest) mesh. Lengths in m, k in m^2, times in s."""
    from femref.cells import MIN_ORDER
    from femref.media import navier_stokes_ratios, raster_ladder, shape_ladder
    first = entry["sph_resolutions"][0]
    if record["kind"] == "image":
        rasters = [(fem_geometry(cells[m]), cells[m].pixel_size, m) for m in record["fem_rasters"]]
        fem = raster_ladder(rasters, fem_cfg, fluid, order, log=log)
        fem.update(k_ladder=fem["k_rasters"], ladder=fem["rasters"], ladder_kind="rasters",
                   observed_order=fem["raster_order"])
        ns_geometry, spacing = rasters[0][0], rasters[0][1]
        key = ("pixels", record.get("image_pixels_across"))
        if key in cells:
            # the segmented image read literally: its pixel staircase, on mesh levels
            pixels = cells[key]
            staircase = shape_ladder(fem_geometry(pixels), fem_cfg, fluid, order,
                                     levels=entry["fem_rasters"] + 1,
                                     spacing=pixels.pixel_size, log=log)
            fem.update(k_pixels=staircase["k_darcy"], k_pixels_ladder=staircase["k_ladder"],
                       pixels_dofs=staircase["ladder"],
                       k_pixels_extrapolation_error=staircase["k_extrapolation_error"])
            fem["wall_s"] += staircase["wall_s"]
    else:
        fem = shape_ladder(cells[first], fem_cfg, fluid, order,
                           levels=entry["fem_rasters"] + 1, log=log)
        fem["ladder_kind"] = "mesh levels (DOFs)"
        ns_geometry, spacing = cells[first], None
    order = fem["observed_order"]
    # extrapolated where the increments shrink at an order of at least MIN_ORDER
    fem["asymptotic"] = bool(order is not None and math.isfinite(order) and order >= MIN_ORDER)
    nu = fluid["kinematic_viscosity"]
    fem["reynolds"] = reynolds_check(entry, fem["k_darcy"], record["porosity"],
                                     record["throat_width"], nu, log=log)
    fem["navier_stokes"] = navier_stokes_ratios(ns_geometry, fem_cfg, fluid, order,
                                                entry["body_forces"], navier_stokes,
                                                spacing=spacing, log=log)
    fem["stokes_wall_s"] = fem["wall_s"]
    fem["wall_s"] += sum(e["wall_s"] for e in fem["navier_stokes"])
    return fem


def comparison(geometry, fem, runs, viscosity):
    """The sample's record (``results/summary.json`` ``samples.NAME``): the SPH Darcy fit at
    the first resolution, each SPH resolution at the first force, FEM (Stokes, extrapolated,
    and Navier-Stokes at each force), and their differences."""
    first = geometry["sph_resolutions"][0]
    sweep = sorted((r for r in runs if r["resolution"] == first), key=lambda r: r["body_force"])
    b = np.array([r["body_force"] for r in sweep])
    u_s = np.array([r["u_superficial"] for r in sweep])
    slope, intercept, r2 = darcy_line(b, u_s)
    k_sph = float(viscosity * slope)
    k_per_force = [float(viscosity * u / f) for u, f in zip(u_s, b)]
    k_fem = fem["k_darcy"]
    ns = fem["navier_stokes"]
    # each SPH run at the FEM's nearest force (run names round a force to 6 digits)
    k_ns = with_inertia(k_fem, ns, b)
    first_force = float(b[0])
    ladder = sorted((r for r in runs if r["body_force"] == first_force),
                    key=lambda r: r["resolution"])
    record = {
        "kind": geometry["kind"], "porosity": geometry["porosity"],
        "percolates": geometry["percolates"], "flow_direction": geometry["flow_direction"],
        "throat_spacings": geometry["throat_spacings"],
        "body_forces": b.tolist(),
        "reynolds": fem["reynolds"],
        "sph": {"resolution": first, "k_darcy": k_sph, "r2": r2, "slope": float(slope),
                "intercept": float(intercept), "k_per_force": k_per_force,
                "u_superficial": u_s.tolist(),
                "standard_error": float(max(r["standard_error"] for r in sweep)),
                "standard_errors": [r["standard_error"] for r in sweep],
                "steps": int(sum(r["steps"] for r in sweep)),
                "wall_s": float(sum(r["wall_s"] for r in sweep))},
        "fem": {"dofs": fem["dofs"], "k_darcy": k_fem, "k_extrapolated": k_fem,
                "extrapolation_error": fem["k_extrapolation_error"],
                "observed_order": fem.get("raster_order", fem.get("observed_order")),
                "asymptotic": fem["asymptotic"],
                "k_ladder": fem["k_ladder"], "ladder": fem["ladder"],
                **{k: fem[k] for k in ("k_pixels", "k_pixels_ladder",
                                       "k_pixels_extrapolation_error") if k in fem},
                "k_navier_stokes": k_ns, "wall_s": fem["wall_s"]},
        "k_rel_diff": (k_sph - k_fem) / k_fem,
        **({"k_rel_diff_pixels": (k_sph - fem["k_pixels"]) / fem["k_pixels"]}
           if "k_pixels" in fem else {}),
        "k_rel_diff_navier_stokes": [(k - kn) / kn for k, kn in zip(k_per_force, k_ns)],
        "extrapolation_rel_error": fem["k_extrapolation_error"] / k_fem,
        "resolution_check": [
            {"resolution": r["resolution"], "body_force": r["body_force"],
             "k_darcy": r["k_darcy"], "k_rel_diff": (r["k_darcy"] - k_fem) / k_fem,
             "k_rel_diff_navier_stokes": (r["k_darcy"] - k_ns[0]) / k_ns[0],
             "standard_error": r["standard_error"], "steps": r["steps"],
             "wall_s": r["wall_s"]} for r in ladder],
    }
    return record


def add_entry(path, entry):
    """Append ``entry`` to the samples list of the YAML file ``path`` (created if missing);
    refuses a name the file already has."""
    path = Path(path)
    data = yaml.safe_load(path.read_text()) if path.exists() else None
    data = data or {}
    samples = data.setdefault("samples", [])
    if any(s.get("name") == entry["name"] for s in samples):
        raise SampleError(f"samples: an entry named {entry['name']!r} is already in {path}; "
                          f"choose another --name, or edit that file")
    samples.append(entry)
    path.write_text("# Samples added by `bash workflow/run.sh sample` (README: Your own "
                    "sample).\n" + yaml.safe_dump(data, sort_keys=False))
    return path
