#!/usr/bin/env bash
# Peak memory of `bdflat param` at 100K and 270K triangles (issue 19: goal <= 4 GB at 270K):
# bff-input/kitten.obj (106K faces, genus 1, no cones) and common-3d-test-models/
# igea_triangles.ply (269K faces, genus 0, automatic cones), each for a few SCP iterations
# (the factor, the largest allocation, exists from the first one). Prints one line per model
# with the report's memory block. Usage: bench/peak_memory.sh [BUILD_DIR] [SCP_ITERATIONS]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build}"
ITERS="${2:-2}"
DATA="${BDFLAT_SHARED_DATA:-$ROOT/../shared/data}"
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
run() {
  local name="$1"; shift
  /usr/bin/time -f "%M" -o "$OUT/$name.maxrss" "$BUILD/tools/bdflat" param "$@" -o "$OUT/$name.obj" \
    --report "$OUT/$name.json" --max-iterations "$ITERS" --quiet 2>"$OUT/$name.err" || true
  python3 - "$OUT/$name.json" "$OUT/$name.maxrss" "$name" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
rss = int(open(sys.argv[2]).read().split()[-1]) / 1024
m, s = j["memory"], j["summary"]
print(f"{sys.argv[3]}: faces {j['input']['faces']}, {s['status']} after {s['scp_iterations']} SCP "
      f"iterations, {s['seconds']:.1f} s; peak RSS {m['peak_rss_mib']:.0f} MiB (report VmHWM), "
      f"{rss:.0f} MiB (wait4), peak virtual {m['peak_virtual_mib']:.0f} MiB")
PY
}
run kitten-106K "$DATA/bff-input/kitten.obj"
run igea-270K "$DATA/common-3d-test-models/igea_triangles.ply" --auto-cones
