// loaded_blas(): reports the BLAS behind libblas.so.3 (tools/setup.sh selects OpenBLAS);
// ScopedNumThreads keeps OpenBLAS on one thread (its results depend on its thread count).
#include "kernels/blas_info.h"

#include <doctest/doctest.h>

#include <filesystem>

#include "kernels/parallel_for.h"

TEST_CASE("kernels.blas_info.reports_the_loaded_library") {
  const auto info = bdflat::kernels::loaded_blas();
  CHECK((info.vendor == "OpenBLAS" || info.vendor == "reference" || info.vendor == "unknown"));
  if (!info.library_path.empty()) {
    CHECK(std::filesystem::exists(info.library_path));
  }
  // tools/setup.sh selects OpenBLAS; the reference BLAS makes CHOLMOD ~5x slower.
  INFO("libblas.so.3 -> " << info.library_path << " (run tools/setup.sh to select OpenBLAS)");
  CHECK(info.vendor == "OpenBLAS");
  CHECK(info.config.find("OpenBLAS") != std::string::npos);
  CHECK(info.library_path.find("openblas") != std::string::npos);
}

TEST_CASE("kernels.scoped_num_threads_pins_openblas_to_one_thread") {
  using bdflat::kernels::blas_threads;
  if (blas_threads() == 0) {
    MESSAGE("the loaded BLAS is not OpenBLAS: nothing to pin");
    return;
  }
  const bdflat::kernels::ScopedBlasThreads two(2);  // as OpenBLAS starts on a 2-core machine
  if (blas_threads() != 2) {
    MESSAGE("OpenBLAS cannot run 2 threads here (" << blas_threads() << "): nothing to check");
    return;
  }
  for (int threads : {0, 1, 2}) {
    {
      const bdflat::kernels::ScopedNumThreads scope(threads);
      CHECK(blas_threads() == 1);
    }
    CHECK(blas_threads() == 2);  // restored
  }
}
