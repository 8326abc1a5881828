"""A user's own sample (porescale.samples): images in every format, the shapes entry, the
periodicity treatments, every refusal by its message, and the study's two media as entries."""

import copy
import hashlib
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from femref.cells import richardson
from femref.media import raster_ladder, solve_medium
from porescale import config as study_config
from porescale import add_sample, media, samples
from porescale.geometry import Circle, PeriodicCell

ROOT = Path(__file__).resolve().parents[1]
BEREA = ROOT / ".." / "shared" / "data" / "berea" / "berea_400x400x1.vtk"
CELL = 1.0e-3
# three discs of a periodic packing [m]: (cx, cy, r); one crosses the cell's top-right edge
DISCS = [(0.25e-3, 0.3e-3, 0.15e-3), (0.7e-3, 0.65e-3, 0.18e-3), (0.8e-3, 0.12e-3, 0.1e-3)]
# the coarse FEM mesh of config/test.yaml's media (a unit test solves in seconds)
COARSE_FEM = {"size": 5.0e-5, "surface_size": 2.5e-5, "surface_distance": 5.0e-5,
              "corner_size": 5.0e-6, "refinement": 1.5}
FLUID = {"density": 1000.0, "kinematic_viscosity": 1.0e-6}


@pytest.fixture(scope="module")
def cfg():
    return study_config.load(ROOT / "config" / "config.yaml")


def disc_solid(n):
    """The discs at the pixel centres (i, j) * L / n of an image cell, periodic."""
    px = CELL / n
    X, Y = np.meshgrid(np.arange(n) * px, np.arange(n) * px)
    solid = np.zeros((n, n), bool)
    for cx, cy, r in DISCS:
        for sx in (-CELL, 0.0, CELL):
            for sy in (-CELL, 0.0, CELL):
                solid |= np.hypot(X - cx - sx, Y - cy - sy) < r
    return solid


def write_png(path, solid):
    """A black-and-white PNG, solid white, rows top first as image files have them."""
    Image.fromarray(np.flipud(np.where(solid, 255, 0).astype(np.uint8))).save(path)
    return path


def entry(defaults, **keys):
    return samples.entry_settings({"name": "sample", **keys}, defaults)


def disc_shapes(defaults, **keys):
    return entry(defaults, cell=[CELL, CELL], shapes=[{"circle": list(d)} for d in DISCS],
                 **keys)


def test_an_image_of_known_discs_is_their_staircase_and_its_smooth_reading_gives_their_k(
        cfg, tmp_path):
    d = cfg["sample_defaults"]
    shapes = samples.shapes_cell(disc_shapes(d))
    k_exact = solve_medium(shapes, COARSE_FEM, FLUID, 2)["k_darcy"]
    errors = {}
    for n in (32, 64):
        png = write_png(tmp_path / f"discs{n}.png", disc_solid(n))
        e = entry(d, image=str(png), pixel_size=CELL / n, periodicity="periodic",
                  sph_resolutions=[n])
        cells, record = samples.build(e, COARSE_FEM)
        # the staircase is the discs' own: each pixel solid where a disc covers its centre
        pixels = cells[("pixels", n)]
        px = CELL / n
        X, Y = np.meshgrid(np.arange(n) * px, np.arange(n) * px)
        assert np.array_equal(pixels.solid, shapes.solid_mask(X, Y))
        assert record["edge_mismatch"]["x"] < 2.0
        # the SPH lattice sees the smooth reading: the same porosity, a few pixels changed
        # at the corners of the staircase
        assert cells[n].porosity == pytest.approx(pixels.porosity, abs=1.0 / n**2)
        assert np.count_nonzero(cells[n].solid != pixels.solid) <= 0.1 * pixels.solid.sum()
        k = solve_medium(pixels.as_periodic_cell(), COARSE_FEM, FLUID, 2,
                         spacing=px)["k_darcy"]
        errors[n] = k / k_exact - 1.0
        # the staircase's stated error: each wall within half a pixel of the true one, so
        # a throat of width w is known to +-px, and k (~ w^3 in a slit) to 3 px / w
        assert abs(errors[n]) <= 3.0 * px / record["throat_width"]
        if n == 32:
            smooth_cells, smooth_record = cells, record
    # and it is first order in the pixel size (measured 0.55 from 48 to 96 pixels, D53)
    assert 0.35 <= errors[64] / errors[32] <= 0.75
    assert errors[32] < 0.0      # the staircase's roughness lowers k
    # the smooth reading (the FEM's reference, as SPH smooths over the pixel corners) on
    # rasters 32 / 64 / 128, extrapolated: -1.85% (estimate 1.84%) where the staircase is
    # -12.8% (D53)
    assert smooth_record["fem_rasters"] == [32, 64, 128]
    smooth = raster_ladder([(smooth_cells[m].as_periodic_cell(), CELL / m, m)
                            for m in smooth_record["fem_rasters"]], COARSE_FEM, FLUID, 2)
    assert abs(smooth["k_darcy"] / k_exact - 1.0) <= 0.03 <= 0.25 * abs(errors[32])


