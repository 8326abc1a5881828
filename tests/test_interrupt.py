"""A job killed mid-run leaves nothing Snakemake would take as complete; a rerun completes it."""

import os
import signal
import subprocess
import sys
import time

from conftest import ROOT


def test_killed_job_leaves_no_completed_output(tmp_path):
    # the 80-across channel: a run of a minute, whose first progress line comes 5 s in
    # (the 40-across one now finishes before its first)
    target = "results/validation/poiseuille_corrected_n80.json"
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
           "--directory", str(tmp_path), "--cores", "2", target]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    log = tmp_path / "results" / "logs" / "validation" / "poiseuille_corrected_n80.log"
    deadline = time.time() + 120
    while time.time() < deadline and not (log.exists() and "step" in log.read_text()):
        time.sleep(0.5)          # wait until the SPH run is stepping
    assert log.exists(), "the job never started"
    os.killpg(proc.pid, signal.SIGKILL)   # a hard kill: no cleanup handlers run
    proc.wait(timeout=30)
    out = tmp_path / "results" / "validation"
    assert not (out / "poiseuille_corrected_n80.json").exists()
    leftovers = [p.name for p in out.glob("*") if not p.name.startswith(".")]
    assert "poiseuille_corrected_n80.json" not in leftovers
    # Snakemake knows the job is incomplete: a dry run schedules it again
    dry = subprocess.run(cmd[:-1] + ["-n", "--rerun-incomplete", target], capture_output=True,
                         text=True, timeout=120)
    assert dry.returncode == 0 and "sph_channel" in dry.stdout
