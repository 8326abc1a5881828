"""End to end on a SLURM cluster: config/test.yaml through ``profiles/slurm`` against a local run.

Marked ``cluster`` and skipped, with the reason, where no SLURM answers. On this machine:

    bash workflow/cluster/local-slurm.sh start     # a one-node cluster, accounting on
    bash workflow/run.sh test -m cluster            # about 20 minutes on 2 cores

The profile is used as a site would use it: copied with only its account and partition
filled in (``LOCAL_SLURM_ACCOUNT``, ``LOCAL_SLURM_PARTITION``; the script's defaults).
"""

import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

import pytest

from conftest import ROOT
from porescale import io, resources

pytestmark = [pytest.mark.cluster, pytest.mark.xdist_group("cluster")]

ACCOUNT = os.environ.get("LOCAL_SLURM_ACCOUNT", "study")
PARTITION = os.environ.get("LOCAL_SLURM_PARTITION", "local")
# the channel that the cancel test stops mid-run: about a minute on 2 cores
LONG_JOB = "results/validation/poiseuille_corrected_n80.json"
SUBMITTED = re.compile(r"Job (\d+) has been submitted with SLURM jobid (\d+) \(log: (\S+)\)")
# summary leaves that measure the machine or the run, not the physics: times [s] and speeds
# [1/s] of jobs and solver phases, and the sections on the software, the machine, the study
# run (dates, commit, wall time), the JIT compile and the speed benchmark
TIMING_KEY = re.compile(r"(_s$|_per_s$|^(software|machine|study|sph_jit|sph_speed)$)")


def _slurm_missing():
    """Why no SLURM answers here, or None when sinfo and sacct both do."""
    for command in ("sbatch", "sinfo", "sacct", "scancel"):
        if shutil.which(command) is None:
            return f"{command} not found (start a cluster: bash workflow/cluster/local-slurm.sh start)"
    for command in (["sinfo", "-h"], ["sacct", "-n", "-X", "-S", "now-1hours"]):
        try:
            out = subprocess.run(command, capture_output=True, text=True, timeout=60)
        except (subprocess.TimeoutExpired, OSError) as err:
            return f"`{' '.join(command)}` did not answer: {err}"
        if out.returncode != 0:
            return (f"`{' '.join(command)}` failed: {out.stderr.strip()[:200]} "
                    "(start a cluster: bash workflow/cluster/local-slurm.sh start)")
    return None


@pytest.fixture(scope="module", autouse=True)
def slurm_answers():
    """Skip the module, with the reason, where no SLURM cluster answers (probed only when a
    cluster test is selected: the default run never calls SLURM)."""
    missing = _slurm_missing()
    if missing:
        pytest.skip(f"no SLURM cluster answers: {missing}")


@pytest.fixture(scope="module")
def profile(tmp_path_factory):
    """profiles/slurm with only the account and partition filled in."""
    try:
        import snakemake_executor_plugin_slurm  # noqa: F401
    except ImportError:
        pytest.fail("the SLURM executor is not installed: pip install -e '.[slurm]'")
    text = (ROOT / "profiles" / "slurm" / "config.yaml").read_text()
    assert "your_account" in text and "your_partition" in text
    directory = tmp_path_factory.mktemp("slurm_profile")
    (directory / "config.yaml").write_text(
        text.replace("your_account", ACCOUNT).replace("your_partition", PARTITION))
    return directory


def _command(work, *args, configfiles=(ROOT / "config" / "test.yaml",)):
    """The snakemake command line of this checkout's workflow in ``work``."""
    command = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
               "--directory", str(work)]
    if configfiles:
        command += ["--configfile", *map(str, configfiles)]
    return command + list(args)


def _snakemake(work, *args, configfiles=(ROOT / "config" / "test.yaml",), timeout=3600):
    return subprocess.run(_command(work, *args, configfiles=configfiles),
                          capture_output=True, text=True, timeout=timeout)


