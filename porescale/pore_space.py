"""The pore space of a periodic binary image: reading a legacy VTK section, percolation,
the narrowest throat and chord lengths (shared by the study's media and a user's samples).

Percolation and throats are measured on the periodic lattice: the pore space percolates in x
if one connected pore cluster of the 3 x 3 tiled image joins its left and right edges
(a path through three periods). The narrowest throat is 2 r_c, with r_c the largest radius
such that the pore pixels at least r_c from the solid still percolate (the critical
diameter of a sphere squeezed through the medium, as in mercury intrusion).
"""

import math
from pathlib import Path

import numpy as np
from scipy import ndimage


class MediumError(ValueError):
    """A medium cannot be built as configured (missing data, no percolation, ...)."""


def read_vtk_image(path):
    """2D image from a legacy ASCII VTK STRUCTURED_POINTS file: (array [ny, nx], header).

    Exactly one of the three dimensions must be 1. Values are returned as int, row 0 the
    first row of the file (x fastest)."""
    path = Path(path)
    if not path.is_file():
        raise MediumError(f"image file {str(path)!r} does not exist; set media.berea.image "
                          f"to a legacy VTK STRUCTURED_POINTS file")
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise MediumError(f"image file {str(path)!r} cannot be read as text: {err}") from err
    lines = text.splitlines()
    header, start = {}, None
    for k, line in enumerate(lines[:40]):
        words = line.split()
        if not words:
            continue
        key = words[0].upper()
        if key in ("DATASET", "DIMENSIONS", "SPACING", "ORIGIN", "POINT_DATA", "SCALARS"):
            header[key] = words[1:]
        if key == "LOOKUP_TABLE":
            start = k + 1
            break
    problems = []
    if header.get("DATASET", [""])[0].upper() != "STRUCTURED_POINTS":
        problems.append("no 'DATASET STRUCTURED_POINTS' line")
    if "DIMENSIONS" not in header or len(header["DIMENSIONS"]) != 3:
        problems.append("no 'DIMENSIONS nx ny nz' line")
    if start is None:
        problems.append("no 'LOOKUP_TABLE' line before the data")
    if problems:
        raise MediumError(f"image file {str(path)!r} is not a legacy VTK STRUCTURED_POINTS "
                          f"image: {'; '.join(problems)}")
    try:
        dims = [int(v) for v in header["DIMENSIONS"]]
        values = np.array(" ".join(lines[start:]).split(), dtype=float)
    except ValueError as err:
        raise MediumError(f"image file {str(path)!r}: non-numeric header or data ({err})") \
            from err
    if sorted(dims)[0] != 1 or sorted(dims)[1] < 2:
        raise MediumError(f"image file {str(path)!r}: DIMENSIONS {dims} is not a 2D section; "
                          f"allowed: exactly one dimension equal to 1")
    if values.size != math.prod(dims):
        raise MediumError(f"image file {str(path)!r}: {values.size} values for DIMENSIONS "
                          f"{dims} (expected {math.prod(dims)}); the file is truncated or "
                          f"malformed")
    if not np.all(values == np.round(values)):
        raise MediumError(f"image file {str(path)!r}: the values are not integer phase codes")
    nx, ny = [d for d in dims if d != 1][:2] if dims.count(1) == 1 else (max(dims), 1)
    return values.astype(np.int64).reshape(ny, nx), header


def percolates_x(pore):
    """True if the pore pixels (True) of a periodic image connect across it in x."""
    tiled = np.tile(pore, (3, 3))
    labels, _ = ndimage.label(tiled)          # 4-connectivity: pixels share an edge
    left = set(np.unique(labels[:, 0])) - {0}
    right = set(np.unique(labels[:, -1])) - {0}
    return bool(left & right)


def pore_distance(pore):
    """Distance [pixels] of each pore pixel to the nearest solid pixel, periodic."""
    ny, nx = pore.shape
    tiled = ndimage.distance_transform_edt(np.tile(pore, (3, 3)))
    return tiled[ny:2 * ny, nx:2 * nx]


def throat_width(pore):
    """Narrowest throat [pixels] of the x-percolating pore space: 2 r_c, r_c the largest
    distance to the solid at which the pore pixels still percolate (0 if none)."""
    if not percolates_x(pore):
        return 0.0
    dist = pore_distance(pore)
    levels = np.unique(dist[pore])
    lo, hi = 0, len(levels) - 1               # levels[lo] percolates; find the largest
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if percolates_x(dist >= levels[mid]):
            lo = mid
        else:
            hi = mid - 1
    # a pixel centre at distance r from the nearest solid pixel centre leaves r - 1/2 of
    # free space to the solid's face on each side
    return float(2.0 * levels[lo] - 1.0)


def mean_chord(solid):
    """Mean chord length [pixels] of the solid phase along x and y (periodic)."""
    lengths = []
    for img in (solid, solid.T):
        for row in img:
            if row.all():
                lengths.append(row.size)
                continue
            if not row.any():
                continue
            start = int(np.flatnonzero(~row)[0])
            rolled = np.roll(row, -start)      # begins with pore, so runs do not wrap
            edges = np.flatnonzero(np.diff(np.concatenate([[0], rolled.astype(np.int8),
                                                           [0]])))
            lengths.extend((edges[1::2] - edges[::2]).tolist())
    return float(np.mean(lengths)) if lengths else 0.0
