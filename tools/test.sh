#!/usr/bin/env bash
# README command 2: install what is missing, build (Release), run every test; then the
# second step: the whole suite again under clang ASan + UBSan, with the bounded fuzzing of every
# reader (tools/sanitize.sh). BDFLAT_SKIP_SANITIZE=1 stops after the Release suite.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/tools/setup.sh"
BUILD_DIR="${BDFLAT_BUILD_DIR:-$ROOT/build}"
cd "$BUILD_DIR"
ctest --output-on-failure -j "${BDFLAT_JOBS:-$(nproc)}" "$@"
if [[ $# -eq 0 && "${BDFLAT_SKIP_SANITIZE:-0}" != 1 ]]; then
  "$ROOT/tools/sanitize.sh"
fi
