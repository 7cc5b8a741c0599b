#!/usr/bin/env bash
# Runs every shell example of the README as written (issue 16): each block marked
# `<!-- example: sh-NAME -->` is extracted by tools/readme_block.py and run with bash -euo
# pipefail in a fresh directory where `build/tools/bdflat` is the executable under test and
# `tests/` is the repository's, so the README's relative paths work unchanged. Blocks of other
# languages (names not starting with sh-) are left to their own tests.
# Usage: tests/readme_examples_test.sh BDFLAT_EXE [README.md]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
EXE="$1"
README="${2:-$ROOT/README.md}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
names="$(python3 "$ROOT/tools/readme_block.py" "$README" --list | grep '^sh-' || true)"
if [[ -z "$names" ]]; then
  echo "no sh-* examples in $README" >&2
  exit 1
fi
failed=0
for name in $names; do
  dir="$WORK/$name"
  mkdir -p "$dir/build/tools"
  ln -s "$EXE" "$dir/build/tools/bdflat"
  ln -s "$ROOT/tests" "$dir/tests"
  python3 "$ROOT/tools/readme_block.py" "$README" "$name" > "$dir/example.sh"
  if (cd "$dir" && bash -euo pipefail example.sh > log.txt 2>&1); then
    echo "ok      $name"
  else
    echo "FAILED  $name (exit $?):"
    sed 's/^/    /' "$dir/log.txt"
    failed=1
  fi
done
exit "$failed"
