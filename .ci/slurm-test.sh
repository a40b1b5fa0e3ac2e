#!/usr/bin/env bash
# A real single-node Slurm runs the scripts `railnoise slurm` writes (issue #15).
#
# Installs Debian's slurm-wlm and munge if missing (needs root), starts munged, slurmctld and
# slurmd on localhost directly (no systemd) with a throw-away configuration, key and state in
# a temporary folder (nothing under /etc is changed), writes the scripts of a 3-shard run of a
# tiny scenario, submits them, waits, and checks that the merged results equal an unsharded
# run byte for byte. Stops the daemons it started (by their pid files) and removes the folder.
#
#   RAILNOISE_BIN=path/to/railnoise  the binary (default: cargo build, debug profile)
#   RAILNOISE_SLURM_MODEL=fe         run the FE chain (3 bands, level 0; minutes) instead of
#                                    the analytic path (seconds)
#   RAILNOISE_SLURM_KEEP=1           keep the temporary folder (logs) for a post-mortem
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
say() { echo "slurm-test: $*"; }
t0=$(date +%s)

BIN="${RAILNOISE_BIN:-}"
if [ -z "$BIN" ]; then
  cargo build -q -p railnoise --bin railnoise --locked
  BIN="${CARGO_TARGET_DIR:-$ROOT/target}/debug/railnoise"
fi
BIN=$(readlink -f "$BIN")

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  if [ "$(id -u)" != 0 ]; then
    say "slurm-wlm and munge are not installed and this is not root: apt-get install slurm-wlm munge"
    exit 1
  fi
  say "installing slurm-wlm and munge (Debian)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get -y -q install slurm-wlm munge >/dev/null ||
    { apt-get -q update >/dev/null && apt-get -y -q install slurm-wlm munge >/dev/null; }
fi

W=$(mktemp -d /tmp/railnoise-slurm.XXXXXX)
chmod 755 "$W"
mkdir -p "$W"/{state,spool,log,munge}
chmod 700 "$W/munge"
stop() {
  for p in slurmd slurmctld munged; do
    if [ -s "$W/$p.pid" ]; then
      kill "$(cat "$W/$p.pid")" 2>/dev/null || true
    fi
  done
  sleep 1
  if [ "${RAILNOISE_SLURM_KEEP:-}" = 1 ]; then
    say "kept $W"
  else
    rm -rf "$W"
  fi
}
trap stop EXIT

# munge: an own key and socket, so a system munged (if any) is left alone
dd if=/dev/urandom of="$W/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$W/munge/munge.key"
SOCK="$W/munge/munge.socket"
munged --force --socket="$SOCK" --key-file="$W/munge/munge.key" \
  --pid-file="$W/munged.pid" --log-file="$W/log/munged.log" --seed-file="$W/munge/seed"

HOST=$(hostname -s)
CPUS=$(nproc)
cat >"$W/slurm.conf" <<EOF
ClusterName=railnoise-test
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCK
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
SlurmctldPort=${RAILNOISE_SLURMCTLD_PORT:-16817}
SlurmdPort=${RAILNOISE_SLURMD_PORT:-16818}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
SlurmdTimeout=60
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=8000 State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$W/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then break; fi
  sleep 1
done
if ! sinfo -h -o '%T' | grep -qE '^(idle|mixed|allocated)'; then
  say "the node did not come up:"; sinfo || true; tail -n 20 "$W"/log/*.log || true
  exit 1
fi
say "slurm up ($(sinfo -h -o '%P %D %c %T') after $(($(date +%s) - t0)) s)"

# the scenario: the seed's bands cut to a few, one receiver set
SCEN="$W/tiny.toml"
"$BIN" scenario show >"$SCEN"
MODEL="${RAILNOISE_SLURM_MODEL:-analytic}"
python3 - "$SCEN" "$MODEL" <<'EOF'
import re, sys
p, model = sys.argv[1], sys.argv[2]
s = open(p).read()
lo, hi = ("100.0", "160.0") if model == "fe" else ("250.0", "1000.0")
s = re.sub(r"(?m)^from_hz = .*$", "from_hz = " + lo, s, count=1)
s = re.sub(r"(?m)^to_hz = .*$", "to_hz = " + hi, s, count=1)
if model == "fe":
    s = re.sub(r"(?m)^infinite_element_order = .*$", "infinite_element_order = 2", s, count=1)
open(p, "w").write(s)
EOF
RUN_OPTS=(--model "$MODEL")
if [ "$MODEL" = fe ]; then
  RUN_OPTS+=(--level 0 --wheel-h 0.08 --rail-h 0.2 --no-vtu)
fi

OUT="$W/sharded"
"$BIN" slurm "$SCEN" --shards 3 --cpus-per-task 1 --time 30:00 --mem 2G --partition debug \
  --out "$OUT" -- "${RUN_OPTS[@]}"
sub=$(bash "$OUT/slurm/submit.sh")
say "$sub"
array=$(sed -n 's/.*shards job \([0-9]*\).*/\1/p' <<<"$sub")
merge=$(sed -n 's/.*merge job \([0-9]*\).*/\1/p' <<<"$sub")
[ -n "$array" ] && [ -n "$merge" ] || { say "cannot read the job ids"; exit 1; }

deadline=$(($(date +%s) + ${RAILNOISE_SLURM_TIMEOUT:-900}))
while squeue -h -j "$array,$merge" 2>/dev/null | grep -q .; do
  if [ "$(date +%s)" -gt "$deadline" ]; then
    say "timed out:"; squeue; exit 1
  fi
  sleep 2
done
state() { scontrol -o show job "$1" | grep -o 'JobState=[A-Z_]*' | sort -u | tr '\n' ' '; }
say "shards: $(state "$array")merge: $(state "$merge")"
if [ "$(state "$array")" != "JobState=COMPLETED " ] || [ "$(state "$merge")" != "JobState=COMPLETED " ]; then
  say "a job did not complete; logs:"
  tail -n 30 "$OUT"/slurm/logs/* || true
  exit 1
fi
say "merge log: $(cat "$OUT"/slurm/logs/merge-*.out)"

WHOLE="$W/whole"
"$BIN" run "$SCEN" --out "$WHOLE" "${RUN_OPTS[@]}" >/dev/null
status=0
if [ "$MODEL" = fe ]; then
  files=(receivers.csv response.csv)
else
  files=()
  for f in "$WHOLE"/*.csv; do files+=("$(basename "$f")"); done
  files+=(results.json)
fi
for f in "${files[@]}"; do
  cmp "$OUT/$f" "$WHOLE/$f" || status=1
done
[ "$status" = 0 ] || { say "merged results differ from the unsharded run"; exit 1; }
say "merged results equal the unsharded run (${#files[@]} files, $MODEL, $(($(date +%s) - t0)) s)"