def test_every_image_format_reads_the_same_array(cfg, tmp_path):
    solid = disc_solid(24)
    values = solid.astype(np.uint8)
    write_png(tmp_path / "a.png", solid)
    Image.fromarray(np.flipud(values * 200)).save(tmp_path / "a.tif")
    np.save(tmp_path / "a.npy", values)
    values.tofile(tmp_path / "a.raw")
    lines = ["# vtk DataFile Version 3.0", "x", "ASCII", "DATASET STRUCTURED_POINTS",
             "DIMENSIONS 24 24 1", "SPACING 1 1 1", "ORIGIN 0 0 0", "POINT_DATA 576",
             "SCALARS s int", "LOOKUP_TABLE default"] + [str(v) for v in values.ravel()]
    (tmp_path / "a.vtk").write_text("\n".join(lines) + "\n")
    d = cfg["sample_defaults"]
    for name in ("a.png", "a.tif", "a.npy", "a.raw", "a.vtk"):
        e = entry(d, image=str(tmp_path / name), pixel_size=CELL / 24,
                  raw={"shape": [24, 24], "dtype": "uint8"})
        _, _, _, record = samples.prepare_image(e)
        assert np.array_equal(record["staircase"][:24, :24], solid), name
    # a window without a size runs to the image's end
    e = entry(d, image=str(tmp_path / "a.npy"), pixel_size=CELL / 24,
              window={"origin": [4, 6]}, periodicity="wrap")
    _, _, _, record = samples.prepare_image(e)
    assert np.array_equal(record["staircase"], solid[6:, 4:])


def test_a_sample_that_is_not_periodic_is_mirrored_or_refused_with_its_mismatch(cfg, tmp_path):
    # a window cut from a larger packing: its opposite edges do not meet
    big = disc_solid(64)
    window = big[:, 10:50]
    png = write_png(tmp_path / "cut.png", window)
    d = cfg["sample_defaults"]
    with pytest.raises(samples.SampleError, match=r"periodicity = 'periodic': the opposite "
                       r"edges of the window differ [0-9.]+ \(x\).*edge_mismatch_limit = 2.0"):
        samples.prepare_image(entry(d, image=str(png), pixel_size=CELL / 64,
                                    periodicity="periodic"))
    e = entry(d, image=str(png), pixel_size=CELL / 64, periodicity="mirror",
              sph_resolutions=[40])
    cells, record = samples.build(e, COARSE_FEM)
    assert cells[("pixels", 80)].solid.shape == (128, 80)   # 2 x the window's rows, columns
    solid = cells[40].solid                                  # the SPH lattice at half of it
    assert solid.shape == (64, 40)
    staircase = cells[("pixels", 80)].solid
    assert np.array_equal(staircase, staircase[:, ::-1])
    assert np.array_equal(staircase, staircase[::-1, :])
    # resampled, mirror pairs may differ by rounding where they meet the threshold
    assert np.count_nonzero(solid != solid[:, ::-1]) <= 4
    assert np.count_nonzero(solid != solid[::-1, :]) <= 4
    assert np.array_equal(cells[("pixels", 80)].solid[:64, :40], window)
    assert samples.edge_mismatch(staircase) == {"x": 0.0, "y": 0.0}
    assert record["porosity"] == pytest.approx(1.0 - window.mean())
    assert record["edge_mismatch"]["x"] > 2.0    # what the window itself measured


def test_the_flow_direction_turns_the_sample(cfg, tmp_path):
    d = cfg["sample_defaults"]
    png = write_png(tmp_path / "d.png", disc_solid(32))
    along_x = samples.build(entry(d, image=str(png), pixel_size=CELL / 32,
                                  sph_resolutions=[32], periodicity="wrap"), COARSE_FEM)[0][32]
    along_y = samples.build(entry(d, image=str(png), pixel_size=CELL / 32, flow_direction="y",
                                  sph_resolutions=[32], periodicity="wrap"), COARSE_FEM)[0][32]
    assert np.array_equal(along_y.solid, along_x.solid.T)
    x = samples.lattice_solid(samples.shapes_cell(disc_shapes(d)), 32)
    y = samples.lattice_solid(samples.shapes_cell(disc_shapes(d, flow_direction="y")), 32)
    assert np.array_equal(y, x.T)


