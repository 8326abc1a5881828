"""A job killed mid-run leaves nothing Snakemake would take as complete; a rerun completes it."""

import os
import signal
import subprocess
import sys
import time

from conftest import ROOT


def test_killed_job_leaves_no_completed_output(tmp_path):
    # the JIT job of the SPH kernels, the first job of every SPH target: killed while it
    # compiles (tens of seconds from a cold cache), its record must not exist
    target = "results/sph/jit.json"
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
           "--directory", str(tmp_path), "--cores", "1", target]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    log = tmp_path / "results" / "logs" / "sph" / "jit.log"
    deadline = time.time() + 120
    while time.time() < deadline and not log.exists():
        time.sleep(0.2)          # wait until the job has started
    assert log.exists(), "the job never started"
    time.sleep(2.0)              # mid-run: importing and compiling
    os.killpg(proc.pid, signal.SIGKILL)   # a hard kill: no cleanup handlers run
    proc.wait(timeout=30)
    assert not (tmp_path / target).exists()
    leftovers = [p.name for p in (tmp_path / "results" / "sph").glob("*")
                 if not p.name.startswith(".")]
    assert "jit.json" not in leftovers
    # Snakemake knows the job is incomplete: a dry run schedules it again
    dry = subprocess.run(cmd[:-1] + ["-n", "--rerun-incomplete", target], capture_output=True,
                         text=True, timeout=120)
    assert dry.returncode == 0 and "sph_jit" in dry.stdout
