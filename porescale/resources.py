"""Each job's resource request (threads, memory, run time) beside what it used.

A cluster kills a job that outgrows its memory request or its time limit, and queues a job
that asks for far more than it needs behind others. The requests come from each rule's
``threads`` and ``resources`` (``mem_mb`` in MiB as SLURM reads it, ``runtime`` in minutes),
which Snakemake's dry run prints job by job; the use comes from the jobs' ``benchmark:``
files of a run (``s``: wall time [s], ``max_rss``: peak resident memory [MiB], ``cpu_time``:
CPU time [s], so ``cpu_time / s`` is the number of CPUs the job kept busy on average).

    python -m porescale.resources [--directory DIR] [--configfile FILE ...]

prints one line per job of the workflow in DIR (default: this checkout) and names every job
whose request is too small by the margins of ``cluster.request_margins`` in the config
(exit status 1). ``--save FILE`` also writes the measured use as CSV, the form in which the
tests keep a whole study's measurements (tests/data/study_benchmarks.csv).
"""

from __future__ import annotations

import argparse
import csv
import re
import subprocess
import sys
from pathlib import Path

import yaml

_JOB_START = re.compile(r"^(?:local)?rule (\w+):$")
_FIELD = re.compile(r"^\s+(\w+): (.*)$")


def planned_jobs(dry_run: str) -> list[dict]:
    """The jobs of a ``snakemake --dry-run --printshellcmds`` output, in its order: for each,
    ``rule``, ``benchmark`` (path of its benchmark file, or None), ``wildcards`` (text),
    ``threads``, ``mem_mb`` [MiB] and ``runtime`` [min] (None where not requested). A dry run
    does not mark the Snakefile's local rules (:func:`local_rules` names them)."""
    jobs, job = [], None
    for line in dry_run.splitlines():
        start = _JOB_START.match(line)
        if start:
            job = {"rule": start.group(1), "benchmark": None, "wildcards": "", "threads": 1,
                   "mem_mb": None, "runtime": None}
            jobs.append(job)
            continue
        field = _FIELD.match(line) if job is not None else None
        if field is None:
            continue
        name, value = field.groups()
        if name == "benchmark":
            job["benchmark"] = value.strip()
        elif name == "wildcards":
            job["wildcards"] = value.strip()
        elif name == "threads":
            job["threads"] = int(value)
        elif name == "resources":
            for item in value.split(", "):
                key, _, amount = item.partition("=")
                if key in ("mem_mb", "runtime") and amount.isdigit():
                    job[key] = int(amount)
    return jobs


def local_rules(snakefile: Path) -> list[str]:
    """The rules that a Snakefile's ``localrules:`` block names (run on the submitting host)."""
    block = re.search(r"^localrules:\n((?:[ \t]+\w+,?\n)+)", Path(snakefile).read_text(),
                      re.MULTILINE)
    return re.findall(r"\w+", block.group(1)) if block else []


def measured_use(directory: Path) -> dict[str, dict]:
    """Wall time ``s`` [s], CPU time ``cpu_s`` [s] and peak memory ``max_rss`` [MiB] of every
    benchmark file under ``directory/results/benchmarks``, by its path relative to
    ``directory``. A job that ended before Snakemake's first memory sample has ``max_rss``
    None."""
    use = {}
    for path in sorted((Path(directory) / "results" / "benchmarks").rglob("*.tsv")):
        with open(path, newline="") as handle:
            rows = list(csv.DictReader(handle, delimiter="\t"))
        if not rows:
            continue
        # a benchmark with repeats has one row per repeat: the largest is the request's bound
        peaks = [float(row["max_rss"]) for row in rows if row["max_rss"] not in ("-", "NA", "")]
        slowest = max(rows, key=lambda row: float(row["s"]))
        use[str(path.relative_to(directory))] = {
            "s": float(slowest["s"]),
            "cpu_s": float(slowest["cpu_time"]),
            "max_rss": max(peaks) if peaks else None,
        }
    return use


def save_use(use: dict[str, dict], path: Path) -> None:
    """Write a run's measured use as CSV (benchmark, s [s], cpu_s [s], max_rss [MiB], empty
    if none)."""
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["benchmark", "s", "cpu_s", "max_rss"])
        for benchmark, measurement in sorted(use.items()):
            peak = measurement["max_rss"]
            writer.writerow([benchmark, measurement["s"], measurement["cpu_s"],
                             "" if peak is None else peak])


def load_use(path: Path) -> dict[str, dict]:
    """A measured use written by ``save_use``."""
    with open(path, newline="") as handle:
        return {row["benchmark"]: {"s": float(row["s"]), "cpu_s": float(row["cpu_s"]),
                                   "max_rss": float(row["max_rss"]) if row["max_rss"] else None}
                for row in csv.DictReader(handle)}


