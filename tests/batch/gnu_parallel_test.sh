#!/usr/bin/env bash
# The GNU parallel fan-out of the README: three shards of a batch run side by side with
# `parallel`, then `bdflat batch --merge`; checks the merged table, and that a rerun of the
# same command skips every model (resume).
#   tests/batch/gnu_parallel_test.sh BDFLAT_EXE
set -euo pipefail
EXE="$(realpath "$1")"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
DATA="$ROOT/tests/data"
fail() { echo "gnu_parallel_test: FAIL: $*" >&2; exit 1; }
command -v parallel >/dev/null || fail "GNU parallel missing (apt-get install parallel; tools/setup.sh installs it)"
TMP="$(mktemp -d /tmp/bdflat-parallel.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT
cat > "$TMP/models.txt" <<LIST
# mesh [cones|- [param options]]
$DATA/cube.obj
$DATA/torus.obj
$DATA/grid_disk.obj - --max-iterations 50
$DATA/tetrahedron.obj
LIST
cd "$TMP"
run() {
  parallel --will-cite -j 2 "$EXE" batch models.txt --out runs --shard {}/3 --quiet --threads 1 ::: 1 2 3
  "$EXE" batch --merge runs
}
run > merge1.txt
grep -q "merged 4 models (3 flat, 0 not flat, 1 error)" merge1.txt || fail "merge: $(cat merge1.txt)"
lines=$(wc -l < runs/results.jsonl)
[[ "$lines" == 4 ]] || fail "results.jsonl has $lines rows, want 4"
[[ $(wc -l < runs/results.csv) == 5 ]] || fail "results.csv: $(cat runs/results.csv)"
grep -q -- "--max-iterations 50" runs/results.csv || fail "the list line's option is not in the row"
before="$(cat runs/shards/*.jsonl | wc -l)"
run > merge2.txt
after="$(cat runs/shards/*.jsonl | wc -l)"
[[ "$before" == "$after" ]] || fail "a rerun ran models again ($before -> $after rows)"
grep -q "merged 4 models" merge2.txt || fail "second merge: $(cat merge2.txt)"
echo "gnu_parallel_test: ok ($(cat merge1.txt))"
