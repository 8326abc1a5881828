"""``python -m porescale.add_sample IMAGE --pixel-size M [...]``: check an image as a sample
(porescale.samples: the configuration's schema, then every check that comes before a solve)
and add its entry to config/samples.yaml; prints the sample's name. This is what
``bash workflow/run.sh sample`` runs before it builds the sample's target."""

import argparse
import math
import re
import sys
from pathlib import Path

from . import config as study_config
from .samples import PERIODICITY, SampleError, add_entry, build, entry_settings, prepare_image

PROJECT_ROOT = Path(__file__).resolve().parent.parent


def default_resolution(shape, wanted):
    """The SPH resolution nearest ``wanted`` that gives whole lattice rows for a field of
    ``shape`` (rows, columns)."""
    rows, cols = shape
    step = cols // math.gcd(rows, cols)
    return max(step, int(round(wanted / step)) * step)


def parse(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("image", help="image file (.png, .tif, .vtk, .npy; a raw image needs "
                                      "a config entry with its shape)")
    parser.add_argument("--pixel-size", type=float, required=True, help="pixel size [m]")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--porosity", type=float, help="threshold a grayscale image at this "
                                                      "pore fraction [1]")
    group.add_argument("--threshold", type=float, help="gray value separating solid and pore")
    parser.add_argument("--solid", choices=("bright", "dark"), default="bright",
                        help="which phase is solid (default bright)")
    parser.add_argument("--name", help="sample name (default: from the file name)")
    parser.add_argument("--resolution", type=int, help="SPH particles across the flow "
                                                       "direction (default: about "
                                                       "sample_defaults.sph_resolutions)")
    parser.add_argument("--flow-direction", choices=("x", "y"), default="x")
    parser.add_argument("--periodicity", choices=PERIODICITY, default="mirror")
    parser.add_argument("--config", default=str(PROJECT_ROOT / "config" / "samples.yaml"),
                        help="YAML file the entry is added to (default config/samples.yaml)")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse(argv)
    name = args.name or re.sub(r"[^a-z0-9_]", "_", Path(args.image).stem.lower())
    if not name[:1].isalpha():
        name = "sample_" + name
    entry = {"name": name, "image": args.image, "pixel_size": args.pixel_size,
             "solid": args.solid, "flow_direction": args.flow_direction,
             "periodicity": args.periodicity}
    if args.porosity is not None:
        entry["porosity"] = args.porosity
    if args.threshold is not None:
        entry["threshold"] = args.threshold
    if args.resolution:
        entry["sph_resolutions"] = [args.resolution]
    try:
        base = study_config.load(PROJECT_ROOT / "config" / "config.yaml")
        defaults = base["sample_defaults"]
        # the schema first, so that a bad option is named as a key before any image is read
        study_config.validate(dict(base, samples=[entry]), semantic=False)
        if "sph_resolutions" not in entry:
            field, _, _, _ = prepare_image(entry_settings(entry, defaults))
            entry["sph_resolutions"] = [default_resolution(field.shape,
                                                           defaults["sph_resolutions"][0])]
        study_config.validate(dict(base, samples=[entry]))
        build(entry_settings(entry, defaults), base["media"]["fem"])
        add_entry(args.config, entry)
    except (SampleError, study_config.ConfigError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