def _sacct(job_ids):
    """sacct's record of each job (its allocation line, and the largest MaxRSS of its steps):
    {jobid: {state, exit_code, elapsed_s, timelimit_s, req_mem_mb, max_rss_mb, comment}}."""
    fields = "JobID,State,ExitCode,ElapsedRaw,TimelimitRaw,ReqMem,MaxRSS,Comment,ReqCPUS"
    out = subprocess.run(["sacct", "-P", "-n", "-o", fields, "-j", ",".join(job_ids)],
                         capture_output=True, text=True, check=True, timeout=120)
    jobs = {}
    for line in out.stdout.splitlines():
        jobid, state, exit_code, elapsed, limit, req_mem, max_rss, comment, cpus = line.split("|")
        main, _, step = jobid.partition(".")
        if not step:
            jobs[main] = {"state": state.split()[0], "exit_code": exit_code,
                          "elapsed_s": int(elapsed), "timelimit_s": 60 * int(limit),
                          "req_mem_mb": _megabytes(req_mem), "max_rss_mb": 0.0,
                          "comment": comment, "cpus": int(cpus)}
        elif main in jobs and max_rss:
            jobs[main]["max_rss_mb"] = max(jobs[main]["max_rss_mb"], _megabytes(max_rss))
    return jobs


def _megabytes(amount):
    """sacct's memory field ('4000M', '143592K', '1.5G') in MiB (SLURM's M)."""
    scale = {"K": 1 / 1024, "M": 1.0, "G": 1024.0, "T": 1024.0 ** 2}
    amount = amount.rstrip("nc")  # per node / per CPU suffix of ReqMem
    if amount and amount[-1] in scale:
        return float(amount[:-1]) * scale[amount[-1]]
    return float(amount or 0.0) / 1024 ** 2


def _submitted(output):
    """(snakemake job id, SLURM job id, SLURM log) of every submission in a Snakemake log."""
    return SUBMITTED.findall(output)


def _physics(node, path=""):
    """The summary's leaves that do not measure the machine: {dotted path: value}."""
    leaves = {}
    if isinstance(node, dict):
        for key, value in node.items():
            if not TIMING_KEY.search(str(key)):
                leaves.update(_physics(value, f"{path}.{key}"))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            leaves.update(_physics(value, f"{path}[{index}]"))
    else:
        leaves[path] = node
    return leaves


@pytest.fixture(scope="module")
def cluster_study(profile, tmp_path_factory):
    """config/test.yaml through the SLURM profile: (work directory, Snakemake's output)."""
    work = tmp_path_factory.mktemp("cluster_study")
    out = _snakemake(work, "--profile", str(profile))
    assert out.returncode == 0, out.stderr[-4000:]
    return work, out.stderr + out.stdout


def test_every_compute_job_goes_through_sbatch_and_completes(cluster_study):
    work, log = cluster_study
    submitted = _submitted(log)
    ran = re.findall(r"^rule (\w+):$", log, re.MULTILINE)
    local = re.findall(r"^localrule (\w+):$", log, re.MULTILINE)
    assert ran and len(submitted) == len(ran), (len(submitted), len(ran))
    # what ran on the submitting host: the Snakefile's localrules and the target rule
    assert set(local) <= set(resources.local_rules(ROOT / "Snakefile")) | {"all"}, local
    assert not set(local) & set(ran)
    jobs = _sacct([slurm_id for _, slurm_id, _ in submitted])
    assert len(jobs) == len(submitted)
    states = {jobid: job["state"] for jobid, job in jobs.items()}
    assert set(states.values()) == {"COMPLETED"}, states
    # each job was submitted for its own rule, under the profile's account
    rules_in_sacct = sorted(job["comment"].split("_wildcards_")[0].removeprefix("rule_")
                            for job in jobs.values())
    assert rules_in_sacct == sorted(ran)


def test_cluster_summary_agrees_with_a_local_run(cluster_study, test_yaml_study):
    cluster = _physics(io.read_json(cluster_study[0] / "results" / "summary.json"))
    local = _physics(io.read_json(test_yaml_study[0] / "results" / "summary.json"))
    assert cluster.keys() == local.keys()
    assert len(cluster) > 200
    differing = {}
    for key, value in local.items():
        other = cluster[key]
        if isinstance(value, float) and isinstance(other, float):
            # FEM is direct solves and SPH the same threads in the same order: round-off only
            if not math.isclose(value, other, rel_tol=1e-10, abs_tol=1e-300):
                differing[key] = (value, other)
        elif value != other:
            differing[key] = (value, other)
    assert not differing, json.dumps(differing, indent=1)[:3000]


def test_requests_cover_the_measured_use_on_the_cluster(cluster_study, config):
    """Each job's sacct record: peak memory of its steps under its request with the config's
    margin, wall time under its limit with the runtime margin."""
    margins = config["cluster"]["request_margins"]
    jobs = _sacct([slurm_id for _, slurm_id, _ in _submitted(cluster_study[1])])
    assert len(jobs) > 50 and all(job["max_rss_mb"] > 0 for job in jobs.values())
    short = []
    for jobid, job in jobs.items():
        if job["max_rss_mb"] * margins["memory_factor"] > job["req_mem_mb"]:
            short.append(("memory", jobid, job))
        if job["elapsed_s"] * margins["runtime_factor"] > job["timelimit_s"]:
            short.append(("runtime", jobid, job))
    assert not short, short


