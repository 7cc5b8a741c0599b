#!/usr/bin/env bash
# Compare bdflat's SOCP solver with ECOS (Debian r-cran-ecosolver) on the synthetic
# V1-shaped problem (bench/synthetic_socp.h) exported to CBF.
#   bench/run_ecos_compare.sh [BUILD_DIR] [TRIANGLES...]     (default: build, 10000 100000)
# Needs the targets bdflat and bdflat_bench_ipm built in BUILD_DIR, and Rscript with
# ECOSolveR (apt-get install -y r-cran-ecosolver). Work files go to $BDFLAT_ECOS_DIR
# (default /tmp/bdflat_ecos_compare). ECOS needs ~3+ minutes at 100K triangles.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build}"
shift || true
SIZES=("$@")
[[ ${#SIZES[@]} -eq 0 ]] && SIZES=(10000 100000)
WORK="${BDFLAT_ECOS_DIR:-/tmp/bdflat_ecos_compare}"
mkdir -p "$WORK"
EXPORT="$BUILD/bench/bdflat_bench_ipm"
BDFLAT="$BUILD/tools/bdflat"
for exe in "$EXPORT" "$BDFLAT"; do
  [[ -x "$exe" ]] || { echo "missing $exe (build targets bdflat and bdflat_bench_ipm)" >&2; exit 2; }
done
command -v Rscript > /dev/null || { echo "Rscript missing: apt-get install -y r-cran-ecosolver" >&2; exit 2; }

for n in "${SIZES[@]}"; do
  cbf="$WORK/synthetic_$n.cbf"
  [[ -s "$cbf" ]] || "$EXPORT" --write-cbf "$cbf" --triangles "$n"
  echo "== $n triangles: $cbf ($(du -h "$cbf" | cut -f1))"
  set +e
  "$BDFLAT" socp "$cbf" --json > "$WORK/bdflat_$n.json"
  rc_ours=$?
  Rscript "$ROOT/bench/ecos_cbf.R" "$cbf" > "$WORK/ecos_$n.json"
  rc_ecos=$?
  set -e
  python3 - "$WORK/bdflat_$n.json" "$WORK/ecos_$n.json" "$rc_ours" "$rc_ecos" <<'EOF'
import json, sys
ours, ecos = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
po, pe = ours["objective"], ecos["objective"]
to, te = ours["seconds"], ecos["ecos_runtime_s"]
print(f"  bdflat: {ours['status']:<22} obj {po:.10f}  {ours['iterations']:3d} it  {to:8.2f} s"
      f"  ({to / max(1, ours['iterations']):.3f} s/it)  exit {sys.argv[3]}")
print(f"  ECOS:   {ecos['status']:<22} obj {pe:.10f}  {ecos['iterations']:3d} it  {te:8.2f} s"
      f"  ({te / max(1, ecos['iterations']):.3f} s/it)")
print(f"  time ratio ECOS/bdflat = {te / to:.2f}x;  objective |diff| = {abs(po - pe):.3e}"
      f" (rel {abs(po - pe) / max(1.0, abs(pe)):.3e})")
EOF
done
