#!/usr/bin/env bash
# Bring up a single-node Slurm cluster on this machine (Debian's slurm-wlm
# and munge: controller and node daemon on localhost, private ports, state
# and sockets in a temporary folder), run a shipped sweep as a job array of
# SHARDS shards with `sbatch --array`, merge them with `caster sweep merge`,
# and check the merged outputs are byte-identical to a single run. Cleans up
# after itself (daemons stopped, folder removed) however it ends.
#
#   scripts/slurm/run-sweep-on-slurm.sh [SWEEP_FILE] [SHARDS]
#
# CASTER names the binary (default target/debug/caster, what CI builds).
# Installs slurm-wlm and munge with apt-get if slurmctld is missing (root).
set -euo pipefail
cd "$(dirname "$0")/../.."
repo=$PWD
sweep=$(realpath "${1:-scenes/sweeps/engine-steering.toml}")
shards=${2:-3}
caster=$(realpath "${CASTER:-target/debug/caster}")
name=$(basename "$sweep" .toml)

if ! command -v slurmctld >/dev/null; then
  echo "== installing slurm-wlm and munge"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

d=$(mktemp -d /tmp/caster-slurm.XXXXXX)
chmod 755 "$d"
cleanup() {
  for p in slurmd slurmctld munged; do
    [ -f "$d/$p.pid" ] && kill "$(cat "$d/$p.pid")" 2>/dev/null || true
  done
  sleep 1
  rm -rf "$d"
}
trap cleanup EXIT

echo "== munge (socket $d/munge.sock)"
mkdir -p "$d/munge" "$d/state" "$d/spool" "$d/work" "$d/single"
chmod 700 "$d/munge"
dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$d/munge/munge.key"
munged --force --key-file="$d/munge/munge.key" --socket="$d/munge.sock" \
  --pid-file="$d/munged.pid" --log-file="$d/munged.log" --seed-file="$d/munge/seed"

export SLURM_CONF="$d/slurm.conf"
cpus=$(nproc)
cat > "$SLURM_CONF" <<CONF
ClusterName=caster
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge.sock
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=caster Nodes=localhost Default=YES MaxTime=30 State=UP
CONF

echo "== slurmctld and slurmd"
slurmctld
slurmd -N localhost
for _ in $(seq 60); do
  state=$(sinfo -h -n localhost -o %t 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 1
done
sinfo
[ "$state" = idle ] || { echo "the node never came up ($state)"; cat "$d"/slurm*.log; exit 1; }

echo "== $name as a job array of $shards shards"
cd "$d/work"
CASTER="$caster" sbatch --wait --quiet --array=1-"$shards" --time=20 \
  --export=ALL,CASTER="$caster" "$repo/scripts/slurm/sweep-array.sbatch" "$sweep" \
  || { echo "the job array failed"; cat slurm-*.out; exit 1; }
ls -d target/sweeps/"$name"/shard-*-of-"$shards"
"$caster" sweep merge --no-rrd --out "$d/merged" target/sweeps/"$name"/shard-*-of-"$shards"

echo "== the single run"
"$caster" sweep "$sweep" --out "$d/single" --fresh --no-rrd >/dev/null

echo "== merged against single, byte for byte"
(cd "$d/single" && find . -type f ! -name progress.csv | sort) > "$d/single.list"
(cd "$d/merged" && find . -type f ! -name progress.csv | sort) > "$d/merged.list"
diff "$d/single.list" "$d/merged.list"
n=0
while read -r f; do
  cmp "$d/single/$f" "$d/merged/$f"
  n=$((n + 1))
done < "$d/single.list"
echo "Slurm sweep: $shards shards merged to the single run's $n files, byte for byte."
