#!/usr/bin/env bash
# `bdflat batch` (V1 unless VARIANT is set) over the cone-prescribed models of ../shared/data
# (penner-closed-myles, cid-mpz-examples, movingcones; add folders or meshes as arguments),
# then the independent check: every flat output through verify_uv.py --angle-tol 1e-8 with
# the exact targets bdflat used (the report's {"vertex", "angle"} list); prints the verdicts.
# The table and summary are OUT_DIR/results.csv and OUT_DIR/summary.md; a rerun resumes.
# Usage: tools/run_dataset.sh [OUT_DIR] [more inputs / batch options...]
#   (env: BDFLAT, VARIANT (v1), TIME_LIMIT (600 s per model), JOBS (1))
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DATA="${BDFLAT_SHARED_DATA:-$ROOT/../shared/data}"
VERIFY="${BDFLAT_VERIFY:-$ROOT/../shared/tools/verify_uv.py}"
BDFLAT="${BDFLAT:-$ROOT/build/tools/bdflat}"
OUT="${1:-$ROOT/out/dataset}"
shift || true
"$BDFLAT" batch "$DATA/penner-closed-myles" "$DATA/cid-mpz-examples" "$DATA/movingcones" "$@" \
  --out "$OUT" --variant "${VARIANT:-v1}" --time-limit "${TIME_LIMIT:-600}" --jobs "${JOBS:-1}" ||
  exit $?
[[ -f "$VERIFY" ]] || { echo "verify_uv.py not found at $VERIFY: outputs not verified" >&2; exit 0; }
python3 - "$OUT/results.jsonl" "$VERIFY" <<'PY'
import json, subprocess, sys
bad = 0
for line in open(sys.argv[1]):
    r = json.loads(line)
    if r["status"] != "flat":
        continue
    rep = json.load(open(r["report"]))
    cones = r["report"][:-5] + ".verify_cones"
    with open(cones, "w") as f:
        for t in rep.get("targets", []):
            f.write(f"{t['vertex']} {t['angle']!r}\n")
    args = ["python3", sys.argv[2], r["mesh"], r["output"], "--angle-tol", "1e-8"]
    if r["cones"]:
        args += ["--cones", cones]
    ok = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode == 0
    bad += not ok
    print(f"{r['name']}: verify_uv {'valid' if ok else 'INVALID'}")
sys.exit(1 if bad else 0)
PY
