#!/usr/bin/env bash
# A real one-node Slurm cluster on localhost (Debian slurm-wlm: slurmctld + slurmd,
# proctrack/linuxproc, task/none, no cgroups, auth/none so no munge key is needed), all
# state in a temporary folder: submits tools/slurm/submit.sh (an array of 2 shards and a
# dependent merge job) over four small models of tests/data, waits (bounded), checks the
# merged table, and always shuts the cluster down. Needs root (slurmd runs jobs as any user).
#   tests/batch/slurm_cluster_test.sh BDFLAT_EXE
set -euo pipefail
EXE="$(realpath "$1")"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
DATA="$ROOT/tests/data"
fail() { echo "slurm_cluster_test: FAIL: $*" >&2; exit 1; }

[[ $(id -u) -eq 0 ]] || fail "must run as root (slurmd starts jobs as the submitting user)"
for t in slurmctld slurmd; do [[ -x /usr/sbin/$t ]] || fail "/usr/sbin/$t missing (apt-get install slurm-wlm; tools/setup.sh installs it)"; done
for t in sbatch squeue sinfo scontrol python3; do command -v $t >/dev/null || fail "$t missing"; done

TMP="$(mktemp -d /tmp/bdflat-slurm.XXXXXX)"
export SLURM_CONF="$TMP/slurm.conf"
cleanup() {
  local rc=$?
  scontrol shutdown >/dev/null 2>&1 || true
  for pidfile in "$TMP/slurmd.pid" "$TMP/slurmctld.pid"; do
    [[ -f "$pidfile" ]] || continue
    pid="$(cat "$pidfile")"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if ((rc != 0)); then
    for f in "$TMP"/slurmctld.log "$TMP"/slurmd.log "$TMP"/out/slurm/*.log; do
      [[ -f "$f" ]] && { echo "--- $f (last 15 lines)"; tail -n 15 "$f"; } >&2
    done
  fi
  rm -rf "$TMP"
  exit $rc
}
trap cleanup EXIT INT TERM

# Two free TCP ports for slurmctld and slurmd.
read -r PCTL PD < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
HOST="$(hostname -s)"
mkdir -p "$TMP/state" "$TMP/spool"
cat > "$SLURM_CONF" <<CONF
ClusterName=bdflattest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PCTL
SlurmdPort=$PD
SlurmUser=root
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=1
MinJobAge=300
StateSaveLocation=$TMP/state
SlurmdSpoolDir=$TMP/spool
SlurmctldPidFile=$TMP/slurmctld.pid
SlurmdPidFile=$TMP/slurmd.pid
SlurmctldLogFile=$TMP/slurmctld.log
SlurmdLogFile=$TMP/slurmd.log
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
/usr/sbin/slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
/usr/sbin/slurmd -f "$SLURM_CONF" -N "$HOST" || fail "slurmd did not start"
for i in $(seq 60); do
  state="$(sinfo -h -N -o '%T' 2>/dev/null | head -1)"
  [[ "$state" == idle ]] && break
  sleep 0.5
done
[[ "$state" == idle ]] || fail "node not idle after 30 s (state '$state')"

# Four models: cube + cube_Th_hat (found next to it), torus and grid_disk (no cones: flat
# interior), tetrahedron (closed genus 0 without cones: Gauss-Bonnet fails, an error row).
mkdir -p "$TMP/data"
cp "$DATA"/{cube.obj,cube_Th_hat,torus.obj,grid_disk.obj,tetrahedron.obj} "$TMP/data/"
cd "$TMP"
ids="$(BDFLAT="$EXE" "$ROOT/tools/slurm/submit.sh" 2 "$TMP/out" "$TMP/data" --time-limit 60)"
echo "$ids"
merge="$(awk '/^merge/ {print $2}' <<<"$ids")"
[[ -n "$merge" ]] || fail "no merge job id from submit.sh"
for i in $(seq 240); do
  st="$(scontrol show job "$merge" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')"
  [[ "$st" == COMPLETED || "$st" == FAILED || "$st" == CANCELLED ]] && break
  sleep 0.5
done
[[ "$st" == COMPLETED ]] || fail "merge job $merge: state '$st' after 120 s"

csv="$TMP/out/results.csv"
[[ -f "$csv" ]] || fail "no $csv"
[[ -f "$TMP/out/summary.md" ]] || fail "no summary.md"
[[ -f "$TMP/out/shards/1-of-2.jsonl" && -f "$TMP/out/shards/2-of-2.jsonl" ]] || fail "missing shard rows"
python3 - "$csv" <<'PY'
import csv, sys
rows = {r["name"]: r for r in csv.DictReader(open(sys.argv[1]))}
want = {"data/cube": "flat", "data/torus": "flat", "data/grid_disk": "flat", "data/tetrahedron": "error"}
assert set(rows) == set(want), f"models {sorted(rows)}"
for name, status in want.items():
    assert rows[name]["status"] == status, f"{name}: {rows[name]['status']} ({rows[name]['message']})"
assert sorted(r["shard"] for r in rows.values()) == ["1/2", "1/2", "2/2", "2/2"], [r["shard"] for r in rows.values()]
assert "Gauss-Bonnet" in rows["data/tetrahedron"]["message"], rows["data/tetrahedron"]["message"]
for name in ("data/cube", "data/torus", "data/grid_disk"):
    assert float(rows[name]["peak_memory_mb"]) > 0 and rows[name]["output"].endswith(".obj")
print("slurm_cluster_test: merged table ok:", {n: r["status"] for n, r in sorted(rows.items())})
PY