def test_cells_survive_their_file(cfg, tmp_path):
    d = cfg["sample_defaults"]
    png = write_png(tmp_path / "d.png", disc_solid(32))
    cells, _ = samples.build(entry(d, image=str(png), pixel_size=CELL / 32,
                                   sph_resolutions=[32, 64], periodicity="wrap"), COARSE_FEM)
    samples.save_cells(tmp_path / "cells.npz", cells)
    assert set(cells) == {32, 64, 128, ("pixels", 32)}
    for n, cell in cells.items():
        back = samples.load_cell(tmp_path / "cells.npz", n)
        assert np.array_equal(back.solid, cell.solid) and back.pixel_size == cell.pixel_size
    shapes = {32: samples.shapes_cell(disc_shapes(d))}
    samples.save_cells(tmp_path / "shapes.npz", shapes)
    assert samples.load_cell(tmp_path / "shapes.npz", 32) == shapes[32]


# --- refusals, each by its message ---------------------------------------------------------

def test_every_bad_input_is_refused_naming_key_value_and_remedy(cfg, tmp_path):
    d = cfg["sample_defaults"]
    png = write_png(tmp_path / "d.png", disc_solid(32))
    gray = tmp_path / "gray.png"
    Image.fromarray((np.arange(32 * 32).reshape(32, 32) % 251).astype(np.uint8)).save(gray)
    (tmp_path / "broken.png").write_bytes(b"not an image")
    wide = write_png(tmp_path / "wide.png", disc_solid(32)[:24])
    cases = [
        (dict(image="missing.png", pixel_size=1e-5),
         r"samples.sample.image = 'missing.png': the file .* does not exist"),
        (dict(image=str(tmp_path / "broken.png"), pixel_size=1e-5),
         r"samples.sample.image = .* does not parse as a png image"),
        (dict(image=str(gray), pixel_size=1e-5),
         r"a grayscale image \(251 distinct values.*needs samples.sample.threshold .* or "
         r"samples.sample.porosity"),
        (dict(image=str(png), pixel_size=1e-5, labels={"solid": 7, "pore": 0}),
         r"samples.sample.labels: solid = 7 not found in the image; its values are 0, 255"),
        (dict(image=str(png), pixel_size=1e-5, porosity=0.6),
         r"samples.sample.porosity = 0.6 is not allowed on a segmented image without "
         r"smoothing.*smoothing_sigma > 0"),
        (dict(image=str(wide), pixel_size=CELL / 32, sph_resolutions=[21], periodicity="wrap"),
         r"samples.sample.sph_resolutions: resolution 21 gives 15.75 lattice rows for a cell "
         r"of 32 x 24 image pixels; allowed: multiples of 4"),
        (dict(image=str(png), pixel_size=1e-5, labels={"solid": 0, "pore": 0}),
         r"samples.sample.labels: solid = pore = 0 is not allowed"),
        (dict(image=str(gray), pixel_size=CELL / 32, threshold=300, periodicity="wrap",
              sph_resolutions=[32]),
         r"samples.sample.threshold: at resolution 32 .*no solid pixel; allowed: a threshold "
         r"that leaves both"),
        (dict(image=str(tmp_path / "d.png"), format="raw", pixel_size=1e-5,
              raw={"shape": [10, 10]}),
         r"values of dtype uint8 for samples.sample.raw.shape = \[10, 10\] \(expected 100\)"),
    ]
    for keys, message in cases:
        with pytest.raises(samples.SampleError, match=message):
            samples.build(entry(d, **keys), COARSE_FEM)


def test_a_sample_without_a_connected_pore_space_is_refused(cfg, tmp_path):
    solid = np.zeros((32, 32), bool)
    solid[:, 10:14] = True                      # a wall across the flow
    png = write_png(tmp_path / "wall.png", solid)
    e = entry(cfg["sample_defaults"], image=str(png), pixel_size=CELL / 32,
              sph_resolutions=[32], periodicity="wrap")
    with pytest.raises(samples.SampleError, match=r"the pore space does not percolate in the "
                       r"flow direction x at resolution 32 .*Choose another window, flow "
                       r"direction"):
        samples.build(e, COARSE_FEM)
    # along the wall it flows
    samples.build(dict(e, flow_direction="y"), COARSE_FEM)


