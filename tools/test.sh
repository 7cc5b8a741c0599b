#!/usr/bin/env bash
# README command 2: install what is missing, build (Release), run every test; then the
# bounded fuzzing of every reader (clang + ASan/UBSan, tools/sanitize.sh --fuzz-only).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/tools/setup.sh"
BUILD_DIR="${BDFLAT_BUILD_DIR:-$ROOT/build}"
cd "$BUILD_DIR"
ctest --output-on-failure -j "${BDFLAT_JOBS:-$(nproc)}" "$@"
if [[ $# -eq 0 && "${BDFLAT_SKIP_FUZZ:-0}" != 1 ]]; then
  "$ROOT/tools/sanitize.sh" --fuzz-only
fi
