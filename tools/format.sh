#!/usr/bin/env bash
# clang-format 14 over our C++ sources. `tools/format.sh` rewrites in place;
# `tools/format.sh --check` lists unformatted files and exits 1 if any.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
CF="${CLANG_FORMAT:-$(command -v clang-format-14 || command -v clang-format || true)}"
if [[ -z "$CF" ]]; then
  echo "clang-format not installed (apt-get install clang-format-14)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files -- 'kernels/*.[ch]*' 'ipm/*.[ch]*' 'src/*.[ch]*' \
  'tools/*.[ch]*' 'tests/*.[ch]*' 'bench/*.[ch]*' 'include/*.[ch]*' 'python/*.[ch]*' | grep -E '\.(h|cpp)$')
if [[ "${1:-}" == "--check" ]]; then
  bad=0
  for f in "${files[@]}"; do
    if ! "$CF" --dry-run -Werror "$f" >/dev/null 2>&1; then echo "not formatted: $f"; bad=1; fi
  done
  exit $bad
fi
"$CF" -i "${files[@]}"
