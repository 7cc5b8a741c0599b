#!/usr/bin/env bash
# Shared set-up for demo.sh and test.sh: install missing Debian packages (as root,
# or through sudo), make sure libblas.so.3 is OpenBLAS (CHOLMOD's supernodal
# factorization is ~5x slower on the reference BLAS), configure a Release build
# in $BDFLAT_BUILD_DIR (default build/) and build it.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BDFLAT_BUILD_DIR:-$ROOT/build}"
PACKAGES=(cmake g++ make libeigen3-dev libsuitesparse-dev libopenblas-dev libmetis-dev
  doctest-dev libbenchmark-dev nlohmann-json3-dev python3
  libmumps-seq-dev pybind11-dev python3-numpy python3-scipy python3-pytest python3-dev
  libcairo2-dev pkg-config fonts-dejavu-core slurm-wlm parallel)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
if ((${#missing[@]})); then
  echo "[setup] installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# OpenBLAS must back libblas.so.3 / liblapack.so.3 (CHOLMOD links the generic names).
arch_triplet="$(gcc -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)"
for lib in libblas.so.3 liblapack.so.3; do
  alt="${lib}-${arch_triplet}"
  target="/usr/lib/${arch_triplet}/openblas-pthread/${lib}"
  if [[ -e "$target" ]] && update-alternatives --query "$alt" >/dev/null 2>&1; then
    current="$(update-alternatives --query "$alt" | awk '/^Value:/{print $2}')"
    if [[ "$current" != "$target" ]]; then
      echo "[setup] selecting OpenBLAS for $lib" >&2
      $SUDO update-alternatives --set "$alt" "$target" >/dev/null
    fi
  fi
done

JOBS="${BDFLAT_JOBS:-$(nproc)}"
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${BDFLAT_CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"
