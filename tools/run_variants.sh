#!/usr/bin/env bash
# Runs `bdflat param` with the variants V2-V5 [CLW16 §8.1] on closed cone-prescribed models and
# on cone-free disks of ../shared/data, verifies each output with verify_uv.py --angle-tol 1e-8,
# and prints a Markdown table: variant, model, faces, SCP iterations, seconds, max sqrt(tau),
# max sigma_a, status, verified. V5 projects a reference map into its default bound sigma <= 3.5:
# the mesh's own vt for penner-closed-myles (a peer's seamless UV), else the V1 output of the same
# model (run first, into OUT_DIR/<tag>_v1.obj).
# Usage: tools/run_variants.sh [OUT_DIR]   (env: BDFLAT, VARIANTS, MODELS, TIME_LIMIT, THREADS,
#   EXTRA_ARGS: more `bdflat param` arguments for every run, e.g. "--min-change-below 0";
#   SAVE_METRIC=1: also --save-metric OUT_DIR/<tag>.metric, to resume with --initial-metric)
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DATA="${BDFLAT_SHARED_DATA:-$ROOT/../shared/data}"
VERIFY="${BDFLAT_VERIFY:-$ROOT/../shared/tools/verify_uv.py}"
BDFLAT="${BDFLAT:-$ROOT/build/tools/bdflat}"
OUT="${1:-$ROOT/out/variants}"
VARIANTS="${VARIANTS:-v2 v3 v4 v5}"
TIME_LIMIT="${TIME_LIMIT:-300}"
THREADS="${THREADS:-2}"
EXTRA_ARGS="${EXTRA_ARGS:-}"
SAVE_METRIC="${SAVE_METRIC:-0}"
MODELS="${MODELS:-penner-closed-myles/knot1 penner-closed-myles/eight cid-mpz-examples/sphere
  cid-mpz-examples/cube penner-closed-myles/sculpt penner-closed-myles/block
  libigl-tutorial-data/snail libigl-tutorial-data/camel_b bff-input/hemisphere
  libigl-tutorial-data/lilium libigl-tutorial-data/bump-domain}"
mkdir -p "$OUT"

run() {  # run TAG MESH CONES VARIANT [extra args...] -> prints one table row
  local tag="$1" mesh="$2" cones="$3" variant="$4"
  shift 4
  local args=("$mesh" -o "$OUT/$tag.obj" --report "$OUT/$tag.json" --quiet --variant "$variant"
              --time-limit "$TIME_LIMIT" --threads "$THREADS" "$@")
  [[ -n "$cones" ]] && args+=(--cones "$cones")
  [[ "$SAVE_METRIC" == 1 ]] && args+=(--save-metric "$OUT/$tag.metric")
  # shellcheck disable=SC2206  # EXTRA_ARGS is split into words on purpose
  [[ -n "$EXTRA_ARGS" ]] && args+=($EXTRA_ARGS)
  rm -f "$OUT/$tag.obj" "$OUT/$tag.not_flat.obj"
  "$BDFLAT" param "${args[@]}" 2> "$OUT/$tag.log"
  local rc=$? verified="-"
  if [[ $rc -eq 0 ]]; then
    local vargs=()
    if [[ -n "$cones" ]]; then
      python3 -c 'import json,sys
with open(sys.argv[2], "w") as o:
    for t in json.load(open(sys.argv[1]))["targets"]: o.write("%d %r\n" % (t["vertex"], t["angle"]))' \
        "$OUT/$tag.json" "$OUT/$tag.cones"
      vargs=(--cones "$OUT/$tag.cones")
    fi
    if python3 "$VERIFY" "$mesh" "$OUT/$tag.obj" "${vargs[@]}" --angle-tol 1e-8 > "$OUT/$tag.verify.json"
    then verified="valid"; else verified="INVALID"; fi
  fi
  if [[ -f "$OUT/$tag.json" ]]; then
    python3 - "$OUT/$tag.json" "$variant" "$name" "$verified" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
d = r["distortion"]
f = lambda v: f"{v:.4g}" if isinstance(v, (int, float)) else "-"
sa = d.get("sigma_a", {}).get("max")
print(f"| {sys.argv[2]} | {sys.argv[3]} | {r['input']['faces']} | {r['scp']['iterations']} | "
      f"{r['scp']['ipm_iterations']} | {r['timings']['total_s']:.1f} | {f(d['sqrt_tau']['max'])} | "
      f"{f(sa)} | {r['status']} ({r['scp']['final_curvature_error']:.2g} rad) | {sys.argv[4]} |")
PY
  else
    echo "| $variant | $name | - | - | - | - | - | - | error (exit $rc: $(tail -1 "$OUT/$tag.log" | cut -c1-80)) | - |"
  fi
}

echo "| variant | model | faces | SCP its | IPM its | seconds | max sqrt(tau) | max sigma_a | status | verify_uv |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for name in $MODELS; do
  base="$DATA/$name"
  mesh="$base.obj"
  [[ -f "$mesh" ]] || mesh="$base.off"
  [[ -f "$mesh" ]] || { echo "| - | $name | missing | | | | | | | |"; continue; }
  cones=""
  [[ -f "${base}_Th_hat" ]] && cones="${base}_Th_hat"
  tag="${name//\//_}"
  for v in $VARIANTS; do
    if [[ "$v" == v5 ]]; then
      ref="$mesh"
      if [[ "$name" != penner-closed-myles/* ]]; then
        ref="$OUT/${tag}_v1.obj"
        [[ -f "$ref" ]] || run "${tag}_v1" "$mesh" "$cones" v1 > /dev/null
      fi
      run "${tag}_v5" "$mesh" "$cones" v5 --reference "$ref"
    else
      run "${tag}_$v" "$mesh" "$cones" "$v"
    fi
  done
done
