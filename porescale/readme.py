"""The README's headline-results table, written from ``results/summary.json``.

Every number in the table is read from the summary (its contract: ../shared/SUMMARY.md, SI
units); a value the summary does not hold is written as "not in summary.json", never
guessed or carried over from an earlier run. The table sits in README.md between the lines
``<!-- results:start -->`` and ``<!-- results:end -->``; everything else in the README is
left as it is.

    .venv/bin/python -m porescale.readme              # rewrite the block from the summary
    .venv/bin/python -m porescale.readme --check      # exit 1 if the block is out of date
    .venv/bin/python -m porescale.readme --print      # print the block, write nothing
"""

import argparse
import datetime
import sys
from pathlib import Path

from . import io

START = "<!-- results:start -->"
END = "<!-- results:end -->"
MISSING = "not in summary.json"
COMMAND = ".venv/bin/python -m porescale.readme"
SUMMARY_PATH = Path("results") / "summary.json"
README_PATH = Path("README.md")
SECONDS_PER_MINUTE = 60.0
PERCENT = 100.0

# (summary key, label) of the channel runs the contract names; the regular cells, media
# and samples are listed as the summary holds them, under these labels where one is known
CHANNELS = (("poiseuille", "Poiseuille channel, study scheme"),
            ("couette", "Couette channel, study scheme"),
            ("poiseuille_paper", "Poiseuille channel, paper's scheme"),
            ("couette_paper", "Couette channel, paper's scheme"))
LABELS = {"cells": {"square": "square cell", "cylinder": "cylinder cell"},
          "media": {"berea": "Berea model", "random": "random medium"},
          "samples": {}}


def lookup(data, *path):
    """The value at ``path`` (keys and list indices) in nested data, or None if absent."""
    for key in path:
        try:
            data = data[key]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def _number(value):
    """True for an int or float that is not a bool."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def percent(fraction, signed=False):
    """A fraction (1 = 100%) as a percentage with three significant digits (trailing
    zeros kept), or MISSING."""
    if not _number(fraction):
        return MISSING
    return f"{PERCENT * fraction:{'+' if signed else ''}#.3g}".rstrip(".") + "%"


def scientific(value, unit=""):
    """A value with four significant digits (trailing zeros kept) and its unit, or
    MISSING."""
    if not _number(value):
        return MISSING
    return f"{value:#.4g}{' ' + unit if unit else ''}"


def across(resolution):
    """'N across' for a lattice resolution [particles across], or an empty string."""
    return f", {resolution} across" if _number(resolution) else ""


def _steady_index(record):
    """Index of the steady-state entry in a validation record's error lists, or None."""
    times = lookup(record, "times")
    if isinstance(times, list) and "steady" in times:
        return times.index("steady")
    return None


def channel_row(summary, key, label):
    """(case, quantity, value) of a channel's steady error against the series solution."""
    record = lookup(summary, "validation", key)
    steady = _steady_index(record)
    l2 = None if steady is None else lookup(record, "l2_rel_error", steady)
    peak = None if steady is None else lookup(record, "max_rel_error", steady)
    return (label + across(lookup(record, "resolution")),
            "steady u_x error against the series solution: L2 / max",
            f"{percent(l2)} / {percent(peak)}")


def cell_row(summary, key, label, section="cells"):
    """(case, quantity, value) of a regular cell (or a sample, ``section`` "samples"): k of
    SPH against the FEM reference."""
    record = lookup(summary, section, key)
    return (label + across(lookup(record, "sph", "resolution")),
            "k SPH vs k FEM [m^2]: difference",
            f"{scientific(lookup(record, 'sph', 'k_darcy'))} vs "
            f"{scientific(lookup(record, 'fem', 'k_darcy'))}: "
            f"{percent(lookup(record, 'k_rel_diff'), signed=True)}")


def medium_row(summary, key, label):
    """(case, quantity, value) of a porous medium: the Darcy fit's k against FEM and the
    paper's k."""
    record = lookup(summary, "media", key)
    r2 = lookup(record, "sph", "r2")
    r2_text = f"{r2:.6f}" if _number(r2) else MISSING
    return (label + across(lookup(record, "sph", "resolution")),
            "k SPH (Darcy fit, R²) vs k FEM [m^2]: difference; paper's k [m^2]",
            f"{scientific(lookup(record, 'sph', 'k_darcy'))} (R² {r2_text}) vs "
            f"{scientific(lookup(record, 'fem', 'k_darcy'))}: "
            f"{percent(lookup(record, 'k_rel_diff'), signed=True)}; paper "
            f"{scientific(lookup(record, 'k_paper'))}")


