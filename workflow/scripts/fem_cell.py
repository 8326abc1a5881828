"""Snakemake job: FEM mesh ladder, chosen-level solution and Navier-Stokes check of a cell."""

import os

import pandas as pd

from femref.cells import convergence_ladder, level_sizes, solve_level
from femref.stokes import write_vtu
from porescale import io, jobs
from porescale.config import regular_cell

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p = smk.params
cell = regular_cell(p.geometry, smk.wildcards.cell)
log.info("%s: porosity %.6f (nominal %s)", cell.name, cell.porosity,
         p.geometry["cells"][cell.name]["porosity"])
summary, _, profile = convergence_ladder(cell, p.fem, p.fluid, p.body_force, p.profile_points,
                                         log=log)
chosen = summary["chosen_level"]
sizes = level_sizes(p.fem["mesh"], p.fem["levels"], p.fem["refinement"])[chosen]
tmp_mesh = f"{smk.output.mesh}.part.msh"
measures, sol = solve_level(cell, sizes, p.fem["mesh"], p.fluid, p.body_force,
                            p.fem["order"], navier_stokes=p.fem["navier_stokes"],
                            msh_path=tmp_mesh)
os.replace(tmp_mesh, smk.output.mesh)
tmp_vtu = f"{smk.output.vtu}.part.vtu"
write_vtu(sol, tmp_vtu)
os.replace(tmp_vtu, smk.output.vtu)
k_ns_diff = (measures["k_navier_stokes"] - measures["k_darcy"]) / measures["k_darcy"]
log.info("%s: chosen level %d (%d DOFs): k = %.8g m^2, extrapolated %.8g m^2 (order %.2f); "
         "Navier-Stokes k = %.8g m^2 (%+.3f%%, Re = %.3g, %d iterations)", cell.name,
         chosen, measures["dofs"], measures["k_darcy"], summary["k_extrapolated"],
         summary["observed_order"], measures["k_navier_stokes"], 100 * k_ns_diff,
         measures["reynolds"], measures["picard_iterations"])
record = {
    "cell": cell.name, "porosity": cell.porosity, "body_force": p.body_force,
    "reynolds": measures["reynolds"], "reynolds_length": measures["reynolds_length"],
    "fem": {
        "dofs": measures["dofs"], "h_min": measures["h_min"],
        "u_superficial": measures["u_superficial"], "u_intrinsic": measures["u_intrinsic"],
        "k_darcy": measures["k_darcy"], "k_extrapolated": summary["k_extrapolated"],
        "k_extrapolation_error": summary["k_extrapolation_error"],
        "k_rel_error": abs(measures["k_darcy"] - summary["k_extrapolated"])
        / summary["k_extrapolated"],
        "k_navier_stokes": measures["k_navier_stokes"], "k_navier_stokes_rel_diff": k_ns_diff,
        "picard_iterations": measures["picard_iterations"],
        "wall_s": measures["wall_s"], "mesh_s": measures["mesh_s"],
        "assembly_s": measures["assembly_s"], "solve_s": measures["solve_s"],
        "navier_stokes_s": measures["navier_stokes_s"],
        "observed_order": summary["observed_order"], "chosen_level": chosen,
        "porosity_mesh": measures["porosity_mesh"],
        "force_balance_rel": measures["force_balance_rel"],
        "ladder_wall_s": sum(lv["wall_s"] for lv in summary["levels"]),
    },
}
io.write_dataframe(smk.output.convergence, pd.DataFrame(summary["levels"]))
io.write_dataframe(smk.output.profiles, pd.DataFrame(
    {"y": profile["y"], "u_mid": profile["mid"], "u_outlet": profile["outlet"]}))
io.write_json(smk.output.record, record)