def test_a_throat_too_narrow_names_the_resolution_that_resolves_it(cfg):
    e = disc_shapes(cfg["sample_defaults"], sph_resolutions=[16], min_throat_spacings=8.0)
    with pytest.raises(samples.SampleError, match=r"the narrowest throat is [0-9.]+ lattice "
                       r"spacings at resolution 16; allowed: at least "
                       r"samples.sample.min_throat_spacings = 8.0. A resolution of about "
                       r"(\d+) would resolve it") as err:
        samples.build(e, COARSE_FEM)
    need = int(err.value.args[0].rsplit("about ", 1)[1].split()[0])
    samples.build(dict(e, sph_resolutions=[need + need % 2]), COARSE_FEM)


def test_a_sample_too_large_for_this_machine_is_refused_before_any_solve(cfg, tmp_path):
    e = disc_shapes(cfg["sample_defaults"], sph_resolutions=[64])
    cells = {64: samples.shapes_cell(e)}
    with pytest.raises(samples.SampleError, match=r"the finest SPH resolution needs about "
                       r"[0-9]+ MB, more than the 100 MB this machine allows.*lower "
                       r"samples.sample.sph_resolutions"):
        samples.check_geometry(cells, e, COARSE_FEM, memory_limit_mb=100.0)
    # an FEM ladder past what the direct solver factors: rasters 128 / 256 / 512 of a 1 mm
    # cell (SuperLU ran out at 4.3 million DOFs, D53)
    png = write_png(tmp_path / "d.png", disc_solid(32))
    e = entry(cfg["sample_defaults"], image=str(png), pixel_size=CELL / 32,
              periodicity="wrap", sph_resolutions=[128])
    with pytest.raises(samples.SampleError, match=r"the FEM's finest level needs about "
                       r"4.4e\+06 DOFs .*max_fem_dofs = 1.2e\+06.*lower the first of "
                       r"samples.sample.sph_resolutions, or cut"):
        samples.build(e, COARSE_FEM)
    samples.build(dict(e, sph_resolutions=[64]), COARSE_FEM)
    # the model against the study's measurements (tests/data/study_benchmarks.csv): the Berea
    # model's SPH job at 64 / 128 across peaked at 545 / 1,328 MB, its FEM ladder (finest
    # raster 256) at 2,525 MB, the random medium's SPH at 270 / 288 MB
    model = cfg["sample_defaults"]["memory"]
    berea = samples.memory_estimate("image", 128**2, (CELL / (0.5 * CELL / 256)) ** 2, model)
    assert 1328 <= berea["sph_mb"] <= 1.3 * 1328 and 2525 <= berea["fem_mb"] <= 1.3 * 2525
    assert 270 <= samples.memory_estimate("shapes", 64**2, 0, model)["sph_mb"] <= 1.3 * 288


def test_a_body_force_above_the_reynolds_limit_is_refused_with_the_force_that_meets_it(cfg):
    e = disc_shapes(cfg["sample_defaults"], body_forces=[0.2, 50.0])
    k, porosity, throat, nu = 5.5e-9, 0.8, 2.4e-4, 1e-6
    with pytest.raises(samples.SampleError, match=r"body_forces: 50 N/kg give a pore Reynolds "
                       r"number up to [0-9.]+; allowed: at most samples.sample.reynolds_limit "
                       r"= 10.0, i.e. body forces up to ([0-9.]+) N/kg") as err:
        samples.reynolds_check(e, k, porosity, throat, nu)
    allowed = float(err.value.args[0].rsplit("up to ", 1)[1].split()[0])
    numbers = samples.reynolds_check(dict(e, body_forces=[allowed]), k, porosity, throat, nu)
    assert numbers[0] == pytest.approx(10.0, rel=1e-3)