def study_rows(summary):
    """(case, quantity, value) rows of the run itself: wall time, stages, solver speed."""
    wall = lookup(summary, "study", "wall_s")
    cpus = lookup(summary, "machine", "cpus")
    wall_text = (f"{wall / SECONDS_PER_MINUTE:.1f} min" if _number(wall) else MISSING)
    if _number(wall) and _number(cpus):
        wall_text += f" on {cpus} CPUs"
    stages = lookup(summary, "study", "stages")
    if isinstance(stages, dict) and stages and all(_number(v) for v in stages.values()):
        stage_text = ", ".join(f"{name} {seconds:.0f} s" for name, seconds in stages.items())
    else:
        stage_text = MISSING
    speed = lookup(summary, "study", "speed_benchmark_steps_per_s")
    speed_text = f"{speed:,.0f} steps/s" if _number(speed) else MISSING
    return [("whole study", "wall time, first job start to last job end", wall_text),
            ("whole study", "job wall time per stage", stage_text),
            ("SPH speed", "Poiseuille channel, speed benchmark of the same run", speed_text)]


def section_rows(summary, section, row):
    """The rows ``row(summary, key, label)`` of every entry of a summary section (cells,
    media, samples); one row saying so if a contract section is absent."""
    entries = lookup(summary, section)
    if not isinstance(entries, dict):
        if section == "samples":          # only present when the config has samples
            return []
        return [(section, "the whole section", MISSING)]
    labels = LABELS[section]
    # a section's list-valued entries (cells.square_array_sph) are not single geometries
    return [row(summary, key, labels.get(key, key)) for key, value in entries.items()
            if isinstance(value, dict)]


def headline_rows(summary):
    """Every (case, quantity, value) row of the headline table, in reading order."""
    return ([channel_row(summary, key, label) for key, label in CHANNELS]
            + section_rows(summary, "cells", cell_row)
            + section_rows(summary, "media", medium_row)
            + section_rows(summary, "samples",
                           lambda s, key, label: cell_row(s, key, label, "samples"))
            + study_rows(summary))


def run_line(summary, written=None, source=SUMMARY_PATH):
    """The sentence naming the run the table shows: its date and where its commit is
    recorded (the README carries no commit hash), or that they are missing. ``written``:
    the summary file's modification time (a datetime), named as the file's time, and only
    when the summary holds no date of its own."""
    study = lookup(summary, "study")
    finished = lookup(study, "finished")
    file_time = f" (the file was written on {written:%Y-%m-%d %H:%M})" if written else ""
    if not isinstance(study, dict):
        run = (f"The summary has no `study` key, so the commit and date of its run are "
               f"{MISSING}{file_time}.")
    else:
        date_text = finished if isinstance(finished, str) else MISSING + file_time
        if not isinstance(lookup(study, "commit"), str):
            code = f"its commit is {MISSING}"
        elif lookup(study, "dirty"):
            code = ("with uncommitted changes to the commit that `study.commit` of the summary "
                    "and the report's first screen name")
        else:
            code = "on the commit that `study.commit` of the summary and the report's first "\
                   "screen name"
        run = f"The study run finished {date_text}, {code}."
    return f"{run} From `{source}`; norms and units as in `../shared/SUMMARY.md`."


def render(summary, written=None, source=SUMMARY_PATH):
    """The Markdown the block holds for a summary dict: the run line and the table."""
    lines = [run_line(summary, written, source), "", "| case | quantity | value |",
             "|---|---|---|"]
    lines += [f"| {case} | {quantity} | {value} |"
              for case, quantity, value in headline_rows(summary)]
    return "\n".join(lines)


def render_file(path):
    """The block's Markdown for the summary file at ``path``; a line saying how to make it
    if there is none yet."""
    path = Path(path)
    if not path.exists():
        return (f"No `{path}` yet: after `bash workflow/run.sh reproduce`, `{COMMAND}` "
                f"writes the headline results here.")
    summary = io.read_json(path)
    written = datetime.datetime.fromtimestamp(path.stat().st_mtime)
    return render(summary, written, path)


def replace_block(text, block):
    """``text`` with the lines between the START and END markers replaced by ``block``.

    Raises ValueError if the markers are missing, repeated or out of order."""
    if text.count(START) != 1 or text.count(END) != 1:
        raise ValueError(f"README: the markers {START} and {END} must each appear once; "
                         f"found {text.count(START)} and {text.count(END)}")
    head, rest = text.split(START)
    if END not in rest:
        raise ValueError(f"README: {END} comes before {START}; allowed: start, then end")
    _, tail = rest.split(END)
    return f"{head}{START}\n{block}\n{END}{tail}"


def main(argv=None):
    """Command line: rewrite, check or print the README's results block; returns the exit
    status (1: --check found the block out of date)."""
    parser = argparse.ArgumentParser(prog="python -m porescale.readme",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--summary", type=Path, default=SUMMARY_PATH,
                        help="summary file (default: %(default)s)")
    parser.add_argument("--readme", type=Path, default=README_PATH,
                        help="README to update (default: %(default)s)")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true",
                      help="exit 1 if the README's block differs from the summary's")
    mode.add_argument("--print", action="store_true", help="print the block only")
    args = parser.parse_args(argv)
    block = render_file(args.summary)
    if args.print:
        print(block)
        return 0
    text = args.readme.read_text()
    updated = replace_block(text, block)
    if args.check:
        if updated != text:
            print(f"{args.readme}: the results block is out of date; run {COMMAND}",
                  file=sys.stderr)
            return 1
        return 0
    if updated != text:
        io.write_text(args.readme, updated)
    print(f"{args.readme}: results block written from {args.summary}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
