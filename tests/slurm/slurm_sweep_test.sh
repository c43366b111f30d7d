#!/bin/bash
# The smoke sweep on a real Slurm: starts munge, slurmctld and slurmd for this machine alone
# (configuration, key, state and logs in a temporary folder, ports chosen free), submits
# experiments/sweeps/smoke.json as a 4-task array with the dependent merge job
# (experiments/slurm/submit.sh), waits, and checks that the merged table equals the one of a local
# run. The daemons are stopped and the folder removed at the end, whatever happens.
#   slurm_sweep_test.sh FBM SOURCE_DIR        (exit 77: skipped, Slurm or munge not installed)
set -uo pipefail
fbm=$1 src=$2
for c in munged mungekey slurmctld slurmd sbatch squeue scancel sinfo; do
  if ! command -v "$c" > /dev/null; then
    echo "SKIP: $c not found (./fbm.sh test installs slurmctld, slurmd, slurm-client and munge)"
    exit 77
  fi
done
d=$(mktemp -d /tmp/fbm-slurm.XXXXXX)
export SLURM_CONF=$d/slurm.conf
fail() {
  echo "FAIL: $*"
  for f in "$d"/slurmctld.log "$d"/slurmd.log "$d"/munged.log "$d"/sweep/slurm-*.out; do
    [ -f "$f" ] && { echo "--- $f"; tail -n 20 "$f"; }
  done
  exit 1
}
cleanup() {
  squeue -h -o %i 2> /dev/null | xargs -r scancel 2> /dev/null
  for p in slurmd slurmctld munged; do
    [ -f "$d/$p.pid" ] && kill "$(cat "$d/$p.pid")" 2> /dev/null
  done
  sleep 0.5
  for p in slurmd slurmctld munged; do
    [ -f "$d/$p.pid" ] && kill -9 "$(cat "$d/$p.pid")" 2> /dev/null
  done
  rm -rf "$d"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# Two free TCP ports.
free_port() {
  local p
  for _ in $(seq 200); do
    p=$(( 20000 + RANDOM % 40000 ))
    if ! (echo > "/dev/tcp/127.0.0.1/$p") 2> /dev/null; then echo "$p"; return; fi
  done
  echo 0
}
ctld_port=$(free_port)
slurmd_port=$(free_port)
[ "$slurmd_port" = "$ctld_port" ] && slurmd_port=$(( ctld_port + 1 ))

mkdir -p "$d/state" "$d/spool"
mungekey --create --keyfile "$d/munge.key" > /dev/null 2>&1 || fail "mungekey"
chmod 600 "$d/munge.key"
munged --force --key-file="$d/munge.key" --socket="$d/munge.sock" --pid-file="$d/munged.pid" \
  --log-file="$d/munged.log" --seed-file="$d/munge.seed" || fail "munged did not start"
host=$(hostname -s)
user=$(id -un)
cat > "$SLURM_CONF" <<CONF
ClusterName=fbmtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$d/munge.sock
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=fbm Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 60); do
  sinfo -h -o %T 2> /dev/null | grep -q idle && break
  sleep 0.5
done
sinfo -h -o %T 2> /dev/null | grep -q idle || fail "the node did not come up: $(sinfo 2>&1)"
echo "slurm up: $(sinfo -h -o '%P %T %N')"

spec=$src/experiments/sweeps/smoke.json
"$fbm" sweep "$spec" --out "$d/local" > /dev/null 2>&1 || fail "the local sweep"
"$fbm" sweep merge "$d/local" -o "$d/local/table.csv" --pair-by method > /dev/null || fail "the local merge"

ids=$(cd "$d" && "$src/experiments/slurm/submit.sh" "$spec" "$d/sweep" 4 "$fbm" --pair-by method) || fail "submit.sh"
echo "submitted array and merge: $ids"
for _ in $(seq 600); do
  [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -o %i 2> /dev/null)" ] || fail "jobs still queued after 300 s: $(squeue 2>&1)"
for i in 1 2 3 4; do
  [ -s "$d/sweep/tasks-$i-of-4.jsonl" ] || fail "array task $i wrote no lines"
done
[ -f "$d/sweep/table.csv" ] || fail "the merge job wrote no table"
cmp "$d/local/table.csv" "$d/sweep/table.csv" || fail "the table from Slurm differs from the local run's"
cmp "$d/local/table_paired.csv" "$d/sweep/table_paired.csv" || fail "the paired table from Slurm differs"
echo "PASS: 4 array tasks and the merge job on Slurm give the local run's tables ($(wc -l < "$d/sweep/table.csv") lines)"
