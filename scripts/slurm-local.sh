#!/bin/bash
# A real Slurm run of README's sharded sweep (issue 17): starts a one-node Slurm on this machine
# (Debian's slurm-wlm and munge; slurm.conf for this host with its cores, a fresh munge key,
# munged, slurmctld and slurmd, every file under one mktemp directory), submits the job array
# with 8 shards of a real sweep, waits, merges, and compares the merged bytes with the unsharded
# sweep's. The daemons it started are stopped by their pids on every exit (trap). The logs of
# failed tasks are printed.
#
#   scripts/slurm-local.sh [path/to/xval]      (default target/release/xval; run as root or
#                                              with sudo rights: it installs the packages)
# Transcript of a run: docs/slurm-run.txt.
set -euo pipefail

XVAL=$(realpath "${1:-target/release/xval}")
N=8
SWEEP=(sweep cart-pole --t-end 2 --dt 1/15,1/30,1/60,1/120,1/240 --substeps 1,2 --quiet)
sudo=$([ "$(id -u)" = 0 ] || echo sudo)

if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi
# Debian installs them under /usr/sbin, not always on a user's PATH.
PATH=$PATH:/usr/sbin

D=$(mktemp -d /tmp/xval-slurm.XXXXXX)
chmod 0755 "$D"
PIDS=()
stop() {
  local rc=$?
  for pid in "${PIDS[@]}"; do
    $sudo kill "$pid" 2>/dev/null || true
  done
  for pid in "${PIDS[@]}"; do
    while $sudo kill -0 "$pid" 2>/dev/null; do sleep 0.2; done
  done
  if [ "$rc" != 0 ]; then
    echo "slurm-local: failed (exit $rc); daemon logs:" >&2
    for log in "$D"/munged.log "$D"/slurmctld.log "$D"/slurmd.log; do
      if [ -f "$log" ]; then echo "--- $log" >&2; tail -n 30 "$log" >&2; fi
    done
  fi
  $sudo rm -rf "$D"
  exit "$rc"
}
trap stop EXIT

host=$(hostname -s)
cores=$(nproc)
# Ports away from Slurm's defaults, so a Slurm already on the machine is left alone.
ctld_port=$((16817 + RANDOM % 1000))
mkdir -p "$D"/state "$D"/spool "$D"/logs "$D"/work/shards "$D"/munge
chmod 0700 "$D"/munge

# munge: a fresh key (readable by its owner only), its socket inside $D.
dd if=/dev/urandom of="$D"/munge/munge.key bs=1024 count=1 status=none
chmod 0400 "$D"/munge/munge.key
$sudo munged --foreground --force --key-file="$D"/munge/munge.key \
  --socket="$D"/munge/munge.socket --pid-file="$D"/munge/munged.pid \
  --seed-file="$D"/munge/munge.seed --log-file="$D"/munged.log >/dev/null 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$D"/munge/munge.socket ] && break; sleep 0.1; done

cat > "$D"/slurm.conf <<CONF
ClusterName=xval-local
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$((ctld_port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$D/munge/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/slurmctld.log
SlurmdLogFile=$D/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
ReturnToService=2
NodeName=$host CPUs=$cores State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$D"/slurm.conf

$sudo env SLURM_CONF="$SLURM_CONF" slurmctld -D -i -f "$SLURM_CONF" >/dev/null 2>&1 &
PIDS+=($!)
$sudo env SLURM_CONF="$SLURM_CONF" slurmd -D -f "$SLURM_CONF" >/dev/null 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do
  sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 0.2
done
sinfo
echo "slurm-local: munged, slurmctld, slurmd running (pids ${PIDS[*]}), state in $D"

cd "$D"/work
# The unsharded sweep, the bytes the merge must give.
"$XVAL" "${SWEEP[@]}" --json --no-timings > unsharded.json

# README's array: each task writes into a directory of its own, then moves its shard file
# into shards/ (one probe and temporary file per task, whatever the writer names them).
cat > array.sh <<JOB
#!/bin/bash
#SBATCH --job-name=xval-sweep
#SBATCH --array=0-$((N - 1))
#SBATCH --cpus-per-task=1
#SBATCH --output=$D/logs/task-%a.out
set -e
I=\$SLURM_ARRAY_TASK_ID
mkdir -p $D/work/tasks/\$I
"$XVAL" ${SWEEP[*]} --shard \$I/$N --out $D/work/tasks/\$I
mv $D/work/tasks/\$I/shard-\$I-of-$N.jsonl $D/work/shards/
JOB
started=$(date +%s.%N)
set +e
timeout 300 sbatch --wait array.sh
rc=$?
set -e
ended=$(date +%s.%N)
echo "array of $N tasks: sbatch --wait exit $rc after $(echo "$ended - $started" | bc) s"
failed=0
for I in $(seq 0 $((N - 1))); do
  if [ ! -f shards/shard-$I-of-$N.jsonl ]; then
    failed=1
    echo "--- task $I failed; its log ($D/logs/task-$I.out):"
    cat "$D"/logs/task-$I.out 2>/dev/null || echo "(no log)"
  fi
done
[ "$rc" = 0 ] && [ "$failed" = 0 ] || exit 1
ls shards
"$XVAL" merge shards --json --no-timings > merged.json
cmp merged.json unsharded.json
echo "merged $N shards: $(wc -c < merged.json) bytes, identical to the unsharded sweep's (cmp)"
