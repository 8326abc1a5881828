"""The study's two porous media as their jobs build them from the media section of the
configuration (porescale.media): the Berea model with its finer FEM rasters, and the random
cylinder medium of the Berea grain scale; each with its log lines and its geometry record.
Lengths in m."""

import contextlib
import sys

import numpy as np

from .media import MediumError, berea_model, grain_diameter_from_chord, random_cylinders


@contextlib.contextmanager
def exit_on_medium_error(log):
    """A job's block in which a medium the configuration cannot make (MediumError) ends the
    job: the reason in its log, exit status 1."""
    try:
        yield
    except MediumError as err:
        log.error("%s", err)
        sys.exit(1)


def berea_medium(image, berea, cell_size, porosity, resolution, min_throat_spacings, log):
    """The Berea model on the SPH raster (media.berea, media.cell_size, media.porosity,
    media.resolution, media.min_throat_spacings) and the same smoothed field on the finer
    rasters media.berea.fem_rasters, for the FEM's geometry ladder only (no throat
    requirement: no SPH runs on them). Returns (cell, berea_model's statistics, finer cells,
    geometry record)."""
    cell, st = berea_model(image, berea["voxel_size"], berea["window_origin"], cell_size,
                           berea["smoothing_sigma"], porosity, resolution, min_throat_spacings)
    log.info("berea: section porosity %.4f, window %d px porosity %.4f; smoothed (sigma %.3g "
             "m), threshold %.4f -> porosity %.4f at %d x %d; narrowest throat %.2f spacings; "
             "mean solid chord %.4g m; %d diagonal contacts closed", st["section_porosity"],
             st["window_pixels"], st["window_porosity"], berea["smoothing_sigma"],
             st["threshold"], st["porosity"], resolution, resolution, st["throat_spacings"],
             st["mean_chord"], st["diagonals_closed"])
    finer = []
    for raster in berea["fem_rasters"]:
        fine, fine_st = berea_model(image, berea["voxel_size"], berea["window_origin"],
                                    cell_size, berea["smoothing_sigma"], porosity, raster, 0.0)
        log.info("berea raster %d: porosity %.5f, throat %.2f pixels", raster, fine.porosity,
                 fine_st["throat_spacings"])
        finer.append(fine)
    record = {
        "medium": "berea", "porosity": cell.porosity, "percolates": True,
        "resolution": resolution, "pixel_size": cell.pixel_size,
        "section_porosity": st["section_porosity"], "window_porosity": st["window_porosity"],
        "window_pixels": st["window_pixels"], "threshold": st["threshold"],
        "throat_spacings": st["throat_spacings"], "mean_chord": st["mean_chord"],
        "diagonals_closed": st["diagonals_closed"],
        "smoothing_sigma": berea["smoothing_sigma"],
        "window_origin": list(berea["window_origin"]), "image": str(image),
        "solid_pixels": int(np.count_nonzero(cell.solid)),
    }
    return cell, st, finer, record


def random_medium(berea_record, random, cell_size, porosity, resolution, min_throat_spacings,
                  log):
    """The random cylinder medium (media.random and the media settings of
    :func:`berea_medium`); its grain diameter is 4/pi x the Berea model's mean solid chord
    (from its ``berea_record``) where media.random.diameter is ``from_berea``. Returns (cell,
    random_cylinders' information, geometry record)."""
    if random["diameter"] == "from_berea":
        target = grain_diameter_from_chord(berea_record["mean_chord"])
        log.info("target diameter 4/pi x Berea mean solid chord %.4g m = %.4g m",
                 berea_record["mean_chord"], target)
    else:
        target = float(random["diameter"])
    dx = cell_size / resolution
    cell, info = random_cylinders(target, porosity, cell_size, random["min_gap_spacings"] * dx,
                                  random["seed"], resolution, min_throat_spacings)
    log.info("random: %d discs of diameter %.4g m (target %.4g m), porosity %.4f (lattice "
             "%.4f), narrowest gap %.4g m = %.2f dx, lattice throat %.2f dx; seed %d, %d "
             "attempts, %d restarts", info["discs"], info["diameter"], target, cell.porosity,
             info["lattice_porosity"], info["narrowest_gap"], info["narrowest_gap"] / dx,
             info["throat_spacings"], random["seed"], info["attempts"], info["restarts"])
    record = {
        "medium": "random", "porosity": cell.porosity, "percolates": True,
        "lattice_porosity": info["lattice_porosity"], "resolution": resolution,
        "cylinder_diameter": info["diameter"], "target_diameter": target,
        "discs": info["discs"], "seed": random["seed"], "narrowest_gap": info["narrowest_gap"],
        "throat_spacings": info["throat_spacings"], "attempts": info["attempts"],
        "restarts": info["restarts"], "centres": info["centres"].tolist(),
    }
    return cell, info, record


def run_sph(cell, resolution, body_force, params, threads, outputs, log):
    """One SPH job on a porous cell: the scene at ``resolution`` particles across x and
    ``body_force`` [N/kg], run to its steady test and averaged (porescale.averaging); writes
    the history, the final particles and, last, the record (the job's mark of completion).
    ``params``: the rule's fluid, sph, scheme_name, run_control, averaging; ``outputs``: its
    record, history and particles paths. A diverging or never steady run ends the job with
    its reason and writes nothing."""
    import os

    import pandas as pd

    from sphcore.porous import porous_cell
    from sphcore.simulation import Control, NotSteady, Scheme, SimulationDiverged, jit_warmup

    from . import io
    from .averaging import porous_flow

    scheme = Scheme.from_config(params.fluid, params.sph)
    compile_s = jit_warmup(scheme, scenes=("cell",))
    log.info("JIT compile / cache load: %.2f s; %d threads", compile_s, threads)
    scene = porous_cell(cell, resolution, body_force, scheme.viscosity,
                        scheme.smoothing_length_ratio)
    log.info("%s at b = %g N/kg: %d fluid + %d solid particles, lattice porosity %.5f "
             "(geometry %.5f)", cell.name, body_force, scene.n_fluid, scene.n_solid,
             scene.extra["lattice_porosity"], cell.porosity)
    try:
        record, _, final, history = porous_flow(scene, cell, scheme,
                                                Control.from_config(params.run_control),
                                                profile_points=3, profile_snapshots=1,
                                                log=log, **params.averaging)
    except (SimulationDiverged, NotSteady) as err:
        log.error("%s", err)
        sys.exit(1)
    record.update(medium=cell.name, porosity=cell.porosity, body_force=body_force,
                  scheme_name=params.scheme_name, compile_s=compile_s, threads=threads)
    io.write_dataframe(outputs.history, pd.DataFrame(history))
    tmp = outputs.particles + ".part.npz"
    np.savez_compressed(tmp, positions=final.positions, velocities=final.velocities,
                        solid_positions=scene.solid_positions, spacing=scene.spacing)
    os.replace(tmp, outputs.particles)
    io.write_json(outputs.record, record)
    return record
