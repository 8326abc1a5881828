"""results/summary.json (its contract: ../shared/SUMMARY.md) from the per-job result files,
and the study's own run: its commit, its wall time and the job time of each stage, from the
jobs' Snakemake benchmark files, Snakemake's record of each job and the job logs."""

import datetime
import json
import math
import re
import subprocess
from pathlib import Path

import pandas as pd

from . import io, jobs

# the validation entries' keys: the contract's, then the ones the report also shows
CONTRACT_KEYS = ("resolution", "times", "l2_rel_error", "max_rel_error", "steps", "dt",
                 "sound_speed", "steady_time", "wall_s", "compile_s", "scheme")
EXTRA_KEYS = ("scheme_name", "particles", "end_time", "steps_per_s", "particle_steps_per_s",
              "dt_limits", "time_step_mode", "max_density_deviation", "list_rebuilds",
              "threads")
STABILITY_KEYS = ("case", "parameter", "value", "stable", "reason", "steps",
                  "max_density_deviation", "error")
# study.speed_benchmark_steps_per_s: the speed benchmark's run of this size and thread
# count (the contract's); absent when the configuration does not time it
SPEED_BENCHMARK = {"resolution": 40, "threads": 2}
# the asctime that porescale.jobs.setup_logging puts at the start of every log line
LOG_TIME = re.compile(r"(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d{3}) ")


def regular_cells(summary):
    """{name: record} of the summary's regular cells (cells.square_array_sph, the sweep's
    list, left out)."""
    return {name: c for name, c in summary.get("cells", {}).items() if isinstance(c, dict)}


def validation_entries(names, paths):
    """{entry name: its record's contract and report keys} of the channel runs."""
    out = {}
    for name, path in zip(names, paths):
        rec = io.read_json(path)
        out[name] = {k: rec[k] for k in CONTRACT_KEYS + EXTRA_KEYS if rec.get(k) is not None}
    return out


def build(inputs, entries, media, job_rules, root=".", samples=()):
    """The whole summary: ``inputs`` are the summary rule's named inputs (paths), ``entries``
    the validation entry names, ``media`` the medium names (``samples`` the user's samples'),
    ``job_rules`` the study's rules
    as :func:`job_records` takes them; ``root`` is the directory the workflow runs in."""
    validation = validation_entries(entries, inputs["validation"])
    validation["convergence"] = {c["flow"]: c for c in map(io.read_json, inputs["convergence"])}
    # run time against error, every case (built by the runtime_vs_error rule)
    benchmark = [{k: v for k, v in row.items() if not (isinstance(v, float) and v != v)}
                 for row in pd.read_csv(inputs["runtime_vs_error"]).to_dict("records")]
    sph_speed = io.read_json(inputs["sph_benchmark"])
    return {
        "software": jobs.software_versions(),
        "machine": jobs.machine(),
        "validation": validation,
        "benchmark": benchmark,
        "cells": {**{rec["cell"]: rec for rec in map(io.read_json, inputs["cells"])},
                  # every rung computed: the sph_sweep target's where it has run
                  "square_array_sph": io.read_json(
                      (inputs.get("square_array_sph_full") or [inputs["square_array_sph"]])[0]
                  )["points"]},
        "media": {name: io.read_json(path) for name, path in zip(media, inputs["media"])},
        **({"samples": {name: io.read_json(path)
                        for name, path in zip(samples, inputs["samples"])}} if samples else {}),
        "fem_checks": {"channel": io.read_json(inputs["fem_channel"]),
                       "square_array": io.read_json(inputs["fem_square_array"])},
        "sph_speed": sph_speed,
        # the study's one JIT compile (rule sph_jit); the jobs' compile_s is their cache load
        "sph_jit": io.read_json(inputs["sph_jit"]),
        "stability": [{k: e[k] for k in STABILITY_KEYS if k in e}
                      for path in (inputs["stability"], inputs["stability_cylinder"])
                      for e in io.read_json(path)["entries"]],
        "stability_region": io.read_json(inputs["stability_region"]),
        "study": study(job_records(job_rules, root), sph_speed, commit(),
                       stages=[r["stage"] for r in job_rules]),
    }


