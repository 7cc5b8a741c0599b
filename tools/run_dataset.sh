#!/usr/bin/env bash
# Runs `bdflat param` (V1 unless VARIANT is set) over the cone-prescribed meshes of
# ../shared/data (penner-closed-myles, cid-mpz-examples, movingcones) and the cone-free
# disks, smallest first, verifies each output with verify_uv.py --angle-tol 1e-8, and prints
# a Markdown table: model, faces, SCP iterations, IPM iterations (all SCP steps), seconds,
# max sqrt(tau), layout length error, status, verified.
# Usage: tools/run_dataset.sh [OUT_DIR] [MAX_FACES]   (env: BDFLAT, VARIANT, TIME_LIMIT, THREADS,
#   MIN_FACES: skip the meshes with fewer faces, e.g. to run a size band beside another run)
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DATA="${BDFLAT_SHARED_DATA:-$ROOT/../shared/data}"
VERIFY="${BDFLAT_VERIFY:-$ROOT/../shared/tools/verify_uv.py}"
BDFLAT="${BDFLAT:-$ROOT/build/tools/bdflat}"
OUT="${1:-$ROOT/out/dataset}"
MAX_FACES="${2:-20000}"
VARIANT="${VARIANT:-v1}"
TIME_LIMIT="${TIME_LIMIT:-600}"
MIN_FACES="${MIN_FACES:-0}"
THREADS="${THREADS:-1}"  # 1: OpenMP spin-waiting is very slow on a shared, oversubscribed machine
mkdir -p "$OUT"

faces_of() {  # number of faces of an OBJ / OFF file
  case "$1" in
    *.obj) grep -c '^f ' "$1" ;;
    *.off) awk 'NR==1 && $1 ~ /OFF/ { if (NF >= 3) { print $3; exit } next } /^[^#]/ && NF >= 3 { print $2; exit }' "$1" ;;
  esac
}

# name|mesh|cones-file|cone flags
list=()
for d in penner-closed-myles cid-mpz-examples; do
  for th in "$DATA/$d"/*_Th_hat; do
    [[ -f "$th" ]] || continue
    mesh="${th%_Th_hat}.obj"
    [[ -f "$mesh" ]] && list+=("$d/$(basename "${mesh%.obj}")|$mesh|$th|")
  done
done
[[ -f "$DATA/movingcones/kitten.obj" ]] &&
  list+=("movingcones/kitten|$DATA/movingcones/kitten.obj|$DATA/movingcones/kitten-cones.txt|--cones-one-based --cones-curvature --cones-renormalize")
for m in bff-input/{cowhead,face,hemisphere,maze,spothead}.obj \
         libigl-tutorial-data/{camelhead.off,camel_b.obj,lilium.obj,lion.off,snail.obj,bump-domain.obj}; do
  [[ -f "$DATA/$m" ]] && list+=("${m%.*}|$DATA/$m||")
done

sorted=()
while IFS= read -r line; do sorted+=("$line"); done < <(
  for e in "${list[@]}"; do
    IFS='|' read -r name mesh cones flags <<< "$e"
    echo "$(faces_of "$mesh")|$e"
  done | sort -t'|' -k1,1n)

echo "| model | faces | SCP iterations | IPM iterations | seconds | max sqrt(tau) | layout length err | status | verify_uv |"
echo "|---|---|---|---|---|---|---|---|---|"
for e in "${sorted[@]}"; do
  IFS='|' read -r faces name mesh cones flags <<< "$e"
  (( faces > MAX_FACES || faces < MIN_FACES )) && continue
  tag="${name//\//_}"
  args=("$mesh" -o "$OUT/$tag.obj" --report "$OUT/$tag.json" --quiet --variant "$VARIANT"
        --time-limit "$TIME_LIMIT" --threads "$THREADS")
  [[ -n "$cones" ]] && args+=(--cones "$cones")
  # shellcheck disable=SC2206
  [[ -n "$flags" ]] && args+=($flags)
  rm -f "$OUT/$tag.obj" "$OUT/$tag.not_flat.obj"
  "$BDFLAT" param "${args[@]}" 2> "$OUT/$tag.log"
  rc=$?
  verified="-"
  if [[ $rc -eq 0 && -f "$VERIFY" ]]; then
    vargs=()
    if [[ -n "$cones" ]]; then
      python3 - "$OUT/$tag.json" "$OUT/$tag.cones" <<'PY'
import json, sys
# The exact targets bdflat used (the report's {"vertex", "angle"} list) as verify_uv.py cones.
with open(sys.argv[2], "w") as out:
    for t in json.load(open(sys.argv[1]))["targets"]:
        out.write(f"{t['vertex']} {t['angle']!r}\n")
PY
      vargs=(--cones "$OUT/$tag.cones")
    fi
    if python3 "$VERIFY" "$mesh" "$OUT/$tag.obj" "${vargs[@]}" --angle-tol 1e-8 > "$OUT/$tag.verify.json"; then
      verified="valid"
    else
      verified="INVALID"
    fi
  fi
  if [[ -f "$OUT/$tag.json" ]]; then
    python3 - "$OUT/$tag.json" "$name" "$faces" "$verified" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
tau = r["distortion"]["sqrt_tau"]["max"]
tau = f"{tau:.4g}" if tau is not None else "-"
ipm = sum(h["ipm_iterations"] for h in r["iterations"] if not h["cetm"])
lerr = r["layout"].get("max_length_error_rel")
lerr = f"{lerr:.1e}" if lerr is not None else "-"
print(f"| {sys.argv[2]} | {sys.argv[3]} | {r['scp']['iterations']} | {ipm} | {r['timings']['total_s']:.1f} | {tau} | {lerr} | {r['status']} | {sys.argv[4]} |")
PY
  else
    echo "| $name | $faces | - | - | - | - | - | error (exit $rc: $(tail -1 "$OUT/$tag.log" | cut -c1-80)) | - |"
  fi
done
