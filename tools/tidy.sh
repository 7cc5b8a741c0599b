#!/usr/bin/env bash
# clang-tidy (config: .clang-tidy) over our sources, using the compile database
# of a configured build dir (default build/). Usage: tools/tidy.sh [files...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BDFLAT_BUILD_DIR:-$ROOT/build}"
cd "$ROOT"
CT="${CLANG_TIDY:-$(command -v clang-tidy-14 || command -v clang-tidy)}"
if (($#)); then files=("$@"); else
  mapfile -t files < <(git ls-files -- 'kernels/*.cpp' 'ipm/*.cpp' 'src/*.cpp' 'tools/*.cpp')
fi
"$CT" -p "$BUILD_DIR" --quiet "${files[@]}"
