#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, from Debian's packages, for granlabd's Slurm
# executor and its tests: munged, MariaDB, slurmdbd (so that `sacct` works), slurmctld, slurmd.
# No systemd: every daemon is started here and stopped by the PID it wrote. Idempotent.
#   deploy/slurm-dev-cluster.sh up       install what is missing, start what is not running
#   deploy/slurm-dev-cluster.sh down     stop what `up` started
#   deploy/slurm-dev-cluster.sh status   what runs; exit 1 unless the node takes jobs
#   deploy/slurm-dev-cluster.sh env      the line that points Slurm's commands at this cluster
# Its configuration and state live in $GRANLAB_SLURM_DIR (default /var/tmp/granlab-slurm-dev:
# one cluster per machine, whichever checkout starts it); the system's /etc/slurm is not
# touched: commands find the cluster through SLURM_CONF (`eval "$(… env)"`).
# Runs as root (the dev cluster's SlurmUser), as the CI does.
set -euo pipefail
dir=${GRANLAB_SLURM_DIR:-/var/tmp/granlab-slurm-dev}
action=${1:-status}
conf=$dir/slurm.conf
port_base=${GRANLAB_SLURM_PORT_BASE:-16817}  # ctld, slurmd, dbd: not Slurm's defaults
pkgs=(munge slurmctld slurmd slurm-client slurmdbd mariadb-server)

die() { echo "slurm-dev-cluster: $*" >&2; exit 1; }
alive() { [ -s "$1" ] && kill -0 "$(cat "$1" 2>/dev/null)" 2>/dev/null; }  # a daemon may remove its pid file meanwhile
wait_for() {  # wait_for SECONDS WHAT COMMAND...: poll until the command succeeds
  local t=$1 what=$2; shift 2
  for _ in $(seq $((t * 5))); do "$@" >/dev/null 2>&1 && return 0; sleep 0.2; done
  die "$what did not come up in ${t} s (logs: $dir/log)"
}

install_packages() {
  local missing=()
  for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "slurm-dev-cluster: installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

write_config() {
  local node cpus mem
  node=$(hostname -s)
  # NodeName must be this host's short name; CPUs and memory at most what slurmd detects.
  cpus=$(slurmd -C | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p')
  mem=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
  mkdir -p "$dir"/{state,slurmd,log}
  cat >"$conf" <<EOF
# Written by deploy/slurm-dev-cluster.sh; rewritten by every \`up\`.
ClusterName=granlab-dev
SlurmctldHost=$node
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
SlurmctldPort=$port_base
SlurmdPort=$((port_base + 1))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/slurmd
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobRequeue=1
# Ended jobs leave squeue after 10 s (a real cluster: 300), so that the executor's
# sacct path is exercised, and a time limit is enforced within 10 s of its end.
MinJobAge=10
KillWait=5
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
AccountingStoragePort=$((port_base + 2))
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
NodeName=$node CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  cat >"$dir/slurmdbd.conf" <<EOF
AuthType=auth/munge
DbdHost=localhost
DbdPort=$((port_base + 2))
SlurmUser=root
StorageType=accounting_storage/mysql
StorageHost=localhost
StorageUser=root
StorageLoc=granlab_slurm_acct
PidFile=$dir/slurmdbd.pid
LogFile=$dir/log/slurmdbd.log
EOF
  chmod 600 "$dir/slurmdbd.conf"  # slurmdbd refuses a config others can read
  echo "export SLURM_CONF=$conf" >"$dir/env"
}

start_munge() {
  pgrep -x munged >/dev/null && return 0
  install -d -o munge -g munge -m 0755 /run/munge
  [ -f /etc/munge/munge.key ] || runuser -u munge -- mungekey --create
  runuser -u munge -- /usr/sbin/munged
  pgrep -o -x munged >"$dir/munged.pid"
}

start_mariadb() {
  mysqladmin ping >/dev/null 2>&1 && return 0
  install -d -o mysql -g mysql -m 0755 /run/mysqld
  /usr/sbin/mariadbd --user=mysql >>"$dir/log/mariadb.log" 2>&1 &
  echo $! >"$dir/mariadb.pid"
  wait_for 60 MariaDB mysqladmin ping
}

up() {
  [ "$(id -u)" -eq 0 ] || die "run as root (the dev cluster's SlurmUser)"
  install_packages
  write_config
  export SLURM_CONF=$conf
  start_munge
  start_mariadb
  if ! alive "$dir/slurmdbd.pid"; then
    /usr/sbin/slurmdbd  # reads slurmdbd.conf beside $SLURM_CONF
    wait_for 30 slurmdbd sacctmgr -n list cluster
  fi
  sacctmgr -n list cluster format=cluster%40 | grep -qw granlab-dev ||
    sacctmgr -i add cluster granlab-dev >/dev/null
  alive "$dir/slurmctld.pid" || /usr/sbin/slurmctld
  wait_for 30 slurmctld scontrol ping
  alive "$dir/slurmd.pid" || /usr/sbin/slurmd
  wait_for 60 "node $(hostname -s)" node_takes_jobs
  echo "slurm-dev-cluster: up ($(sinfo -h -o '%N %C %m MB'), accounting by slurmdbd)"
  echo "slurm-dev-cluster: eval \"\$($0 env)\" points sbatch/squeue/sacct at it"
}

node_takes_jobs() {
  sinfo -h -N -o '%t' | grep -Eq '^(idle|mix|alloc)$'  # not idle*: a node that does not answer
}

down() {
  # Reverse order of `up`; only what `up` started (a MariaDB or munged of the system's stays).
  for d in slurmd slurmctld slurmdbd mariadb munged; do
    local f=$dir/$d.pid
    if alive "$f"; then
      local pid
      pid=$(cat "$f" 2>/dev/null) || pid=""
      [ -n "$pid" ] && { kill "$pid" 2>/dev/null || true; }
      for _ in $(seq 100); do alive "$f" || break; sleep 0.1; done
      if alive "$f"; then kill -9 "$pid" 2>/dev/null || true; fi
    fi
    rm -f "$f"
  done
  echo "slurm-dev-cluster: down"
}

status() {
  export SLURM_CONF=$conf
  local ok=0
  for d in munged mariadb slurmdbd slurmctld slurmd; do
    if alive "$dir/$d.pid"; then echo "$d: running (pid $(cat "$dir/$d.pid"))"; else echo "$d: not started here"; fi
  done
  [ -f "$conf" ] && node_takes_jobs && ok=1
  [ $ok -eq 1 ] && { echo "node: takes jobs"; return 0; }
  echo "node: does not take jobs"
  return 1
}

case $action in
  up) up ;;
  down) down ;;
  status) status ;;
  env) [ -f "$dir/env" ] || die "not configured: run '$0 up' first"; cat "$dir/env" ;;
  *) die "unknown action '$action' (allowed: up, down, status, env)" ;;
esac
