#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, for trying the study's cluster route (README.md,
# "On a SLURM cluster") and for the end-to-end test `pytest -m cluster`.
#
#   bash workflow/cluster/local-slurm.sh start    install what is missing, start, wait until ready
#   bash workflow/cluster/local-slurm.sh status   each daemon's process, the node's state, sacct
#   bash workflow/cluster/local-slurm.sh stop     stop every daemon this script started
#
# The cluster: munge, MariaDB, slurmdbd, slurmctld and slurmd, with one node of this machine's
# CPUs and memory (as `slurmd -C` reads them) in one partition, and accounting (sacct) on.
# Every daemon listens on the loopback address only. Only the installs reach out: the Debian
# packages (apt) and, into the project's .venv, its `slurm` extra (PyPI). All state
# (configuration, database, spool, logs and process ids) lives in $LOCAL_SLURM_DIR (default
# /var/tmp/local-slurm) and survives a stop, so the next start keeps the job history; the one
# file outside it is the link /etc/slurm/slurm.conf, made only where no such file exists and
# removed by stop. Needs root (the packages, and slurmd runs as root); under sudo, the
# invoking user gets an association too and owns what is installed into .venv.
#
# Environment (defaults): LOCAL_SLURM_DIR (/var/tmp/local-slurm), LOCAL_SLURM_ACCOUNT (study),
# LOCAL_SLURM_PARTITION (local), LOCAL_SLURM_PORTS (6817: slurmctld, then slurmd, slurmdbd and
# MariaDB on the next three ports).
set -euo pipefail

state=${LOCAL_SLURM_DIR:-/var/tmp/local-slurm}
account=${LOCAL_SLURM_ACCOUNT:-study}
partition=${LOCAL_SLURM_PARTITION:-local}
port=${LOCAL_SLURM_PORTS:-6817}
ctld_port=$port
slurmd_port=$((port + 1))
dbd_port=$((port + 2))
mysql_port=$((port + 3))
cluster_name=localcluster
project=$(cd "$(dirname "$0")/../.." && pwd)

etc=$state/etc
conf=$etc/slurm.conf
munge_socket=$state/munge/munge.socket
mysql_socket=$state/mysql/mysqld.sock
# client commands (sbatch, sacct, ...) find the cluster through the default configuration path
system_conf=/etc/slurm/slurm.conf
# the order in which the daemons start; stop goes the other way
daemons=(munged mariadbd slurmdbd slurmctld slurmd)
# the users whose jobs the accounting admits: root, and the user who ran sudo
users=(root)
if [ -n "${SUDO_USER:-}" ] && [ "$SUDO_USER" != root ]; then users+=("$SUDO_USER"); fi

log() { echo "local-slurm: $*" >&2; }
die() { log "error: $*"; exit 1; }

pidfile() {
  case $1 in
    munged) echo "$state/munge/munged.pid" ;;
    mariadbd) echo "$state/mysql/mariadbd.pid" ;;
    *) echo "$state/run/$1.pid" ;;
  esac
}

running() {  # running NAME: true if the daemon this script started is alive
  local file pid
  file=$(pidfile "$1")
  [ -f "$file" ] || return 1
  pid=$(cat "$file")
  # a pid file left by a crash or reboot may name a process that reused the id
  [ -n "$pid" ] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$1" ]
}

wait_for() {  # wait_for SECONDS WHAT COMMAND...: retry COMMAND once a second
  local seconds=$1 what=$2
  shift 2
  for _ in $(seq "$seconds"); do
    if "$@" >/dev/null 2>&1; then return 0; fi
    sleep 1
  done
  die "$what did not come up within $seconds s (logs: $state/log)"
}