def test_requests_cover_the_local_runs_benchmarks(test_yaml_study, config):
    """The same check from the local run's benchmark files, as porescale.resources makes it
    for any run."""
    work = test_yaml_study[0]
    jobs = resources.planned_jobs(resources.dry_run(work, ROOT / "Snakefile",
                                                    [str(ROOT / "config" / "test.yaml")]))
    use = resources.measured_use(work)
    measured = [job for job in jobs if job["benchmark"]]
    assert len(measured) > 50 and len(use) >= len(measured)
    assert resources.request_shortfalls(jobs, use, config["cluster"]["request_margins"]) == []


def test_a_failing_job_is_reported_with_its_log_and_leaves_no_output(profile, tmp_path):
    # the channel cannot reach its steady state by max_time: the solver stops with an error
    failing = tmp_path / "failing.yaml"
    failing.write_text("run_control:\n  max_time: 0.15\n")
    target = "results/validation/poiseuille_corrected_n12.json"
    out = _snakemake(tmp_path, "--profile", str(profile), "--retries", "0", target,
                     configfiles=(ROOT / "config" / "test.yaml", failing))
    log = out.stderr + out.stdout
    assert out.returncode != 0
    assert "Error in rule sph_channel" in log
    job_log = "results/logs/validation/poiseuille_corrected_n12.log"
    assert job_log in log
    slurm_log = [path for _, _, path in _submitted(log) if "rule_sph_channel" in path]
    assert slurm_log and slurm_log[0] in log.split("Error in rule sph_channel")[1]
    assert "not steady after run_control.max_time = 0.15 s" in (tmp_path / job_log).read_text()
    assert not (tmp_path / target).exists()
    assert not list((tmp_path / "results" / "validation").glob("poiseuille_corrected_n12*"))
    states = {job["state"] for job in _sacct([i for _, i, p in _submitted(log)
                                              if "rule_sph_channel" in p]).values()}
    assert states == {"FAILED"}


def test_a_cancelled_job_is_rerun_on_the_next_invocation(profile, tmp_path):
    # retries off, so that the cancelled job stays failed until the next invocation
    # the study's own config: its 80-across channel runs long enough to be cancelled mid-run
    command = _command(tmp_path, "--profile", str(profile), "--retries", "0", LONG_JOB,
                       configfiles=())
    log_path = tmp_path / "first.log"
    with open(log_path, "w") as log_file:
        first = subprocess.Popen(command, stdout=log_file, stderr=subprocess.STDOUT, text=True)
        slurm_id = _wait_running(log_path, "rule_sph_channel", first)
        time.sleep(10)  # it is writing its log: well inside the run
        subprocess.run(["scancel", slurm_id], check=True, timeout=60)
        first.wait(timeout=900)
    log = log_path.read_text()
    assert first.returncode != 0
    assert "Error in rule sph_channel" in log and "CANCELLED" in log
    assert not (tmp_path / LONG_JOB).exists()
    assert _sacct([slurm_id])[slurm_id]["state"] == "CANCELLED"

    second = subprocess.run(command, capture_output=True, text=True, timeout=1800)
    log = second.stderr + second.stdout
    assert second.returncode == 0, log[-3000:]
    rerun = [i for _, i, path in _submitted(log) if "rule_sph_channel" in path]
    assert len(rerun) == 1 and rerun[0] != slurm_id
    assert _sacct(rerun)[rerun[0]]["state"] == "COMPLETED"
    record = io.read_json(tmp_path / LONG_JOB)
    assert record["resolution"] == 80


def _wait_running(log_path, rule_marker, process, timeout=600):
    """The SLURM id of the first job of the rule once SLURM runs it."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        assert process.poll() is None, log_path.read_text()[-3000:]
        ids = [i for _, i, path in _submitted(log_path.read_text()) if rule_marker in path]
        if ids:
            state = subprocess.run(["squeue", "-h", "-j", ids[0], "-o", "%T"],
                                   capture_output=True, text=True, timeout=60).stdout.strip()
            if state == "RUNNING":
                return ids[0]
        time.sleep(2)
    raise AssertionError(f"no {rule_marker} job ran within {timeout} s")

