#!/usr/bin/env bash
# A real one-node Slurm cluster on localhost, for tests: Debian's slurm-wlm and munge, every
# file (munge key and socket, slurm.conf, state, spool, logs, pid files) inside one folder,
# on two free ports chosen at start. Nothing outside the folder is touched, so a test never meets
# the machine's own Slurm, if it has one.
#   one_node_slurm.sh start DIR   start munged, slurmctld and slurmd; wait until the node is idle
#   one_node_slurm.sh stop DIR    stop them (by their pid files)
# After start, every client command needs SLURM_CONF=DIR/slurm.conf.
# Any failure to start exits non-zero with the reason and the daemon's log: a test that
# needs the cluster fails, it never skips.
set -euo pipefail

die() {
  echo "one_node_slurm: $*" >&2
  exit 1
}

start() {
  local dir=$1 user host node_line
  for tool in munged munge unmunge slurmctld slurmd sinfo slurmd; do
    command -v "$tool" >/dev/null || [ -x "/usr/sbin/$tool" ] || die "cannot start Slurm: '$tool' is not installed (Debian: apt-get install slurm-wlm munge)"
  done
  export PATH=$PATH:/usr/sbin
  mkdir -p "$dir"/{munge,state,spool,log}
  chmod 700 "$dir" "$dir/munge"
  user=$(id -un)
  host=$(hostname -s)

  # munge: its own key and socket (the client side finds the socket through AuthInfo).
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed" --force ||
    die "munged did not start: $(tail -5 "$dir/log/munged.log" 2>/dev/null)"
  munge -S "$dir/munge/munge.socket" -n | unmunge -S "$dir/munge/munge.socket" | grep -q "STATUS: *Success" ||
    die "munge does not work: a credential made on $dir/munge/munge.socket did not decode"

  # Two free ports, so that two test runs (or the machine's own Slurm) never meet.
  local port="" candidate
  for _ in $(seq 1 50); do
    candidate=$((20000 + RANDOM % 20000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$candidate") 2>/dev/null && ! (exec 3<>"/dev/tcp/127.0.0.1/$((candidate + 1))") 2>/dev/null; then
      port=$candidate
      break
    fi
  done
  [ -n "$port" ] || die "found no two free ports for slurmctld and slurmd"

  # The node line exactly as slurmd measures this machine.
  node_line=$(slurmd -C | head -1)
  [[ $node_line == NodeName=* ]] || die "slurmd -C printed no node line: $node_line"
  cat > "$dir/slurm.conf" <<CONF
ClusterName=bodyspace-test
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
KillWait=10
InactiveLimit=0
MinJobAge=300
SlurmctldTimeout=30
SlurmdTimeout=30
$node_line State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$dir/slurm.conf" || die "slurmctld did not start: $(tail -5 "$dir/log/slurmctld.log" 2>/dev/null)"
  slurmd -f "$dir/slurm.conf" || die "slurmd did not start: $(tail -5 "$dir/log/slurmd.log" 2>/dev/null)"
  local i state
  for i in $(seq 1 60); do
    state=$(sinfo -h -o %t 2>/dev/null || true)
    [ "$state" = idle ] && { echo "one_node_slurm: node $host idle ($dir/slurm.conf)"; return 0; }
    sleep 0.5
  done
  die "the node did not become idle in 30 s (sinfo: '${state:-no answer}'); slurmctld: $(tail -3 "$dir/log/slurmctld.log" 2>/dev/null); slurmd: $(tail -3 "$dir/log/slurmd.log" 2>/dev/null)"
}

stop() {
  local dir=$1 f pid
  for f in slurmd.pid slurmctld.pid munge/munged.pid; do
    [ -f "$dir/$f" ] || continue
    pid=$(cat "$dir/$f")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
}

case "${1:-}" in
  start) start "${2:?DIR}" ;;
  stop) stop "${2:?DIR}" ;;
  *) die "usage: one_node_slurm.sh start|stop DIR" ;;
esac
