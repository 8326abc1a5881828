# Run the study on a SLURM cluster (README.md, "On a SLURM cluster"):
#   .venv/bin/python -m pip install -e '.[slurm]'
#   .venv/bin/snakemake --profile profiles/slurm
# Each job is submitted with the threads, mem_mb and runtime (minutes) its rule declares.
# Fill in the account and partition of your site (workflow/cluster/local-slurm.sh's
# one-node cluster: study and local).
executor: slurm
jobs: 50
latency-wait: 60
retries: 1
rerun-incomplete: true
# job states from squeue: sacct reports a cancelled job as "CANCELLED by <uid>", which the
# executor (2.4-2.8) does not take for a failure, so it would wait for that job forever.
# squeue needs the site's MinJobAge >= 120 s (SLURM's default: 300); below that the
# executor falls back to sacct.
slurm-status-command: squeue
printshellcmds: true
default-resources:
  slurm_account: "your_account"
  slurm_partition: "your_partition"
  mem_mb: 2000
  runtime: 30
# software on the nodes: either the project's .venv on a shared filesystem (default), or
#   software-deployment-method: conda    (uses workflow/envs/study.yaml per rule)
