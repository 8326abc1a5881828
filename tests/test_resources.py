"""Each rule's cluster request against measured use (porescale.resources).

The measurements are a whole study's benchmark files (tests/data/study_benchmarks.csv,
written by ``python -m porescale.resources --directory <a study run> --save ...``, with the
square-array sweep's 128-across rungs). The cluster test (tests/test_cluster.py) makes the
same check on the jobs' sacct records."""

import pytest

from conftest import ROOT
from porescale import resources

DRY_RUN = """\
[Thu Dec 17 19:51:01 2026]
rule fem_cell_lattice:
    input: workflow/scripts/fem_cell_lattice.py (cached)
    output: results/fem/square/lattice_n128.json
    log: results/logs/fem/square_lattice_n128.log
    jobid: 21
    benchmark: results/benchmarks/fem/square_lattice_n128.tsv
    reason: Forced execution
    wildcards: cell=square, resolution=128
    resources: tmpdir=/tmp, runtime=20, mem_mb=4000, mem=4 GB, mem_mib=3815
Shell command: None

[Thu Dec 17 19:51:01 2026]
rule sph_cell:
    output: results/cells/square_n64.json
    jobid: 3
    benchmark: results/benchmarks/sph/cells/square_n64.tsv
    wildcards: cell=square, resolution=64
    threads: 2
    resources: tmpdir=/tmp, mem_mb=2000, mem=2 GB, mem_mib=1908, runtime=14
Shell command: None

[Thu Dec 17 19:51:01 2026]
rule all:
    input: results/summary.json
    jobid: 0
    resources: tmpdir=/tmp
"""


@pytest.fixture(scope="module")
def default_jobs():
    return resources.planned_jobs(resources.dry_run(ROOT, ROOT / "Snakefile", []))


def test_dry_run_parses_into_jobs_with_their_requests():
    jobs = resources.planned_jobs(DRY_RUN)
    assert [job["rule"] for job in jobs] == ["fem_cell_lattice", "sph_cell", "all"]
    fem, sph, target = jobs
    assert (fem["threads"], fem["mem_mb"], fem["runtime"]) == (1, 4000, 20)
    assert fem["benchmark"] == "results/benchmarks/fem/square_lattice_n128.tsv"
    assert (sph["threads"], sph["mem_mb"], sph["runtime"]) == (2, 2000, 14)
    assert target["benchmark"] is None and target["mem_mb"] is None


def test_shortfalls_name_the_job_the_request_and_the_measurement():
    jobs = resources.planned_jobs(DRY_RUN)
    margins = {"memory_factor": 1.5, "memory_overhead_mb": 300.0, "runtime_factor": 3.0}
    use = {"results/benchmarks/fem/square_lattice_n128.tsv":
           {"s": 500.0, "cpu_s": 1000.0, "max_rss": 2600.0},
           "results/benchmarks/sph/cells/square_n64.tsv":
           {"s": 30.0, "cpu_s": 55.0, "max_rss": 250.0}}
    shortfalls = resources.request_shortfalls(jobs, use, margins)
    assert shortfalls == [
        "fem_cell_lattice (results/benchmarks/fem/square_lattice_n128.tsv): mem_mb = 4000 MiB"
        " < 4200 MiB (1.5 x the measured peak 2600 MiB + 300.0 MiB)",
        "fem_cell_lattice (results/benchmarks/fem/square_lattice_n128.tsv): threads = 1"
        " < 2.00 CPUs kept busy on average (cpu_time / s)",
        "fem_cell_lattice (results/benchmarks/fem/square_lattice_n128.tsv): runtime = 20 min"
        " < 25.0 min (3.0 x the measured 500 s)"]
    # no memory sample (a job of under a second): its time and CPUs are still checked
    use["results/benchmarks/sph/cells/square_n64.tsv"].update(max_rss=None, s=300.0)
    assert resources.request_shortfalls(jobs[1:], use, margins) == [
        "sph_cell (results/benchmarks/sph/cells/square_n64.tsv): runtime = 14 min < 15.0 min"
        " (3.0 x the measured 300 s)"]
    del use["results/benchmarks/sph/cells/square_n64.tsv"]
    assert resources.request_shortfalls(jobs[1:], use, margins) == [
        "sph_cell (results/benchmarks/sph/cells/square_n64.tsv): no measurement in the run's"
        " benchmark files"]


def test_every_job_is_measured_or_runs_on_the_submitting_host(default_jobs):
    local = set(resources.local_rules(ROOT / "Snakefile"))
    assert {"summary", "report", "cells_figure"} <= local
    for job in default_jobs:
        assert bool(job["benchmark"]) != (job["rule"] in local | {"all"}), job


def test_every_rule_requests_what_the_whole_study_measured(default_jobs, config):
    use = resources.load_use(ROOT / "tests" / "data" / "study_benchmarks.csv")
    compute = [job for job in default_jobs if job["benchmark"]]
    assert len(compute) > 80
    assert resources.request_shortfalls(compute, use, config["cluster"]["request_margins"]) == []


def test_measured_use_reads_benchmark_files(tmp_path):
    bench = tmp_path / "results" / "benchmarks" / "fem"
    bench.mkdir(parents=True)
    (bench / "square.tsv").write_text(
        "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
        "3.49\t0:00:03\t388.17\t1071.49\t343.57\t361.04\t0.00\t0.13\t71.45\t2.96\n")
    # a job that ended before the first memory sample
    (bench / "quick.tsv").write_text(
        "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
        "0.20\t0:00:00\tNA\tNA\tNA\tNA\tNA\tNA\t0.00\t0.10\n")
    use = resources.measured_use(tmp_path)
    assert use == {"results/benchmarks/fem/square.tsv":
                   {"s": 3.49, "cpu_s": 2.96, "max_rss": 388.17},
                   "results/benchmarks/fem/quick.tsv": {"s": 0.2, "cpu_s": 0.1, "max_rss": None}}
    resources.save_use(use, tmp_path / "use.csv")
    assert resources.load_use(tmp_path / "use.csv") == use
