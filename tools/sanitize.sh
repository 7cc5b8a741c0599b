#!/usr/bin/env bash
# The second CI step (run by tools/test.sh after the Release suite): the whole test suite
# built with clang under AddressSanitizer + UndefinedBehaviorSanitizer, with the libFuzzer
# targets of tests/fuzz, each fuzzing its seed corpus for BDFLAT_FUZZ_SECONDS (default 15).
# Build in $BDFLAT_ASAN_BUILD_DIR (default build-asan/). Any sanitizer report fails the run.
# Usage: tools/sanitize.sh [--fuzz-only] [ctest args]   (e.g. -L fuzz, -R io:)
#   --fuzz-only: build just the fuzz targets (the libraries they link, no tests or tools) and
#   run them: the bounded fuzzing that tools/test.sh runs after the Release suite.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BDFLAT_ASAN_BUILD_DIR:-$ROOT/build-asan}"
JOBS="${BDFLAT_JOBS:-$(nproc)}"
fuzz_only=0
if [[ "${1:-}" == "--fuzz-only" ]]; then
  fuzz_only=1
  shift
fi
need=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if ((${#need[@]})); then
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  echo "[sanitize] installing: ${need[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# Developer mode (forced on by CI=...) would also build the benchmarks: not needed here, nor
# the Python module (its test cannot run instrumented, see below).
# -O1 with line tables only: the sanitizers' usual setting (readable stacks), and a faster
# build than -O2 -g, which CI pays on every change.
env -u CI cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" \
  -DBDFLAT_SANITIZE="address;undefined" -DBDFLAT_FUZZ=ON -DBDFLAT_BUILD_BENCH=OFF \
  -DBDFLAT_BUILD_PYTHON=OFF \
  -DBDFLAT_FUZZ_SECONDS="${BDFLAT_FUZZ_SECONDS:-15}" >/dev/null
if ((fuzz_only)); then
  cmake --build "$BUILD_DIR" -j "$JOBS" --target bdflat_fuzz_mesh bdflat_fuzz_side_files \
    bdflat_fuzz_cbf
  set -- -L fuzz "$@"
else
  cmake --build "$BUILD_DIR" -j "$JOBS"
  # Not here: the installed-package consumer and the Python module would link the instrumented
  # static libraries into uninstrumented programs (no ASan runtime), and the repo checks
  # (format, layering, README examples) test files, not memory: the Release suite runs them.
  set -- -LE "consumer|python|repo" "$@"
fi
cd "$BUILD_DIR"
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
ctest --output-on-failure -j "$JOBS" "$@"
