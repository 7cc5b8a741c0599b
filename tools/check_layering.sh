#!/usr/bin/env bash
# Layers point down only: tools -> src -> ipm -> kernels (docs/design.md §2).
# Fails (exit 1) listing every #include that points up or sideways into a
# module that is not a declared dependency.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
bad=0
core_modules="mesh|io|metric|curvature|variants|scp|cetm|flatten|layout|cone_placement|pipeline"

check() {  # check <folder> <regex of forbidden include prefixes> <why>
  local hits
  hits=$(grep -rnE "#include \"($2)/" "$1" --include='*.h' --include='*.cpp' 2>/dev/null || true)
  if [[ -n "$hits" ]]; then
    echo "layering violation ($3):"
    echo "$hits"
    bad=1
  fi
}

check kernels "ipm|$core_modules" "kernels may include only Eigen, CHOLMOD, MUMPS, BLAS"
check ipm "$core_modules" "ipm knows cones, not meshes"
# Within src/: the dependency edges of src/CMakeLists.txt.
check src/mesh "io|metric|curvature|variants|scp|cetm|flatten|layout|pipeline|cone_placement" "mesh -> kernels"
check src/metric "mesh|io|curvature|variants|scp|cetm|flatten|layout|pipeline|ipm|cone_placement" "metric -> kernels"
check src/io "metric|curvature|variants|scp|cetm|flatten|layout|pipeline|ipm|cone_placement" "io -> mesh"
check src/curvature "io|variants|scp|cetm|flatten|layout|pipeline|ipm|cone_placement" "curvature -> mesh, metric"
check src/cetm "io|variants|scp|flatten|layout|pipeline|ipm|cone_placement" "cetm -> curvature, kernels"
check src/flatten "io|variants|scp|cetm|layout|pipeline|ipm|cone_placement" "flatten -> curvature, kernels"
check src/layout "io|curvature|variants|scp|cetm|flatten|pipeline|ipm|cone_placement" "layout -> mesh, metric"
check src/variants "io|scp|cetm|flatten|layout|pipeline|cone_placement" "variants -> curvature, ipm"
check src/scp "io|cone_placement|pipeline" "scp -> variants, cetm, flatten, layout"
check src/cone_placement "variants|scp|flatten|layout|pipeline|ipm" "cone_placement -> cetm, io"
# Public headers (installed): Eigen, std and other public headers only — the ipm/ and
# kernels/ headers that tools/cmake/bdflat_install.cmake installs beside them.
check include "$core_modules|api" "public headers include only public headers"
public_ipm="ipm/(problem|settings|result|status|solver|cbf)\.h|kernels/(expected|spd_factorization)\.h"
for f in include/bdflat/*.h ipm/problem.h ipm/settings.h ipm/result.h ipm/status.h ipm/solver.h \
  ipm/cbf.h kernels/expected.h kernels/spd_factorization.h; do
  hits=$(grep -nE '#include "' "$f" | grep -vE "#include \"($public_ipm)\"" || true)
  if [[ -n "$hits" ]]; then
    echo "layering violation (installed header $f includes a header that is not installed):"
    echo "$hits"
    bad=1
  fi
done
# No OpenMP in our code: our loops run on kernels/thread_pool.h (libgomp's workers spin between
# regions unless OMP_WAIT_POLICY=passive is set before it loads, which a library cannot do for
# its callers: issue 14). The build has no -fopenmp, so a pragma would silently run serially.
hits=$(grep -rnE '#pragma omp|#include <omp\.h>|\bomp_[a-z_]+\(' kernels ipm src tools include python \
  bench tests --include='*.h' --include='*.cpp' 2>/dev/null || true)
if [[ -n "$hits" ]]; then
  echo "OpenMP in our code (use kernels/parallel_for.h / thread_pool.h):"
  echo "$hits"
  bad=1
fi
if ((bad)); then exit 1; fi
echo "layering ok"