def test_the_configuration_refuses_duplicate_names_and_bad_entries(cfg, tmp_path):
    bad = copy.deepcopy(cfg)
    one = {"name": "discs", "cell": [CELL, CELL], "shapes": [{"circle": [5e-4, 5e-4, 2e-4]}]}
    bad["samples"] = [one, dict(one)]
    with pytest.raises(study_config.ConfigError, match=r"samples.1.name = 'discs' is not "
                       r"allowed: another entry has that name"):
        study_config.validate(bad)
    bad["samples"] = [dict(one, name="Discs")]
    with pytest.raises(study_config.ConfigError, match=r"samples.0.name = 'Discs' is not "
                       r"allowed"):
        study_config.validate(bad)
    bad["samples"] = [{"name": "x", "image": "nowhere.png", "pixel_size": 1e-5}]
    with pytest.raises(study_config.ConfigError, match=r"samples.x.image = 'nowhere.png'"):
        study_config.validate(bad)
    bad["samples"] = [{"name": "x", "image": "a.png"}]
    with pytest.raises(study_config.ConfigError, match=r"'pixel_size' is a dependency of "
                       r"'image'"):
        study_config.validate(bad)
    bad["samples"] = [dict(one, body_forces=[0.2, 0.2000001])]
    with pytest.raises(study_config.ConfigError, match=r"samples.discs.body_forces = \[0.2, "
                       r"0.2000001\] is not allowed; allowed: distinct values of at most 6"):
        study_config.validate(bad)
    good = copy.deepcopy(cfg)
    good["samples"] = [one]
    assert study_config.validate(good)


def test_the_command_line_writes_an_entry_and_refuses_a_second_of_that_name(tmp_path, capsys):
    png = write_png(tmp_path / "My Rock.png", disc_solid(32))
    target = tmp_path / "samples.yaml"
    argv = [str(png), "--pixel-size", str(CELL / 32), "--periodicity", "wrap",
            "--config", str(target)]
    assert add_sample.main(argv) == 0
    assert capsys.readouterr().out.strip() == "my_rock"
    written = yaml.safe_load(target.read_text())["samples"]
    # the resolution: sample_defaults' 64 (whole rows for a square image)
    assert written == [{"name": "my_rock", "image": str(png), "pixel_size": CELL / 32,
                        "solid": "bright", "flow_direction": "x", "periodicity": "wrap",
                        "sph_resolutions": [64]}]
    assert add_sample.main(argv) == 2
    assert "an entry named 'my_rock' is already in" in capsys.readouterr().err
    gray = tmp_path / "gray.png"
    Image.fromarray((np.arange(32 * 32).reshape(32, 32) % 251).astype(np.uint8)).save(gray)
    refused = [
        ([str(gray), "--pixel-size", "1e-5"], "needs samples.gray.threshold"),
        ([str(gray), "--pixel-size", "1e-5", "--porosity", "1.5"],
         "samples.0.porosity = 1.5 is not allowed"),
        ([str(png), "--pixel-size", "-1", "--name", "other"],
         "samples.0.pixel_size = -1.0 is not allowed"),
        ([str(png), "--pixel-size", "1e-5", "--name", "Bad-Name"],
         "samples.0.name = 'Bad-Name' is not allowed"),
        # every check before a solve runs before the entry is written
        ([str(png), "--pixel-size", str(CELL / 32), "--name", "fine", "--resolution", "256"],
         "max_fem_dofs"),
    ]
    for args, message in refused:
        assert add_sample.main(args + ["--config", str(target)]) == 2
        assert message in capsys.readouterr().err, message
    assert [e["name"] for e in yaml.safe_load(target.read_text())["samples"]] == ["my_rock"]
    assert add_sample.default_resolution((24, 32), 64) == 64
    assert add_sample.default_resolution((24, 36), 64) == 63      # whole rows: multiples of 3


# --- the study's media as entries ----------------------------------------------------------

