"""SPH on the square cylinder arrays of the FEM's Sangani-Acrivos sweep (fem.square_array):
SPH against FEM at each point with and without inertia, and each point's
resolution ladder (D50).

A point is the cylinder of solid fraction c centred in the periodic cell of side L
(:func:`porescale.geometry.cylinder_for_solid_fraction`), driven by the cells' body force.
"""

import math

from . import media, pore_space
from .ladder import extrapolate

# the keys of each entry of results/summary.json's cells.square_array_sph (SUMMARY.md),
# then the ones the report also shows
SUMMARY_KEYS = ("solid_fraction", "resolution", "k_darcy", "k_rel_diff_stokes",
                "k_rel_diff_navier_stokes")
REPORT_KEYS = ("standard_error", "reynolds", "narrowest_gap_spacings", "refused", "steps",
               "wall_s", "ladder")


def fem_point(fem_record, solid_fraction,
              parameter="cells.square_array_sph.solid_fractions"):
    """The row of the FEM sweep record (results/fem/square_array.json) at this solid
    fraction; a fraction the FEM did not solve is refused, naming ``parameter`` (the
    setting that asked for it) and the fractions it did solve."""
    for row in fem_record["points"]:
        if math.isclose(row["solid_fraction"], solid_fraction, rel_tol=1e-9):
            return row
    solved = ", ".join(f"{row['solid_fraction']:g}" for row in fem_record["points"])
    raise ValueError(f"{parameter}: {solid_fraction:g} is not "
                     f"allowed; allowed: the FEM sweep's fem.square_array.solid_fractions "
                     f"({solved})")


def narrowest_gap(cell, resolution, min_throat_spacings):
    """(narrowest gap [lattice spacings] of the cell's fluid at this resolution, the reason
    the study refuses the rung or None): a gap below ``min_throat_spacings``
    (cells.sph.min_throat_spacings) is refused."""
    throat = pore_space.throat_width(~media.lattice_raster(cell, resolution))
    if throat >= min_throat_spacings:
        return throat, None
    return throat, (f"narrowest gap {throat:.2f} lattice spacings at {resolution} across, "
                    f"below cells.sph.min_throat_spacings = {min_throat_spacings}")


def refused_record(solid_fraction, resolution, cell, throat, reason):
    """The record of a rung that is not run: its narrowest gap, ``throat`` lattice spacings,
    too narrow (``reason`` says against what)."""
    return {"solid_fraction": solid_fraction, "resolution": resolution, "cell": cell.name,
            "porosity": cell.porosity, "refused": reason, "narrowest_gap_spacings": throat}


def comparison(fem_record, sph_records):
    """Rows of SPH against FEM, one per (solid fraction, resolution), sorted: k [m^2] and
    its relative differences from the Stokes and the Navier-Stokes FEM at the same body
    force; a refused rung keeps its reason and no k."""
    rows = []
    for rec in sph_records:
        fem = fem_point(fem_record, rec["solid_fraction"])
        row = {"solid_fraction": rec["solid_fraction"], "resolution": rec["resolution"],
               "porosity": rec["porosity"], "k_fem_stokes": fem["k_darcy"],
               "k_fem_navier_stokes": fem["k_navier_stokes"],
               "inertia_rel_diff": fem["inertia_rel_diff"], "reynolds": fem["reynolds"],
               "narrowest_gap_spacings": rec.get("narrowest_gap_spacings"),
               "refused": rec.get("refused")}
        if not rec.get("refused"):
            row.update(k_darcy=rec["k_darcy"],
                       k_rel_diff_stokes=rec["k_darcy"] / fem["k_darcy"] - 1.0,
                       k_rel_diff_navier_stokes=rec["k_darcy"] / fem["k_navier_stokes"] - 1.0,
                       standard_error=rec["standard_error"], steps=rec["steps"],
                       wall_s=rec["wall_s"])
        rows.append(row)
    rows.sort(key=lambda r: (r["solid_fraction"], r["resolution"]))
    for row in rows:
        row["ladder"] = point_ladder(rows, row["solid_fraction"])
    return rows


def point_ladder(rows, solid_fraction):
    """The SPH ladder of one point (:func:`porescale.ladder.extrapolate` on its rungs that
    ran, k [m^2]) with the extrapolated k against the FEM with inertia; None below three
    rungs."""
    run = [r for r in rows if r["solid_fraction"] == solid_fraction and not r["refused"]]
    if len(run) < 3:
        return None
    fit = extrapolate([r["resolution"] for r in run], [r["k_darcy"] for r in run],
                      [r["k_darcy"] * r["standard_error"] for r in run])
    if fit["asymptotic"]:
        k_ns = run[0]["k_fem_navier_stokes"]
        fit["k_rel_diff_navier_stokes"] = fit["extrapolated"] / k_ns - 1.0
        fit["fem_within_error"] = abs(fit["extrapolated"] - k_ns) <= fit["error_estimate"]
    return fit


def summary_entries(rows):
    """cells.square_array_sph of results/summary.json: each row's contract and report keys
    (a refused rung: k and its differences None)."""
    return [{k: row.get(k) for k in SUMMARY_KEYS + REPORT_KEYS} for row in rows]
