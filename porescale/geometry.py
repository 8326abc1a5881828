"""Geometry of periodic porous cells, defined once and consumed by both solvers.

A :class:`PeriodicCell` is the rectangle [0, lx) x [0, ly) [m], periodic in x and y, with
solids given as exact shapes (circles, axis-aligned rectangles). A shape may cross an edge:
it then continues on the opposite side, and :meth:`PeriodicCell.images` lists its copies
shifted by whole periods that touch the cell, which is what a mesher needs. SPH asks
:meth:`PeriodicCell.solid_mask` and :meth:`PeriodicCell.distance_to_solid` at particle positions.
"""

import math
from dataclasses import dataclass

import numpy as np


class GeometryError(ValueError):
    """The geometry is invalid (overlap, empty fluid, bad size)."""


@dataclass(frozen=True)
class Circle:
    """Disc of centre (cx, cy) [m] and radius [m]."""

    cx: float
    cy: float
    radius: float

    @property
    def area(self):
        return math.pi * self.radius**2

    def shifted(self, dx, dy):
        return Circle(self.cx + dx, self.cy + dy, self.radius)

    def bbox(self):
        r = self.radius
        return self.cx - r, self.cy - r, self.cx + r, self.cy + r

    def signed_distance(self, x, y):
        """Distance [m] to the boundary, negative inside."""
        return np.hypot(x - self.cx, y - self.cy) - self.radius


@dataclass(frozen=True)
class Rectangle:
    """Axis-aligned rectangle [x0, x1] x [y0, y1] [m]."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def area(self):
        return (self.x1 - self.x0) * (self.y1 - self.y0)

    def shifted(self, dx, dy):
        return Rectangle(self.x0 + dx, self.y0 + dy, self.x1 + dx, self.y1 + dy)

    def bbox(self):
        return self.x0, self.y0, self.x1, self.y1

    def signed_distance(self, x, y):
        """Exact distance [m] to the rectangle's boundary, negative inside."""
        cx, cy = 0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1)
        hx, hy = 0.5 * (self.x1 - self.x0), 0.5 * (self.y1 - self.y0)
        qx, qy = np.abs(x - cx) - hx, np.abs(y - cy) - hy
        outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
        inside = np.minimum(np.maximum(qx, qy), 0.0)
        return outside + inside


def _boxes_overlap(a, b, tol=0.0):
    return a[0] < b[2] - tol and b[0] < a[2] - tol and a[1] < b[3] - tol and b[1] < a[3] - tol


