// loaded_blas(): reports the BLAS behind libblas.so.3 (tools/setup.sh selects OpenBLAS).
#include "kernels/blas_info.h"

#include <doctest/doctest.h>

#include <filesystem>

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
