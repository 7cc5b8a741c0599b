#!/usr/bin/env bash
# Measures the peer UV layouts shipped in ../shared/data/penner-closed-myles (their `vt`) with
# verify_uv.py --scale-free and prints a Markdown table: model, faces, max sqrt(tau), mean
# sqrt(tau), flips, valid. With a second argument (the OUT_DIR of a bdflat batch run, e.g. of
# tools/run_dataset.sh) it adds bdflat's V1 result for the same model from
# OUT_DIR/models/penner-closed-myles/<name>.json.
# Usage: tools/peer_uv_table.sh [OUT_DIR_FOR_CONES] [DATASET_OUT_DIR]
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DATA="${BDFLAT_SHARED_DATA:-$ROOT/../shared/data}/penner-closed-myles"
VERIFY="${BDFLAT_VERIFY:-$ROOT/../shared/tools/verify_uv.py}"
TMP="${1:-$ROOT/out/peer}"
OURS="${2:-}"
mkdir -p "$TMP"
echo "| model | faces | peer max sqrt(tau) | peer mean | peer flips | bdflat V1 max sqrt(tau) | V1 SCP it | V1 s | V1 status |"
echo "|---|---|---|---|---|---|---|---|---|"
for th in "$DATA"/*_Th_hat; do
  mesh="${th%_Th_hat}.obj"
  name="$(basename "${mesh%.obj}")"
  awk '{ print NR - 1, $1 }' "$th" > "$TMP/$name.cones"  # per-vertex targets -> "index angle"
  python3 "$VERIFY" "$mesh" "$mesh" --cones "$TMP/$name.cones" --scale-free > "$TMP/$name.json" 2>/dev/null
  python3 - "$TMP/$name.json" "$name" "$OURS" <<'PY'
import json, os, sys
p = json.load(open(sys.argv[1]))
name, ours = sys.argv[2], sys.argv[3]
f = lambda v: f"{v:.4g}" if isinstance(v, (int, float)) else "-"
row = [name, str(p.get("faces", "-")), f(p.get("max_sqrt_tau")), f(p.get("mean_sqrt_tau")),
       str(p.get("flipped", "-"))]
rep = os.path.join(ours, "models", "penner-closed-myles", f"{name}.json") if ours else ""
if rep and os.path.exists(rep):
    r = json.load(open(rep))
    row += [f(r["distortion"]["sqrt_tau"]["max"]), str(r["scp"]["iterations"]),
            f"{r['timings']['total_s']:.1f}", r["status"]]
else:
    row += ["-", "-", "-", "not run"]
print("| " + " | ".join(row) + " |")
PY
done
