#!/usr/bin/env bash
# Runs `bdflat info --json` on every mesh of the shared data folder (with its cone file:
# X.obj + X_Th_hat, movingcones kitten with --cones-one-based --cones-curvature
# --cones-renormalize; halftunnel.off, a quad mesh, with --triangulate), checks V, F, genus, boundary loops, #cones and the minimum 3D
# angle against the README tables and Gauss-Bonnet residual < 1e-9, prints a table.
# usage: tools/info_all.sh [BDFLAT_EXE] [DATA_DIR]      exit 0 iff every row matches
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
exe="${1:-$here/build-mesh/tools/bdflat}"
data="${2:-$here/../shared/data}"
[[ -x "$exe" ]] || { echo "info_all.sh: no executable at $exe" >&2; exit 2; }
[[ -d "$data" ]] || { echo "info_all.sh: no data folder at $data" >&2; exit 2; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

n=0
while IFS= read -r mesh; do
  rel="${mesh#"$data"/}"
  base="${mesh%.*}"
  args=()
  if [[ -f "${base}_Th_hat" ]]; then
    args=(--cones "${base}_Th_hat")
  elif [[ "$rel" == movingcones/kitten.obj ]]; then
    args=(--cones "$data/movingcones/kitten-cones.txt" --cones-one-based --cones-curvature --cones-renormalize)
  fi
  # halftunnel.off is a quad mesh (784 quads; the README counts its 1568 triangles).
  [[ "$rel" == libigl-tutorial-data/halftunnel.off ]] && args+=(--triangulate)
  n=$((n + 1))
  start=$(date +%s.%N)
  if "$exe" info "$mesh" "${args[@]}" --json >"$out/$n.json" 2>"$out/$n.err"; then rc=0; else rc=$?; fi
  end=$(date +%s.%N)
  printf '%s\t%s\t%s\n' "$rel" "$rc" "$(echo "$end - $start" | bc)" >>"$out/index.tsv"
done < <(find "$data" -type f \( -name '*.obj' -o -name '*.off' -o -name '*.ply' \) | sort)

python3 - "$data/README.md" "$out" <<'PY'
import json, re, sys
readme, out = sys.argv[1], sys.argv[2]
expect, folder = {}, None
for line in open(readme):
    m = re.match(r"### (\S+) \(", line)
    if m:
        folder = m.group(1)
        continue
    if folder and line.startswith("| ") and not line.startswith("| file") and not line.startswith("|---"):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        row = {"V": int(cells[1]), "F": int(cells[2]), "genus": int(cells[3]), "loops": int(cells[4])}
        if len(cells) >= 7:  # tables with cones: #cones, angles, min angle
            row["cones"] = int(cells[5]); row["angle"] = float(cells[7])
        else:
            row["angle"] = float(cells[5])
        expect[folder + "/" + cells[0]] = row
fails = 0
hdr = "%-42s %7s %7s %3s %3s %5s %9s %10s %6s  %s" % ("mesh", "V", "F", "g", "bl", "cones", "minangle", "GB resid", "sec", "check")
print(hdr); print("-" * len(hdr))
for i, line in enumerate(open(out + "/index.tsv"), 1):
    rel, rc, sec = line.rstrip("\n").split("\t")
    if rc != "0":
        fails += 1
        print("%-42s FAILED rc=%s: %s" % (rel, rc, open("%s/%d.err" % (out, i)).read().strip()))
        continue
    j = json.load(open("%s/%d.json" % (out, i)))
    c = j.get("cones")
    res = c["gauss_bonnet_residual"] if c else None
    problems = []
    e = expect.get(rel)
    if e is None:
        problems.append("not in README")
    else:
        for k, got in (("V", j["vertices"]), ("F", j["faces"]), ("genus", j["genus"]), ("loops", j["boundary_loops"])):
            if got != e[k]: problems.append("%s %s != %s" % (k, got, e[k]))
        if "cones" in e and (c is None or c["count"] != e["cones"]):
            problems.append("#cones %s != %s" % (c and c["count"], e["cones"]))
        a = j["min_corner_angle_deg"]
        if abs(a - e["angle"]) > 0.006 * e["angle"] + 1e-9:  # README prints 3 digits
            problems.append("min angle %.3g != %s" % (a, e["angle"]))
    if c is not None and not (c["gauss_bonnet_checked"] and res < 1e-9):
        problems.append("Gauss-Bonnet residual %s" % res)
    fails += bool(problems)
    print("%-42s %7d %7d %3d %3d %5s %9.3g %10s %6.2f  %s" % (
        rel, j["vertices"], j["faces"], j["genus"], j["boundary_loops"], c["count"] if c else "-",
        j["min_corner_angle_deg"], "%.2e" % res if c else "-", float(sec), "; ".join(problems) or "ok"))
print("\n%d meshes, %d mismatches" % (i, fails))
sys.exit(1 if fails else 0)
PY
