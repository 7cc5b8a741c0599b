#!/usr/bin/env bash
# ctest consumer:install: install the build into a temporary prefix, then against it
#  1. configure + build tests/consumer (find_package(bdflat)), run both programs, check the
#     UV output with verify_uv.py (when present) and that consumer_ipm's link line has no
#     core (mesh) library;
#  2. compile and run the README's C++ example (tools/readme_block.py) with pkg-config;
#  3. import the installed Python module (when built) with the documented PYTHONPATH;
#  4. configure a parent project that add_subdirectory()s bdflat: no test targets.
# Usage: run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
BUILD="$1"
SRC="$2"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
PREFIX="$TMP/prefix"
DATA="$SRC/tests/data"
JOBS="${BDFLAT_JOBS:-2}"

cmake --install "$BUILD" --prefix "$PREFIX" >/dev/null
echo "[consumer] installed into $PREFIX"

cmake -S "$SRC/tests/consumer" -B "$TMP/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$PREFIX" >/dev/null
cmake --build "$TMP/build" -j "$JOBS" >/dev/null
"$TMP/build/consumer_ipm"
"$TMP/build/consumer_param" "$DATA/cube.obj" "$DATA/cube_Th_hat" "$TMP/cube_uv.obj"
VERIFY="$SRC/../shared/tools/verify_uv.py"
if [[ -f "$VERIFY" ]]; then
  awk '{ printf "%d %.17g\n", NR - 1, $1 }' "$DATA/cube_Th_hat" >"$TMP/cube.cones"
  python3 "$VERIFY" "$DATA/cube.obj" "$TMP/cube_uv.obj" --cones "$TMP/cube.cones" >/dev/null
  echo "[consumer] verify_uv.py: pass"
else
  echo "[consumer] verify_uv.py not found at $VERIFY: UV check skipped"
fi
link="$(find "$TMP/build" -path '*consumer_ipm.dir/link.txt')"
if grep -q bdflat_core "$link"; then
  echo "[consumer] FAIL: bdflat::ipm pulls in core libraries:" >&2
  cat "$link" >&2
  exit 1
fi
grep -q libbdflat_ipm.a "$link" || { echo "[consumer] FAIL: no libbdflat_ipm.a in $link" >&2; exit 1; }
echo "[consumer] bdflat::ipm links without the core libraries"

export PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig"
python3 "$SRC/tools/readme_block.py" "$SRC/README.md" cpp-parametrize >"$TMP/example.cpp"
# shellcheck disable=SC2046
g++ -std=c++20 -O1 "$TMP/example.cpp" -o "$TMP/example" $(pkg-config --cflags --libs bdflat)
(cd "$TMP" && ./example "$DATA/cube.obj" "$DATA/cube_Th_hat" "$TMP/example_uv.obj")
[[ -s "$TMP/example_uv.obj" ]] || { echo "[consumer] FAIL: README example wrote nothing" >&2; exit 1; }
echo "[consumer] README C++ example built with pkg-config and ran"

PY_DIR="$(find "$PREFIX/lib" -maxdepth 3 -type d -name bdflat -path '*dist-packages*' | head -1)"
if [[ -n "$PY_DIR" && -x /usr/bin/python3 ]]; then
  PYTHONPATH="$(dirname "$PY_DIR")" /usr/bin/python3 -c \
    'import bdflat, sys; print("[consumer] installed python module", bdflat.__version__, bdflat.__file__)'
fi

mkdir -p "$TMP/parent"
cat >"$TMP/parent/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.25)
project(parent LANGUAGES CXX C)
add_subdirectory("$SRC" bdflat)
add_executable(parent_ipm "$SRC/tests/consumer/ipm_main.cpp")
target_link_libraries(parent_ipm PRIVATE bdflat::ipm)
CMAKE
env -u CI cmake -S "$TMP/parent" -B "$TMP/parent/build" -DBDFLAT_BUILD_PYTHON=OFF >/dev/null
targets="$(cmake --build "$TMP/parent/build" --target help)"
if grep -q "bdflat_tests_\|bdflat_bench" <<<"$targets"; then
  echo "[consumer] FAIL: add_subdirectory(bdflat) defines test or bench targets" >&2
  exit 1
fi
grep -q "parent_ipm" <<<"$targets"
echo "[consumer] add_subdirectory(bdflat): libraries only, no tests or benchmarks"