@dataclass(frozen=True)
class PeriodicCell:
    """Doubly periodic cell of size lx x ly [m] with non-overlapping solid shapes."""

    lx: float
    ly: float
    solids: tuple = ()
    name: str = "cell"
    check_shapes: bool = True      # False for solids known to be disjoint (image pixels)

    def __post_init__(self):
        if not (self.lx > 0 and self.ly > 0):
            raise GeometryError(f"cell size {self.lx} x {self.ly} m is not allowed; allowed: "
                                f"positive lengths")
        for s in self.solids:
            if isinstance(s, Circle) and not s.radius > 0:
                raise GeometryError(f"{self.name}: circle radius {s.radius} m is not allowed; "
                                    f"allowed: > 0")
            if isinstance(s, Rectangle) and not (s.x1 > s.x0 and s.y1 > s.y0):
                raise GeometryError(f"{self.name}: rectangle {s} is empty or inverted")
            x0, y0, x1, y1 = s.bbox()
            if self.check_shapes and (x1 - x0 >= self.lx or y1 - y0 >= self.ly):
                raise GeometryError(f"{self.name}: shape {s} spans a whole period; the fluid "
                                    f"would not be connected across the cell")
        if self.check_shapes:
            self._check_overlaps()
        if not 0.0 < self.porosity < 1.0 and self.solids:
            raise GeometryError(f"{self.name}: porosity {self.porosity:.4g} is not allowed; "
                                f"allowed: in (0, 1)")

    @property
    def area(self):
        return self.lx * self.ly

    @property
    def porosity(self):
        """Fluid area fraction; exact for non-overlapping shapes (each counted once)."""
        return 1.0 - sum(s.area for s in self.solids) / self.area

    def images(self, shape, margin=0.0):
        """Copies of a shape shifted by whole periods whose bounding box meets the cell."""
        cell = (-margin, -margin, self.lx + margin, self.ly + margin)
        out = []
        for i in (-1, 0, 1):
            for j in (-1, 0, 1):
                img = shape.shifted(i * self.lx, j * self.ly)
                if _boxes_overlap(img.bbox(), cell):
                    out.append(img)
        return out

    def all_images(self, margin=0.0):
        return [img for s in self.solids for img in self.images(s, margin)]

    def _check_overlaps(self):
        tol = 1e-12 * max(self.lx, self.ly)
        solids = list(self.solids)
        for a in range(len(solids)):
            for b in range(a + 1, len(solids)):
                for img in self.images(solids[b], margin=max(self.lx, self.ly)):
                    if _shapes_overlap(solids[a], img, tol):
                        raise GeometryError(
                            f"{self.name}: solids {a} ({solids[a]}) and {b} ({solids[b]}) "
                            f"overlap; overlapping shapes are not allowed (porosity would be "
                            f"counted twice)")

    def distance_to_solid(self, x, y):
        """Signed distance [m] to the nearest solid surface (negative inside a solid)."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        d = np.full(np.broadcast(x, y).shape, np.inf)
        for img in self.all_images(margin=0.5 * max(self.lx, self.ly)):
            d = np.minimum(d, img.signed_distance(x, y))
        return d

    def solid_mask(self, x, y):
        """True where (x, y) [m] lies inside a solid (boundary counts as fluid)."""
        return self.distance_to_solid(x, y) < 0.0

    def raster_porosity(self, n):
        """Porosity from an n x n pixel-centre raster (a check of the exact value)."""
        xs = (np.arange(n) + 0.5) * self.lx / n
        ys = (np.arange(n) + 0.5) * self.ly / n
        X, Y = np.meshgrid(xs, ys, indexing="xy")
        return 1.0 - self.solid_mask(X, Y).mean()


def _shapes_overlap(a, b, tol):
    if not _boxes_overlap(a.bbox(), b.bbox(), tol):
        return False
    if isinstance(a, Circle) and isinstance(b, Circle):
        return math.hypot(a.cx - b.cx, a.cy - b.cy) < a.radius + b.radius - tol
    if isinstance(a, Rectangle) and isinstance(b, Rectangle):
        return True   # bounding boxes are the shapes
    circle, rect = (a, b) if isinstance(a, Circle) else (b, a)
    return float(rect.signed_distance(circle.cx, circle.cy)) < circle.radius - tol


def square_cell(side, cell=1.0e-3):
    """One centred square obstacle of the given side [m] in a cell [m] (paper: 0.5 mm)."""
    c = 0.5 * cell
    h = 0.5 * side
    return PeriodicCell(cell, cell, (Rectangle(c - h, c - h, c + h, c + h),), name="square")


def cylinder_cell(diameter, cell=1.0e-3):
    """One centred circular cylinder of the given diameter [m] (paper: 0.564 mm)."""
    c = 0.5 * cell
    return PeriodicCell(cell, cell, (Circle(c, c, 0.5 * diameter),), name="cylinder")


def cylinder_for_solid_fraction(solid_fraction, cell=1.0e-3):
    """Square array of cylinders: one centred cylinder giving the solid fraction."""
    if not 0.0 < solid_fraction < math.pi / 4:
        raise GeometryError(f"solid fraction {solid_fraction} is not allowed; allowed: in "
                            f"(0, pi/4) for a square array of non-touching cylinders")
    radius = cell * math.sqrt(solid_fraction / math.pi)
    return PeriodicCell(cell, cell, (Circle(0.5 * cell, 0.5 * cell, radius),),
                        name=f"array_c{solid_fraction:g}")


def narrowest_gap(cell):
    """Smallest fluid gap [m] between solid surfaces across the periodic cell.

    Exact for every pair of circles and rectangles, including each shape and its own
    periodic images.
    """
    big = max(cell.lx, cell.ly)
    gap = math.inf
    shapes = list(cell.solids)
    for a in range(len(shapes)):
        for b in range(a, len(shapes)):
            for img in cell.images(shapes[b], margin=big):
                if a == b and img == shapes[a]:
                    continue
                gap = min(gap, _gap(shapes[a], img))
    return gap


def _gap(a, b):
    if isinstance(a, Circle) and isinstance(b, Circle):
        return math.hypot(a.cx - b.cx, a.cy - b.cy) - a.radius - b.radius
    if isinstance(a, Rectangle) and isinstance(b, Rectangle):
        dx = max(b.x0 - a.x1, a.x0 - b.x1, 0.0)
        dy = max(b.y0 - a.y1, a.y0 - b.y1, 0.0)
        return math.hypot(dx, dy)
    circle, rect = (a, b) if isinstance(a, Circle) else (b, a)
    return float(rect.signed_distance(circle.cx, circle.cy)) - circle.radius


class ImageCell:
    """A periodic cell from a binary image: pixel (row j, column i) is a square of side
    ``pixel_size`` [m] centred at (i, j) * pixel_size, row 0 at the bottom (y = 0).

    The image is periodic (wrapped). Centring pixels on the lattice points puts the cell
    sides x = 0, x = L through pixel centres, so a grain cut by an edge meets x = 0 and x = L
    in the same segments, which is what periodic meshing needs. The solid is the union of
    the solid pixels, exactly, for both solvers: no smoothing happens here (any smoothing
    belongs to the image processing that made the binary image, see ``porescale.media``).
    Pixels that touch only at a corner would make zero-width throats; they are closed
    (``close_diagonal_contacts``) and the number of pixels changed is kept in ``closed``.
    """

    def __init__(self, solid, pixel_size, name="image", close_diagonals=True):
        solid = np.asarray(solid, dtype=bool)
        if solid.ndim != 2 or min(solid.shape) < 2:
            raise GeometryError(f"{name}: image of shape {solid.shape} is not allowed; "
                                f"allowed: a 2D array of at least 2 x 2 pixels")
        if not pixel_size > 0:
            raise GeometryError(f"{name}: pixel_size = {pixel_size} is not allowed; allowed: "
                                f"> 0 m")
        self.closed = 0
        if close_diagonals:
            solid, self.closed = close_diagonal_contacts(solid)
        if solid.all():
            raise GeometryError(f"{name}: the image has no fluid pixel")
        if not solid.any():
            raise GeometryError(f"{name}: the image has no solid pixel")
        self.solid = solid
        self.pixel_size = float(pixel_size)
        self.name = name
        self.ny, self.nx = solid.shape
        self.lx, self.ly = self.nx * self.pixel_size, self.ny * self.pixel_size

    @property
    def area(self):
        return self.lx * self.ly

    @property
    def porosity(self):
        return 1.0 - float(self.solid.mean())

    def pixel_index(self, x, y):
        """(row, column) of the pixel containing (x, y) [m], wrapped periodically."""
        i = np.floor(np.asarray(x) / self.pixel_size + 0.5).astype(np.int64) % self.nx
        j = np.floor(np.asarray(y) / self.pixel_size + 0.5).astype(np.int64) % self.ny
        return j, i

    def solid_mask(self, x, y):
        """True where (x, y) [m] lies in a solid pixel."""
        j, i = self.pixel_index(x, y)
        return self.solid[j, i]

    def rectangles(self):
        """Solid pixels merged into axis-aligned rectangles [m] (row runs, stacked where equal).

        Runs do not wrap: a run through the right edge ends at column nx - 1, and its
        continuation starts at column 0; the mesher adds their periodic images.
        """
        px = self.pixel_size
        runs = {}
        for j in range(self.ny):
            row = self.solid[j]
            edges = np.flatnonzero(np.diff(np.concatenate([[0], row.astype(np.int8), [0]])))
            for a, b in zip(edges[::2], edges[1::2]):
                runs.setdefault((a, b), []).append(j)
        rects = []
        for (a, b), rows in runs.items():
            start = prev = rows[0]
            for j in rows[1:] + [None]:
                if j is not None and j == prev + 1:
                    prev = j
                    continue
                rects.append(Rectangle((a - 0.5) * px, (start - 0.5) * px,
                                       (b - 0.5) * px, (prev + 0.5) * px))
                if j is not None:
                    start = prev = j
        return rects

    def as_periodic_cell(self):
        """The same solid as a PeriodicCell of rectangles (what the mesher consumes)."""
        return PeriodicCell(self.lx, self.ly, tuple(self.rectangles()), name=self.name,
                            check_shapes=False)


def fem_geometry(cell):
    """What the mesher consumes: shapes as they are, an image as its pixel rectangles."""
    return cell.as_periodic_cell() if isinstance(cell, ImageCell) else cell


def close_diagonal_contacts(solid, max_passes=20):
    """Fill the fluid pixels of 2 x 2 checkerboards (periodic), so phases meet along edges.

    Returns (new image, number of pixels filled).
    """
    s = solid.copy()
    filled = 0
    for _ in range(max_passes):
        a = s
        b = np.roll(s, -1, axis=1)            # right neighbour
        c = np.roll(s, -1, axis=0)            # upper neighbour
        d = np.roll(np.roll(s, -1, axis=0), -1, axis=1)
        checker_1 = a & d & ~b & ~c           # solid on the main diagonal
        checker_2 = b & c & ~a & ~d           # solid on the anti-diagonal
        if not (checker_1.any() or checker_2.any()):
            return s, filled
        # fill the right neighbour of a checker_1 block and the pixel itself for checker_2
        fill = np.roll(checker_1, 1, axis=1) | checker_2
        filled += int((fill & ~s).sum())
        s = s | fill
    raise GeometryError("diagonal contacts could not be closed in "
                        f"{max_passes} passes")