@pytest.mark.skipif(not BEREA.is_file(), reason="shared Berea data not present")
def test_the_berea_model_is_an_image_entry_with_its_numbers(cfg):
    med, b = cfg["media"], cfg["media"]["berea"]
    n_window = round(med["cell_size"] / b["voxel_size"])
    # written as a user would write it in samples:
    user = entry(cfg["sample_defaults"], image="../shared/data/berea/berea_400x400x1.vtk",
                 pixel_size=b["voxel_size"],
                 window={"origin": b["window_origin"], "size": [n_window, n_window]},
                 labels={"solid": 1, "pore": 0}, porosity=med["porosity"],
                 smoothing_sigma=b["smoothing_sigma"], periodicity="wrap",
                 sph_resolutions=[64], min_throat_spacings=med["min_throat_spacings"])
    cells, record = samples.build(user, med["fem"], root=ROOT)
    study, stages = media.berea_model(ROOT / b["image"], b["voxel_size"], b["window_origin"],
                                      med["cell_size"], b["smoothing_sigma"], med["porosity"],
                                      64, med["min_throat_spacings"])
    for n, fine in zip(record["fem_rasters"], (64, 128, 256)):
        assert n == fine
    assert np.array_equal(cells[64].solid, study.solid)
    # the study stretches its 187-pixel window to cell_size; the entry keeps the window's size
    assert study.pixel_size == med["cell_size"] / 64
    # the random medium's grain size comes from this chord (results/media/berea/geometry.json)
    assert stages["mean_chord"] == pytest.approx(2.56664691943128e-4, rel=1e-12)
    assert cells[64].pixel_size == pytest.approx(n_window * b["voxel_size"] / 64, rel=1e-12)
    # the study's numbers (results/summary.json media.berea.porosity, and the raster itself)
    assert cells[64].porosity == 0.576904296875
    digest = hashlib.sha256(np.packbits(cells[64].solid).tobytes()).hexdigest()[:16]
    assert digest == "c4ac8f367330aaa6"
    assert int(cells[256].solid.sum()) == 27722
    # and its FEM ladder's extrapolation, from the study's k on those rasters, is the study's
    order, k, error = richardson([5.107807587492375e-10, 5.474899650229289e-10,
                                  5.651086890657251e-10], 2.0)
    assert order == pytest.approx(1.059032473515876)
    assert k == pytest.approx(5.813691183802782e-10, rel=1e-12)
    assert error == pytest.approx(1.626042931455312e-11, rel=1e-9)


def test_the_random_medium_is_a_shapes_entry_with_its_numbers(cfg):
    med = cfg["media"]
    dx = med["cell_size"] / 64
    # the study's target diameter (4/pi x the Berea model's mean solid chord) and seed
    study, info = media.random_cylinders(3.267956355192591e-4, med["porosity"],
                                         med["cell_size"], med["random"]["min_gap_spacings"] * dx,
                                         med["random"]["seed"], 64, med["min_throat_spacings"])
    assert info["discs"] == 5 and info["diameter"] == pytest.approx(3.282012575914278e-4)
    e = entry(cfg["sample_defaults"], cell=[study.lx, study.ly],
              shapes=[{"circle": [c.cx, c.cy, c.radius]} for c in study.solids],
              sph_resolutions=[64])
    cells, record = samples.build(e, med["fem"])
    assert isinstance(cells[64], PeriodicCell)
    assert all(isinstance(c, Circle) for c in cells[64].solids)
    assert cells[64].solids == study.solids and record["porosity"] == study.porosity
    assert np.array_equal(samples.lattice_solid(cells[64], 64), info["raster"])


def test_the_comparison_fits_darcy_and_sets_sph_against_both_fem_references():
    geometry = {"kind": "shapes", "porosity": 0.8, "percolates": True, "flow_direction": "x",
                "throat_spacings": {"32": 7.0, "64": 14.0}, "sph_resolutions": [32, 64]}
    nu = 1e-6
    fem = {"k_darcy": 5.0e-9, "k_extrapolation_error": 5.0e-12, "dofs": 1000,
           "k_ladder": [4.9e-9, 4.99e-9, 5.0e-9], "ladder": [1, 2, 3], "observed_order": 2.0,
           "wall_s": 3.0, "reynolds": [0.3, 0.6], "asymptotic": True,
           "navier_stokes": [{"body_force": 0.2, "k_ratio": 0.999},
                             {"body_force": 0.4, "k_ratio": 0.996}]}

    def run(n, b, k):
        return {"resolution": n, "body_force": b, "u_superficial": k * b / nu, "k_darcy": k,
                "standard_error": 1e-3, "steps": 100, "wall_s": 1.0}

    runs = [run(32, 0.2, 5.1e-9), run(32, 0.4, 5.08e-9), run(64, 0.2, 5.02e-9)]
    rec = samples.comparison(geometry, fem, runs, nu)
    # U = slope b + intercept through (0.2, 1.02e-3) and (0.4, 2.032e-3): slope 5.06e-3
    assert rec["sph"]["k_darcy"] == pytest.approx(5.06e-9)
    assert rec["k_rel_diff"] == pytest.approx(0.012)
    assert rec["k_rel_diff_navier_stokes"] == pytest.approx([5.1 / 4.995 - 1, 5.08 / 4.98 - 1])
    assert [c["resolution"] for c in rec["resolution_check"]] == [32, 64]
    assert rec["resolution_check"][1]["k_rel_diff"] == pytest.approx(0.004)
    assert rec["extrapolation_rel_error"] == pytest.approx(1e-3)