install_missing() {
  local missing=()
  command -v munged >/dev/null || missing+=(munge)
  command -v mariadbd >/dev/null || missing+=(mariadb-server)
  command -v slurmdbd >/dev/null || missing+=(slurmdbd)
  command -v slurmctld >/dev/null || missing+=(slurmctld)
  command -v slurmd >/dev/null || missing+=(slurmd)
  command -v sbatch >/dev/null || missing+=(slurm-client)
  [ ${#missing[@]} -eq 0 ] && return 0
  [ "$(id -u)" -eq 0 ] || die "missing ${missing[*]}; install them (apt-get install ${missing[*]}) or run as root"
  log "installing ${missing[*]} (Debian packages)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >"$state/log/apt.log" 2>&1 \
    || { apt-get update -q >>"$state/log/apt.log" 2>&1 &&
         DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >>"$state/log/apt.log" 2>&1; } \
    || die "apt-get install ${missing[*]} failed (log: $state/log/apt.log)"
}

write_configuration() {
  local node host
  host=$(hostname -s)
  # the node line as slurmd measures this machine (CPUs, sockets, cores, memory in MB)
  node=$(slurmd -C | head -n 1 | sed "s/^NodeName=[^ ]*/NodeName=$host NodeAddr=127.0.0.1/")
  cat >"$conf" <<EOF
# written by workflow/cluster/local-slurm.sh: a one-node cluster on this machine
ClusterName=$cluster_name
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$munge_socket
StateSaveLocation=$state/spool/ctld
SlurmdSpoolDir=$state/spool/d
SlurmctldPidFile=$(pidfile slurmctld)
SlurmdPidFile=$(pidfile slurmd)
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
# no cgroups: processes are tracked by their parent, tasks are not bound to cores
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
# cores and memory are the consumable resources, so jobs share the node as they would a real one
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# a job step that grows past its memory request is killed, as on a site that enforces requests
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=2
JobAcctGatherParams=OverMemoryKill
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort=$dbd_port
# for slurmdbd this is the munge socket that signs the connections to it
AccountingStoragePass=$munge_socket
AccountingStorageEnforce=associations
# sacct shows the comment that Snakemake gives each job: its rule and wildcards
AccountingStoreFlags=job_comment
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=300
SchedulerType=sched/backfill
$node State=UNKNOWN
PartitionName=$partition Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  local password
  password=$(cat "$state/mysql/slurm.password") && [ -n "$password" ] \
    || die "no database password in $state/mysql/slurm.password"
  # slurmdbd refuses a configuration that others can read (it holds the database password)
  (umask 077; cat >"$etc/slurmdbd.conf" <<EOF
# written by workflow/cluster/local-slurm.sh
AuthType=auth/munge
AuthInfo=socket=$munge_socket
DbdHost=localhost
DbdAddr=127.0.0.1
DbdPort=$dbd_port
SlurmUser=root
PidFile=$(pidfile slurmdbd)
LogFile=$state/log/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$mysql_port
StorageUser=slurm
StoragePass=$password
StorageLoc=slurm_acct_db
EOF
  )
}

start_munge() {
  running munged && return 0
  if [ ! -f "$state/munge/munge.key" ]; then
    dd if=/dev/urandom of="$state/munge/munge.key" bs=1 count=1024 status=none
    chmod 400 "$state/munge/munge.key"
  fi
  munged --socket="$munge_socket" --key-file="$state/munge/munge.key" \
    --pid-file="$(pidfile munged)" --log-file="$state/log/munged.log" \
    --seed-file="$state/munge/munged.seed" \
    || die "munged did not start (log: $state/log/munged.log)"
  wait_for 20 munged munge --socket="$munge_socket" -n
}

mysql_client() { mariadb --no-defaults --socket="$mysql_socket" --user=root "$@"; }

start_mariadb() {
  running mariadbd && return 0
  if [ ! -d "$state/mysql/data/mysql" ]; then
    mariadb-install-db --no-defaults --user=root --datadir="$state/mysql/data" \
      --auth-root-authentication-method=socket >"$state/log/mariadb-install.log" 2>&1 \
      || die "mariadb-install-db failed (log: $state/log/mariadb-install.log)"
  fi
  setsid nohup mariadbd --no-defaults --user=root --datadir="$state/mysql/data" \
    --socket="$mysql_socket" --bind-address=127.0.0.1 --port="$mysql_port" \
    --pid-file="$(pidfile mariadbd)" --log-error="$state/log/mariadbd.log" \
    --innodb-buffer-pool-size=64M >/dev/null 2>&1 </dev/null &
  wait_for 60 MariaDB mysql_client -e 'SELECT 1'
  if [ ! -f "$state/mysql/slurm.password" ]; then
    (umask 077; head -c 18 /dev/urandom | base64 | tr -d '/+=' >"$state/mysql/slurm.password")
  fi
  local password
  password=$(cat "$state/mysql/slurm.password")
  mysql_client -e "CREATE USER IF NOT EXISTS 'slurm'@'127.0.0.1' IDENTIFIED BY '$password';
    ALTER USER 'slurm'@'127.0.0.1' IDENTIFIED BY '$password';
    CREATE DATABASE IF NOT EXISTS slurm_acct_db;
    GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';" \
    || die "could not create the accounting database (log: $state/log/mariadbd.log)"
}

start_slurm_daemon() {  # start_slurm_daemon NAME
  running "$1" && return 0
  SLURM_CONF=$conf "$1" >>"$state/log/$1.start.log" 2>&1 \
    || die "$1 did not start (logs: $state/log/$1.log, $state/log/$1.start.log)"
  wait_for 30 "$1" running "$1"
}

add_associations() {
  local sacctmgr=(env SLURM_CONF="$conf" sacctmgr -i -n -P) user
  # whole answers first (grep -q on a pipe would cut sacctmgr off and trip pipefail);
  # sacctmgr stores names in lower case
  grep -qix "$cluster_name" <<<"$("${sacctmgr[@]}" show cluster format=cluster)" \
    || "${sacctmgr[@]}" add cluster "$cluster_name" >/dev/null
  grep -qix "$account" <<<"$("${sacctmgr[@]}" show account format=account)" \
    || "${sacctmgr[@]}" add account "$account" Cluster="$cluster_name" Description="study jobs" >/dev/null
  for user in "${users[@]}"; do
    grep -qix "$account" <<<"$("${sacctmgr[@]}" show assoc format=account where user="$user")" \
      || "${sacctmgr[@]}" add user "$user" Account="$account" Cluster="$cluster_name" >/dev/null
  done
}

link_system_configuration() {
  if [ -L "$system_conf" ] && [ "$(readlink "$system_conf")" = "$conf" ]; then return 0; fi
  if [ -e "$system_conf" ]; then
    log "note: $system_conf exists and is not this cluster's; use SLURM_CONF=$conf for the client commands"
    return 0
  fi
  mkdir -p "$(dirname "$system_conf")"
  ln -s "$conf" "$system_conf"
  touch "$state/run/linked-system-conf"
}

# up and taking jobs (a restart may bring back jobs that were running: mixed or allocated)
node_up() { grep -qxE 'idle|mixed|allocated' <<<"$(SLURM_CONF=$conf sinfo -h -N -o %T)"; }
accounting_answers() { SLURM_CONF=$conf sacct -n -X -S now-1hours -o jobid >/dev/null; }

install_plugin() {
  # the Snakemake executor that submits the study's jobs (the project's `slurm` extra)
  if [ -x "$project/.venv/bin/python" ] &&
     "$project/.venv/bin/python" -c 'import snakemake_executor_plugin_slurm' 2>/dev/null; then
    return 0
  fi
  log "installing the project's slurm extra into $project/.venv (PyPI)"
  # as the checkout's owner, so that a later install without root can update .venv
  local owner as_owner=()
  owner=$(stat -c %U "$project")
  if [ "$owner" != "$(id -un)" ]; then as_owner=(runuser -u "$owner" --); fi
  (cd "$project" && "${as_owner[@]}" bash workflow/run.sh setup &&
     "${as_owner[@]}" .venv/bin/python -m pip install --quiet -e '.[test,slurm]') \
    || die "could not install the slurm extra (pip install -e '.[test,slurm]')"
}

check_state_directory() {
  # root keeps a key and the daemons' configuration here: refuse a directory others control
  mkdir -p "$state"
  [ -O "$state" ] || die "$state is not owned by $(id -un); remove it or set LOCAL_SLURM_DIR"
  case $(stat -c %A "$state") in
    ?????w????|????????w?) die "$state is writable by others; remove it or set LOCAL_SLURM_DIR" ;;
  esac
}