def commit(path=None):
    """{"commit": full hash, "dirty": uncommitted changes to tracked files} of the git
    checkout holding ``path`` (default: this package's), or {} outside one."""
    where = Path(path or Path(__file__).resolve().parent)
    try:
        head = subprocess.run(["git", "-C", str(where), "rev-parse", "HEAD"],
                              capture_output=True, text=True, timeout=30)
        status = subprocess.run(["git", "-C", str(where), "status", "--porcelain",
                                 "--untracked-files=no"],
                                capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return {}
    if head.returncode or status.returncode:
        return {}
    return {"commit": head.stdout.strip(), "dirty": bool(status.stdout.strip())}


def _fill(pattern, wildcards):
    """A Snakemake file pattern (``{name}`` or ``{name,regex}``) with its wildcards set."""
    return re.sub(r"\{\s*(\w+)\s*(?:,(?:[^{}]|\{[^{}]*\})*)?\}",
                  lambda m: str(wildcards[m.group(1)]), pattern)


def _log_start(path):
    """Epoch seconds of a job log's first time-stamped line (None: none)."""
    with open(path, errors="replace") as f:
        for line in f:
            m = LOG_TIME.match(line)
            if m:
                stamp = datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S,%f")
                return stamp.timestamp()        # local time, as logging wrote it
    return None


def _benchmark(path):
    """(wall s, CPU s, max RSS MB) of a Snakemake benchmark file's last run."""
    row = pd.read_csv(path, sep="\t").iloc[-1]

    def value(key):
        try:
            v = float(row[key])
        except (KeyError, TypeError, ValueError):
            return None
        return v if math.isfinite(v) else None

    return value("s"), value("cpu_time"), value("max_rss")


def snakemake_times(root="."):
    """{log path: (start, end)} in epoch seconds of every job Snakemake has recorded in the
    working directory's metadata (.snakemake/metadata: one record per output file, with its
    job's start and end time and log files; ``snakemake --report`` reads the same)."""
    out = {}
    for path in (Path(root) / ".snakemake" / "metadata").glob("*"):
        try:
            rec = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        start, end = rec.get("starttime"), rec.get("endtime")
        if rec.get("incomplete") or start is None or end is None:
            continue
        for log in rec.get("log") or []:
            old = out.get(log, (start, end))
            out[log] = (min(old[0], start), max(old[1], end))
    return out


def job_records(job_rules, root="."):
    """One record per job that has run, found through its log file: {rule, stage, job (the
    log path under results/logs, without .log), start, end (epoch s), wall_s, timed_by, and
    cpu_s and max_rss_mb from a benchmark file}, in order of start.

    ``job_rules``: [{"rule", "stage", "log": the regex of its log path (Snakemake's, with the
    wildcard constraints), "benchmark": its benchmark file pattern or None}]. The wall time
    is the benchmark file's (``s``: the whole job, interpreter start-up included), else the
    span Snakemake recorded for the job (:func:`snakemake_times`), else the log's, from its
    first line's time stamp to its last write; start and end are Snakemake's, else the
    benchmark's (end: when the file was written, start ``s`` before), else the log's.
    """
    root = Path(root)
    logs = sorted(str(p.relative_to(root)) for p in (root / "results" / "logs").rglob("*.log"))
    recorded = snakemake_times(root)
    records = []
    for spec in job_rules:
        regex = re.compile(spec["log"])
        for log in logs:
            m = regex.match(log)
            if m is None or m.end() != len(log):
                continue
            rec = {"rule": spec["rule"], "stage": spec["stage"],
                   "job": re.sub(r"^results/logs/|\.log$", "", log)}
            bench = spec["benchmark"] and root / _fill(spec["benchmark"], m.groupdict())
            if bench and bench.exists():
                wall, cpu, rss = _benchmark(bench)
                if wall is None:
                    continue
                end = bench.stat().st_mtime
                start, end = recorded.get(log, (end - wall, end))
                rec.update(start=start, end=end, wall_s=wall, timed_by="benchmark")
                rec.update({k: v for k, v in (("cpu_s", cpu), ("max_rss_mb", rss))
                            if v is not None})
            elif log in recorded:
                start, end = recorded[log]
                rec.update(start=start, end=end, wall_s=end - start, timed_by="snakemake")
            else:
                start = _log_start(root / log)
                if start is None:
                    continue
                end = max(start, (root / log).stat().st_mtime)
                rec.update(start=start, end=end, wall_s=end - start, timed_by="log")
            records.append(rec)
    return sorted(records, key=lambda r: r["start"])


def speed_steps_per_s(sph_speed):
    """steps/s of the speed benchmark's run of SPEED_BENCHMARK's size and threads, or None."""
    for run in (sph_speed or {}).get("runs", []):
        if all(run.get(k) == v for k, v in SPEED_BENCHMARK.items()):
            return run.get("steps_per_s")
    return None


def _iso(epoch):
    return datetime.datetime.fromtimestamp(epoch).astimezone().isoformat(timespec="seconds")


def study(records, sph_speed=None, provenance=None, stages=()):
    """The summary's ``study``: the commit (``provenance``, as :func:`commit` gives it), the
    wall time from the first job's start to the last one's end, the job seconds of each stage
    (in the order of ``stages``, then of first appearance), the seconds inside that span when
    no job ran (``idle_s``: more than the scheduling gaps if the jobs ran in several
    sessions), the speed benchmark's steps/s, and every job's record with its start and end
    in seconds from the first start."""
    out = dict(provenance or {})
    if records:
        first = min(r["start"] for r in records)
        last = max(r["end"] for r in records)
        totals = dict.fromkeys(stages, 0.0)
        for r in records:
            totals[r["stage"]] = totals.get(r["stage"], 0.0) + r["wall_s"]
        busy, covered = 0.0, first
        for r in sorted(records, key=lambda r: r["start"]):
            busy += max(0.0, r["end"] - max(r["start"], covered))
            covered = max(covered, r["end"])
        out.update(wall_s=last - first, started=_iso(first), finished=_iso(last),
                   stages={k: v for k, v in totals.items() if v > 0.0},
                   job_s=sum(totals.values()), idle_s=(last - first) - busy,
                   jobs=[{**{k: v for k, v in r.items() if k not in ("start", "end")},
                          "start_s": r["start"] - first, "end_s": r["end"] - first}
                         for r in records])
    speed = speed_steps_per_s(sph_speed)
    if speed is not None:
        out["speed_benchmark_steps_per_s"] = speed
    return out
