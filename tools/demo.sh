#!/usr/bin/env bash
# README command 1: install what is missing (tools/setup.sh), build (Release), then run the
# main job on a bundled mesh: V1 bounded-distortion parametrization of the cube with its
# eight 3pi/2 cones (tests/data/cube.obj + cube_Th_hat), writing out/cube_uv.obj and
# out/cube_report.json, and check the result with the independent verify_uv.py if present.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/tools/setup.sh"
BUILD_DIR="${BDFLAT_BUILD_DIR:-$ROOT/build}"
OUT="$ROOT/out"
mkdir -p "$OUT"
MESH="$ROOT/tests/data/cube.obj"
CONES="$ROOT/tests/data/cube_Th_hat"
"$BUILD_DIR/tools/bdflat" param "$MESH" --cones "$CONES" -o "$OUT/cube_uv.obj" \
  --report "$OUT/cube_report.json"
echo "[demo] wrote $OUT/cube_uv.obj and $OUT/cube_report.json"
VERIFY="$ROOT/../shared/tools/verify_uv.py"
if [[ -f "$VERIFY" ]]; then
  # verify_uv.py takes cones as '<index> <angle>' lines; the Th_hat has one angle per vertex.
  awk '{ printf "%d %s\n", NR - 1, $1 }' "$CONES" > "$OUT/cube_cones.txt"
  python3 "$VERIFY" "$MESH" "$OUT/cube_uv.obj" --cones "$OUT/cube_cones.txt" --angle-tol 1e-8
  echo
  echo "[demo] verify_uv.py: valid"
fi