start() {
  check_state_directory
  mkdir -p "$state"/{etc,log,run,munge,mysql,spool/ctld,spool/d}
  chmod 755 "$state/munge"
  install_missing
  start_munge
  start_mariadb
  write_configuration
  start_slurm_daemon slurmdbd
  wait_for 30 slurmdbd env SLURM_CONF="$conf" sacctmgr -n show cluster
  add_associations
  start_slurm_daemon slurmctld
  start_slurm_daemon slurmd
  link_system_configuration
  wait_for 60 "the node (sinfo: idle)" node_up
  wait_for 30 "accounting (sacct)" accounting_answers
  install_plugin
  log "ready: partition '$partition', account '$account', configuration $conf"
  status
}

stop() {
  local index name file pid jobs
  # jobs first: their job steps (slurmstepd) would outlive slurmd
  if running slurmctld; then
    jobs=$(SLURM_CONF=$conf squeue -h -o %i 2>/dev/null || true)
    if [ -n "$jobs" ]; then
      log "cancelling the jobs still queued or running: $(echo $jobs)"
      # shellcheck disable=SC2086
      SLURM_CONF=$conf scancel $jobs || true
      for _ in $(seq 30); do
        [ -z "$(SLURM_CONF=$conf squeue -h -o %i 2>/dev/null)" ] && break
        sleep 1
      done
    fi
  fi
  for ((index = ${#daemons[@]} - 1; index >= 0; index--)); do
    name=${daemons[$index]}
    file=$(pidfile "$name")
    if running "$name"; then
      pid=$(cat "$file")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 30); do kill -0 "$pid" 2>/dev/null || break; sleep 1; done
      if kill -0 "$pid" 2>/dev/null; then
        log "$name (pid $pid) did not stop in 30 s; killing it"
        kill -9 "$pid" 2>/dev/null || true
      fi
      log "stopped $name (pid $pid)"
    fi
    rm -f "$file"
  done
  if [ -f "$state/run/linked-system-conf" ]; then
    rm -f "$system_conf" "$state/run/linked-system-conf"
  fi
}

status() {
  local name answer=0
  for name in "${daemons[@]}"; do
    if running "$name"; then
      echo "$name: running (pid $(cat "$(pidfile "$name")"))"
    else
      echo "$name: not running"
      answer=1
    fi
  done
  if [ -f "$conf" ] && [ "$answer" -eq 0 ]; then
    echo "node: $(SLURM_CONF=$conf sinfo -h -N -o '%N %T cpus=%c memory=%m MB' 2>&1)"
    if accounting_answers 2>/dev/null; then echo "sacct: answers"; else echo "sacct: no answer"; answer=1; fi
    echo "partition: $partition; account: $account; SLURM_CONF=$conf"
  fi
  return "$answer"
}

case ${1:-} in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *) echo "usage: bash workflow/cluster/local-slurm.sh start|stop|status" >&2; exit 2 ;;
esac