def request_shortfalls(jobs: list[dict], use: dict[str, dict], margins: dict) -> list[str]:
    """One line for every job whose request does not cover its measured use with the margins:
    memory ``mem_mb >= memory_factor * max_rss + memory_overhead_mb`` (the overhead is what
    the cluster adds to the job's own processes: the Snakemake job step), and time
    ``60 * runtime >= runtime_factor * s``, and CPUs ``threads >= cpu_s / s`` (a job that
    keeps more CPUs busy than it asks for slows the jobs beside it). A job that declares no
    request, or has no measurement, is named too; one without a benchmark file (a local rule)
    is not checked, nor the memory of one that ended before the first memory sample."""
    shortfalls = []
    for job in jobs:
        if job["benchmark"] is None:
            continue
        label = f"{job['rule']} ({job['benchmark']})"
        measurement = use.get(job["benchmark"])
        if measurement is None:
            shortfalls.append(f"{label}: no measurement in the run's benchmark files")
            continue
        if job["mem_mb"] is None or job["runtime"] is None:
            shortfalls.append(f"{label}: declares no mem_mb or runtime")
            continue
        peak = measurement["max_rss"]
        memory_needed = (None if peak is None
                         else margins["memory_factor"] * peak + margins["memory_overhead_mb"])
        if memory_needed is not None and job["mem_mb"] < memory_needed:
            shortfalls.append(
                f"{label}: mem_mb = {job['mem_mb']} MiB < {memory_needed:.0f} MiB "
                f"({margins['memory_factor']} x the measured peak {peak:.0f} "
                f"MiB + {margins['memory_overhead_mb']} MiB)")
        cpus_used = measurement["cpu_s"] / measurement["s"] if measurement["s"] > 0 else 0.0
        if cpus_used > job["threads"]:
            shortfalls.append(f"{label}: threads = {job['threads']} < {cpus_used:.2f} CPUs "
                              "kept busy on average (cpu_time / s)")
        time_needed = margins["runtime_factor"] * measurement["s"]
        if 60 * job["runtime"] < time_needed:
            shortfalls.append(
                f"{label}: runtime = {job['runtime']} min < {time_needed / 60:.1f} min "
                f"({margins['runtime_factor']} x the measured {measurement['s']:.0f} s)")
    return shortfalls


def dry_run(directory: Path, snakefile: Path, configfiles: list[str]) -> str:
    """Snakemake's dry run of every job (``--forceall``) of the workflow in ``directory``,
    with this machine's cores (a rule's threads show capped at them)."""
    command = [sys.executable, "-m", "snakemake", "--snakefile", str(snakefile),
               "--directory", str(directory), "--dry-run", "--forceall",
               "--printshellcmds", "--cores", "all"]
    if configfiles:
        command += ["--configfile", *configfiles]
    out = subprocess.run(command, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"the dry run failed:\n{out.stderr[-3000:]}")
    return out.stdout


def main(argv=None) -> int:
    from porescale import config as study_config

    root = Path(__file__).resolve().parents[1]
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--directory", type=Path, default=root,
                        help="the workflow's working directory, holding results/benchmarks")
    parser.add_argument("--configfile", nargs="*", default=[],
                        help="the config files of the run (default: config/config.yaml)")
    parser.add_argument("--save", type=Path, help="also write the measured use to this CSV")
    args = parser.parse_args(argv)
    config = study_config.load(root / "config" / "config.yaml")
    for overlay in args.configfile:
        with open(overlay) as handle:
            config = study_config.validate(study_config.deep_merge(config, yaml.safe_load(handle)))
    margins = config["cluster"]["request_margins"]
    jobs = planned_jobs(dry_run(args.directory, root / "Snakefile", args.configfile))
    use = measured_use(args.directory)
    if args.save:
        save_use(use, args.save)
    print(f"{'rule':32s} {'thr':>3s} {'mem_mb':>7s} {'peak MiB':>8s} {'runtime':>8s} "
          f"{'used s':>7s}  benchmark")
    for job in jobs:
        if job["benchmark"] is None:
            continue
        measurement = use.get(job["benchmark"], {})
        peak = (f"{measurement['max_rss']:.0f}"
                if measurement and measurement["max_rss"] is not None else "-")
        seconds = f"{measurement['s']:.0f}" if measurement else "-"
        print(f"{job['rule']:32s} {job['threads']:3d} {job['mem_mb'] or '-':>7} {peak:>8s} "
              f"{job['runtime'] or '-':>8} {seconds:>7s}  {job['benchmark']}")
    shortfalls = request_shortfalls(jobs, use, margins)
    for line in shortfalls:
        print(f"too small: {line}", file=sys.stderr)
    return 1 if shortfalls else 0


if __name__ == "__main__":
    sys.exit(main())
